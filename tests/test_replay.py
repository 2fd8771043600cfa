"""FlightRecorder logs built byte by byte (tests/rrlog_writer.py), the drive CSV, ReplayDrive, replays."""

import math
import struct
from pathlib import Path

import numpy as np
import pytest
from rrlog_writer import MECANUM_COMMAND, POSE, POSITION_VELOCITY_RAW, TWO_DEAD_WHEEL_INPUTS, RRLogWriter

from basebot_plan import Drive, follow
from basebot_plan.drive.replay import (
    ArraySchema,
    EnumSchema,
    LogFormatError,
    ReplayDrive,
    StructSchema,
    drive_log_from_flight_log,
    read_drive_csv,
    read_flight_recorder_log,
    replay_localization,
)
from basebot_plan.plan.timing import plan_path

DATA = Path(__file__).parent / "data"
IN_PER_TICK = 0.002958762251124946

NESTED = {
    "name": "string",
    "flags": ("array", "boolean"),
    "grid": ("array", ("array", "int")),
    "mode": ("enum", ["IDLE", "DRIVE"]),
    "pose": {"x": "double", "n": "long"},
}
NESTED_VALUE = {
    "name": "hé",
    "flags": [True, False],
    "grid": [[1, 2], [], [-3]],
    "mode": "DRIVE",
    "pose": {"x": -1.5, "n": 2**40},
}


def test_hand_built_bytes_decode():
    # "RR", revision 1; define channel 0 "T" as long; one message 7; written out by hand from the format
    data = (
        b"RR"
        + struct.pack(">h", 1)
        + struct.pack(">ii", 0, 1)
        + b"T"
        + struct.pack(">i", 2)
        + struct.pack(">iiq", 1, 0, 7)
    )
    log = read_flight_recorder_log(data)
    assert log.revision == 1 and log.complete
    assert log.schemas == {"T": "long"} and log.messages == {"T": [7]}


# acmerobotics/road-runner-ftc RoadRunner/src/test/java/com/acmerobotics/roadrunner/ftc/LogWriterTest.kt,
# testEncoding: upstream's own expected output (copied verbatim) of its revision-0 LogWriter for
# Data(w=true, x=1, y=2L, z=3.0, s="hello", n=Nested(m=PrimitiveSchema.DOUBLE)) written three times to
# TEST_CHANNEL, then data.n once to TEST_CHANNEL2.
UPSTREAM_LOGWRITERTEST_BYTES = bytes(
    [
        82,
        82,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        12,
        84,
        69,
        83,
        84,
        95,
        67,
        72,
        65,
        78,
        78,
        69,
        76,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        6,
        0,
        0,
        0,
        1,
        110,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        1,
        0,
        0,
        0,
        1,
        109,
        0,
        0,
        0,
        6,
        0,
        0,
        0,
        5,
        0,
        0,
        0,
        3,
        73,
        78,
        84,
        0,
        0,
        0,
        4,
        76,
        79,
        78,
        71,
        0,
        0,
        0,
        6,
        68,
        79,
        85,
        66,
        76,
        69,
        0,
        0,
        0,
        6,
        83,
        84,
        82,
        73,
        78,
        71,
        0,
        0,
        0,
        7,
        66,
        79,
        79,
        76,
        69,
        65,
        78,
        0,
        0,
        0,
        1,
        115,
        0,
        0,
        0,
        4,
        0,
        0,
        0,
        1,
        119,
        0,
        0,
        0,
        5,
        0,
        0,
        0,
        1,
        120,
        0,
        0,
        0,
        1,
        0,
        0,
        0,
        1,
        121,
        0,
        0,
        0,
        2,
        0,
        0,
        0,
        1,
        122,
        0,
        0,
        0,
        3,
        0,
        0,
        0,
        1,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        2,
        0,
        0,
        0,
        5,
        104,
        101,
        108,
        108,
        111,
        1,
        0,
        0,
        0,
        1,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        2,
        64,
        8,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        1,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        2,
        0,
        0,
        0,
        5,
        104,
        101,
        108,
        108,
        111,
        1,
        0,
        0,
        0,
        1,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        2,
        64,
        8,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        1,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        2,
        0,
        0,
        0,
        5,
        104,
        101,
        108,
        108,
        111,
        1,
        0,
        0,
        0,
        1,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        2,
        64,
        8,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        13,
        84,
        69,
        83,
        84,
        95,
        67,
        72,
        65,
        78,
        78,
        69,
        76,
        50,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        1,
        0,
        0,
        0,
        1,
        109,
        0,
        0,
        0,
        6,
        0,
        0,
        0,
        5,
        0,
        0,
        0,
        3,
        73,
        78,
        84,
        0,
        0,
        0,
        4,
        76,
        79,
        78,
        71,
        0,
        0,
        0,
        6,
        68,
        79,
        85,
        66,
        76,
        69,
        0,
        0,
        0,
        6,
        83,
        84,
        82,
        73,
        78,
        71,
        0,
        0,
        0,
        7,
        66,
        79,
        79,
        76,
        69,
        65,
        78,
        0,
        0,
        0,
        1,
        0,
        0,
        0,
        1,
        0,
        0,
        0,
        2,
    ]
)


def test_upstream_revision0_writer_test_bytes_decode_and_the_test_writer_matches_them():
    log = read_flight_recorder_log(UPSTREAM_LOGWRITERTEST_BYTES)
    assert log.revision == 0 and log.complete
    primitive = EnumSchema(("INT", "LONG", "DOUBLE", "STRING", "BOOLEAN"))  # PrimitiveSchema's constants
    nested = StructSchema((("m", primitive),))
    assert log.schemas == {
        "TEST_CHANNEL": StructSchema(
            (("n", nested), ("s", "string"), ("w", "boolean"), ("x", "int"), ("y", "long"), ("z", "double"))
        ),  # TreeMap order
        "TEST_CHANNEL2": nested,
    }
    data = {"n": {"m": "DOUBLE"}, "s": "hello", "w": True, "x": 1, "y": 2, "z": 3.0}
    assert log.messages == {"TEST_CHANNEL": [data, data, data], "TEST_CHANNEL2": [{"m": "DOUBLE"}]}
    # tests/rrlog_writer.py, given the same writes, reproduces upstream's bytes exactly
    enum = ("enum", ["INT", "LONG", "DOUBLE", "STRING", "BOOLEAN"])
    schema = {"w": "boolean", "x": "int", "y": "long", "z": "double", "s": "string", "n": {"m": enum}}
    w = RRLogWriter(0)
    for _ in range(3):
        w.write("TEST_CHANNEL", schema, data)
    w.write("TEST_CHANNEL2", {"m": enum}, {"m": "DOUBLE"})
    assert w.bytes() == UPSTREAM_LOGWRITERTEST_BYTES


# One channel "C" of a class Sample(ok: Boolean, v: Array<Int>) written once as Sample(true, [5, -1]), worked
# by hand from the writers' source. Revision 0 (road-runner-ftc LogFile.kt): LogWriter("C", obj);
# schemaOfClass gives StructSchema(TreeMap{ok: BOOLEAN, v: ArraySchema(INT)}). Revision 1 (ftc-dashboard
# log/LogWriter.kt, LogSchemas.kt): the same fields as ReflectedClassSchema{ok: BooleanSchema,
# v: ArraySchema(IntSchema)} (tags from EntrySchema.Registry).
HAND_DEFINITION = (
    "00000000"  # putInt(0): schema (channel definition) entry
    "00000001"
    "43"  # putInt(chBytes.size = 1), put("C")
    "00000000"  # struct tag 0
    "00000002"  # putInt(fields.size = 2)
    "00000002"
    "6f6b"  # field name "ok": length 2, UTF-8 bytes
    "00000005"  #   BOOLEAN tag 5
    "00000001"
    "76"  # field name "v": length 1, UTF-8 byte
    "00000007"  #   ARRAY tag 7 ...
    "00000001"  #   ... then the element schema: INT tag 1
)
HAND_MESSAGE = (
    "00000001"  # putInt(1): message entry
    "00000000"  # putInt(index = 0): the first channel
    "01"  # ok: put(1) (true)
    "00000002"  # v: putInt(a.size = 2)
    "00000005"
    "ffffffff"  # v[0] = 5, v[1] = -1 (two's complement int32)
)
# revision 0: allocate(8 + 1 + encodedSize) with encodedSize = 8 + (4 + 2 + 4) + (4 + 1 + (8 + 4)) = 35
# (ArraySchema counts 8 + 4), i.e. 44 bytes, of which the definition above writes 40: 4 zero bytes follow.
HAND_REV0 = bytes.fromhex("52520000" + HAND_DEFINITION + "00000000" + HAND_MESSAGE)
# revision 1: "RR" + putShort(VERSION = 1); schemaSize = 8 + 10 + (4 + 1 + (4 + 4)) = 31, buffer 40 bytes,
# all written (require(!buffer.hasRemaining())): no padding.
HAND_REV1 = bytes.fromhex("52520001" + HAND_DEFINITION + HAND_MESSAGE)


@pytest.mark.parametrize(("revision", "raw"), [(0, HAND_REV0), (1, HAND_REV1)], ids=["rev0", "rev1"])
def test_hand_derived_upstream_bytes_decode_in_both_revisions(revision, raw):
    assert len(raw) == 4 + (44 if revision == 0 else 40) + 21
    log = read_flight_recorder_log(raw)
    assert log.revision == revision and log.complete
    assert log.schemas == {"C": StructSchema((("ok", "boolean"), ("v", ArraySchema("int"))))}
    assert log.messages == {"C": [{"ok": True, "v": [5, -1]}]}
    w = RRLogWriter(revision)
    w.write("C", {"ok": "boolean", "v": ("array", "int")}, {"ok": True, "v": [5, -1]})
    assert w.bytes() == raw


def test_hand_derived_bytes_need_the_right_revision():
    # revision 0's body under a revision-1 header: the 4 padding bytes read as a definition entry, and the
    # message after it as garbage; the reverse reads the message's first bytes as padding
    with pytest.raises(LogFormatError):
        read_flight_recorder_log(HAND_REV1[:4] + HAND_REV0[4:])
    with pytest.raises(LogFormatError):
        read_flight_recorder_log(HAND_REV0[:4] + HAND_REV1[4:])


def test_revision1_fields_in_declaration_order_and_raw_encoder_fields_still_give_drive_signals():
    # revision 1 does not sort struct fields; later PositionVelocityPairs carry rawPosition, rawVelocity
    inputs = {
        "timestamp": "long",
        "par": POSITION_VELOCITY_RAW,
        "perp": POSITION_VELOCITY_RAW,
        "yaw": "double",
        "pitch": "double",
        "roll": "double",
        "xRotationRate": "double",
        "yRotationRate": "double",
        "zRotationRate": "double",
    }
    w = RRLogWriter(1)
    for k in range(3):
        w.write(
            "TWO_DEAD_WHEEL_INPUTS",
            inputs,
            {
                "timestamp": k * 10_000_000,
                "par": {"position": 7 * k, "velocity": 700, "rawPosition": -7 * k, "rawVelocity": -700},
                "perp": {"position": 3, "velocity": 0, "rawPosition": 3, "rawVelocity": 0},
                "yaw": 0.5 * k,
                "pitch": 0.0,
                "roll": 0.0,
                "xRotationRate": 0.0,
                "yRotationRate": 0.0,
                "zRotationRate": 50.0,
            },
        )
    log = read_flight_recorder_log(w.bytes())
    assert [name for name, _ in log.schemas["TWO_DEAD_WHEEL_INPUTS"].fields] == list(inputs)
    d = drive_log_from_flight_log(log, battery_volts=12.0)
    assert d.time_s == pytest.approx([0.0, 0.01, 0.02])
    assert d.par_ticks.tolist() == [0, 7, 14] and d.par_vel_ticks_per_s.tolist() == [700] * 3
    assert d.heading_rad.tolist() == [0.0, 0.5, 1.0] and d.perp_ticks.tolist() == [3] * 3


@pytest.mark.parametrize("revision", [0, 1])
def test_nested_schemas_round_trip_in_both_revisions(revision):
    w = RRLogWriter(revision)
    w.write("A", NESTED, NESTED_VALUE)
    w.write("B", "double", 2.5)
    w.write("A", NESTED, {**NESTED_VALUE, "mode": "IDLE", "grid": []})
    raw = w.bytes()
    log = read_flight_recorder_log(raw)
    assert log.revision == revision
    assert log.messages["A"] == [NESTED_VALUE, {**NESTED_VALUE, "mode": "IDLE", "grid": []}]
    assert log.messages["B"] == [2.5]
    schema = log.schemas["A"]
    assert isinstance(schema, StructSchema)
    fields = dict(schema.fields)
    # revision 0 stores struct fields sorted (road-runner-ftc's TreeMap), revision 1 in the writer's order
    assert [name for name, _ in schema.fields] == (sorted(NESTED) if revision == 0 else list(NESTED))
    assert fields["grid"] == ArraySchema(ArraySchema("int"))
    assert fields["mode"] == EnumSchema(("IDLE", "DRIVE"))


def test_revision_zero_padding_is_three_arrays_times_four_bytes():
    # NESTED has 3 array schemas (flags, grid, grid's element): revision 0 adds 12 zero bytes
    r0, r1 = RRLogWriter(0), RRLogWriter(1)
    for w in (r0, r1):
        w.define("A", NESTED)
    assert len(r0.bytes()) - len(r1.bytes()) == 12
    # a revision-1 body under a revision-0 header misreads: the padding is expected and missing
    relabelled = r1.bytes()[:2] + struct.pack(">h", 0) + r1.bytes()[4:] + struct.pack(">ii", 1, 0)
    with pytest.raises(LogFormatError):
        read_flight_recorder_log(relabelled)


def quickstart_log(revision=1, n=5):
    w = RRLogWriter(revision)
    for k in range(n):
        stamp = 5_000_000_000 + k * 20_000_000
        w.write("TARGET_POSE", POSE, {"timestamp": stamp, "x": float(k), "y": 0.0, "heading": 0.0})
        w.write(
            "TWO_DEAD_WHEEL_INPUTS",
            TWO_DEAD_WHEEL_INPUTS,
            {
                "timestamp": stamp + 100,
                "par": {"position": 100 * k, "velocity": 5000},
                "perp": {"position": -k, "velocity": -50},
                "yaw": 0.01 * k,
                "pitch": 0.0,
                "roll": 0.0,
                "xRotationRate": 0.0,
                "yRotationRate": 0.0,
                "zRotationRate": 0.5,
            },
        )
        w.write("ESTIMATED_POSE", POSE, {"timestamp": stamp + 200, "x": 0.1 * k, "y": 0.0, "heading": 0.0})
        w.write(
            "MECANUM_COMMAND",
            MECANUM_COMMAND,
            {
                "timestamp": stamp + 300,
                "voltage": 12.5 - 0.1 * k,
                "leftFrontPower": 0.1,
                "leftBackPower": 0.2,
                "rightBackPower": 0.3,
                "rightFrontPower": 0.4,
            },
        )
    return w.bytes()


def test_truncated_log_says_where_and_keeps_what_came_before():
    raw = quickstart_log()
    full = read_flight_recorder_log(raw)
    cut = raw[:-10]  # inside the last MECANUM_COMMAND message
    with pytest.raises(LogFormatError, match="truncated") as info:
        read_flight_recorder_log(cut)
    err = info.value
    last_entry = len(raw) - (8 + 8 + 5 * 8)  # type, channel index, timestamp, five doubles
    assert err.offset == last_entry and str(last_entry) in str(err)
    assert err.entry_index == 4 + 4 * 5 - 1  # 4 definitions + 20 messages, the last one broken
    partial = err.partial
    assert partial.messages["TWO_DEAD_WHEEL_INPUTS"] == full.messages["TWO_DEAD_WHEEL_INPUTS"]
    assert partial.messages["MECANUM_COMMAND"] == full.messages["MECANUM_COMMAND"][:4]
    with pytest.warns(UserWarning, match="truncated"):
        lenient = read_flight_recorder_log(cut, strict=False)
    assert not lenient.complete and len(lenient.messages["MECANUM_COMMAND"]) == 4
    # the partial log still gives drive signals
    assert len(drive_log_from_flight_log(lenient).time_s) == 5


def test_corrupt_entries_and_headers_raise_log_format_error():
    raw = quickstart_log()
    with pytest.raises(LogFormatError, match="unknown entry type 9"):
        read_flight_recorder_log(raw + struct.pack(">i", 9))
    with pytest.raises(LogFormatError, match="channel index 42"):
        read_flight_recorder_log(raw + struct.pack(">ii", 1, 42))
    with pytest.raises(LogFormatError, match="magic"):
        read_flight_recorder_log(b"XX\x00\x00")
    with pytest.raises(LogFormatError, match="revision 7"):
        read_flight_recorder_log(b"RR\x00\x07")
    with pytest.raises(LogFormatError, match="schema tag 12"):
        read_flight_recorder_log(b"RR\x00\x01" + struct.pack(">ii", 0, 1) + b"T" + struct.pack(">i", 12))


def test_joined_logs_restart_channel_indices(tmp_path):
    first, second = RRLogWriter(0), RRLogWriter(1)
    first.write("A", "int", 1)
    second.write("B", "double", 2.0)  # index 0 again, in the second log
    second.write("A", "int", 3)
    path = tmp_path / "joined.log"
    path.write_bytes(first.bytes() + second.bytes())
    log = read_flight_recorder_log(path)
    assert log.messages == {"A": [1, 3], "B": [2.0]}


def test_quickstart_channels_become_drive_signals_and_replay():
    d = drive_log_from_flight_log(read_flight_recorder_log(quickstart_log(revision=0)))
    assert d.time_s == pytest.approx(0.02 * np.arange(5))
    assert d.par_ticks.tolist() == [0, 100, 200, 300, 400]
    assert d.perp_vel_ticks_per_s.tolist() == [-50] * 5
    assert d.heading_rate_rad_per_s.tolist() == [0.5] * 5
    # each sample takes the last command before it: the previous loop's (the first takes the first)
    assert d.battery_volts == pytest.approx([12.5, 12.5, 12.4, 12.3, 12.2])
    assert d.command_powers[0].tolist() == [0.1, 0.2, 0.3, 0.4]
    drive = ReplayDrive(d)
    drive.wait_until(0.05)
    r = drive.read()
    assert r.time_s == pytest.approx(0.04) and r.par_ticks == 200
    drive.write(np.array([2.0, 0.0, 0.0, -0.5]))
    times, powers = drive.written_powers
    assert powers.tolist() == [[1.0, 0.0, 0.0, -0.5]] and times.tolist() == [0.05]


def test_replay_localization_straight_line_by_hand():
    # 100 ticks per loop on the parallel wheel, no turn: x grows by 100 inPerTick per sample (§4.7)
    w = RRLogWriter(1)
    for k in range(4):
        w.write(
            "TWO_DEAD_WHEEL_INPUTS",
            TWO_DEAD_WHEEL_INPUTS,
            {
                "timestamp": k * 20_000_000,
                "par": {"position": 100 * k, "velocity": 0},
                "perp": {"position": 0, "velocity": 0},
                "yaw": 0.3,
                "pitch": 0.0,
                "roll": 0.0,
                "xRotationRate": 0.0,
                "yRotationRate": 0.0,
                "zRotationRate": 0.0,
            },
        )
    d = drive_log_from_flight_log(read_flight_recorder_log(w.bytes()), battery_volts=12.0)
    c = replay_localization(d, initial_pose_field=np.array([1.0, 2.0, 0.3]))
    step = 100 * IN_PER_TICK
    expected_x = 1.0 + step * math.cos(0.3) * np.arange(4)
    assert c.replayed_pose_field[:, 0] == pytest.approx(expected_x)
    assert math.isnan(c.max_position_difference_in)  # no ESTIMATED_POSE in this log
    with pytest.raises(LogFormatError, match="MECANUM_COMMAND"):
        drive_log_from_flight_log(read_flight_recorder_log(w.bytes()))


def test_sample_log_made_by_the_sim_replays_to_its_own_estimate():
    log = read_flight_recorder_log(DATA / "sim_follow_rev0.log")
    assert "not a real robot" in log.messages["SOURCE"][0]
    d = drive_log_from_flight_log(log)
    c = replay_localization(d)
    # the same inputs through the same localizer reproduce the estimate the run logged
    assert c.max_position_difference_in < 1e-9 and c.max_heading_difference_rad < 1e-12
    true = np.array([[m["x"], m["y"]] for m in log.messages["SIM_TRUE_POSE"]])
    assert np.hypot(*(c.replayed_pose_field[:, :2] - true).T).max() < 0.05
    assert c.max_position_error_to_target_in < 0.5  # the nominal follower's tracking (issue 5)


def test_following_a_replayed_log_reproduces_its_logged_commands(tmp_path, monkeypatch):
    # a log recorded from follow() on the sim (made afresh, so it matches today's planner); replaying its
    # sensors through follow() must write the same powers the log recorded, loop by loop
    monkeypatch.syspath_prepend(str(DATA))
    import make_samples

    make_samples.write_samples(tmp_path)
    d = drive_log_from_flight_log(read_flight_recorder_log(tmp_path / "sim_follow_rev0.log"))
    trajectory = plan_path(make_samples.FACE_GOAL)
    drive = ReplayDrive(d)
    assert isinstance(drive, Drive)
    follow(trajectory, drive)
    _, written = drive.written_powers
    n = len(d.time_s)
    assert written[:n] == pytest.approx(d.command_powers, abs=1e-9)


def test_sample_csv_reads_and_matches_the_log():
    d_csv = read_drive_csv(DATA / "sim_follow.csv")
    d_log = drive_log_from_flight_log(read_flight_recorder_log(DATA / "sim_follow_rev0.log"))
    assert d_csv.par_ticks.tolist() == d_log.par_ticks.tolist()
    assert d_csv.heading_rad == pytest.approx(d_log.heading_rad, abs=1e-9)
    assert d_csv.command_powers == pytest.approx(d_log.command_powers, abs=1e-9)
    assert ReplayDrive.from_file(DATA / "sim_follow.csv").read().battery_volts == pytest.approx(12.0)


def test_csv_errors_name_the_line(tmp_path):
    header = "time_s,fl_power,bl_power,br_power,fr_power,battery_volts,par_ticks,perp_ticks,heading_rad"
    bad = tmp_path / "bad.csv"
    bad.write_text(f"# comment\n{header}\n0,0,0,0,0,12,0,0,0\n0.02,0,0,x,0,12,0,0,0\n")
    with pytest.raises(LogFormatError, match="line 4"):
        read_drive_csv(bad)
    bad.write_text("time_s,fl_power\n0,0\n")
    with pytest.raises(LogFormatError, match="missing columns"):
        read_drive_csv(bad)
    bad.write_text(f"{header}\n0,0,0,0,0,12,0,0,0\n0,0,0,0,0,12,0,0,0\n")
    with pytest.raises(LogFormatError, match="increase"):
        read_drive_csv(bad)
    ok = tmp_path / "ok.csv"
    ok.write_text(f"{header}\n0,0,0,0,0,12,0,0,0\n0.5,0,0,0,0,12,0,0,0.25\n1.0,0,0,0,0,12,0,0,0.5\n")
    assert read_drive_csv(ok).heading_rate_rad_per_s == pytest.approx([0.5, 0.5, 0.5])  # gradient


def test_csv_rejects_an_unknown_column(tmp_path):
    # a misspelt optional column would otherwise be dropped without a word
    header = (
        "time_s,fl_power,bl_power,br_power,fr_power,battery_volts,par_ticks,perp_ticks,heading_rad,"
        "par_vel_tick_per_s"
    )
    bad = tmp_path / "typo.csv"
    bad.write_text(f"{header}\n0,0,0,0,0,12,0,0,0,0\n0.02,0,0,0,0,12,0,0,0,0\n")
    with pytest.raises(LogFormatError, match="unknown columns \\['par_vel_tick_per_s'\\]"):
        read_drive_csv(bad)
