// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of Pedro Pathing 2.1.1 (com.pedropathing:core and :ftc 2.1.1; Pedro-Pathing/PedroPathing tag
// v2.1.1, core/src/main/java/com/pedropathing/). Not the library: only what the exports call.
package com.pedropathing.paths;

import com.pedropathing.geometry.Pose;

@FunctionalInterface
public interface HeadingInterpolator {
    double interpolate(PathPoint closestPoint);

    static HeadingInterpolator constant(double headingRad) {
        return p -> headingRad;
    }

    static HeadingInterpolator linear(double startHeadingRad, double endHeadingRad) {
        return p -> startHeadingRad;
    }

    static HeadingInterpolator facingPoint(double x, double y) {
        return p -> 0.0;
    }

    static HeadingInterpolator facingPoint(Pose pose) {
        return p -> 0.0;
    }
}
