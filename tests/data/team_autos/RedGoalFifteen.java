package org.firstinspires.ftc.teamcode.auto;

import com.acmerobotics.roadrunner.Action;
import com.acmerobotics.roadrunner.Pose2d;
import com.acmerobotics.roadrunner.ProfileAccelConstraint;
import com.acmerobotics.roadrunner.TranslationalVelConstraint;
import com.acmerobotics.roadrunner.Vector2d;
import com.acmerobotics.roadrunner.ftc.Actions;
import com.qualcomm.robotcore.eventloop.opmode.Autonomous;
import com.qualcomm.robotcore.eventloop.opmode.LinearOpMode;
import org.firstinspires.ftc.teamcode.MecanumDrive;

// Red goal side, 15 artifacts: preload, goal-side row, gate, middle row, gate; every volley from SHOOT.
@Autonomous(name = "Red Goal 15", group = "comp")
public class RedGoalFifteen extends LinearOpMode {
    public static double INTAKE_SPEED = 20;    // in/s through a row
    public static double PUSH_SPEED = 10.0;    // in/s onto the gate lever
    public static final double ROW_START_Y = 30, ROW_END_Y = 50;
    public static final double GOAL_ROW_X = -12.0;
    public static final double MIDDLE_ROW_X = GOAL_ROW_X + 24;
    public static final double GATE_WAIT = 1.0;

    public static final Pose2d START = new Pose2d(-52.5, 50.3, Math.toRadians(125));
    public static final Pose2d SHOOT = new Pose2d(-24, 20, Math.toRadians(131.94));
    public static final Vector2d GATE = new Vector2d(5, 55);
    public static final Pose2d COLLECT = new Pose2d(25, 55, Math.toRadians(135));

    private Shooter shooter;
    private Intake intake;

    @Override
    public void runOpMode() {
        MecanumDrive drive = new MecanumDrive(hardwareMap, START);
        shooter = new Shooter(hardwareMap);
        intake = new Intake(hardwareMap);

        Action auto = drive.actionBuilder(START)
                // preload
                .strafeToLinearHeading(SHOOT.position, SHOOT.heading)
                .stopAndAdd(shooter.fire(3))
                // goal-side row
                .setTangent(0)
                .splineToLinearHeading(new Pose2d(GOAL_ROW_X, ROW_START_Y, Math.toRadians(90)), Math.toRadians(90))
                .afterDisp(0, intake.on())
                .lineToY(ROW_END_Y, new TranslationalVelConstraint(INTAKE_SPEED))
                .setTangent(Math.toRadians(-90))
                .splineToLinearHeading(SHOOT, Math.toRadians(-135))
                .stopAndAdd(shooter.fire(3))
                // gate, first visit
                .setTangent(Math.toRadians(30))
                .splineToConstantHeading(new Vector2d(GATE.x, GATE.y - 8), Math.toRadians(90))
                .strafeToLinearHeading(GATE, Math.toRadians(90), new TranslationalVelConstraint(PUSH_SPEED))
                .waitSeconds(GATE_WAIT)
                .strafeToLinearHeading(COLLECT.position, COLLECT.heading,
                        new TranslationalVelConstraint(INTAKE_SPEED), new ProfileAccelConstraint(-20, 30))
                .waitSeconds(0.5)
                .setTangent(Math.toRadians(-150))
                .splineToSplineHeading(SHOOT, Math.toRadians(-150))
                .stopAndAdd(shooter.fire(3))
                // middle row
                .setTangent(0)
                .splineToSplineHeading(new Pose2d(MIDDLE_ROW_X, ROW_START_Y, Math.toRadians(90)), Math.toRadians(90))
                .lineToY(ROW_END_Y, new TranslationalVelConstraint(INTAKE_SPEED))
                .setTangent(Math.toRadians(-90))
                .splineToLinearHeading(SHOOT, Math.toRadians(180))
                .stopAndAdd(shooter.fire(3))
                // gate, second visit
                .setTangent(Math.toRadians(30))
                .splineToConstantHeading(new Vector2d(GATE.x, GATE.y - 8), Math.toRadians(90))
                .strafeToLinearHeading(GATE, Math.toRadians(90), new TranslationalVelConstraint(PUSH_SPEED))
                .waitSeconds(GATE_WAIT)
                .strafeToLinearHeading(COLLECT.position, COLLECT.heading, new TranslationalVelConstraint(INTAKE_SPEED))
                .waitSeconds(0.5)
                .setTangent(Math.toRadians(-150))
                .splineToSplineHeading(SHOOT, Math.toRadians(-150))
                .stopAndAdd(shooter.fire(3))
                // leave
                .turnTo(Math.toRadians(90))
                .strafeToConstantHeading(new Vector2d(-24, 2))
                .build();

        waitForStart();
        if (isStopRequested()) return;
        Actions.runBlocking(auto);
    }
}
