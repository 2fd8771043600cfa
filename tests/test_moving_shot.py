"""Shots on the move (basebot_plan.shots.moving and moving_plan, issue 18 part 2).

Oracle: the artifact itself, flown by an ODE written here (scipy's solve_ivp, gravity only, in 3-D) from a
launch built here from the robot's state (the launcher's offset rotated by the heading, the robot's
velocity plus omega x r, the flywheel's exit speed from the eq. 13-15 constants written out), never from
the module's own release state. The acceptance is the goal's opening as simulate scores it (height
within the opening's tolerance of the aim height, the line of flight within half the opening's width of the
aim point), computed here from the field file's numbers; the solutions are in fact exact to 1e-6 ft.
"""

import math
from dataclasses import dataclass

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from basebot_plan.errors import InfeasibleShotError, ParameterError, ProblemFileError
from basebot_plan.field import load_field
from basebot_plan.motion.timing import plan_path
from basebot_plan.motion.trajectory import Trajectory
from basebot_plan.params import RobotParams, ShooterParams, load_robot
from basebot_plan.robot.ballistics import launch_speed_ft_s, ticks_per_s_for_distance, time_of_flight_s
from basebot_plan.shots import (
    MovingReleasePlan,
    ReleaseWeights,
    moving_shot_solution,
    plan_moving_release,
    release_state,
)
from basebot_plan.shots.flight import ball_pass, scored

FIELD = load_field()
RED = FIELD.goal("red")
AIM_IN = np.array(RED.aim_xy_in)
AIM_FT = AIM_IN / 12.0
G = 32.2
THETA = math.radians(48.0)
Y_FT = 3.875
K = 120.0 * 1.2 * 35.0 / (60.0 * math.pi * 0.315)  # ticks/s per ft/s (eq. 13-15, the tuned constants)
TOL_FT = RED.opening_height_tolerance_in / 12.0
HALF_WIDTH_FT = RED.opening_width_in / 2.0 / 12.0


def _robot(lx=0.0, ly=0.0, **shooter):
    return RobotParams(shooter=ShooterParams(launcher_x_in=lx, launcher_y_in=ly, **shooter))


def _launch(pose, vel, heading, ticks, lx, ly):
    """The artifact's start (ft) and velocity (ft/s), 3-D, written out: the launcher at the centre plus
    R(heading) r, moving with the robot's velocity plus omega x R(heading) r, the flywheel's speed along
    the heading at 48 deg."""
    c, s = math.cos(heading), math.sin(heading)
    rx, ry = c * lx - s * ly, s * lx + c * ly
    start = np.array([(pose[0] + rx) / 12.0, (pose[1] + ry) / 12.0, 0.0])
    point = np.array([vel[0] - vel[2] * ry, vel[1] + vel[2] * rx]) / 12.0
    v0 = ticks / K
    velocity = np.array(
        [
            v0 * math.cos(THETA) * c + point[0],
            v0 * math.cos(THETA) * s + point[1],
            v0 * math.sin(THETA),
        ]
    )
    return start, velocity


def _fly(start_ft, velocity_ft_s):
    """Fly the ball (no drag) to its closest horizontal approach to the aim point: (horizontal miss ft,
    height above the launcher ft, time s)."""

    def rhs(t, s):
        return [s[3], s[4], s[5], 0.0, 0.0, -G]

    def closest(t, s):  # (p - A) . v crosses zero from below at the closest approach
        return (s[0] - AIM_FT[0]) * s[3] + (s[1] - AIM_FT[1]) * s[4]

    closest.terminal, closest.direction = True, 1.0
    sol = solve_ivp(rhs, (0.0, 5.0), [*start_ft, *velocity_ft_s], events=closest, rtol=1e-12, atol=1e-12)
    (state,) = sol.y_events[0]
    return math.hypot(state[0] - AIM_FT[0], state[1] - AIM_FT[1]), state[2], float(sol.t_events[0][0])


def _in_opening(miss_ft, height_ft):
    return miss_ft <= HALF_WIDTH_FT and abs(height_ft - Y_FT) <= TOL_FT


def _sideways_state(offset_heading=0.3, omega=1.0, speed=30.0, centre=(-10.0, 0.0)):
    """A robot at ``centre`` heading ``offset_heading`` off the bearing to the aim point, driving
    ``speed`` in/s across that bearing and turning at ``omega`` rad/s."""
    p = np.array(centre)
    bearing = math.atan2(*(AIM_IN - p)[::-1])
    pose = np.array([p[0], p[1], bearing + offset_heading])
    vel = np.array([-speed * math.sin(bearing), speed * math.cos(bearing), omega])
    return pose, vel


# --- the release state ---------------------------------------------------------------------------------


def test_release_state_by_hand():
    # heading pi/2, launcher 5 in forward: R r = (0, 5); omega x R r = 1 * (-5, 0) (in/s)
    state = release_state([10.0, 20.0, math.pi / 2], [30.0, 0.0, 1.0], 1800.0, robot=_robot(5.0, 0.0))
    np.testing.assert_allclose(state.launcher_xy_in, [10.0, 25.0], atol=1e-12)
    np.testing.assert_allclose(state.launcher_vel_in_per_s, [25.0, 0.0], atol=1e-12)
    v0 = 1800.0 / K
    expected = [25.0 / 12.0, v0 * math.cos(THETA), v0 * math.sin(THETA)]
    np.testing.assert_allclose(state.artifact_vel_ft_s, expected, atol=1e-12)
    assert state.speed_ft_s == pytest.approx(v0, rel=1e-14) and state.ticks_per_s == 1800.0
    np.testing.assert_allclose(state.launcher_xy_ft, [10.0 / 12.0, 25.0 / 12.0])


def test_release_state_is_vectorised_and_matches_the_written_out_launch():
    rng = np.random.default_rng(3)
    poses = np.column_stack([rng.uniform(-60, 60, (5, 2)), rng.uniform(-4, 4, 5)])
    vels = rng.uniform(-40, 40, (5, 3))
    ticks = rng.uniform(1500, 2500, 5)
    state = release_state(poses, vels, ticks, robot=_robot(3.0, -4.0))
    assert state.launcher_xy_in.shape == (5, 2) and state.artifact_vel_ft_s.shape == (5, 3)
    for i in range(5):
        start, velocity = _launch(poses[i], vels[i], poses[i, 2], ticks[i], 3.0, -4.0)
        np.testing.assert_allclose(state.launcher_xy_ft[i], start[:2], atol=1e-12)
        np.testing.assert_allclose(state.artifact_vel_ft_s[i], velocity, atol=1e-12)


# --- the stationary case is eq. 9 ---------------------------------------------------------------------


def test_at_rest_with_the_launcher_at_the_centre_it_is_eq_9_exactly():
    pose = np.array([AIM_IN[0] + 120.0, AIM_IN[1], math.pi + 0.2])  # 10 ft from the aim point
    shot = moving_shot_solution(pose, np.zeros(3), goal=RED, field=FIELD)
    assert shot.feasible
    assert shot.speed_ft_s == pytest.approx(launch_speed_ft_s(10.0), rel=1e-13)
    assert shot.ticks_per_s == pytest.approx(ticks_per_s_for_distance(10.0), rel=1e-13)
    assert shot.time_of_flight_s == pytest.approx(time_of_flight_s(10.0), rel=1e-13)
    assert shot.heading_rad == pytest.approx(math.pi, abs=1e-13)
    assert shot.heading_offset_rad == pytest.approx(-0.2, abs=1e-13)
    # by hand: m = 10 tan 48 - 3.875 = 7.2311 ft; v0 = sqrt(32.2 * 100 / (2 cos^2 48 * m)) = 22.2997 ft/s;
    # ticks = 84.883 * 22.2997 = 1892.86 (docs/design.md §3: "a 10 ft shot needs about 1893 ticks/s")
    margin = 10.0 * math.tan(THETA) - Y_FT
    assert margin == pytest.approx(7.2311, abs=1e-4)
    assert shot.speed_ft_s == pytest.approx(math.sqrt(G * 100.0 / (2.0 * math.cos(THETA) ** 2 * margin)))
    assert shot.speed_ft_s == pytest.approx(22.2997, abs=1e-4)
    assert shot.ticks_per_s == pytest.approx(1892.86, abs=0.01)
    assert shot.margin_ft == pytest.approx(margin, rel=1e-12)  # the moving-frame margin is eq. 10's at rest


def test_at_rest_with_the_launcher_off_centre_it_is_eq_9_from_the_launcher():
    robot = _robot(4.0, 5.0)
    pose = np.array([-20.0, 10.0, 2.0])
    shot = moving_shot_solution(pose, np.zeros(3), robot=robot, goal=RED, field=FIELD)
    start, velocity = _launch(pose, np.zeros(3), shot.heading_rad, shot.ticks_per_s, 4.0, 5.0)
    d = math.hypot(*(AIM_FT - start[:2]))
    assert shot.ticks_per_s == pytest.approx(ticks_per_s_for_distance(d), rel=1e-12)
    # the firing line from the launcher passes through the aim point
    e = np.array([math.cos(shot.heading_rad), math.sin(shot.heading_rad)])
    lateral = e[0] * (AIM_FT - start[:2])[1] - e[1] * (AIM_FT - start[:2])[0]
    assert abs(lateral) < 1e-12


# --- moving shots, flown ---------------------------------------------------------------------------------


@pytest.mark.parametrize("offset_in", [(0.0, 5.0), (5.0, 0.0), (3.0, -4.0), (-5.0, 0.0)])
@pytest.mark.parametrize("omega", [1.0, -1.0])
def test_a_moving_turning_shot_flies_into_the_opening(offset_in, omega):
    lx, ly = offset_in
    pose, vel = _sideways_state(omega=omega)  # 30 in/s across the bearing, turning at 1 rad/s
    shot = moving_shot_solution(pose, vel, robot=_robot(lx, ly), goal=RED, field=FIELD)
    assert shot.feasible and shot.residual_ft < 1e-9
    start, velocity = _launch(pose, vel, shot.heading_rad, shot.ticks_per_s, lx, ly)
    miss, height, t = _fly(start, velocity)
    assert miss < 1e-6 and abs(height - Y_FT) < 1e-6
    assert t == pytest.approx(shot.time_of_flight_s, abs=1e-6)
    assert _in_opening(miss, height)
    # the module's own release state is the same launch
    np.testing.assert_allclose(shot.release.launcher_xy_ft, start[:2], atol=1e-12)
    np.testing.assert_allclose(shot.release.artifact_vel_ft_s, velocity, atol=1e-12)
    # and simulate's scoring of a launch carried by the launcher point's velocity agrees
    e = np.array([math.cos(shot.heading_rad), math.sin(shot.heading_rad)])
    point_ft_s = velocity[:2] - shot.speed_ft_s * math.cos(THETA) * e  # the launcher point's velocity
    passed = ball_pass(
        start[:2],
        shot.heading_rad,
        shot.speed_ft_s,
        AIM_FT,
        vel_field_ft_s=point_ft_s,
        shooter=ShooterParams(),
    )
    assert scored(passed, RED, ShooterParams())
    assert abs(passed.height_ft - Y_FT) < 1e-9 and abs(passed.lateral_ft) < 1e-9


def test_a_launcher_far_off_centre_on_a_fast_turn_is_aimed_by_the_heading_scan(monkeypatch):
    """18 in forward and 18 in left, 76 in/s and 2.9 rad/s (omega x r is 74 in/s): the heading's fixed
    point does not contract, and the scan of a full turn of headings finds the aim; it flies true."""
    from basebot_plan.shots import moving

    scans = []
    original = moving._heading_scan
    monkeypatch.setattr(moving, "_heading_scan", lambda *a: scans.append(a) or original(*a))
    pose = np.array([-25.65805604, 0.86915767, 4.03772132])
    vel = np.array([-71.86042148, 25.29140611, 2.92164601])
    shot = moving_shot_solution(pose, vel, robot=_robot(18.0, 18.0), goal=RED, field=FIELD)
    assert scans and shot.residual_ft < 1e-9
    assert [f.reason for f in shot.failures] == ["flywheel_above_max"]  # 2740 ticks/s: a real answer
    start, velocity = _launch(pose, vel, shot.heading_rad, shot.ticks_per_s, 18.0, 18.0)
    miss, height, _ = _fly(start, velocity)
    assert miss < 1e-6 and abs(height - Y_FT) < 1e-6


def test_the_rotation_term_is_what_puts_it_in():
    """Flown without omega x r (the robot's velocity alone), the same shot misses by about |omega r| tau
    (the launcher 5 in forward: omega x r is across the line of flight)."""
    lx, ly = 5.0, 0.0
    pose, vel = _sideways_state(omega=1.0)
    shot = moving_shot_solution(pose, vel, robot=_robot(lx, ly), goal=RED, field=FIELD)
    start, velocity = _launch(pose, vel, shot.heading_rad, shot.ticks_per_s, lx, ly)
    _, without = _launch(pose, [vel[0], vel[1], 0.0], shot.heading_rad, shot.ticks_per_s, lx, ly)
    miss, height, _ = _fly(start, without)
    expected_in = 1.0 * 5.0 * shot.time_of_flight_s  # 5 in/s for ~0.45 s
    assert miss * 12.0 == pytest.approx(expected_in, rel=0.2)
    assert miss * 12.0 > 1.5
    # and a shot solved as if the robot stood still misses by the robot's drift: out of the opening
    still = moving_shot_solution(pose, np.zeros(3), robot=_robot(lx, ly), goal=RED, field=FIELD)
    start, velocity = _launch(pose, vel, still.heading_rad, still.ticks_per_s, lx, ly)
    miss, height, _ = _fly(start, velocity)
    assert not _in_opening(miss, height)


def test_infeasible_is_an_answer_with_its_reasons():
    pose, vel = _sideways_state()
    slow = _robot(max_flywheel_ticks_per_s=1500.0)
    shot = moving_shot_solution(pose, vel, robot=slow, goal=RED, field=FIELD)
    assert not shot.feasible and shot.failures[0].reason == "flywheel_above_max"
    with pytest.raises(InfeasibleShotError) as info:
        shot.raise_if_infeasible()
    assert info.value.reason == "flywheel_above_max"
    # 2 ft from the aim point, the aim point is above the launch line (3.49 ft at rest)
    near = np.array([AIM_IN[0] + 24.0, AIM_IN[1], math.pi])
    shot = moving_shot_solution(near, np.zeros(3), goal=RED, field=FIELD)
    assert not shot.feasible and shot.failures[0].reason == "not_below_launch_line"
    assert shot.release is None and math.isnan(shot.ticks_per_s)
    # 4.5 ft away it scores at rest (2162 ticks/s); driving at the goal at 40 in/s the aim point closes on
    # the launcher's frame during the flight (4.5 ft - 3.3 ft/s * tau), near the launch line, and the
    # flywheel cannot make it
    close = np.array([AIM_IN[0] + 54.0, AIM_IN[1], math.pi])
    assert moving_shot_solution(close, np.zeros(3), goal=RED, field=FIELD).feasible
    charging = moving_shot_solution(close, np.array([-40.0, 0.0, 0.0]), goal=RED, field=FIELD)
    assert not charging.feasible and charging.failures[0].reason == "flywheel_above_max"
    assert charging.margin_ft < moving_shot_solution(close, np.zeros(3), goal=RED, field=FIELD).margin_ft


# --- the casadi release planner -------------------------------------------------------------------------


@dataclass(frozen=True)
class _Drift:
    """A segment at constant field velocity and turn rate (a Segment for Trajectory)."""

    start: np.ndarray
    vel: np.ndarray
    duration: float

    def sample_field(self, t):
        t = np.asarray(t, dtype=float)[:, None]
        n = t.shape[0]
        return self.start + self.vel * t, np.broadcast_to(self.vel, (n, 3)).copy(), np.zeros((n, 3))


def _drift_trajectory(robot, omega=1.0):
    pose, vel = _sideways_state(offset_heading=0.0, omega=omega, centre=(-20.0, 0.0))
    return Trajectory([_Drift(pose, vel, 2.0)], robot)


def _fly_plan(plan: MovingReleasePlan, traj: Trajectory, lx, ly):
    for release in plan.releases:
        sample = traj.sample(release.t_s)  # the trajectory's own state, sampled here
        start, velocity = _launch(
            sample.pose_field, sample.vel_field, release.shot.heading_rad, release.shot.ticks_per_s, lx, ly
        )
        miss, height, _ = _fly(start, velocity)
        assert miss < 1e-6 and abs(height - Y_FT) < 1e-6, release
        assert _in_opening(miss, height)


def test_a_volley_on_the_move_flies_into_the_opening():
    lx, ly = 0.0, 5.0
    robot = _robot(lx, ly)
    traj = _drift_trajectory(robot)
    plan = plan_moving_release(traj, (0.2, 1.8), balls=3, current_ticks_per_s=1500.0, goal=RED, field=FIELD)
    assert len(plan.releases) == 3 and plan.status == "Solve_Succeeded"
    np.testing.assert_allclose(np.diff(plan.t_s), robot.shooter.feed_time_per_artifact_s, atol=1e-12)
    assert 0.2 <= plan.t_s[0] and plan.t_s[-1] <= 1.8
    shooter = robot.shooter
    assert np.all(plan.ticks_per_s <= shooter.usable_max_flywheel_ticks_per_s)
    a, j, dt = shooter.flywheel_max_accel_ticks_per_s2, shooter.flywheel_max_jerk_ticks_per_s3, 0.4
    assert np.all(np.abs(np.diff(plan.ticks_per_s)) <= a * (dt - a / j) + 1e-9)  # 600 ticks/s in 0.4 s
    _fly_plan(plan, traj, lx, ly)
    # each release is its own state: the robot has moved and turned between artifacts
    assert np.ptp([r.pose_field[2] for r in plan.releases]) == pytest.approx(0.8, abs=1e-9)
    assert np.ptp(plan.heading_offset_rad) > 0.5
    assert plan.spin_up_s > 0.0


def _brute_force(traj, window, balls, current, robot, weights, max_offset):
    """The planner's objective (module doc) over a fine scan of first release times, the feasible best."""
    shooter = robot.shooter
    a, j, dt = shooter.flywheel_max_accel_ticks_per_s2, shooter.flywheel_max_jerk_ticks_per_s3, 0.4
    best = math.inf
    for t_r in np.linspace(window[0], window[1] - (balls - 1) * dt, 801):
        sample = traj.sample(t_r + dt * np.arange(balls))
        shots = [
            moving_shot_solution(p, v, robot=robot, goal=RED, field=FIELD)
            for p, v in zip(sample.pose_field, sample.vel_field, strict=True)
        ]
        ticks = np.array([s.ticks_per_s for s in shots])
        offsets = np.array([s.heading_offset_rad for s in shots])
        if not all(s.feasible for s in shots) or np.any(np.abs(offsets) > max_offset):
            continue
        if np.any(np.abs(np.diff(ticks)) > a * (dt - a / j)):
            continue
        spin = np.diff(np.concatenate([[current], ticks])) / a
        cost = weights.spin_per_s2 * np.sum(spin**2) + weights.heading_per_rad2 * np.sum(offsets**2)
        best = min(best, cost + weights.time_per_s * (t_r - window[0]))
    return best


@pytest.mark.parametrize(
    ("weights", "max_offset"),
    [(ReleaseWeights(), None), (ReleaseWeights(time_per_s=0.0), None), (ReleaseWeights(), 0.1)],
)
def test_the_planner_on_a_timed_leg_is_no_worse_than_a_fine_scan(weights, max_offset):
    robot = RobotParams()
    traj = plan_path(np.array([[-40.0, -40.0, 2.0], [-20.0, 30.0, 2.4]]), robot=robot)
    window = (0.5, traj.duration - 0.5)
    plan = plan_moving_release(
        traj,
        window,
        balls=3,
        current_ticks_per_s=1700.0,
        goal=RED,
        field=FIELD,
        weights=weights,
        max_heading_offset_rad=max_offset,
    )
    bound = math.pi if max_offset is None else max_offset
    best = _brute_force(traj, window, 3, 1700.0, robot, weights, bound)
    assert plan.objective <= best + 1e-6
    assert np.all(np.abs(plan.heading_offset_rad) <= bound + 1e-12)
    if max_offset is not None:  # binding: the earliest volley would need 0.14 rad
        assert np.max(np.abs(plan.heading_offset_rad)) == pytest.approx(max_offset, abs=1e-4)
    assert plan.source in ("nlp", "seed")
    _fly_plan(plan, traj, 0.0, 0.0)


def test_a_volley_from_a_standstill_is_the_stationary_shot():
    pose = np.array([AIM_IN[0] + 120.0, AIM_IN[1], math.pi])
    plan = plan_moving_release(Trajectory.hold(pose, 2.0), (0.0, 2.0), balls=3, goal=RED, field=FIELD)
    np.testing.assert_allclose(plan.ticks_per_s, ticks_per_s_for_distance(10.0), rtol=1e-12)
    np.testing.assert_allclose(plan.heading_offset_rad, 0.0, atol=1e-12)
    assert plan.t_s[0] == pytest.approx(0.0, abs=1e-9)  # nothing to wait for: the time term fires at once


def test_a_window_with_no_good_release_raises_the_reason():
    near = np.array([AIM_IN[0] + 24.0, AIM_IN[1], math.pi])
    with pytest.raises(InfeasibleShotError) as info:
        plan_moving_release(Trajectory.hold(near, 1.0), (0.0, 1.0), goal=RED, field=FIELD)
    assert info.value.reason == "not_below_launch_line"
    traj = _drift_trajectory(_robot(0.0, 5.0, max_flywheel_ticks_per_s=1600.0))
    with pytest.raises(InfeasibleShotError) as info:
        plan_moving_release(traj, (0.2, 1.8), balls=2, goal=RED, field=FIELD)
    assert info.value.reason == "flywheel_above_max"
    with pytest.raises(InfeasibleShotError) as info:  # the aim needs ~0.5 rad of heading offset
        plan_moving_release(
            _drift_trajectory(_robot(0.0, 5.0)),
            (0.2, 1.8),
            goal=RED,
            field=FIELD,
            max_heading_offset_rad=0.01,
        )
    assert info.value.reason == "heading_off_goal"


# --- bad input ------------------------------------------------------------------------------------------

_TRAJ = Trajectory.hold(np.array([-10.0, 10.0, 2.4]), 2.0)


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: release_state([0.0, 0.0, math.nan], np.zeros(3), 1800.0), "pose_field"),
        (lambda: release_state(np.zeros(3), np.zeros(2), 1800.0), "vel_field"),
        (lambda: release_state(np.zeros(3), np.zeros(3), -1.0), "ticks_per_s"),
        (lambda: release_state(np.zeros((2, 3)), np.zeros(3), [1.0, 2.0, 3.0]), "ticks_per_s"),
        (lambda: release_state(np.zeros(3), np.zeros(3), 1800.0, robot="basebot"), "robot"),
        (lambda: moving_shot_solution([0.0, 0.0], np.zeros(3)), "pose_field"),
        (lambda: moving_shot_solution(np.zeros(3), [0.0, "1", 0.0]), "vel_field"),
        (lambda: moving_shot_solution(np.zeros(3), [1e9, 0.0, 0.0]), "vel_field"),
        (lambda: moving_shot_solution(np.zeros(3), np.zeros(3), margin_ft=-1.0), "margin_ft"),
        (lambda: moving_shot_solution(np.zeros(3), np.zeros(3), goal="red"), "goal"),
        (lambda: moving_shot_solution([*AIM_IN, 0.0], np.zeros(3)), "on the aim point"),
        (lambda: plan_moving_release("trajectory", (0.0, 1.0)), "trajectory"),
        (lambda: plan_moving_release(_TRAJ, (1.0, 0.5)), r"t_window\[1\]"),
        (lambda: plan_moving_release(_TRAJ, (0.0, 3.0)), r"t_window\[1\]"),
        (lambda: plan_moving_release(_TRAJ, (0.0,)), "t_window"),
        (lambda: plan_moving_release(_TRAJ, 1.0), "t_window"),
        (lambda: plan_moving_release(_TRAJ, (0.0, 0.5), balls=3), "t_window"),
        (lambda: plan_moving_release(_TRAJ, (0.0, 1.0), balls=0), "balls"),
        (lambda: plan_moving_release(_TRAJ, (0.0, 1.0), balls=2.0), "balls"),
        (lambda: plan_moving_release(_TRAJ, (0.0, 1.0), current_ticks_per_s=-5.0), "current_ticks_per_s"),
        (
            lambda: plan_moving_release(_TRAJ, (0.0, 1.0), max_heading_offset_rad=4.0),
            "max_heading_offset_rad",
        ),
        (lambda: plan_moving_release(_TRAJ, (0.0, 1.0), weights={}), "weights"),
        (lambda: ReleaseWeights(spin_per_s2=-1.0), "ReleaseWeights.spin_per_s2"),
        (lambda: ShooterParams(launcher_x_in=100.0), "ShooterParams.launcher_x_in"),
        (lambda: ShooterParams(launcher_y_in=math.inf), "ShooterParams.launcher_y_in"),
    ],
)
def test_bad_input_is_refused_naming_it(call, name):
    with pytest.raises(ParameterError, match=name):
        call()


def test_the_launcher_offset_is_a_robot_file_setting(tmp_path):
    assert (ShooterParams().launcher_x_in, ShooterParams().launcher_y_in) == (0.0, 0.0)
    path = tmp_path / "robot.toml"
    path.write_text("[shooter]\nlauncher_x_in = 5.0\nlauncher_y_in = -2.5\n")
    shooter = load_robot(path).shooter
    assert (shooter.launcher_x_in, shooter.launcher_y_in) == (5.0, -2.5)
    path.write_text("[shooter]\nlauncher_y_in = 30.0\n")
    with pytest.raises(ProblemFileError, match=r"shooter\.launcher_y_in.*plausible range \[-18, 18\] in"):
        load_robot(path)


@pytest.mark.parametrize("interval_s", [0.4, 0.25, 0.1, 0.01])
def test_the_flywheel_change_between_artifacts_is_what_its_spin_up_makes(interval_s):
    from basebot_plan.motion.spinup import flywheel_spinup
    from basebot_plan.shots.moving_plan import max_speed_change_ticks_per_s

    change = max_speed_change_ticks_per_s(interval_s, ShooterParams())
    assert flywheel_spinup(1500.0, 1500.0 + change).duration_s == pytest.approx(interval_s, rel=1e-9)
