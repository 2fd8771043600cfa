"""compose: the search against every order planned whole by the real planner (the oracle), against the
hand-written routines, the file that plans back exactly, the expected score against simulate, the
bounds against the plans, bad input."""

import dataclasses
import itertools
import math
from pathlib import Path

import numpy as np
import pytest

from basebot_plan import load_field, load_routine, plan_routine
from basebot_plan.cli import main
from basebot_plan.compose import (
    ExpectedScore,
    compose,
    expected_points,
    expected_score,
    min_time_s,
)
from basebot_plan.compose.stages import GATE, PARK, PRELOAD, START, Setting, Stage, StagePlanner
from basebot_plan.errors import ParameterError
from basebot_plan.motion.paths import Constant
from basebot_plan.motion.timing import plan_path
from basebot_plan.outputs.table import export_table
from basebot_plan.params import RobotParams, load_robot
from basebot_plan.routines import GameState, GateVisit, Intake, Park, Routine, Shoot
from basebot_plan.shots.spread import ShotModel
from basebot_plan.simulate import simulate

ROUTINES = Path(__file__).resolve().parents[1] / "problems" / "routines"
HAND_WRITTEN = sorted([*ROUTINES.glob("*.toml"), *ROUTINES.glob("team/*.toml")])
ROWS = ("goal_side", "middle")
TEAM = load_robot("problems/robots/basebot.toml", "problems/robots/fast_drive.toml")  # 60 in/s, 100 in/s^2
SMALL = dict(rows=ROWS, max_gate_visits=1, toward_next=False, motif="PGP", check_runs=0)


@pytest.fixture(scope="module")
def field():
    return load_field()


@pytest.fixture(scope="module")
def small(field):
    """The small instance: the preload, two spike rows, one gate cycle, volleys from the shot planner's
    pose after each source."""
    return compose(field, None, "red", "goal_side", **SMALL)


def _every_order(best):
    """Every order of the small instance's sources (each row at most once, the gate at most once), each
    volley from the pose after its source, planned whole by plan_routine; with and without the park."""
    out = []
    sources = [*ROWS, "gate"]
    for n in range(len(sources) + 1):
        for order in itertools.permutations(sources, n):
            pose = best.poses[best.from_pose["preload"]]
            actions = [Shoot(3, pose)]
            for source in order:
                actions += [GateVisit() if source == "gate" else Intake(source)]
                actions += [Shoot(3, best.poses[best.from_pose[source]])]
            routine = Routine("order", "red", "goal_side", (*actions, Park("leave")), motif="PGP")
            plan = plan_routine(routine)
            full = expected_score(plan)
            park_index = len(actions)
            before_park = all(c.index == park_index or c.reason == "over_time_limit" for c in plan.checks)
            out.append((full.total, plan.total_time_s, order, True, plan.feasible))
            out.append((full.total - full.leave, plan.timeline[-2].end_s, order, False, before_park))
    return out


def test_compose_finds_the_best_of_every_order_planned_whole(small):
    budget = small.time_limit_s - small.slack_s
    fitting = [o for o in _every_order(small) if o[4] and o[1] <= budget + 1e-6]
    fitting.sort(key=lambda o: (-round(o[0], 9), round(o[1], 9)))
    score, duration, order, park, _ = fitting[0]
    runner_up = fitting[1]
    assert (round(score, 6), -round(duration, 6)) > (round(runner_up[0], 6), -round(runner_up[1], 6))
    winner = small.candidates[0]
    assert tuple(s.source for s in winner.steps) == ("preload", *order)
    assert winner.park == park
    assert small.expected.total == pytest.approx(score, abs=1e-9)
    assert small.plan.total_time_s == pytest.approx(duration, abs=1e-9)


@pytest.mark.parametrize("start", ["goal_side", "audience_side"])
def test_compose_scores_at_least_every_hand_written_routine_from_its_start(start, field):
    best = compose(field, None, "red", start, check_runs=0, workers=2)
    budget = best.time_limit_s - best.slack_s
    compared = 0
    for path in HAND_WRITTEN:
        routine = load_routine(path, field=field)
        if routine.start != start or routine.alliance != "red":
            continue
        plan = plan_routine(routine, field=field)
        if plan.feasible and plan.total_time_s <= budget:
            compared += 1
            assert best.expected.total >= expected_score(plan).total - 1e-9, path.name
    assert compared >= 1
    assert best.plan.total_time_s <= budget


def test_the_search_times_are_the_plans(small):
    for candidate in small.candidates:
        assert candidate.duration_s == pytest.approx(candidate.search_duration_s, abs=1e-9)
    assert small.stats.stages_planned > 0 and small.stats.stages_reused > 0


@pytest.mark.parametrize("robot", [RobotParams(), TEAM], ids=["basebot", "team"])
def test_every_stage_bound_is_below_its_planned_time(small, field, robot):
    setting = Setting(field, robot, "red", "goal_side", 3, "GPP")
    poses = range(len(small.poses))
    stages = [Stage(START, PRELOAD, small.from_pose[PRELOAD], 3)]
    stages += [Stage(a, s, small.from_pose[s], 3) for a in poses for s in (*ROWS, GATE)]
    stages += [Stage(a, PARK, START, 0) for a in poses]
    with StagePlanner(setting, small.poses) as planner:
        times = planner.times(stages)
        bounds = [planner.lower_bound_s(s) for s in stages]
    ratios = [b / t.duration_s for b, t in zip(bounds, times, strict=True) if t.duration_s > 0]
    assert all(r <= 1.0 for r in ratios), ratios
    assert max(ratios) > 0.5  # a bound that prunes: not a trivial 0


def test_the_file_plans_checks_and_exports_like_any_other(small, field, tmp_path):
    path = small.write(tmp_path / "best.toml")
    routine = load_routine(path, field=field)
    assert dataclasses.replace(routine, source=small.routine.source) == small.routine
    plan = plan_routine(routine, field=field)
    plan.assert_feasible()
    assert plan.total_time_s == small.plan.total_time_s
    assert plan.score_parts == small.plan.score_parts
    assert expected_score(plan).total == small.expected.total
    assert main(["check", str(path)]) == 0
    java = tmp_path / "BestAuto.java"
    assert main(["export", str(path), "--format", "roadrunner", "-o", str(java)]) == 0
    assert "class BestAuto" in java.read_text()
    assert export_table(plan, tmp_path / "best.csv").stat().st_size > 0
    assert small.text.startswith("# Composed by basebot-plan compose")


def test_same_inputs_give_the_same_file_whatever_the_workers(small, field):
    again = compose(field, None, "red", "goal_side", workers=2, **SMALL)
    assert again.text == small.text


def test_blue_composes_red_mirrored(small, field):
    blue = compose(field, None, "blue", "goal_side", **SMALL)
    assert blue.poses == tuple((x, -y, -h) for x, y, h in small.poses)
    assert [c.summary for c in blue.candidates] == [c.summary for c in small.candidates]
    assert blue.plan.total_time_s == pytest.approx(small.plan.total_time_s, abs=1e-9)


def test_min_time_is_the_straight_lines_closed_form():
    robot = RobotParams()
    line = plan_path(np.array([[0.0, 0.0, 0.0], [48.0, 0.0, 0.0]]), heading=Constant(), robot=robot)
    assert min_time_s(48.0, robot) == pytest.approx(line.duration, rel=1e-3)
    assert min_time_s(0.0, robot) == 0.0
    # from 20 in/s, 2 in need no more than braking allows: v0 cut to sqrt(2 b d)
    assert min_time_s(2.0, robot, start_speed_in_per_s=20.0) == pytest.approx(math.sqrt(2 * 2.0 / 30.0) * 1.0)


def test_expected_points_by_hand(field):
    points = field.points
    state = GameState(held="GPP").launch(3, 9, 0, "a")
    first = state.volleys[-1]
    state = state.released()
    state = GameState(held="PGP").launch(3, 9, 1, "b")
    second = state.volleys[-1]
    score = expected_points([(first, (0.5,) * 3), None, (second, (1.0, 1.0, 1.0))], points, "PGP", True)
    # classified: 0.5 * 3 * 3 + 1.0 * 3 * 3; the gate emptied the ramp, so only PGP is on it: 3 matches
    assert score == ExpectedScore(13.5, 0.0, 6.0, 3.0, (0.5, 1.0))
    assert score.total == 22.5


@pytest.mark.parametrize(
    "name, moving", [("audience_far_zone", (False, False)), ("example_annotated", (True, False))]
)
def test_the_shot_model_agrees_with_simulate(field, name, moving):
    plan = plan_routine(load_routine(ROUTINES / f"{name}.toml", field=field), field=field)
    assert tuple(s.on_the_move for s in plan.shots) == moving
    model = expected_score(plan).shot_probability
    report = simulate(plan, runs=20, seed=3)
    for p_model, p_sim in zip(model, report.shot_probability, strict=True):
        assert p_model == pytest.approx(p_sim, abs=0.15)
    if name == "audience_far_zone":
        assert model[0] < 0.9  # the far shot misses often: a test that can fail


def test_nothing_fits_is_an_answer_with_a_reason(field, tmp_path, capsys):
    best = compose(field, None, "red", "goal_side", slack_s=29.0, check_runs=0)
    assert not best.feasible and "no routine fits in 1.00 s" in best.reason
    with pytest.raises(ParameterError, match="no composed routine to write"):
        best.write(tmp_path / "none.toml")
    assert main(["compose", "--slack", "29", "--runs", "0"]) == 1
    assert "nothing to compose: no routine fits" in capsys.readouterr().err


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(alliance="green"), "alliance must be one of"),
        (dict(start="nowhere"), r"start must be one of \['goal_side', 'audience_side'\]"),
        (dict(slack_s=30.0), "slack_s must be less than time_limit_s"),
        (dict(rows=("goal_side", "nope")), r"rows\[1\] must be one of"),
        (dict(motif="GGG"), "motif must be one of"),
        (dict(max_gate_visits=-1), "max_gate_visits"),
        (dict(shot_model="wide"), "shot_model"),
    ],
)
def test_bad_input_is_named(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        compose(**kwargs)


def test_the_command_writes_a_file_that_plan_reproduces(tmp_path, capsys):
    path = tmp_path / "one_row.toml"
    argv = ["compose", "--rows", "goal_side", "--max-gates", "0", "--runs", "2", "-o", str(path)]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "checked by simulate (2 runs" in out and "preload, goal_side, leave" in out
    assert "Command: basebot-plan compose --alliance red --start goal_side --slack 1.5 --rows goal_side" in (
        path.read_text()
    )
    assert main(["plan", str(path)]) == 0


def test_shot_model_rejects_bad_values():
    with pytest.raises(ParameterError, match="ShotModel.start_error_in"):
        ShotModel(start_error_in=5.0)


def test_the_command_names_the_option_of_a_bad_value(capsys):
    assert main(["compose", "--candidates", "0", "--runs", "0"]) == 1
    assert "--candidates: keep must be an integer in [1, 50], got 0" in capsys.readouterr().err
