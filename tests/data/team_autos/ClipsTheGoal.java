// Pedro: a drive along the blue wall side of the red goal that runs its footprint into the goal's base.
public class ClipsTheGoal extends OpMode {
    private final Pose start = new Pose(130, 102, Math.toRadians(90));
    private final Pose nearGoal = new Pose(130, 128, Math.toRadians(90));

    public void buildPaths() {
        toGoal = follower.pathBuilder()
                .addPath(new BezierLine(start, nearGoal))
                .setConstantHeadingInterpolation(start.getHeading())
                .build();
    }
}
