"""The benchmark harness: timings are taken, ratios computed, every case runs once."""

import time

import pytest

from basebot_plan import bench
from basebot_plan.cli import main
from basebot_plan.errors import ParameterError


def _sleepy(run_s, base_s):
    def setup():
        return (lambda: time.sleep(run_s)), (lambda: time.sleep(base_s))

    return setup


def test_run_case_measures_and_compares():
    case = bench.BenchCase(
        "sleep", _sleepy(0.004, 0.002), target_s=1.0, baseline_name="a shorter sleep", target_from="issue 99"
    )
    row = bench.run_case(case, repeats=5)
    assert row.repeats == 5
    assert row.min_s <= row.median_s <= row.max_s
    assert row.median_s >= 0.004
    assert row.ratio == pytest.approx(row.median_s / row.baseline_median_s)
    assert row.ratio > 1.0
    assert row.meets_target is True
    table = bench.format_table([row])
    assert "sleep" in table and "a shorter sleep" in table and "yes" in table
    assert "target from" in table.splitlines()[0] and "issue 99" in table.splitlines()[2]
    assert "issue N: the issue that asked for the feature" in table


def test_missed_target_is_flagged():
    row = bench.run_case(
        bench.BenchCase("slow", _sleepy(0.003, 0.0), target_s=0.001, target_from="issue 99"), repeats=3
    )
    assert row.meets_target is False
    assert "NO" in bench.format_table([row])


def test_case_names_are_unique():
    names = [c.name for c in bench.CASES]
    assert len(names) == len(set(names))


def test_every_target_says_where_it_comes_from():
    for case in bench.CASES:
        assert (case.target_s is None) == (not case.target_from), case.name
    with pytest.raises(ParameterError, match="a target needs target_from"):
        bench.BenchCase("no source", _sleepy(0.0, 0.0), target_s=1.0)


def test_one_case_runs_from_the_command(capsys):
    # Every case runs once (--repeats 1) in tests/test_readme.py, which runs the README's `bench`.
    assert main(["bench", "--repeats", "1", "--case", "closed form"]) == 0
    assert "feasible distance interval" in capsys.readouterr().out
