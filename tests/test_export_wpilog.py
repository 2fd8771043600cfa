"""Tests of basebot_plan.outputs.wpilog: the file read back with wpiutil's DataLogReader against the sampled
table and the follow log (names, types, values, timestamps), the schemas, bad arguments, the missing
extra, and atomic writes."""

import json
import subprocess
import sys

import numpy as np
import pytest
import wpiutil
import wpiutil.log
import wpiutil.wpistruct
from wpimath.geometry import Pose2d

from basebot_plan.errors import ParameterError
from basebot_plan.motion.timing import plan_path
from basebot_plan.outputs import wpilog as ew
from basebot_plan.outputs.table import sample_table
from basebot_plan.routines.planner import plan_routine
from basebot_plan.routines.routine_file import load_routine

PLAN_ENTRIES = [n for n in ew.ENTRIES if n.startswith("/Plan/")]
SCHEMAS = {f"/.schema/struct:{n}" for n in ("Pose2d", "Translation2d", "Rotation2d")}


@pytest.fixture(scope="module")
def routine_plan():
    return plan_routine(load_routine())


@pytest.fixture(scope="module")
def follow_log(routine_plan):
    return routine_plan.follow()


def read_log(path):
    """``({name: type}, {name: [(t_us, value), ...]}, extra header)``; values decoded by type."""
    reader = wpiutil.log.DataLogReader(str(path))
    assert reader.isValid()
    starts, records = {}, {}
    for record in reader:
        if record.isStart():
            data = record.getStartData()
            starts[data.entry] = (data.name, data.type, data.metadata)
            records[data.name] = []
            continue
        assert not record.isControl()
        name, kind, _ = starts[record.getEntry()]
        decode = {
            "struct:Pose2d": lambda r: wpiutil.wpistruct.unpack(Pose2d, r.getRaw()),
            "double[]": lambda r: list(r.getDoubleArray()),
            "double": lambda r: r.getDouble(),
            "int64": lambda r: r.getInteger(),
            "string": lambda r: r.getString(),
            "structschema": lambda r: r.getRaw(),
        }[kind]
        records[name].append((record.getTimestamp(), decode(record)))
    types = {name: kind for name, kind, _ in starts.values()}
    metadata = {name: meta for name, _, meta in starts.values()}
    return types, records, metadata, reader.getExtraHeader()


def expected_us(t_s):
    return [max(int(round(t * 1e6)), 1) for t in t_s]


def assert_poses(records, pose_in, t_s):
    assert [t for t, _ in records] == expected_us(t_s)
    got = np.array([[p.X(), p.Y(), p.rotation().radians()] for _, p in records])
    np.testing.assert_allclose(got[:, :2], pose_in[:, :2] * 0.0254, rtol=0, atol=1e-9)
    heading_error = np.angle(np.exp(1j * (got[:, 2] - pose_in[:, 2])))
    np.testing.assert_allclose(heading_error, 0.0, rtol=0, atol=1e-9)


@pytest.fixture(scope="module")
def plan_file(routine_plan, tmp_path_factory):
    path = tmp_path_factory.mktemp("wpilog") / "plan.wpilog"
    assert ew.export_wpilog(routine_plan, path) == path
    return read_log(path)


@pytest.fixture(scope="module")
def sim_file(routine_plan, follow_log, tmp_path_factory):
    path = tmp_path_factory.mktemp("wpilog") / "sim.wpilog"
    ew.export_wpilog(routine_plan, path, period_s=0.02, follow_log=follow_log)
    return read_log(path)


def test_plan_entries_and_types(plan_file):
    types, _, metadata, _ = plan_file
    assert types == {**{n: ew.ENTRIES[n] for n in PLAN_ENTRIES}, **dict.fromkeys(SCHEMAS, "structschema")}
    for name in PLAN_ENTRIES:
        assert "unit" in json.loads(metadata[name])


def test_schema_is_wpilibs(plan_file):
    _, records, _, _ = plan_file
    ((_, schema),) = records["/.schema/struct:Pose2d"]
    assert bytes(schema) == b"Translation2d translation;Rotation2d rotation"
    ((_, rotation),) = records["/.schema/struct:Rotation2d"]
    assert bytes(rotation) == b"double value"


def test_plan_values_equal_the_table(routine_plan, plan_file):
    _, records, _, header = plan_file
    table = sample_table(routine_plan, period_s=0.01)
    t_us = expected_us(table["t_s"])
    pose_in = np.stack([table["x_in"], table["y_in"], table["heading_rad"]], axis=1)
    assert_poses(records["/Plan/Pose"], pose_in, table["t_s"])
    for name, suffix in (("/Plan/WheelSpeedsInPerS", "wheel_in_per_s"), ("/Plan/WheelPowers", "power")):
        assert [t for t, _ in records[name]] == t_us
        want = np.stack([table[f"{w}_{suffix}"] for w in ("fl", "bl", "br", "fr")], axis=1)
        np.testing.assert_array_equal(np.array([v for _, v in records[name]]), want)
    assert records["/Plan/FlywheelTicksPerS"] == list(
        zip(t_us, table["flywheel_ticks_per_s"].tolist(), strict=True)
    )
    assert records["/Plan/Activity"] == list(zip(t_us, table["activity"].tolist(), strict=True))
    events = [(max(int(round(e.t_s * 1e6)), 1), e.kind) for e in table.events]
    assert records["/Plan/Event"] == events
    assert {kind for _, kind in events} == {
        "shoot_start",
        "release",
        "shoot_end",
        "intake_start",
        "intake_end",
    }
    assert table["flywheel_ticks_per_s"].max() > 0
    assert json.loads(header)["routine"] == routine_plan.routine.name


def test_first_sample_is_written_at_one_microsecond(plan_file):
    # DataLogWriter takes timestamp 0 as "now" (the wall clock): the t = 0 sample goes at 1 us.
    _, records, _, _ = plan_file
    assert records["/Plan/Pose"][0][0] == ew.MIN_TIMESTAMP_US
    assert records["/Plan/Pose"][1][0] == 10_000


def test_sim_entries_equal_the_follow_log(routine_plan, follow_log, sim_file):
    types, records, _, _ = sim_file
    assert types == {**ew.ENTRIES, **dict.fromkeys(SCHEMAS, "structschema")}
    assert_poses(records["/Sim/TruePose"], follow_log.true_pose_field, follow_log.time_s)
    assert_poses(records["/Sim/EstimatedPose"], follow_log.estimated_pose_field, follow_log.time_s)
    table = sample_table(routine_plan, period_s=0.02)
    assert len(records["/Plan/Pose"]) == table.n_samples


def test_records_are_in_time_order(tmp_path, routine_plan, follow_log):
    path = tmp_path / "order.wpilog"
    ew.export_wpilog(routine_plan, path, follow_log=follow_log)
    stamps = [r.getTimestamp() for r in wpiutil.log.DataLogReader(str(path))]
    assert stamps == sorted(stamps)
    assert stamps[0] == ew.MIN_TIMESTAMP_US


def test_trajectory_has_no_events(tmp_path):
    trajectory = plan_path(np.array([[-40.0, -40.0, 0.0], [0.0, 0.0, 1.0], [40.0, -30.0, 4.0]]))
    path = ew.export_wpilog(trajectory, tmp_path / "leg.wpilog", period_s=0.05)
    _, records, _, header = read_log(path)
    table = sample_table(trajectory, period_s=0.05)
    pose_in = np.stack([table["x_in"], table["y_in"], table["heading_rad"]], axis=1)
    assert_poses(records["/Plan/Pose"], pose_in, table["t_s"])
    assert records["/Plan/Event"] == []
    assert json.loads(header)["source"] == "Trajectory"


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"follow_log": "log"}, "follow_log must be a FollowLog"), ({"period_s": 0.0}, "period_s")],
)
def test_bad_arguments(tmp_path, routine_plan, kwargs, match):
    with pytest.raises(ParameterError, match=match):
        ew.export_wpilog(routine_plan, tmp_path / "x.wpilog", **kwargs)
    assert list(tmp_path.iterdir()) == []


def test_bad_path_and_folder(tmp_path, routine_plan):
    with pytest.raises(ParameterError, match="path must be"):
        ew.export_wpilog(routine_plan, 3)
    with pytest.raises(ParameterError, match="does not exist"):
        ew.export_wpilog(routine_plan, tmp_path / "missing" / "x.wpilog")
    with pytest.raises(ParameterError, match="RoutinePlan or a Trajectory"):
        ew.export_wpilog("plan", tmp_path / "x.wpilog")


def test_a_folder_in_the_way_is_a_parameter_error(tmp_path, routine_plan):
    (tmp_path / "x.wpilog").mkdir()  # a folder where the file should go (permissions do not stop root)
    with pytest.raises(ParameterError, match="cannot write"):
        ew.export_wpilog(routine_plan, tmp_path / "x.wpilog")
    assert [p.name for p in tmp_path.iterdir()] == ["x.wpilog"]  # no temp file left behind


def test_missing_extra_says_what_to_install(tmp_path, routine_plan, monkeypatch):
    monkeypatch.setitem(sys.modules, "wpiutil", None)
    with pytest.raises(ParameterError, match=r"pip install basebot-plan\[wpilog\]"):
        ew.export_wpilog(routine_plan, tmp_path / "x.wpilog")
    assert list(tmp_path.iterdir()) == []


def test_import_does_not_load_wpiutil():
    code = (
        "import sys, basebot_plan.outputs.wpilog; print('wpiutil' in sys.modules, 'wpimath' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["False", "False"]


class FailingWriter:
    """A DataLogWriter that raises after some records, as a full disk or a bug would (pybind11 classes
    cannot be subclassed, so it wraps one)."""

    real = wpiutil.DataLogWriter

    def __init__(self, *args):
        self._writer = self.real(*args)
        self._calls = 0

    def __getattr__(self, name):
        return getattr(self._writer, name)

    def appendDoubleArray(self, *args):
        self._calls += 1
        if self._calls > 100:
            raise RuntimeError("disk full")
        return self._writer.appendDoubleArray(*args)


def test_a_failed_write_leaves_no_file(tmp_path, routine_plan, monkeypatch):
    target = tmp_path / "plan.wpilog"
    target.write_bytes(b"old")
    monkeypatch.setattr(wpiutil, "DataLogWriter", FailingWriter)
    with pytest.raises(RuntimeError, match="disk full"):
        ew.export_wpilog(routine_plan, target)
    assert target.read_bytes() == b"old"
    assert list(tmp_path.iterdir()) == [target]
    with pytest.raises(RuntimeError, match="disk full"):
        ew.export_wpilog(routine_plan, tmp_path / "new.wpilog")
    assert list(tmp_path.iterdir()) == [target]
