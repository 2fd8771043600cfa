"""toppra timing: limits hold between grid points, time optimality, grid accuracy, failures."""

import math
import re

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from toppra.algorithm.algorithm import ParameterizationReturnCode

from basebot_plan.errors import InfeasiblePathError, ParameterError
from basebot_plan.field import load_field
from basebot_plan.motion.constraints import LateralAccel, SpeedCap, WheelAccel, default_constraints
from basebot_plan.motion.moves import turn
from basebot_plan.motion.paths import Constant, Face, Linear, Spline, Tangent, make_path
from basebot_plan.motion.timing import GridOptions, PathSegment, make_grid, plan_path, time_path, time_piece
from basebot_plan.motion.trajectory import Trajectory
from basebot_plan.motion.validation import validate
from basebot_plan.params import DriveModel, MotionLimits, RobotParams
from basebot_plan.robot.kinematics import MecanumKinematics

LIMITS = MotionLimits()
KINEMATICS = MecanumKinematics.from_drive(DriveModel())
GOAL = (-58.3727, 55.6425)


def _independent_ratios(trajectory: Trajectory, dt_s: float = 1e-3) -> dict[str, float]:
    """Worst ratio of each limit from densely sampled field states, by our own kinematics."""
    parts = []
    for seg in trajectory.segments:
        t = np.append(np.arange(0.0, seg.duration, dt_s), seg.duration)
        parts.append(seg.sample_field(t))
    pose, vel, acc = (np.concatenate(p) for p in zip(*parts, strict=True))
    c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
    vel_robot = np.column_stack([c * vel[:, 0] + s * vel[:, 1], -s * vel[:, 0] + c * vel[:, 1], vel[:, 2]])
    wheels = KINEMATICS.inverse(vel_robot)
    speed = np.hypot(vel[:, 0], vel[:, 1])
    moving = speed > 1e-3
    a_t = (acc[moving, 0] * vel[moving, 0] + acc[moving, 1] * vel[moving, 1]) / speed[moving]
    return {
        "wheel_speed": np.max(np.abs(wheels)) / LIMITS.max_wheel_speed_in_per_s,
        "tangential_accel": max(
            np.max(a_t / LIMITS.max_accel_in_per_s2, initial=0.0),
            np.max(a_t / LIMITS.min_accel_in_per_s2, initial=0.0),
        ),
        "angular_speed": np.max(np.abs(vel[:, 2])) / LIMITS.max_angular_speed_rad_per_s,
        "angular_accel": np.max(np.abs(acc[:, 2])) / LIMITS.max_angular_accel_rad_per_s2,
    }


def _assert_within_limits(trajectory: Trajectory) -> None:
    ours = _independent_ratios(trajectory)
    report = validate(trajectory)
    for name, ratio in ours.items():
        assert ratio <= 1.005, (name, ratio)
        assert report.worst_ratio(name) <= 1.005, (name, report.worst_ratio(name))
    assert report.ok(tol=1.005), str(report)


MODES = st.sampled_from(
    [Spline(), Tangent(), Tangent(math.pi), Tangent(1.0), Constant(), Linear(), Spline(), Face(GOAL)]
)


@st.composite
def waypoint_sets(draw):
    n = draw(st.integers(2, 4))
    xy = np.array(draw(st.lists(st.tuples(st.floats(-55, 55), st.floats(-55, 55)), min_size=n, max_size=n)))
    headings = np.array(draw(st.lists(st.floats(-math.pi, math.pi), min_size=n, max_size=n)))
    assume(np.all(np.hypot(*np.diff(xy, axis=0).T) > 15.0))
    return np.column_stack([xy, headings]), draw(MODES)


@settings(max_examples=25, deadline=None)
@given(waypoint_sets())
def test_random_paths_stay_within_every_limit(case):
    waypoints, mode = case
    try:
        trajectory = plan_path(waypoints, heading=mode)
    except InfeasiblePathError as exc:
        if exc.return_code is not None:
            raise
        assume(False)  # bad geometry (a cusp, leaving the field, over the goal point), not a timing failure
        return
    _assert_within_limits(trajectory)


def test_facing_the_goal_while_driving_keeps_every_wheel_within_50():
    waypoints = np.array([[-12.0, -63.0, math.radians(90.0)], [-12.0, 12.0, math.radians(135.0)]])
    for heading in (Spline(), Face(GOAL)):
        trajectory = plan_path(waypoints, heading=heading)
        t = np.linspace(0.0, trajectory.duration, 20001)
        pose, vel, _ = trajectory.segments[0].sample_field(t)
        c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
        vel_robot = np.column_stack(
            [c * vel[:, 0] + s * vel[:, 1], -s * vel[:, 0] + c * vel[:, 1], vel[:, 2]]
        )
        assert np.max(np.abs(KINEMATICS.inverse(vel_robot))) <= 50.0 * 1.005
        _assert_within_limits(trajectory)


def test_facing_the_goal_starts_at_the_first_waypoints_heading_and_ends_facing_it():
    # the CLI's --heading face-red example: it used to start at 111.9 deg, the face heading, not at 90 deg
    aim = load_field().goal("red").aim_xy_in
    waypoints = np.array([[-12.0, -63.0, math.pi / 2], [-12.0, 12.0, math.radians(135.0)]])
    trajectory = plan_path(waypoints, heading=Face(aim))
    assert trajectory.start_pose_field[2] == pytest.approx(math.pi / 2, abs=1e-12)
    end = trajectory.end_pose_field
    assert end[2] == pytest.approx(math.atan2(aim[1] - end[1], aim[0] - end[0]), abs=1e-9)
    heading = trajectory.sample(np.linspace(0.0, trajectory.duration, 4001)).pose_field[:, 2]
    assert np.max(np.abs(np.diff(heading))) < 1e-2  # continuous
    _assert_within_limits(trajectory)
    # blending on the way beats turning in place to the face heading first and then driving
    face_start = waypoints.copy()
    face_start[0, 2] = math.atan2(aim[1] - waypoints[0, 1], aim[0] - waypoints[0, 0])
    turn_first = turn(waypoints[0], face_start[0, 2]).then(plan_path(face_start, heading=Face(aim)))
    assert trajectory.duration < turn_first.duration - 0.5


def test_a_tangent_path_started_off_its_tangent_blends_onto_it():
    waypoints = np.array([[-40.0, -40.0, math.pi / 2], [0.0, 0.0, 0.0], [40.0, -30.0, 0.0]])
    trajectory = plan_path(waypoints, heading=Tangent())
    assert trajectory.start_pose_field[2] == pytest.approx(math.pi / 2, abs=1e-12)
    sample = trajectory.sample(np.linspace(0.0, trajectory.duration, 4001))
    assert np.max(np.abs(np.diff(sample.pose_field[:, 2]))) < 1e-2  # continuous
    direction = np.arctan2(sample.vel_field[-2, 1], sample.vel_field[-2, 0])  # just before the stop
    assert trajectory.end_pose_field[2] == pytest.approx(direction, abs=1e-3)  # ends along the tangent
    _assert_within_limits(trajectory)
    # and a chain through it still joins: a hold where the path ends
    assert validate(trajectory.then(Trajectory.hold(trajectory.end_pose_field, 0.5))).ok()


@pytest.mark.parametrize("length_in", [48.0, 120.0])
def test_straight_line_takes_the_closed_form_time(length_in):
    # Heading fixed along +y: vel_robot = (v, 0, 0), every wheel = v, so the speed limit is 50 in/s.
    a_up, a_down, v_max = 50.0, 30.0, 50.0
    v_peak = math.sqrt(2.0 * length_in / (1.0 / a_up + 1.0 / a_down))  # v^2/(2 a_up) + v^2/(2 a_down) = L
    if v_peak <= v_max:  # triangular: 48 in gives v_peak = sqrt(1800) = 42.4 in/s
        expected = v_peak / a_up + v_peak / a_down
    else:  # trapezoidal: 120 in cruises at 50 in/s
        cruise = length_in - v_max**2 / (2 * a_up) - v_max**2 / (2 * a_down)
        expected = v_max / a_up + v_max / a_down + cruise / v_max
    start = np.array([0.0, -length_in / 2, math.pi / 2])
    waypoints = np.array([start, start + [0.0, length_in, 0.0]])
    for heading in (Constant(), Tangent()):
        trajectory = plan_path(waypoints, heading=heading)
        assert trajectory.duration == pytest.approx(expected, rel=0.005)
        _assert_within_limits(trajectory)


@pytest.mark.parametrize("heading", [Spline(), Tangent(), Face(GOAL), Linear()], ids=str)
def test_duration_within_1_percent_of_a_dense_grid(heading):
    waypoints = np.array([[-12.0, -63.0, 1.6], [-30.0, -20.0, 2.0], [10.0, 0.0, -2.5], [-12.0, 12.0, 2.4]])
    trajectory = plan_path(waypoints, heading=heading)
    constraints = default_constraints()
    dense = 0.0
    for piece in trajectory.segments:
        s0, s1 = piece.s_grid_in[0], piece.s_grid_in[-1]
        dense += time_piece(piece.path, constraints, s0, s1, grid=np.linspace(s0, s1, 2001)).duration
    assert trajectory.duration == pytest.approx(dense, rel=0.01)


def test_path_segment_derivatives_match_finite_differences():
    trajectory = plan_path(np.array([[-12.0, -63.0, 1.6], [-30.0, -20.0, 2.0], [10.0, 0.0, -2.5]]))
    segment = trajectory.segments[0]
    assert isinstance(segment, PathSegment)
    t = np.linspace(0.01, segment.duration - 0.01, 200)
    h = 1e-6
    pose, vel, acc = segment.sample_field(t)
    fd_vel = (segment.sample_field(t + h)[0] - segment.sample_field(t - h)[0]) / (2 * h)
    np.testing.assert_allclose(fd_vel, vel, atol=1e-4)
    # acceleration jumps at grid points (constant s_ddot per interval): compare one-sided within intervals
    ok = np.min(np.abs(t[:, None] - segment.t_grid_s[None, :]), axis=1) > 1e-4
    fd = (segment.sample_field(t + h)[1] - segment.sample_field(t - h)[1]) / (2 * h)
    np.testing.assert_allclose(fd[ok], acc[ok], atol=1e-3)
    np.testing.assert_allclose(segment.sample_field(np.array([0.0, segment.duration]))[1], 0.0, atol=1e-9)


def test_chained_paths_join_without_stopping():
    first = plan_path(
        np.array([[-40.0, -40.0, 0.0], [0.0, -40.0, 0.0]]), heading=Tangent(), end_speed_in_per_s=30.0
    )
    second = plan_path(
        np.array([[0.0, -40.0, 0.0], [40.0, -40.0, 0.0]]), heading=Tangent(), start_speed_in_per_s=30.0
    )
    assert np.hypot(*first.end_vel_field[:2]) == pytest.approx(30.0, rel=1e-6)
    chained = first.then(second)
    report = validate(chained)
    assert all(j.velocity_gap_in_per_s < 1e-6 for j in report.joins)
    _assert_within_limits(chained)


def test_speed_cap_holds_on_its_stretch():
    waypoints = np.array([[-50.0, 0.0, 0.0], [50.0, 0.0, 0.0]])
    cap = SpeedCap(40.0, 60.0, 10.0)
    trajectory = plan_path(waypoints, heading=Tangent(), speed_caps=[cap])
    segment = trajectory.segments[0]
    t = np.linspace(0.0, segment.duration, 20001)
    s, _, _ = segment.sample_path(t)
    speed = np.hypot(*segment.sample_field(t)[1][:, :2].T)
    inside = (s >= 40.0) & (s <= 60.0)
    assert np.max(speed[inside]) <= 10.0 * 1.005
    assert np.max(speed) > 30.0  # and only there
    _assert_within_limits(trajectory)


def test_optional_wheel_and_lateral_accel_limits_hold():
    waypoints = np.array([[-40.0, -40.0, 0.0], [0.0, 0.0, 1.0], [40.0, -30.0, 0.0]])
    extra = [WheelAccel(40.0, KINEMATICS), LateralAccel(20.0)]
    trajectory = plan_path(waypoints, extra_constraints=extra)
    segment = trajectory.segments[0]
    t = np.linspace(0.0, segment.duration, 40001)
    pose, vel, acc = segment.sample_field(t)
    c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
    vel_robot = np.column_stack([c * vel[:, 0] + s * vel[:, 1], -s * vel[:, 0] + c * vel[:, 1], vel[:, 2]])
    wheel_accel = np.gradient(KINEMATICS.inverse(vel_robot), t, axis=0)  # finite differences, an oracle
    assert np.max(np.abs(wheel_accel[1:-1])) <= 40.0 * 1.01
    speed = np.hypot(vel[:, 0], vel[:, 1])
    moving = speed > 1e-3
    lateral = np.abs(vel[moving, 0] * acc[moving, 1] - vel[moving, 1] * acc[moving, 0]) / speed[moving]
    assert np.max(lateral) <= 20.0 * 1.005
    assert trajectory.duration > plan_path(waypoints).duration
    _assert_within_limits(trajectory)


def test_infeasible_timing_raises_with_return_code_and_place():
    # 12 in from rest can reach at most sqrt(2 * 50 * 12) = 34.6 in/s, not 49.
    waypoints = np.array([[0.0, 0.0, 0.0], [12.0, 0.0, 0.0]])
    with pytest.raises(InfeasiblePathError, match=r"between about (\d+\.\d+) and 50.000 in/s") as info:
        plan_path(waypoints, heading=Tangent(), end_speed_in_per_s=49.0)
    # the lowest start speed that still reaches 49 in/s accelerating at 50 in/s^2 over the 12 in
    low = float(re.search(r"between about (\d+\.\d+)", str(info.value)).group(1))
    assert low == pytest.approx(math.sqrt(49.0**2 - 2 * 50.0 * 12.0), rel=0.02)
    assert isinstance(info.value.return_code, ParameterizationReturnCode)
    assert info.value.s is not None and 0.0 <= info.value.s <= 12.0


def test_break_stops_the_robot():
    waypoints = np.array([[0.0, 0.0, 0.0], [30.0, 0.0, 1.0], [60.0, 0.0, 1.2]])
    trajectory = plan_path(waypoints, heading=Linear())
    assert len(trajectory.segments) == 2
    first = trajectory.segments[0]
    assert np.allclose(first.sample_field(np.array([first.duration]))[1], 0.0)
    assert make_path(waypoints, heading=Linear()).breaks_s
    _assert_within_limits(trajectory)


def test_end_speed_applies_to_the_last_piece_only():
    waypoints = np.array([[0.0, 0.0, 0.0], [30.0, 0.0, 1.0], [60.0, 0.0, 1.2]])
    trajectory = plan_path(waypoints, heading=Linear(), start_speed_in_per_s=10.0, end_speed_in_per_s=20.0)
    first, last = trajectory.segments
    speed = lambda seg, t: float(np.hypot(*seg.sample_field(np.array([t]))[1][0, :2]))  # noqa: E731
    assert speed(first, 0.0) == pytest.approx(10.0, rel=1e-6)
    assert speed(first, first.duration) == pytest.approx(0.0, abs=1e-9)  # the break stops the robot
    assert speed(last, 0.0) == pytest.approx(0.0, abs=1e-9)
    assert speed(last, last.duration) == pytest.approx(20.0, rel=1e-6)


def test_a_coarse_grid_is_refined_until_the_limits_hold_between_points():
    # 10 in spacing: toppra's solution on the first grid overshoots the wheel limit by about 2 % between
    # grid points; the refinement must bring every limit back within the 0.2 % slip tolerance
    from basebot_plan.motion.timing import GridOptions

    waypoints = np.array([[-40.0, -40.0, 0.0], [0.0, 0.0, 1.0], [40.0, -30.0, -0.5]])
    coarse = GridOptions(max_spacing_in=10.0, angle_step_rad=0.5, min_points=4)
    _assert_within_limits(plan_path(waypoints, options=coarse))


def test_path_with_an_interior_tangent_is_within_every_limit():
    waypoints = np.array([[-48.0, -48.0, 0.0], [0.0, -30.0, 0.5], [40.0, 10.0, 1.0]])
    trajectory = plan_path(waypoints, tangents_rad=[None, math.radians(60.0), None])
    report = validate(trajectory)
    assert report.ok(), str(report)
    velocity = trajectory.sample(np.linspace(0.0, trajectory.duration, 4001)).vel_field
    direction = np.degrees(np.arctan2(velocity[:, 1], velocity[:, 0]))
    # the direction of travel passes through the given 60 deg
    assert direction.min() < 60.0 < direction.max()


# --- feedforward voltage and traction (docs/design.md §4) ----------------------------------------

ZIGZAG_X = np.linspace(-60.0, 60.0, 101)  # 1.2 in apart


def _zigzag(amplitude_in: float) -> np.ndarray:
    y = np.where(np.arange(ZIGZAG_X.size) % 2 == 0, amplitude_in, -amplitude_in)
    return np.column_stack([ZIGZAG_X, y, np.zeros(ZIGZAG_X.size)])


def _straight_line_oracle(length_in: float, robot: RobotParams, n: int = 200_001) -> float:
    """Time of the fastest 1D profile along a line driven forward (every wheel at the path speed v):
    accelerate at min(a_max, (P - kS - kV' v) / kA') (the voltage limit), brake at a_min, v <= v_max;
    integrated on a fine grid of v, independent of toppra and of the constraint rows."""
    limits, ff = robot.limits, robot.feedforward
    p_max = (1.0 - limits.feedforward_power_margin) * ff.nominal_battery_volts
    kv, ka = robot.kv_volts_per_in_per_s, robot.ka_volts_per_in_per_s2
    v_top = min(limits.max_wheel_speed_in_per_s, (p_max - ff.ks_volts) / kv) * (1 - 1e-9)
    v = np.linspace(0.0, v_top, n)
    accel = np.minimum(limits.max_accel_in_per_s2, (p_max - ff.ks_volts - kv * v) / ka)
    s_up = np.concatenate([[0.0], np.cumsum(np.diff(v) * 0.5 * (v[1:] / accel[1:] + v[:-1] / accel[:-1]))])
    s = np.linspace(0.0, length_in, n)
    v_up = np.interp(s, s_up, v)  # v_top beyond the end of the table: the asymptote, never quite reached
    v_down = np.sqrt(2.0 * -limits.min_accel_in_per_s2 * (length_in - s))
    speed = np.minimum(v_up, v_down)
    return float(np.sum(2.0 * np.diff(s) / (speed[1:] + speed[:-1])))


def test_our_reachability_passes_equal_toppras_own():
    # the same rows through toppra's TOPPRA.compute_parameterization and through timing._solve
    import toppra.algorithm

    from basebot_plan.motion.constraints import to_toppra
    from basebot_plan.motion.timing import _solve, _ToppraPathInterval, make_grid

    path = make_path(
        np.array([[-12.0, -63.0, 1.6], [-30.0, -20.0, 2.0], [10.0, 0.0, -2.5], [-12.0, 12.0, 2.4]])
    )
    grid = make_grid(path, 0.0, path.length_in, GridOptions())
    jet = path.jet(grid)
    x_ref = np.full(grid.size, 900.0)
    constraints = [
        c.linearised_at(grid, x_ref) if hasattr(c, "linearised_at") else c for c in default_constraints()
    ]
    for sd_start, sd_end in ((0.0, 0.0), (10.0, 20.0)):
        ours = _solve(constraints, jet, sd_start, sd_end)
        instance = toppra.algorithm.TOPPRA(
            [to_toppra(c, jet) for c in constraints],
            _ToppraPathInterval(grid[0], grid[-1]),
            gridpoints=grid,
            solver_wrapper="seidel",
        )
        _, theirs, _ = instance.compute_parameterization(sd_start, sd_end)
        np.testing.assert_allclose(ours, theirs, rtol=1e-9, atol=1e-9)


def test_a_low_voltage_limit_slows_a_straight_line_exactly_as_the_motors_allow():
    # margin 0.2: the motors give at most 9.6 V, so the robot accelerates at 50 in/s^2 only up to 42.4 in/s
    # and tends to 47.3 in/s (not 50): toppra with the linearised voltage rows against a 1D integration
    robot = RobotParams(limits=MotionLimits(feedforward_power_margin=0.2))
    waypoints = np.array([[0.0, -60.0, math.pi / 2], [0.0, 60.0, math.pi / 2]])
    trajectory = plan_path(waypoints, heading=Constant(), robot=robot)
    # within 0.08 %: one tangent at 50 in/s alone would be 0.14 % slow (re-linearised at the solution)
    assert trajectory.duration == pytest.approx(_straight_line_oracle(120.0, robot), rel=8e-4)
    report = validate(trajectory)
    assert report.ok(), str(report)
    assert report.worst_ratio("wheel_power") == pytest.approx(1.0, abs=5e-3)  # on the limit
    assert trajectory.duration > plan_path(waypoints, heading=Constant()).duration + 0.05


@pytest.mark.parametrize(("margin", "slower"), [(0.05, False), (0.075, False), (0.15, True)])
def test_the_default_margin_keeps_the_references_straight_line_profile(margin, slower):
    # +50 in/s^2 up to 50 in/s needs (kS + kV' 50 + kA' 50) / 12 V = 0.9195 of the battery: any margin up
    # to 0.08 keeps the closed-form time of the 120 in line (to the grid's 2e-5), a larger one slows it
    robot = RobotParams(limits=MotionLimits(feedforward_power_margin=margin))
    start = np.array([0.0, -60.0, math.pi / 2])
    trajectory = plan_path(np.array([start, start + [0.0, 120.0, 0.0]]), heading=Constant(), robot=robot)
    closed_form = 50.0 / 50.0 + 50.0 / 30.0 + (120.0 - 25.0 - 2500.0 / 60.0) / 50.0
    assert (trajectory.duration > closed_form * (1 + 2e-4)) == slower
    report = validate(trajectory)
    assert report.ok(), str(report)
    if not slower:  # the most it asks for, at the end of the +50 in/s^2 ramp
        assert 0.90 < report.check("wheel_power").worst_value <= 0.9195 + 1e-4


def test_a_slippery_floor_slows_a_curve_to_its_traction_limit():
    waypoints = np.array([[0.0, -36.0, 0.0], [36.0, 0.0, math.pi / 2]])
    kwargs = dict(start_tangent_rad=0.0, end_tangent_rad=math.pi / 2)
    slippery = RobotParams(limits=MotionLimits(traction_coefficient=0.1))  # mu g = 38.6 in/s^2
    trajectory = plan_path(waypoints, robot=slippery, **kwargs)
    report = validate(trajectory)
    assert report.ok(), str(report)
    assert report.worst_ratio("traction_accel") == pytest.approx(1.0, abs=0.02)
    assert validate(plan_path(waypoints, **kwargs), robot=slippery).worst_ratio("traction_accel") > 1.2


def test_a_101_waypoint_zigzag_is_slowed_until_it_is_drivable():
    # 1.2 in apart, +-5 in: with only the reference's limits it asked for 45,700 in/s^2 of wheel acceleration
    trajectory = plan_path(_zigzag(5.0))
    report = validate(trajectory)
    assert report.ok(), str(report)
    assert report.check("wheel_power").worst_value <= 0.95 * 1.005
    assert report.check("traction_accel").worst_value <= trajectory.robot.max_traction_accel_in_per_s2 * 1.005
    # +-6 in is a cusp for the spline: rejected with the waypoints named
    with pytest.raises(InfeasiblePathError, match=r"cusp between waypoints\[0\] and waypoints\[1\]"):
        plan_path(_zigzag(6.0))


def test_random_paths_are_drivable():
    rng = np.random.default_rng(11)
    planned = 0
    while planned < 6:
        n = int(rng.integers(3, 6))
        waypoints = np.column_stack([rng.uniform(-60, 60, (n, 2)), rng.uniform(-math.pi, math.pi, n)])
        if np.min(np.hypot(*np.diff(waypoints[:, :2], axis=0).T)) < 12.0:
            continue
        try:
            trajectory = plan_path(waypoints)
        except InfeasiblePathError as exc:
            assert exc.return_code is None  # geometry (a cusp, leaving the field), never the timing
            continue
        planned += 1
        report = validate(trajectory)
        assert report.ok(), str(report)


def test_grid_options_are_bounded():
    for kwargs, name in (
        ({"min_points": 10**7}, "min_points"),
        ({"min_points": 1}, "min_points"),
        ({"min_points": 30.0}, "min_points"),
        ({"max_spacing_in": 1e-9}, "max_spacing_in"),
        ({"max_spacing_in": 100.0}, "max_spacing_in"),
        ({"angle_step_rad": 1e-6}, "angle_step_rad"),
        ({"slip_tol": 0.5}, "slip_tol"),
    ):
        with pytest.raises(ParameterError, match=name):
            GridOptions(**kwargs)
    assert GridOptions(min_points=10_000, max_spacing_in=0.05, angle_step_rad=0.005, slip_tol=0.1)


def test_plan_path_and_time_path_check_their_arguments():
    waypoints = np.array([[0.0, 0.0, 0.0], [30.0, 0.0, 0.0]])
    cap = SpeedCap(5.0, 10.0, 10.0)
    for kwargs, name in (
        ({"extra_constraints": [1]}, r"extra_constraints\[0\]"),
        ({"extra_constraints": WheelAccel(40.0, KINEMATICS)}, "extra_constraints"),
        ({"speed_caps": cap}, "speed_caps"),
        ({"speed_caps": [WheelAccel(40.0, KINEMATICS)]}, r"speed_caps\[0\]"),
        ({"robot": "x"}, "robot"),
    ):
        with pytest.raises(ParameterError, match=name):
            plan_path(waypoints, **kwargs)
    capped = plan_path(waypoints, speed_caps=(c for c in [cap]), extra_constraints=iter([LateralAccel(20.0)]))
    assert capped.duration > plan_path(waypoints).duration  # any iterable is taken
    with pytest.raises(ParameterError, match="path"):
        time_path("not a path")
    with pytest.raises(ParameterError, match="robot"):
        time_path(make_path(waypoints), robot="x")
    with pytest.raises(ParameterError, match=r"constraints\[0\]"):
        time_path(make_path(waypoints), [None])
    with pytest.raises(ParameterError, match="options"):
        time_path(make_path(waypoints), options={"min_points": 3})


# Durations of the standard paths before issue 24's speed-ups (commit 9b36daa). The wall-to-shooting-spot
# line is 75 in long, exactly 50 grid intervals of 1.5 in: its grid count used to round up on the last bit
# of the length (51 intervals) and no longer does (`_COUNT_ROUNDING`), which makes it 5.5e-5 faster.
DURATIONS_BEFORE_S = {
    "straight 48 in": (2.262741699857075, 1e-9),
    "48 in turning 90 deg": (2.51096267514606, 1e-9),
    "wall to shooting spot": (3.125534408559692, 1e-4),
    "quarter turn, radius 36 in": (2.582376580255824, 1e-9),
    "5 waypoints (the bench path)": (5.841100560710581, 1e-9),
}


@pytest.mark.parametrize("name", sorted(DURATIONS_BEFORE_S))
def test_the_standard_paths_keep_their_durations_and_pass_validate(name):
    from basebot_plan.motion.standard_paths import STANDARD_PATHS

    (standard,) = [p for p in STANDARD_PATHS if p.name == name]
    trajectory = standard.plan()
    before, rel = DURATIONS_BEFORE_S[name]
    assert trajectory.duration == pytest.approx(before, rel=rel)
    assert validate(trajectory).ok()


def test_a_whole_number_of_grid_intervals_is_not_rounded_up():
    path = make_path(np.array([[-12.0, -63.0, 0.0], [-12.0, 12.0, 0.0]]), heading=Constant())  # 75 in
    grid = make_grid(path, 0.0, path.length_in, GridOptions())
    assert grid.size == 51 and np.allclose(np.diff(grid), 1.5)
