"""SimDrive and SimLimelight against hand-worked numbers and a fine Euler integration of the same ODE."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from basebot_plan import ParameterError, RobotParams
from basebot_plan.drive.follower import follow
from basebot_plan.drive.sim import (
    SimDrive,
    SimLimelight,
    wheel_coast_float,
    wheel_response,
    wheel_step_float,
)
from basebot_plan.geometry import compose_exp_chain, wrap_angle_float
from basebot_plan.motion.timing import plan_path
from basebot_plan.motion.trajectory import Trajectory
from basebot_plan.params import FeedforwardParams
from basebot_plan.robot import MecanumKinematics

# Reference §4.2.1 and §4.6-4.7 values, worked by hand (eq. 29-30: kV' = kV / inPerTick).
IN_PER_TICK = 0.002958762251124946
KS = 0.7277143118850069
KV = 0.0005548815688021238 / IN_PER_TICK  # ~0.1875 V per in/s
KA = 0.000055 / IN_PER_TICK  # ~0.01859 V per in/s^2
TAU = KA / KV  # ~0.099 s
W = IN_PER_TICK * 3651.249759136032  # ~10.80 in, docs/design.md §3
PAR_Y = -953.3323765076996
PERP_X = -580.0203235462603


def euler_wheel(v0, u, duration, dt=1e-5):
    """Oracle: forward Euler on kA' dv/dt = u - kS sign(v) - kV' v with static friction, tiny steps."""
    v, x = float(v0), 0.0
    for _ in range(int(round(duration / dt))):
        if v == 0.0 and abs(u) <= KS:
            continue
        s = math.copysign(1.0, v) if v != 0.0 else math.copysign(1.0, u)
        v_new = v + dt * (u - KS * s - KV * v) / KA
        if v != 0.0 and v_new * v < 0.0 and abs(u) <= KS:
            v_new = 0.0  # friction stops it; it cannot reverse
        x += 0.5 * (v + v_new) * dt
        v = v_new
    return v, x


@pytest.mark.parametrize(
    "v0, u",
    [
        (0.0, 6.0),  # start from rest
        (30.0, 6.0),  # decelerate, stay positive
        (30.0, 0.3),  # coast to a stop: |u| < kS
        (20.0, -6.0),  # reverse through zero
        (0.0, 0.5),  # held by static friction
        (-10.0, 12.0),  # reverse the other way
    ],
)
def test_wheel_response_matches_fine_euler(v0, u):
    t = np.linspace(0.0, 0.3, 7)
    v_end, x = wheel_response(np.array([v0]), np.array([u]), t, KS, KV, TAU)
    coarse, fine = euler_wheel(v0, u, 0.3, 2e-5), euler_wheel(v0, u, 0.3, 1e-5)
    v_ref, x_ref = (2.0 * f - c for f, c in zip(fine, coarse, strict=True))  # Richardson: Euler is O(dt)
    assert v_end[0] == pytest.approx(v_ref, abs=2e-4)
    assert x[-1, 0] == pytest.approx(x_ref, abs=1e-4)
    assert x[0, 0] == 0.0


def test_steady_speed_static_friction_and_saturation_by_hand():
    sim = SimDrive(battery_volts=12.0)
    sim.write(np.array([0.5, 0.5, 0.5, 0.5]))
    sim.wait_until(3.0)  # 30 time constants
    assert sim.wheel_vel_in_per_s == pytest.approx(np.full(4, (12.0 * 0.5 - KS) / KV), rel=1e-9)

    held = SimDrive(battery_volts=12.0)
    held.write(np.full(4, 0.9 * KS / 12.0))  # 0.9 kS of drive: cannot break away
    held.wait_until(1.0)
    assert np.all(held.wheel_vel_in_per_s == 0.0)
    assert np.all(held.true_pose_field == 0.0)

    saturated = SimDrive(battery_volts=12.0)
    saturated.write(np.array([3.0, 3.0, 3.0, 3.0]))
    saturated.wait_until(3.0)
    assert saturated.powers == pytest.approx(np.ones(4))
    assert saturated.wheel_vel_in_per_s == pytest.approx(np.full(4, (12.0 - KS) / KV), rel=1e-9)


def test_straight_drive_encoders_count_distance_by_hand():
    sim = SimDrive()
    sim.write(np.full(4, 0.4))
    sim.wait_until(2.0)
    distance = sim.true_pose_field[0]
    # one wheel speed for all: x distance = mean wheel distance, no turn, no strafe
    v_inf = (12.0 * 0.4 - KS) / KV
    assert distance == pytest.approx(v_inf * 2.0 - v_inf * TAU * (1.0 - math.exp(-2.0 / TAU)), rel=1e-9)
    reading = sim.read()
    assert reading.par_ticks == round(distance / IN_PER_TICK)
    assert reading.perp_ticks == 0
    assert reading.heading_rad == 0.0
    assert reading.par_vel_ticks_per_s == pytest.approx(v_inf / IN_PER_TICK, abs=1.0)


def test_turn_in_place_encoders_see_their_offsets_by_hand():
    sim = SimDrive(initial_pose_field=(10.0, -5.0, 0.0))
    p = 0.3
    sim.write(np.array([-p, -p, p, p]))  # FL, BL back, BR, FR forward: CCW (eq. 38 with vx = vy = 0)
    sim.wait_until(0.25)
    pose = sim.true_pose_field
    v_inf = (12.0 * p - KS) / KV
    wheel_distance = v_inf * 0.25 - v_inf * TAU * (1.0 - math.exp(-0.25 / TAU))
    heading = wheel_distance / W  # omega = (-FL - BL + BR + FR) / (4 w)
    assert pose[:2] == pytest.approx([10.0, -5.0], abs=1e-9)
    assert pose[2] == pytest.approx(heading, rel=1e-9)
    reading = sim.read()
    assert reading.par_ticks == round(PAR_Y * heading)
    assert reading.perp_ticks == round(PERP_X * heading)


def fine_euler_pose(powers_seq, dt_control, volts=12.0, dt=1e-5):
    """Oracle for the whole plant: wheels by Euler (no reversals here), pose by Euler in the field frame."""
    m = IN_PER_TICK / 0.00237698919596079
    v = np.zeros(4)
    pose = np.zeros(3)
    for powers in powers_seq:
        u = volts * np.asarray(powers)
        for _ in range(int(round(dt_control / dt))):
            moving = (v != 0.0) | (np.abs(u) > KS)
            s = np.where(v != 0.0, np.sign(v), np.sign(u))
            v = np.where(moving, v + dt * (u - KS * s - KV * v) / KA, 0.0)
            fl, bl, br, fr = v
            vx, vy = (fl + bl + br + fr) / 4, (-fl + bl - br + fr) / (4 * m)
            w = (-fl - bl + br + fr) / (4 * W)
            c, sn = math.cos(pose[2]), math.sin(pose[2])
            pose = pose + dt * np.array([c * vx - sn * vy, sn * vx + c * vy, w])
    return pose


def test_driving_while_turning_matches_fine_euler_oracle():
    seq = [[0.5, 0.3, 0.6, 0.4], [0.6, 0.2, 0.7, 0.3], [0.4, 0.4, 0.6, 0.6]]
    sim = SimDrive()
    for k, powers in enumerate(seq):
        sim.write(np.array(powers))
        sim.wait_until(0.1 * (k + 1))
    expected = fine_euler_pose(seq, 0.1)
    assert sim.true_pose_field == pytest.approx(expected, abs=2e-3)


def test_seeded_noise_is_reproducible_and_drift_is_linear():
    def run(seed):
        sim = SimDrive(encoder_noise_ticks=3.0, imu_noise_rad=1e-3, seed=seed)
        sim.write(np.array([0.3, 0.4, 0.5, 0.6]))
        out = []
        for k in range(5):
            sim.wait_until(0.02 * (k + 1))
            out.append(sim.read())
        return out

    assert run(7) == run(7)
    assert run(7) != run(8)
    drift = SimDrive(imu_drift_rad_per_s=0.01)
    drift.wait_until(2.0)
    assert drift.read().heading_rad == pytest.approx(0.02, abs=1e-12)
    assert drift.read().heading_rate_rad_per_s == pytest.approx(0.01, abs=1e-12)


def test_battery_sag_under_load_by_hand():
    sim = SimDrive(battery_volts=13.0, battery_sag_volts_per_power=0.25)
    sim.write(np.array([1.0, -0.5, 0.5, 0.0]))
    assert sim.read().battery_volts == pytest.approx(13.0 - 0.25 * 2.0)


def test_model_mismatch_changes_the_plant():
    slow = RobotParams(feedforward=FeedforwardParams(kv_volts_per_tick_per_s=1.1 * 0.0005548815688021238))
    sim = SimDrive(slow)
    sim.write(np.full(4, 0.5))
    sim.wait_until(3.0)
    assert sim.wheel_vel_in_per_s[0] == pytest.approx((6.0 - KS) / (1.1 * KV), rel=1e-9)


def test_bad_inputs_raise_parameter_error():
    with pytest.raises(ParameterError, match="powers"):
        SimDrive().write(np.array([0.1, 0.2, np.nan, 0.0]))
    with pytest.raises(ParameterError, match="powers"):
        SimDrive().write(np.zeros(3))
    with pytest.raises(ParameterError, match="time_s"):
        sim = SimDrive()
        sim.wait_until(1.0)
        sim.wait_until(0.5)
    with pytest.raises(ParameterError, match="ka_volts"):
        SimDrive(RobotParams(feedforward=FeedforwardParams(ka_volts_per_tick_per_s2=0.0)))
    with pytest.raises(ParameterError, match="initial_pose_field"):
        SimDrive(initial_pose_field=(0.0, 0.0))


def test_limelight_angles_area_and_field_of_view_by_hand():
    goal = np.array([60.0, 0.0])
    cam = SimLimelight(
        goal, goal_height_in=40.0, camera_height_in=10.0, camera_pitch_deg=20.0, ta_scale_percent_ft2=36.0
    )
    # robot at the origin facing 10 deg left of the goal: the goal is 10 deg to the right -> tx = +10
    r = cam.observe(np.array([0.0, 0.0, math.radians(10.0)]))
    assert r.has_target
    assert r.tx_deg == pytest.approx(10.0)
    assert r.ty_deg == pytest.approx(math.degrees(math.atan2(30.0, 60.0)) - 20.0)
    assert r.ta_percent == pytest.approx(36.0 / 5.0**2)  # 60 in = 5 ft
    # 27.25 deg is the edge of the field of view (reference §2.1): 27 inside, 28 outside
    assert cam.observe(np.array([0.0, 0.0, math.radians(-27.0)])).has_target
    outside = cam.observe(np.array([0.0, 0.0, math.radians(-28.0)]))
    assert not outside.has_target and outside.tx_deg == 0.0 and outside.ta_percent == 0.0
    # the goal behind the robot is never seen
    assert not cam.observe(np.array([0.0, 0.0, math.pi])).has_target


@pytest.mark.parametrize("physics_dt_s", [0.05, 0.004])
def test_steady_arc_matches_the_circle_by_hand(physics_dt_s):
    # equal left and right side powers: vy = 0, constant (vx, omega) once the wheels are at steady speed
    sim = SimDrive(initial_pose_field=(10.0, -20.0, 0.3), physics_dt_s=physics_dt_s)
    sim.write(np.array([0.3, 0.3, 0.6, 0.6]))
    sim.wait_until(4.0)  # 40 tau: the wheels are at their final speed to double precision
    vx, vy, omega = sim.true_vel_robot
    assert vy == pytest.approx(0.0, abs=1e-12) and omega > 0.5
    x0, y0, h0 = sim.true_pose_field
    sim.wait_until(5.0)
    # a circle of radius R = vx / omega:
    # x = x0 + R (sin(h0 + w t) - sin h0), y = y0 - R (cos(h0 + w t) - cos h0)
    r, h1 = vx / omega, h0 + omega * 1.0
    expected = [x0 + r * (math.sin(h1) - math.sin(h0)), y0 - r * (math.cos(h1) - math.cos(h0))]
    np.testing.assert_allclose(sim.true_pose_field[:2], expected, atol=1e-9)


@pytest.mark.parametrize(
    ("make", "name"),
    [
        (lambda: SimDrive(true_robot="x"), "true_robot"),
        (lambda: SimDrive(physics_dt_s=1e-9), "physics_dt_s"),
        (lambda: SimDrive(physics_dt_s=1.0), "physics_dt_s"),
        (lambda: SimDrive().wait_until(1e12), "time_s"),
        (lambda: SimDrive().wait_until(math.nan), "time_s"),
        (lambda: SimDrive().wait_until("1"), "time_s"),
        (lambda: SimLimelight((0.0, 0.0)).observe([math.nan, 0.0, 0.0]), "pose_field"),
        (lambda: SimLimelight((0.0, 0.0)).observe([1.0, 2.0]), "pose_field"),
    ],
)
def test_bad_simulator_arguments(make, name):
    with pytest.raises(ParameterError, match=name):
        make()


def test_the_simulated_battery_rests_at_the_robot_files_nominal_voltage():
    robot = RobotParams(feedforward=FeedforwardParams(nominal_battery_volts=13.2))
    assert SimDrive(robot).read().battery_volts == 13.2
    assert SimDrive().read().battery_volts == 12.0  # the default robot file's ASSUMPTION
    assert SimDrive(robot, battery_volts=11.0).read().battery_volts == 11.0


@given(
    st.lists(st.floats(-80.0, 80.0).map(lambda v: 0.0 if abs(v) < 1.0 else v), min_size=4, max_size=4),
    st.lists(st.floats(-14.0, 14.0), min_size=4, max_size=4),
)
def test_the_float_coast_is_wheel_responses_first_branch(v0, volts):
    # every wheel on v_inf + (v0 - v_inf) e^(-t/tau) until t_stop, where the first that stops is at zero
    v_inf, t_stop = wheel_coast_float(v0, volts, KS, KV, TAU)
    t = np.linspace(0.0, min(t_stop, 0.5), 6)
    for t_k in t[1:]:
        v_end, _ = wheel_response(np.array(v0), np.array(volts), np.array([0.0, t_k]), KS, KV, TAU)
        coast = np.array(v_inf) + (np.array(v0) - v_inf) * math.exp(-t_k / TAU)
        np.testing.assert_allclose(v_end, coast, rtol=1e-9, atol=1e-9)
    if math.isfinite(t_stop):
        v_end, _ = wheel_response(np.array(v0), np.array(volts), np.array([0.0, t_stop]), KS, KV, TAU)
        assert np.min(np.abs(v_end)) < 1e-9  # the first wheel to stop is at rest at t_stop


@given(
    st.floats(-80.0, 80.0).map(lambda v: 0.0 if abs(v) < 1.0 else v),
    st.floats(-14.0, 14.0),
    st.floats(1e-4, 0.5),
)
def test_the_float_step_is_wheel_response(v0, volts, t_s):
    # through the instant a wheel reaches zero, and from rest or held there after it
    v_end, x = wheel_response(np.array([v0]), np.array([volts]), np.array([0.0, t_s]), KS, KV, TAU)
    assert wheel_step_float(v0, volts, t_s, KS, KV, TAU) == pytest.approx((v_end[0], x[-1, 0]), abs=1e-9)


class ArrayPlant:
    """Oracle: SimDrive's integrator as it was before its float form (issue 24), on numpy arrays: each
    wheel's exact response at every sub-step's end (``wheel_response``), the robot-frame motion by the
    forward kinematics, the pose by ``geometry.compose_exp_chain`` over the sub-steps' motions."""

    def __init__(self, robot, pose, sag, physics_dt_s):
        self.ks, self.kv = robot.feedforward.ks_volts, robot.kv_volts_per_in_per_s
        self.tau = robot.ka_volts_per_in_per_s2 / self.kv
        self.model = (self.ks, self.kv, self.tau)
        self.volts, self.sag, self.dt = robot.feedforward.nominal_battery_volts, sag, physics_dt_s
        self.twist_from_wheels = MecanumKinematics.from_drive(robot.drive).forward(np.eye(4)).T
        self.ticks_from_twist = np.array(
            [
                [1.0 / robot.drive.in_per_tick, 0.0, robot.odometry.par_y_ticks],
                [0.0, 1.0 / robot.drive.in_per_tick, robot.odometry.perp_x_ticks],
            ]
        )
        self.pose, self.heading = np.array(pose, dtype=float), float(pose[2])
        self.wheel_v, self.wheel_x, self.encoders, self.powers = (
            np.zeros(4),
            np.zeros(4),
            np.zeros(2),
            np.zeros(4),
        )
        self.time_s = 0.0

    def write(self, powers):
        self.powers = np.clip(powers, -1.0, 1.0)

    def wait_until(self, time_s):
        duration = time_s - self.time_s
        substeps = max(1, math.ceil(duration / self.dt - 1e-9))
        t = np.arange(substeps + 1) * (duration / substeps)
        battery = self.volts - self.sag * np.abs(self.powers).sum()
        v_end, x = wheel_response(self.wheel_v, battery * self.powers, t, self.ks, self.kv, self.tau)
        motion = x @ self.twist_from_wheels.T
        self.pose = compose_exp_chain(self.pose, np.diff(motion, axis=0))
        self.heading += motion[-1, 2]
        self.encoders = self.encoders + self.ticks_from_twist @ motion[-1]
        self.wheel_x, self.wheel_v, self.time_s = self.wheel_x + x[-1], v_end, time_s


class RecordingSim(SimDrive):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.writes = []

    def write(self, powers):
        super().write(powers)
        self.writes.append((self.time_s, np.array(powers, dtype=float)))


@pytest.mark.parametrize("physics_dt_s", [0.001, 0.003])
def test_the_float_integrator_equals_the_array_integrator_on_a_long_run(physics_dt_s):
    # 30 s round a square with the drive 10 % faster and 10 % heavier than tuned, noisy sensors and a
    # sagging battery: the powers the follower wrote, replayed into the array oracle and a second
    # SimDrive, give the same plant. Both integrate the same closed-form wheel motion and the same SE(2)
    # exponentials and differ only in the order of float operations (~1e-16 relative each), so over
    # the 30,000 sub-steps of poses of ~50 in they may part by ~1e-10 in: 1e-8 in is 3e5 times below a
    # dead-wheel tick (0.003 in), and the readings (integer ticks) agree exactly.
    corners = [(0.0, 0.0, 0.0), (48.0, 0.0, math.pi / 2), (48.0, 48.0, math.pi), (0.0, 48.0, -math.pi / 2)]
    legs = [plan_path(np.array([corners[i], corners[(i + 1) % 4]])) for i in range(4)]
    pieces = [legs[i % 4] for i in range(5)]
    route = pieces[0].then(*pieces[1:], Trajectory.hold(corners[1], 30.0 - sum(p.duration for p in pieces)))
    ff = FeedforwardParams()
    true_robot = RobotParams(
        feedforward=FeedforwardParams(
            ks_volts=ff.ks_volts,
            kv_volts_per_tick_per_s=0.9 * ff.kv_volts_per_tick_per_s,
            ka_volts_per_tick_per_s2=1.1 * ff.ka_volts_per_tick_per_s2,
        )
    )
    plant = {"battery_sag_volts_per_power": 0.3, "physics_dt_s": physics_dt_s}
    noisy = RecordingSim(
        true_robot,
        initial_pose_field=route.start_pose_field,
        encoder_noise_ticks=2.0,
        imu_noise_rad=2e-4,
        imu_drift_rad_per_s=2e-3,
        seed=5,
        **plant,
    )
    follow(route, noisy, timeout_after_end_s=0.0)
    assert noisy.time_s == pytest.approx(30.0) and len(noisy.writes) > 1500
    oracle = ArrayPlant(true_robot, route.start_pose_field, 0.3, physics_dt_s)
    sim = SimDrive(true_robot, initial_pose_field=route.start_pose_field, **plant)
    stops = 0  # waits in which a wheel reaches zero: SimDrive's branch for them is tested too
    for time_s, powers in noisy.writes:
        battery_volts = oracle.volts - oracle.sag * np.abs(oracle.powers).sum()
        coast = wheel_coast_float(
            oracle.wheel_v.tolist(), (battery_volts * oracle.powers).tolist(), *oracle.model
        )
        stops += coast[1] < time_s - oracle.time_s
        oracle.wait_until(time_s)
        sim.wait_until(time_s)
        pose = sim.true_pose_field
        np.testing.assert_allclose(pose[:2], oracle.pose[:2], rtol=0.0, atol=1e-8)
        assert abs(wrap_angle_float(pose[2] - oracle.pose[2])) < 1e-10  # the route turns through +-pi
        np.testing.assert_allclose(sim.wheel_vel_in_per_s, oracle.wheel_v, rtol=0.0, atol=1e-8)
        np.testing.assert_allclose(sim.wheel_position_in, oracle.wheel_x, rtol=0.0, atol=1e-8)
        reading = sim.read()
        assert (reading.par_ticks, reading.perp_ticks) == tuple(round(e) for e in oracle.encoders)
        assert reading.heading_rad == pytest.approx(wrap_angle_float(oracle.heading), abs=1e-12)
        assert reading.battery_volts == pytest.approx(12.0 - 0.3 * np.abs(oracle.powers).sum(), abs=1e-12)
        oracle.write(powers)
        sim.write(powers)
    assert np.abs(oracle.pose[:2] - route.end_pose_field[:2]).max() < 3.0  # it did follow the route
    assert stops > 20
