public class Loop extends LinearOpMode {
    @Override
    public void runOpMode() {
        MecanumDrive drive = new MecanumDrive(hardwareMap, new Pose2d(0, 0, 0));
        for (int i = 0; i < 3; i++) {
            Actions.runBlocking(drive.actionBuilder(new Pose2d(0, 0, 0))
                    .lineToX(24)
                    .build());
        }
    }
}
