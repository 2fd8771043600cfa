// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of FTC Dashboard 0.5.0 (acmerobotics/ftc-dashboard, DashboardCore/src/main/java/com/
// acmerobotics/dashboard/). Not the library: only what the exports and the RoadRunner stubs use.
package com.acmerobotics.dashboard.canvas;

public class Canvas {
    public Canvas setStroke(String color) {
        return this;
    }

    public Canvas strokePolyline(double[] xPoints, double[] yPoints) {
        return this;
    }
}
