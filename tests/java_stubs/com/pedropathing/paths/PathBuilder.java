// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of Pedro Pathing 2.1.1 (com.pedropathing:core and :ftc 2.1.1; Pedro-Pathing/PedroPathing tag
// v2.1.1, core/src/main/java/com/pedropathing/). Not the library: only what the exports call.
package com.pedropathing.paths;

import com.pedropathing.geometry.Curve;

public class PathBuilder {
    public PathBuilder addPath(Curve curve) {
        return this;
    }

    public PathBuilder addPaths(Curve... curves) {
        return this;
    }

    public PathBuilder setLinearHeadingInterpolation(double startHeading, double endHeading) {
        return this;
    }

    public PathBuilder setConstantHeadingInterpolation(double setHeading) {
        return this;
    }

    public PathBuilder setTangentHeadingInterpolation() {
        return this;
    }

    public PathBuilder setReversed() {
        return this;
    }

    public PathBuilder setHeadingInterpolation(HeadingInterpolator function) {
        return this;
    }

    public PathBuilder addTemporalCallback(double time, Runnable runnable) {
        return this;
    }

    public PathBuilder addParametricCallback(double t, Runnable runnable) {
        return this;
    }

    public PathChain build() {
        return new PathChain();
    }
}
