"""Export a planned routine as Java for RoadRunner 1.0 (the road-runner-quickstart's ``MecanumDrive``).

Frame: RoadRunner works in the FTC field frame, inches and radians, as this package does, so poses are
printed as they are (headings wrapped to (-pi, pi]; RoadRunner's ``Rotation2d`` has no turn count).
Numbers are printed with ``repr``, so they parse back to the same double.

Two forms (``form=``):

- ``"builder"``: ``build(MecanumDrive drive)`` returns ``drive.actionBuilder(start).….build()``, one
  builder call per leg. A straight leg -> ``strafeToLinearHeading(Vector2d, heading)``
  (``strafeToSplineHeading`` for a spline-heading leg); a curved leg -> ``setTangent(start tangent)``,
  then per waypoint ``splineToLinearHeading(Pose2d, end tangent)`` (``splineToSplineHeading``,
  ``splineToConstantHeading``, ``splineTo`` for tangent heading); a turn in place -> ``turnTo``; a wait
  -> ``waitSeconds``; a shot's feed -> ``stopAndAdd(new SleepAction(t))``, a placeholder for the
  shooter action (its comment names the flywheel ticks/s and the artifacts); an intake leg starts with
  a placeholder for the intake, ``afterDisp(0.0, new InstantAction(...))`` (a marker: the trajectory
  goes on) where the plan runs into the row at speed, ``stopAndAdd(...)`` where it starts from rest,
  and is capped by
  ``new MinVelConstraint(drive.defaultVelConstraint, new TranslationalVelConstraint(v))`` (the min keeps
  the wheel and angular limits that a bare ``TranslationalVelConstraint`` would drop). Speed caps are
  known only from a :class:`~basebot_plan.routines.records.RoutinePlan` (intake legs, ``DriveTo`` with
  ``speed_in_per_s``); a bare trajectory carries none. Where the plan runs on at speed from one leg to
  the next (docs/design.md §10) the calls say so, and both use one direction of travel at the joint, so
  that RoadRunner keeps one path there (it starts a new one, stopping, where the tangent jumps; a
  comment says where it still does). RoadRunner re-times the path with its own
  profile (and its splines between the waypoints are its own quintic Hermite curves), so timing, and
  on curves the shape between waypoints, differ from the plan's.
- ``"sampled"``: the plan's own timing. The class holds :func:`~basebot_plan.outputs.table.sample_table`'s
  time, field pose, field velocity and field acceleration (what ``Pose2dDual<Time>`` needs: RoadRunner's
  controller derives the robot-frame acceleration from it) and ``follow(drive)`` returns an ``Action``
  whose ``run()`` interpolates the sample at the elapsed time linearly and drives it as the quickstart's
  ``FollowTrajectoryAction`` does (``HolonomicController.compute``, ``kinematics.inverse``,
  ``MotorFeedforward.compute`` per wheel / battery voltage). The data are a ``String[]`` of
  comma-separated decimals, each chunk under Java's 65535-byte limit on a string constant, parsed once
  at class load: as ``double[]`` initialisers they would exceed the 64 KB limit on ``<clinit>`` (about 8
  bytes of bytecode per element) and the 65535-entry constant pool (two entries per double) within a
  few seconds of samples.
"""

from __future__ import annotations

import math
import os

import numpy as np

from .._checks import in_range
from .._files import check_path, write_atomic
from ..errors import ParameterError
from ..geometry import wrap_angle_float
from ..motion.moves import RuckigSegment
from ..motion.optimal_segment import OptimalSegment
from ..motion.paths import Constant, GeometricPath, Linear, Spline, Tangent
from ..motion.timing import PathSegment
from ..motion.trajectory import Trajectory
from ..outputs.table import PERIOD_RANGE_S, sample_table
from ..routines.records import RoutinePlan
from .java import (
    STILL_TOL,
    PlanPart,
    class_name_for_file,
    end_speeds,
    free_path_knots,
    java_class_name,
    java_comment,
    note,
    parts_of_segments,
    plan_and_trajectory,
    runs_on,
    segment_still,
    segment_straight,
    within_chord,
)

FORMS = ("builder", "sampled")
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


def export_roadrunner(
    plan_or_trajectory: RoutinePlan | Trajectory,
    path: str | os.PathLike | None = None,
    *,
    form: str = "builder",
    class_name: str | None = None,
    period_s: float = 0.01,
) -> str:
    """Java source for RoadRunner 1.0 that drives ``plan_or_trajectory`` (module docstring).

    Args:
        plan_or_trajectory: a :class:`~basebot_plan.routines.records.RoutinePlan` (its shots, intakes and
            speed caps become placeholders, comments and velocity constraints) or a
            :class:`~basebot_plan.motion.trajectory.Trajectory`.
        path: when given, the .java file to write atomically (``_files.write_atomic``); its folder must
            exist.
        form: ``"builder"`` (a ``TrajectoryActionBuilder`` chain, re-timed by RoadRunner) or
            ``"sampled"`` (the plan's samples replayed with the quickstart's controller).
        class_name: the Java class's name (a Java identifier, not a keyword; the file name should match);
            by default the file's name (``MyAuto.java`` holds ``MyAuto``; a file name that is not a Java
            class name is a ParameterError suggesting one), ``BasebotAuto`` without a file.
        period_s: the sampled form's sample period (s), in ``export_table.PERIOD_RANGE_S``; unused by
            the builder form.

    Returns:
        The Java source.

    Raises:
        ParameterError: a bad argument, a segment the builder cannot express (a curved move that is not
            a path), or a file that cannot be written.
    """
    if class_name is None:
        class_name = "BasebotAuto" if path is None else class_name_for_file(check_path(path, "path"))
    class_name = java_class_name(class_name)
    if form not in FORMS:
        raise ParameterError(f"form must be one of {list(FORMS)}, got {form!r}")
    period_s = in_range(period_s, "period_s", *PERIOD_RANGE_S, "s")
    plan, trajectory = plan_and_trajectory(plan_or_trajectory)
    target = None if path is None else check_path(path, "path")
    if form == "builder":
        source = _builder_java(trajectory, plan, class_name)
    else:
        source = _sampled_java(plan_or_trajectory, trajectory, plan, class_name, period_s)
    if target is not None:
        write_atomic(target, lambda handle: handle.write(source.encode("utf-8")))
    return source


# --- shared -----------------------------------------------------------------------------------------


def _num(value: float) -> str:
    return repr(float(value))


def _angle(heading_rad: float) -> str:
    return _num(wrap_angle_float(heading_rad))


def _title(plan: RoutinePlan | None) -> str:
    return java_comment(plan.routine.name) if plan is not None else "a trajectory"


# --- what the routine is doing ----------------------------------------------------------------------


# --- builder form -----------------------------------------------------------------------------------


def _builder_java(trajectory: Trajectory, plan: RoutinePlan | None, class_name: str) -> str:
    calls: list[str] = []
    used: set[str] = {"Action", "Pose2d"}
    shots = {shot.index: shot for shot in plan.shots} if plan is not None else {}
    parts = parts_of_segments(plan)
    joints = _joint_tangents(trajectory.segments)
    for i, segment in enumerate(trajectory.segments):
        where = parts.get(id(segment))
        pose0, pose1 = (segment.sample_field(np.array([t]))[0][0] for t in (0.0, segment.duration))
        cap = None if where is None else where.speed_cap_in_per_s
        constraint = ""
        if cap is not None:
            constraint = (
                f", new MinVelConstraint(Arrays.asList(drive.defaultVelConstraint, "
                f"new TranslationalVelConstraint({_num(cap)})))"
            )
            used |= {"MinVelConstraint", "TranslationalVelConstraint", "java.util.Arrays"}
        if where is not None and where.part == "intake":
            calls += _intake_calls(where, cap, i in joints, used)
        if i in joints:
            speed = end_speeds(segment)[0]
            calls.append(f"// runs on at {speed:.1f} in/s from the call before: the plan does not stop here")
        if isinstance(segment, PathSegment):
            calls.append(f"// leg{note(where)}: {segment.duration:.3f} s in the plan")
            s0, s1 = float(segment.s_grid_in[0]), float(segment.s_grid_in[-1])
            calls += _path_calls(segment.path, s0, s1, constraint, used, joints.get(i), joints.get(i + 1))
        elif isinstance(segment, OptimalSegment):
            calls.append(f"// free path (optimize_path){note(where)}: {segment.duration:.3f} s in the plan")
            calls += _free_path_calls(segment, constraint, used)
        elif segment_still(segment, pose0):
            calls.append(_hold_call(segment.duration, pose0, pose1, where, shots, used))
        elif isinstance(segment, RuckigSegment) and segment_straight(segment, pose0, pose1):
            calls.append(f"// straight move{note(where)}: {segment.duration:.3f} s in the plan")
            calls.append(_strafe_call(pose1, Linear(), constraint, used))
        else:
            raise ParameterError(
                f"segment {trajectory.segments.index(segment)} ({type(segment).__name__}) moves along a "
                "curve that is not a path: only paths, straight moves, turns in place and holds can be "
                "exported"
            )
    start = trajectory.start_pose_field
    imports = sorted(f"com.acmerobotics.roadrunner.{n}" for n in used if "." not in n)
    imports += sorted(n for n in used if "." in n)
    out = [f"import {name};" for name in imports]
    out += [
        "",
        "/**",
        f" * Generated by basebot_plan.robot_code.roadrunner from {_title(plan)}.",
        " * RoadRunner 1.0, FTC field frame (inches, radians). RoadRunner re-times this path with its",
        " * own profile (wheel, angular and tangential-acceleration limits) and may stop wherever the",
        " * heading rate jumps between legs, so the timing will differ from the plan's; export",
        f' * form="sampled" to replay the planned timing exactly. Planned: {trajectory.duration:.3f} s.',
        " */",
        f"public class {class_name} {{",
        f"    public static final Pose2d START_POSE = new Pose2d({_num(start[0])}, {_num(start[1])}, "
        f"{_angle(start[2])});",
        "",
        "    /** The routine as one Action; construct the drive at START_POSE. */",
        "    public static Action build(MecanumDrive drive) {",
        "        return drive.actionBuilder(START_POSE)",
        *("                " + call for call in calls),
        "                .build();",
        "    }",
        "}",
        "",
    ]
    return "\n".join(out)


def _intake_calls(where: PlanPart, cap: float | None, joined: bool, used: set[str]) -> list[str]:
    """The intake's placeholder before its pass: ``afterDisp(0, ...)`` where the plan runs into the row
    at speed (a marker: the trajectory goes on), ``stopAndAdd`` where it starts the pass from rest."""
    used.add("InstantAction")
    action = "new InstantAction(() -> { /* TODO: start your intake */ })"
    return [
        f"// action {where.index}, {java_comment(where.label)}: start the intake, drive through the "
        f"row at {cap if cap is not None else 'full'} in/s",
        f".afterDisp(0.0, {action})" if joined else f".stopAndAdd({action})",
    ]


def _joint_tangents(segments) -> dict[int, float]:
    """``{i: tangent}`` for every path segment i the plan runs on into from path segment i - 1: the one
    direction of travel (rad) both builder calls use there, so that RoadRunner's path is tangent-continuous
    (it starts a new path, and stops, where the tangent jumps by more than 1e-6 rad). A straight side's
    chord fixes it (a strafe's direction is its chord); else the path's own tangent at the joint."""
    out = {}
    for i in range(1, len(segments)):
        a, b = segments[i - 1], segments[i]
        if not (isinstance(a, PathSegment) and isinstance(b, PathSegment) and runs_on(a, b)):
            continue
        for seg in (b, a):
            s0, s1 = float(seg.s_grid_in[0]), float(seg.s_grid_in[-1])
            ends = seg.path.eval(np.array([s0, s1]))
            if _path_straight(seg.path, s0, s1, ends):
                out[i] = math.atan2(ends[1, 1] - ends[0, 1], ends[1, 0] - ends[0, 0])
                break
        else:
            s = float(b.s_grid_in[0])
            out[i] = math.atan2(*b.path.deriv(np.array([s]), 1)[0, 1::-1])
    return out


def _hold_call(
    duration_s: float,
    pose0: np.ndarray,
    pose1: np.ndarray,
    where: PlanPart | None,
    shots: dict,
    used: set[str],
) -> str:
    if abs(pose1[2] - pose0[2]) > STILL_TOL:
        return f".turnTo({_angle(pose1[2])}) // turn in place{note(where)}, {duration_s:.3f} s in the plan"
    shot = shots.get(where.index) if where is not None else None
    if shot is not None and where.part == "feed":
        used.add("SleepAction")
        return (
            f".stopAndAdd(new SleepAction({_num(duration_s)})) // TODO: your shooter action: feed "
            f"{shot.balls} artifact(s) at {shot.ticks_per_s:.0f} ticks/s "
            f"(action {where.index}, {java_comment(where.label)})"
        )
    if shot is not None and where.part == "flywheel":
        return (
            f".waitSeconds({_num(duration_s)}) // flywheel spin-up to {shot.ticks_per_s:.0f} ticks/s "
            f"(action {where.index}, {java_comment(where.label)})"
        )
    return f".waitSeconds({_num(duration_s)}) // wait{note(where)}"


def _strafe_call(pose: np.ndarray, mode: object, constraint: str, used: set[str]) -> str:
    used.add("Vector2d")
    kind = "strafeToSplineHeading" if isinstance(mode, Spline) else "strafeToLinearHeading"
    return f".{kind}(new Vector2d({_num(pose[0])}, {_num(pose[1])}), {_angle(pose[2])}{constraint})"


def _path_calls(
    path: GeometricPath,
    s0: float,
    s1: float,
    constraint: str,
    used: set[str],
    start_tangent: float | None = None,
    end_tangent: float | None = None,
) -> list[str]:
    """Builder calls for the path on [s0, s1]: one strafe per waypoint segment when straight, else a
    ``setTangent`` and one ``splineTo*`` per waypoint segment, ending at its waypoint's pose.
    ``start_tangent``, ``end_tangent``: the direction of travel to use at a joint the plan runs through at
    speed (:func:`_joint_tangents`), in place of the path's own there."""
    cuts = path.knots_s[(path.knots_s > s0 + 1e-9) & (path.knots_s < s1 - 1e-9)]
    edges = np.concatenate([[s0], cuts, [s1]])
    poses = path.eval(edges)
    tangents = np.arctan2(*path.deriv(edges, 1)[:, 1::-1].T)
    if start_tangent is not None:
        tangents[0] = start_tangent
    if end_tangent is not None:
        tangents[-1] = end_tangent
    modes = [path.modes[int(i)] for i in path.segment_index(0.5 * (edges[:-1] + edges[1:]))]
    if _path_straight(path, s0, s1, poses):
        calls = [_strafe_call(p, m, constraint, used) for p, m in zip(poses[1:], modes, strict=True)]
        chord = math.atan2(poses[-1, 1] - poses[0, 1], poses[-1, 0] - poses[0, 0])
        if end_tangent is not None and abs(wrap_angle_float(end_tangent - chord)) > 1e-6:
            calls.append(
                "// RoadRunner stops here: the next call leaves in another direction (the plan does not)"
            )
    else:
        used.add("Vector2d")
        calls = [f".setTangent({_angle(tangents[0])})"]
        for pose, tangent, mode in zip(poses[1:], tangents[1:], modes, strict=True):
            vector = f"new Vector2d({_num(pose[0])}, {_num(pose[1])})"
            full = f"new Pose2d({_num(pose[0])}, {_num(pose[1])}, {_angle(pose[2])})"
            if isinstance(mode, Linear):
                call = f".splineToLinearHeading({full}, {_angle(tangent)}{constraint})"
            elif isinstance(mode, Constant):
                call = f".splineToConstantHeading({vector}, {_angle(tangent)}{constraint})"
            elif isinstance(mode, Tangent) and abs(mode.offset_rad) < 1e-12 and path.blend_in == 0.0:
                call = f".splineTo({vector}, {_angle(tangent)}{constraint})"
            else:
                call = f".splineToSplineHeading({full}, {_angle(tangent)}{constraint})"
                if not isinstance(mode, Spline):
                    calls.append(f"// the plan's {type(mode).__name__} heading, as a spline through its ends")
            calls.append(call)
    turns = np.abs(np.diff(poses[:, 2]))
    if np.any(turns > math.pi):
        calls.insert(0, "// the plan turns more than 180 deg here; RoadRunner turns the shorter way")
    return calls


def _free_path_calls(segment: OptimalSegment, constraint: str, used: set[str]) -> list[str]:
    """A free path as a ``setTangent`` and one ``splineToSplineHeading`` per knot about an inch apart,
    with the direction of travel there (:func:`~._java_export.free_path_knots`): RoadRunner's spline
    through the optimiser's knots, re-timed by RoadRunner."""
    poses, tangents = free_path_knots(segment)
    calls = [f".setTangent({_angle(tangents[0])})"]
    for pose, tangent in zip(poses[1:], tangents[1:], strict=True):
        full = f"new Pose2d({_num(pose[0])}, {_num(pose[1])}, {_angle(pose[2])})"
        calls.append(f".splineToSplineHeading({full}, {_angle(tangent)}{constraint})")
    return calls


def _path_straight(path: GeometricPath, s0: float, s1: float, ends: np.ndarray) -> bool:
    points = path.eval(np.linspace(s0, s1, 65))[:, :2]
    return within_chord(points, ends[0, :2], ends[-1, :2])


# --- sampled form -----------------------------------------------------------------------------------

_SAMPLED_IMPORTS = (
    "androidx.annotation.NonNull",
    "com.acmerobotics.dashboard.telemetry.TelemetryPacket",
    "com.acmerobotics.roadrunner.Action",
    "com.acmerobotics.roadrunner.Actions",
    "com.acmerobotics.roadrunner.DualNum",
    "com.acmerobotics.roadrunner.HolonomicController",
    "com.acmerobotics.roadrunner.MecanumKinematics",
    "com.acmerobotics.roadrunner.MotorFeedforward",
    "com.acmerobotics.roadrunner.Pose2d",
    "com.acmerobotics.roadrunner.Pose2dDual",
    "com.acmerobotics.roadrunner.PoseVelocity2d",
    "com.acmerobotics.roadrunner.PoseVelocity2dDual",
    "com.acmerobotics.roadrunner.Time",
)

_SAMPLED_BODY = """\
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
        int lo = 0, hi = N - 1;
        while (hi - lo > 1) {
            int mid = (lo + hi) >>> 1;
            if (T_S[mid] <= t) { lo = mid; } else { hi = mid; }
        }
        double u = Math.max(0.0, Math.min(1.0, (t - T_S[lo]) / (T_S[lo + 1] - T_S[lo])));
        return new Pose2dDual<>(
                new DualNum<Time>(new double[] {at(X_IN, lo, u), at(VX, lo, u), at(AX, lo, u)}),
                new DualNum<Time>(new double[] {at(Y_IN, lo, u), at(VY, lo, u), at(AY, lo, u)}),
                new DualNum<Time>(new double[] {at(HEADING_RAD, lo, u), at(OMEGA, lo, u), at(ALPHA, lo, u)}));
    }

    /** Replays the plan on the quickstart's drive; construct the drive at START_POSE. */
    public static Action follow(MecanumDrive drive) {
        return new Replay(drive);
    }

    /** The quickstart's FollowTrajectoryAction with the plan's samples in place of a TimeTrajectory. */
    public static final class Replay implements Action {
        private final MecanumDrive drive;
        private double beginTs = -1;

        public Replay(MecanumDrive drive) {
            this.drive = drive;
        }

        @Override
        public boolean run(@NonNull TelemetryPacket p) {
            double t;
            if (beginTs < 0) {
                beginTs = Actions.now();
                t = 0;
            } else {
                t = Actions.now() - beginTs;
            }
            if (t >= DURATION_S) {
                drive.leftFront.setPower(0);
                drive.leftBack.setPower(0);
                drive.rightBack.setPower(0);
                drive.rightFront.setPower(0);
                return false;
            }
            Pose2dDual<Time> txWorldTarget = target(t);
            PoseVelocity2d robotVelRobot = drive.updatePoseEstimate();
            MecanumDrive.Params k = MecanumDrive.PARAMS;
            PoseVelocity2dDual<Time> command = new HolonomicController(
                    k.axialGain, k.lateralGain, k.headingGain,
                    k.axialVelGain, k.lateralVelGain, k.headingVelGain
            ).compute(txWorldTarget, drive.pose, robotVelRobot);
            MecanumKinematics.WheelVelocities<Time> wheelVels = drive.kinematics.inverse(command);
            double voltage = drive.voltageSensor.getVoltage();
            MotorFeedforward feedforward = new MotorFeedforward(k.kS, k.kV / k.inPerTick, k.kA / k.inPerTick);
            drive.leftFront.setPower(feedforward.compute(wheelVels.leftFront) / voltage);
            drive.leftBack.setPower(feedforward.compute(wheelVels.leftBack) / voltage);
            drive.rightBack.setPower(feedforward.compute(wheelVels.rightBack) / voltage);
            drive.rightFront.setPower(feedforward.compute(wheelVels.rightFront) / voltage);
            p.put("t", t);
            return true;
        }
    }
}
"""

_JAVA_ARRAYS = ("T_S", "X_IN", "Y_IN", "HEADING_RAD", "VX", "VY", "OMEGA", "AX", "AY", "ALPHA")


def _sampled_java(
    plan_or_trajectory: RoutinePlan | Trajectory,
    trajectory: Trajectory,
    plan: RoutinePlan | None,
    class_name: str,
    period_s: float,
) -> str:
    table = sample_table(plan_or_trajectory, period_s=period_s)
    data = np.stack([table.columns[name] for name in SAMPLED_COLUMNS], axis=1)
    text = ",".join(map(repr, data.ravel().tolist()))
    chunks = []
    while text:
        cut = len(text) if len(text) <= CHUNK_CHARS else text.rindex(",", 0, CHUNK_CHARS) + 1
        chunks.append(text[:cut])
        text = text[cut:]
    start = data[0, 1:4]
    out = [f"import {name};" for name in _SAMPLED_IMPORTS]
    out += [
        "",
        "/**",
        f' * Generated by basebot_plan.robot_code.roadrunner (form="sampled") from {_title(plan)}.',
        " * Replays the planned timing exactly: run() interpolates the plan's samples at the elapsed",
        " * time and drives them with the quickstart's HolonomicController and MotorFeedforward, as",
        " * FollowTrajectoryAction does. FTC field frame, inches, radians, seconds; velocities and",
        f" * accelerations in the field frame. {data.shape[0]} samples every {period_s:g} s. DATA holds",
        " * the rows (t, x, y, heading, vx, vy, omega, ax, ay, alpha) as comma-separated decimals in",
        " * string chunks under Java's 64 KB constant limit,",
        " * parsed once when the class loads (double[] initialisers would overflow the 64 KB method limit).",
        " */",
        f"public class {class_name} {{",
        f"    public static final int N = {data.shape[0]};",
        f"    public static final int COLUMNS = {len(SAMPLED_COLUMNS)};",
        f"    public static final double DURATION_S = {_num(data[-1, 0])};",
        f"    public static final Pose2d START_POSE = new Pose2d({_num(start[0])}, {_num(start[1])}, "
        f"{_num(start[2])});",
        "    private static final String[] DATA = {",
        *(f'        "{chunk}",' for chunk in chunks),
        "    };",
        '    private static final String[] CELLS = String.join("", DATA).split(",");',
        *(f"    public static final double[] {name} = column({k});" for k, name in enumerate(_JAVA_ARRAYS)),
        "",
    ]
    return "\n".join(out) + _SAMPLED_BODY
