// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of the FTC SDK 11.0 (org.firstinspires.ftc:RobotCore 11.0.0; javadoc at
// javadoc.io/doc/org.firstinspires.ftc/RobotCore). Not the SDK: only what the exports call.
package com.qualcomm.robotcore.util;

public class ElapsedTime {
    public ElapsedTime() {
    }

    public void reset() {
    }

    public double seconds() {
        return 0.0;
    }

    public double milliseconds() {
        return 0.0;
    }
}
