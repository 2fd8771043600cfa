// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of RoadRunner 1.0.1 (com.acmerobotics.roadrunner:core and :actions 1.0.1; acmerobotics/
// road-runner tag v1.0.1, road-runner/core/src/main/kotlin/com/acmerobotics/roadrunner/ and
// road-runner/actions/src/main/kotlin/com/acmerobotics/roadrunner/), as Java sees the Kotlin
// (@JvmField fields, @JvmOverloads overloads). Not the library: only what the exports call.
// Geometry.kt: data class PoseVelocity2dDual<Param>; fun value(): PoseVelocity2d.
package com.acmerobotics.roadrunner;

public final class PoseVelocity2dDual<Param> {
    private PoseVelocity2dDual() {
    }

    public PoseVelocity2d value() {
        return new PoseVelocity2d(new Vector2d(0.0, 0.0), 0.0);
    }
}
