"""plan_routine on the shipped routines: every leg within the limits and clear of the field, every
shot feasible, the timeline consistent, the flywheel overlapping the legs, mirrors and capacity."""

from pathlib import Path

import numpy as np
import pytest

from basebot_plan import RoutineInfeasibleError, load_field, plan_path
from basebot_plan.errors import GameRuleError
from basebot_plan.motion.field_check import field_collisions
from basebot_plan.motion.spinup import flywheel_spinup
from basebot_plan.motion.validation import validate
from basebot_plan.routines.planner import plan_routine
from basebot_plan.routines.routine import DriveTo, Intake, Park, Routine, Shoot, Wait
from basebot_plan.routines.routine_file import load_routine
from basebot_plan.shots.feasibility import shot_feasibility

ROUTINES = Path(__file__).resolve().parents[1] / "problems" / "routines"
FEASIBLE = ["preload_and_leave", "red_goal_two_rows", "audience_far_zone", "example_annotated"]
FIELD = load_field()


@pytest.fixture(scope="module", params=[(name, a) for name in FEASIBLE for a in ("red", "blue")], ids=str)
def planned(request):
    name, alliance = request.param
    return plan_routine(load_routine(ROUTINES / f"{name}.toml"), field=FIELD, alliance=alliance)


def test_every_shipped_routine_is_feasible_within_the_limits_and_clear_of_the_field(planned):
    assert planned.feasible, planned.checks
    planned.assert_feasible()
    report = validate(planned.trajectory, field=FIELD)  # independent of the planner's own checks
    assert report.ok(), str(report)
    assert field_collisions(planned.trajectory, FIELD) == ()
    goal = FIELD.goal(planned.routine.alliance)
    for shot in planned.shots:
        assert shot_feasibility(shot.pose_field, goal=goal, field=FIELD).feasible
    assert planned.slack_s == pytest.approx(planned.routine.time_limit_s - planned.total_time_s)


def test_the_timeline_adds_up(planned):
    entries = planned.timeline
    assert [e.index for e in entries] == list(range(len(planned.routine.actions)))
    assert entries[0].start_s == 0.0
    for a, b in zip(entries, entries[1:], strict=False):
        assert b.start_s == pytest.approx(a.end_s, abs=1e-12)
    for e in entries:
        assert sum(p.duration_s for p in e.parts) == pytest.approx(e.end_s - e.start_s, abs=1e-9)
    assert planned.total_time_s == pytest.approx(planned.trajectory.duration, abs=1e-9)
    assert planned.total_time_s == pytest.approx(entries[-1].end_s)


def test_the_flywheel_spins_up_during_the_leg_and_the_robot_waits_only_for_the_rest(planned):
    ticks, after_moving = 0.0, False
    for shot in planned.shots:
        entry = planned.timeline[shot.index]
        spin = flywheel_spinup(ticks, shot.ticks_per_s).duration_s
        if shot.on_the_move:
            # no wait: the first artifact leaves once the spin-up that began with the action is done,
            # and the others one feed time (the robot file's 0.4 s) apart, inside the pass
            assert [p.what for p in entry.parts] == ["drive", "shoot"]
            assert shot.release_s[0] - entry.start_s >= spin - 1e-9
            assert np.diff(shot.release_s) == pytest.approx([0.4] * (shot.balls - 1), abs=1e-6)
            assert entry.parts[1].start_s <= shot.release_s[0] and shot.release_s[-1] <= entry.end_s
        else:
            moving = sum(p.duration_s for p in entry.parts if p.what in ("drive", "turn"))
            waiting = sum(p.duration_s for p in entry.parts if p.what == "flywheel")
            # after a volley on the move the wait was planned from that pass's provisional release
            # speeds, which its re-timing in the joined chain moves by a few ticks/s (about 1 ms here)
            assert waiting == pytest.approx(max(0.0, spin - moving), abs=5e-3 if after_moving else 1e-9)
            feeding = sum(p.duration_s for p in entry.parts if p.what == "feed")
            assert feeding == pytest.approx(0.4 * shot.balls)  # the robot file's feed_time_per_artifact_s
        ticks = shot.release_ticks_per_s[-1] if shot.on_the_move else shot.ticks_per_s  # where it was left
        after_moving = shot.on_the_move


def test_the_default_routine_scores_and_ends_off_the_launch_line():
    plan = plan_routine(load_routine(), field=FIELD)
    assert plan.feasible and len(plan.shots) == 3 and sum(s.balls for s in plan.shots) == 9
    # 9 artifacts x 3 points (CLASSIFIED) + LEAVE 3, the field file's points
    assert plan.estimated_score == 9 * 3 + 3
    end = plan.trajectory.end_pose_field
    u, w = np.meshgrid(np.linspace(-9.0, 9.0, 37), np.linspace(-9.0, 9.0, 37))  # the 18 in square, sampled
    c, s = np.cos(end[2]), np.sin(end[2])
    samples = end[:2] + np.stack([u.ravel(), w.ravel()], axis=1) @ np.array([[c, -s], [s, c]]).T
    for zone in FIELD.launch_zones:
        assert not zone.polygon.contains(samples).any()
    data = plan.to_dict()
    assert data["feasible"] and len(data["timeline"]) == len(plan.routine.actions)


def test_the_blue_plan_is_the_red_plan_mirrored():
    routine = load_routine()
    red, blue = plan_routine(routine, field=FIELD), plan_routine(routine, field=FIELD, alliance="blue")
    assert blue.routine.alliance == "blue"
    assert blue.total_time_s == pytest.approx(red.total_time_s, rel=1e-3)
    for r, b in zip(red.shots, blue.shots, strict=True):
        np.testing.assert_allclose(b.pose_field[:2], r.pose_field[:2] * [1.0, -1.0], atol=0.05)


def test_the_over_long_routine_is_infeasible_with_the_amount_it_is_over():
    too_long = ROUTINES.parent / "examples" / "infeasible" / "too_long.toml"
    plan = plan_routine(load_routine(too_long), field=FIELD)
    assert not plan.feasible
    (over,) = [c for c in plan.checks if c.reason == "over_time_limit"]
    assert over.index == -1 and plan.slack_s < 0.0
    assert f"{-plan.slack_s:.2f} s over" in over.message
    with pytest.raises(RoutineInfeasibleError, match="over its 30 s limit"):
        plan.assert_feasible()


def test_shooting_more_than_the_robot_holds_is_a_game_rule_error_naming_the_action():
    routine = Routine("twice", "red", "goal_side", (Shoot(3), Shoot(3), Park()))
    with pytest.raises(GameRuleError, match=r"action 1 \(shoot 3\): shoots 3 but the robot holds 0") as info:
        plan_routine(routine, field=FIELD)
    assert (info.value.index, info.value.reason) == (1, "not_enough_artifacts")


def test_intake_fills_the_robot_up_to_its_capacity():
    routine = Routine("one row", "red", "goal_side", (Shoot(3), Intake("goal_side"), Shoot(3)), preloaded=3)
    plan = plan_routine(routine, field=FIELD)
    assert plan.feasible and [s.balls for s in plan.shots] == [3, 3]
    # the intake pass runs along the row's x, toward the red wall, ending past the last artifact
    row = FIELD.spike_row("goal_side", "red")
    entry = plan.timeline[1]
    end = plan.trajectory.sample(entry.end_s).pose_field
    assert end[0] == pytest.approx(row.x_in) and end[2] == pytest.approx(np.pi / 2)
    assert end[1] + 9.0 >= row.ball_positions[:, 1].max() + 2.5  # the front passed the last ball


def test_a_wait_holds_the_robot_still():
    routine = Routine("wait", "red", "goal_side", (Wait(1.5), Park()))
    plan = plan_routine(routine, field=FIELD)
    assert plan.timeline[0].end_s == pytest.approx(1.5)
    state = plan.trajectory.sample(np.linspace(0.0, 1.5, 7))
    np.testing.assert_allclose(state.vel_field, 0.0, atol=1e-12)


def test_the_simulated_follow_of_the_default_routine_tracks_it():
    plan = plan_routine(load_routine(), field=FIELD)
    log = plan.follow()
    # 1.07 in at the worst: the drives into the rows bend onto the row's line at speed, at up to about
    # 220 in/s^2 sideways, where the stop-at-every-leg plan (straight legs) stayed under 1.0 in
    assert log.settled and log.metrics.max_position_error_in < 1.25


def test_a_leg_through_a_goal_base_gets_a_via_point_that_clears_it():
    # the straight line from (-36, 62) to (-62, 38) clips the red goal's base; one via point beside it
    # clears it, and the timeline says so
    start, end = (-36.0, 62.0, 0.0), (-62.0, 38.0, 0.0)
    assert any(h.obstacle == "red_goal" for h in field_collisions(plan_path(np.array([start, end])), FIELD))
    plan = plan_routine(Routine("around", "red", start, (DriveTo((end,)),)), field=FIELD)
    assert plan.feasible, plan.checks
    assert field_collisions(plan.trajectory, FIELD) == ()
    assert validate(plan.trajectory).ok()
    (note,) = plan.timeline[0].notes
    assert "via point" in note
    np.testing.assert_allclose(plan.trajectory.end_pose_field, end, atol=1e-9)


def test_a_leg_into_a_goal_base_is_a_check_naming_the_action_and_obstacle():
    routine = Routine("into the goal", "red", "goal_side", (DriveTo(((-66.0, 62.0, 2.2),)), Park()))
    plan = plan_routine(routine, field=FIELD)
    hits = [c for c in plan.checks if c.reason == "field_collision"]
    assert 0 in {c.index for c in hits}  # the drive (the park from inside the base fails too)
    assert any("red_goal" in c.message and " in at t = " in c.message for c in hits)
    assert not plan.feasible
