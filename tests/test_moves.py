"""ruckig moves: turns, point-to-point moves, re-plans and flywheel spin-up, all checked by validate()."""

import math

import numpy as np
import pytest
import ruckig
from hypothesis import given, settings
from hypothesis import strategies as st

from basebot_plan import InfeasiblePathError, ParameterError, Trajectory, move_to, turn, validate
from basebot_plan.geometry import rotate
from basebot_plan.motion.moves import (
    MotionState,
    _line_factor,
    _load,
    _load_bound,
    move_limits,
    replan,
)
from basebot_plan.motion.ruckig_profiles import Phases as _Phases
from basebot_plan.motion.spinup import flywheel_spinup
from basebot_plan.params import FeedforwardParams, MotionLimits, RobotParams, ShooterParams
from basebot_plan.robot import MecanumKinematics

IN_PER_TICK = 0.002958762251124946
W = IN_PER_TICK * 3651.249759136032  # ~10.80 in (docs/design.md §3)
M = IN_PER_TICK / 0.00237698919596079  # ~1.245
K = math.hypot(1.0, M)


def wrapped(angle):
    return (angle + math.pi) % (2 * math.pi) - math.pi


def test_phase_evaluation_matches_ruckig_at_time_with_a_brake():
    # Start above the velocity limit so ruckig adds its brake pre-profile.
    inp = ruckig.InputParameter(2)
    inp.current_position = [0.0, 1.0]
    inp.current_velocity = [3.0, -0.5]
    inp.current_acceleration = [0.5, 0.2]
    inp.target_position = [2.0, -1.0]
    inp.max_velocity = [1.0, 1.0]
    inp.max_acceleration = [1.0, 2.0]
    inp.min_acceleration = [-0.5, -2.0]
    inp.max_jerk = [2.0, 3.0]
    traj = ruckig.Trajectory(2)
    assert ruckig.Ruckig(2).calculate(inp, traj) == ruckig.Result.Working
    assert traj.profiles[0][0].brake.duration > 0.0
    t = np.linspace(0.0, traj.duration, 301)
    for dof in range(2):
        pos, vel, acc = _Phases.from_profile(traj.profiles[0][dof], traj.duration).evaluate(t)
        expected = np.array([[traj.at_time(ti)[k][dof] for k in range(3)] for ti in t])
        np.testing.assert_allclose(np.stack([pos, vel, acc], -1), expected, atol=1e-9)


# --- wheel bound behind move_to ------------------------------------------------------------------


def test_wheel_bound_holds_at_every_heading_and_is_tight():
    # move_limits' box (|v_u| <= V_u, |v_n| <= V_n, |omega| <= Omega) must keep every wheel of the
    # library's kinematics within v_max at every heading, and reach it at the box's worst corner:
    # max over headings and wheels of |M B(h) v| = sqrt(1 + m^2) |v| + w |omega| (module docstring).
    robot = RobotParams()
    kinematics = MecanumKinematics.from_drive(robot.drive)
    headings = np.linspace(-math.pi, math.pi, 20001)
    rng = np.random.default_rng(0)
    zero = np.zeros(3)
    for _ in range(20):
        distance, dheading = rng.uniform(1.0, 100.0), rng.uniform(-math.pi, math.pi)
        box = move_limits(distance, dheading, zero, zero, zero, False, False, robot.limits, robot)
        v_u, v_n, omega = box.max_velocity
        assert math.hypot(v_u, v_n) == pytest.approx(box.speed_in_per_s)
        worst = 0.0
        for su, sn, so in ((1, 1, 1), (1, -1, 1), (-1, 1, -1), (1, 1, -1)):
            vel_field = np.array([su * v_u, sn * v_n, so * omega])
            vel_robot = rotate(vel_field, -headings[:, None])  # every heading of the robot
            worst = max(worst, np.abs(kinematics.inverse(vel_robot)).max())
        assert worst <= robot.limits.max_wheel_speed_in_per_s + 1e-9
        assert worst == pytest.approx(robot.limits.max_wheel_speed_in_per_s, rel=1e-6)


def test_turn_shortest_way_round_and_exact_final_heading():
    traj = turn([10.0, -20.0, 0.0], math.radians(350.0))
    end = traj.end_pose_field
    assert end[2] == pytest.approx(math.radians(-10.0), abs=1e-12)
    np.testing.assert_allclose(end[:2], [10.0, -20.0])
    headings = traj.sample(np.linspace(0, traj.duration, 200)).pose_field[:, 2]
    assert headings.min() >= math.radians(-10.0) - 1e-12 and headings.max() <= 1e-12
    np.testing.assert_allclose(traj.end_vel_field, 0.0, atol=1e-12)


def test_big_turn_duration_against_trapezoid_and_within_limits():
    # 3 rad with omega_max = alpha_max = pi: the jerk-free profile is a triangle since 3 < pi^2 / pi,
    # T = 2 sqrt(3 / pi). Jerk can only add time; with a huge jerk limit it tends to the triangle.
    dtheta = 3.0
    t_triangle = 2.0 * math.sqrt(dtheta / math.pi)
    traj = turn([0.0, 0.0, 0.2], 0.2 + dtheta)
    assert traj.duration >= t_triangle
    report = validate(traj)
    assert report.ok(1.005), str(report)
    assert report.worst_ratio("angular_accel") <= 1.0 + 1e-9
    stiff_robot = RobotParams(limits=MotionLimits(max_angular_jerk_rad_per_s3=1e5))
    stiff = turn([0.0, 0.0, 0.2], 0.2 + dtheta, robot=stiff_robot)
    assert stiff.duration == pytest.approx(t_triangle, rel=2e-3)


def test_turn_limited_by_the_wheels():
    # With 20 in/s wheels a turn may spin at most 20 / w = 1.85 rad/s < pi; a 3 rad turn reaches it.
    limits = MotionLimits(max_wheel_speed_in_per_s=20.0, max_angular_accel_rad_per_s2=6.0)
    traj = turn([0.0, 0.0, 0.0], 3.0, robot=RobotParams(limits=limits))
    report = validate(traj)
    assert report.ok(1.005)
    assert report.worst_ratio("wheel_speed") == pytest.approx(1.0, abs=1e-6)
    assert np.abs(traj.sample(np.linspace(0, traj.duration, 500)).vel_field[:, 2]).max() == pytest.approx(
        20.0 / W, rel=1e-6
    )


def test_turn_from_a_spinning_start():
    traj = turn([0.0, 0.0, 1.0], 1.0, current_omega_rad_per_s=2.0)
    np.testing.assert_allclose(traj.start_vel_field, [0.0, 0.0, 2.0])
    assert traj.end_pose_field[2] == pytest.approx(1.0, abs=1e-12)
    assert validate(traj).ok()


# --- move_to -------------------------------------------------------------------------------------

field_xy = st.floats(-60.0, 60.0)
start_xy = st.floats(-45.0, 45.0)  # far enough from the walls to stop from any speed drawn below
heading = st.floats(-math.pi, math.pi)


@settings(max_examples=25, deadline=None)
@given(
    x0=start_xy,
    y0=start_xy,
    h0=heading,
    x1=field_xy,
    y1=field_xy,
    h1=heading,
    speed_frac=st.floats(0.0, 0.9),
    direction=heading,
    omega_frac=st.floats(-0.3, 0.3),
    acc_frac=st.floats(0.0, 0.6),
    acc_dir=heading,
)
def test_move_to_from_random_states_within_limits_and_exact(
    x0, y0, h0, x1, y1, h1, speed_frac, direction, omega_frac, acc_frac, acc_dir
):
    # A current state inside the box: k |v| + w |omega| <= 50 and |a| <= 30 in/s^2.
    omega = omega_frac * math.pi
    speed = speed_frac * (50.0 - W * abs(omega)) / K
    vel = [speed * math.cos(direction), speed * math.sin(direction), omega]
    acc = [30.0 * acc_frac * math.cos(acc_dir), 30.0 * acc_frac * math.sin(acc_dir), 0.0]
    traj = move_to([x0, y0, h0], [x1, y1, h1], current_vel_field=vel, current_acc_field=acc)
    report = validate(traj)
    assert report.ok(1.005), str(report)
    start = traj.sample(0.0)
    np.testing.assert_allclose(start.pose_field, [x0, y0, h0], atol=1e-9)
    np.testing.assert_allclose(start.vel_field, vel, atol=1e-9)
    np.testing.assert_allclose(start.acc_field, acc, atol=1e-9)
    end = traj.sample(traj.duration)
    np.testing.assert_allclose(end.pose_field[:2], [x1, y1], atol=1e-9)
    assert wrapped(end.pose_field[2] - h1) == pytest.approx(0.0, abs=1e-9)
    np.testing.assert_allclose(end.vel_field, 0.0, atol=1e-9)


def test_straight_move_uses_the_asymmetric_acceleration():
    # 60 in straight ahead, heading along the line: accelerates at +50, brakes at -30 (reference §4.5).
    traj = move_to([0.0, 0.0, 0.4], [60 * math.cos(0.4), 60 * math.sin(0.4), 0.4])
    report = validate(traj)
    assert report.ok(1.005)
    sample = traj.sample(np.arange(0.0, traj.duration, 1e-3))
    v, a = sample.vel_field[:, :2], sample.acc_field[:, :2]
    speed = np.linalg.norm(v, axis=1)
    a_t = np.einsum("ij,ij->i", a, v)[speed > 1e-3] / speed[speed > 1e-3]
    assert a_t.max() == pytest.approx(50.0, rel=1e-6)
    assert a_t.min() == pytest.approx(-30.0, rel=1e-6)
    # Jerk-free lower bound: accelerate at 50, brake at 30, top speed 50 in/s forward.
    t_acc, t_dec = 50.0 / 50.0, 50.0 / 30.0
    cruise = (60.0 - 0.5 * 50.0 * t_acc - 0.5 * 50.0 * t_dec) / 50.0
    if cruise < 0:  # triangle: v_peak^2 (1/(2*50) + 1/(2*30)) = 60
        v_peak = math.sqrt(60.0 / (1 / 100 + 1 / 60))
        bound = v_peak / 50 + v_peak / 30
    else:
        bound = t_acc + t_dec + cruise
    assert traj.duration >= bound


def test_move_to_unreachable_target_velocity_raises():
    with pytest.raises(InfeasiblePathError) as info:
        move_to([0.0, 0.0, 0.0], [48.0, 0.0, 0.0], target_vel_field=[200.0, 0.0, 0.0])
    assert info.value.return_code is not None


def test_move_to_bad_input():
    with pytest.raises(ParameterError, match="target_pose_field"):
        move_to([0.0, 0.0, 0.0], [float("nan"), 0.0, 0.0])
    with pytest.raises(ParameterError, match="current_vel_field"):
        move_to([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], current_vel_field=[1.0, 2.0])


# --- replan --------------------------------------------------------------------------------------


def test_replan_is_continuous_with_the_measured_state():
    first = move_to([-40.0, -40.0, 0.0], [30.0, 10.0, 1.5])
    t_switch = 0.8
    measured = first.sample(t_switch)
    second = replan(first, t_switch, [0.0, 40.0, -1.0])
    start = second.sample(0.0)
    np.testing.assert_allclose(start.pose_field, measured.pose_field, atol=1e-9)
    np.testing.assert_allclose(start.vel_field, measured.vel_field, atol=1e-9)
    np.testing.assert_allclose(start.acc_field, measured.acc_field, atol=1e-9)
    np.testing.assert_allclose(second.end_pose_field[:2], [0.0, 40.0], atol=1e-9)
    state = MotionState(measured.pose_field, measured.vel_field, measured.acc_field)
    again = replan(state, None, [0.0, 40.0, -1.0])
    assert again.duration == pytest.approx(second.duration)
    assert validate(second).worst_ratio("wheel_speed") <= 1.005
    with pytest.raises(ParameterError, match="t_s"):
        replan(first, None, [0.0, 40.0, -1.0])
    with pytest.raises(ParameterError, match="t_s"):
        replan(state, 0.5, [0.0, 40.0, -1.0])


# --- flywheel spin-up ----------------------------------------------------------------------------


@pytest.mark.parametrize("current, target", [(0.0, 2000.0), (1500.0, 1800.0), (2500.0, 1000.0)])
def test_spinup_time_and_limits(current, target):
    shooter = ShooterParams()
    a_max, j_max = 3000.0, 15000.0  # the ASSUMPTION defaults of ShooterParams
    dv = abs(target - current)
    closed_form = dv / a_max + a_max / j_max if dv >= a_max**2 / j_max else 2.0 * math.sqrt(dv / j_max)
    spin = flywheel_spinup(current, target, shooter=shooter)
    assert spin.duration_s >= closed_form - 1e-9
    assert spin.duration_s == pytest.approx(closed_form, rel=1e-6)
    assert spin.sample(0.0) == pytest.approx(current)
    assert spin.sample(spin.duration_s) == pytest.approx(target, abs=1e-6)
    assert spin.sample(spin.duration_s + 1.0) == pytest.approx(target, abs=1e-6)
    dt = 1e-4
    t = np.arange(0.0, spin.duration_s, dt)
    speed = spin.sample(t)
    accel = np.diff(speed) / dt
    jerk = np.diff(accel) / dt
    assert np.abs(accel).max() <= a_max * (1 + 1e-6)
    assert np.abs(jerk).max() <= j_max * (1 + 1e-3)
    if dv >= a_max**2 / j_max:
        assert np.abs(accel).max() == pytest.approx(a_max, rel=1e-3)


def test_spinup_bad_input():
    with pytest.raises(ParameterError, match="target_ticks_per_s"):
        flywheel_spinup(0.0, 2900.0)
    with pytest.raises(ParameterError, match="current_ticks_per_s"):
        flywheel_spinup(-5.0, 1000.0)


def test_strafing_at_a_fixed_heading_cruises_at_50_over_m():
    # heading 0 while moving along +y: every wheel is +-m v (eq. 38), so v <= 50 / m = 40.2 in/s
    traj = move_to(np.array([0.0, -60.0, 0.0]), np.array([0.0, 60.0, 0.0]))
    t = np.linspace(0.0, traj.duration, 4001)
    speed = np.hypot(*traj.sample(t).vel_field[:, :2].T)
    assert np.max(speed) == pytest.approx(50.0 / M, rel=1e-3)
    assert validate(traj).worst_ratio("wheel_speed") <= 1.0 + 1e-6


def test_move_respects_a_lower_angular_speed_limit():
    limits = MotionLimits(max_angular_speed_rad_per_s=1.0)
    traj = move_to(np.array([0.0, 0.0, 0.0]), np.array([2.0, 0.0, 3.0]), robot=RobotParams(limits=limits))
    omega = traj.sample(np.linspace(0.0, traj.duration, 4001)).vel_field[:, 2]
    assert np.max(np.abs(omega)) <= 1.0 + 1e-9
    assert np.max(np.abs(omega)) == pytest.approx(1.0, rel=1e-3)  # 3 rad needs the full rate


def test_translational_jerk_magnitude_stays_within_the_limit_off_a_line():
    # A diagonal move that also turns is not a straight line, so ruckig's per-axis jerk boxes must keep
    # the jerk VECTOR within max_jerk_in_per_s3 (J / sqrt(2) per axis). Finite differences of the
    # sampled field acceleration give the jerk independently of the move's own profile.
    limits = MotionLimits()
    move = move_to([-40.0, -40.0, 0.0], [20.0, 30.0, 1.0], current_vel_field=[8.0, -5.0, 0.0])
    dt = 1e-4
    t = np.arange(0.0, move.duration, dt)
    acc = move.sample(t).acc_field[:, :2]
    jerk = np.diff(acc, axis=0) / dt
    # the acceleration is continuous and piecewise linear, so its difference quotients never exceed the
    # largest jerk of any phase
    magnitude = np.hypot(jerk[:, 0], jerk[:, 1])
    assert np.max(magnitude) <= limits.max_jerk_in_per_s3 * (1 + 1e-6)
    # and it is used: some stretch runs near the limit, so the bound is not met by being idle
    assert np.max(magnitude) >= 0.5 * limits.max_jerk_in_per_s3


# --- feedforward power, traction, field and bad input ----------------------------------------------


def test_turns_of_the_tuned_robot_never_come_near_the_power_limit():
    # a turn in place spins every wheel at w omega <= 33.9 in/s and w alpha <= 33.9 in/s^2:
    # (kS + kV' 33.9 + kA' 33.9) / 12 V = 0.64 of the battery at most
    for dheading, omega0 in ((3.0, 0.0), (-3.1, 0.0), (1.0, 3.0)):
        report = validate(turn([0.0, 0.0, 0.0], dheading, current_omega_rad_per_s=omega0))
        assert report.ok(), str(report)
        assert abs(report.check("wheel_power").worst_value) < 0.68


@pytest.mark.parametrize("volts", [9.0, 5.0])
def test_moves_and_turns_slow_down_to_the_motors_on_a_weak_battery(volts):
    weak = RobotParams(feedforward=FeedforwardParams(nominal_battery_volts=volts))
    start, target = np.array([-40.0, -40.0, 0.0]), np.array([40.0, 30.0, 1.0])
    move = move_to(start, target, robot=weak)
    report = validate(move)
    assert report.ok(), str(report)
    assert report.worst_ratio("wheel_power") > 0.98  # close to the limit: the bisection's 1 %
    assert validate(move_to(start, target), robot=weak).worst_ratio("wheel_power") > 1.0  # unscaled: over
    assert move.duration > move_to(start, target).duration
    np.testing.assert_allclose(move.end_pose_field, target, atol=1e-9)
    spin = turn([0.0, 0.0, 0.0], 3.0, robot=weak)
    assert validate(spin).ok(), str(validate(spin))


def test_moves_keep_the_traction_limit():
    # with the reference's acceleration limits raised to 400 in/s^2, only traction (mu g = 116) holds them
    grippy = MotionLimits(
        max_accel_in_per_s2=400.0,
        min_accel_in_per_s2=-400.0,
        max_jerk_in_per_s3=20000.0,
        traction_coefficient=0.3,
    )
    robot = RobotParams(limits=grippy)
    move = move_to([-40.0, -40.0, 0.0], [40.0, 30.0, 0.0], robot=robot)
    report = validate(move)
    assert report.ok(), str(report)
    assert report.worst_ratio("traction_accel") > 0.97


def test_the_load_bound_is_an_upper_bound_of_the_sampled_load():
    robot = RobotParams()
    rng = np.random.default_rng(3)
    for _ in range(40):
        x0, y0, x1, y1 = rng.uniform(-40, 40, 4)
        h0, h1, direction = rng.uniform(-math.pi, math.pi, 3)
        vel = [15.0 * math.cos(direction), 15.0 * math.sin(direction), rng.uniform(-1.0, 1.0)]
        segment = move_to([x0, y0, h0], [x1, y1, h1], current_vel_field=vel).segments[0]
        bound, reach = _load_bound(segment, robot)
        ratio, pose = _load(segment, robot)
        assert bound >= ratio.max() - 1e-12
        assert reach[0] >= np.abs(pose[:, 0]).max() - 1e-9 and reach[1] >= np.abs(pose[:, 1]).max() - 1e-9
        dense = validate(Trajectory([segment], robot), dt_s=1e-4)
        assert dense.worst_ratio("wheel_power") <= bound + 1e-9


@pytest.mark.parametrize(("low", "high"), [(0.0, 0.0), (0.1, 0.2), (-1.0, 1.0), (2.0, 2.1), (4.0, 7.0)])
def test_line_factor_is_the_largest_wheel_speed_per_unit_speed(low, high):
    phi = np.linspace(low, high, 200001)
    assert _line_factor(M, low, high) == pytest.approx(np.max(np.abs(np.cos(phi)) + M * np.abs(np.sin(phi))))


def test_moves_and_turns_stay_on_the_field():
    with pytest.raises(
        InfeasiblePathError, match=r"target_pose_field = \[500.0, 500.0\] is outside the field"
    ):
        move_to([0.0, 0.0, 0.0], [500.0, 500.0, 0.0])
    with pytest.raises(InfeasiblePathError, match="current_pose_field"):
        move_to([-80.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    with pytest.raises(InfeasiblePathError, match="pose_field"):
        turn([0.0, 73.0, 0.0], 1.0)
    with pytest.raises(InfeasiblePathError, match="leaves the field"):  # 40 in/s toward a wall 12 in away
        move_to([60.0, 0.0, 0.0], [0.0, 0.0, 0.0], current_vel_field=[40.0, 0.0, 0.0])
    with pytest.raises(InfeasiblePathError, match="leaves the field"):
        replan(MotionState(np.array([60.0, 0.0, 0.0]), np.array([40.0, 0.0, 0.0])), None, [0.0, 0.0, 0.0])
    assert validate(move_to([-72.0, -72.0, 0.0], [72.0, 72.0, 0.0])).ok()  # the walls themselves are allowed


@pytest.mark.parametrize(
    ("kwargs", "names"),
    [
        ({"current_vel_field": [1e4, 0.0, 0.0]}, ("current_vel_field=[10000.0, 0.0, 0.0]", "-101")),
        (
            {"current_acc_field": [1e6, 0.0, 0.0]},
            ("current_acc_field=[1000000.0, 0.0, 0.0]", "along the move"),
        ),
        (
            {"target_vel_field": [200.0, 0.0, 0.0]},
            ("target_vel_field=[200.0, 0.0, 0.0]", "target velocity 200"),
        ),
    ],
)
def test_ruckig_failures_are_one_line_and_name_the_input(kwargs, names):
    with pytest.raises(InfeasiblePathError) as info:
        move_to([0.0, 0.0, 0.0], [48.0, 0.0, 0.0], **kwargs)
    message = str(info.value)
    assert "\n" not in message and len(message) < 300, message
    assert all(name in message for name in names), message
    assert info.value.return_code is not None
    # a turn refuses such a state before ruckig sees it (START_OVER_LIMIT, tests/test_audit_values.py)
    with pytest.raises(ParameterError, match="current_omega_rad_per_s must be within") as info:
        turn([0.0, 0.0, 0.0], 1.0, current_omega_rad_per_s=1e5)
    assert "\n" not in str(info.value)


def test_robot_must_be_robot_params():
    for call in (
        lambda: move_to([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], robot="x"),
        lambda: turn([0.0, 0.0, 0.0], 1.0, robot="x"),
        lambda: replan(move_to([0.0, 0.0, 0.0], [10.0, 0.0, 0.0]), 0.5, [0.0, 0.0, 0.0], robot="x"),
        lambda: replan(MotionState(np.zeros(3)), None, [10.0, 0.0, 0.0], robot="x"),
    ):
        with pytest.raises(ParameterError, match="robot"):
            call()
    with pytest.raises(ParameterError, match="shooter"):
        flywheel_spinup(0.0, 1000.0, shooter="x")


def test_phase_extremes_match_dense_sampling_where_ruckig_misses_a_turning_point():
    # moving away from the target at 40 in/s: the along-move axis turns back inside a constant-acceleration
    # phase, 28 in behind its start; ruckig's own position_extrema reports only 3 in (ruckig issue #215)
    segments = [
        move_to([30.0, 0.0, 0.0], [-20.0, 0.0, 0.0], current_vel_field=[40.0, 0.0, 0.0]).segments[0],
        move_to([-40.0, -40.0, 0.0], [20.0, 30.0, 1.0], current_vel_field=[8.0, -5.0, 0.5]).segments[0],
        turn([0.0, 0.0, 0.2], 2.0, current_omega_rad_per_s=-2.0).segments[0],
    ]
    for segment in segments:
        t = np.linspace(0.0, segment.duration, 400001)
        for axis in segment.axes:
            p, v, a = axis.evaluate(t)
            speed, accel, low, high = axis.extremes()
            # exact: never below the samples, and above them by at most what one sample step can miss
            assert -1e-12 <= speed - np.abs(v).max() <= 1e-6 and -1e-12 <= accel - np.abs(a).max() <= 1e-4
            assert -1e-12 <= p.min() - low <= 1e-6 and -1e-12 <= high - p.max() <= 1e-6
    assert segments[0].axes[0].extremes()[2] == pytest.approx(-28.16, abs=0.01)


def test_a_turn_from_a_state_up_to_start_over_limit_times_the_limits_is_planned():
    from basebot_plan.motion.moves import START_OVER_LIMIT

    omega_max, alpha_max = math.pi, math.pi  # the tuned robot: omega_max binds (v_max / w = 4.63 rad/s)
    for omega0, alpha0 in ((START_OVER_LIMIT * omega_max, 0.0), (-omega_max, START_OVER_LIMIT * alpha_max)):
        traj = turn([0.0, 0.0, 0.0], 1.0, current_omega_rad_per_s=omega0, current_alpha_rad_per_s2=alpha0)
        assert traj.duration < 10.0
        assert wrapped(traj.end_pose_field[2] - 1.0) == pytest.approx(0.0, abs=1e-9)
    with pytest.raises(ParameterError, match=r"^current_omega_rad_per_s must be within \+-6\.283"):
        turn([0.0, 0.0, 0.0], 1.0, current_omega_rad_per_s=np.nextafter(START_OVER_LIMIT * omega_max, 10.0))
