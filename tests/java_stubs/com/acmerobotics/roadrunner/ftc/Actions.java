// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of road-runner-ftc 0.1.25 (com.acmerobotics.roadrunner:ftc 0.1.25; acmerobotics/
// road-runner-ftc, RoadRunner/src/main/java/com/acmerobotics/roadrunner/ftc/). Not the library.
// Actions.kt (@file:JvmName("Actions")): fun runBlocking(a: Action).
package com.acmerobotics.roadrunner.ftc;

import com.acmerobotics.roadrunner.Action;

public final class Actions {
    private Actions() {
    }

    public static void runBlocking(Action a) {
    }
}
