// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of RoadRunner 1.0.1 (com.acmerobotics.roadrunner:core and :actions 1.0.1; acmerobotics/
// road-runner tag v1.0.1, road-runner/core/src/main/kotlin/com/acmerobotics/roadrunner/ and
// road-runner/actions/src/main/kotlin/com/acmerobotics/roadrunner/), as Java sees the Kotlin
// (@JvmField fields, @JvmOverloads overloads). Not the library: only what the exports call.
// Geometry.kt: data class Pose2d(@JvmField val position: Vector2d, @JvmField val heading: Rotation2d).
package com.acmerobotics.roadrunner;

public final class Pose2d {
    public final Vector2d position;
    public final Rotation2d heading;

    public Pose2d(Vector2d position, Rotation2d heading) {
        this.position = position;
        this.heading = heading;
    }

    public Pose2d(Vector2d position, double heading) {
        this(position, Rotation2d.exp(heading));
    }

    public Pose2d(double positionX, double positionY, double heading) {
        this(new Vector2d(positionX, positionY), heading);
    }
}
