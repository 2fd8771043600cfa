"""Legs join at speed (issue 18, part 1; docs/design.md §10): the robot runs into and out of each spike row
without stopping, the velocity is continuous at every join, each joined piece keeps the limits and the
field, the pass still faces the row at a constant heading, and only shots, turns, waits and the gate's
lever push stop the robot. The oracles are the field file's facts, kinematics and the simulator's own
true poses, not the planner's records of itself."""

import math
from pathlib import Path

import numpy as np
import pytest

from basebot_plan.cli import main
from basebot_plan.field import load_field
from basebot_plan.motion.constraints import default_constraints
from basebot_plan.motion.field_check import field_collisions
from basebot_plan.motion.paths import Constant, make_path
from basebot_plan.motion.timing import PathSegment, time_path
from basebot_plan.motion.trajectory import JOIN_TOL
from basebot_plan.motion.validation import validate
from basebot_plan.params import RobotParams
from basebot_plan.routines.chain import cut_segment
from basebot_plan.routines.planner import plan_routine
from basebot_plan.routines.records import LegKind
from basebot_plan.routines.routine import DriveTo, GateVisit, Intake, Park, Routine, Shoot, Turn, Wait
from basebot_plan.routines.routine_file import load_routine

FIELD = load_field()
ROUTINES = Path(__file__).resolve().parents[1] / "problems" / "routines"
THREE_ROWS = ROUTINES / "red_goal_three_rows.toml"
HALF_LENGTH_IN = 9.0  # the robot file's 18 in footprint
MIN_SPEED_AT_A_JOIN = 5.0  # in/s: a stop reads ~0 here, a join at the 20 in/s cap well above


@pytest.fixture(scope="module", params=["red", "blue"])
def three_rows(request):
    return plan_routine(load_routine(THREE_ROWS), field=FIELD, alliance=request.param)


def _speed(plan, t: float) -> float:
    return float(np.hypot(*plan.trajectory.sample(t).vel_field[:2]))


def _intake_ends(plan) -> list[float]:
    """The times each intake pass starts (the row's entry) and ends (its exit)."""
    return [t for leg in plan.timeline for p in leg.parts if p.what == "intake" for t in (p.start_s, p.end_s)]


# --- the follow on the simulator ---------------------------------------------------------------------


def test_the_followed_robot_runs_through_every_row_without_stopping(three_rows):
    plan = three_rows
    log = plan.follow()
    assert log.settled and log.true_pose_field is not None
    # the followed speed from the simulator's true poses, by finite differences
    t = log.time_s
    speed = np.hypot(*np.gradient(log.true_pose_field[:, :2], t, axis=0).T)
    ends = _intake_ends(plan)
    assert len(ends) == 6
    for t_join in ends:
        planned = _speed(plan, t_join)
        assert planned > 0.5 * 20.0, f"planned {planned:.2f} in/s at t = {t_join:.2f} s: a planned stop"
        near = np.abs(t - t_join) <= 0.15
        assert speed[near].min() > MIN_SPEED_AT_A_JOIN, (t_join, speed[near].min())
    # the same detector sees the stops that are planned: standing still while each volley is fed
    for leg in plan.timeline:
        for part in leg.parts:
            if part.what == "feed":
                mid = np.abs(t - (part.start_s + part.end_s) / 2.0) <= 0.1
                assert speed[mid].max() < 1.0


# --- continuity, limits, field ------------------------------------------------------------------------


def test_the_planned_velocity_is_continuous_across_every_joint(three_rows):
    traj = three_rows.trajectory
    eps = 1e-7
    boundaries = traj.segment_start_times[1:-1]
    moving = 0
    for t_b in boundaries:
        before, after = traj.sample(np.array([t_b - eps, t_b + eps])).vel_field
        # at most |a| * 2 eps apart (|a| < 300 in/s^2 and |alpha| < 4 rad/s^2), where a jump would show
        np.testing.assert_allclose(after, before, atol=1e-3, rtol=0)
        moving += np.hypot(*before[:2]) > MIN_SPEED_AT_A_JOIN
    assert moving >= 2 * 3  # into and out of each of the three rows, at speed
    # and exactly, from each segment's own clock: the end of one is the start of the next
    segments = traj.segments
    for a, b in zip(segments, segments[1:], strict=False):
        end = a.sample_field(np.array([a.duration]))
        start = b.sample_field(np.array([0.0]))
        assert np.hypot(*(end[0][0, :2] - start[0][0, :2])) <= JOIN_TOL
        assert np.max(np.abs(end[1][0] - start[1][0])) <= JOIN_TOL


def test_every_joined_piece_keeps_the_limits_and_clears_the_field(three_rows):
    assert three_rows.feasible, three_rows.checks
    for leg in three_rows.timeline:
        for part in leg.parts:
            assert validate(part.trajectory, field=FIELD).ok(), (leg.index, part.what)
            assert field_collisions(part.trajectory, FIELD) == ()


def test_the_pass_faces_the_row_at_constant_heading_and_keeps_its_cap(three_rows):
    plan = three_rows
    alliance = plan.routine.alliance
    for leg in plan.timeline:
        if leg.kind is not LegKind.INTAKE:
            continue
        row = FIELD.spike_row(leg.label.removeprefix("intake "), alliance)
        balls_y = np.asarray(row.ball_positions_in)[:, 1]
        toward_wall = math.copysign(1.0, balls_y.mean())
        drive, intake = leg.parts
        t = np.linspace(intake.start_s, intake.end_s, 400)
        state = plan.trajectory.sample(t)
        facing = np.abs(
            np.remainder(state.pose_field[:, 2] - toward_wall * math.pi / 2 + math.pi, math.tau) - math.pi
        )
        assert facing.max() < 1e-6  # facing the wall, the intake in front, the whole pass
        assert np.abs(state.pose_field[:, 0] - row.x_in).max() < 1e-3  # along the row's line
        assert np.abs(state.vel_field[:, 2]).max() < 1e-6  # no turning in the row
        speed = np.hypot(*state.vel_field[:, :2].T)
        assert speed.max() <= intake.speed_cap_in_per_s * 1.005
        # in at speed from the drive before: at the pass's cap, or (after a volley fired on the move a
        # short turn away) as fast as that turn allows
        assert speed[0] >= 0.75 * intake.speed_cap_in_per_s
        # the pass starts before the nearest artifact and ends with the front past the farthest
        y0, y1 = state.pose_field[[0, -1], 1] * toward_wall
        assert y0 + HALF_LENGTH_IN < np.abs(balls_y).min() - 2.5
        assert y1 + HALF_LENGTH_IN >= np.abs(balls_y).max() + 2.5
        # the drive arrives along the row: its velocity at the entry points at the wall
        v_in = plan.trajectory.sample(drive.end_s - 1e-6).vel_field
        assert math.atan2(v_in[1], v_in[0]) == pytest.approx(toward_wall * math.pi / 2, abs=1e-3)


# --- where the robot still stops ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("between", "what"),
    [(Wait(0.5), "wait"), (Turn(math.radians(120.0)), "turn")],
    ids=["wait", "turn"],
)
def test_a_wait_or_a_turn_after_a_row_stops_the_robot_at_its_exit(between, what):
    plan = plan_routine(
        Routine("stop", "red", "goal_side", (Shoot(3), Intake("goal_side"), between, Shoot(3), Park())),
        field=FIELD,
    )
    assert plan.feasible, plan.checks
    intake = plan.timeline[1].parts[-1]
    assert _speed(plan, intake.start_s) > 15.0  # into the row at speed
    assert _speed(plan, intake.end_s) < 1e-9  # and out of it to rest: the wait or turn needs a stop
    assert plan.timeline[2].parts[0].what == what


def test_every_shot_and_the_gate_push_stop_the_robot():
    on_the_way = DriveTo(((-20.0, 40.0, math.radians(90.0)),))
    plan = plan_routine(
        Routine("gate", "red", "goal_side", (Shoot(3), on_the_way, GateVisit(), Shoot(3), Park())),
        field=FIELD,
    )
    assert plan.feasible, plan.checks
    for leg in plan.timeline:
        for part in leg.parts:
            if part.what in ("feed", "push", "flywheel"):
                assert _speed(plan, part.start_s) < 1e-9 and _speed(plan, part.end_s) < 1e-9
    # the drive to the gate runs on from the drive before, its last inches slow, and ends at the lever
    drive = plan.timeline[2].parts[0]
    assert _speed(plan, drive.start_s) > 10.0 and _speed(plan, drive.end_s) < 1e-9


# --- the cut that makes one piece per part --------------------------------------------------------------


def test_a_cut_piece_keeps_the_time_and_the_speed_of_the_whole():
    path = make_path(np.array([[-40.0, 0.0, 0.0], [40.0, 0.0, 0.0]]), heading=Constant())
    (whole,) = time_path(path, default_constraints(RobotParams()))
    for s_cut in (3.3, 40.0, 70.123):
        first, second = cut_segment(whole, 0.0, s_cut), cut_segment(whole, s_cut, path.length_in)
        assert isinstance(first, PathSegment) and isinstance(second, PathSegment)
        assert first.duration + second.duration == pytest.approx(whole.duration, rel=1e-12)
        v1 = first.sample_field(np.array([first.duration]))[1][0]
        v2 = second.sample_field(np.array([0.0]))[1][0]
        np.testing.assert_allclose(v1, v2, rtol=1e-12, atol=1e-12)
        # constant acceleration between grid points: v^2 = v_k^2 + 2 a (s - s_k), by hand
        k = np.searchsorted(whole.s_grid_in, s_cut) - 1
        s_k, v_k = whole.s_grid_in[k], whole.sd_grid[k]
        a_k = whole.sdd_grid[k]
        assert np.hypot(*v1[:2]) == pytest.approx(math.sqrt(v_k**2 + 2.0 * a_k * (s_cut - s_k)), rel=1e-6)
    assert cut_segment(whole, 200.0, 300.0) is None


# --- the routines' times, and every shipped routine still in time -------------------------------------


def test_the_default_and_three_row_routines_are_quicker_than_stopping_at_every_leg():
    # stopping at every leg they took 15.67 s and 23.25 s (issue 18); running on into and out of the rows
    default = plan_routine(load_routine(), field=FIELD)
    rows = plan_routine(load_routine(THREE_ROWS), field=FIELD)
    assert default.feasible and rows.feasible
    assert default.total_time_s < 15.67 - 1.0
    assert rows.total_time_s < 23.25 - 1.5
    # with its volleys fired on the move, every one of its 15 motions runs on into the next but the
    # park, where running on is not quicker: 13 joints at speed
    parts = [p for leg in rows.timeline for p in leg.parts]
    assert len(parts) == 15
    notes = [n for leg in rows.timeline for n in leg.notes]
    assert sum("runs on from the" in n for n in notes) == 13
    assert sum("stops before the drive" in n for n in notes) == 1


def test_every_shipped_routine_that_was_feasible_still_checks(capsys):
    feasible = [
        "audience_far_zone",
        "example_annotated",
        "preload_and_leave",
        "red_goal_three_rows",
        "red_goal_two_rows",
    ]
    assert main(["check", *(str(ROUTINES / f"{name}.toml") for name in feasible)]) == 0
    out = capsys.readouterr().out
    assert out.count("ok") >= len(feasible), out
