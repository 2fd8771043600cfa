"""The RoadRunner export's sampled form: a ``LinearOpMode`` that replays the plan's own timing on the
quickstart's ``MecanumDrive``, calls the hooks at their planned times and logs every loop.

The class holds :func:`~basebot_plan.outputs.table.sample_table`'s time, field pose, field velocity and
field acceleration (what ``Pose2dDual<Time>`` needs: RoadRunner's controller derives the robot-frame
acceleration from it); ``follow(drive)`` returns an ``Action`` whose ``run()`` interpolates the sample at
the elapsed time linearly and drives it as the quickstart's ``FollowTrajectoryAction`` does
(``HolonomicController.compute`` against ``drive.localizer.getPose()``, ``kinematics.inverse``,
``MotorFeedforward.compute`` per wheel / battery voltage). The data are a ``String[]`` of comma-separated
decimals, each chunk under Java's 65535-byte limit on a string constant, parsed once at class load: as
``double[]`` initialisers they would exceed the 64 KB limit on ``<clinit>`` (about 8 bytes of bytecode
per element) and the 65535-entry constant pool (two entries per double) within a few seconds of samples.

Events (:mod:`.events`): ``EVENT_T_S`` holds their planned times in order and ``runEvent(i)`` calls
event i's hook; ``run()`` calls every event whose time has come (those left at the end, when it ends).

The log (docs/robot_code.md). Every loop writes, through road-runner-ftc's ``FlightRecorder`` and the
quickstart's message classes, in this order: ``TARGET_POSE`` (``PoseMessage``: timestamp, x, y, heading
of the interpolated target), then ``drive.updatePoseEstimate()`` (whose localizer writes its inputs,
``TWO_DEAD_WHEEL_INPUTS`` for the two-dead-wheel localizer), ``ESTIMATED_POSE`` (``PoseMessage`` of
``drive.localizer.getPose()``) and ``MECANUM_COMMAND`` (``MecanumCommandMessage``: voltage and the four
powers before ``setPower`` clips them). These are the quickstart's own channels, written every loop
instead of once per 50 ms, so :mod:`basebot_plan.drive.drive_log`, ``ReplayDrive.from_file``,
:func:`~basebot_plan.drive.replay.replay_localization` and ``basebot-plan tune kA`` read the file as it
comes off the robot (``/sdcard/FIRST/RoadRunner/logs``). The quickstart's ``updatePoseEstimate`` adds its
own ``ESTIMATED_POSE`` once per 50 ms: the same pose, in the same loop.
"""

from __future__ import annotations

import numpy as np

from ..outputs.table import sample_table
from ..routines.records import RoutinePlan
from .events import robot_events
from .java import TARGET_ROADRUNNER, event_members, file_header, hooks_block, java_double

SAMPLED_COLUMNS = (
    "t_s",
    "x_in",
    "y_in",
    "heading_rad",
    "vx_field_in_per_s",
    "vy_field_in_per_s",
    "omega_field_rad_per_s",
    "ax_field_in_per_s2",
    "ay_field_in_per_s2",
    "alpha_field_rad_per_s2",
)
"""The sample_table columns the sampled form holds, in the order of its ``DATA`` rows."""

CHUNK_CHARS = 60_000
"""Largest string constant the sampled form writes (ASCII, under Java's 65535-byte limit)."""

LOG_CHANNELS = ("TARGET_POSE", "ESTIMATED_POSE", "MECANUM_COMMAND")
"""The FlightRecorder channels the sampled form writes every loop, in the order it writes them."""

_IMPORTS = (
    "androidx.annotation.NonNull",
    "com.acmerobotics.dashboard.telemetry.TelemetryPacket",
    "com.acmerobotics.roadrunner.Action",
    "com.acmerobotics.roadrunner.DualNum",
    "com.acmerobotics.roadrunner.HolonomicController",
    "com.acmerobotics.roadrunner.MecanumKinematics",
    "com.acmerobotics.roadrunner.MotorFeedforward",
    "com.acmerobotics.roadrunner.Pose2d",
    "com.acmerobotics.roadrunner.Pose2dDual",
    "com.acmerobotics.roadrunner.PoseVelocity2d",
    "com.acmerobotics.roadrunner.PoseVelocity2dDual",
    "com.acmerobotics.roadrunner.Time",
    "com.acmerobotics.roadrunner.Vector2d",
    "com.acmerobotics.roadrunner.ftc.Actions",
    "com.acmerobotics.roadrunner.ftc.FlightRecorder",
    "com.qualcomm.robotcore.eventloop.opmode.Autonomous",
    "com.qualcomm.robotcore.eventloop.opmode.LinearOpMode",
    "org.firstinspires.ftc.teamcode.MecanumDrive",
    "org.firstinspires.ftc.teamcode.messages.MecanumCommandMessage",
    "org.firstinspires.ftc.teamcode.messages.PoseMessage",
)

_ARRAYS = ("T_S", "X_IN", "Y_IN", "HEADING_RAD", "VX", "VY", "OMEGA", "AX", "AY", "ALPHA")

_BODY = """\
    @Override
    public void runOpMode() throws InterruptedException {
        MecanumDrive drive = new MecanumDrive(hardwareMap, START_POSE);
        Action routine = follow(drive);
        waitForStart();
        if (isStopRequested()) {
            return;
        }
        Actions.runBlocking(routine);
    }

    private static double[] column(int k) {
        double[] out = new double[N];
        for (int i = 0; i < N; i++) {
            out[i] = Double.parseDouble(CELLS[i * COLUMNS + k]);
        }
        return out;
    }

    /** The sample value of column c at index i + fraction u (linear interpolation). */
    private static double at(double[] c, int i, double u) {
        return c[i] + u * (c[i + 1] - c[i]);
    }

    /** The planned pose at time t (s) with its first two time derivatives, as TimeTrajectory.get(t). */
    public static Pose2dDual<Time> target(double t) {
        int lo = 0;
        int hi = N - 1;
        while (hi - lo > 1) {
            int mid = (lo + hi) >>> 1;
            if (T_S[mid] <= t) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        double u = Math.max(0.0, Math.min(1.0, (t - T_S[lo]) / (T_S[lo + 1] - T_S[lo])));
        return new Pose2dDual<>(
                new DualNum<Time>(new double[] {at(X_IN, lo, u), at(VX, lo, u), at(AX, lo, u)}),
                new DualNum<Time>(new double[] {at(Y_IN, lo, u), at(VY, lo, u), at(AY, lo, u)}),
                new DualNum<Time>(new double[] {at(HEADING_RAD, lo, u), at(OMEGA, lo, u), at(ALPHA, lo, u)}));
    }

    /** Replays the plan on the quickstart's drive (made at START_POSE), calling the hooks on time. */
    public Action follow(MecanumDrive drive) {
        return new Replay(drive);
    }

    /** The quickstart's FollowTrajectoryAction with the plan's samples in place of a TimeTrajectory. */
    public final class Replay implements Action {
        private final MecanumDrive drive;
        private double beginTs = -1;
        private int nextEvent = 0;

        public Replay(MecanumDrive drive) {
            this.drive = drive;
        }

        @Override
        public boolean run(@NonNull TelemetryPacket p) {
            double t;
            if (beginTs < 0) {
                beginTs = System.nanoTime() * 1e-9;
                t = 0;
            } else {
                t = System.nanoTime() * 1e-9 - beginTs;
            }
            while (nextEvent < EVENT_T_S.length && EVENT_T_S[nextEvent] <= t) {
                runEvent(nextEvent);
                nextEvent++;
            }
            if (t >= DURATION_S) {
                drive.setDrivePowers(new PoseVelocity2d(new Vector2d(0.0, 0.0), 0.0));
                return false;
            }
            Pose2dDual<Time> txWorldTarget = target(t);
            FlightRecorder.write("TARGET_POSE", new PoseMessage(txWorldTarget.value()));
            PoseVelocity2d robotVelRobot = drive.updatePoseEstimate();
            Pose2d pose = drive.localizer.getPose();
            FlightRecorder.write("ESTIMATED_POSE", new PoseMessage(pose));
            MecanumDrive.Params k = MecanumDrive.PARAMS;
            PoseVelocity2dDual<Time> command = new HolonomicController(
                    k.axialGain, k.lateralGain, k.headingGain,
                    k.axialVelGain, k.lateralVelGain, k.headingVelGain
            ).compute(txWorldTarget, pose, robotVelRobot);
            MecanumKinematics.WheelVelocities<Time> wheelVels = drive.kinematics.inverse(command);
            double voltage = drive.voltageSensor.getVoltage();
            MotorFeedforward feedforward = new MotorFeedforward(k.kS, k.kV / k.inPerTick, k.kA / k.inPerTick);
            double leftFrontPower = feedforward.compute(wheelVels.leftFront) / voltage;
            double leftBackPower = feedforward.compute(wheelVels.leftBack) / voltage;
            double rightBackPower = feedforward.compute(wheelVels.rightBack) / voltage;
            double rightFrontPower = feedforward.compute(wheelVels.rightFront) / voltage;
            FlightRecorder.write("MECANUM_COMMAND", new MecanumCommandMessage(
                    voltage, leftFrontPower, leftBackPower, rightBackPower, rightFrontPower));
            drive.leftFront.setPower(leftFrontPower);
            drive.leftBack.setPower(leftBackPower);
            drive.rightBack.setPower(rightBackPower);
            drive.rightFront.setPower(rightFrontPower);
            p.put("t", t);
            p.put("x", pose.position.x);
            p.put("y", pose.position.y);
            p.put("xError", txWorldTarget.value().position.x - pose.position.x);
            p.put("yError", txWorldTarget.value().position.y - pose.position.y);
            return true;
        }
    }
"""


def sampled_java(
    plan_or_trajectory,
    plan: RoutinePlan | None,
    class_name: str,
    package: str,
    warnings: list[str],
    period_s: float,
) -> str:
    """The sampled form's source (module docstring); arguments as
    :func:`~basebot_plan.robot_code.roadrunner.export_roadrunner` checked them."""
    table = sample_table(plan_or_trajectory, period_s=period_s)
    data = np.stack([table.columns[name] for name in SAMPLED_COLUMNS], axis=1)
    text = ",".join(map(repr, data.ravel().tolist()))
    chunks = []
    while text:
        cut = len(text) if len(text) <= CHUNK_CHARS else text.rindex(",", 0, CHUNK_CHARS) + 1
        chunks.append(text[:cut])
        text = text[cut:]
    events = robot_events(plan)
    start = data[0, 1:4]
    num = java_double
    out = [f"package {package};", "", *(f"import {name};" for name in _IMPORTS), ""]
    out += file_header(
        'basebot_plan.robot_code.roadrunner, form="sampled"', plan, TARGET_ROADRUNNER, warnings
    )
    out += [
        "",
        "/**",
        " * Replays the planned timing exactly: run() interpolates the plan's samples at the elapsed",
        " * time and drives them with the quickstart's HolonomicController and MotorFeedforward, as",
        " * FollowTrajectoryAction does, calls the hooks at their planned times (EVENT_T_S) and writes",
        " * TARGET_POSE, ESTIMATED_POSE and MECANUM_COMMAND to the FlightRecorder log every loop",
        " * (basebot-plan reads the log back: docs/robot_code.md). FTC field frame, inches, radians,",
        " * seconds; velocities and accelerations in the field frame.",
        f" * {data.shape[0]} samples every {period_s:g} s. DATA holds",
        " * the rows (t, x, y, heading, vx, vy, omega, ax, ay, alpha) as comma-separated decimals in",
        " * string chunks under Java's 64 KB constant limit,",
        " * parsed once when the class loads (double[] initialisers would overflow the 64 KB method limit).",
        " */",
        f'@Autonomous(name = "{class_name}", group = "basebot-plan")',
        f"public class {class_name} extends LinearOpMode {{",
        f"    public static final int N = {data.shape[0]};",
        f"    public static final int COLUMNS = {len(SAMPLED_COLUMNS)};",
        f"    public static final double DURATION_S = {num(data[-1, 0])};",
        f"    public static final Pose2d START_POSE = new Pose2d({num(start[0])}, {num(start[1])}, "
        f"{num(start[2])});",
        "    private static final String[] DATA = {",
        *(f'        "{chunk}",' for chunk in chunks),
        "    };",
        '    private static final String[] CELLS = String.join("", DATA).split(",");',
        *(f"    public static final double[] {name} = column({k});" for k, name in enumerate(_ARRAYS)),
        "",
        _BODY,
        *event_members(events),
        "",
        hooks_block().rstrip("\n"),
        "}",
        "",
    ]
    return "\n".join(out)
