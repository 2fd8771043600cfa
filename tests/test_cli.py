"""Tests of ``basebot-plan shot``: values worked from the reference's numbers, errors, the real command."""

import ast
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from basebot_plan.cli import main

# Reference §1.4, typed here so the expectations do not come from the code under test.
G, THETA, Y = 32.2, math.radians(48.0), 3.875
D_WHEEL, K_EMP, K_MAGIC, T_REV = 0.315, 1.2, 120.0, 28 * 1.25


def hand(d, y=Y):
    """(v0, rpm, ticks/s) by eq. 9, 13 and 14."""
    v0 = math.sqrt(G * d * d / (2 * math.cos(THETA) ** 2 * (d * math.tan(THETA) - y)))
    rpm = K_MAGIC * v0 / (math.pi * D_WHEEL) * K_EMP
    return v0, rpm, rpm * T_REV / 60.0


def test_shot_json_values(capsys):
    assert main(["shot", "--distance-ft", "8", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    v0, rpm, ticks = hand(8.0)
    assert out["launch_speed_ft_s"] == pytest.approx(v0, rel=1e-12)
    assert out["motor_rpm"] == pytest.approx(rpm, rel=1e-12)
    assert out["ticks_per_s"] == pytest.approx(ticks, rel=1e-12)
    assert out["margin_ft"] == pytest.approx(8 * math.tan(THETA) - Y, rel=1e-12)
    assert out["time_of_flight_s"] == pytest.approx(8 / (v0 * math.cos(THETA)), rel=1e-12)
    assert out["height_ft"] == Y
    assert out["within_flywheel_limit"] is True  # 1819 ticks/s < 2800 * 0.95


def test_shot_json_with_height(capsys):
    assert main(["shot", "--distance-ft", "10", "--height-ft", "2.5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["ticks_per_s"] == pytest.approx(hand(10.0, 2.5)[2], rel=1e-12)


def test_shot_text(capsys):
    assert main(["shot", "--distance-ft", "8"]) == 0
    text = capsys.readouterr().out
    v0, rpm, ticks = hand(8.0)
    assert f"{v0:.3f} ft/s" in text and f"{rpm:.1f} rpm" in text and f"{ticks:.1f} ticks/s" in text


def test_shot_above_flywheel_limit_exits_1_with_the_reason(capsys):
    # 40 ft with a 1 ft target: v0 = 36.4 ft/s -> about 3090 ticks/s, above 2660 usable
    ticks = hand(40.0, 1.0)[2]
    assert ticks > 2800 * 0.95
    assert main(["shot", "--distance-ft", "40", "--height-ft", "1"]) == 1
    assert (
        f"NOT feasible: {ticks:.1f} ticks/s is above the flywheel's usable maximum 2660"
        in capsys.readouterr().out
    )
    assert main(["shot", "--distance-ft", "40", "--height-ft", "1", "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["within_flywheel_limit"] is False


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--distance-ft", "3"], ["not below", "distance_ft=3"]),
        (["--distance-ft", "8", "--height-ft", "9"], ["not below", "height_ft=9"]),
        (["--distance-ft", "-2"], ["distance_ft"]),
        (["--distance-ft", "nan"], ["distance_ft"]),
    ],
)
def test_shot_errors_are_one_line_exit_1(capsys, argv, words):
    assert main(["shot", *argv]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("basebot-plan: error: ")
    for word in words:
        assert word in lines[0]


def test_shot_via_subprocess():
    ok = subprocess.run(
        [sys.executable, "-m", "basebot_plan", "shot", "--distance-ft", "6", "--json"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert ok.returncode == 0, ok.stderr
    assert json.loads(ok.stdout)["ticks_per_s"] == pytest.approx(hand(6.0)[2], rel=1e-12)
    bad = subprocess.run(
        [sys.executable, "-m", "basebot_plan", "shot", "--distance-ft", "2"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert bad.returncode == 1
    assert bad.stderr.startswith("basebot-plan: error: ") and "not below" in bad.stderr


def test_version_flag(capsys):
    from importlib.metadata import version

    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"basebot-plan {version('basebot-plan')}"


def test_path_command_times_and_checks_a_path(capsys, tmp_path):
    import json
    import math

    import numpy as np

    from basebot_plan import plan_path

    out = tmp_path / "path.png"
    assert main(["path", "-w=-12,-63,90", "-w=-12,12,135", "--json", "-o", str(out)]) == 0
    result = json.loads(capsys.readouterr().out)
    expected = plan_path(np.array([[-12.0, -63.0, math.pi / 2], [-12.0, 12.0, math.radians(135.0)]]))
    assert result["duration_s"] == pytest.approx(expected.duration, rel=1e-12)
    assert result["ok"] is True
    assert result["limits"]["wheel_speed"]["worst_ratio"] <= 1.005
    assert out.stat().st_size > 0
    assert [p.name for p in tmp_path.iterdir()] == ["path.png"]  # written atomically, no temp file left


def test_path_command_rejects_bad_waypoints(capsys):
    assert main(["path", "-w", "0,0,0", "-w", "0,0,0"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("basebot-plan: error:") and "coincide" in err
    with pytest.raises(SystemExit) as info:
        main(["path", "-w", "0,0"])
    assert info.value.code == 2
    assert "x_in,y_in,heading_deg[,tangent_deg]" in capsys.readouterr().err


def test_path_command_takes_a_tangent_per_waypoint(capsys):
    import json
    import math

    import numpy as np

    from basebot_plan import plan_path

    assert main(["path", "-w=-48,-48,0", "-w", "0,-30,30,60", "-w", "40,10,60", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    expected = plan_path(
        np.array([[-48.0, -48.0, 0.0], [0.0, -30.0, math.radians(30)], [40.0, 10.0, math.radians(60)]]),
        tangents_rad=[None, math.radians(60.0), None],
    )
    assert result["duration_s"] == pytest.approx(expected.duration, rel=1e-12)


# --- no input prints a traceback (issue 11) -------------------------------------------------------------


def _one_line_error(err):
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("basebot-plan: error: "), err
    assert "Traceback" not in err and "Warning" not in err
    return lines[0]


@pytest.fixture
def files(tmp_path):
    """Robot and field files that load but break the computation, and files that are not UTF-8."""
    paths = {
        "wheel_1e308": "[limits]\nmax_wheel_speed_in_per_s = 1e308\n",
        "flywheel_1e308": "[shooter]\nmax_flywheel_ticks_per_s = 1e308\n",
    }
    out = {}
    for name, text in paths.items():
        out[name] = tmp_path / f"{name}.toml"
        out[name].write_text(text)
    out["latin1"] = tmp_path / "latin1.toml"
    out["latin1"].write_bytes("[shooter]\n# angle in \u00b0\nlaunch_angle_deg = 48\n".encode("latin-1"))
    out["dir_png"] = tmp_path / "map.png"
    out["dir_png"].mkdir()  # a folder where the image should go: writing it fails with an OSError
    out["missing"] = tmp_path / "missing" / "map.png"
    return out


# (argv with {file} placeholders, words the one error line must hold); before: a traceback, a
# RuntimeWarning, or exit 0 with a meaningless answer.
BAD_INPUT = [
    (["feasibility", "-o", "map.xyz"], ["-o/--output 'map.xyz'", "got .xyz", ".png"]),
    (["path", "-w=0,0,0", "-w=30,0,0", "-o", "map"], ["-o/--output 'map'", "got no suffix"]),
    (["feasibility", "-o", "{missing}"], ["does not exist"]),
    (["feasibility", "-o", "{dir_png}"], ["cannot write", "map.png"]),
    (["path", "-w=0,0,0", "-w=30,0,0", "--robot", "{wheel_1e308}"], []),
    (["shot", "--distance-ft", "10", "--robot", "{flywheel_1e308}"], ["max_flywheel_ticks_per_s=1e+308"]),
    (["feasibility", "--robot", "{flywheel_1e308}"], ["max_flywheel_ticks_per_s=1e+308"]),
    (["shot", "--distance-ft", "10", "--robot", "{latin1}"], ["latin1.toml", "not UTF-8"]),
    (["feasibility", "--field", "{latin1}"], ["latin1.toml", "not UTF-8"]),
    (["path", "-w=0,0,0", "-w=30,0,0", "--field", "{latin1}"], ["latin1.toml", "not UTF-8"]),
    (["shot", "--distance-ft", "1e200"], ["distance_ft must be <= 1e+06, got 1e+200"]),
    (["shot", "--distance-ft", "10", "--height-ft=-1e200"], ["height_ft must be within"]),
    (
        ["path", "-w=0,0,1e300", "-w=30,0,0"],
        ["waypoint 1 heading_deg must be within [-57295.8, 57295.8] (1000 rad), got 1e+300"],
    ),
    (["path", "-w=0,0,0", "-w=30,0,0,-1e6"], ["waypoint 2 tangent_deg must be within"]),
    (["path", "-w=0,0,0", "-w=1e300,0,0"], ["waypoint 2 x_in must be within"]),
    (["path", "-w=0,0,0", "-w=nan,0,0"], ["waypoint 2 x_in must be finite"]),
    (["bench", "--repeats", "0"], ["repeats must be an integer in [1, 10000], got 0"]),
    (["bench", "--repeats", "-5", "--case", "feasib"], ["repeats must be an integer in [1, 10000], got -5"]),
]


@pytest.mark.parametrize(("argv", "words"), BAD_INPUT, ids=[" ".join(a) for a, _ in BAD_INPUT])
def test_bad_input_is_one_error_line_and_exit_1(argv, words, files, capsys, monkeypatch, tmp_path):
    import warnings

    monkeypatch.chdir(tmp_path)
    argv = [a.format(**files) for a in argv]
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        assert main(argv) == 1
    captured = capsys.readouterr()
    line = _one_line_error(captured.err)
    for word in words:
        assert word in line
    assert not list(tmp_path.glob(".map*"))  # no temp file left behind


def test_bench_with_no_matching_case_lists_the_cases(capsys):
    from basebot_plan.bench import CASES

    assert main(["bench", "--case", "no such case"]) == 1  # before: exit 0 and an empty table
    line = _one_line_error(capsys.readouterr().err)
    assert "no benchmark case matches ['no such case']" in line
    for case in CASES:
        assert case.name in line


def test_valid_waypoint_bounds_are_accepted(capsys):
    assert main(["path", "-w=0,0,57295.7", "-w=30,0,57295.7", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["ok"] is True


def test_a_huge_distance_in_a_real_process_prints_no_warning():
    bad = subprocess.run(
        [sys.executable, "-m", "basebot_plan", "shot", "--distance-ft", "1e200"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert bad.returncode == 1
    assert _one_line_error(bad.stderr) == "basebot-plan: error: distance_ft must be <= 1e+06, got 1e+200"


def test_a_closed_stdout_ends_quietly():
    # `basebot-plan path ... | head`: the reader goes away before the output is written
    proc = subprocess.Popen(
        [sys.executable, "-m", "basebot_plan", "path", "-w=0,0,0", "-w=30,0,0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait() == 1  # Python's own status for EPIPE, as its docs recommend
    assert err == ""


def test_a_broken_pipe_in_process_returns_1(monkeypatch, capsys):
    class ClosedPipe:
        def write(self, text):
            raise BrokenPipeError(32, "Broken pipe")

        def flush(self):
            raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr(sys, "stdout", ClosedPipe())
    assert main(["shot", "--distance-ft", "8"]) == 1
    assert capsys.readouterr().err == ""


# --- routines: plan, check, plot, shoot, turn -------------------------------------------------------

ROUTINES = Path(__file__).resolve().parents[1] / "problems" / "routines"
TOO_LONG = ROUTINES.parent / "examples" / "infeasible" / "too_long.toml"  # infeasible on purpose
FEASIBLE_ROUTINES = ["preload_and_leave", "red_goal_two_rows", "audience_far_zone", "example_annotated"]


def test_plan_with_no_argument_plans_the_default_routine(capsys):
    assert main(["plan"]) == 0
    out = capsys.readouterr().out
    assert "Red goal side: preload and two spike rows (red): feasible" in out
    assert "timeline" in out and "shots" in out and "intake goal_side" in out


def test_plan_json_mirrored_for_blue(capsys):
    assert main(["plan", "--json", "--alliance", "blue"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["alliance"] == "blue" and data["feasible"]
    assert all(shot["pose"]["y_in"] < 0 for shot in data["shots"])  # the red plan's shots are at y > 0


def test_check_exits_0_only_when_every_routine_is_feasible(capsys):
    feasible = [str(ROUTINES / f"{name}.toml") for name in FEASIBLE_ROUTINES]
    assert main(["check", *feasible]) == 0
    assert main(["check", *feasible, str(TOO_LONG)]) == 1
    out = capsys.readouterr().out
    assert "FAIL" in out and "over its 30 s limit" in out


def test_plan_of_the_over_long_routine_exits_1_with_its_reason(capsys):
    assert main(["plan", str(TOO_LONG)]) == 1
    assert "NOT feasible" in capsys.readouterr().out


def test_plot_writes_an_image_a_person_can_read(tmp_path, capsys):
    from matplotlib.image import imread

    out = tmp_path / "plan.png"
    assert main(["plot", "-o", str(out)]) == 0
    image = imread(out)
    assert image.shape[0] > 800 and image.shape[1] > 1500  # a 15 x 8 in figure at 150 dpi
    rgb = image[..., :3]
    assert rgb.std() > 0.1  # not blank
    # the shot-pose stars are tab:orange (1.0, 0.498, 0.055): the plot shows the shots
    orange = np.all(np.abs(rgb - [1.0, 0.498, 0.055]) < 0.05, axis=-1)
    assert orange.sum() > 50
    assert out.stat().st_mode & 0o044  # readable by others, not 0600


def test_shoot_and_turn_commands(capsys):
    assert main(["shoot", "--from=-40,-40,0", "--json"]) == 0
    shot = json.loads(capsys.readouterr().out)
    assert shot["zone"] and 2.0 < shot["distance_ft"] < 20.0
    assert main(["turn", "--from=0,0,0", "--to-deg", "90", "--json"]) == 0
    turned = json.loads(capsys.readouterr().out)
    assert turned["end_heading_deg"] == pytest.approx(90.0) and turned["duration_s"] > 0.5
    with pytest.raises(SystemExit) as info:
        main(["shoot", "--from", "1,2"])
    assert info.value.code == 2  # a malformed command line


def test_export_writes_the_sampled_table_of_the_default_routine(tmp_path, capsys):
    from basebot_plan.outputs.table import read_table
    from basebot_plan.routines.planner import plan_routine
    from basebot_plan.routines.routine_file import load_routine

    duration_s = plan_routine(load_routine()).trajectory.duration
    for fmt in ("csv", "json"):
        out = tmp_path / f"plan.{fmt}"
        assert main(["export", "-o", str(out)]) == 0
        table = read_table(out)
        assert table.header["routine"] == "Red goal side: preload and two spike rows"
        assert table["t_s"][-1] == pytest.approx(duration_s, abs=1e-9)
    assert main(["export", "-o", str(tmp_path / "plan.xyz")]) == 1
    assert "plan.xyz" in capsys.readouterr().err


def test_export_pedro_writes_java_that_parses(tmp_path):
    import javalang

    out = tmp_path / "RedAuto.java"
    assert main(["export", "--format", "pedro", "-o", str(out)]) == 0
    tree = javalang.parse.parse(out.read_text())
    assert [t.name for t in tree.types] == ["RedAuto"]


@pytest.mark.parametrize("fmt", ["roadrunner", "roadrunner-sampled"])
def test_export_roadrunner_writes_java_that_parses(tmp_path, fmt):
    import javalang

    out = tmp_path / "RedAuto.java"
    assert main(["export", "--format", fmt, "-o", str(out)]) == 0
    assert [t.name for t in javalang.parse.parse(out.read_text()).types] == ["RedAuto"]


def test_export_wpilog_with_the_simulated_follow(tmp_path):
    from wpiutil.log import DataLogReader

    out = tmp_path / "plan.wpilog"
    assert main(["export", "--format", "wpilog", "--follow", "-o", str(out)]) == 0
    names = {r.getStartData().name for r in DataLogReader(str(out)) if r.isStart()}
    assert {"/Plan/Pose", "/Sim/TruePose", "/Sim/EstimatedPose"} <= names


def test_simulate_reports_each_shots_probability_and_is_reproducible(capsys):
    argv = ["simulate", "--runs", "3", "--seed", "7", "--json"]
    assert main(argv) == 0
    first = json.loads(capsys.readouterr().out)
    assert main(argv) == 0
    assert json.loads(capsys.readouterr().out) == first  # the same seed, the same numbers
    assert len(first["shot_probability"]) == 3 and all(0.0 <= p <= 1.0 for p in first["shot_probability"])
    assert main(["simulate", "--runs", "0"]) == 1
    assert "runs" in capsys.readouterr().err


def test_view_writes_a_self_contained_html_file(tmp_path, capsys):
    out = tmp_path / "plan.html"
    assert main(["view", "-o", str(out)]) == 0
    text = out.read_text()
    assert "<script src" not in text and "basebot-viewer" in text


@pytest.mark.parametrize(
    ("argv", "allowed"),
    [
        (["--help"], set()),
        (["plan", "--help"], set()),
        (["compose", "--help"], set()),
        (["import", "--help"], set()),
        (["shot", "--distance-ft", "10"], set()),
        (["feasibility", "--json"], set()),
        (["replay", "--help"], set()),
    ],
)
def test_a_command_imports_only_what_it_needs(argv, allowed):
    # start-up is most of a quick command's time (issue 24): the solvers, toppra and the plotting load
    # only where a command uses them
    code = (
        "import contextlib, io, sys\n"
        "from basebot_plan.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    try:\n"
        f"        main({argv!r})\n"
        "    except SystemExit:\n"
        "        pass\n"
        "heavy = ('toppra', 'casadi', 'matplotlib', 'scipy', 'ruckig', 'tqdm')\n"
        "print(sorted(m for m in heavy if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert set(ast.literal_eval(out.stdout.strip())) <= allowed
