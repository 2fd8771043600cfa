"""Trajectory sampling and validate(), checked on hand-made analytic segments."""

import inspect
import math
from dataclasses import dataclass

import numpy as np
import pytest

from basebot_plan import InfeasiblePathError, ParameterError, Trajectory, validate
from basebot_plan.motion.trajectory import JOIN_TOL, wheel_powers
from basebot_plan.params import MotionLimits, RobotParams

# Reference §4.6 drive values, worked by hand here (docs/design.md §3: w = inPerTick * trackWidthTicks).
IN_PER_TICK = 0.002958762251124946
W = IN_PER_TICK * 3651.249759136032  # ~10.80 in
M = IN_PER_TICK / 0.00237698919596079  # ~1.245


@dataclass(frozen=True)
class Poly:
    """Analytic test segment: each of x, y, heading a polynomial in t (coefficients low to high)."""

    coeffs: tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]
    duration: float

    def sample_field(self, t):
        t = np.asarray(t, dtype=float)
        polys = [np.polynomial.Polynomial(c) for c in self.coeffs]
        pose = np.stack([p(t) for p in polys], -1)
        vel = np.stack([p.deriv(1)(t) for p in polys], -1)
        acc = np.stack([p.deriv(2)(t) for p in polys], -1)
        return pose, vel, acc


@dataclass(frozen=True)
class Spin:
    """Turn in place with omega(t) = peak * sin(pi t / T): max |omega| = peak, max |alpha| = peak pi / T."""

    peak: float
    duration: float

    def sample_field(self, t):
        t = np.asarray(t, dtype=float)
        k = math.pi / self.duration
        heading = self.peak / k * (1.0 - np.cos(k * t))
        zeros = np.zeros_like(t)
        pose = np.stack([zeros + 5.0, zeros - 3.0, heading], -1)
        vel = np.stack([zeros, zeros, self.peak * np.sin(k * t)], -1)
        acc = np.stack([zeros, zeros, self.peak * k * np.cos(k * t)], -1)
        return pose, vel, acc


def test_constant_velocity_line_worst_wheel_by_hand():
    # heading 0.5 rad, field velocity (20, 10) in/s: robot frame = rotate by -0.5.
    heading = 0.5
    seg = Poly(((0.0, 20.0), (0.0, 10.0), (heading,)), 2.0)
    vx_r = math.cos(heading) * 20.0 + math.sin(heading) * 10.0
    vy_r = -math.sin(heading) * 20.0 + math.cos(heading) * 10.0
    worst_wheel = max(abs(vx_r - M * vy_r), abs(vx_r + M * vy_r))  # omega = 0, eq. 38
    report = validate(Trajectory([seg]))
    assert report.worst_ratio("wheel_speed") == pytest.approx(worst_wheel / 50.0, rel=1e-12)
    assert report.worst_ratio("angular_speed") == 0.0
    assert report.worst_ratio("tangential_accel") == 0.0
    assert report.ok()


def test_spin_worst_ratios_and_location():
    seg = Spin(peak=4.0, duration=2.0)  # over the pi limits on purpose
    report = validate(Trajectory([seg]))
    assert report.worst_ratio("angular_speed") == pytest.approx(4.0 / math.pi, rel=1e-9)
    assert report.check("angular_speed").t_s == pytest.approx(1.0, abs=1e-9)  # peak at T/2
    assert report.worst_ratio("angular_accel") == pytest.approx(4.0 * math.pi / 2.0 / math.pi, rel=1e-9)
    assert report.worst_ratio("wheel_speed") == pytest.approx(W * 4.0 / 50.0, rel=1e-9)
    assert not report.ok()
    assert {c.name for c in report.violations} == {"angular_speed", "angular_accel"}
    assert "angular_speed" in str(report)


@pytest.mark.parametrize("accel, expected_ratio", [(40.0, 40.0 / 50.0), (-36.0, 36.0 / 30.0)])
def test_tangential_accel_signed_against_min_and_max(accel, expected_ratio):
    # s(t) = v0 t + a t^2 / 2 along direction 0.3 rad; speed stays positive for t in [0, 1].
    c, s = math.cos(0.3), math.sin(0.3)
    v0 = 40.0
    seg = Poly(((1.0, v0 * c, accel * c / 2), (2.0, v0 * s, accel * s / 2), (0.0,)), 1.0)
    report = validate(Trajectory([seg]))
    assert report.worst_ratio("tangential_accel") == pytest.approx(expected_ratio, rel=1e-9)
    assert report.check("tangential_accel").worst_value == pytest.approx(accel, rel=1e-9)


def _holds(*poses):
    """One 1 s hold at each pose, joined by the constructor (which does not check the joins)."""
    return Trajectory([seg for pose in poses for seg in Trajectory.hold(pose, 1.0).segments])


def test_join_position_jump_reported():
    traj = _holds([0.0, 0.0, 0.0], [0.5, 0.0, 0.0])
    report = validate(traj)
    assert not report.ok()
    (join,) = report.joins
    assert join.t_s == pytest.approx(1.0)
    assert join.position_gap_in == pytest.approx(0.5)
    assert not join.continuous
    assert report.violations == (join,)


def test_join_velocity_jump_reported_and_continuous_join_accepted():
    first = Poly(((0.0, 10.0), (0.0,), (0.0,)), 1.0)  # ends at x = 10 moving at 10 in/s
    jump = Poly(((10.0, 12.0), (0.0,), (0.0,)), 1.0)
    same = Poly(((10.0, 10.0), (0.0,), (0.0,)), 1.0)
    bad = validate(Trajectory([first, jump]))
    assert bad.joins[0].position_gap_in == pytest.approx(0.0, abs=1e-12)
    assert bad.joins[0].velocity_gap_in_per_s == pytest.approx(2.0)
    assert not bad.ok()
    assert validate(Trajectory([first, same])).ok()


def test_heading_made_continuous_across_a_wrapped_join():
    # The second segment starts at the same heading written 2 pi lower: no jump in sample() or validate().
    traj = Trajectory.hold([0.0, 0.0, 3.0], 1.0).then(Trajectory.hold([0.0, 0.0, 3.0 - 2 * math.pi], 1.0))
    assert traj.sample(1.5).pose_field[2] == pytest.approx(3.0)
    assert validate(traj).ok()


def test_acc_robot_is_derivative_of_vel_robot():
    # A curve that turns while it drives: x = 3t + t^2, y = 2t^2 - t^3/3, heading = 0.4 + 1.1t - 0.5t^2.
    seg = Poly(((0.0, 3.0, 1.0), (0.0, 0.0, 2.0, -1 / 3), (0.4, 1.1, -0.5)), 2.0)
    traj = Trajectory([seg])
    t = np.linspace(0.1, 1.9, 37)
    h = 1e-5
    fd = (traj.sample(t + h).vel_robot - traj.sample(t - h).vel_robot) / (2 * h)
    np.testing.assert_allclose(traj.sample(t).acc_robot, fd, atol=1e-6)
    # B a alone is wrong here (the rotation term omega * (v_y, -v_x) matters).
    sample = traj.sample(t)
    c, s = np.cos(sample.pose_field[:, 2]), np.sin(sample.pose_field[:, 2])
    b_a_x = c * sample.acc_field[:, 0] + s * sample.acc_field[:, 1]
    assert np.max(np.abs(b_a_x - fd[:, 0])) > 0.5


def test_wheel_speeds_by_hand():
    seg = Poly(((0.0, 12.0), (0.0, -5.0), (1.0, 0.8)), 1.0)
    t = 0.25
    sample = Trajectory([seg]).sample(t)
    heading = 1.0 + 0.8 * t
    vx = math.cos(heading) * 12.0 + math.sin(heading) * -5.0
    vy = -math.sin(heading) * 12.0 + math.cos(heading) * -5.0
    expected = [vx - M * vy - W * 0.8, vx + M * vy - W * 0.8, vx - M * vy + W * 0.8, vx + M * vy + W * 0.8]
    np.testing.assert_allclose(sample.wheel_speeds, expected, rtol=1e-12)
    np.testing.assert_allclose(sample.vel_robot, [vx, vy, 0.8], rtol=1e-12)


def test_sampling_across_segments_matches_each_segment_and_clamps():
    a = Poly(((0.0, 1.0), (0.0,), (0.0,)), 1.0)
    b = Poly(((1.0, 0.0, -0.5), (0.0, 2.0), (0.0,)), 0.5)
    c = Spin(1.0, 0.7)
    traj = Trajectory([a, b, c])
    assert traj.duration == pytest.approx(2.2)
    rng = np.random.default_rng(3)
    t = rng.uniform(-0.5, 2.7, size=(4, 25))
    got = traj.sample(t)
    assert got.pose_field.shape == (4, 25, 3) and got.wheel_speeds.shape == (4, 25, 4)
    tc = np.clip(t, 0.0, 2.2).ravel()
    expected = np.empty((tc.size, 3))
    for seg, start in ((a, 0.0), (b, 1.0), (c, 1.5)):
        inside = (tc >= start) & (tc <= start + seg.duration)
        expected[inside] = seg.sample_field(tc[inside] - start)[0]
    np.testing.assert_allclose(got.pose_field.reshape(-1, 3), expected, atol=1e-12)
    end = traj.sample(10.0)
    assert end.pose_field.shape == (3,) and end.wheel_speeds.shape == (4,)
    np.testing.assert_allclose(end.pose_field, c.sample_field(np.array([0.7]))[0][0])
    np.testing.assert_allclose(traj.sample(-1.0).pose_field, [0.0, 0.0, 0.0])


def test_hold_is_at_rest():
    traj = Trajectory.hold([1.0, 2.0, 0.3], 2.5)
    sample = traj.sample(np.linspace(0, 2.5, 11))
    np.testing.assert_allclose(sample.pose_field, np.tile([1.0, 2.0, 0.3], (11, 1)))
    assert not sample.vel_field.any() and not sample.wheel_speeds.any()
    np.testing.assert_allclose(traj.end_pose_field, [1.0, 2.0, 0.3])
    np.testing.assert_allclose(traj.end_vel_field, 0.0)


def test_custom_limits_change_ratios():
    seg = Poly(((0.0, 20.0), (0.0,), (0.0,)), 1.0)  # straight ahead: every wheel 20 in/s
    slow = RobotParams(limits=MotionLimits(max_wheel_speed_in_per_s=10.0))
    assert validate(Trajectory([seg], slow)).worst_ratio("wheel_speed") == pytest.approx(2.0)
    # another robot's limits for the same trajectory
    assert validate(Trajectory([seg]), robot=slow).worst_ratio("wheel_speed") == pytest.approx(2.0)
    assert validate(Trajectory([seg])).worst_ratio("wheel_speed") == pytest.approx(20.0 / 50.0)


def test_bad_input():
    with pytest.raises(ParameterError, match="segments"):
        Trajectory([])
    with pytest.raises(ParameterError, match="segments\\[0\\]"):
        Trajectory([object()])
    with pytest.raises(ParameterError, match="t_s"):
        Trajectory.hold([0, 0, 0], 1.0).sample(float("nan"))
    with pytest.raises(ParameterError, match="duration_s"):
        Trajectory.hold([0, 0, 0], -1.0)
    with pytest.raises(ParameterError, match="name"):
        validate(Trajectory.hold([0, 0, 0], 1.0)).worst_ratio("speed")


def test_backward_and_clockwise_motion_count_by_magnitude():
    backward = validate(Trajectory([Poly(((0.0, -40.0), (0.0,), (0.0,)), 1.0)]))
    assert backward.worst_ratio("wheel_speed") == pytest.approx(40.0 / 50.0, rel=1e-12)  # every wheel -40
    # heading = -1.25 t^2: omega = -2.5 t, alpha = -2.5 rad/s^2
    clockwise = validate(Trajectory([Poly(((5.0,), (-3.0,), (0.0, 0.0, -1.25)), 1.0)]))
    assert clockwise.worst_ratio("angular_speed") == pytest.approx(2.5 / math.pi, rel=1e-9)
    assert clockwise.worst_ratio("angular_accel") == pytest.approx(2.5 / math.pi, rel=1e-9)
    assert clockwise.worst_ratio("wheel_speed") == pytest.approx(W * 2.5 / 50.0, rel=1e-9)


def test_join_reports_heading_and_angular_velocity_jumps():
    turned = validate(Trajectory([Poly(((0.0,), (0.0,), (0.0,)), 1.0), Poly(((0.0,), (0.0,), (0.5,)), 1.0)]))
    (join,) = turned.joins
    assert join.heading_gap_rad == pytest.approx(0.5) and not join.continuous
    # heading = t^2 ends at heading 1 with omega 2; the next segment holds heading 1 at omega 0
    spun = validate(
        Trajectory([Poly(((0.0,), (0.0,), (0.0, 0.0, 1.0)), 1.0), Poly(((0.0,), (0.0,), (1.0,)), 1.0)])
    )
    (join,) = spun.joins
    assert join.heading_gap_rad == pytest.approx(0.0, abs=1e-12)
    assert join.angular_velocity_gap_rad_per_s == pytest.approx(2.0) and not join.continuous


def test_sample_at_a_join_time_is_the_next_segments_start():
    a, b = np.array([1.0, 2.0, 0.0]), np.array([5.0, 6.0, 0.5])
    traj = _holds(a, b)
    np.testing.assert_array_equal(traj.sample(1.0).pose_field, b)
    np.testing.assert_array_equal(traj.sample(0.999).pose_field, a)


def _then_error(first, *others):
    with pytest.raises(InfeasiblePathError) as info:
        first.then(*others)
    assert info.value.return_code == "discontinuous_join"
    return str(info.value)


def test_then_refuses_a_position_jump_naming_the_join():
    message = _then_error(Trajectory.hold([0.0, 0.0, 0.0], 1.0), Trajectory.hold([0.5, 0.0, 0.0], 1.0))
    assert "others[0]" in message and "join 0->1 at t = 1.0000 s" in message
    assert "position gap 0.5 in, heading gap 0 rad, velocity gap 0 in/s, omega gap 0 rad/s" in message


def test_then_refuses_a_heading_jump_naming_the_join():
    # the second of ``others`` jumps; the first trajectory has two segments, so the join is 2->3
    two = _holds([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    still = Trajectory.hold([0.0, 0.0, 0.0], 0.5)
    message = _then_error(two, still, Trajectory.hold([0.0, 0.0, 0.3], 1.0))
    assert "others[1]" in message and "join 2->3 at t = 2.5000 s" in message
    assert "position gap 0 in, heading gap 0.3 rad" in message


def test_then_refuses_velocity_and_omega_jumps_naming_the_join():
    first = Trajectory([Poly(((0.0, 10.0), (0.0,), (0.0,)), 1.0)])  # ends at x = 10 moving at 10 in/s
    message = _then_error(first, Trajectory([Poly(((10.0, 12.0), (0.0,), (0.0,)), 1.0)]))
    assert "join 0->1" in message and "position gap 0 in" in message and "velocity gap 2 in/s" in message
    spun = Trajectory([Poly(((0.0,), (0.0,), (0.0, 0.0, 1.0)), 1.0)])  # heading t^2: omega 2 at the end
    message = _then_error(spun, Trajectory.hold([0.0, 0.0, 1.0], 1.0))
    assert "heading gap 0 rad, velocity gap 0 in/s, omega gap 2 rad/s" in message
    with pytest.raises(InfeasiblePathError, match="others\\[0\\]"):
        first.then(Trajectory([Broken(1.0, 0.0)]))  # a start that is not finite is no join either


def test_then_joins_within_join_tol_as_validate_counts_it():
    first = Trajectory([Poly(((0.0, 10.0), (0.0,), (0.0,)), 1.0)])
    near = Trajectory([Poly(((10.0 + 0.5 * JOIN_TOL, 10.0), (0.0,), (0.0,)), 1.0)])
    joined = first.then(near, Trajectory([Poly(((20.0 + 0.5 * JOIN_TOL, 10.0), (0.0,), (0.0,)), 1.0)]))
    assert len(joined.segments) == 3 and joined.duration == pytest.approx(3.0)
    assert validate(joined).ok()  # validate's default join_tol is the same constant
    assert inspect.signature(validate).parameters["join_tol"].default == JOIN_TOL
    far = Trajectory([Poly(((10.0 + 2 * JOIN_TOL, 10.0), (0.0,), (0.0,)), 1.0)])
    assert "position gap 2e-06 in" in _then_error(first, far)
    assert not validate(Trajectory([*first.segments, *far.segments])).ok()  # the constructor still joins


# --- feedforward power and traction -------------------------------------------------------------

KS, KV, KA = 0.7277143118850069, 0.0005548815688021238 / IN_PER_TICK, 0.000055 / IN_PER_TICK  # eq. 29-30


@dataclass(frozen=True)
class Broken:
    """A segment whose samples are NaN past ``bad_from_s``."""

    duration: float
    bad_from_s: float

    def sample_field(self, t):
        t = np.asarray(t, dtype=float)
        pose = np.stack([t, 0.0 * t, 0.0 * t], -1)
        vel = np.stack([np.ones_like(t), 0.0 * t, 0.0 * t], -1)
        pose[t >= self.bad_from_s] = np.nan
        return pose, vel, np.zeros_like(pose)


def test_wheel_power_and_traction_by_hand():
    # along +x at heading 0 from 10 in/s, accelerating at 40 in/s^2 for 1 s: every wheel at v = 10 + 40 t,
    # so the worst power is at the end: (kS + kV' 50 + kA' 40) / 12 V, and the traction |a| = 40 in/s^2
    seg = Poly(((0.0, 10.0, 20.0), (0.0,), (0.0,)), 1.0)
    report = validate(Trajectory([seg]))
    power = (KS + KV * 50.0 + KA * 40.0) / 12.0
    check = report.check("wheel_power")
    assert check.worst_value == pytest.approx(power, rel=1e-9) and check.unit == "power"
    assert check.limit == pytest.approx(0.95) and check.worst_ratio == pytest.approx(power / 0.95, rel=1e-9)
    assert check.t_s == pytest.approx(1.0)
    traction = report.check("traction_accel")
    assert traction.worst_value == pytest.approx(40.0) and traction.limit == pytest.approx(0.7 * 32.2 * 12)
    assert report.ok()
    # braking backwards: v = -50 + 30 t: the worst wheel asks -(kS + kV' 50) + kA' 30 at the start
    back = validate(Trajectory([Poly(((0.0, -50.0, 15.0), (0.0,), (0.0,)), 1.0)]))
    assert back.check("wheel_power").worst_value == pytest.approx(
        (-KS - KV * 50.0 + KA * 30.0) / 12.0, rel=1e-9
    )


def test_traction_counts_the_whole_horizontal_acceleration():
    # a circle of radius 20 in at 60 in/s: 180 in/s^2 toward the centre, no tangential acceleration
    radius, speed = 20.0, 60.0
    w = speed / radius

    @dataclass(frozen=True)
    class Circle:
        duration: float = 1.0

        def sample_field(self, t):
            t = np.asarray(t, dtype=float)
            c, s = np.cos(w * t), np.sin(w * t)
            zero = 0.0 * t
            return (
                np.stack([radius * c, radius * s, zero], -1),
                np.stack([-speed * s, speed * c, zero], -1),
                np.stack([-speed * w * c, -speed * w * s, zero], -1),
            )

    report = validate(Trajectory([Circle()]))
    assert report.check("traction_accel").worst_value == pytest.approx(speed**2 / radius, rel=1e-9)
    assert report.worst_ratio("tangential_accel") == pytest.approx(0.0, abs=1e-9)
    slippery = RobotParams(limits=MotionLimits(traction_coefficient=0.3))  # mu g = 116 in/s^2 < 180
    assert not validate(Trajectory([Circle()]), robot=slippery).ok()


def test_wheel_powers_match_the_feedforward_and_drop_ks_at_rest():
    robot = RobotParams()
    vel_robot = np.array([[20.0, 0.0, 0.0], [0.0, 0.0, 0.0], [5.0, 3.0, 0.5]])
    acc_robot = np.array([[10.0, 0.0, 0.0], [30.0, 0.0, 0.0], [-4.0, 2.0, 0.1]])
    powers = wheel_powers(vel_robot, acc_robot, robot)
    assert powers.shape == (3, 4)
    np.testing.assert_allclose(powers[0], (KS + KV * 20.0 + KA * 10.0) / 12.0)
    np.testing.assert_allclose(powers[1], KA * 30.0 / 12.0)  # at rest: sign(0) = 0, no kS
    matrix = np.array([[1.0, -M, -W], [1.0, M, -W], [1.0, -M, W], [1.0, M, W]])
    v, a = matrix @ vel_robot[2], matrix @ acc_robot[2]
    np.testing.assert_allclose(powers[2], (KS * np.sign(v) + KV * v + KA * a) / 12.0, rtol=1e-12)


def test_a_non_finite_sample_is_a_violation_of_every_limit():
    report = validate(Trajectory([Broken(1.0, 0.5)]))
    assert not report.ok()
    assert all(c.worst_ratio == math.inf and math.isnan(c.worst_value) for c in report.checks)
    assert all(c.t_s == pytest.approx(0.5) and np.isnan(c.pose_field).all() for c in report.checks)
    joined = validate(Trajectory([Broken(1.0, 0.9), Poly(((1.0, 1.0), (0.0,), (0.0,)), 1.0)]))
    assert not joined.joins[0].continuous
    assert validate(Trajectory([Broken(1.0, 2.0)])).ok()  # finite everywhere


def test_validate_bounds_its_sampling_before_sampling():
    hold = Trajectory.hold([0.0, 0.0, 0.0], 1.0)
    for dt in (1e-9, 5e-5, 0.2, 1e12):
        with pytest.raises(ParameterError, match="dt_s"):
            validate(hold, dt_s=dt)
    assert validate(hold, dt_s=1e-4).n_samples == 10003 and validate(hold, dt_s=0.1).ok()
    long = Trajectory.hold([0.0, 0.0, 0.0], 3600.0)
    with pytest.raises(ParameterError, match="samples"):
        validate(long)  # 3.6 million samples at 1 ms
    assert validate(long, dt_s=0.01).ok()


def test_hold_duration_and_robot_are_checked():
    with pytest.raises(ParameterError, match="duration_s"):
        Trajectory.hold([0.0, 0.0, 0.0], 1e12)
    assert Trajectory.hold([0.0, 0.0, 0.0], 3600.0).duration == 3600.0
    with pytest.raises(ParameterError, match="robot"):
        Trajectory.hold([0.0, 0.0, 0.0], 1.0, robot="x")
    with pytest.raises(ParameterError, match="robot"):
        Trajectory([Poly(((0.0,), (0.0,), (0.0,)), 1.0)], robot="x")
    with pytest.raises(ParameterError, match="robot"):
        validate(Trajectory.hold([0.0, 0.0, 0.0], 1.0), robot="x")
    with pytest.raises(ParameterError, match="segments"):
        Trajectory(5)
    assert Trajectory(seg for seg in [Poly(((0.0,), (0.0,), (0.0,)), 1.0)]).duration == 1.0  # any iterable
