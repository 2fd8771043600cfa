"""``basebot-plan import``: the report, the routine file it writes (which ``plan`` and ``export`` take,
and which reads back to the team's poses), its exit status and its one-line errors."""

import json
import math
import tomllib
from pathlib import Path

import numpy as np

from basebot_plan.cli import main
from basebot_plan.robot_code.team_code import check_team_auto, read_team_code

DATA = Path(__file__).parent / "data" / "team_autos"


def test_import_writes_a_routine_that_plan_and_export_take(tmp_path, capsys):
    routine = tmp_path / "rows.toml"
    status = main(["import", str(DATA / "RedGoalRows.kt"), "-o", str(routine), "--no-free-paths"])
    out = capsys.readouterr().out
    assert status == 0
    assert "30 s check: fits" in out and "roadrunner breaks angular_accel" in out
    assert "maxWheelVel = 40 (line 11) as max_wheel_speed_in_per_s" in out
    text = routine.read_text()
    assert "# roadrunner's timing breaks angular_accel" in text  # the leg's note in the routine file
    checked = check_team_auto(read_team_code(DATA / "RedGoalRows.kt"), free_paths=False)
    assert f"{checked.ours_s:.2f} s with our timing, {checked.library_s:.2f} s as roadrunner" in text
    data = tomllib.loads(text)
    assert data["start"] == [-52.5, 50.3, math.degrees(math.radians(125.0))]
    kinds = [a["type"] for a in data["actions"]]
    assert kinds == ["drive", "wait", "drive", "wait", "drive", "turn"]  # RoadRunner stops at setReversed
    # the last waypoint of each drive is the pose the team's drive ends at
    auto = read_team_code(DATA / "RedGoalRows.kt")
    ends = [a["waypoints"][-1] for a in data["actions"] if a["type"] == "drive"]
    expected = [d.end_pose for d in auto.drives]
    assert np.allclose([e[:2] for e in ends], [e[:2] for e in expected], atol=1e-12)
    assert np.allclose([math.radians(e[2]) for e in ends], [e[2] for e in expected], atol=1e-12)
    assert main(["plan", str(routine)]) == 0
    java = tmp_path / "Rows.java"
    assert main(["export", str(routine), "--format", "roadrunner", "-o", str(java)]) == 0
    assert "actionBuilder" in java.read_text()


def test_the_routine_keeps_to_the_librarys_curve(tmp_path):
    """A routine's drive is our spline through the written points: within 0.05 in of RoadRunner's curve."""
    from basebot_plan.robot_code.team_code import write_routine
    from basebot_plan.routines.planner import plan_routine

    auto = read_team_code(DATA / "RedGoalFifteen.java")
    routine = write_routine(auto, tmp_path / "f.toml")
    plan = plan_routine(routine)
    planned = plan.trajectory.sample(np.linspace(0.0, plan.trajectory.duration, 100_000)).pose_field[:, :2]
    worst = 0.0  # the samples are at most 0.02 in apart (50 in/s at 0.3 ms)
    for drive in auto.drives:
        q = drive.path.eval(np.linspace(0.0, drive.path.length_in, 40))[:, :2]
        gaps = np.min(
            np.hypot(q[:, None, 0] - planned[None, :, 0], q[:, None, 1] - planned[None, :, 1]), axis=1
        )
        worst = max(worst, float(gaps.max()))
    assert worst < 0.05
    text = (tmp_path / "f.toml").read_text()
    assert (
        text.count('stopAndAdd: shooter.fire(3)\ntype = "wait"\nduration_s = 0.0') == 5
    )  # each volley stops
    stops = [a for a in routine.actions if type(a).__name__ == "Wait" and a.duration_s == 0.0]
    own = [d for d in auto.drives if "jumps" in d.why_stop or "setTangent" in d.why_stop]
    assert len(own) == 5 and len(stops) == 5 + len(own)  # and so does each of RoadRunner's own stops


def test_json_report_with_free_paths(tmp_path, capsys):
    status = main(["import", str(DATA / "BlueGoalPedro.java"), "--json"])
    report = json.loads(capsys.readouterr().out)
    assert status == 0 and report["library"] == "pedro"
    drives = [leg for leg in report["legs"] if leg["kind"] == "drive"]
    assert all(leg["free_path_s"] is not None for leg in drives)
    assert all(leg["free_path_s"] <= leg["ours_s"] + 1e-6 for leg in drives)
    assert report["free_path_s"] <= report["ours_s"]


def test_exit_1_when_the_footprint_hits_the_field(capsys):
    assert main(["import", str(DATA / "ClipsTheGoal.java"), "--no-free-paths"]) == 1
    assert "COLLISION: the footprint enters red_goal" in capsys.readouterr().out


def test_bad_input_is_one_line_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "loop.toml"
    assert main(["import", str(DATA / "Loop.java"), "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Loop.java, line 6" in err and "inside a loop" in err
    assert not out.exists() and list(tmp_path.iterdir()) == []
    assert main(["import", str(DATA / "RedGoalRows.kt"), "-o", str(DATA / "RedGoalRows.kt")]) == 1
    assert "this command reads" in capsys.readouterr().err
    both = tmp_path / "Both.java"
    both.write_text("class A { void r() { drive.actionBuilder(p); follower.pathBuilder(); } }")
    assert main(["import", str(both)]) == 1
    assert "--library roadrunner or pedro" in capsys.readouterr().err


def test_export_then_import_then_plan(tmp_path, capsys):
    """The README's round trip: a planned routine exported for RoadRunner and for Pedro, imported back,
    and the imported routine planned."""
    for library in ("roadrunner", "pedro"):
        java = tmp_path / f"Red{library.title()}.java"
        routine = tmp_path / f"{library}.toml"
        assert main(["export", "--format", library, "-o", str(java)]) == 0
        assert main(["import", str(java), "-o", str(routine), "--no-free-paths"]) == 0
        assert main(["plan", str(routine)]) == 0
    out = capsys.readouterr().out
    assert out.count("30 s check: fits") == 2


def test_a_robot_file_replaces_the_files_limits(capsys):
    repo = Path(__file__).resolve().parents[1]
    robot = [
        "--robot",
        str(repo / "problems/robots/basebot.toml"),
        "--robot",
        str(repo / "problems/robots/fast_drive.toml"),
    ]
    assert main(["import", str(DATA / "RedGoalFifteen.java"), "--no-free-paths", "--json", *robot]) == 0
    fast = json.loads(capsys.readouterr().out)
    assert main(["import", str(DATA / "RedGoalFifteen.java"), "--no-free-paths", "--json"]) == 1
    tuned = json.loads(capsys.readouterr().out)
    assert fast["limits"] == ["the robot file's"] and fast["fits_in_time"] and not tuned["fits_in_time"]
    assert fast["ours_s"] < tuned["ours_s"] - 1.0
    print(
        f"\nRedGoalFifteen.java: {tuned['ours_s']:.2f} s on the BaseBot, {fast['ours_s']:.2f} s on "
        "fast_drive.toml"
    )
