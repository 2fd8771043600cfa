// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of road-runner-ftc 0.1.25 (com.acmerobotics.roadrunner:ftc 0.1.25; acmerobotics/
// road-runner-ftc, RoadRunner/src/main/java/com/acmerobotics/roadrunner/ftc/). Not the library.
// FlightRecorder.kt: object FlightRecorder { @JvmStatic fun write(ch: String, o: Any) }.
package com.acmerobotics.roadrunner.ftc;

public final class FlightRecorder {
    private FlightRecorder() {
    }

    public static void write(String ch, Object o) {
    }
}
