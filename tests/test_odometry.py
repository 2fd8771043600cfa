"""Two-dead-wheel + IMU localizer (reference §4.7; docs/design.md §3) against an independent wheel model.

Inverse model, written here from rigid-body kinematics (not from the code under test): a robot moving
with robot-frame twist (vx, vy, omega) moves a point at robot-frame position (px, py) with robot-frame
velocity (vx - omega * py, vy + omega * px).

- The parallel wheel (at lateral position y_par, measuring robot x) reads (vx - omega * y_par) / inPerTick
  ticks/s. The localizer's dx = inPerTick * (d_par - parYTicks * d_heading) recovers vx * dt exactly when
  -omega * y_par * dt / inPerTick - parYTicks * omega * dt = 0, i.e. parYTicks = -y_par / inPerTick.
- The perpendicular wheel (at forward position x_perp, measuring robot y) reads
  (vy + omega * x_perp) / inPerTick; dy = inPerTick * (d_perp - perpXTicks * d_heading) recovers vy * dt
  when perpXTicks = x_perp / inPerTick.

For a constant twist the wheels' robot-frame velocities are constant, so the ticks grow linearly in
time, and the robot follows a circular arc whose field pose is written out in closed form below.
"""

import math

import numpy as np
import pytest

from basebot_plan import ParameterError, RobotParams
from basebot_plan.robot import TwoDeadWheelLocalizer

ROBOT = RobotParams()
IN_PER_TICK = ROBOT.drive.in_per_tick
Y_PAR_IN = -ROBOT.odometry.par_y_ticks * IN_PER_TICK  # about +2.82 in (left of centre)
X_PERP_IN = ROBOT.odometry.perp_x_ticks * IN_PER_TICK  # about -1.72 in (behind centre)


def wrap(angle):
    return (angle + math.pi) % (2 * math.pi) - math.pi


def wheel_rates_ticks_per_s(vx, vy, omega):
    """Dead-wheel readings per second for a robot twist (the inverse model above)."""
    return (vx - omega * Y_PAR_IN) / IN_PER_TICK, (vy + omega * X_PERP_IN) / IN_PER_TICK


def arc_pose_field(start, vx, vy, omega, t):
    """Closed-form field pose after moving for t s with constant robot twist from pose ``start``.

    Field velocity is R(theta0 + omega tau) (vx, vy); integrating R(omega tau) over [0, t] gives
    (1/omega) [[sin wt, cos wt - 1], [1 - cos wt, sin wt]] (t * identity when omega = 0).
    """
    x0, y0, th0 = start
    if omega == 0.0:
        dx_r, dy_r = vx * t, vy * t
    else:
        s, c = math.sin(omega * t), math.cos(omega * t)
        dx_r = (s * vx + (c - 1.0) * vy) / omega
        dy_r = ((1.0 - c) * vx + s * vy) / omega
    c0, s0 = math.cos(th0), math.sin(th0)
    return np.array([x0 + c0 * dx_r - s0 * dy_r, y0 + s0 * dx_r + c0 * dy_r, wrap(th0 + omega * t)])


def drive(
    loc, vx, vy, omega, duration_s, rate_hz=50, imu0=0.0, ticks0=(0.0, 0.0), rounded=False, with_time=False
):
    """Feed the localizer the readings of a constant-twist motion, one update per loop."""
    par_rate, perp_rate = wheel_rates_ticks_per_s(vx, vy, omega)
    n = round(duration_s * rate_hz)
    pose = None
    for k in range(n + 1):
        t = k / rate_hz
        par, perp = ticks0[0] + par_rate * t, ticks0[1] + perp_rate * t
        if rounded:
            par, perp = round(par), round(perp)
        imu = wrap(imu0 + omega * t)
        pose = loc.update(par, perp, imu, time_s=t if with_time else None)
    return pose


def assert_pose_close(got, expected, atol):
    np.testing.assert_allclose(got[:2], expected[:2], atol=atol)
    assert abs(wrap(got[2] - expected[2])) < 1e-9


MOTIONS = {
    "straight": (30.0, 0.0, 0.0),
    "strafe": (0.0, -20.0, 0.0),
    "spin": (0.0, 0.0, 2.0),
    "arc": (25.0, 0.0, 1.2),
    "arc_with_strafe": (18.0, 9.0, -0.8),
}


@pytest.mark.parametrize("name", MOTIONS)
def test_reconstructs_constant_twist_motion_from_exact_ticks(name):
    vx, vy, omega = MOTIONS[name]
    start = (12.0, -30.0, 0.6)
    loc = TwoDeadWheelLocalizer(initial_pose_field=start)
    pose = drive(loc, vx, vy, omega, 2.0, imu0=-1.3, ticks0=(5000.0, -1200.0))
    assert_pose_close(pose, arc_pose_field(start, vx, vy, omega, 2.0), atol=1e-6)


def test_spin_in_place_stays_put():
    loc = TwoDeadWheelLocalizer(initial_pose_field=(10.0, 20.0, 0.0))
    pose = drive(loc, 0.0, 0.0, -math.pi, 1.5)
    np.testing.assert_allclose(pose[:2], [10.0, 20.0], atol=1e-6)
    assert abs(wrap(pose[2] - (-1.5 * math.pi))) < 1e-9


@pytest.mark.parametrize("name", MOTIONS)
def test_rounded_ticks_stay_within_quantisation(name):
    vx, vy, omega = MOTIONS[name]
    duration = 2.0
    loc = TwoDeadWheelLocalizer()
    pose = drive(loc, vx, vy, omega, duration, rounded=True)
    # Each reading is off by at most half a tick; the pose sums rotated deltas of those errors, which
    # telescope to at most one tick per wheel plus half a tick per radian turned (summation by parts).
    bound = math.sqrt(2) * IN_PER_TICK * (1.0 + 0.5 * abs(omega) * duration) + 1e-9
    err = np.hypot(*(pose[:2] - arc_pose_field((0.0, 0.0, 0.0), vx, vy, omega, duration)[:2]))
    assert err <= bound


@pytest.mark.parametrize("imu0", [3 * math.pi / 4, -0.4])
def test_heading_wrap_around_through_pi(imu0):
    # an arc turning +90 deg from field heading 3 pi / 4 crosses +-pi; with imu0 = 3 pi / 4 the IMU yaw
    # itself jumps from +pi to -pi during the turn
    start = (0.0, 0.0, 3 * math.pi / 4)
    vx, vy, omega = 20.0, 0.0, math.pi / 2
    loc = TwoDeadWheelLocalizer(initial_pose_field=start)
    pose = drive(loc, vx, vy, omega, 1.0, imu0=imu0)
    expected = arc_pose_field(start, vx, vy, omega, 1.0)
    assert expected[2] == pytest.approx(-3 * math.pi / 4)
    assert_pose_close(pose, expected, atol=1e-6)
    assert -math.pi <= pose[2] < math.pi


def test_time_varying_motion_against_numerical_integration():
    # twist(t) = (20 cos t, 10 sin 2t, 1.5 sin t): true pose and wheel ticks by fine midpoint integration
    def twist(t):
        return 20.0 * math.cos(t), 10.0 * math.sin(2 * t), 1.5 * math.sin(t)

    substeps, rate_hz, duration = 100, 100, 3.0
    h = 1.0 / (rate_hz * substeps)
    x = y = th = 0.0
    par = perp = 0.0
    loc = TwoDeadWheelLocalizer()
    loc.update(par, perp, th)
    for k in range(round(duration * rate_hz)):
        for j in range(substeps):
            t_mid = (k * substeps + j + 0.5) * h
            vx, vy, om = twist(t_mid)
            th_mid = th + 0.5 * om * h
            x += (math.cos(th_mid) * vx - math.sin(th_mid) * vy) * h
            y += (math.sin(th_mid) * vx + math.cos(th_mid) * vy) * h
            th += om * h
            rp, rq = wheel_rates_ticks_per_s(vx, vy, om)
            par += rp * h
            perp += rq * h
        pose = loc.update(par, perp, wrap(th))
    np.testing.assert_allclose(pose[:2], [x, y], atol=2e-3)
    assert abs(wrap(pose[2] - th)) < 1e-9


def test_first_update_only_latches():
    loc = TwoDeadWheelLocalizer(initial_pose_field=(5.0, -3.0, 1.0))
    np.testing.assert_array_equal(loc.update(1234.0, -567.0, 2.5), [5.0, -3.0, 1.0])
    np.testing.assert_array_equal(loc.vel_robot, np.zeros(3))
    np.testing.assert_allclose(loc.update(1234.0, -567.0, 2.5), [5.0, -3.0, 1.0])
    # the IMU yaw at the first update counts as the initial heading: +0.2 rad of yaw -> heading 1.2
    assert loc.update(1234.0, -567.0, 2.7)[2] == pytest.approx(1.2)


def test_velocity_from_encoder_velocities():
    vx, vy, omega = 15.0, -6.0, 0.9
    par_rate, perp_rate = wheel_rates_ticks_per_s(vx, vy, omega)
    loc = TwoDeadWheelLocalizer()
    loc.update(
        0.0,
        0.0,
        0.0,
        par_vel_ticks_per_s=par_rate,
        perp_vel_ticks_per_s=perp_rate,
        heading_rate_rad_per_s=omega,
    )
    np.testing.assert_allclose(loc.vel_robot, [vx, vy, omega], atol=1e-9)
    loc.update(
        par_rate * 0.02,
        perp_rate * 0.02,
        omega * 0.02,
        par_vel_ticks_per_s=par_rate,
        perp_vel_ticks_per_s=perp_rate,
        heading_rate_rad_per_s=omega,
    )
    np.testing.assert_allclose(loc.vel_robot, [vx, vy, omega], atol=1e-9)


def test_velocity_from_time_differences():
    vx, vy, omega = 22.0, 4.0, -1.1
    loc = TwoDeadWheelLocalizer()
    drive(loc, vx, vy, omega, 0.5, with_time=True)
    np.testing.assert_allclose(loc.vel_robot, [vx, vy, omega], atol=1e-9)


def test_velocity_unknown_without_rates_or_time():
    loc = TwoDeadWheelLocalizer()
    drive(loc, 10.0, 0.0, 0.0, 0.1)
    assert np.isnan(loc.vel_robot).all()


def test_reset_sets_pose_and_keeps_counting():
    loc = TwoDeadWheelLocalizer()
    loc.update(100.0, 200.0, 0.0)
    loc.update(100.0 + 10.0 / IN_PER_TICK, 200.0, 0.0)
    loc.reset((50.0, 50.0, math.pi / 2))
    np.testing.assert_array_equal(loc.pose_field, [50.0, 50.0, math.pi / 2])
    # 5 in forward while heading +y
    pose = loc.update(100.0 + 15.0 / IN_PER_TICK, 200.0, 0.0)
    np.testing.assert_allclose(pose, [50.0, 55.0, math.pi / 2], atol=1e-9)


def test_pose_property_is_a_copy():
    loc = TwoDeadWheelLocalizer()
    loc.pose_field[0] = 99.0
    assert loc.pose_field[0] == 0.0


@pytest.mark.parametrize(
    "args, name",
    [
        ((math.nan, 0.0, 0.0), "par_ticks"),
        ((0.0, math.inf, 0.0), "perp_ticks"),
        ((0.0, 0.0, math.nan), "heading_rad"),
        (("1", 0.0, 0.0), "par_ticks"),
    ],
)
def test_bad_readings(args, name):
    loc = TwoDeadWheelLocalizer()
    with pytest.raises(ParameterError, match=name):
        loc.update(*args)


def test_partial_encoder_velocities_rejected():
    with pytest.raises(ParameterError, match="heading_rate_rad_per_s"):
        TwoDeadWheelLocalizer().update(0.0, 0.0, 0.0, par_vel_ticks_per_s=1.0, perp_vel_ticks_per_s=1.0)
    with pytest.raises(ParameterError, match="perp_vel_ticks_per_s"):
        TwoDeadWheelLocalizer().update(0.0, 0.0, 0.0, par_vel_ticks_per_s=1.0, heading_rate_rad_per_s=0.0)
    with pytest.raises(ParameterError, match="heading_rate_rad_per_s"):
        TwoDeadWheelLocalizer().update(
            0.0, 0.0, 0.0, par_vel_ticks_per_s=1.0, perp_vel_ticks_per_s=1.0, heading_rate_rad_per_s=math.nan
        )


def test_time_must_increase():
    loc = TwoDeadWheelLocalizer()
    loc.update(0.0, 0.0, 0.0, time_s=1.0)
    with pytest.raises(ParameterError, match="time_s"):
        loc.update(0.0, 0.0, 0.0, time_s=1.0)
    with pytest.raises(ParameterError, match="time_s"):
        loc.update(0.0, 0.0, 0.0, time_s=math.nan)


@pytest.mark.parametrize("pose", [(0.0, 0.0), (0.0, math.nan, 0.0), np.zeros((2, 3))])
def test_bad_initial_or_reset_pose(pose):
    with pytest.raises(ParameterError, match="initial_pose_field"):
        TwoDeadWheelLocalizer(initial_pose_field=pose)
    with pytest.raises(ParameterError, match="pose_field"):
        TwoDeadWheelLocalizer().reset(pose)


def test_bad_robot():
    with pytest.raises(ParameterError, match="robot"):
        TwoDeadWheelLocalizer(robot="basebot")


def test_update_is_the_geometry_modules_pose_times_exp_twist():
    # The localizer does its per-loop arithmetic on floats; it must agree with the vectorised SE(2)
    # functions applied to the docs/design.md §3 twist, including across the +-pi heading wrap.
    from basebot_plan.geometry import compose, exp, wrap_angle

    robot = RobotParams()
    ipt, par_y, perp_x = robot.drive.in_per_tick, robot.odometry.par_y_ticks, robot.odometry.perp_x_ticks
    start = np.array([3.0, -4.0, 3.1])
    loc = TwoDeadWheelLocalizer(robot, start)
    rng = np.random.default_rng(5)
    par, perp, heading = 0, 0, 3.1
    loc.update(par, perp, heading)
    expected = start.copy()
    for _ in range(40):
        d_par, d_perp = int(rng.integers(-400, 400)), int(rng.integers(-400, 400))
        d_heading = float(rng.choice([rng.uniform(-0.3, 0.3), rng.uniform(-1e-8, 1e-8)]))
        par, perp = par + d_par, perp + d_perp
        heading = float(wrap_angle(heading + d_heading))
        twist = np.array([ipt * (d_par - par_y * d_heading), ipt * (d_perp - perp_x * d_heading), d_heading])
        expected = compose(expected, exp(twist))
        np.testing.assert_allclose(loc.update(par, perp, heading), expected, atol=1e-9)
