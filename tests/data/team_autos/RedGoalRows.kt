package org.firstinspires.ftc.teamcode.auto

import com.acmerobotics.roadrunner.Pose2d
import com.acmerobotics.roadrunner.Vector2d
import com.acmerobotics.roadrunner.ftc.runBlocking
import com.qualcomm.robotcore.eventloop.opmode.Autonomous
import com.qualcomm.robotcore.eventloop.opmode.LinearOpMode
import org.firstinspires.ftc.teamcode.MecanumDrive

// The drive's limits, as the team set them in its MecanumDrive.Params
const val maxWheelVel = 40.0
const val minProfileAccel = -25.0
const val maxProfileAccel = 40.0
const val maxAngVel = Math.PI * 0.75
const val maxAngAccel = Math.PI

@Autonomous(name = "Red Rows (Kotlin)")
class RedGoalRows : LinearOpMode() {
    val start = Pose2d(-52.5, 50.3, Math.toRadians(125.0))
    val shoot = Pose2d(-24.0, 20.0, Math.toRadians(131.94))
    val rowX = -12.0

    override fun runOpMode() {
        val drive = MecanumDrive(hardwareMap, start)
        val auto = drive.actionBuilder(start)
            .strafeToLinearHeading(shoot.position, shoot.heading)
            .waitSeconds(1.5)
            .setTangent(0.0)
            .splineToSplineHeading(Pose2d(rowX, 30.0, Math.toRadians(90.0)), Math.toRadians(90.0))
            .lineToY(50.0)
            .setReversed(true)
            .splineTo(Vector2d(rowX - 12, 20.0 + 4 / 2), Math.toRadians(225.0))
            .turn(Math.toRadians(-90.0))
            .build()
        waitForStart()
        runBlocking(auto)
    }
}
