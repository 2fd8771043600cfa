"""Tests of the Pedro Pathing export: the generated OpMode read back (javalang) and run step by step
against the plan: its poses and headings in Pedro's frame, its curves within the fit's tolerance, the
speed caps its powers keep, the events at their planned times and places, turns the plan's way."""

import math
import os
import re
import stat
from dataclasses import dataclass, field

import javalang
import numpy as np
import pytest
from robot_code_plans import (
    ALLIANCES,
    ROUTINES,
    de_casteljau,
    java_number,
    plan_segments,
    shipped_plan,
    wrap,
)

from basebot_plan.errors import ParameterError
from basebot_plan.motion.moves import turn
from basebot_plan.motion.paths import Constant, Linear, Spline, Tangent
from basebot_plan.motion.timing import plan_path
from basebot_plan.motion.trajectory import Trajectory
from basebot_plan.robot_code.bezier_fit import FIT_TOL_IN
from basebot_plan.robot_code.events import robot_events
from basebot_plan.robot_code.pedro import export_pedro, field_to_pedro, pedro_to_field

# --- reading the OpMode back ------------------------------------------------------------------------


@dataclass
class PedroPath:
    """One ``addPath`` of a chain, in the field frame: its control points (n + 1, 2), its heading call
    (name, numbers; for facingPoint the point's field position), reversed, and its callbacks in order,
    each ``(u, "event", k)`` or ``(u, "power", cap or None)``."""

    kind: str
    points: np.ndarray
    heading: tuple[str, tuple[float, ...]]
    reversed: bool = False
    callbacks: list[tuple[float, str, object]] = field(default_factory=list)


@dataclass
class PedroOpMode:
    start_pose: np.ndarray
    step_start_s: list[float]
    event_t_s: list[float]
    event_calls: list[tuple[str, tuple[float, ...]]]
    begin: list[list[tuple]]
    done: list[tuple]
    chains: list[list[PedroPath]]


def _field_xy(creator) -> np.ndarray:
    """``new Pose(x_p, y_p)`` -> field (2,)."""
    return pedro_to_field(np.array([java_number(a) for a in creator.arguments[:2]]))


def _field_heading(expr) -> float:
    return java_number(expr) + math.pi / 2


def _power(expr):
    """followPath's or setMaxPower's power: ``powerFor(cap)`` -> cap, ``1.0`` -> None."""
    if isinstance(expr, javalang.tree.MethodInvocation):
        assert expr.member == "powerFor"
        return java_number(expr.arguments[0])
    assert java_number(expr) == 1.0
    return None


def _statement(node) -> tuple:
    call = node.expression
    if call.member == "runEvent":
        return ("event", int(call.arguments[0].value))
    if call.member == "followPath":
        chain = int(call.arguments[0].selectors[0].index.value)
        assert call.arguments[2].value == "true"
        return ("follow", chain, _power(call.arguments[1]))
    if call.member == "turnToward":
        return ("turn", _field_heading(call.arguments[0]))
    if call.member == "setMaxPower":
        return ("power", _power(call.arguments[0]))
    raise AssertionError(f"unexpected statement {call.member}")


def _switch(tree, method: str):
    body = next(m for _, m in tree.filter(javalang.tree.MethodDeclaration) if m.name == method)
    (switch,) = [n for _, n in body.filter(javalang.tree.SwitchStatement)]
    cases = [c for c in switch.cases if c.case]
    assert [int(c.case[0].value) for c in cases] == list(range(len(cases)))
    return [c.statements for c in cases]


def _field_array(tree, name: str) -> list[float]:
    for _, f in tree.filter(javalang.tree.FieldDeclaration):
        if f.declarators[0].name == name:
            return [java_number(v) for v in f.declarators[0].initializer.initializers or []]
    raise AssertionError(name)


def _chain(builder) -> list[PedroPath]:
    paths: list[PedroPath] = []
    for call in builder.selectors:
        args = call.arguments
        if call.member == "addPath":
            creator = args[0]
            points = np.array([_field_xy(p) for p in creator.arguments])
            paths.append(PedroPath(creator.type.name, points, ("", ())))
        elif call.member == "setLinearHeadingInterpolation":
            paths[-1].heading = ("linear", tuple(_field_heading(a) for a in args))
        elif call.member == "setConstantHeadingInterpolation":
            paths[-1].heading = ("constant", (_field_heading(args[0]),))
        elif call.member == "setTangentHeadingInterpolation":
            paths[-1].heading = ("tangent", ())
        elif call.member == "setHeadingInterpolation":
            (facing,) = args[0].arguments
            assert args[0].member == "facingPoint"
            paths[-1].heading = ("facing", tuple(_field_xy(facing)))
        elif call.member == "setReversed":
            paths[-1].reversed = True
        elif call.member == "addParametricCallback":
            u, body = java_number(args[0]), args[1].body
            if body.member == "runEvent":
                paths[-1].callbacks.append((u, "event", int(body.arguments[0].value)))
            else:
                assert body.member == "setMaxPower"
                paths[-1].callbacks.append((u, "power", _power(body.arguments[0])))
        else:
            assert call.member == "build", call.member
    return paths


def read_pedro(source: str) -> PedroOpMode:
    tree = javalang.parse.parse(source)
    start = next(
        f.declarators[0].initializer
        for _, f in tree.filter(javalang.tree.FieldDeclaration)
        if f.declarators[0].name == "START_POSE"
    )
    x, y, h = (java_number(a) for a in start.arguments)
    events = []
    for statements in _switch(tree, "runEvent"):
        call = statements[0].expression
        events.append((call.member, tuple(java_number(a) for a in call.arguments)))
    done = []
    for statements in _switch(tree, "done"):
        expr = statements[0].expression
        if isinstance(expr, javalang.tree.BinaryOperation):
            done.append(("timer", java_number(expr.operandr)))
        elif isinstance(expr, javalang.tree.Literal):
            done.append(("now",))
        else:
            assert expr.member == "isBusy" and expr.prefix_operators == ["!"]
            done.append(("busy",))
    chains = {}
    for _, node in tree.filter(javalang.tree.Assignment):
        if isinstance(node.value, javalang.tree.MethodInvocation) and node.value.member == "pathBuilder":
            chains[int(node.expressionl.selectors[0].index.value)] = _chain(node.value)
    return PedroOpMode(
        start_pose=np.array([*pedro_to_field(np.array([x, y])), h + math.pi / 2]),
        step_start_s=_field_array(tree, "STEP_START_S"),
        event_t_s=_field_array(tree, "EVENT_T_S"),
        event_calls=events,
        begin=[
            [_statement(s) for s in statements if not isinstance(s, javalang.tree.BreakStatement)]
            for statements in _switch(tree, "begin")
        ],
        done=done,
        chains=[chains[n] for n in range(len(chains))],
    )


# --- running it against the plan --------------------------------------------------------------------


def _check_heading(path: PedroPath, segment, pose_a: np.ndarray, pose_b: np.ndarray) -> None:
    """The path's heading call against the plan's headings at its ends (field frame, rad)."""
    kind, values = path.heading
    if kind == "linear":
        got0, got1 = values
        assert abs(wrap(got0 - pose_a[2])) < 1e-6 and abs(wrap(got1 - pose_b[2])) < 1e-6
        # Pedro goes the shorter way: the plan must turn by less than pi here, and the same way
        assert abs(pose_b[2] - pose_a[2]) < math.pi
        assert abs(wrap(got1 - got0) - (pose_b[2] - pose_a[2])) < 1e-6
    elif kind == "constant":
        assert abs(wrap(values[0] - pose_a[2])) < 1e-6 and abs(wrap(values[0] - pose_b[2])) < 1e-6
    elif kind == "tangent":
        for (a, b), pose in (((0, 1), pose_a), ((-2, -1), pose_b)):
            travel = math.atan2(*(path.points[b] - path.points[a])[::-1]) + (
                math.pi if path.reversed else 0.0
            )
            assert abs(wrap(travel - pose[2])) < 1e-5
    else:
        assert kind == "facing"
        point = np.array(values)
        for pose in (pose_a, pose_b):
            assert abs(wrap(math.atan2(*(point - pose[:2])[::-1]) - pose[2])) < 1e-6


@dataclass
class PedroRun:
    """What running the OpMode against the plan found."""

    paths_per_segment: dict[int, int] = field(default_factory=dict)
    events_called: list[int] = field(default_factory=list)
    caps: list[tuple[float | None, float | None]] = field(default_factory=list)


def run_pedro(source: str, plan_or_trajectory) -> PedroRun:
    """Read the OpMode back and step through it as Pedro would, asserting at every step that it does
    what the plan does: each step starts at its segment's planned time; a chain's paths follow the
    plan's moving segments (:func:`_run_chain`); a turn in place turns by less than pi a step and
    arrives at the plan's heading the plan's way; a hold lasts the planned time; every event is called
    once, at its planned time or place."""
    op = read_pedro(source)
    segments = plan_segments(plan_or_trajectory)
    plan = plan_or_trajectory if hasattr(plan_or_trajectory, "timeline") else None
    events = robot_events(plan)
    start = getattr(plan_or_trajectory, "trajectory", plan_or_trajectory).start_pose_field
    assert (
        np.allclose(op.start_pose[:2], start[:2], atol=1e-9) and abs(wrap(op.start_pose[2] - start[2])) < 1e-9
    )
    # the events: their planned times and calls
    assert op.event_t_s == pytest.approx([e.t_s for e in events], abs=1e-12)
    for (hook, args), event in zip(op.event_calls, events, strict=True):
        want = event.ticks_per_s if event.ticks_per_s is not None else event.artifacts
        assert hook == event.hook and args == (() if want is None else (pytest.approx(want, abs=1e-9),))
    run = PedroRun()
    cursor, heading = 0, None  # the next plan segment; the heading a turn in place has reached
    for k, statements in enumerate(op.begin):
        kinds = [s[0] for s in statements]
        if cursor < len(segments):
            assert op.step_start_s[k] == pytest.approx(segments[cursor].start_s, abs=1e-9)
        for s in statements:
            if s[0] == "event":
                assert events[s[1]].t_s == pytest.approx(op.step_start_s[k], abs=1e-9)
                assert events[s[1]].into_s == 0.0
                run.events_called.append(s[1])
        if "follow" in kinds:
            (_, chain, power) = statements[kinds.index("follow")]
            assert op.done[k] == ("busy",)
            cursor = _run_chain(op.chains[chain], power, segments, cursor, events, run)
        elif "turn" in kinds:
            segment = segments[cursor]
            assert op.done[k] == ("busy",) and ("power", None) in statements and not segment.moves
            heading = segment.pose0[2] if heading is None else heading
            delta = wrap(statements[kinds.index("turn")][1] - heading)
            assert abs(delta) < math.pi - 1e-3  # each step goes the shorter way, so the plan's way
            heading += delta
            if abs(heading - segment.pose1[2]) < 1e-6:
                cursor, heading = cursor + 1, None
        elif op.done[k][0] == "timer":
            segment = segments[cursor]
            assert not segment.moves and abs(segment.pose1[2] - segment.pose0[2]) < 1e-9
            assert op.done[k][1] == pytest.approx(segment.duration_s, abs=1e-12)
            cursor += 1
        else:
            assert op.done[k] == ("now",) and cursor == len(segments)
    assert cursor == len(segments)
    assert sorted(run.events_called) == list(range(len(events)))
    return run


def _run_chain(paths: list[PedroPath], power, segments, cursor: int, events, run: PedroRun) -> int:
    """Walk one chain's paths over the plan's moving segments from ``cursor``; returns the next cursor."""
    position = segments[cursor].pose0[:2]
    pending = 0
    u = np.linspace(0.0, 1.0, 101)
    for path in paths:
        segment = segments[cursor]
        assert segment.moves
        assert np.allclose(path.points[0], position, atol=1e-9)  # the chain is continuous
        for at, what, value in path.callbacks:
            if what == "power" and at == 0.0:
                power = value
        run.caps.append((power, segment.cap_in_per_s))
        assert power == segment.cap_in_per_s  # the part's cap, through powerFor(cap) (or full power)
        curve = (
            de_casteljau(path.points, u)
            if path.kind == "BezierCurve"
            else path.points[0] + u[:, None] * (path.points[1] - path.points[0])
        )
        assert segment.distance_to(curve).max() <= FIT_TOL_IN + 1e-6
        da, ha, _ = segment.nearest(path.points[0])
        db, hb, _ = segment.nearest(path.points[-1])
        assert da < 1e-4 and db < 1e-4  # on the plan (the samples are 2000 to a segment)
        at_end = np.allclose(path.points[-1], segment.pose1[:2], atol=1e-9)
        pose_a = segment.pose0 if pending == 0 else np.array([*path.points[0], ha])
        pose_b = segment.pose1 if at_end else np.array([*path.points[-1], hb])
        _check_heading(path, segment, pose_a, pose_b)
        for at, what, value in path.callbacks:
            if what == "event":
                event = events[value]
                assert event.segment == segment.index
                # the callback's point on the curve is where the plan is at the event's time
                where = (
                    de_casteljau(path.points, np.array([at]))[0]
                    if path.kind == "BezierCurve"
                    else (path.points[0] + at * (path.points[1] - path.points[0]))
                )
                planned = segment.poses[np.argmin(np.abs(segment.t_s - event.into_s)), :2]
                assert np.hypot(*(where - planned)) <= FIT_TOL_IN + 0.01
                run.events_called.append(value)
        pending += 1
        position = path.points[-1]
        if at_end:
            run.paths_per_segment[segment.index] = pending
            pending = 0
            cursor += 1
    assert pending == 0
    return cursor


# --- tests ------------------------------------------------------------------------------------------


def test_frame_by_hand():
    np.testing.assert_allclose(field_to_pedro(np.array([0.0, 0.0])), [72.0, 72.0])
    # decode-field.md: Pedro's origin is the audience (+x) / red wall (y = -72) corner.
    np.testing.assert_allclose(field_to_pedro(np.array([72.0, -72.0])), [0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(field_to_pedro(np.array([-72.0, 72.0])), [144.0, 144.0])
    np.testing.assert_allclose(field_to_pedro(np.array([10.0, 20.0, math.pi / 2])), [92.0, 62.0, 0.0])
    # Facing the back wall (-x) in the field is facing +y_p: heading pi - pi/2.
    np.testing.assert_allclose(field_to_pedro(np.array([0.0, 0.0, math.pi]))[2], math.pi / 2)
    pose = np.random.default_rng(1).uniform(-72, 72, (20, 3))
    np.testing.assert_allclose(pedro_to_field(field_to_pedro(pose)), pose, atol=1e-12)


@pytest.mark.parametrize("alliance", ALLIANCES)
@pytest.mark.parametrize("routine", ROUTINES, ids=lambda p: p.stem)
def test_every_shipped_routine_reads_back_as_its_plan(routine, alliance):
    plan = shipped_plan(routine, alliance)
    source = export_pedro(plan, allow_infeasible=True)
    run = run_pedro(source, plan)
    # one curve per leg where one fits within 0.05 in, at most two on every shipped routine
    assert run.paths_per_segment and max(run.paths_per_segment.values()) <= 2
    # every capped part is capped, every other part runs at full power
    assert any(cap is not None for cap, _ in run.caps) == any(s.cap_in_per_s for s in plan_segments(plan))


def test_intake_passes_keep_their_cap_through_the_power():
    plan = shipped_plan(next(r for r in ROUTINES if r.stem == "red_goal_two_rows"), "red")
    source = export_pedro(plan)
    intakes = [a for a in plan.routine.actions if type(a).__name__ == "Intake"]
    assert intakes
    run = run_pedro(source, plan)
    capped = [cap for cap, _ in run.caps if cap is not None]
    assert capped.count(intakes[0].speed_in_per_s) >= len(intakes)
    assert "Math.max(drivetrain.xVelocity(), drivetrain.yVelocity())" in source


def _nudge(match: re.Match, by: float) -> str:
    return f"{match.group(1)}{float(match.group(2)) + by!r}"


def test_a_run_that_does_not_match_the_plan_fails_the_reading():
    """The reader itself: a cap, a curve's control point, a heading, an event's place or a hold's time
    that is not the plan's is caught."""
    plan = shipped_plan(next(r for r in ROUTINES if r.stem == "red_goal_two_rows"), "red")
    source = export_pedro(plan)
    mutations = [
        (r"(powerFor\()([0-9.]+)", 5.0),
        (r"(new BezierCurve\(new Pose\([^)]*\), new Pose\()([0-9.]+)", 0.2),
        (r"(setLinearHeadingInterpolation\()(-?[0-9.]+)", 0.05),
        (r"(stepTimer.seconds\(\) >= )([0-9.]+)", 0.1),
        (r"(addParametricCallback\()([0-9.]+)(?=, \(\) -> runEvent)", 0.3),
    ]
    for pattern, by in mutations:
        bad = re.sub(pattern, lambda m, by=by: _nudge(m, by), source, count=1)
        assert bad != source, pattern
        with pytest.raises(AssertionError):
            run_pedro(bad, plan)
    swapped = source.replace("runEvent(0);", "runEvent(@);").replace("runEvent(1);", "runEvent(0);")
    with pytest.raises(AssertionError):
        run_pedro(swapped.replace("runEvent(@);", "runEvent(1);"), plan)


@pytest.mark.parametrize("heading", [Spline(), Linear(), Constant(), Tangent(), Tangent(math.pi)])
def test_curved_legs_fit_within_the_tolerance(heading):
    waypoints = np.array([[-40.0, -20.0, 0.0], [0.0, 10.0, 0.8], [30.0, -10.0, 0.3]])
    if isinstance(heading, Tangent):
        waypoints[0, 2] = math.atan2(30.0, 40.0) + heading.offset_rad  # no start blend
    trajectory = plan_path(waypoints, heading=heading)
    source = export_pedro(trajectory)
    assert "new BezierCurve(" in source and "new BezierLine(" not in source
    run = run_pedro(source, trajectory)
    assert max(run.paths_per_segment.values()) <= 2
    expected = {
        Spline: ".setLinearHeadingInterpolation(",
        Linear: ".setLinearHeadingInterpolation(",
        Constant: ".setConstantHeadingInterpolation(",
        Tangent: ".setTangentHeadingInterpolation()",
    }[type(heading)]
    assert expected in source
    assert (".setReversed()" in source) == (heading == Tangent(math.pi))


@pytest.mark.parametrize("target_rad", [0.3 + math.pi, 0.3 - math.pi, -0.4, 2.5])
def test_turns_in_place_go_the_plans_way(target_rad):
    pose = np.array([10.0, 20.0, 0.3])
    trajectory = turn(pose, target_rad)
    end = trajectory.segments[0].sample_field(np.array([trajectory.duration]))[0][0]
    planned = end[2] - 0.3  # exactly -pi where the target is half a turn away: the plan's way
    trajectory = trajectory.then(Trajectory.hold(end, 0.5))
    source = export_pedro(trajectory, class_name="TurnOnly")
    assert "follower.turnTo(" not in source and "LEG_COUNT = 0;" in source
    run_pedro(source, trajectory)
    op = read_pedro(source)
    targets = [s[1] for step in op.begin for s in step if s[0] == "turn"]
    # each step turns the shorter way (by less than pi), and together they turn by the plan's angle
    steps = wrap(np.diff([0.3, *targets]))
    assert np.all(np.abs(steps) < math.pi - 1e-3)
    assert steps.sum() == pytest.approx(planned, abs=1e-9)
    assert len(steps) == (2 if abs(planned) > 3.14 else 1)
    assert op.done[-1] == ("timer", 0.5)


def test_a_path_that_turns_half_a_circle_is_cut_where_the_plan_turns():
    # a straight leg whose Linear heading turns by exactly pi: Pedro's linear interpolation would pick
    # a side by rounding; the export halves it so each path turns by less than pi, the plan's way
    for sign in (1.0, -1.0):
        trajectory = plan_path(np.array([[0.0, 0.0, 0.0], [40.0, 0.0, sign * math.pi]]), heading=Linear())
        run = run_pedro(export_pedro(trajectory), trajectory)
        assert run.paths_per_segment == {0: 2}


def test_a_free_path_is_fitted_within_the_tolerance():
    from basebot_plan.motion.optimal import optimize_path

    result = optimize_path(np.array([[-12.0, -63.0, math.pi / 2], [-40.0, 12.0, 0.75 * math.pi]]))
    assert result.optimized
    source = export_pedro(result.trajectory, class_name="FreePath")
    run = run_pedro(source, result.trajectory)
    assert max(run.paths_per_segment.values()) <= 2


def test_writes_atomically_with_ordinary_permissions(tmp_path):
    plan = shipped_plan(ROUTINES[0], "red")
    target = tmp_path / "BasebotAuto.java"
    source = export_pedro(plan, target)
    assert target.read_text(encoding="utf-8") == source
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~mask
    assert [p.name for p in tmp_path.iterdir()] == ["BasebotAuto.java"]
    with pytest.raises(ParameterError, match="does not exist"):
        export_pedro(plan, tmp_path / "missing" / "A.java")


@pytest.mark.parametrize("bad", ["1abc", "has space", "", 3, "class"])
def test_rejects_bad_class_name(bad):
    with pytest.raises(ParameterError, match="class_name"):
        export_pedro(shipped_plan(ROUTINES[0], "red"), class_name=bad)


@pytest.mark.parametrize("bad", ["org..x", "org.1x", "", 3, "org.class"])
def test_rejects_bad_package(bad):
    with pytest.raises(ParameterError, match="package"):
        export_pedro(shipped_plan(ROUTINES[0], "red"), package=bad)


def test_rejects_non_trajectory():
    with pytest.raises(ParameterError, match="plan_or_trajectory"):
        export_pedro("not a plan")


def test_an_infeasible_plan_needs_allow_infeasible_and_says_so_at_the_top():
    plan = shipped_plan(next(r for r in ROUTINES if r.stem == "red_goal_two_rows_two_gates"), "red")
    assert not plan.feasible
    with pytest.raises(ParameterError, match="not feasible.*allow_infeasible=True"):
        export_pedro(plan)
    source = export_pedro(plan, allow_infeasible=True)
    header = source.split("*/")[0]
    assert "WARNING: THIS ROUTINE IS NOT FEASIBLE" in header
    assert all(c.message in header for c in plan.checks)
    with pytest.raises(ParameterError, match="allow_infeasible"):
        export_pedro(plan, allow_infeasible="yes")
