// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of RoadRunner 1.0.1 (com.acmerobotics.roadrunner:core and :actions 1.0.1; acmerobotics/
// road-runner tag v1.0.1, road-runner/core/src/main/kotlin/com/acmerobotics/roadrunner/ and
// road-runner/actions/src/main/kotlin/com/acmerobotics/roadrunner/), as Java sees the Kotlin
// (@JvmField fields, @JvmOverloads overloads). Not the library: only what the exports call.
// Control.kt: data class MotorFeedforward(kS, kV, kA); fun compute(vel, accel), fun compute(DualNum<Time>).
package com.acmerobotics.roadrunner;

public final class MotorFeedforward {
    public final double kS;
    public final double kV;
    public final double kA;

    public MotorFeedforward(double kS, double kV, double kA) {
        this.kS = kS;
        this.kV = kV;
        this.kA = kA;
    }

    public double compute(double vel, double accel) {
        return 0.0;
    }

    public double compute(DualNum<Time> vel) {
        return 0.0;
    }
}
