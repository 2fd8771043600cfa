package org.firstinspires.ftc.teamcode.pedroPathing;

import com.pedropathing.follower.Follower;
import com.pedropathing.geometry.BezierCurve;
import com.pedropathing.geometry.BezierLine;
import com.pedropathing.geometry.Pose;
import com.pedropathing.paths.PathChain;
import com.pedropathing.util.Timer;
import com.qualcomm.robotcore.eventloop.opmode.Autonomous;
import com.qualcomm.robotcore.eventloop.opmode.OpMode;
import org.firstinspires.ftc.teamcode.pedroPathing.Constants;

// Blue goal side, 15 artifacts, in Pedro's frame: preload, goal-side row, gate, middle row, gate, park;
// every volley from scorePose. The state machine below follows the chains in the order they are built.
@Autonomous(name = "Blue Goal 15 (Pedro)", group = "comp")
public class BlueGoalFifteenPedro extends OpMode {
    private Follower follower;
    private Timer pathTimer;
    private int pathState;

    private final Pose startPose = new Pose(21.7, 124.5, Math.toRadians(145));
    private final Pose scorePose = new Pose(52, 96, Math.toRadians(138.06));
    private final Pose row1Start = new Pose(42, 84, Math.toRadians(180));
    private final Pose row1End = new Pose(22, 84, Math.toRadians(180));
    private final Pose row2Start = new Pose(42, 60, Math.toRadians(180));
    private final Pose row2End = new Pose(22, 60, Math.toRadians(180));
    private final Pose gatePose = new Pose(17, 67, Math.toRadians(180));
    private final Pose collectPose = new Pose(17, 47, Math.toRadians(135));
    private final Pose parkPose = new Pose(70, 96, Math.toRadians(138.06));

    private PathChain scorePreload, grabRow1, scoreRow1, openGate1, collect1, scoreGate1;
    private PathChain grabRow2, scoreRow2, openGate2, collect2, scoreGate2, park;

    public void buildPaths() {
        scorePreload = follower.pathBuilder()
                .addPath(new BezierLine(startPose, scorePose))
                .setLinearHeadingInterpolation(startPose.getHeading(), scorePose.getHeading())
                .build();
        grabRow1 = follower.pathBuilder()
                .addPath(new BezierCurve(scorePose, new Pose(50, 80), row1Start))
                .setLinearHeadingInterpolation(scorePose.getHeading(), row1Start.getHeading())
                .addPath(new BezierLine(row1Start, row1End))
                .setConstantHeadingInterpolation(row1End.getHeading())
                .build();
        scoreRow1 = follower.pathBuilder()
                .addPath(new BezierLine(row1End, scorePose))
                .setLinearHeadingInterpolation(row1End.getHeading(), scorePose.getHeading())
                .build();
        openGate1 = follower.pathBuilder()
                .addPath(new BezierCurve(scorePose, new Pose(40, 80), new Pose(25, 60), gatePose))
                .setLinearHeadingInterpolation(scorePose.getHeading(), gatePose.getHeading(), 0.8)
                .build();
        collect1 = follower.pathBuilder()
                .addPath(new BezierLine(gatePose, collectPose))
                .setLinearHeadingInterpolation(gatePose.getHeading(), collectPose.getHeading())
                .build();
        scoreGate1 = follower.pathBuilder()
                .addPath(new BezierCurve(collectPose, new Pose(30, 75), scorePose))
                .setLinearHeadingInterpolation(collectPose.getHeading(), scorePose.getHeading())
                .build();
        grabRow2 = follower.pathBuilder()
                .addPath(new BezierCurve(scorePose, new Pose(55, 62), row2Start))
                .setLinearHeadingInterpolation(scorePose.getHeading(), row2Start.getHeading())
                .addPath(new BezierLine(row2Start, row2End))
                .setConstantHeadingInterpolation(row2End.getHeading())
                .build();
        scoreRow2 = follower.pathBuilder()
                .addPath(new BezierCurve(row2End, new Pose(35, 75), scorePose))
                .setLinearHeadingInterpolation(row2End.getHeading(), scorePose.getHeading())
                .build();
        openGate2 = follower.pathBuilder()
                .addPath(new BezierCurve(scorePose, new Pose(40, 80), new Pose(25, 60), gatePose))
                .setLinearHeadingInterpolation(scorePose.getHeading(), gatePose.getHeading(), 0.8)
                .build();
        collect2 = follower.pathBuilder()
                .addPath(new BezierLine(gatePose, collectPose))
                .setLinearHeadingInterpolation(gatePose.getHeading(), collectPose.getHeading())
                .build();
        scoreGate2 = follower.pathBuilder()
                .addPath(new BezierCurve(collectPose, new Pose(30, 75), scorePose))
                .setLinearHeadingInterpolation(collectPose.getHeading(), scorePose.getHeading())
                .build();
        park = follower.pathBuilder()
                .addPath(new BezierLine(scorePose, parkPose))
                .setConstantHeadingInterpolation(scorePose.getHeading())
                .build();
    }

    @Override
    public void init() {
        pathTimer = new Timer();
        follower = Constants.createFollower(hardwareMap);
        buildPaths();
        follower.setStartingPose(startPose);
    }

    @Override
    public void loop() {
        follower.update();
        switch (pathState) {
            case 0:
                follower.followPath(scorePreload, true);
                pathState = 1;
                break;
            case 1:
                if (!follower.isBusy() && pathTimer.getElapsedTimeSeconds() > 1.5) {
                    follower.followPath(grabRow1, true);
                    pathState = 2;
                }
                break;
            default:
                break;
        }
    }
}
