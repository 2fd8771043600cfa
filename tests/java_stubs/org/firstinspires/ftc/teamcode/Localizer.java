// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// road-runner-quickstart as of its SDK 11.0 merge (acmerobotics/road-runner-quickstart commit 08f08988,
// September 2025; TeamCode/src/main/java/org/firstinspires/ftc/teamcode/). A team's TeamCode holds
// the real class; this keeps only the public members the exports use.
package org.firstinspires.ftc.teamcode;

import com.acmerobotics.roadrunner.Pose2d;
import com.acmerobotics.roadrunner.PoseVelocity2d;

public interface Localizer {
    void setPose(Pose2d pose);

    Pose2d getPose();

    PoseVelocity2d update();
}
