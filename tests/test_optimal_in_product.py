"""Free paths in the product: routine files' ``optimize`` keys, ``plan_routine(optimize=True)`` and the
``--optimize`` flags of ``path`` and ``plan``, each showing both durations."""

import json
import tomllib
from pathlib import Path

import pytest

import basebot_plan as bp
from basebot_plan.cli import main
from basebot_plan.errors import ProblemFileError
from basebot_plan.routines.routine_file import routine_from_mapping

ROUTINE = """
name = "optimized"
alliance = "red"
start = "goal_side"
optimize = true

[[actions]]
type = "shoot"

[[actions]]
type = "drive"
waypoints = [[-24.0, 40.0, 90.0]]
optimize = false

[[actions]]
type = "park"
"""


def test_the_routine_file_keys():
    routine = routine_from_mapping(tomllib.loads(ROUTINE), "test.toml")
    assert routine.optimize is True and routine.actions[1].optimize is False
    assert (
        routine_from_mapping(tomllib.loads(ROUTINE.replace("optimize = true\n", "")), "t").optimize is False
    )
    with pytest.raises(ProblemFileError, match="must be true or false") as info:
        routine_from_mapping(tomllib.loads(ROUTINE.replace("optimize = true", 'optimize = "yes"')), "t")
    assert info.value.key_path == "optimize"
    with pytest.raises(ProblemFileError, match="must be true or false") as info:
        routine_from_mapping(tomllib.loads(ROUTINE.replace("optimize = false", "optimize = 1")), "t")
    assert info.value.key_path == "actions[1].optimize"


def test_an_optimized_routine_is_never_slower_and_says_what_it_did():
    routine = routine_from_mapping(tomllib.loads(ROUTINE), "test.toml")
    optimized = bp.plan_routine(routine)
    plain = bp.plan_routine(routine, optimize=False)
    assert optimized.feasible and plain.feasible
    assert optimized.total_time_s <= plain.total_time_s + 1e-9
    notes = [n for e in optimized.timeline for n in e.notes]
    assert any("instead of toppra's" in n or "not faster than toppra's" in n for n in notes)
    # the drive that says optimize = false is timed by toppra: no free-path note on it
    assert not any("free path" in n for n in optimized.timeline[1].notes)
    # every optimized leg passes the independent checks (the planner validates each leg with the field)
    assert not optimized.checks


def test_path_optimize_shows_both_durations(capsys):
    argv = ["path", "-w=-12,-63,90", "-w=-12,12,135", "--optimize"]
    assert main([*argv, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["optimized"] is True and out["ok"]
    assert out["duration_s"] < 0.95 * out["toppra_duration_s"]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "(toppra)" in text and "free path (casadi):" in text and "saved" in text


def test_plan_optimize_notes_each_leg(capsys):
    assert main(["plan", "--optimize"]) == 0
    text = capsys.readouterr().out
    assert "free path" in text and "instead of toppra's" in text


def test_every_leg_of_the_default_shoot_intake_shoot_routine_is_never_slower():
    import re

    optimized = bp.plan_routine(bp.load_routine(), optimize=True)
    plain = bp.plan_routine(bp.load_routine())
    assert optimized.feasible and not optimized.checks
    pairs = [
        (float(a), float(b))
        for e in optimized.timeline
        for n in e.notes
        for a, b in re.findall(r"free path ([\d.]+) s instead of toppra's ([\d.]+) s", n)
    ]
    assert pairs and all(a <= b for a, b in pairs)
    # Every other moving leg says why it is toppra's: the free path was not faster, or it runs on at speed.
    timed = [n for e in optimized.timeline for n in e.notes if "toppra" in n]
    assert len(timed) >= 4
    # The planner asks for free paths from rest to rest; where toppra's legs join at speed they win, and
    # the planner keeps them, so the optimized plan is never slower.
    assert optimized.total_time_s <= plain.total_time_s + 1e-6


ROUTINES = sorted((Path(__file__).parents[1] / "problems" / "routines").rglob("*.toml"))


@pytest.mark.parametrize("path", ROUTINES, ids=lambda p: p.name)
def test_optimizing_a_shipped_routine_never_makes_it_slower(path):
    # each free path is never slower than toppra's leg (its seed), and stopping for one is weighed
    # against toppra's timing of it, so no join is lost: the whole routine is no slower either
    routine = bp.load_routine(path)
    timed = bp.plan_routine(routine, optimize=False)
    optimized = bp.plan_routine(routine, optimize=True)
    assert optimized.total_time_s <= timed.total_time_s + 1e-9
    assert optimized.feasible or not timed.feasible
