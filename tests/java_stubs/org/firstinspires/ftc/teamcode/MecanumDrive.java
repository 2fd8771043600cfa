// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// road-runner-quickstart as of its SDK 11.0 merge (acmerobotics/road-runner-quickstart commit 08f08988,
// September 2025; TeamCode/src/main/java/org/firstinspires/ftc/teamcode/). A team's TeamCode holds
// the real class; this keeps only the public members the exports use.
package org.firstinspires.ftc.teamcode;

import com.acmerobotics.roadrunner.AccelConstraint;
import com.acmerobotics.roadrunner.MecanumKinematics;
import com.acmerobotics.roadrunner.Pose2d;
import com.acmerobotics.roadrunner.PoseVelocity2d;
import com.acmerobotics.roadrunner.TrajectoryActionBuilder;
import com.acmerobotics.roadrunner.TurnConstraints;
import com.acmerobotics.roadrunner.VelConstraint;
import com.qualcomm.robotcore.hardware.DcMotorEx;
import com.qualcomm.robotcore.hardware.HardwareMap;
import com.qualcomm.robotcore.hardware.VoltageSensor;

public final class MecanumDrive {
    public static class Params {
        public double inPerTick = 1;
        public double lateralInPerTick = inPerTick;
        public double trackWidthTicks = 0;

        public double kS = 0;
        public double kV = 0;
        public double kA = 0;

        public double maxWheelVel = 50;
        public double minProfileAccel = -30;
        public double maxProfileAccel = 50;

        public double maxAngVel = Math.PI;
        public double maxAngAccel = Math.PI;

        public double axialGain = 0.0;
        public double lateralGain = 0.0;
        public double headingGain = 0.0;

        public double axialVelGain = 0.0;
        public double lateralVelGain = 0.0;
        public double headingVelGain = 0.0;
    }

    public static Params PARAMS = new Params();

    public final MecanumKinematics kinematics = null;
    public final TurnConstraints defaultTurnConstraints = null;
    public final VelConstraint defaultVelConstraint = null;
    public final AccelConstraint defaultAccelConstraint = null;
    public final DcMotorEx leftFront = null;
    public final DcMotorEx leftBack = null;
    public final DcMotorEx rightBack = null;
    public final DcMotorEx rightFront = null;
    public final VoltageSensor voltageSensor = null;
    public final Localizer localizer = null;

    public MecanumDrive(HardwareMap hardwareMap, Pose2d pose) {
    }

    public void setDrivePowers(PoseVelocity2d powers) {
    }

    public PoseVelocity2d updatePoseEstimate() {
        return null;
    }

    public TrajectoryActionBuilder actionBuilder(Pose2d beginPose) {
        return null;
    }
}
