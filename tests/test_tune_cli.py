"""``basebot-plan tune``: the fitted values of the simulator-made sample files (tests/data, whose true
robot is known), the fragment that load_robot lays over a robot file, the plot a person reads, JSON,
and the errors."""

import json
import tomllib
from pathlib import Path

import numpy as np
import pytest

from basebot_plan.cli import main
from basebot_plan.params import DEFAULT_ROBOT_PATH, load_robot
from basebot_plan.tune.ramp_sim import SAMPLE_ROBOT_SEED, draw_true_robot

DATA = Path(__file__).resolve().parent / "data"
FORWARD, LATERAL, ANGULAR = (str(DATA / f"sim-{k}-ramp.json") for k in ("forward", "lateral", "angular"))
TRUTH = draw_true_robot(SAMPLE_ROBOT_SEED)  # the robot the sample files were made from (README-tuning.md)


def _json(capsys, argv):
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_forward_recovers_the_sample_files_truth(capsys):
    ff_true = TRUTH.feedforward
    # a 5 s ramp, below the cap: its acceleration hardly varies, so kA is refused with the reason and kS
    # is the two-term fit's, high by kA times the ramp's acceleration
    out = _json(capsys, ["tune", "forward", FORWARD])
    ff = out["values"]["feedforward"]
    assert "ka_volts_per_tick_per_s2" not in ff and any("kA not fitted" in n for n in out["notes"])
    assert ff["kv_volts_per_tick_per_s"] == pytest.approx(ff_true.kv_volts_per_tick_per_s, rel=0.02)
    # the ramp's acceleration at the wheel: d/dt of (0.1 t V - kS) / kV, about 0.1 V_batt / kV ticks/s^2
    bias = ff_true.ka_volts_per_tick_per_s2 * 0.1 * 12.2 / ff_true.kv_volts_per_tick_per_s
    assert ff["ks_volts"] - ff_true.ks_volts == pytest.approx(bias, rel=0.15)
    # with kA given, kS and kV without the bias
    out = _json(capsys, ["tune", "forward", FORWARD, "--known-ka", repr(ff_true.ka_volts_per_tick_per_s2)])
    ff = out["values"]["feedforward"]
    assert ff["ks_volts"] == pytest.approx(ff_true.ks_volts, rel=0.02)
    assert ff["kv_volts_per_tick_per_s"] == pytest.approx(ff_true.kv_volts_per_tick_per_s, rel=0.02)
    assert "ka_volts_per_tick_per_s2" not in ff  # given, not fitted: not in the fragment


def test_lateral_and_angular_with_the_forward_fit_recover_the_truth(capsys):
    lateral = _json(capsys, ["tune", "lateral", LATERAL, "--forward", FORWARD])
    assert lateral["values"]["drive"]["lateral_in_per_tick"] == pytest.approx(
        TRUTH.drive.lateral_in_per_tick, rel=0.01
    )
    angular = _json(capsys, ["tune", "angular", ANGULAR, "--forward", FORWARD])
    assert angular["values"]["drive"]["track_width_ticks"] == pytest.approx(
        TRUTH.drive.track_width_ticks, rel=0.01
    )
    odometry = angular["values"]["odometry"]
    assert odometry["par_y_ticks"] == pytest.approx(TRUTH.odometry.par_y_ticks, rel=0.01)
    assert odometry["perp_x_ticks"] == pytest.approx(TRUTH.odometry.perp_x_ticks, rel=0.01)


def test_the_fragment_lays_over_the_robot_file(tmp_path, capsys):
    fragment = tmp_path / "tuned.toml"
    assert main(["tune", "angular", ANGULAR, "--toml", str(fragment)]) == 0
    text = capsys.readouterr().out
    assert f"--robot {fragment}" in text
    data = tomllib.loads(fragment.read_text())
    assert set(data) == {"drive", "odometry"} and set(data["drive"]) == {"track_width_ticks"}
    robot = load_robot(DEFAULT_ROBOT_PATH, fragment)
    base = load_robot(DEFAULT_ROBOT_PATH)
    assert robot.drive.track_width_ticks == data["drive"]["track_width_ticks"]
    assert robot.odometry.par_y_ticks == data["odometry"]["par_y_ticks"]
    assert robot.drive.in_per_tick == base.drive.in_per_tick and robot.feedforward == base.feedforward
    # the repeated --robot of every other command reads it the same way
    assert (
        main(["path", "-w=0,0,0", "-w=24,0,0", "--robot", str(DEFAULT_ROBOT_PATH), "--robot", str(fragment)])
        == 0
    )


def test_several_files_are_averaged_with_each_value_kept(tmp_path, capsys):
    from basebot_plan.tune import simulate_ramp, write_ramp_json

    paths = [
        str(
            write_ramp_json(
                tmp_path / f"lat{seed}.json", simulate_ramp("lateral-ramp", TRUTH, duration_s=4.0, seed=seed)
            )
        )
        for seed in (5, 6)
    ]
    each = [
        _json(capsys, ["tune", "lateral", p, "--forward", FORWARD])["values"]["drive"]["lateral_in_per_tick"]
        for p in paths
    ]
    both = _json(capsys, ["tune", "lateral", *paths, "--forward", FORWARD])
    assert both["per_log"]["drive.lateral_in_per_tick"] == each
    assert both["values"]["drive"]["lateral_in_per_tick"] == pytest.approx(np.mean(each), rel=1e-12)
    assert main(["tune", "lateral", *paths, "--forward", FORWARD]) == 0
    assert "over 2 logs" in capsys.readouterr().out


def test_the_plot_shows_data_fit_and_residuals(tmp_path, capsys):
    from matplotlib.image import imread

    out = tmp_path / "angular.png"
    assert main(["tune", "angular", ANGULAR, "-o", str(out)]) == 0
    image = imread(out)[..., :3]
    assert image.shape[1] > 2 * image.shape[0]  # three panels side by side
    blue = np.all(np.abs(image - [0.122, 0.467, 0.706]) < 0.06, axis=-1)  # tab:blue data
    red = np.all(np.abs(image - [0.839, 0.153, 0.157]) < 0.06, axis=-1)  # tab:red fit lines
    assert blue.sum() > 2000 and red.sum() > 500
    # data in the top and the residual rows
    rows = np.flatnonzero(blue.any(axis=1))
    assert rows.min() < 0.4 * image.shape[0] and rows.max() > 0.7 * image.shape[0]


def test_feedback_reports_found_gains_beside_the_references(capsys):
    out = _json(capsys, ["tune", "feedback"])
    gains = out["values"]["gains"]
    assert set(gains) == {"axial_gain_per_s", "lateral_gain_per_s", "heading_gain_per_s"}
    assert all(1.0 < g < 100.0 for g in gains.values())
    table = next(n for n in out["notes"] if "reference 5 / 7 / 6" in n)
    assert "straight 48 in" in table and "5 waypoints" in table


def test_ka_from_a_step_test_and_a_flight_log(tmp_path, capsys):
    from test_tune_ka import flight_log, simulate_run, step_json, synth_step_test, true_robot, truth_of

    truth = truth_of(1.1, 0.9, 1.12)
    step = step_json(tmp_path / "step.json", synth_step_test(truth, seed=3))
    values = _json(capsys, ["tune", "kA", str(step)])["values"]["feedforward"]
    assert [
        values[k] for k in ("ks_volts", "kv_volts_per_tick_per_s", "ka_volts_per_tick_per_s2")
    ] == pytest.approx(truth, rel=0.01)
    robot = true_robot(0)
    reads, commands = simulate_run(robot, seed=0)
    log = tmp_path / "run.log"
    log.write_bytes(flight_log(reads, commands, localizer="TWO_DEAD_WHEEL_INPUTS", revision=1, seed=0))
    out = _json(capsys, ["tune", "kA", str(log)])
    ff = out["values"]["feedforward"]
    assert ff["ks_volts"] == pytest.approx(robot.feedforward.ks_volts, rel=0.02)
    assert ff["ka_volts_per_tick_per_s2"] == pytest.approx(
        robot.feedforward.ka_volts_per_tick_per_s2, rel=0.02
    )
    assert any("dead wheels" in n for n in out["notes"])


def test_limelight_curve_from_a_csv(tmp_path, capsys):
    a, b, c = 0.25, -0.9, 0.48  # away from the tuned 0.2273, -0.868, 0.49
    ta = np.linspace(0.2, 3.0, 40)
    csv = tmp_path / "shots.csv"
    csv.write_text(
        "# practice field\nta_percent,speed\n"
        + "".join(f"{float(x)!r},{float(a * np.exp(b * x) + c)!r}\n" for x in ta)
    )
    out = _json(capsys, ["tune", "limelight", str(csv)])
    fitted = out["values"]["vision"]
    assert [fitted["curve_a"], fitted["curve_b"], fitted["curve_c"]] == pytest.approx([a, b, c], rel=1e-4)
    fragment = tmp_path / "vision.toml"
    assert main(["tune", "limelight", str(csv), "--toml", str(fragment)]) == 0
    assert load_robot(DEFAULT_ROBOT_PATH, fragment).vision.curve_b == pytest.approx(b, rel=1e-4)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["tune", "forward", LATERAL], "forward-ramp log"),
        (["tune", "lateral", "missing.json"], "missing.json"),
        (["tune", "angular", ANGULAR, "--toml", "/no/such/folder/t.toml"], "--toml"),
        (["tune", "forward", FORWARD, "-o", "fit.txt"], "-o/--output"),
        (["tune", "lateral", LATERAL, "--forward", ANGULAR], "forward-ramp log"),
        (["tune", "feedback", "--delay-loops", "-1"], "delay_loops"),
        (["tune", "forward", FORWARD, "--known-ka", "fast"], "--known-ka"),
    ],
)
def test_errors_are_one_line(tmp_path, monkeypatch, capsys, argv, message):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert err.startswith("basebot-plan: error:") and message in err and err.count("\n") == 1
    assert not list(tmp_path.iterdir())  # nothing half-written


def test_a_feedforward_that_is_not_the_robots_is_flagged(capsys):
    # the sample files' robot is drawn +-15 % away from the tuned one: with the tuned kS, kV, kA the
    # strafe speed against the wheel speed does not run through zero, and the report says so
    for kind, path in (("lateral", LATERAL), ("angular", ANGULAR)):
        wrong = _json(capsys, ["tune", kind, path])
        assert any("does not run through zero" in n for n in wrong["notes"]), kind
        right = _json(capsys, ["tune", kind, path, "--forward", FORWARD])
        assert not any("does not run through zero" in n for n in right["notes"]), kind


def _limelight_csv(folder: Path) -> Path:
    ta = np.linspace(0.2, 3.0, 30)
    speed = 0.2273 * np.exp(-0.868 * ta) + 0.49
    path = folder / "shots.csv"
    path.write_text(
        "ta_percent,speed\n"
        + "".join(f"{a!r},{v!r}\n" for a, v in zip(ta.tolist(), speed.tolist(), strict=True))
    )
    return path


@pytest.mark.parametrize(
    ("kind", "panels"), [("forward", 1), ("lateral", 1), ("kA", 1), ("limelight", 1), ("feedback", 3)]
)
def test_every_kind_plots_what_it_fitted(tmp_path, capsys, kind, panels):
    from matplotlib.image import imread

    if kind == "kA":  # the 5 s sample ramp cannot tell kA (refused), so a step test
        from test_tune_ka import step_json, synth_step_test, truth_of

        files = [str(step_json(tmp_path / "step.json", synth_step_test(truth_of(1.1, 0.9, 1.12), seed=3)))]
    elif kind == "limelight":
        files = [str(_limelight_csv(tmp_path))]
    else:
        files = {"forward": [FORWARD], "lateral": [LATERAL, "--forward", FORWARD], "feedback": []}[kind]
    out = tmp_path / f"{kind}.png"
    assert main(["tune", kind, *files, "-o", str(out)]) == 0
    capsys.readouterr()
    image = imread(out)[..., :3]
    # the figure is 5.5 in wide per panel, 6.5 in high
    assert image.shape[1] / image.shape[0] == pytest.approx(5.5 * panels / 6.5, rel=0.05)
    blue = np.all(np.abs(image - [0.122, 0.467, 0.706]) < 0.06, axis=-1)  # tab:blue data
    red = np.all(np.abs(image - [0.839, 0.153, 0.157]) < 0.06, axis=-1)  # tab:red fit or threshold
    assert blue.sum() > 150 * panels and red.sum() > 100 * panels
    rows = np.flatnonzero(blue.any(axis=1))
    assert rows.min() < 0.5 * image.shape[0] and rows.max() > 0.7 * image.shape[0]  # top and bottom rows
