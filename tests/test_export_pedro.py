"""Tests of the Pedro Pathing export: the Java parses, its control points reproduce the path, the frame."""

import math
import os
import stat
from math import comb

import javalang
import numpy as np
import pytest

from basebot_plan.errors import ParameterError
from basebot_plan.motion.moves import turn
from basebot_plan.motion.paths import Constant, Linear, Spline, Tangent
from basebot_plan.motion.timing import PathSegment, plan_path
from basebot_plan.motion.trajectory import Trajectory
from basebot_plan.robot_code.pedro import bezier_pieces, export_pedro, field_to_pedro, pedro_to_field
from basebot_plan.routines.planner import plan_routine
from basebot_plan.routines.routine_file import load_routine


@pytest.fixture(scope="module")
def routine_plan():
    return plan_routine(load_routine())


def _curved_waypoints() -> np.ndarray:
    """Waypoints (3, 3) of a curve across the middle of the field."""
    return np.array([[-40.0, -20.0, 0.0], [0.0, 10.0, 0.8], [30.0, -10.0, 0.3]])


def _de_casteljau(points: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Bezier curve with control points (n + 1, 2) at u (M,) -> (M, 2), by repeated lerps."""
    p = np.broadcast_to(points, (u.size, *points.shape)).copy()
    for _ in range(points.shape[0] - 1):
        p = (1.0 - u)[:, None, None] * p[:, :-1] + u[:, None, None] * p[:, 1:]
    return p[:, 0]


def _legs(source: str) -> list[list[tuple[str, np.ndarray]]]:
    """Per ``legs[i] = ...`` statement, its curves as (kind, control points (n, 2) in Pedro's frame)."""
    tree = javalang.parse.parse(source)
    legs = []
    for _, node in tree.filter(javalang.tree.Assignment):
        curves = []
        for _, creator in node.value.filter(javalang.tree.ClassCreator):
            if creator.type.name in ("BezierLine", "BezierCurve"):
                points = [[_number(a) for a in pose.arguments] for pose in creator.arguments]
                curves.append((creator.type.name, np.array(points)))
        legs.append(curves)
    return legs


def _number(expr) -> float:
    sign = -1.0 if "-" in (expr.prefix_operators or []) else 1.0
    return sign * float(expr.value)


def _path_segments(trajectory: Trajectory) -> list[PathSegment]:
    return [s for s in trajectory.segments if isinstance(s, PathSegment)]


def _runs(trajectory: Trajectory) -> list[list[PathSegment]]:
    """The path segments grouped as the robot drives them without stopping: a segment joins the group
    before when the segment before it is a path that ends moving (the plan runs on at speed)."""
    runs, previous = [], None
    for segment in trajectory.segments:
        if isinstance(segment, PathSegment):
            moving = (
                isinstance(previous, PathSegment)
                and np.hypot(*previous.sample_field(np.array([previous.duration]))[1][0, :2]) > 1e-6
            )
            if moving:
                runs[-1].append(segment)
            else:
                runs.append([segment])
        previous = segment
    return runs


def _assert_legs_reproduce(source: str, trajectory: Trajectory) -> None:
    legs = _legs(source)
    runs = _runs(trajectory)
    assert len(legs) == len(runs)
    u = np.linspace(0.0, 1.0, 41)
    for curves, run in zip(legs, runs, strict=True):
        spans = []  # (segment, lo, hi) per curve, in order
        for segment in run:
            s_start, s_end = float(segment.s_grid_in[0]), float(segment.s_grid_in[-1])
            points = bezier_pieces(segment.path, s_start, s_end)
            straight = len(curves) > len(spans) and curves[len(spans)][0] == "BezierLine"
            if straight:
                edges = [
                    s_start,
                    *(k for k in segment.path.knots_s if s_start + 1e-9 < k < s_end - 1e-9),
                    s_end,
                ]
            else:
                edges = [*points.s_lo_in, points.s_hi_in[-1]]
            spans += [(segment, lo, hi) for lo, hi in zip(edges[:-1], edges[1:], strict=True)]
        assert len(curves) == len(spans)
        for (kind, points_pedro), (segment, lo, hi) in zip(curves, spans, strict=True):
            assert points_pedro.shape == ((2, 2) if kind == "BezierLine" else (6, 2))
            got = _de_casteljau(pedro_to_field(points_pedro), u)
            want = segment.path.eval(lo + u * (hi - lo))[:, :2]
            # a line is the plan's path within STRAIGHT_TOL_IN (a row's pass in a joined path), a curve exact
            np.testing.assert_allclose(got, want, atol=1e-3 if kind == "BezierLine" else 1e-6, rtol=0)


def test_frame_by_hand():
    np.testing.assert_allclose(field_to_pedro(np.array([0.0, 0.0])), [72.0, 72.0])
    # decode-field.md: Pedro's origin is the audience (+x) / red wall (y = -72) corner.
    np.testing.assert_allclose(field_to_pedro(np.array([72.0, -72.0])), [0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(field_to_pedro(np.array([-72.0, 72.0])), [144.0, 144.0])
    np.testing.assert_allclose(field_to_pedro(np.array([10.0, 20.0, math.pi / 2])), [92.0, 62.0, 0.0])
    # Facing the back wall (-x) in the field is facing -y_p, i.e. -90 deg... less 90: heading pi - pi/2.
    np.testing.assert_allclose(field_to_pedro(np.array([0.0, 0.0, math.pi]))[2], math.pi / 2)
    pose = np.random.default_rng(1).uniform(-72, 72, (20, 3))
    np.testing.assert_allclose(pedro_to_field(field_to_pedro(pose)), pose, atol=1e-12)


def test_power_to_bezier_matches_formula():
    trajectory = plan_path(_curved_waypoints())
    path = _path_segments(trajectory)[0].path
    pieces = bezier_pieces(path, 0.0, path.length_in)
    i = len(pieces.s_lo_in) // 2
    lo, hi = pieces.s_lo_in[i], pieces.s_hi_in[i]
    h = hi - lo
    a = [path.translation(lo, k) * h**k / math.factorial(k) for k in range(6)]
    by_formula = [sum(comb(j, k) / comb(5, k) * a[k] for k in range(j + 1)) for j in range(6)]
    np.testing.assert_allclose(pieces.control_points_field[i], by_formula, atol=1e-12)
    u = np.linspace(0.0, 1.0, 101)
    for i in range(len(pieces.s_lo_in)):
        lo, hi = pieces.s_lo_in[i], pieces.s_hi_in[i]
        got = _de_casteljau(pieces.control_points_field[i], u)
        np.testing.assert_allclose(got, path.eval(lo + u * (hi - lo))[:, :2], atol=1e-9, rtol=0)


def test_routine_plan_exports_one_leg_per_drive_from_rest_to_rest(routine_plan):
    source = export_pedro(routine_plan)
    javalang.parse.parse(source)
    driving = [p for e in routine_plan.timeline for p in e.parts if p.what in ("drive", "intake")]
    assert len(driving) == len(_path_segments(routine_plan.trajectory))
    # the parts the plan runs through at speed (into and out of each row) share one PathChain
    runs = _runs(routine_plan.trajectory)
    assert len(_legs(source)) == len(runs) < len(driving)
    assert f"LEG_COUNT = {len(runs)};" in source
    assert source.count("(no stop: the same PathChain)") == len(driving) - len(runs)
    _assert_legs_reproduce(source, routine_plan.trajectory)
    shot = routine_plan.shots[0]
    assert f"feed {shot.balls} artifact(s) at {shot.ticks_per_s:.0f} ticks/s" in source
    assert source.count("// wait") == sum(
        p.what in ("feed", "flywheel", "wait") for e in routine_plan.timeline for p in e.parts
    )
    start = field_to_pedro(routine_plan.trajectory.start_pose_field)
    assert f"START_POSE = new Pose({start[0]:.1f}, {start[1]:.1f}," in source


@pytest.mark.parametrize("heading", [Spline(), Linear(), Constant(), Tangent(), Tangent(math.pi)])
def test_curved_legs_are_exact_quintics(heading):
    waypoints = _curved_waypoints()
    if isinstance(heading, Tangent):
        waypoints[0, 2] = math.atan2(30.0, 40.0) + heading.offset_rad  # no start blend
    trajectory = plan_path(waypoints, heading=heading)
    source = export_pedro(trajectory)
    javalang.parse.parse(source)
    assert "BezierCurve" in source and "BezierLine" not in source
    _assert_legs_reproduce(source, trajectory)
    expected = {
        Spline: ".setLinearHeadingInterpolation(",
        Linear: ".setLinearHeadingInterpolation(",
        Constant: ".setConstantHeadingInterpolation(",
        Tangent: ".setTangentHeadingInterpolation()",
    }[type(heading)]
    assert expected in source
    assert (".setReversed()" in source) == (heading == Tangent(math.pi))
    if isinstance(heading, Spline):
        assert "Pedro turns linearly in t" in source


def test_linear_heading_ends_in_pedro_frame():
    trajectory = plan_path(np.array([[0.0, 0.0, 0.0], [20.0, 10.0, 1.0]]), heading=Linear())
    source = export_pedro(trajectory)
    assert "new BezierLine(new Pose(72.0, 72.0), new Pose(82.0, 52.0))" in source
    start, end = (f"{math.remainder(h - math.pi / 2, math.tau):.10f}".rstrip("0") for h in (0.0, 1.0))
    assert f".setLinearHeadingInterpolation({start}, {end})" in source
    assert "Pedro turns linearly" not in source  # Linear on a line is linear in Pedro's t too


def test_turn_in_place_and_hold_are_comments():
    pose = np.array([10.0, 20.0, 0.0])
    trajectory = turn(pose, 1.0).then(Trajectory.hold(np.array([10.0, 20.0, 1.0]), 0.5))
    source = export_pedro(trajectory, class_name="TurnOnly")
    javalang.parse.parse(source)
    assert "public class TurnOnly" in source and "LEG_COUNT = 0;" in source
    assert f"follower.turnTo({math.remainder(1.0 - math.pi / 2, math.tau):.10f}".rstrip("0") in source
    assert "// wait 0.500 s" in source


def test_writes_atomically_with_ordinary_permissions(tmp_path, routine_plan):
    target = tmp_path / "BasebotAuto.java"
    source = export_pedro(routine_plan, target)
    assert target.read_text(encoding="utf-8") == source
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~mask
    assert [p.name for p in tmp_path.iterdir()] == ["BasebotAuto.java"]
    with pytest.raises(ParameterError, match="does not exist"):
        export_pedro(routine_plan, tmp_path / "missing" / "A.java")


@pytest.mark.parametrize("bad", ["1abc", "has space", "", 3])
def test_rejects_bad_class_name(routine_plan, bad):
    with pytest.raises(ParameterError, match="class_name"):
        export_pedro(routine_plan, class_name=bad)


def test_rejects_non_trajectory():
    with pytest.raises(ParameterError):
        export_pedro("not a plan")


def test_a_free_path_is_exported_as_its_exact_quadratic_pieces():
    from basebot_plan.motion.optimal import optimize_path
    from basebot_plan.motion.optimal_segment import OptimalSegment

    result = optimize_path(np.array([[-12.0, -63.0, math.pi / 2], [-12.0, 12.0, 0.75 * math.pi]]))
    assert result.optimized
    (segment,) = [s for s in result.trajectory.segments if isinstance(s, OptimalSegment)]
    source = export_pedro(result.trajectory, class_name="FreePath")
    (curves,) = _legs(source)
    t = segment.t_knots_s
    moving = [
        k
        for k in range(len(t) - 1)
        if np.hypot(*np.diff(segment.pose_knots[k : k + 2, :2], axis=0)[0]) > 1e-9
    ]
    assert len(curves) == len(moving)
    u = np.linspace(0.0, 1.0, 11)
    for (kind, points_pedro), k in zip(curves, moving, strict=True):
        assert kind == "BezierCurve" and points_pedro.shape == (3, 2)
        got = _de_casteljau(pedro_to_field(np.column_stack([points_pedro, np.zeros(3)]))[:, :2], u)
        want = segment.sample_field(t[k] + u * (t[k + 1] - t[k]))[0][:, :2]
        np.testing.assert_allclose(got, want, atol=1e-6, rtol=0)
