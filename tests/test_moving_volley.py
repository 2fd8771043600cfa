"""Volleys fired on the move in a routine (issue 18, part 2; docs/design.md §5): the routine file's
settings, the pass the planner drives, where it stops to fire instead, and the artifacts themselves.

Oracles: an ODE of the ball written here (scipy's solve_ivp, gravity only, in 3-D), launched from the
state the plan's own trajectory has at each planned release (its pose, velocity and turn rate, not the
release planner's records), with the launcher's offset and rotation written out by hand; the field
file's launch zones; the simulator's true poses.
"""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from basebot_plan.errors import InfeasibleShotError, ProblemFileError
from basebot_plan.field import load_field
from basebot_plan.footprint import over_zone
from basebot_plan.motion.constraints import default_constraints
from basebot_plan.motion.paths import Face, Spline
from basebot_plan.params import RobotParams, ShooterParams
from basebot_plan.routines.chain import Part, Stretch, chain_pieces, time_chain
from basebot_plan.routines.planner import plan_routine
from basebot_plan.routines.routine import Intake, Park, Routine, Shoot, Turn
from basebot_plan.routines.routine_file import load_routine
from basebot_plan.routines.volley import PassContext, plan_pass_releases
from basebot_plan.shots.spread import ShotModel
from basebot_plan.simulate import simulate

FIELD = load_field()
ROUTINES = Path(__file__).resolve().parents[1] / "problems" / "routines"
G = 32.2
THETA = math.radians(48.0)
K = 120.0 * 1.2 * 35.0 / (60.0 * math.pi * 0.315)  # ticks/s per ft/s (eq. 13-15, the tuned constants)
Y_FT = 3.875  # the tuned aim height above the launcher


@pytest.fixture(scope="module")
def three_rows():
    return plan_routine(load_routine(ROUTINES / "red_goal_three_rows.toml"), field=FIELD)


def _offset_robot():
    return RobotParams(shooter=ShooterParams(launcher_x_in=4.0, launcher_y_in=-2.5))


@pytest.fixture(scope="module")
def offset_plan():
    """The preload fired on the move toward the goal-side row by a robot whose launcher is off its centre."""
    routine = Routine("moving", "red", "goal_side", (Shoot(3), Intake("goal_side"), Park()), on_the_move=True)
    return plan_routine(routine, field=FIELD, robot=_offset_robot())


def _fly(plan, t, ticks, launcher=None):
    """The artifact released at ``t`` at ``ticks``, from the plan's trajectory's state there, flown to its
    closest horizontal approach to the aim point: (horizontal miss in, height above the launcher ft).
    ``launcher``: (x_in, y_in) in the robot frame; the plan's robot's by default."""
    shooter = plan.trajectory.robot.shooter
    lx, ly = (shooter.launcher_x_in, shooter.launcher_y_in) if launcher is None else launcher
    state = plan.trajectory.sample(np.array([t]))
    x, y, h = state.pose_field[0]
    vx, vy, omega = state.vel_field[0]
    c, s = math.cos(h), math.sin(h)
    rx, ry = c * lx - s * ly, s * lx + c * ly  # R(h) r
    start = np.array([(x + rx) / 12.0, (y + ry) / 12.0, 0.0])
    carried = np.array([vx - omega * ry, vy + omega * rx]) / 12.0  # v + omega x R(h) r, ft/s
    v0 = ticks / K
    velocity = [
        v0 * math.cos(THETA) * c + carried[0],
        v0 * math.cos(THETA) * s + carried[1],
        v0 * math.sin(THETA),
    ]
    aim = np.asarray(FIELD.goal(plan.routine.alliance).aim_xy_in) / 12.0

    def closest(_, z):  # (p - A) . v crosses zero from below at the closest approach
        return (z[0] - aim[0]) * z[3] + (z[1] - aim[1]) * z[4]

    closest.terminal, closest.direction = True, 1.0
    sol = solve_ivp(
        lambda _, z: [z[3], z[4], z[5], 0.0, 0.0, -G],
        (0.0, 5.0),
        [*start, *velocity],
        events=closest,
        rtol=1e-11,
        atol=1e-11,
    )
    (z,) = sol.y_events[0]
    return 12.0 * math.hypot(z[0] - aim[0], z[1] - aim[1]), z[2]


def _opening(plan):
    goal = FIELD.goal(plan.routine.alliance)
    return goal.opening_width_in / 2.0, goal.opening_height_tolerance_in / 12.0


# --- the three-row routine at full speed ---------------------------------------------------------------


def test_the_three_row_routine_fits_in_20_s_with_every_volley_on_the_move(three_rows):
    plan = three_rows
    assert plan.feasible, plan.checks
    assert plan.total_time_s <= 20.0  # 21.38 s with every volley stopped, 24.91 s before legs joined
    assert [s.on_the_move for s in plan.shots] == [True] * 4
    for shot in plan.shots:
        leg = next(leg for leg in plan.timeline if leg.index == shot.index)
        assert [p.what for p in leg.parts][-1] == "shoot" and "feed" not in [p.what for p in leg.parts]


def test_every_artifact_of_the_three_row_routine_flies_into_the_opening(three_rows):
    half_width_in, tol_ft = _opening(three_rows)
    for shot in three_rows.shots:
        assert len(shot.release_s) == shot.balls == 3
        for t, ticks in zip(shot.release_s, shot.release_ticks_per_s, strict=True):
            miss_in, height_ft = _fly(three_rows, t, ticks)
            assert miss_in <= half_width_in and abs(height_ft - Y_FT) <= tol_ft, (shot.index, t)
            # tighter than the opening: the planned flight goes through the aim point up to the heading
            # the robot does not turn for (at most 1 deg, about 1 in at these distances)
            assert miss_in < 1.5 and abs(height_ft - Y_FT) < 0.05


def test_a_launcher_off_the_centre_is_flown_from_where_it_is_with_the_rotation(offset_plan):
    plan = offset_plan
    assert plan.feasible, plan.checks
    (shot,) = plan.shots
    assert shot.on_the_move
    half_width_in, tol_ft = _opening(plan)
    for t, ticks in zip(shot.release_s, shot.release_ticks_per_s, strict=True):
        miss_in, height_ft = _fly(plan, t, ticks)
        assert miss_in <= half_width_in and abs(height_ft - Y_FT) <= tol_ft
        assert abs(height_ft - Y_FT) < 0.05
    # the same releases flown as if the launcher were at the centre miss the planned flight: the offset
    # and its rotation are what the planner aimed with
    flights = [
        _fly(plan, t, k, (0.0, 0.0)) for t, k in zip(shot.release_s, shot.release_ticks_per_s, strict=True)
    ]
    assert max(max(miss_in, 12.0 * abs(height_ft - Y_FT)) for miss_in, height_ft in flights) > 1.5


def test_releases_are_in_order_a_feed_time_apart_inside_the_pass_and_the_launch_zone(three_rows):
    plan = three_rows
    feed = plan.trajectory.robot.shooter.feed_time_per_artifact_s
    for shot in plan.shots:
        leg = next(leg for leg in plan.timeline if leg.index == shot.index)
        passing = leg.parts[-1]
        times = np.asarray(shot.release_s)
        np.testing.assert_allclose(np.diff(times), feed, atol=1e-9)
        assert (
            passing.start_s + feed / 2.0 - 1e-9 <= times[0] and times[-1] <= passing.end_s - feed / 2.0 + 1e-9
        )
        poses = plan.trajectory.sample(times).pose_field
        inside = np.zeros(len(poses), dtype=bool)
        for zone in FIELD.launch_zones:
            inside |= over_zone(poses, zone.polygon, plan.trajectory.robot, FIELD.rules.zone_rule)
        assert inside.all()
        speed = np.hypot(*plan.trajectory.sample(times).vel_field[:, :2].T)
        assert (speed > 1.0).all() and (speed <= passing.speed_cap_in_per_s * 1.005).all()


def test_the_followed_three_row_routine_stops_only_where_the_plan_says(three_rows):
    plan = three_rows
    log = plan.follow()
    assert log.settled
    t = log.time_s
    speed = np.hypot(*np.gradient(log.true_pose_field[:, :2], t, axis=0).T)
    planned = np.hypot(*plan.trajectory.sample(t).vel_field[:, :2].T)
    inside = (t > 0.3) & (t < plan.total_time_s - 0.3)
    assert speed[inside & (planned > 6.0)].min() > 3.0  # the follower adds no stop
    # the plan's own stops between start and end: only where a leg's notes say it stops before it
    stops = t[inside & (planned < 1e-6)]
    noted = [leg.start_s for leg in plan.timeline if any(n.startswith("stops before") for n in leg.notes)]
    assert len(noted) <= 1
    for t_stop in stops:
        assert min(abs(t_stop - t_leg) for t_leg in noted) < 0.05, t_stop
    # every volley on the move and every row: the robot is moving at each release and each row's ends
    for shot in plan.shots:
        assert (np.interp(shot.release_s, t, speed) > 3.0).all()
    # the follower fired every artifact in the loop nearest its planned time, the robot moving then
    assert [r.planned_s for r in log.releases] == list(plan.release_times_s)
    assert len(log.releases) == sum(shot.balls for shot in plan.shots) == 12
    for release in log.releases:
        assert abs(release.time_s - release.planned_s) <= 0.5 / 50.0 + 1e-12
        assert np.hypot(*release.true_vel_field[:2]) > 3.0
    # speed continuous across every joint, planned and followed: no jump from one part to the next
    joints = np.array([p.end_s for leg in plan.timeline for p in leg.parts][:-1])
    for dt in (1e-6, 0.02):
        before = np.hypot(*plan.trajectory.sample(joints - dt).vel_field[:, :2].T)
        after = np.hypot(*plan.trajectory.sample(joints + dt).vel_field[:, :2].T)
        assert np.abs(after - before).max() < 2.0 * dt * 50.0 * 1.01 + 1e-3  # 50 in/s^2 at most
    followed_jump = np.abs(np.interp(joints + 0.02, t, speed) - np.interp(joints - 0.02, t, speed))
    assert followed_jump.max() < 4.0  # 40 ms at up to 100 in/s^2


def test_simulate_scores_the_moving_volleys_at_the_planned_times():
    plan = plan_routine(
        Routine("moving", "red", "goal_side", (Shoot(3), Intake("goal_side"), Park()), on_the_move=True),
        field=FIELD,
    )
    report = simulate(plan, runs=4, seed=1)
    assert report.shot_probability[0] >= 0.75  # 3 of 4 runs' artifacts at least, on a drawn robot
    exact = simulate(plan, runs=2, seed=1, mismatch=0.0, noise=False, start_error_in=0.0, start_error_deg=0.0)
    assert exact.shot_probability == (1.0,)


# --- what the routine says, and where the robot stops to fire ---------------------------------------------


def test_a_shot_may_turn_moving_off_for_itself_and_a_turn_after_it_stops_it():
    stopped = Routine(
        "mixed",
        "red",
        "goal_side",
        (Shoot(3, on_the_move=False), Intake("goal_side"), Shoot(3), Turn(0.0)),
        on_the_move=True,
    )
    plan = plan_routine(stopped, field=FIELD)
    assert [s.on_the_move for s in plan.shots] == [False, False]
    assert any("fired stopped: no drive follows the volley" in n for n in plan.timeline[2].notes)
    for leg in (plan.timeline[0], plan.timeline[2]):
        assert leg.parts[-1].what == "feed"


def test_the_pass_speed_is_the_shot_s_or_the_robot_file_s(three_rows):
    routine = Routine(
        "slow",
        "red",
        "goal_side",
        (Shoot(3, speed_in_per_s=12.0), Intake("goal_side"), Park()),
        on_the_move=True,
    )
    plan = plan_routine(routine, field=FIELD)
    assert plan.timeline[0].parts[-1].speed_cap_in_per_s <= 12.0
    fastest = max(
        leg.parts[-1].speed_cap_in_per_s for leg in three_rows.timeline if leg.parts[-1].what == "shoot"
    )
    assert fastest == pytest.approx(RobotParams().shooter.moving_shot_speed_in_per_s)


def test_a_pass_that_leaves_the_launch_zones_is_refused_with_the_reason():
    robot = RobotParams()
    ctx = PassContext(FIELD, robot, "red", default_constraints(robot))
    start = np.array([-20.0, 30.0, 2.4])  # near the near zone's edge, driving out of it toward +x
    drive = Stretch(Part(0, "drive"), (np.array([-10.0, 30.0, 2.6]),), (Spline(),), (0.0,))
    fire = Stretch(
        Part(0, "shoot", 24.0), (np.array([24.0, 30.0, 2.9]),), (Face((-62.9, 59.0)),), (0.0,), 0.0
    )
    pieces = chain_pieces(time_chain(start, [drive, fire], ctx.constraints, robot))
    with pytest.raises(InfeasibleShotError) as info:
        plan_pass_releases(pieces[1], pieces[0].duration, 3, (2000.0, 2000.0), ctx, max_offset_rad=math.pi)
    assert info.value.reason in ("outside_launch_zone", "flywheel_above_max", "not_below_launch_line")


def test_the_routine_file_takes_on_the_move_and_names_a_bad_value(tmp_path):
    text = (ROUTINES / "red_goal_two_rows.toml").read_text(encoding="utf-8")
    good = tmp_path / "moving.toml"
    good.write_text(
        text.replace('start = "goal_side"', 'start = "goal_side"\non_the_move = true', 1).replace(
            'type = "shoot"', 'type = "shoot"\non_the_move = false\nspeed_in_per_s = 16.0', 1
        ),
        encoding="utf-8",
    )
    routine = load_routine(good, FIELD)
    assert routine.on_the_move is True
    assert (routine.actions[0].on_the_move, routine.actions[0].speed_in_per_s) == (False, 16.0)
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace('type = "shoot"', 'type = "shoot"\non_the_move = "yes"', 1), encoding="utf-8")
    with pytest.raises(ProblemFileError) as info:
        load_routine(bad, FIELD)
    assert info.value.key_path == "actions[0].on_the_move" and "true or false" in str(info.value)


# --- a moving volley only where it scores about as often as a stopped one ----------------------------


def test_a_volley_is_fired_on_the_move_only_within_the_routine_s_loss_of_the_stopped_odds(three_rows):
    # the shot model gives, per volley, its odds on the move and stopped (the planner's notes); with no
    # loss allowed, every pass that scores less often than the stopped volley is refused
    goal, shooter = FIELD.goal("red"), three_rows.trajectory.robot.shooter
    start = three_rows.trajectory.start_pose_field
    model = ShotModel()
    strict = plan_routine(dataclasses.replace(three_rows.routine, on_the_move_max_loss=0.0), field=FIELD)
    assert strict.feasible
    for shot in strict.shots:
        notes = strict.timeline[shot.index].notes
        if shot.on_the_move:  # the odds of the releases as planned, from the model itself
            state = strict.trajectory.sample(np.asarray(shot.release_s))
            odds = [
                model.probability(p, t, start, goal, shooter, v)
                for p, t, v in zip(state.pose_field, shot.release_ticks_per_s, state.vel_field, strict=True)
            ]
            stopped = float(next(n for n in notes if "fired on the move" in n).split(", ")[-1].split()[0])
            assert np.mean(odds) >= stopped - 0.02  # re-timed in its chain: within the model's noise
        else:
            assert any("fired stopped: on the move scores" in n for n in notes)
    refused = [s for s in strict.shots if not s.on_the_move]
    assert refused  # volleys 1 and 3 score 0.98 and 0.96 on the move against 1.00 stopped (default: taken)
    assert all(s.on_the_move for s in three_rows.shots)
    assert strict.total_time_s > three_rows.total_time_s


def test_the_routine_file_takes_the_loss_and_names_a_bad_one(tmp_path):
    text = (ROUTINES / "red_goal_two_rows.toml").read_text(encoding="utf-8")
    good = tmp_path / "loss.toml"
    good.write_text(text.replace('start = "goal_side"', 'start = "goal_side"\non_the_move_max_loss = 0.1', 1))
    assert load_routine(good, FIELD).on_the_move_max_loss == 0.1
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace('start = "goal_side"', 'start = "goal_side"\non_the_move_max_loss = 1.5', 1))
    with pytest.raises(ProblemFileError, match="on_the_move_max_loss"):
        load_routine(bad, FIELD)
