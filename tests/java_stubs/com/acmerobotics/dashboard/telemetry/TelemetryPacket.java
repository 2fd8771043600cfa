// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of FTC Dashboard 0.5.0 (acmerobotics/ftc-dashboard, DashboardCore/src/main/java/com/
// acmerobotics/dashboard/). Not the library: only what the exports and the RoadRunner stubs use.
package com.acmerobotics.dashboard.telemetry;

import com.acmerobotics.dashboard.canvas.Canvas;

public class TelemetryPacket {
    public TelemetryPacket() {
    }

    public void put(String key, Object value) {
    }

    public void addLine(String line) {
    }

    public Canvas fieldOverlay() {
        return new Canvas();
    }
}
