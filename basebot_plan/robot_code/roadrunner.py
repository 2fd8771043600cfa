"""Export a planned routine as a RoadRunner 1.0 autonomous OpMode (the road-runner-quickstart's
``MecanumDrive``).

Frame: RoadRunner works in the FTC field frame, inches and radians, as this package does, so poses are
printed as they are (headings wrapped to (-pi, pi]; RoadRunner's ``Rotation2d`` has no turn count).
Numbers are printed with ``repr``, so they parse back to the same double.

Two forms (``form=``), each a ``LinearOpMode`` that makes the drive at START_POSE and runs one Action
with ``Actions.runBlocking``:

- ``"builder"``: ``build(drive)`` returns ``drive.actionBuilder(START_POSE).….build()``, one builder
  call per leg. A straight leg -> ``strafeToLinearHeading(Vector2d, heading)`` (``strafeToSplineHeading``
  for a spline-heading leg); a curved leg -> ``setTangent(start tangent)``, then per waypoint
  ``splineToLinearHeading(Pose2d, end tangent)`` (``splineToSplineHeading``, ``splineToConstantHeading``,
  ``splineTo`` for tangent heading); a turn in place -> ``turnTo``, or ``turn(delta)`` for a turn of pi
  or more (``turnTo`` takes the shorter way); a hold -> ``waitSeconds``. RoadRunner interpolates a
  heading the shorter way too, so a leg that turns by pi or more gets a waypoint half way (from the
  plan's path). The routine's events (:mod:`.events`) call the hooks of the marked block as
  ``InstantAction`` s: ``afterDisp(0.0, ...)`` (a marker: the trajectory goes on) where the plan runs
  through the moment at speed, ``afterDisp(ds, ...)`` before a leg for one inside it (a volley on the
  move: ``ds`` the plan's distance into the leg), ``stopAndAdd(...)`` where the robot stands. A straight
  move that turns by pi or more is split into equal steps that each turn by less. A capped leg (an intake
  pass, a gate's collecting pass, a ``DriveTo`` with ``speed_in_per_s``) carries
  ``new MinVelConstraint(Arrays.asList(drive.defaultVelConstraint, new TranslationalVelConstraint(v)))``
  (the min keeps the wheel and angular limits that a bare ``TranslationalVelConstraint`` would drop).
  Where the plan runs on at speed from one leg to the next (docs/design.md §10) the calls say so, and
  both use one direction of travel at the joint, so that RoadRunner keeps one path there (it starts a
  new one, stopping, where the tangent jumps; a comment says where it still does). RoadRunner re-times
  the path with its own profile, so its timing differs from the plan's; its splines between calls are
  its own quintic Hermite curves, so a curved leg at constant heading or heading along the path gets a
  call half way wherever RoadRunner's spline would pass more than 0.25 in from the plan's path
  (:func:`_following_edges`). On spline- and linear-heading legs RoadRunner's own heading rules make
  extra calls worse, so there its curve may leave the plan's (4.75 in after a row's exit on the default
  routine, read back by ``basebot-plan import``, which also shows RoadRunner asking for 37x its angular
  acceleration there): the sampled form replays the plan exactly.
- ``"sampled"``: the plan's own timing (:mod:`.roadrunner_sampled`).
"""

from __future__ import annotations

import math
import os
from collections import defaultdict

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
from ..outputs.table import PERIOD_RANGE_S
from ..routines.records import RoutinePlan
from .bezier_fit import bernstein
from .events import RobotEvent, robot_events
from .java import (
    SHORT_WAY_LIMIT_RAD,
    STILL_TOL,
    TARGET_ROADRUNNER,
    PlanPart,
    check_exportable,
    distance_into,
    end_speeds,
    file_header,
    free_path_knots,
    halved_where_turning,
    hooks_block,
    java_angle,
    java_double,
    note,
    parts_of_segments,
    plan_and_trajectory,
    runs_on,
    segment_still,
    segment_straight,
    straight_steps,
    within_chord,
)
from .java_names import DEFAULT_PACKAGE, declared_class_name, java_package
from .roadrunner_sampled import SAMPLED_COLUMNS, sampled_java
from .team_code.curves import hermite_quintic_points

__all__ = ["FORMS", "SAMPLED_COLUMNS", "export_roadrunner"]

FORMS = ("builder", "sampled")
SPLINE_FIT_TOL_IN = 0.25
"""How far RoadRunner's spline between two calls may pass from the plan's path (in) before the builder
form adds a call half way (:func:`_following_edges`)."""
MAX_SPLINE_SPLITS = 6
"""The most times a piece of a curved leg is halved for RoadRunner's spline to follow it."""

_num = java_double
_angle = java_angle


def export_roadrunner(
    plan_or_trajectory: RoutinePlan | Trajectory,
    path: str | os.PathLike | None = None,
    *,
    form: str = "builder",
    class_name: str | None = None,
    package: str = DEFAULT_PACKAGE,
    period_s: float = 0.01,
    allow_infeasible: bool = False,
) -> str:
    """Java source of a RoadRunner 1.0 autonomous OpMode that drives ``plan_or_trajectory`` (module
    docstring).

    Args:
        plan_or_trajectory: a :class:`~basebot_plan.routines.records.RoutinePlan` (its events call the
            hooks, its speed caps become velocity constraints) or a
            :class:`~basebot_plan.motion.trajectory.Trajectory`.
        path: when given, the .java file to write atomically (``_files.write_atomic``); its folder must
            exist.
        form: ``"builder"`` (a ``TrajectoryActionBuilder`` chain, re-timed by RoadRunner) or
            ``"sampled"`` (the plan's samples replayed with the quickstart's controller, logged each loop).
        class_name: the Java class's name (a Java identifier, not a keyword, the file's name where there is
            a file); by default the file's name (``MyAuto.java`` holds ``MyAuto``; a file name that is not
            a Java class name is a ParameterError suggesting one), ``BasebotAuto`` without a file.
        package: the Java package the file declares (TeamCode's by default).
        period_s: the sampled form's sample period (s), in ``export_table.PERIOD_RANGE_S``; unused by
            the builder form.
        allow_infeasible: export a plan that fails its checks (the file's top says so); by default such
            a plan is a ParameterError.

    Returns:
        The Java source.

    Raises:
        ParameterError: a bad argument, an infeasible plan without ``allow_infeasible``, a segment the
            builder cannot express (a curved move that is not a path), or a file that cannot be written.
    """
    class_name = declared_class_name(None if path is None else check_path(path, "path"), class_name)
    package = java_package(package)
    if form not in FORMS:
        raise ParameterError(f"form must be one of {list(FORMS)}, got {form!r}")
    period_s = in_range(period_s, "period_s", *PERIOD_RANGE_S, "s")
    plan, trajectory = plan_and_trajectory(plan_or_trajectory)
    warnings = check_exportable(plan, allow_infeasible)
    target = None if path is None else check_path(path, "path")
    if form == "builder":
        source = _builder_java(trajectory, plan, class_name, package, warnings)
    else:
        source = sampled_java(plan_or_trajectory, plan, class_name, package, warnings, period_s)
    if target is not None:
        write_atomic(target, lambda handle: handle.write(source.encode("utf-8")))
    return source


# --- builder form -----------------------------------------------------------------------------------


def _builder_java(
    trajectory: Trajectory, plan: RoutinePlan | None, class_name: str, package: str, warnings: list[str]
) -> str:
    calls: list[str] = []
    used: set[str] = {"Action", "Pose2d"}
    parts = parts_of_segments(plan)
    joints = _joint_tangents(trajectory.segments)
    events: dict[int, list[RobotEvent]] = defaultdict(list)
    inside: dict[int, list[RobotEvent]] = defaultdict(list)
    for event in robot_events(plan):
        (inside if event.into_s > 0.0 else events)[event.segment].append(event)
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
        calls += _event_calls(events[i], i in joints, used)
        calls += [_marker_call(e, distance_into(segment, e.into_s), used) for e in inside[i]]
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
            calls.append(_hold_call(segment.duration, pose0, pose1, where))
        elif isinstance(segment, RuckigSegment) and segment_straight(segment, pose0, pose1):
            calls.append(f"// straight move{note(where)}: {segment.duration:.3f} s in the plan")
            calls += [_strafe_call(pose, Linear(), constraint, used) for pose in straight_steps(pose0, pose1)]
        else:
            raise ParameterError(
                f"segment {i} ({type(segment).__name__}) moves along a curve that is not a path: only "
                "paths, straight moves, turns in place and holds can be exported"
            )
    calls += _event_calls(events[len(trajectory.segments)], False, used)
    start = trajectory.start_pose_field
    imports = sorted(f"com.acmerobotics.roadrunner.{n}" for n in used if "." not in n)
    imports += [
        "com.acmerobotics.roadrunner.ftc.Actions",
        "com.qualcomm.robotcore.eventloop.opmode.Autonomous",
        "com.qualcomm.robotcore.eventloop.opmode.LinearOpMode",
        "org.firstinspires.ftc.teamcode.MecanumDrive",
        *sorted(n for n in used if "." in n),
    ]
    out = [f"package {package};", "", *(f"import {name};" for name in imports), ""]
    out += file_header("basebot_plan.robot_code.roadrunner", plan, TARGET_ROADRUNNER, warnings)
    out += [
        "",
        "/**",
        " * RoadRunner 1.0, FTC field frame (inches, radians). RoadRunner re-times this path with its",
        " * own profile (wheel, angular and tangential-acceleration limits) and may stop wherever the",
        " * heading rate jumps between legs, so the timing will differ from the plan's; export",
        f' * form="sampled" to replay the planned timing exactly. Planned: {trajectory.duration:.3f} s.',
        " */",
        f'@Autonomous(name = "{class_name}", group = "basebot-plan")',
        f"public class {class_name} extends LinearOpMode {{",
        f"    public static final Pose2d START_POSE = new Pose2d({_num(start[0])}, {_num(start[1])}, "
        f"{_angle(start[2])});",
        "",
        "    @Override",
        "    public void runOpMode() throws InterruptedException {",
        "        MecanumDrive drive = new MecanumDrive(hardwareMap, START_POSE);",
        "        Action routine = build(drive);",
        "        waitForStart();",
        "        if (isStopRequested()) {",
        "            return;",
        "        }",
        "        Actions.runBlocking(routine);",
        "    }",
        "",
        "    /** The routine as one Action: the trajectory, with the hooks' actions at their places. */",
        "    public Action build(MecanumDrive drive) {",
        "        return drive.actionBuilder(START_POSE)",
        *("                " + call for call in calls),
        "                .build();",
        "    }",
        "",
        hooks_block().rstrip("\n"),
        "}",
        "",
    ]
    return "\n".join(out)


def _event_calls(events: list[RobotEvent], moving: bool, used: set[str]) -> list[str]:
    """The hooks' actions at one moment: markers (``afterDisp(0.0, ...)``, the trajectory goes on)
    where the plan runs through it at speed, ``stopAndAdd`` where the robot stands."""
    if events:
        used.add("InstantAction")
    call = ".afterDisp(0.0, " if moving else ".stopAndAdd("
    return [f"{call}new InstantAction(() -> {e.call()})) // {e.comment()}" for e in events]


def _marker_call(event: RobotEvent, ds_in: float, used: set[str]) -> str:
    """A hook's action ``ds_in`` (in) into the next builder call's path: ``afterDisp`` counts from the
    end of the calls before it (road-runner actions 1.0.1, ``DispMarkerFactory``)."""
    used.add("InstantAction")
    return f".afterDisp({_num(ds_in)}, new InstantAction(() -> {event.call()})) // {event.comment()}"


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


def _hold_call(duration_s: float, pose0: np.ndarray, pose1: np.ndarray, where: PlanPart | None) -> str:
    """A turn in place (``turnTo``, or ``turn`` by the plan's angle where that is pi or more: turnTo
    goes the shorter way) or a wait."""
    delta = float(pose1[2] - pose0[2])
    if abs(delta) > STILL_TOL:
        if abs(delta) >= SHORT_WAY_LIMIT_RAD:
            return f".turn({_num(delta)}) // turn in place{note(where)}, the plan's way, {duration_s:.3f} s"
        return f".turnTo({_angle(pose1[2])}) // turn in place{note(where)}, {duration_s:.3f} s in the plan"
    return f".waitSeconds({_num(duration_s)}) // hold{note(where)}"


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
    edges = halved_where_turning(np.concatenate([[s0], cuts, [s1]]), lambda s: path.eval(s)[:, 2])
    straight = _path_straight(path, s0, s1, path.eval(edges))
    if not straight:
        edges = _following_edges(path, edges, start_tangent, end_tangent)
    poses = path.eval(edges)
    tangents = _tangents(path, edges, start_tangent, end_tangent)
    modes = [path.modes[int(i)] for i in path.segment_index(0.5 * (edges[:-1] + edges[1:]))]
    if straight:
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
            elif _along_the_path(mode, path):
                call = f".splineTo({vector}, {_angle(tangent)}{constraint})"
            else:
                call = f".splineToSplineHeading({full}, {_angle(tangent)}{constraint})"
                if not isinstance(mode, Spline):
                    calls.append(f"// the plan's {type(mode).__name__} heading, as a spline through its ends")
            calls.append(call)
    return calls


def _tangents(path: GeometricPath, edges: np.ndarray, start: float | None, end: float | None) -> np.ndarray:
    """The direction of travel (rad) at each of ``edges``: the path's, or ``start``/``end`` at its ends."""
    tangents = np.arctan2(*path.deriv(edges, 1)[:, 1::-1].T)
    if start is not None:
        tangents[0] = start
    if end is not None:
        tangents[-1] = end
    return tangents


def _following_edges(
    path: GeometricPath, edges: np.ndarray, start: float | None, end: float | None
) -> np.ndarray:
    """``edges`` with a point added half way along each piece where RoadRunner's spline through its ends
    (its quintic Hermite with chord-length tangents, :func:`~.team_code.curves.hermite_quintic_points`)
    strays more than :data:`SPLINE_FIT_TOL_IN` from the plan's path, until none does (at most
    :data:`MAX_SPLINE_SPLITS` halvings of a piece): RoadRunner then drives the plan's shape, not a
    shorter curve of its own between far waypoints. Only pieces whose heading a call in the middle leaves
    as it is (constant, or along the path): between two spline-heading calls RoadRunner makes the heading
    turn at the path's own rate at the joint, and between two linear-heading calls it stops where the
    rate jumps, so a call added there does more harm than the shape it saves (read back with
    ``basebot-plan import``: 37x RoadRunner's angular-acceleration limit on the default routine's turn-outs
    without one, 72x with them)."""
    out = [float(edges[0])]
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        mode = path.modes[int(path.segment_index(np.array([0.5 * (a + b)]))[0])]
        if not (isinstance(mode, Constant) or _along_the_path(mode, path)):
            out.append(float(b))
            continue
        pending = [(float(a), float(b), 0)]
        while pending:
            lo, hi, depth = pending.pop()
            if depth < MAX_SPLINE_SPLITS and _spline_strays(path, lo, hi, edges, start, end):
                mid = 0.5 * (lo + hi)
                pending += [(mid, hi, depth + 1), (lo, mid, depth + 1)]
            else:
                out.append(hi)
    return np.array(out)


def _along_the_path(mode: object, path: GeometricPath) -> bool:
    """Whether ``mode`` heads along the direction of travel exactly (RoadRunner's ``splineTo``)."""
    return isinstance(mode, Tangent) and abs(mode.offset_rad) < 1e-12 and path.blend_in == 0.0


def _spline_strays(
    path: GeometricPath, lo: float, hi: float, edges: np.ndarray, start: float | None, end: float | None
) -> bool:
    """Whether RoadRunner's spline from the plan's pose at ``lo`` to that at ``hi`` (with the directions
    of travel the calls give there) passes further than :data:`SPLINE_FIT_TOL_IN` from the plan's path."""
    ends = np.array([lo, hi])
    xy = path.eval(ends)[:, :2]
    tangents = _tangents(path, ends, start if lo == edges[0] else None, end if hi == edges[-1] else None)
    chord = float(np.hypot(*(xy[1] - xy[0])))
    directions = chord * np.column_stack([np.cos(tangents), np.sin(tangents)])
    points = hermite_quintic_points(xy[0], directions[0], xy[1], directions[1])
    theirs = bernstein(5, np.linspace(0.0, 1.0, 41)) @ points
    ours = path.eval(np.linspace(lo, hi, 161))[:, :2]
    gaps = np.hypot(*(theirs[:, None, :] - ours[None, :, :]).transpose(2, 0, 1)).min(axis=1)
    return bool(gaps.max() > SPLINE_FIT_TOL_IN)


def _free_path_calls(segment: OptimalSegment, constraint: str, used: set[str]) -> list[str]:
    """A free path as a ``setTangent`` and one ``splineToSplineHeading`` per knot about an inch apart,
    with the direction of travel there (:func:`~.java.free_path_knots`): RoadRunner's spline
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
