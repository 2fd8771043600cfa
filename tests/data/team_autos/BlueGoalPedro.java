package org.firstinspires.ftc.teamcode.pedroPathing;

import com.pedropathing.follower.Follower;
import com.pedropathing.geometry.BezierCurve;
import com.pedropathing.geometry.BezierLine;
import com.pedropathing.geometry.Pose;
import com.pedropathing.paths.PathChain;
import com.qualcomm.robotcore.eventloop.opmode.Autonomous;
import com.qualcomm.robotcore.eventloop.opmode.OpMode;
import org.firstinspires.ftc.teamcode.pedroPathing.Constants;

// Blue goal side in Pedro's frame: preload, goal-side row, back to score, the gate, back to score.
@Autonomous(name = "Blue Goal Pedro", group = "comp")
public class BlueGoalPedro extends OpMode {
    private Follower follower;
    private int pathState;

    private final Pose startPose = new Pose(21.7, 124.5, Math.toRadians(145));
    private final Pose scorePose = new Pose(52, 96, Math.toRadians(138.06));
    private final Pose row1Control = new Pose(50, 80);
    private final Pose row1Start = new Pose(42, 84, Math.toRadians(180));
    private final Pose row1End = new Pose(22, 84, Math.toRadians(180));
    private final Pose gateControl1 = new Pose(40, 80);
    private final Pose gateControl2 = new Pose(25, 60);
    private final Pose gatePose = new Pose(17, 67, Math.toRadians(180));
    private final Pose collectPose = new Pose(17, 47, Math.toRadians(135));

    private PathChain scorePreload, grabRow1, scoreRow1, openGate, collectGate, scoreGate;

    public void buildPaths() {
        scorePreload = follower.pathBuilder()
                .addPath(new BezierLine(startPose, scorePose))
                .setLinearHeadingInterpolation(startPose.getHeading(), scorePose.getHeading())
                .build();
        grabRow1 = follower.pathBuilder()
                .addPath(new BezierCurve(scorePose, row1Control, row1Start))
                .setLinearHeadingInterpolation(scorePose.getHeading(), row1Start.getHeading())
                .addPath(new BezierLine(row1Start, row1End))
                .setConstantHeadingInterpolation(row1End.getHeading())
                .addParametricCallback(0.1, () -> intake.on())
                .build();
        scoreRow1 = follower.pathBuilder()
                .addPath(new BezierLine(row1End, scorePose))
                .setLinearHeadingInterpolation(row1End.getHeading(), scorePose.getHeading())
                .build();
        openGate = follower.pathBuilder()
                .addPath(new BezierCurve(scorePose, gateControl1, gateControl2, gatePose))
                .setLinearHeadingInterpolation(scorePose.getHeading(), gatePose.getHeading(), 0.8)
                .build();
        collectGate = follower.pathBuilder()
                .addPath(new BezierLine(gatePose, collectPose))
                .setLinearHeadingInterpolation(gatePose.getHeading(), collectPose.getHeading())
                .build();
        scoreGate = follower.pathBuilder()
                .addPath(new BezierLine(collectPose, scorePose))
                .setTangentHeadingInterpolation()
                .setReversed()
                .build();
    }

    @Override
    public void init() {
        follower = Constants.createFollower(hardwareMap);
        buildPaths();
        follower.setStartingPose(startPose);
    }

    @Override
    public void loop() {
        follower.update();
        switch (pathState) {
            case 0:
                follower.followPath(scorePreload);
                pathState = 1;
                break;
            case 1:
                if (!follower.isBusy()) {
                    follower.followPath(grabRow1, true);
                    pathState = 2;
                }
                break;
            default:
                break;
        }
    }
}
