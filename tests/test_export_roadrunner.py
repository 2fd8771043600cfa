"""Tests of the RoadRunner 1.0 export: the builder read back (javalang) and run call by call against the
plan (poses, headings the plan's way, caps, the hooks' actions where the plan has them), the sampled form's
data, events and log, errors."""

import math
import os
import re
import stat

import javalang
import numpy as np
import pytest
from robot_code_plans import ALLIANCES, ROUTINES, java_number, plan_segments, shipped_plan, wrap

from basebot_plan import _files
from basebot_plan.errors import ParameterError
from basebot_plan.motion.moves import turn
from basebot_plan.motion.paths import Constant, Linear, Spline
from basebot_plan.motion.timing import plan_path
from basebot_plan.motion.trajectory import Trajectory
from basebot_plan.outputs.table import sample_table
from basebot_plan.robot_code.events import robot_events
from basebot_plan.robot_code.roadrunner import SAMPLED_COLUMNS, export_roadrunner
from basebot_plan.robot_code.roadrunner_sampled import LOG_CHANNELS

_MOVES = (
    "strafeToLinearHeading",
    "strafeToSplineHeading",
    "splineToLinearHeading",
    "splineToSplineHeading",
    "splineToConstantHeading",
    "splineTo",
)


def _numbers(creator) -> list[float]:
    return [java_number(a) for a in creator.arguments]


def _start_pose(tree) -> np.ndarray:
    for _, f in tree.filter(javalang.tree.FieldDeclaration):
        if f.declarators[0].name == "START_POSE":
            return np.array(_numbers(f.declarators[0].initializer))
    raise AssertionError("no START_POSE")


def _cap(args) -> float | None:
    """A move's velocity constraint: MinVelConstraint(Arrays.asList(drive.defaultVelConstraint,
    new TranslationalVelConstraint(v))) -> v; none -> None."""
    if len(args) < 3:
        return None
    outer = args[2]
    assert outer.type.name == "MinVelConstraint"
    (listed,) = outer.arguments
    assert listed.qualifier == "Arrays" and listed.member == "asList"
    default, translational = listed.arguments
    assert default.qualifier == "drive" and default.member == "defaultVelConstraint"
    assert translational.type.name == "TranslationalVelConstraint"
    return java_number(translational.arguments[0])


def _hook(action) -> tuple[str, tuple[float, ...]]:
    """``new InstantAction(() -> hook(args))`` -> (hook, args)."""
    assert action.type.name == "InstantAction"
    body = action.arguments[0].body
    return body.member, tuple(java_number(a) for a in body.arguments)


def read_builder(source: str) -> tuple[np.ndarray, list[tuple]]:
    """START_POSE (3,) and the builder's calls in order: ``("move", name, xy (2,), heading or None,
    tangent or None, cap)``, ``("turnTo", h)``, ``("turn", delta)``, ``("wait", s)``,
    ``("setTangent", t)``, ``("stop", hook)``, ``("marker", ds, hook)``."""
    tree = javalang.parse.parse(source)
    builder = next(n for _, n in tree.filter(javalang.tree.MethodInvocation) if n.member == "actionBuilder")
    assert builder.qualifier == "drive" and builder.arguments[0].member == "START_POSE"
    calls = []
    for call in builder.selectors:
        args, name = call.arguments, call.member
        if name in _MOVES:
            values = _numbers(args[0])
            xy = np.array(values[:2])
            if name.startswith("strafeTo"):
                calls.append(("move", name, xy, java_number(args[1]), None, _cap(args)))
            else:
                heading = values[2] if len(values) == 3 else None
                calls.append(("move", name, xy, heading, java_number(args[1]), _cap(args)))
        elif name in ("turnTo", "turn", "waitSeconds", "setTangent"):
            calls.append(({"waitSeconds": "wait"}.get(name, name), java_number(args[0])))
        elif name == "stopAndAdd":
            calls.append(("stop", _hook(args[0])))
        elif name == "afterDisp":
            calls.append(("marker", java_number(args[0]), _hook(args[1])))
        else:
            assert name == "build", name
    return _start_pose(tree), calls


def _travelled(segment, into_s: float) -> float:
    """The plan's distance along the segment after ``into_s`` (s), from its samples (in)."""
    travelled = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(segment.poses[:, :2], axis=0).T))])
    return float(np.interp(into_s, segment.t_s, travelled))


def run_builder(source: str, plan_or_trajectory) -> dict[int, int]:
    """Read the builder back and step through its calls as RoadRunner would, asserting each does what
    the plan does: a move ends on the plan's path with the plan's heading there, turned from the call
    before by less than pi and the plan's way (RoadRunner interpolates the shorter way), under its part's
    cap; a turn turns by the plan's angle; a wait lasts the hold; every event is called once, in order,
    where the plan has it. Returns the number of moves per moving segment."""
    start, calls = read_builder(source)
    segments = plan_segments(plan_or_trajectory)
    plan = plan_or_trajectory if hasattr(plan_or_trajectory, "timeline") else None
    events = list(robot_events(plan))
    first = getattr(plan_or_trajectory, "trajectory", plan_or_trajectory).start_pose_field
    assert np.allclose(start[:2], first[:2], atol=1e-12) and abs(wrap(start[2] - first[2])) < 1e-12
    heading, plan_heading = start[2], first[2]
    cursor, moves, done = 0, {}, 0
    for call in calls:
        kind = call[0]
        if kind in ("stop", "marker"):
            event = events[done]
            hook, args = call[-1]
            want = event.ticks_per_s if event.ticks_per_s is not None else event.artifacts
            assert hook == event.hook and args == (() if want is None else (pytest.approx(want, abs=1e-9),))
            assert event.segment == cursor
            moving_in = cursor > 0 and segments[cursor - 1].end_speed_in_per_s > 1e-6
            if kind == "stop":
                assert event.into_s == 0.0 and not moving_in
            elif call[1] == 0.0:
                assert event.into_s == 0.0 and moving_in
            else:
                assert call[1] == pytest.approx(_travelled(segments[cursor], event.into_s), abs=2e-3)
            done += 1
            continue
        if kind == "setTangent":
            continue
        segment = segments[cursor]
        if kind == "move":
            _, name, xy, h, tangent, cap = call
            assert segment.moves and cap == segment.cap_in_per_s
            distance, planned, _ = segment.nearest(xy)
            at_end = np.allclose(xy, segment.pose1[:2], atol=1e-9)
            planned = segment.pose1[2] if at_end else planned
            assert distance < 1e-4
            h = heading if name == "splineToConstantHeading" else tangent if name == "splineTo" else h
            assert abs(planned - plan_heading) < math.pi  # the plan turns by less than pi in one call
            assert abs(wrap(h - heading) - (planned - plan_heading)) < 1e-4  # so RoadRunner turns its way
            heading, plan_heading = h, planned
            moves[cursor] = moves.get(cursor, 0) + 1
            cursor += at_end
            continue
        assert not segment.moves
        delta = segment.pose1[2] - segment.pose0[2]
        if kind == "wait":
            assert abs(delta) < 1e-9 and call[1] == pytest.approx(segment.duration_s, abs=1e-12)
        elif kind == "turn":
            assert call[1] == pytest.approx(delta, abs=1e-12) and abs(delta) >= math.pi - 1e-6
            heading += delta
        else:
            assert abs(delta) < math.pi and wrap(call[1] - heading) == pytest.approx(delta, abs=1e-9)
            heading = call[1]
        plan_heading = segment.pose1[2]
        cursor += 1
    assert cursor == len(segments) and done == len(events)
    return moves


@pytest.mark.parametrize("alliance", ALLIANCES)
@pytest.mark.parametrize("routine", ROUTINES, ids=lambda p: p.stem)
def test_every_shipped_routine_reads_back_as_its_plan(routine, alliance):
    plan = shipped_plan(routine, alliance)
    source = export_roadrunner(plan, allow_infeasible=True)
    run_builder(source, plan)
    assert "RoadRunner re-times this path with its" in source and "timing will differ" in source
    assert "public Action build(MecanumDrive drive)" in source


def test_intake_legs_carry_a_velocity_constraint():
    plan = shipped_plan(next(r for r in ROUTINES if r.stem == "red_goal_two_rows"), "red")
    source = export_roadrunner(plan)
    intakes = [a for a in plan.routine.actions if type(a).__name__ == "Intake"]
    assert intakes
    _, calls = read_builder(source)
    caps = [c[5] for c in calls if c[0] == "move" and c[5] is not None]
    assert caps.count(intakes[0].speed_in_per_s) == len(intakes)
    hooks = [c[-1][0] for c in calls if c[0] in ("stop", "marker")]
    assert hooks.count("intakeOn") == hooks.count("intakeOff") == len(intakes)
    # An uncapped trajectory has no constraint.
    assert "VelConstraint" not in export_roadrunner(plan.trajectory)


def test_a_shot_on_the_move_feeds_along_its_pass():
    plan = shipped_plan(next(r for r in ROUTINES if r.stem == "red_goal_three_rows"), "red")
    moving = [s for s in plan.shots if s.on_the_move]
    assert moving
    _, calls = read_builder(export_roadrunner(plan))
    # the feeds are markers along the passes (the first inside its pass, the others where it begins)
    markers = [c for c in calls if c[0] == "marker" and c[2][0] == "feed"]
    assert [c[2] for c in markers] == [("feed", (float(s.balls),)) for s in moving]
    assert any(c[1] > 0.0 for c in markers)
    run_builder(export_roadrunner(plan), plan)  # each where the plan feeds


def test_a_builder_that_does_not_match_the_plan_fails_the_reading():
    plan = shipped_plan(next(r for r in ROUTINES if r.stem == "red_goal_two_rows"), "red")
    source = export_roadrunner(plan)
    for pattern in (
        r"(TranslationalVelConstraint\()([0-9.]+)",
        r"(strafeToLinearHeading\(new Vector2d\()(-?[0-9.]+)",
        r"(\.waitSeconds\()([0-9.]+)",
        r"(new Pose2d\(-?[0-9.]+, -?[0-9.]+, )(-?[0-9.]+)",
    ):
        bad = re.sub(pattern, lambda m: f"{m.group(1)}{float(m.group(2)) + 0.5!r}", source, count=1)
        assert bad != source, pattern
        with pytest.raises(AssertionError):
            run_builder(bad, plan)
    swapped = source.replace("-> intakeOn()", "-> SWAP").replace("-> intakeOff()", "-> intakeOn()")
    swapped = swapped.replace("-> SWAP", "-> intakeOff()")
    with pytest.raises(AssertionError):
        run_builder(swapped, plan)


@pytest.mark.parametrize(
    ("heading", "call"),
    [
        (Linear(), "splineToLinearHeading"),
        (Spline(), "splineToSplineHeading"),
        (Constant(), "splineToConstantHeading"),
    ],
)
def test_curved_legs_end_at_the_waypoints(heading, call):
    waypoints = np.array([[-40.0, -20.0, 0.0], [0.0, 10.0, 0.8], [30.0, -10.0, 0.3]])
    trajectory = plan_path(waypoints, heading=heading)
    source = export_roadrunner(trajectory, class_name="Curve")
    # a call at each waypoint, and between them where RoadRunner's spline would leave the plan's path
    # (tests/test_import_roadrunner.py reads the curve back): each call ends on the plan's path
    assert sum(run_builder(source, trajectory).values()) >= 2
    ends = [c for c in re.findall(r"new (?:Pose2d|Vector2d)\((-?[0-9.e-]+), (-?[0-9.e-]+)", source)]
    path = trajectory.segments[0].path
    on_path = path.eval(np.linspace(0.0, path.length_in, 20001))[:, :2]
    for x, y in ends[1:]:
        assert np.min(np.hypot(*(on_path - [float(x), float(y)]).T)) < 0.01
    for waypoint in waypoints[1:]:
        assert any(np.allclose([float(x), float(y)], waypoint[:2], atol=1e-9) for x, y in ends)
    _, calls = read_builder(source)
    assert {c[1] for c in calls if c[0] == "move"} == {call}
    assert ".setTangent(" in source


@pytest.mark.parametrize("target_rad", [0.3 + math.pi, -0.4, 2.5])
def test_turns_in_place_and_waits(target_rad):
    pose = np.array([10.0, 20.0, 0.3])
    trajectory = turn(pose, target_rad)
    end = trajectory.segments[0].sample_field(np.array([trajectory.duration]))[0][0]
    trajectory = trajectory.then(Trajectory.hold(end, 0.5))
    source = export_roadrunner(trajectory)
    run_builder(source, trajectory)
    _, calls = read_builder(source)
    # half a turn is turn(-pi), the plan's way (turnTo would pick a side by rounding)
    assert [c[0] for c in calls] == ["turn" if abs(end[2] - 0.3) > 3.14 else "turnTo", "wait"]


def test_a_path_that_turns_half_a_circle_gets_a_waypoint_half_way():
    for sign in (1.0, -1.0):
        trajectory = plan_path(np.array([[0.0, 0.0, 0.0], [40.0, 0.0, sign * math.pi]]), heading=Linear())
        assert run_builder(export_roadrunner(trajectory), trajectory) == {0: 2}


def _sampled_data(source: str) -> np.ndarray:
    tree = javalang.parse.parse(source)
    for _, field in tree.filter(javalang.tree.FieldDeclaration):
        if field.declarators[0].name == "DATA":
            chunks = [lit.value[1:-1] for lit in field.declarators[0].initializer.initializers]
            assert all(len(c) < 65535 for c in chunks)
            return np.array([float(cell) for cell in "".join(chunks).split(",")]).reshape(
                -1, len(SAMPLED_COLUMNS)
            )
    raise AssertionError("no DATA")


def _method(tree, name: str):
    return next(m for _, m in tree.filter(javalang.tree.MethodDeclaration) if m.name == name)


@pytest.mark.parametrize("alliance", ALLIANCES)
def test_sampled_form_replays_the_table_and_calls_the_hooks_on_time(alliance):
    plan = shipped_plan(next(r for r in ROUTINES if r.stem == "red_goal_three_rows"), alliance)
    source = export_roadrunner(plan, form="sampled", class_name="Replay1")
    data = _sampled_data(source)
    table = sample_table(plan)
    want = np.stack([table.columns[name] for name in SAMPLED_COLUMNS], axis=1)
    assert data.shape == want.shape
    np.testing.assert_allclose(data, want, atol=1e-12, rtol=0)
    assert f"public static final int N = {want.shape[0]};" in source
    tree = javalang.parse.parse(source)
    # the events: EVENT_T_S is the plan's times, runEvent(i) calls event i's hook
    times = next(
        f.declarators[0].initializer
        for _, f in tree.filter(javalang.tree.FieldDeclaration)
        if f.declarators[0].name == "EVENT_T_S"
    )
    events = robot_events(plan)
    assert [java_number(v) for v in times.initializers] == [e.t_s for e in events]
    calls = [
        (n.member, tuple(java_number(a) for a in n.arguments))
        for _, n in _method(tree, "runEvent").filter(javalang.tree.MethodInvocation)
    ]
    assert calls == [
        (e.hook, () if e.ticks_per_s is None and e.artifacts is None else (e.ticks_per_s or e.artifacts,))
        for e in events
    ]
    # run() logs the three channels, in this order, every loop, with the quickstart's message classes
    run = _method(tree, "run")
    writes = [n for _, n in run.filter(javalang.tree.MethodInvocation) if n.member == "write"]
    assert [w.arguments[0].value.strip('"') for w in writes] == list(LOG_CHANNELS)
    assert [w.arguments[1].type.name for w in writes] == [
        "PoseMessage",
        "PoseMessage",
        "MecanumCommandMessage",
    ]
    command = [a.member for a in writes[2].arguments[1].arguments]
    assert command == ["voltage", "leftFrontPower", "leftBackPower", "rightBackPower", "rightFrontPower"]
    assert ".compute(txWorldTarget, pose, robotVelRobot)" in source and "drive.localizer.getPose()" in source
    assert "drive.pose" not in source.replace("drive.poseHistory", "")
    coarse = _sampled_data(export_roadrunner(plan.trajectory, form="sampled", period_s=0.05))
    assert coarse.shape[0] == sample_table(plan.trajectory, period_s=0.05).columns["t_s"].size


@pytest.mark.parametrize("form", ["builder", "sampled"])
def test_writes_atomically(tmp_path, monkeypatch, form):
    routine_plan = shipped_plan(ROUTINES[0], "red")
    calls = []
    real = _files.write_atomic

    def spy(path, write):
        calls.append(path)
        return real(path, write)

    monkeypatch.setattr("basebot_plan.robot_code.roadrunner.write_atomic", spy)
    target = tmp_path / "BasebotAuto.java"
    source = export_roadrunner(routine_plan, target, form=form)
    assert calls == [target]
    assert target.read_text(encoding="utf-8") == source
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~mask
    assert [p.name for p in tmp_path.iterdir()] == ["BasebotAuto.java"]
    with pytest.raises(ParameterError, match="does not exist"):
        export_roadrunner(routine_plan, tmp_path / "missing" / "A.java", form=form)


@pytest.mark.parametrize("bad", ["1abc", "has space", "", 3, "class", "a-b"])
def test_rejects_bad_class_name(bad):
    with pytest.raises(ParameterError, match="class_name"):
        export_roadrunner(shipped_plan(ROUTINES[0], "red"), class_name=bad)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"form": "kotlin"},
        {"form": None},
        {"period_s": 0.0},
        {"period_s": "0.01"},
        {"path": 3},
        {"package": "org.1x"},
        {"allow_infeasible": 1},
    ],
)
def test_rejects_bad_arguments(kwargs):
    with pytest.raises(ParameterError):
        export_roadrunner(shipped_plan(ROUTINES[0], "red"), **kwargs)


@pytest.mark.parametrize("bad", ["not a plan", None, np.zeros(3)])
def test_rejects_non_trajectory(bad):
    with pytest.raises(ParameterError, match="plan_or_trajectory"):
        export_roadrunner(bad)


def test_a_free_path_is_a_spline_through_its_knots():
    from basebot_plan.motion.optimal import optimize_path
    from basebot_plan.motion.optimal_segment import OptimalSegment

    result = optimize_path(np.array([[-12.0, -63.0, math.pi / 2], [-12.0, 12.0, 0.75 * math.pi]]))
    (segment,) = [s for s in result.trajectory.segments if isinstance(s, OptimalSegment)]
    source = export_roadrunner(result.trajectory, class_name="FreePath")
    moves = run_builder(source, result.trajectory)
    _, calls = read_builder(source)
    assert {c[1] for c in calls if c[0] == "move"} == {"splineToSplineHeading"} and max(moves.values()) >= 20
    # every pose is one of the optimiser's knots, in order, about an inch apart, ending at its end
    knots = segment.pose_knots
    points = [c[2] for c in calls if c[0] == "move"]
    index = [int(np.argmin(np.hypot(*(knots[:, :2] - p).T))) for p in points]
    assert index == sorted(index) and index[-1] == len(knots) - 1
    steps = np.hypot(*np.diff(np.array([knots[0, :2], *points]), axis=0).T)
    assert np.all(steps[:-1] >= 1.0 - 1e-9)


def test_an_infeasible_plan_needs_allow_infeasible_and_says_so_at_the_top():
    plan = shipped_plan(next(r for r in ROUTINES if r.stem == "red_goal_two_rows_two_gates"), "red")
    assert not plan.feasible
    for form in ("builder", "sampled"):
        with pytest.raises(ParameterError, match="not feasible.*allow_infeasible=True"):
            export_roadrunner(plan, form=form)
        header = export_roadrunner(plan, form=form, allow_infeasible=True).split("*/")[0]
        assert "WARNING: THIS ROUTINE IS NOT FEASIBLE" in header
        assert all(c.message in header for c in plan.checks)
