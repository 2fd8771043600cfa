"""Monte Carlo simulation (basebot_plan/simulate.py): reproducibility, a perfect robot, the ball flight."""

import math
from functools import cache

import numpy as np
import pytest

from basebot_plan.errors import ParameterError
from basebot_plan.params import IN_PER_FT, ShooterParams
from basebot_plan.robot.ballistics import launch_speed_ft_s, ticks_per_ft_s
from basebot_plan.routines.planner import plan_routine
from basebot_plan.routines.routine_file import load_routine
from basebot_plan.shots.flight import ball_pass, scored
from basebot_plan.simulate import simulate

RUNS = 4


@cache
def default_plan():
    return plan_routine(load_routine())


@cache
def report(seed=0, workers=1):
    return simulate(default_plan(), runs=RUNS, seed=seed, workers=workers)


def test_same_seed_gives_the_same_report():
    assert simulate(default_plan(), runs=RUNS, seed=0) == report(0)


def test_different_seeds_differ():
    a, b = report(0), report(1)
    assert a.max_tracking_error_in != b.max_tracking_error_in
    assert [r.kv_scale for r in a.results] != [r.kv_scale for r in b.results]


def test_workers_do_not_change_the_numbers():
    assert report(0, workers=2) == report(0)


def test_a_perfect_robot_scores_every_shot():
    perfect = simulate(
        default_plan(),
        runs=2,
        mismatch=0.0,
        noise=False,
        start_error_in=0.0,
        start_error_deg=0.0,
        battery_volts_range=(12.0, 12.0),
    )
    assert perfect.shot_probability == (1.0,) * len(default_plan().shots)
    points = default_plan().field.points
    balls = sum(s.balls for s in default_plan().shots)
    assert perfect.expected_score == balls * points.classified + points.leave * perfect.leave_probability


def test_report_fields_are_consistent():
    r = report(0)
    assert r.runs == RUNS == len(r.results)
    for spread in (r.max_tracking_error_in, r.end_position_error_in, r.total_time_s):
        assert 0.0 <= spread.p50 <= spread.p95 <= spread.max
    assert all(0.0 <= p <= 1.0 for p in r.shot_probability)
    for result in r.results:
        assert 0.9 <= result.kv_scale <= 1.1 and 0.9 <= result.ka_scale <= 1.1
        assert 11.5 <= result.battery_volts <= 12.5
        assert math.hypot(*result.start_error_field[:2]) <= 1.0
        assert abs(result.start_error_field[2]) <= math.radians(2.0)


def test_release_times_are_inside_each_shots_feed_part():
    plan = default_plan()
    feed = plan.trajectory.robot.shooter.feed_time_per_artifact_s
    entries = {e.index: e for e in plan.timeline}
    for shot in plan.shots:
        times = shot.release_s
        entry = entries[shot.index]
        assert len(times) == shot.balls
        assert times[-1] == pytest.approx(entry.end_s - feed / 2.0)  # feed is the entry's last part
        assert np.allclose(np.diff(times), feed)


def test_planned_shot_passes_the_aim_point_at_the_target_height():
    plan = default_plan()
    shooter = plan.trajectory.robot.shooter
    aim_ft = np.asarray(plan.field.goal(plan.routine.alliance).aim_xy_in) / IN_PER_FT
    for shot in plan.shots:
        v0 = shot.ticks_per_s / ticks_per_ft_s(shooter)
        passed = ball_pass(shot.pose_field[:2] / IN_PER_FT, shot.pose_field[2], v0, aim_ft, shooter=shooter)
        assert passed.height_ft == pytest.approx(shooter.target_height_ft, abs=1e-6)
        assert passed.along_ft == pytest.approx(shot.distance_ft, abs=1e-3)


def test_flight_at_rest_is_eq_5_by_hand():
    shooter = ShooterParams()
    theta, g = shooter.launch_angle_rad, shooter.gravity_ft_per_s2
    d, v0, heading = 7.0, 21.0, 0.3
    aim = np.array([1.0, 2.0]) + d * np.array([math.cos(heading), math.sin(heading)])
    passed = ball_pass(np.array([1.0, 2.0]), heading, v0, aim, shooter=shooter)
    eq5 = d * math.tan(theta) - g * d * d / (2.0 * v0 * v0 * math.cos(theta) ** 2)
    assert passed.height_ft == pytest.approx(eq5, abs=1e-12)
    assert passed.along_ft == pytest.approx(d, abs=1e-12)
    assert passed.lateral_ft == pytest.approx(0.0, abs=1e-12)


def test_eq_9_speed_scores_and_a_slow_ball_falls_short():
    shooter = ShooterParams()
    d = 6.0
    v0 = launch_speed_ft_s(d, shooter=shooter)
    passed = ball_pass(np.zeros(2), 0.0, v0, np.array([d, 0.0]), shooter=shooter)
    assert passed.height_ft == pytest.approx(shooter.target_height_ft, abs=1e-9)
    goal = default_plan().field.goal("red")
    assert scored(passed, goal, shooter)
    slow = ball_pass(np.zeros(2), 0.0, 0.8 * v0, np.array([d, 0.0]), shooter=shooter)
    assert not scored(slow, goal, shooter)


def test_robot_velocity_along_the_shot_adds_to_the_horizontal_speed():
    shooter = ShooterParams()
    theta, g = shooter.launch_angle_rad, shooter.gravity_ft_per_s2
    d, v0, vr = 6.0, 20.0, 1.5
    moving = ball_pass(
        np.zeros(2), 0.0, v0, np.array([d, 0.0]), vel_field_ft_s=np.array([vr, 0.0]), shooter=shooter
    )
    t = d / (v0 * math.cos(theta) + vr)
    assert moving.height_ft == pytest.approx(v0 * math.sin(theta) * t - g * t * t / 2.0, abs=1e-12)
    sideways = ball_pass(
        np.zeros(2), 0.0, v0, np.array([d, 0.0]), vel_field_ft_s=np.array([0.0, vr]), shooter=shooter
    )
    assert sideways.lateral_ft < 0.0  # drifts left, so the aim point is to its right


def test_heading_error_misses_sideways():
    shooter = ShooterParams()
    d = 6.0
    v0 = launch_speed_ft_s(d, shooter=shooter)
    goal = default_plan().field.goal("red")
    half_width_ft = goal.opening_width_in / 2.0 / IN_PER_FT
    off = 1.2 * math.asin(half_width_ft / d)
    passed = ball_pass(np.zeros(2), off, v0, np.array([d, 0.0]), shooter=shooter)
    assert abs(passed.lateral_ft) == pytest.approx(d * math.sin(off))
    assert not scored(passed, goal, shooter)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"runs": 0},
        {"mismatch": -0.1},
        {"mismatch": 0.95},
        {"workers": 0},
        {"start_error_in": 1.5},
        {"start_error_deg": 3.0},
        {"battery_volts_range": (13.0, 12.0)},
        {"noise": 1},
    ],
)
def test_bad_arguments_are_rejected(kwargs):
    with pytest.raises(ParameterError):
        simulate(default_plan(), **kwargs)


def test_the_worst_run_is_written_as_a_wpilog_replayed_from_its_seed(tmp_path):
    from wpimath.geometry import Pose2d
    from wpiutil.log import DataLogReader
    from wpiutil.wpistruct import unpack

    out = tmp_path / "worst.wpilog"
    report = simulate(default_plan(), runs=3, seed=3, worst_run_wpilog=out)
    worst = report.results[report.worst_run]
    assert worst.max_tracking_error_in == max(r.max_tracking_error_in for r in report.results)
    names, true = {}, []
    for record in DataLogReader(str(out)):  # a record is valid only while the iteration is on it
        if record.isStart():
            names[record.getStartData().entry] = record.getStartData().name
        elif not record.isControl() and names.get(record.getEntry()) == "/Sim/TruePose":
            true.append(unpack(Pose2d, record.getRaw()))
    assert true  # the run's true poses are in the file; its end is the run's end
    planned_end = default_plan().trajectory.end_pose_field
    end_error_in = math.hypot(true[-1].x / 0.0254 - planned_end[0], true[-1].y / 0.0254 - planned_end[1])
    assert end_error_in == pytest.approx(worst.end_position_error_in, abs=1e-6)
    with pytest.raises(ParameterError, match="worst_run_wpilog"):
        simulate(default_plan(), runs=1, worst_run_wpilog=3)


def test_the_report_plot_shows_every_shot_and_the_spreads():
    from basebot_plan.outputs.plots import plot_monte_carlo

    report = simulate(default_plan(), runs=3, seed=1)
    fig = plot_monte_carlo(report)
    shots_axis = fig.axes[0]
    heights = [bar.get_height() for bar in shots_axis.patches]
    assert heights == pytest.approx(list(report.shot_probability))
    assert len(fig.axes) == 4


def test_the_readme_call_runs_in_a_plain_script(tmp_path):
    """The README's simulate call, in a script without an ``if __name__ == "__main__":`` guard, run as a user
    runs it (before: BrokenProcessPool, and every spawned worker printed the script's output again)."""
    import re
    import subprocess
    import sys
    from pathlib import Path

    repo = Path(__file__).resolve().parents[1]
    readme = (repo / "README.md").read_text(encoding="utf-8")
    (call,) = re.findall(r"`basebot_plan\.simulate\.(simulate\(plan, [^`]*workers=2\))`", readme)
    call = call.replace("runs=100", f"runs={RUNS}")  # fewer runs than the README's 100, for time only
    (routine,) = [b for b in re.findall(r"```python\n(.*?)```", readme, re.S) if "plan_routine" in b]
    script = tmp_path / "my_auto_check.py"
    script.write_text(
        "import basebot_plan as bp\n"
        "from basebot_plan.simulate import simulate\n"
        f"{routine.splitlines()[0]}\n"  # plan = bp.plan_routine(bp.load_routine(...))
        'print("planned", plan.routine.name)\n'
        f"report = {call}\n"
        'print("expected score", report.expected_score)\n'
    )
    done = subprocess.run(
        [sys.executable, str(script)], cwd=repo, capture_output=True, text=True, timeout=300, check=False
    )
    assert done.returncode == 0, done.stderr[-2000:]
    lines = done.stdout.splitlines()
    assert len(lines) == 2 and lines[0].startswith("planned ") and lines[1].startswith("expected score ")
    expected = simulate(default_plan(), runs=RUNS, workers=1).expected_score
    assert lines[1] == f"expected score {expected}"  # the same numbers as in one process
