// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of the FTC SDK 11.0 (org.firstinspires.ftc:RobotCore 11.0.0; javadoc at
// javadoc.io/doc/org.firstinspires.ftc/RobotCore). Not the SDK: only what the exports call.
package com.qualcomm.robotcore.eventloop.opmode;

public abstract class LinearOpMode extends OpMode {
    public abstract void runOpMode() throws InterruptedException;

    public void waitForStart() {
    }

    public final boolean opModeIsActive() {
        return false;
    }

    public final boolean opModeInInit() {
        return false;
    }

    public final boolean isStarted() {
        return false;
    }

    public final boolean isStopRequested() {
        return false;
    }

    public final void idle() {
    }

    public final void sleep(long milliseconds) {
    }

    @Override
    public final void init() {
    }

    @Override
    public final void loop() {
    }
}
