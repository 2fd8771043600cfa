"""Minimum-time free paths (basebot_plan.motion.optimal).

Oracles: ``plan_path`` (toppra) on the same waypoints, which the optimum may never be slower than (the
bench's routes and the seed: tests/test_optimal_seed.py); the closed-form time of a straight
rest-to-rest line; the independent ``validate`` (with the field) on every answer; a dense point sampling
of the footprint against circle obstacles; ``shot_feasibility`` at a region pass-through; finite
differences of the sampled segment.
"""

import math

import numpy as np
import pytest

from basebot_plan.errors import InfeasiblePathError, ParameterError
from basebot_plan.field import ConvexPolygon, load_field
from basebot_plan.footprint import KeepOutCircle, circle_depths_in, footprint_corners
from basebot_plan.motion.field_check import field_collisions
from basebot_plan.motion.optimal import optimize_path
from basebot_plan.motion.optimal_nlp import _robot_twist_sx
from basebot_plan.motion.optimal_segment import OptimalSegment
from basebot_plan.motion.passes import PassPoint, PassPose, PassRegion
from basebot_plan.motion.paths import Constant
from basebot_plan.motion.standard_paths import STANDARD_PATHS
from basebot_plan.motion.timing import plan_path
from basebot_plan.motion.trajectory import robot_twist
from basebot_plan.motion.validation import validate
from basebot_plan.params import RobotParams
from basebot_plan.shots.feasibility import shot_feasibility
from basebot_plan.shots.planner import plan_shot
from basebot_plan.shots.regions import shot_region

FIELD = load_field()
ROBOT = RobotParams()
HALF_PI = 0.5 * math.pi

ROUTES = {path.name: np.array(path.waypoints) for path in STANDARD_PATHS}  # the bench's routes


def test_a_straight_line_takes_its_closed_form_time():
    # triangle profile: +50 then -30 in/s^2, never reaching 50 in/s on 48 in
    a1, a2, d = 50.0, 30.0, 48.0
    peak = math.sqrt(2.0 * d / (1.0 / a1 + 1.0 / a2))
    closed = peak / a1 + peak / a2  # 2.2627 s
    line = np.array([[0.0, 0.0, 0.0], [d, 0.0, 0.0]])
    # 24 intervals put the switch (3/8 of the way) on a knot: the optimum is the closed form exactly
    exact = optimize_path(line, heading=Constant(), knots=24)
    assert exact.optimized
    assert exact.duration_s == pytest.approx(closed, rel=1e-6)
    assert validate(exact.trajectory).ok()
    # otherwise the switch falls inside an interval: a little slower, never faster
    between = optimize_path(line, heading=Constant(), knots=30)
    solved = between.planner.trajectory(between.solution[0], np.zeros(6))[0].duration
    assert closed * (1 - 1e-7) < solved < closed * 1.002
    # ... and slower than toppra's exact answer, so the result falls back to it and says so
    assert not between.optimized and between.status == "fallback"
    assert between.duration_s == pytest.approx(plan_path(line, heading=Constant()).duration, rel=1e-12)
    assert "slower than the seed's" in between.reason and between.trajectory is between.seed


def _circle_clear(trajectory, centre, radius, dt_s=2e-3):
    """Every point of the footprint (a 1 in lattice of its rectangle) stays at least ``radius`` from
    ``centre`` along the trajectory: an oracle independent of the optimiser's own clearance check."""
    t = np.arange(0.0, trajectory.duration, dt_s)
    pose = trajectory.sample(t).pose_field
    corners = footprint_corners(pose, ROBOT)  # (N, 4, 2): corner 0 + u (corner 1 - 0) + v (corner 3 - 0)
    u, v = np.meshgrid(np.linspace(0.0, 1.0, 19), np.linspace(0.0, 1.0, 19))
    u, v = u.ravel(), v.ravel()
    points = (
        corners[:, None, 0]
        + u[None, :, None] * (corners[:, None, 1] - corners[:, None, 0])
        + v[None, :, None] * (corners[:, None, 3] - corners[:, None, 0])
    )
    return float(np.min(np.linalg.norm(points - centre, axis=-1))) - radius


def test_a_leg_around_another_robot_is_found_valid_and_faster_than_the_via_point_path():
    start, end = np.array([-24.0, 0.0, 0.0]), np.array([36.0, 0.0, 0.0])
    robot_in_the_way = (6.0, 0.0, 9.0)
    via = np.array([6.0, 24.0, 0.0])  # the spline through y = 23 in still clips the other robot
    via_path = plan_path(np.array([start, via, end]))
    assert _circle_clear(via_path, np.array(robot_in_the_way[:2]), robot_in_the_way[2]) > 0.0
    result = optimize_path(
        np.array([start, via, end]),
        field=FIELD,
        obstacles=[robot_in_the_way],
        passes=[PassPoint((6.0, 24.0), radius_in=30.0)],  # the via point is only a hint
    )
    assert result.optimized
    assert _circle_clear(result.trajectory, np.array(robot_in_the_way[:2]), robot_in_the_way[2]) > 0.0
    assert validate(result.trajectory, field=FIELD).ok()
    assert result.duration_s < via_path.duration


def test_a_leg_past_a_goal_base_keeps_the_footprint_off_it():
    waypoints = np.array([[-60.0, 30.0, HALF_PI], [-36.0, 62.0, 0.0]])
    straight = plan_path(waypoints)
    assert [c.obstacle for c in field_collisions(straight, FIELD)] == ["red_goal"]  # plan_path clips it
    result = optimize_path(waypoints, field=FIELD)
    report = validate(result.trajectory, field=FIELD)
    assert result.optimized and report.ok() and not report.collisions, str(report)
    assert result.duration_s < straight.duration


def test_a_shot_anywhere_in_the_near_zone_beats_the_shot_planners_pose_then_plan_path():
    start, end = np.array([-12.0, -63.0, HALF_PI]), np.array([12.0, 40.0, HALF_PI])
    shot = plan_shot(start, field=FIELD).pose_field
    baseline = plan_path(np.array([start, shot])).then(plan_path(np.array([shot, end])))
    result = optimize_path(np.array([start, shot, end]), field=FIELD, passes=[shot_region(FIELD)])
    assert result.optimized
    assert validate(result.trajectory, field=FIELD).ok()
    assert result.duration_s < baseline.duration
    at = result.trajectory.sample(result.waypoint_times_s[1])
    assert np.allclose(at.vel_field, 0.0, atol=1e-6)  # at rest for the shot
    feasibility = shot_feasibility(at.pose_field, field=FIELD)
    # the zone edge is met to the solver's tolerance; every other condition of the shot holds outright
    assert feasibility.feasible or {f.reason for f in feasibility.failures} == {"outside_launch_zone"}
    assert FIELD.zone("near").polygon.contains(at.pose_field[:2], tol_in=1e-5)


def test_a_pinned_pass_through_pose_is_met_exactly():
    waypoints = np.array([[-40.0, -40.0, 0.0], [0.0, 0.0, 1.0], [40.0, -30.0, 0.0]])
    result = optimize_path(waypoints, passes=[PassPose((0.0, 0.0, 1.0), stop=True)])
    at = result.trajectory.sample(result.waypoint_times_s[1])
    assert np.allclose(at.pose_field, [0.0, 0.0, 1.0], atol=1e-6)
    assert np.allclose(at.vel_field, 0.0, atol=1e-6)
    assert validate(result.trajectory).ok()
    # within 6 in of the point, the heading within 1.0 +- 0.1 rad, moving through
    near = optimize_path(
        waypoints, passes=[PassPoint((0.0, 0.0), radius_in=6.0, heading_rad=1.0, heading_tol_rad=0.1)]
    )
    at = near.trajectory.sample(near.waypoint_times_s[1])
    assert np.hypot(*at.pose_field[:2]) <= 6.0 + 1e-6
    assert abs(at.pose_field[2] - 1.0) <= 0.1 + 1e-6
    assert near.duration_s < result.duration_s and validate(near.trajectory).ok()


def test_few_knots_slip_between_them_and_are_tightened_until_valid():
    # a half turn on 30 in with 5 intervals: the wheels slip 2.6 % over their limit between knots
    result = optimize_path(np.array([[0.0, 0.0, 0.0], [30.0, 0.0, math.pi]]), knots=5)
    assert result.refinements and "wheel_speed ratio" in result.refinements[0]
    assert validate(result.trajectory).ok()


def test_infeasible_boundary_conditions_name_the_limit():
    line = np.array([[0.0, 0.0, 0.0], [48.0, 0.0, 0.0]])
    with pytest.raises(ParameterError, match="start_vel .* breaks the wheel_speed limit"):
        optimize_path(line, start_vel=[60.0, 0.0, 0.0])
    with pytest.raises(ParameterError, match="end_vel .* breaks the angular_speed limit"):
        optimize_path(line, end_vel=[0.0, 0.0, 4.0])
    with pytest.raises(InfeasiblePathError, match="red_goal"):
        optimize_path(np.array([[-40.0, 40.0, 0.0], [-62.0, 62.0, 0.0]]), field=FIELD)
    with pytest.raises(InfeasiblePathError, match="walls"):
        optimize_path(np.array([[0.0, 0.0, 0.0], [0.0, 68.0, 0.0]]), field=FIELD)
    # a region no point of which is at the asked distance from the point it faces: IPOPT's verdict
    square = ConvexPolygon.from_points([[-10.0, -10.0], [10.0, -10.0], [10.0, 10.0], [-10.0, 10.0]])
    region = PassRegion(square, face_in=(0.0, 60.0), distance_range_in=(100.0, 120.0))
    verdict = (
        r"IPOPT reports Infeasible_Problem_Detected; the row violated most is the region at waypoints\[1\]"
    )
    with pytest.raises(InfeasiblePathError, match=verdict) as info:
        optimize_path(np.array([[-30.0, 0.0, 0.0], [0.0, 0.0, 0.0], [30.0, 0.0, 0.0]]), passes=[region])
    assert info.value.return_code == "Infeasible_Problem_Detected"
    # 45 in/s toward the wall 9 in away cannot stop (33.75 in at 30 in/s^2) nor turn away in time: the
    # answers on 8 and then 16 intervals keep their knots on the field but leave it between them, and the
    # seed cannot stand in (plan_path cannot start at that speed): the error names the walls
    with pytest.raises(
        InfeasiblePathError, match=r"refined from 8 to 16 intervals \| solve 1: the footprint enters walls"
    ):
        optimize_path(
            np.array([[0.0, 54.0, HALF_PI], [0.0, 0.0, HALF_PI]]), start_vel=[0.0, 45.0, 0.0], knots=8
        )


def test_bad_arguments_are_parameter_errors():
    line = np.array([[0.0, 0.0, 0.0], [48.0, 0.0, 0.0]])
    with pytest.raises(ParameterError, match="passes must have one entry per interior waypoint"):
        optimize_path(line, passes=[PassPoint((1.0, 1.0))])
    with pytest.raises(ParameterError, match="knots"):
        optimize_path(line, knots=2)
    with pytest.raises(ParameterError, match="start_vel"):
        optimize_path(line, start_vel=[1.0, math.nan, 0.0])
    with pytest.raises(ParameterError, match="warm_start"):
        optimize_path(line, warm_start="previous")
    with pytest.raises(ParameterError, match="PassPoint.radius_in"):
        PassPoint((0.0, 0.0), radius_in=-1.0)


def test_a_warm_start_reuses_the_problem_and_converges_in_fewer_iterations():
    waypoints = ROUTES["wall to shooting spot"]
    first = optimize_path(waypoints, field=FIELD)
    moved = waypoints + [[2.0, 0.0, 0.0], [0.0, -1.0, 0.1]]  # re-plan from where the robot is now
    warm = optimize_path(moved, field=FIELD, warm_start=first)
    cold = optimize_path(moved, field=FIELD, knots=first.knots)
    # one built problem per shape (issue 24): the cold solve of the same shape reuses it too, from the seed
    assert warm.planner is first.planner and cold.planner is first.planner
    assert warm.optimized and cold.optimized
    assert warm.iterations < cold.iterations
    assert warm.duration_s == pytest.approx(cold.duration_s, rel=1e-5)
    assert validate(warm.trajectory, field=FIELD).ok()


def test_a_problem_is_built_once_per_shape_and_the_oldest_dropped(monkeypatch):
    from basebot_plan.motion import optimal

    monkeypatch.setattr(optimal, "_BUILT", type(optimal._BUILT)())
    monkeypatch.setattr(optimal, "BUILT_PROBLEMS_KEPT", 1)
    waypoints = ROUTES["wall to shooting spot"]
    first = optimize_path(waypoints, field=FIELD)
    again = optimize_path(waypoints + [[3.0, 2.0, 0.0], [-2.0, 1.0, -0.1]], field=FIELD, knots=first.knots)
    assert again.planner is first.planner and again.optimized  # the same shape: not built again
    other = optimize_path(waypoints, knots=first.knots + 4)  # another shape (knots, no field walls)
    assert other.planner is not first.planner
    assert list(optimal._BUILT.values()) == [other.planner]  # one kept: the oldest was dropped
    assert optimize_path(waypoints, field=FIELD, knots=first.knots).planner is not first.planner


def test_the_segment_samples_its_scheme_exactly():
    rng = np.random.default_rng(7)
    dt = rng.uniform(0.05, 0.2, size=8)
    controls = rng.normal(0.0, 20.0, size=(8, 3))
    start_pose, start_vel = np.array([1.0, -2.0, 0.3]), np.array([5.0, -3.0, 0.5])
    segment = OptimalSegment.integrate(start_pose, start_vel, dt, controls)
    # one interval by hand: q = q0 + v0 t + a t^2 / 2
    t0 = 0.5 * dt[0]
    pose, vel, acc = segment.sample_field(np.array([t0]))
    assert np.allclose(pose[0], start_pose + start_vel * t0 + 0.5 * controls[0] * t0**2)
    assert np.allclose(vel[0], start_vel + controls[0] * t0)
    assert np.allclose(acc[0], controls[0])
    # finite differences of the sampled pose are the sampled velocity, and of the velocity the acceleration
    t = rng.uniform(0.0, segment.duration, size=200)
    h = 1e-6
    p_plus, v_plus, _ = segment.sample_field(t + h)
    p_minus, v_minus, _ = segment.sample_field(t - h)
    _, v, a = segment.sample_field(t)
    assert np.allclose((p_plus - p_minus) / (2 * h), v, atol=1e-5)
    knots = segment.t_knots_s
    inside = np.min(np.abs(t[:, None] - knots[None, :]), axis=1) > 2 * h  # a jumps at the knots
    assert np.allclose(((v_plus - v_minus) / (2 * h))[inside], a[inside], atol=1e-4)
    # C1 at every knot: position and velocity continuous
    k = knots[1:-1]
    before, after = segment.sample_field(k - 1e-9), segment.sample_field(k + 1e-9)
    assert np.allclose(before[0], after[0], atol=1e-6) and np.allclose(before[1], after[1], atol=1e-6)


def test_the_optimal_segment_sampled_through_a_trajectory_matches_its_knots():
    result = optimize_path(ROUTES["48 in turning 90 deg"])
    x, _, _ = result.planner.unpack(result.solution[0])
    (segment,) = result.trajectory.segments
    sample = result.trajectory.sample(segment.t_knots_s)
    assert np.allclose(sample.pose_field, x[:, 0:3], atol=1e-6)
    assert np.allclose(sample.vel_field, x[:, 3:6], atol=1e-6)


def test_the_casadi_robot_twist_equals_the_trajectory_module_s():
    import casadi as ca

    rng = np.random.default_rng(3)
    theta, vel, acc = ca.SX.sym("theta"), ca.SX.sym("vel", 3), ca.SX.sym("acc", 3)
    twist = ca.Function("twist", [theta, vel, acc], list(_robot_twist_sx(theta, vel, acc)))
    for _ in range(20):
        pose = np.array([0.0, 0.0, rng.uniform(-10.0, 10.0)])
        v, a = rng.normal(0.0, 30.0, size=3), rng.normal(0.0, 100.0, size=3)
        v_sx, a_sx = (np.array(o).ravel() for o in twist(pose[2], v, a))
        v_np, a_np = robot_twist(pose, v, a)
        assert np.allclose(v_sx, v_np) and np.allclose(a_sx, a_np)


def test_a_leg_can_start_and_end_moving_and_join_the_trajectories_around_it():
    first = optimize_path(np.array([[-40.0, -40.0, 0.0], [0.0, 0.0, 1.0]]), end_vel=[20.0, 10.0, 0.5])
    end = first.trajectory.sample(first.duration_s)
    assert np.allclose(end.vel_field, [20.0, 10.0, 0.5], atol=1e-6)
    second = optimize_path(
        np.array([end.pose_field, [40.0, -30.0, 0.0]]), start_vel=end.vel_field, start_tangent_rad=0.46
    )
    joined = first.trajectory.then(second.trajectory)  # within JOIN_TOL, or then() raises
    report = validate(joined)
    assert report.ok(), str(report)
    assert first.optimized and second.optimized


def test_random_legs_are_valid_and_never_slower_than_plan_path():
    rng = np.random.default_rng(11)
    for _ in range(3):
        xy = rng.uniform(-50.0, 50.0, size=(2, 2))
        if np.hypot(*(xy[1] - xy[0])) < 12.0:
            xy[1] = -xy[0]
        waypoints = np.column_stack([xy, rng.uniform(-math.pi, math.pi, size=2)])
        result = optimize_path(waypoints, field=FIELD)
        assert validate(result.trajectory, field=FIELD).ok()
        assert result.duration_s <= plan_path(waypoints).duration


def test_circle_depths_by_hand():
    circles = [KeepOutCircle(20.0, 0.0, 5.0), KeepOutCircle(5.0, 0.0, 5.0)]
    square = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.25 * math.pi]])
    depths = circle_depths_in(square, circles, ROBOT)  # an 18 x 18 in footprint
    assert depths[0, 0] == pytest.approx(5.0 - 11.0)  # 11 in from the front face
    assert depths[1, 0] == pytest.approx(5.0 - (20.0 - 9.0 * math.sqrt(2.0)))  # from the front corner
    assert depths[0, 1] == pytest.approx(5.0 + 4.0)  # centre inside, 4 in from the front face


def test_the_casadi_corners_equal_the_field_check_s():
    import casadi as ca

    result = optimize_path(ROUTES["48 in turning 90 deg"], knots=8)
    corners = result.planner._corner_function()
    rng = np.random.default_rng(5)
    poses = np.column_stack([rng.uniform(-60.0, 60.0, size=(20, 2)), rng.uniform(-7.0, 7.0, size=20)])
    for pose in poses:
        mine = np.array(corners(ca.DM(np.concatenate([pose, np.zeros(3)])))).reshape(4, 2)
        assert np.allclose(mine, footprint_corners(pose[None, :], ROBOT)[0])
