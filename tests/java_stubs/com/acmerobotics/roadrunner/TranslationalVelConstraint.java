// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of RoadRunner 1.0.1 (com.acmerobotics.roadrunner:core and :actions 1.0.1; acmerobotics/
// road-runner tag v1.0.1, road-runner/core/src/main/kotlin/com/acmerobotics/roadrunner/ and
// road-runner/actions/src/main/kotlin/com/acmerobotics/roadrunner/), as Java sees the Kotlin
// (@JvmField fields, @JvmOverloads overloads). Not the library: only what the exports call.
// Profiles.kt: class TranslationalVelConstraint(@JvmField val minTransVel: Double) : VelConstraint.
package com.acmerobotics.roadrunner;

public final class TranslationalVelConstraint implements VelConstraint {
    public final double minTransVel;

    public TranslationalVelConstraint(double minTransVel) {
        this.minTransVel = minTransVel;
    }

    @Override
    public double maxRobotVel(Object robotPose, Object path, double s) {
        return minTransVel;
    }
}
