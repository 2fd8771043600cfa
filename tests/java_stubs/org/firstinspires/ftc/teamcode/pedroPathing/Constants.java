// Signature stub (declarations only, trivial bodies) written for basebot-plan's compile test from the
// Pedro Pathing quickstart (Pedro-Pathing/Quickstart commit 4d160dae, May 2026, com.pedropathing:ftc 2.1.2;
// TeamCode/src/main/java/org/firstinspires/ftc/teamcode/pedroPathing/Constants.java). A team's
// TeamCode holds the real class, with its tuned constants.
package org.firstinspires.ftc.teamcode.pedroPathing;

import com.pedropathing.follower.Follower;
import com.qualcomm.robotcore.hardware.HardwareMap;

public class Constants {
    public static Follower createFollower(HardwareMap hardwareMap) {
        return null;
    }
}
