"""Tests of basebot_plan.outputs.table: round trips in both formats, independent oracles for the
powers and the flywheel column, bad files, and atomic writes."""

import dataclasses
import hashlib
import json
import math
import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import basebot_plan
from basebot_plan.errors import LogFormatError, ParameterError
from basebot_plan.motion.moves import turn
from basebot_plan.motion.timing import plan_path
from basebot_plan.motion.trajectory import Trajectory
from basebot_plan.outputs import table as et
from basebot_plan.params import RobotParams
from basebot_plan.robot.feedforward import MotorFeedforward
from basebot_plan.robot.kinematics import MecanumKinematics
from basebot_plan.routines.planner import plan_routine
from basebot_plan.routines.routine_file import load_routine

FORMATS = ("csv", "json")


@pytest.fixture(scope="module")
def routine_plan():
    return plan_routine(load_routine())


@pytest.fixture(scope="module")
def leg():
    return plan_path(np.array([[-40.0, -40.0, 0.0], [0.0, 0.0, 1.0], [40.0, -30.0, 0.5]]))


@pytest.fixture(scope="module")
def spin():
    return turn(np.array([10.0, -20.0, 0.3]), 2.5)


def _assert_same(table, expected):
    assert table.header == expected.header
    assert table.events == expected.events
    assert list(table.columns) == list(et.COLUMNS)
    for name in et.COLUMNS:
        np.testing.assert_allclose(table[name], expected[name], rtol=0.0, atol=1e-9, err_msg=name)
    assert table["activity"].dtype.kind == "i"


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("which", ["routine_plan", "leg", "spin"])
def test_round_trip(tmp_path, request, which, fmt):
    source = request.getfixturevalue(which)
    path = et.export_table(source, tmp_path / f"table.{fmt}")
    assert path == tmp_path / f"table.{fmt}"
    _assert_same(et.read_table(path), et.sample_table(source))


@given(
    end=st.tuples(st.floats(-50, 50), st.floats(-50, 50), st.floats(-3, 3)),
    period_s=st.floats(1e-3, 1.0),
    fmt=st.sampled_from(FORMATS),
)
def test_round_trip_random_moves(tmp_path_factory, end, period_s, fmt):
    start = np.array([0.0, 0.0, 0.0])
    if math.hypot(*end[:2]) < 12.0:
        traj = turn(start, end[2])
    else:
        traj = plan_path(np.array([start, end]))
    path = et.export_table(traj, tmp_path_factory.mktemp("t") / f"t.{fmt}", period_s=period_s)
    table = et.read_table(path)
    _assert_same(table, et.sample_table(traj, period_s=period_s))
    t = table["t_s"]
    assert t[0] == 0.0 and t[-1] == traj.duration
    np.testing.assert_allclose(np.diff(t)[:-1], period_s, rtol=1e-9, atol=1e-12)
    assert 0.0 < t[-1] - t[-2] <= period_s * (1.0 + 1e-9) if t.size > 1 else True


def test_columns_match_the_trajectory_and_independent_feedforward(leg):
    table = et.sample_table(leg)
    sample = leg.sample(table["t_s"])
    robot = leg.robot
    names = ("x_in", "y_in", "heading_rad")
    np.testing.assert_array_equal(np.stack([table[n] for n in names], axis=-1), sample.pose_field)
    wheels = np.stack([table[f"{w}_wheel_in_per_s"] for w in ("fl", "bl", "br", "fr")], axis=-1)
    np.testing.assert_allclose(wheels, sample.wheel_speeds, atol=1e-12)
    acc_robot = np.stack(
        [table[n] for n in ("ax_robot_in_per_s2", "ay_robot_in_per_s2", "alpha_robot_rad_per_s2")], -1
    )
    wheel_acc = MecanumKinematics.from_drive(robot.drive).inverse(acc_robot)
    expected = MotorFeedforward.from_params(robot).powers(sample.wheel_speeds, wheel_acc, 12.0).unclipped
    powers = np.stack([table[f"{w}_power"] for w in ("fl", "bl", "br", "fr")], axis=-1)
    np.testing.assert_allclose(powers, expected, atol=1e-12)
    assert np.all(table["flywheel_ticks_per_s"] == 0.0) and np.all(table["activity"] == 0)
    assert table.events == () and table.header["field"] is None and table.header["source"] == "Trajectory"


def test_flywheel_and_activity_follow_the_timeline(routine_plan):
    table = et.sample_table(routine_plan)
    t, fly, activity = table["t_s"], table["flywheel_ticks_per_s"], table["activity"]
    assert routine_plan.shots
    first_start = routine_plan.timeline[routine_plan.shots[0].index].start_s
    assert np.all(fly[t < first_start] == 0.0)
    for shot in routine_plan.shots:
        entry = routine_plan.timeline[shot.index]
        offset = entry.start_s
        for part in entry.parts:
            if part.what == "feed":
                feeding = (t >= offset) & (t < offset + part.duration_s)
                assert feeding.any()
                assert np.all(fly[feeding] == shot.ticks_per_s)
                assert np.all(activity[feeding] == 1)
                starts = [
                    e.t_s for e in table.events if e.kind == "shoot_start" and e.action_index == shot.index
                ]
                assert starts == [pytest.approx(offset, abs=1e-9)]
            offset += part.duration_s
        # each artifact's release is an event, inside its feed slot (the robot feeds there, stopped or not)
        releases = [e.t_s for e in table.events if e.kind == "release" and e.action_index == shot.index]
        assert releases == list(shot.release_s) and len(releases) == shot.balls
        at = np.searchsorted(t, releases)
        assert np.all(activity[np.clip(at, 0, t.size - 1)] == 1)
    intakes = [e for e in table.events if e.kind.startswith("intake")]
    assert len(intakes) == 2 * sum(p.what == "intake" for e in routine_plan.timeline for p in e.parts) > 0
    for start, end in zip(intakes[::2], intakes[1::2], strict=True):
        assert np.all(activity[(t >= start.t_s) & (t < end.t_s)] == 2)
    assert sorted(e.t_s for e in table.events) == [e.t_s for e in table.events]


def test_header(routine_plan):
    header = et.sample_table(routine_plan).header
    robot = routine_plan.trajectory.robot
    assert header["basebot_plan_version"] == basebot_plan.__version__
    assert header["field"] == routine_plan.field.name
    assert set(header["units"]) == set(et.COLUMNS)
    assert header["robot"]["feedforward"]["nominal_battery_volts"] == 12.0
    canonical = json.dumps(dataclasses.asdict(robot), sort_keys=True, separators=(",", ":"))
    assert header["robot_sha256"] == hashlib.sha256(canonical.encode()).hexdigest()
    assert et.sample_table(routine_plan, field_name="practice").header["field"] == "practice"


def test_csv_layout(tmp_path, spin):
    path = et.export_table(spin, tmp_path / "t.csv")
    lines = path.read_text().splitlines()
    block = [line for line in lines if line.startswith("# ")]
    assert lines[: len(block)] == block
    assert lines[len(block)] == ",".join(et.COLUMNS)
    assert "x_in" in et.COLUMNS and "fl_wheel_in_per_s" in et.COLUMNS and "fl_power" in et.COLUMNS
    assert len(lines) == len(block) + 1 + et.sample_table(spin).n_samples


def test_format_argument_overrides_the_suffix(tmp_path, spin):
    path = et.export_table(spin, tmp_path / "t.txt", format="json")
    assert json.loads(path.read_text())["header"]["source"] == "Trajectory"
    _assert_same(et.read_table(path, format="json"), et.sample_table(spin))


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"period_s": 0.0}, "period_s"),
        ({"period_s": 2.0}, "period_s"),
        ({"period_s": math.nan}, "period_s"),
        ({"robot": "basebot"}, "robot"),
        ({"field_name": 3}, "field_name"),
        ({"format": "xlsx"}, "format"),
    ],
)
def test_bad_arguments(tmp_path, spin, kwargs, match):
    with pytest.raises(ParameterError, match=match):
        et.export_table(spin, tmp_path / "t.csv", **kwargs)
    assert list(tmp_path.iterdir()) == []


def test_bad_paths_and_sources(tmp_path, spin):
    with pytest.raises(ParameterError, match="suffix"):
        et.export_table(spin, tmp_path / "t.xlsx")
    with pytest.raises(ParameterError, match="suffix"):
        et.read_table(tmp_path / "t.xlsx")
    with pytest.raises(ParameterError, match="folder"):
        et.export_table(spin, tmp_path / "missing" / "t.csv")
    with pytest.raises(ParameterError, match="plan_or_trajectory"):
        et.export_table("plan", tmp_path / "t.csv")
    with pytest.raises(ParameterError, match="path"):
        et.export_table(spin, 3)
    with pytest.raises(ParameterError, match="rows"):
        et.sample_table(Trajectory.hold(np.zeros(3), 3600.0), period_s=1e-3)
    with pytest.raises(LogFormatError, match="t.csv"):
        et.read_table(tmp_path / "t.csv")


def _csv_lines(tmp_path, traj):
    path = et.export_table(traj, tmp_path / "t.csv")
    lines = path.read_text().split("\n")
    names_at = next(i for i, line in enumerate(lines) if not line.startswith("#"))
    return path, lines, names_at


@pytest.mark.parametrize(
    "edit, match",
    [
        (lambda lines, k: lines.__setitem__(k, lines[k].replace("x_in,", "")), "missing \\['x_in'\\]"),
        (lambda lines, k: lines.__setitem__(k, lines[k] + ",extra"), "extra \\['extra'\\]"),
        (
            lambda lines, k: lines.__setitem__(k + 3, "abc," + lines[k + 3].split(",", 1)[1]),
            "not a number: 'abc'",
        ),
        (lambda lines, k: lines.__setitem__(k + 3, "nan," + lines[k + 3].split(",", 1)[1]), "not finite"),
        (lambda lines, k: lines.__setitem__(k + 2, lines[k + 2] + ",1"), "cells"),
        (lambda lines, k: lines.__delitem__(k + 2), "values, the header says"),
        (lambda lines, k: lines.__setitem__(0, "# ["), "not JSON"),
        (lambda lines, k: lines.__setitem__(k + 2, lines[k + 2].rsplit(",", 1)[0] + ",7"), "activity"),
        (lambda lines, k: lines.__delitem__(slice(k + 1, None)), "the header says"),
        (lambda lines, k: lines.__delitem__(slice(k, None)), "no row of column names"),
    ],
)
def test_bad_csv(tmp_path, spin, edit, match):
    path, lines, names_at = _csv_lines(tmp_path, spin)
    edit(lines, names_at)
    path.write_text("\n".join(lines))
    with pytest.raises(LogFormatError, match=match) as info:
        et.read_table(path)
    assert str(path) in str(info.value)


@pytest.mark.parametrize(
    "edit, match",
    [
        (lambda doc: doc["columns"].pop("y_in"), "missing \\['y_in'\\]"),
        (lambda doc: doc["columns"].update(z=[]), "extra \\['z'\\]"),
        (lambda doc: doc["columns"]["x_in"].__setitem__(1, "1.0"), "not a number"),
        (lambda doc: doc["columns"]["x_in"].__setitem__(1, math.nan), "not a finite number"),
        (lambda doc: doc["columns"]["x_in"].pop(), "the header says"),
        (lambda doc: doc.pop("events"), "keys"),
        (lambda doc: doc["header"].update(format_version=99), "format_version"),
        (lambda doc: doc["events"].append({"t_s": 0.0, "kind": "jump"}), "events\\[0\\]"),
        (lambda doc: doc["columns"].update(t_s=[0.0] * len(doc["columns"]["t_s"])), "does not increase"),
    ],
)
def test_bad_json(tmp_path, spin, edit, match):
    path = et.export_table(spin, tmp_path / "t.json")
    doc = json.loads(path.read_text())
    edit(doc)
    path.write_text(json.dumps(doc))
    with pytest.raises(LogFormatError, match=match) as info:
        et.read_table(path)
    assert str(path) in str(info.value)


def test_not_utf8_or_not_json(tmp_path):
    (tmp_path / "a.json").write_bytes(b"\xff{}")
    with pytest.raises(LogFormatError, match="UTF-8"):
        et.read_table(tmp_path / "a.json")
    (tmp_path / "b.json").write_text("[1, 2]")
    with pytest.raises(LogFormatError, match="b.json"):
        et.read_table(tmp_path / "b.json")


@pytest.mark.parametrize("fmt, target", [("json", "dump"), ("csv", "dumps")])
def test_interrupted_write_leaves_nothing(tmp_path, monkeypatch, spin, fmt, target):
    def boom(*args, **kwargs):
        raise KeyboardInterrupt("interrupted")

    table = et.sample_table(spin)  # the header is built before the patch
    monkeypatch.setattr(et, "sample_table", lambda *a, **k: table)
    monkeypatch.setattr(et.json, target, boom)
    with pytest.raises(KeyboardInterrupt):
        et.export_table(spin, tmp_path / f"t.{fmt}")
    assert list(tmp_path.iterdir()) == []


def test_interrupted_write_keeps_the_old_file(tmp_path, monkeypatch, spin):
    path = tmp_path / "t.csv"
    path.write_text("old")
    monkeypatch.setattr(et, "_write_csv", lambda handle, *a: (handle.write("half"), 1 / 0))
    with pytest.raises(ZeroDivisionError):
        et.export_table(spin, path)
    assert path.read_text() == "old" and list(tmp_path.iterdir()) == [path]


def test_written_file_has_ordinary_permissions(tmp_path, spin):
    path = et.export_table(spin, tmp_path / "t.json")
    mask = os.umask(0)
    os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~mask


def test_robot_argument_sets_wheels_and_header(spin):
    base = RobotParams()
    robot = dataclasses.replace(base, feedforward=dataclasses.replace(base.feedforward, ks_volts=0.5))
    table = et.sample_table(spin, robot=robot)
    assert table.header["robot"]["feedforward"]["ks_volts"] == 0.5
    assert table.header["robot_sha256"] != et.sample_table(spin).header["robot_sha256"]
    assert not np.allclose(table["fl_power"], et.sample_table(spin)["fl_power"])


def test_a_volley_fired_on_the_move_feeds_inside_its_pass():
    plan = plan_routine(load_routine(Path(__file__).parents[1] / "problems/routines/example_annotated.toml"))
    moving = [shot for shot in plan.shots if shot.on_the_move]
    assert moving  # its first volley is fired on the move
    table = et.sample_table(plan)
    t, activity = table["t_s"], table["activity"]
    for shot in moving:
        entry = plan.timeline[shot.index]
        pass_start = entry.start_s + sum(p.duration_s for p in entry.parts[:-1])
        assert entry.parts[-1].what == "shoot"
        mine = [
            e for e in table.events if e.action_index == shot.index and e.kind in ("shoot_start", "shoot_end")
        ]
        start, end = (e.t_s for e in mine)
        assert pass_start <= start < end <= entry.end_s + 1e-9  # the feed slots, inside the pass
        feeding = (t >= start) & (t < end)
        assert feeding.any() and np.all(activity[feeding] == 1)
        assert [e.t_s for e in table.events if e.kind == "release" and e.action_index == shot.index] == list(
            shot.release_s
        )
