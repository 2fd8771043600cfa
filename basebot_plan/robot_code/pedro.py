"""Export a planned routine as a Pedro Pathing 2.1 autonomous OpMode: one PathChain per drive from rest
to rest (the parts the plan runs through at speed are paths of one chain), run by a state machine in
``loop()``.

Pedro's frame and the paths of a leg: :mod:`.pedro_paths`.

The OpMode. ``init()`` makes the follower (the quickstart's ``Constants.createFollower``) at START_POSE
and builds the chains; ``start()`` begins step 0, and ``loop()`` updates the follower and moves to the
next step when this one is done: a chain (``followPath(chain, maxPower, true)``) and a turn in place
when the follower is no longer busy, a hold (a wait, a feed, the flywheel's spin-up, a gate push) after
its planned duration. A turn in place is ``turnToward(heading)``, ``Follower.turn`` by the wrapped
difference from the heading now (Pedro 2.1.1's ``turnTo`` adds the unsigned smallest difference, so it
turns counter-clockwise whichever way the target lies), in steps under pi each for a turn of pi or more
(:func:`~.java.turn_steps`). The routine's events (:mod:`.events`) call the hooks of the marked block:
at the start of the step they begin, or, inside a chain, from a parametric callback on the path they
fall on, at t = 0 where they begin it, else at the fraction of its length where the plan has them (a
volley on the move). Speed caps: Pedro has no velocity constraint per path, so a capped path runs at the
power ``powerFor(cap)`` = cap / max(``Drivetrain.xVelocity()``, ``yVelocity()``) (the speeds at full
power the team tuned): through ``followPath``'s ``maxPower`` for a chain's first path, through
``setMaxPower`` callbacks where the cap changes inside it.
"""

from __future__ import annotations

import math
import os
from collections import defaultdict
from dataclasses import dataclass, field

import numpy as np

from .._files import check_path, write_atomic
from ..geometry import wrap_angle_float
from ..motion.timing import PathSegment
from ..motion.trajectory import Trajectory
from ..routines.records import RoutinePlan
from .events import RobotEvent, robot_events
from .java import (
    STILL_TOL,
    TARGET_PEDRO,
    PlanPart,
    check_exportable,
    distance_into,
    end_speeds,
    event_members,
    event_note,
    file_header,
    hooks_block,
    note,
    parts_of_segments,
    plan_and_trajectory,
    runs_on,
    segment_still,
    turn_steps,
)
from .java_names import DEFAULT_PACKAGE, declared_class_name, java_package
from .pedro_paths import field_to_pedro, heading_literal, moving_lines, num, pedro_to_field

__all__ = ["export_pedro", "field_to_pedro", "pedro_to_field"]


def export_pedro(
    plan_or_trajectory: RoutinePlan | Trajectory,
    path: str | os.PathLike | None = None,
    *,
    class_name: str | None = None,
    package: str = DEFAULT_PACKAGE,
    allow_infeasible: bool = False,
) -> str:
    """Java source of a Pedro Pathing autonomous OpMode that drives ``plan_or_trajectory`` (module
    docstring).

    Args:
        plan_or_trajectory: a :class:`~basebot_plan.routines.records.RoutinePlan` (its events call the
            hooks, its caps limit the power) or a :class:`~basebot_plan.motion.trajectory.Trajectory`.
        path: when given, the .java file to write (atomically: a temp file in its folder, then
            ``os.replace``; ordinary permissions); its folder must exist.
        class_name: the Java class's name (a Java identifier, not a keyword, the file's name where there is
            a file); by default the file's name (``MyAuto.java`` holds ``MyAuto``; a file name that is not
            a Java class name is a ParameterError suggesting one), ``BasebotAuto`` without a file.
        package: the Java package the file declares (TeamCode's by default).
        allow_infeasible: export a plan that fails its checks (the file's top says so); by default such
            a plan is a ParameterError.

    Returns:
        The Java source.

    Raises:
        ParameterError: a bad argument, an infeasible plan without ``allow_infeasible``, a segment that
            neither drives a path, turns in place, moves in a straight line nor holds still, or a file
            that cannot be written.
    """
    class_name = declared_class_name(None if path is None else check_path(path, "path"), class_name)
    package = java_package(package)
    plan, trajectory = plan_and_trajectory(plan_or_trajectory)
    warnings = check_exportable(plan, allow_infeasible)
    target = None if path is None else check_path(path, "path")
    source = _java(trajectory, plan, class_name, package, warnings)
    if target is not None:
        write_atomic(target, lambda handle: handle.write(source.encode("utf-8")))
    return source


# --- code generation --------------------------------------------------------------------------------


def _power(cap: float | None) -> str:
    return "1.0" if cap is None else f"powerFor({cap!r})"


@dataclass
class _Step:
    """One state of the OpMode's machine: a comment, what ``begin`` runs, when it is ``done``."""

    comment: str
    start_s: float
    done: str
    begin: list[str] = field(default_factory=list)


@dataclass
class _Build:
    steps: list[_Step] = field(default_factory=list)
    chains: list[list[str]] = field(default_factory=list)
    imports: set[str] = field(default_factory=set)


def _java(
    trajectory: Trajectory, plan: RoutinePlan | None, class_name: str, package: str, warnings: list[str]
) -> str:
    out = _Build(imports={"drivetrain.Drivetrain", "follower.Follower", "geometry.Pose", "paths.PathChain"})
    parts = parts_of_segments(plan)
    all_events = robot_events(plan)
    events: dict[int, list[tuple[int, RobotEvent]]] = defaultdict(list)
    inside: dict[int, list[tuple[int, RobotEvent]]] = defaultdict(list)
    for k, event in enumerate(all_events):
        (inside if event.into_s > 0.0 else events)[event.segment].append((k, event))
    t_s = 0.0
    previous = None
    for i, segment in enumerate(trajectory.segments):
        what = parts.get(id(segment))
        pose0, pose1 = (segment.sample_field(np.array([t]))[0][0] for t in (0.0, segment.duration))
        joined = (
            isinstance(segment, PathSegment)
            and isinstance(previous, PathSegment)
            and runs_on(previous, segment)
        )
        cap = None if what is None else what.speed_cap_in_per_s
        if joined:
            callbacks = [
                f".addParametricCallback(0.0, () -> runEvent({k})) // {event_note(e)}" for k, e in events[i]
            ]
            previous_cap = parts.get(id(previous))
            if (None if previous_cap is None else previous_cap.speed_cap_in_per_s) != cap:
                callbacks.append(f".addParametricCallback(0.0, () -> follower.setMaxPower({_power(cap)}))")
            groups = moving_lines(segment, pose0, pose1, i, out.imports)
            groups[0][1].extend(callbacks)
            _add_inside_callbacks(groups, segment, inside[i])
            out.chains[-1] += [
                f"// then{note(what)}: {_where(segment, pose0, pose1, what)}; runs on at "
                f"{end_speeds(segment)[0]:.1f} in/s (no stop: the same PathChain)",
                *(line for _, group in groups for line in group),
            ]
        else:
            calls = [f"runEvent({k}); // {event_note(e)}" for k, e in events[i]]
            out.steps += _steps_of(segment, pose0, pose1, what, i, t_s, calls, inside[i], out)
        previous = segment
        t_s += segment.duration
    if events[len(trajectory.segments)]:
        calls = [f"runEvent({k}); // {event_note(e)}" for k, e in events[len(trajectory.segments)]]
        out.steps.append(_Step("the routine's end", t_s, "true", calls))
    return _source(trajectory, plan, class_name, package, warnings, out, all_events)


def _where(segment, pose0: np.ndarray, pose1: np.ndarray, what: PlanPart | None) -> str:
    cap = (
        ""
        if what is None or what.speed_cap_in_per_s is None
        else f", capped at {what.speed_cap_in_per_s:g} in/s"
    )
    return (
        f"field ({pose0[0]:.2f}, {pose0[1]:.2f}) -> ({pose1[0]:.2f}, {pose1[1]:.2f}), "
        f"{segment.duration:.3f} s in the plan{cap}"
    )


def _steps_of(
    segment,
    pose0: np.ndarray,
    pose1: np.ndarray,
    what: PlanPart | None,
    i: int,
    t_s: float,
    calls: list[str],
    inside: list[tuple[int, RobotEvent]],
    out: _Build,
) -> list[_Step]:
    """The steps of a segment that starts from rest: a new chain, a turn in place (in steps under pi),
    or a hold; ``calls``: the events at its start, ``inside``: those along it (a segment that moves)."""
    if not isinstance(segment, PathSegment) and segment_still(segment, pose0):
        if abs(pose1[2] - pose0[2]) <= STILL_TOL:
            return [
                _Step(
                    f"hold {segment.duration:.3f} s{note(what)}",
                    t_s,
                    f"stepTimer.seconds() >= {segment.duration!r}",
                    calls,
                )
            ]
        steps = []
        headings = turn_steps(float(pose0[2]), float(pose1[2]))
        for k, heading in enumerate(headings):
            begin = [
                *(calls if k == 0 else []),
                "follower.setMaxPower(1.0);",
                f"turnToward({heading_literal(heading)});",
            ]
            turned = math.degrees(pose1[2] - pose0[2])
            part = f" (part {k + 1} of {len(headings)}: the plan turns {turned:.1f} deg)"
            steps.append(
                _Step(
                    f"turn in place{note(what)}{part if len(headings) > 1 else ''}",
                    t_s,
                    "!follower.isBusy()",
                    begin,
                )
            )
        return steps
    n = len(out.chains)
    groups = moving_lines(segment, pose0, pose1, i, out.imports)
    _add_inside_callbacks(groups, segment, inside)
    cap = None if what is None else what.speed_cap_in_per_s
    out.chains.append(
        [
            f"// leg {n}{note(what)}: {_where(segment, pose0, pose1, what)}",
            *(line for _, group in groups for line in group),
        ]
    )
    begin = [*calls, f"follower.followPath(legs[{n}], {_power(cap)}, true);"]
    return [_Step(f"leg {n}{note(what)}", t_s, "!follower.isBusy()", begin)]


def _add_inside_callbacks(
    groups: list[tuple[float, list[str]]], segment, events: list[tuple[int, RobotEvent]]
) -> None:
    """Append to the path each event ``(k, event)`` falls on a parametric callback at the fraction of that
    path's length (the planned distance into the segment, :func:`~.java.distance_into`; a fitted curve's
    parameter runs with the plan's arc length within :data:`~.bezier_fit.FIT_TOL_IN`)."""
    ends = np.cumsum([length for length, _ in groups])
    for k, event in events:
        d = distance_into(segment, event.into_s)
        j = min(int(np.searchsorted(ends, d, side="right")), len(groups) - 1)
        u = float(min(1.0, (d - (ends[j - 1] if j else 0.0)) / groups[j][0]))
        groups[j][1].append(f".addParametricCallback({u!r}, () -> runEvent({k})) // {event_note(event)}")


# --- the file ---------------------------------------------------------------------------------------

_OPMODE_BODY = """\
    private Follower follower;
    private PathChain[] legs;
    private int step;
    private final ElapsedTime stepTimer = new ElapsedTime();
    private final ElapsedTime runTimer = new ElapsedTime();

    @Override
    public void init() {
        follower = Constants.createFollower(hardwareMap);
        follower.setStartingPose(START_POSE);
        legs = buildLegs();
    }

    @Override
    public void start() {
        runTimer.reset();
        stepTimer.reset();
        step = 0;
        begin(0);
    }

    @Override
    public void loop() {
        follower.update();
        if (step < STEP_COUNT && done(step)) {
            step++;
            stepTimer.reset();
            begin(step);
        }
        telemetry.addData("step", step);
        telemetry.addData("planned start (s)", step < STEP_COUNT ? STEP_START_S[step] : DURATION_S);
        telemetry.addData("time (s)", runTimer.seconds());
        telemetry.update();
    }

    /**
     * The drive power under which the robot stays below capInPerS: Pedro scales its drive vector by
     * the max power, and at full power the robot drives at most about the larger of
     * Drivetrain.xVelocity() and yVelocity() (in/s, as the team tuned them).
     */
    private double powerFor(double capInPerS) {
        Drivetrain drivetrain = follower.getDrivetrain();
        double fullPowerInPerS = Math.max(drivetrain.xVelocity(), drivetrain.yVelocity());
        return Math.min(1.0, capInPerS / fullPowerInPerS);
    }

    /**
     * Turns in place to headingRad (Pedro's frame) the shorter way, by Follower.turn of the wrapped
     * difference from the heading now: Pedro 2.1's turnTo adds the unsigned smallest difference, so it
     * turns counter-clockwise even where the target is clockwise. A turn of the plan's of 180 deg or more
     * comes here in steps under 180 deg, each of which the shorter way follows.
     */
    private void turnToward(double headingRad) {
        double delta = headingRad - follower.getPose().getHeading();
        follower.turn(Math.atan2(Math.sin(delta), Math.cos(delta)));
    }
"""


def _source(
    trajectory: Trajectory,
    plan: RoutinePlan | None,
    class_name: str,
    package: str,
    warnings: list[str],
    out: _Build,
    events: tuple[RobotEvent, ...],
) -> str:
    start = field_to_pedro(trajectory.start_pose_field)
    starts = ", ".join(repr(step.start_s) for step in out.steps)
    imports = sorted(f"com.pedropathing.{name}" for name in out.imports)
    imports += [
        "com.qualcomm.robotcore.eventloop.opmode.Autonomous",
        "com.qualcomm.robotcore.eventloop.opmode.OpMode",
        "com.qualcomm.robotcore.util.ElapsedTime",
        "org.firstinspires.ftc.teamcode.pedroPathing.Constants",
    ]
    begin, done = [], []
    for k, step in enumerate(out.steps):
        begin += [
            f"            case {k}: // {step.comment}",
            *(f"                {line}" for line in step.begin),
            "                break;",
        ]
        done += [f"            case {k}: // {step.comment}", f"                return {step.done};"]
    chains = []
    for n, lines in enumerate(out.chains):
        chains += [
            f"        legs[{n}] = follower.pathBuilder()",
            *(f"                {line}" for line in lines),
            "                .build();",
        ]
    lines = [
        f"package {package};",
        "",
        *(f"import {name};" for name in imports),
        "",
        *file_header("basebot_plan.robot_code.pedro", plan, TARGET_PEDRO, warnings),
        "",
        "/**",
        " * Pedro coordinates: x_p = 72 + y, y_p = 72 - x, heading_p = heading - 90 deg (inches, radians).",
        " * A state machine in loop() runs the steps in order: each chain of legs[] (followPath), each",
        " * turn in place (turnToward) and each hold (its planned time); the routine's events call the hooks",
        " * of the marked block at the start of a step, or from a path's callback inside a chain. Where the",
        " * plan runs on at speed from one part to the next, the parts are paths of one PathChain.",
        " */",
        f'@Autonomous(name = "{class_name}", group = "basebot-plan")',
        f"public class {class_name} extends OpMode {{",
        f"    public static final Pose START_POSE = new Pose({num(start[0])}, {num(start[1])}, "
        f"{num(wrap_angle_float(start[2]))});",
        f"    public static final int LEG_COUNT = {len(out.chains)};",
        f"    public static final int STEP_COUNT = {len(out.steps)};",
        f"    public static final double DURATION_S = {trajectory.duration!r};",
        "    /** When each step starts in the plan (s): compare with the time in the telemetry. */",
        f"    public static final double[] STEP_START_S = {{{starts}}};",
        "",
        _OPMODE_BODY,
        "    /** Starts step k. */",
        "    private void begin(int k) {",
        "        switch (k) {",
        *begin,
        "            default:",
        "                break;",
        "        }",
        "    }",
        "",
        "    /** True when step k is done. */",
        "    private boolean done(int k) {",
        "        switch (k) {",
        *done,
        "            default:",
        "                return true;",
        "        }",
        "    }",
        "",
        *event_members(events),
        "",
        "    /** One PathChain per drive from rest to rest, in the order the steps follow them. */",
        "    private PathChain[] buildLegs() {",
        f"        PathChain[] legs = new PathChain[{len(out.chains)}];",
        *chains,
        "        return legs;",
        "    }",
        "",
        hooks_block().rstrip("\n"),
        "}",
        "",
    ]
    return "\n".join(lines)
