// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of Pedro Pathing 2.1.1 (com.pedropathing:core and :ftc 2.1.1; Pedro-Pathing/PedroPathing tag
// v2.1.1, core/src/main/java/com/pedropathing/). Not the library: only what the exports call.
// turnTo(double) is left out on purpose: 2.1.1's adds the unsigned smallest difference to the heading,
// so it turns counter-clockwise whichever way the target lies; an export that called it fails here.
package com.pedropathing.follower;

import com.pedropathing.drivetrain.Drivetrain;
import com.pedropathing.geometry.Pose;
import com.pedropathing.paths.PathBuilder;
import com.pedropathing.paths.PathChain;

public class Follower {
    public void setStartingPose(Pose pose) {
    }

    public void setPose(Pose pose) {
    }

    public Pose getPose() {
        return new Pose();
    }

    public void setMaxPower(double set) {
    }

    public void holdPoint(Pose pose) {
    }

    public void followPath(PathChain pathChain, boolean holdEnd) {
    }

    public void followPath(PathChain pathChain) {
    }

    public void followPath(PathChain pathChain, double maxPower, boolean holdEnd) {
    }

    public void update() {
    }

    public void breakFollowing() {
    }

    public boolean isBusy() {
        return false;
    }

    public PathBuilder pathBuilder() {
        return new PathBuilder();
    }

    public void turn(double radians, boolean counterClockwise) {
    }

    public void turn(double radians) {
    }

    public boolean isTurning() {
        return false;
    }

    public Drivetrain getDrivetrain() {
        return null;
    }
}
