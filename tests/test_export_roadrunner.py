"""Tests of the RoadRunner 1.0 export: both forms parse, poses and samples round-trip, constraints, errors."""

import math
import os
import stat

import javalang
import numpy as np
import pytest

from basebot_plan import _files
from basebot_plan.errors import ParameterError
from basebot_plan.motion.moves import turn
from basebot_plan.motion.paths import Constant, Linear, Spline
from basebot_plan.motion.timing import PathSegment, plan_path
from basebot_plan.motion.trajectory import Trajectory
from basebot_plan.outputs.table import sample_table
from basebot_plan.robot_code.roadrunner import SAMPLED_COLUMNS, export_roadrunner
from basebot_plan.routines.planner import plan_routine
from basebot_plan.routines.routine_file import load_routine

_POSE_CALLS = (
    "strafeToLinearHeading",
    "strafeToSplineHeading",
    "splineToLinearHeading",
    "splineToSplineHeading",
    "splineToConstantHeading",
    "splineTo",
    "turnTo",
)


@pytest.fixture(scope="module")
def routine_plan():
    return plan_routine(load_routine())


def _number(expr) -> float:
    sign = -1.0 if "-" in (expr.prefix_operators or []) else 1.0
    return sign * float(expr.value)


def _creator_numbers(creator) -> list[float]:
    return [_number(a) for a in creator.arguments]


def _start_pose(tree) -> np.ndarray:
    for _, field in tree.filter(javalang.tree.FieldDeclaration):
        if field.declarators[0].name == "START_POSE":
            return np.array(_creator_numbers(field.declarators[0].initializer))
    raise AssertionError("no START_POSE")


def _builder_poses(source: str) -> tuple[np.ndarray, list[tuple[str, np.ndarray]]]:
    """START_POSE (3,) and, per pose-setting builder call in order, (name, pose (3,)): a Vector2d call
    keeps the previous heading (splineTo: its tangent), turnTo keeps the previous position."""
    tree = javalang.parse.parse(source)
    start = _start_pose(tree)
    builder = next(
        node for _, node in tree.filter(javalang.tree.MethodInvocation) if node.member == "actionBuilder"
    )
    assert builder.qualifier == "drive" and builder.arguments[0].member == "START_POSE"
    pose, out = start.copy(), []
    for call in builder.selectors:
        if call.member not in _POSE_CALLS:
            continue
        args = call.arguments
        if call.member == "turnTo":
            pose = np.array([pose[0], pose[1], _number(args[0])])
        else:
            values = _creator_numbers(args[0])
            if len(values) == 3:
                pose = np.array(values)
            elif call.member == "splineTo":
                pose = np.array([*values, _number(args[1])])
            elif call.member == "splineToConstantHeading":
                pose = np.array([*values, pose[2]])
            else:
                pose = np.array([*values, _number(args[1])])
        out.append((call.member, pose))
    return start, out


def _plan_poses(trajectory: Trajectory) -> list[np.ndarray]:
    """Each leg's end pose: per path segment its waypoints after the first, per turn its end pose."""
    out = []
    for segment in trajectory.segments:
        pose0, pose1 = (segment.sample_field(np.array([t]))[0][0] for t in (0.0, segment.duration))
        if isinstance(segment, PathSegment):
            s0, s1 = segment.s_grid_in[0], segment.s_grid_in[-1]
            knots = segment.path.knots_s
            edges = [*(k for k in knots if s0 + 1e-9 < k < s1 - 1e-9), s1]
            out += list(segment.path.eval(np.array(edges)))
        elif abs(pose1[2] - pose0[2]) > 1e-9 or np.hypot(*(pose1[:2] - pose0[:2])) > 1e-9:
            out.append(pose1)
    return out


def _assert_pose_close(got: np.ndarray, want: np.ndarray) -> None:
    np.testing.assert_allclose(got[:2], want[:2], atol=1e-3, rtol=0)
    assert abs(math.remainder(got[2] - want[2], math.tau)) <= 1e-4


def _assert_builder_round_trips(source: str, trajectory: Trajectory) -> list[str]:
    start, calls = _builder_poses(source)
    _assert_pose_close(start, trajectory.start_pose_field)
    want = _plan_poses(trajectory)
    assert len(calls) == len(want)
    for (_, got), pose in zip(calls, want, strict=True):
        _assert_pose_close(got, pose)
    return [name for name, _ in calls]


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


def test_routine_builder_parses_and_round_trips(routine_plan):
    source = export_roadrunner(routine_plan)
    names = _assert_builder_round_trips(source, routine_plan.trajectory)
    # straight legs strafe; the legs that run into and out of a spike row at speed are splines
    assert set(names) == {"strafeToLinearHeading", "splineToSplineHeading"}
    assert "RoadRunner re-times this path with its" in source and "timing will differ" in source
    assert "public static Action build(MecanumDrive drive)" in source
    for shot in routine_plan.shots:
        assert f"feed {shot.balls} artifact(s) at {shot.ticks_per_s:.0f} ticks/s" in source
    feeds = sum(p.what == "feed" for e in routine_plan.timeline for p in e.parts)
    assert source.count(".stopAndAdd(new SleepAction(") == feeds


def test_intake_legs_carry_a_velocity_constraint(routine_plan):
    source = export_roadrunner(routine_plan)
    intakes = [a for a in routine_plan.routine.actions if type(a).__name__ == "Intake"]
    assert intakes
    assert source.count(f"new TranslationalVelConstraint({intakes[0].speed_in_per_s!r})") == len(intakes)
    assert source.count("TODO: start your intake") == len(intakes)
    # the plan runs into each row at speed: a marker starts the intake, no stopAndAdd stops the robot
    assert source.count(".afterDisp(0.0, new InstantAction(() -> { /* TODO: start your intake */ }))") == len(
        intakes
    )
    tree = javalang.parse.parse(source)
    capped = [
        node
        for _, node in tree.filter(javalang.tree.MethodInvocation)
        if node.member == "strafeToLinearHeading" and len(node.arguments) == 3
    ]
    assert len(capped) == len(intakes)
    # An uncapped trajectory has no constraint.
    assert "VelConstraint" not in export_roadrunner(routine_plan.trajectory)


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
    names = _assert_builder_round_trips(source, trajectory) if call != "splineToConstantHeading" else None
    if names is not None:
        assert names == [call, call]
    else:  # a constant heading keeps the start heading: only the positions are the waypoints'
        _, calls = _builder_poses(source)
        assert [n for n, _ in calls] == [call, call]
        for (_, got), want in zip(calls, _plan_poses(trajectory), strict=True):
            np.testing.assert_allclose(got[:2], want[:2], atol=1e-3, rtol=0)
    assert ".setTangent(" in source


def test_turn_and_wait():
    pose = np.array([10.0, 20.0, 0.0])
    trajectory = turn(pose, 1.0).then(Trajectory.hold(np.array([10.0, 20.0, 1.0]), 0.5))
    source = export_roadrunner(trajectory)
    assert _assert_builder_round_trips(source, trajectory) == ["turnTo"]
    assert ".waitSeconds(0.5)" in source


def test_sampled_form_replays_the_table(routine_plan):
    source = export_roadrunner(routine_plan, form="sampled", class_name="Replay1")
    data = _sampled_data(source)
    table = sample_table(routine_plan)
    want = np.stack([table.columns[name] for name in SAMPLED_COLUMNS], axis=1)
    assert data.shape == want.shape
    np.testing.assert_allclose(data, want, atol=1e-6, rtol=0)
    assert f"public static final int N = {want.shape[0]};" in source
    assert "replays the planned timing exactly" in source.lower()
    for needle in (
        "new HolonomicController(",
        ".compute(txWorldTarget, drive.pose",
        "drive.kinematics.inverse(",
    ):
        assert needle in source
    assert "public boolean run(@NonNull TelemetryPacket p)" in source
    coarse = _sampled_data(export_roadrunner(routine_plan.trajectory, form="sampled", period_s=0.05))
    assert coarse.shape[0] == sample_table(routine_plan.trajectory, period_s=0.05).columns["t_s"].size


@pytest.mark.parametrize("form", ["builder", "sampled"])
def test_writes_atomically(tmp_path, routine_plan, monkeypatch, form):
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
def test_rejects_bad_class_name(routine_plan, bad):
    with pytest.raises(ParameterError, match="class_name"):
        export_roadrunner(routine_plan, class_name=bad)


@pytest.mark.parametrize(
    "kwargs",
    [{"form": "kotlin"}, {"form": None}, {"period_s": 0.0}, {"period_s": "0.01"}, {"path": 3}],
)
def test_rejects_bad_arguments(routine_plan, kwargs):
    with pytest.raises(ParameterError):
        export_roadrunner(routine_plan, **kwargs)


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
    start, calls = _builder_poses(source)
    _assert_pose_close(start, segment.pose_knots[0])
    assert {name for name, _ in calls} == {"splineToSplineHeading"} and len(calls) >= 20
    # every pose is one of the optimiser's knots, in order, about an inch apart, ending at its end
    knots = segment.pose_knots
    index = [int(np.argmin(np.hypot(*(knots[:, :2] - pose[:2]).T))) for _, pose in calls]
    assert index == sorted(index) and index[-1] == len(knots) - 1
    for (_, pose), k in zip(calls, index, strict=True):
        _assert_pose_close(pose, knots[k])
    steps = np.hypot(*np.diff(np.array([start, *(p for _, p in calls)])[:, :2], axis=0).T)
    assert np.all(steps[:-1] >= 1.0 - 1e-9)
