// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of RoadRunner 1.0.1 (com.acmerobotics.roadrunner:core and :actions 1.0.1; acmerobotics/
// road-runner tag v1.0.1, road-runner/core/src/main/kotlin/com/acmerobotics/roadrunner/ and
// road-runner/actions/src/main/kotlin/com/acmerobotics/roadrunner/), as Java sees the Kotlin
// (@JvmField fields, @JvmOverloads overloads). Not the library: only what the exports call.
// Kinematics.kt: data class MecanumKinematics @JvmOverloads constructor(trackWidth, lateralMultiplier = 1.0);
// data class WheelVelocities<Param>(@JvmField leftFront, leftBack, rightBack, rightFront).
package com.acmerobotics.roadrunner;

import java.util.List;

public final class MecanumKinematics {
    public final double trackWidth;
    public final double lateralMultiplier;

    public MecanumKinematics(double trackWidth, double lateralMultiplier) {
        this.trackWidth = trackWidth;
        this.lateralMultiplier = lateralMultiplier;
    }

    public MecanumKinematics(double trackWidth) {
        this(trackWidth, 1.0);
    }

    public <Param> WheelVelocities<Param> inverse(PoseVelocity2dDual<Param> t) {
        return null;
    }

    public static final class WheelVelocities<Param> {
        public final DualNum<Param> leftFront;
        public final DualNum<Param> leftBack;
        public final DualNum<Param> rightBack;
        public final DualNum<Param> rightFront;

        public WheelVelocities(DualNum<Param> leftFront, DualNum<Param> leftBack, DualNum<Param> rightBack,
                DualNum<Param> rightFront) {
            this.leftFront = leftFront;
            this.leftBack = leftBack;
            this.rightBack = rightBack;
            this.rightFront = rightFront;
        }

        public List<DualNum<Param>> all() {
            return null;
        }
    }
}
