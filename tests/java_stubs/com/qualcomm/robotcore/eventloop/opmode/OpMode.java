// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// public API of the FTC SDK 11.0 (org.firstinspires.ftc:RobotCore 11.0.0; javadoc at
// javadoc.io/doc/org.firstinspires.ftc/RobotCore). Not the SDK: only what the exports call.
package com.qualcomm.robotcore.eventloop.opmode;

import com.qualcomm.robotcore.hardware.HardwareMap;
import org.firstinspires.ftc.robotcore.external.Telemetry;

public abstract class OpMode {
    public HardwareMap hardwareMap;
    public Telemetry telemetry;

    public abstract void init();

    public void init_loop() {
    }

    public void start() {
    }

    public abstract void loop();

    public void stop() {
    }

    public double getRuntime() {
        return 0.0;
    }

    public void resetRuntime() {
    }
}
