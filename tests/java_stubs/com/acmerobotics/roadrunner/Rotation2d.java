// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of RoadRunner 1.0.1 (com.acmerobotics.roadrunner:core and :actions 1.0.1; acmerobotics/
// road-runner tag v1.0.1, road-runner/core/src/main/kotlin/com/acmerobotics/roadrunner/ and
// road-runner/actions/src/main/kotlin/com/acmerobotics/roadrunner/), as Java sees the Kotlin
// (@JvmField fields, @JvmOverloads overloads). Not the library: only what the exports call.
// Geometry.kt: data class Rotation2d(@JvmField val real: Double, @JvmField val imag: Double).
package com.acmerobotics.roadrunner;

public final class Rotation2d {
    public final double real;
    public final double imag;

    public Rotation2d(double real, double imag) {
        this.real = real;
        this.imag = imag;
    }

    public static Rotation2d exp(double theta) {
        return new Rotation2d(0.0, 0.0);
    }

    public double toDouble() {
        return 0.0;
    }
}
