// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of Pedro Pathing 2.1.1 (com.pedropathing:core and :ftc 2.1.1; Pedro-Pathing/PedroPathing tag
// v2.1.1, core/src/main/java/com/pedropathing/). Not the library: only what the exports call.
package com.pedropathing.geometry;

public interface Curve {
    Pose getPose(double t);

    double length();
}
