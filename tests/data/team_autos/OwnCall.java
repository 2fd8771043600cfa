public class OwnCall extends LinearOpMode {
    Pose2d start = new Pose2d(-52.5, 50.3, Math.toRadians(125));

    @Override
    public void runOpMode() {
        MecanumDrive drive = new MecanumDrive(hardwareMap, start);
        Actions.runBlocking(drive.actionBuilder(start)
                .strafeToLinearHeading(new Vector2d(-24, 20), Math.toRadians(135))
                .splineToLinearHeading(shootPose(vision.tag()), Math.toRadians(90))
                .build());
    }
}
