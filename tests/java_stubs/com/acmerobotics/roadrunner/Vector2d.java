// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of RoadRunner 1.0.1 (com.acmerobotics.roadrunner:core and :actions 1.0.1; acmerobotics/
// road-runner tag v1.0.1, road-runner/core/src/main/kotlin/com/acmerobotics/roadrunner/ and
// road-runner/actions/src/main/kotlin/com/acmerobotics/roadrunner/), as Java sees the Kotlin
// (@JvmField fields, @JvmOverloads overloads). Not the library: only what the exports call.
// Geometry.kt: data class Vector2d(@JvmField val x: Double, @JvmField val y: Double).
package com.acmerobotics.roadrunner;

public final class Vector2d {
    public final double x;
    public final double y;

    public Vector2d(double x, double y) {
        this.x = x;
        this.y = y;
    }
}
