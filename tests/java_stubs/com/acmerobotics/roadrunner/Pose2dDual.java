// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of RoadRunner 1.0.1 (com.acmerobotics.roadrunner:core and :actions 1.0.1; acmerobotics/
// road-runner tag v1.0.1, road-runner/core/src/main/kotlin/com/acmerobotics/roadrunner/ and
// road-runner/actions/src/main/kotlin/com/acmerobotics/roadrunner/), as Java sees the Kotlin
// (@JvmField fields, @JvmOverloads overloads). Not the library: only what the exports call.
// Geometry.kt: data class Pose2dDual<Param>, constructor(positionX, positionY, heading: DualNum<Param>).
package com.acmerobotics.roadrunner;

public final class Pose2dDual<Param> {
    public Pose2dDual(DualNum<Param> positionX, DualNum<Param> positionY, DualNum<Param> heading) {
    }

    public Pose2d value() {
        return new Pose2d(0.0, 0.0, 0.0);
    }
}
