// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// road-runner-quickstart as of its SDK 11.0 merge (acmerobotics/road-runner-quickstart commit 08f08988,
// September 2025; TeamCode/src/main/java/org/firstinspires/ftc/teamcode/). A team's TeamCode holds
// the real class; this keeps only the public members the exports use.
package org.firstinspires.ftc.teamcode.messages;

import com.acmerobotics.roadrunner.Pose2d;

public final class PoseMessage {
    public long timestamp;
    public double x;
    public double y;
    public double heading;

    public PoseMessage(Pose2d pose) {
    }
}
