"""The first hour of a new user (the audit issue): what a person reads on the command line is in degrees
and says what a pass allows, bad input gets one line that says what to do, and no command overwrites a
user's file by surprise (basebot_plan/cli/)."""

import json
import math
import re
import shutil
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from basebot_plan.cli import main
from basebot_plan.errors import ParameterError
from basebot_plan.routines.routine_file import DEFAULT_ROUTINE_PATH

DATA = Path(__file__).resolve().parent / "data"


def one_error_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("basebot-plan: error: "), err
    return lines[0]


@pytest.fixture
def routine(tmp_path):
    """A user's routine file (a copy of the default one)."""
    path = tmp_path / "r.toml"
    shutil.copyfile(str(DEFAULT_ROUTINE_PATH), path)
    return path


# --- degrees and the pass tolerance in path's table (items 3, 4) ----------------------------------------


def _table_rows(out: str) -> dict[str, str]:
    return {line.split()[0]: line for line in out.splitlines() if re.match(r"[a-z_]+ +-?\d", line)}


def test_path_table_is_in_degrees_with_wrapped_headings(capsys):
    assert main(["path", "-w=0,0,450", "-w=30,0,500"]) == 0  # 450 deg: 7.85 rad unwrapped
    rows = _table_rows(capsys.readouterr().out)
    assert "deg/s " in rows["angular_speed"] and "deg/s^2" in rows["angular_accel"]
    assert "rad" not in rows["angular_speed"]
    assert " 180.0000 " in rows["angular_speed"]  # the limit: pi rad/s
    for line in rows.values():
        heading = float(re.search(r"\(([^)]*)\)", line).group(1).split(",")[2])
        assert -180.0 < heading <= 180.0 and 90.0 <= heading <= 140.0


def test_path_table_says_what_a_pass_allows(capsys):
    assert main(["path", "-w=-12,-55,90", "-w=-12,12,135", "--heading", "face-red"]) == 0
    out = capsys.readouterr().out
    assert "passes when every ratio <= 1.005" in out and "0.2 %" in out
    wheel = _table_rows(out)["wheel_speed"]
    ratio = float(wheel.split()[4])
    assert 1.0 < ratio <= 1.005
    assert wheel.endswith("(over 1, within the tolerance)")


def test_turn_reports_its_end_heading_wrapped(capsys):
    assert main(["turn", "--from=0,0,720", "--to-deg", "750", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["end_heading_deg"] == pytest.approx(30.0)


# --- shoot (item 5) ---------------------------------------------------------------------------------------


def test_shoot_counts_the_turn_in_how_far_away_the_pose_is(capsys):
    from basebot_plan.motion.moves import turn

    assert main(["shoot", "--from=-40,-40,0", "--json"]) == 0
    shot = json.loads(capsys.readouterr().out)
    assert shot["travel_time_s"] < 0.01  # before: "about 0.00 s away"
    assert shot["turn_deg"] == pytest.approx(abs(shot["pose"]["heading_deg"]))
    expected = turn([-40.0, -40.0, 0.0], math.radians(shot["pose"]["heading_deg"])).duration
    assert shot["turn_time_s"] == pytest.approx(expected, rel=1e-9) and expected > 1.0
    assert shot["time_away_s"] == pytest.approx(max(shot["travel_time_s"], expected))
    assert main(["shoot", "--from=-40,-40,0"]) == 0
    text = capsys.readouterr().out
    assert f"about {expected:.2f} s away" in text and "102.5 deg turn" in text


@pytest.mark.parametrize(
    ("argv", "hint"),
    [
        (["shoot", "--from", "-40,-40,0"], "--from=-40,-40,0"),
        (["turn", "--from", "-40,-40,0", "--to-deg", "90"], "--from=-40,-40,0"),
        (["path", "-w", "-12,-63,90", "-w=-12,12,135"], "--waypoint=-12,-63,90"),
    ],
)
def test_a_negative_value_after_a_space_says_to_write_it_with_equals(argv, hint, capsys):
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert "expected one argument" in err and "negative number" in err and hint in err


@pytest.mark.parametrize(
    ("pose", "words"),
    [("200,0,0", "--from x_in = 200 is off the field"), ("0,-80,0", "--from y_in = -80 is off the field")],
)
def test_shoot_from_off_the_field_is_refused(pose, words, capsys):
    assert main(["shoot", f"--from={pose}"]) == 1
    line = one_error_line(capsys.readouterr().err)
    assert words in line and "[-72, 72] in" in line


# --- Java class names (item 6) ----------------------------------------------------------------------------


@pytest.mark.parametrize("fmt", ["pedro", "roadrunner", "roadrunner-sampled"])
def test_a_java_file_name_that_cannot_be_a_class_is_refused_with_a_valid_one(fmt, tmp_path, capsys):
    out = tmp_path / "my-auto.java"
    assert main(["export", "--format", fmt, "-o", str(out)]) == 1
    line = one_error_line(capsys.readouterr().err)
    assert "my-auto.java" in line and "MyAuto.java" in line and "class_name" not in line
    assert list(tmp_path.iterdir()) == []


def test_the_java_class_is_named_after_the_file(tmp_path):
    import javalang

    out = tmp_path / "MyAuto.java"
    assert main(["export", "--format", "roadrunner", "-o", str(out)]) == 0
    assert [t.name for t in javalang.parse.parse(out.read_text()).types] == ["MyAuto"]


@pytest.mark.parametrize(
    ("name", "words"),
    [("RedAuto.java", "needs --format pedro"), ("plan.txt", "(.csv, .json or .wpilog), got .txt")],
)
def test_export_without_format_names_what_the_suffix_means(name, words, tmp_path, capsys):
    assert main(["export", "-o", str(tmp_path / name)]) == 1
    assert words in one_error_line(capsys.readouterr().err)


def test_the_library_names_the_class_after_the_file_too(tmp_path):
    from basebot_plan.motion.moves import turn
    from basebot_plan.robot_code.pedro import export_pedro
    from basebot_plan.robot_code.roadrunner import export_roadrunner

    traj = turn([0.0, 0.0, 0.0], 1.0)
    assert "public class RedAutoPedro extends OpMode {" in export_pedro(traj, tmp_path / "RedAutoPedro.java")
    assert "public class RedAutoRR extends LinearOpMode {" in export_roadrunner(
        traj, tmp_path / "RedAutoRR.java"
    )
    with pytest.raises(ParameterError, match="name the file e.g. Auto3d.java"):
        export_pedro(traj, tmp_path / "3d.java")


# --- outputs: one rule for every command (item 8) ----------------------------------------------------------


@pytest.mark.parametrize(
    "argv",
    [
        ["export", "{routine}", "--format", "csv", "-o", "{routine}"],
        ["export", "{routine}", "--format", "csv", "-o", "{routine}", "--force"],
        ["simulate", "{routine}", "--runs", "1", "--wpilog", "{routine}"],
        ["view", "{routine}", "-o", "{routine}", "--force"],
    ],
    ids=["export", "export --force", "simulate --wpilog", "view --force"],
)
def test_an_output_that_is_an_input_is_refused_naming_both(argv, routine, capsys):
    before = routine.read_bytes()
    assert main([a.format(routine=routine) for a in argv]) == 1
    line = one_error_line(capsys.readouterr().err)
    assert line.count(str(routine)) == 2 and "routine file" in line and "that this command reads" in line
    assert routine.read_bytes() == before
    assert sorted(p.name for p in routine.parent.iterdir()) == ["r.toml"]  # no staging folder left


def test_the_shipped_default_routine_is_an_input_of_a_command_without_one(tmp_path, capsys):
    link = tmp_path / "default.toml"
    link.symlink_to(DEFAULT_ROUTINE_PATH)  # if the check failed, only the link would be replaced
    assert main(["export", "--format", "csv", "-o", str(link), "--force"]) == 1
    assert "default routine file" in one_error_line(capsys.readouterr().err)
    assert link.is_symlink()


@pytest.mark.parametrize("option", ["--toml", "--robot"])
def test_tune_refuses_to_write_over_its_own_input(option, tmp_path, capsys):
    log = tmp_path / "forward.json"
    shutil.copyfile(DATA / "sim-forward-ramp.json", log)
    robot = tmp_path / "robot.toml"
    robot.write_text("[limits]\n")
    before = log.read_bytes(), robot.read_bytes()
    argv = ["tune", "forward", str(log), "--toml", str(log if option == "--toml" else robot), "--force"]
    argv += ["--robot", str(robot)]
    assert main(argv) == 1
    line = one_error_line(capsys.readouterr().err)
    assert ("input file" if option == "--toml" else "robot file") in line
    assert (log.read_bytes(), robot.read_bytes()) == before


def test_two_outputs_that_are_one_file_are_refused(tmp_path, capsys):
    out = tmp_path / "x.png"
    assert main(["simulate", "--runs", "1", "-o", str(out), "--wpilog", str(out)]) == 1
    assert "names the same file as another output" in one_error_line(capsys.readouterr().err)


def test_an_existing_output_is_replaced_only_with_force(tmp_path, capsys):
    out = tmp_path / "plan.csv"
    out.write_text("my own notes\n")
    assert main(["export", "-o", str(out)]) == 1
    line = one_error_line(capsys.readouterr().err)
    assert f"-o/--output {str(out)!r} exists; pass --force to replace it" in line
    assert out.read_text() == "my own notes\n"
    assert main(["export", "-o", str(out), "--force"]) == 0
    assert out.read_text().startswith("#") and out.stat().st_mode & 0o044
    assert [p.name for p in tmp_path.iterdir()] == ["plan.csv"]


def test_a_tune_that_fails_after_the_fit_writes_nothing(tmp_path, capsys, monkeypatch):
    # before: the fragment was written, then the plot failed and the command exited 1
    from basebot_plan.tune.report import TuneReport

    def broken_plot(self, path=None):
        raise ParameterError("the plot failed")

    monkeypatch.setattr(TuneReport, "plot", broken_plot)
    fragment, image = tmp_path / "tuned.toml", tmp_path / "forward.png"
    argv = ["tune", "forward", str(DATA / "sim-forward-ramp.json"), "--toml", str(fragment), "-o", str(image)]
    assert main(argv) == 1
    assert "the plot failed" in one_error_line(capsys.readouterr().err)
    assert list(tmp_path.iterdir()) == []


def test_a_write_that_fails_half_way_leaves_the_old_file(tmp_path, capsys, monkeypatch):
    import errno

    import basebot_plan.outputs.table as export_table

    out = tmp_path / "plan.csv"
    out.write_text("the old table\n")

    def full_disk(handle, table, events):
        handle.write("t_s,x_in\n0.0,")
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(export_table, "_write_csv", full_disk)
    assert main(["export", "-o", str(out), "--force"]) == 1
    assert "No space left on device" in one_error_line(capsys.readouterr().err)
    assert out.read_text() == "the old table\n"
    assert [p.name for p in tmp_path.iterdir()] == ["plan.csv"]


def test_every_writing_command_has_force():
    import argparse

    from basebot_plan.cli import build_parser

    parser = build_parser()
    writing = {
        ("feasibility",): "-o",
        ("path",): "-o",
        ("plot",): "-o",
        ("view",): "-o",
        ("export",): "-o",
        ("simulate",): "--wpilog",
        ("tune", "forward"): "--toml",
        ("tune", "feedback"): "--toml",
    }

    def subparser(names):
        p = parser
        for name in names:
            (action,) = [a for a in p._actions if isinstance(a, argparse._SubParsersAction)]
            p = action.choices[name]
        return p

    for names, option in writing.items():
        options = {s for a in subparser(names)._actions for s in a.option_strings}
        assert {option, "--force"} <= options, names


# --- big arrays (item 9) ----------------------------------------------------------------------------------


def test_sampling_more_than_the_maximum_is_a_typed_error_before_any_work():
    from basebot_plan.motion.moves import turn
    from basebot_plan.motion.trajectory import MAX_SAMPLE_COUNT

    traj = turn([0.0, 0.0, 0.0], 1.0)
    huge = np.broadcast_to(0.5, (MAX_SAMPLE_COUNT + 1,))  # no memory: one value, broadcast
    with pytest.raises(ParameterError, match="more than MAX_SAMPLE_COUNT = 10,000,000"):
        traj.sample(huge)
    assert traj.sample(np.broadcast_to(0.5, (10,))).pose_field.shape == (10, 3)


# --- plan --follow is honest about settling (item 11) ------------------------------------------------------


@pytest.mark.parametrize("json_flag", [[], ["--json"]])
def test_a_follow_that_does_not_settle_fails(json_flag, capsys, monkeypatch):
    from basebot_plan.routines.records import RoutinePlan

    metrics = SimpleNamespace(max_position_error_in=7.5, final_position_error_in=3.25)
    monkeypatch.setattr(RoutinePlan, "follow", lambda self: SimpleNamespace(settled=False, metrics=metrics))
    assert main(["plan", "--follow", *json_flag]) == 1
    captured = capsys.readouterr()
    line = one_error_line(captured.err)
    assert "did not settle" in line and "3.25 in from the end pose" in line
    if json_flag:
        assert json.loads(captured.out)["follow"]["settled"] is False


def test_a_follow_that_settles_still_passes(capsys):
    assert main(["plan", "--follow"]) == 0
    assert capsys.readouterr().err == ""


# --- progress and its estimate (items 7, 10) ---------------------------------------------------------------

ETA = re.compile(r"\d\d:\d\d<\d\d:\d\d")  # tqdm's elapsed<remaining


def test_simulate_shows_progress_and_the_time_left(capsys):
    assert main(["simulate", "--runs", "3"]) == 0
    err = capsys.readouterr().err
    assert "simulated runs" in err and "3/3" in err and ETA.search(err)


def test_bench_shows_progress_and_where_each_target_comes_from(capsys):
    assert main(["bench", "--repeats", "1", "--case", "feasible distance", "--case", "ruckig turn"]) == 0
    captured = capsys.readouterr()
    assert "bench" in captured.err and "2/2" in captured.err and ETA.search(captured.err)
    assert "target from" in captured.out and "docs/design.md §8" in captured.out
    assert "docs/design.md §8: the table of targets there" in captured.out
