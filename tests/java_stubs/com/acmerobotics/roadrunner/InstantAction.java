// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of RoadRunner 1.0.1 (com.acmerobotics.roadrunner:core and :actions 1.0.1; acmerobotics/
// road-runner tag v1.0.1, road-runner/core/src/main/kotlin/com/acmerobotics/roadrunner/ and
// road-runner/actions/src/main/kotlin/com/acmerobotics/roadrunner/), as Java sees the Kotlin
// (@JvmField fields, @JvmOverloads overloads). Not the library: only what the exports call.
// Actions.kt: class InstantAction(val f: InstantFunction) : Action.
package com.acmerobotics.roadrunner;

import com.acmerobotics.dashboard.telemetry.TelemetryPacket;

public class InstantAction implements Action {
    public InstantAction(InstantFunction f) {
    }

    @Override
    public boolean run(TelemetryPacket p) {
        return false;
    }
}
