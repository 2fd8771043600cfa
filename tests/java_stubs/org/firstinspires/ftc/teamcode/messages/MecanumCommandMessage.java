// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// road-runner-quickstart as of its SDK 11.0 merge (acmerobotics/road-runner-quickstart commit 08f08988,
// September 2025; TeamCode/src/main/java/org/firstinspires/ftc/teamcode/). A team's TeamCode holds
// the real class; this keeps only the public members the exports use.
package org.firstinspires.ftc.teamcode.messages;

public final class MecanumCommandMessage {
    public long timestamp;
    public double voltage;
    public double leftFrontPower;
    public double leftBackPower;
    public double rightBackPower;
    public double rightFrontPower;

    public MecanumCommandMessage(double voltage, double leftFrontPower, double leftBackPower,
            double rightBackPower, double rightFrontPower) {
    }
}
