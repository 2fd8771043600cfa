"""The free-path optimizer and its seed (basebot_plan.motion.optimal, issue 18): never slower than the timed
fixed path it starts from, the seed itself where the optimizer ties, a seed given by the caller, the
seed's headings and timing as the initial guess, and boundary velocities (given, and free at the end).

Oracles: ``plan_path`` (toppra) on the same waypoints, the independent ``validate`` (with the field) on
every answer, and the end state sampled from the answer itself.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from basebot_plan.errors import ParameterError
from basebot_plan.field import load_field
from basebot_plan.motion.optimal import FREE_END, TIE_TOL, optimize_path
from basebot_plan.motion.optimal_guess import Guess
from basebot_plan.motion.optimal_nlp import OBSTACLE_MARGIN_IN, WALL_MARGIN_IN
from basebot_plan.motion.passes import checked_passes
from basebot_plan.motion.paths import Constant
from basebot_plan.motion.standard_paths import STANDARD_PATHS
from basebot_plan.motion.timing import plan_path
from basebot_plan.motion.validation import validate
from basebot_plan.params import MotionLimits, RobotParams

FIELD = load_field()
LINE = np.array([[0.0, 0.0, 0.0], [48.0, 0.0, 0.0]])
TURN = np.array([[0.0, 0.0, 0.0], [48.0, 0.0, 0.5 * math.pi]])


def _valid(result, field=None):
    report = validate(result.trajectory, field=field)  # every limit, 1 ms samples; the footprint
    assert report.ok(), str(report)


def _ends_at(result, pose, vel):
    end = result.trajectory.sample(result.duration_s)
    assert np.allclose(end.pose_field[:2], pose[:2], atol=1e-5)
    assert abs(math.remainder(end.pose_field[2] - pose[2], 2 * math.pi)) < 1e-5
    if vel is not None:
        assert np.allclose(end.vel_field, vel, atol=1e-5)
    return end


@pytest.mark.parametrize("path", STANDARD_PATHS, ids=lambda p: p.name)
def test_every_bench_route_is_never_slower_than_plan_path(path):
    waypoints = np.array(path.waypoints)
    tangents = {"start_tangent_rad": path.start_tangent_rad, "end_tangent_rad": path.end_tangent_rad}
    result = optimize_path(waypoints, heading=path.heading, field=FIELD, **tangents)
    toppra = plan_path(waypoints, heading=path.heading, **tangents)
    assert result.seed_bounds
    assert result.guess_duration_s == pytest.approx(toppra.duration, rel=1e-12)
    assert result.duration_s <= toppra.duration
    _valid(result, FIELD)
    _ends_at(result, waypoints[-1], np.zeros(3))
    for i, w in enumerate(waypoints[1:-1]):  # default pass-through: position exact, heading free
        at = result.trajectory.sample(result.waypoint_times_s[i + 1])
        assert np.allclose(at.pose_field[:2], w[:2], atol=1e-5)
    if path.name == "straight 48 in":  # toppra's bang-bang is the closed form: the only tie
        assert not result.optimized and result.trajectory is result.seed
        assert "slower than the seed's" in result.reason
    else:  # every route with a heading change saves at least 3 %
        assert result.optimized and not result.reason
        assert result.ratio <= 0.97


def test_the_seed_is_checked_only_where_its_check_decides_something():
    # an answer that passes its checks and is quicker than the seed never needs the seed's: they run
    # when seed_bounds is first read, and say what validate with the field says of the seed
    result = optimize_path(TURN, field=FIELD)
    assert result.optimized and result.duration_s < result.guess_duration_s
    assert "report" not in vars(result.seed_check)
    assert result.seed_bounds
    assert str(result.seed_check.report) == str(validate(result.seed, field=FIELD))
    # where the optimum is slower than the seed (the straight line: toppra's answer is the closed form),
    # the seed's checks decide that it stands in
    tie = optimize_path(LINE, field=FIELD)
    assert not tie.optimized and "report" in vars(tie.seed_check) and tie.seed_bounds


def test_a_gap_beyond_the_tie_tolerance_is_solved_again_from_the_seed_and_never_loses():
    # 6 intervals: the triangle profile's switch falls inside one, and the optimum is 1.1 % slower
    result = optimize_path(LINE, heading=Constant(), knots=6)
    first = float(result.refinements[0].split("optimum ")[1].split(" s")[0])
    assert first > result.guess_duration_s * (1.0 + TIE_TOL)
    assert "solved again from the seed with the total time at most the seed's" in result.refinements[0]
    assert "no slower than the seed's" in result.reason  # IPOPT finds nothing as quick on 6 intervals
    assert result.trajectory is result.seed and result.duration_s == result.guess_duration_s


def test_the_total_time_row_keeps_the_solve_from_the_seed_within_its_cap():
    seed = plan_path(TURN)
    result = optimize_path(TURN, knots=8)  # 0.913 x the seed
    planner = result.planner
    guess = Guess.cut(seed, "", TURN, checked_passes(None, TURN), result.knots, None)
    z0 = planner.initial_guess(guess.states, guess.leg_times_s, ())
    scales, margins = {}, {"obstacle": OBSTACLE_MARGIN_IN, "walls": WALL_MARGIN_IN}
    for cap, feasible in ((0.95 * seed.duration, True), (0.85 * seed.duration, False)):
        lbg, ubg = planner.bounds(scales, margins, cap)
        sol = planner.solve(z0, result.parameters, lbg, ubg)
        assert sol["stats"].success == feasible, sol["stats"].status
        if feasible:
            assert planner.unpack(sol["z"])[2].sum() <= cap * (1 + 1e-9)


def test_the_seed_s_headings_and_timing_start_the_solve():
    # plan_path's heading runs from 3.0 rad; the start pose says 3.0 - 2 pi: the guess is moved onto it
    waypoints = np.array([[0.0, 0.0, 3.0 - 2 * math.pi], [40.0, 20.0, 2.0]])
    seed = plan_path(np.array([[0.0, 0.0, 3.0], [40.0, 20.0, 2.0]]))
    guess = Guess.cut(seed, "", waypoints, (), 20, None)
    t = np.linspace(0.0, seed.duration, 21)
    sample = seed.sample(t)
    assert guess.states[0, 2] == pytest.approx(waypoints[0, 2], abs=1e-12)
    assert np.allclose(guess.states[:, 2], sample.pose_field[:, 2] - 2 * math.pi, atol=1e-12)
    assert np.allclose(guess.states[:, 3:6], sample.vel_field, atol=1e-12)
    assert guess.leg_times_s == pytest.approx([seed.duration], rel=1e-12)
    result = optimize_path(waypoints)
    assert result.optimized and result.duration_s < seed.duration
    _valid(result)


def test_a_given_seed_is_the_bound_and_the_fallback():
    # a toppra leg the routine planner might pass: a wider curve than plan_path's own
    slow = plan_path(TURN, start_tangent_rad=-0.6, end_tangent_rad=0.6)
    result = optimize_path(TURN, seed=slow)
    assert result.seed is slow and result.seed_bounds
    assert result.guess_duration_s == slow.duration
    assert result.optimized and result.duration_s < plan_path(TURN).duration < slow.duration
    _valid(result)
    tie = plan_path(LINE, heading=Constant())
    result = optimize_path(LINE, seed=tie, knots=30)  # the closed form: nothing on 30 intervals is as quick
    assert result.trajectory is tie and not result.optimized and result.status == "fallback"
    with pytest.raises(ParameterError, match="seed must start and end in the boundary states"):
        optimize_path(LINE + [[1.0, 0.0, 0.0]] * 2, seed=tie)
    running = plan_path(LINE, heading=Constant(), end_speed_in_per_s=20.0)  # a leg that runs on
    with pytest.raises(ParameterError, match="it ends at .* not at"):
        optimize_path(LINE, seed=running)  # the end at rest
    result = optimize_path(LINE, seed=running, end_vel=FREE_END)  # any end velocity: no braking at all
    assert result.seed_bounds and result.optimized and result.duration_s < running.duration
    _valid(result)
    with pytest.raises(ParameterError, match="seed must be planned for robot"):
        optimize_path(
            LINE,
            seed=tie,
            robot=replace(RobotParams(), limits=replace(MotionLimits(), max_wheel_speed_in_per_s=40.0)),
        )


def test_a_free_end_velocity_ends_at_speed_and_the_next_leg_joins_it():
    first = optimize_path(np.array([[-50.0, -20.0, 0.0], [0.0, 0.0, 0.5]]), end_vel=FREE_END, field=FIELD)
    at_rest = optimize_path(np.array([[-50.0, -20.0, 0.0], [0.0, 0.0, 0.5]]), field=FIELD)
    _valid(first, FIELD)
    end = _ends_at(first, [0.0, 0.0, 0.5], None)
    assert np.hypot(*end.vel_field[:2]) > 10.0  # it runs through the end instead of braking
    assert first.optimized and first.duration_s < at_rest.duration_s
    second = optimize_path(
        np.array([end.pose_field, [50.0, 20.0, 0.0]]), start_vel=end.vel_field, field=FIELD
    )
    assert not second.seed_bounds  # plan_path's spline cannot start with that angular velocity
    _ends_at(second, [50.0, 20.0, 0.0], np.zeros(3))
    joined = first.trajectory.then(second.trajectory)  # within JOIN_TOL, or then() raises
    report = validate(joined, field=FIELD)
    assert report.ok(), str(report)
    start = second.trajectory.sample(0.0)
    assert np.allclose(start.vel_field, end.vel_field, atol=1e-9)
    with pytest.raises(ParameterError, match="end_vel must be"):
        optimize_path(LINE, end_vel="loose")
