"""DriveLog from FlightRecorder logs with the quickstart's channels, and from the drive CSV."""

import math
import re
from pathlib import Path

import numpy as np
import pytest
from rrlog_writer import (
    MECANUM_COMMAND,
    POSE,
    POSITION_VELOCITY_RAW,
    TWO_DEAD_WHEEL_INPUTS,
    RRLogWriter,
    quickstart_log,
)

from basebot_plan.drive.drive_log import drive_log_from_flight_log, read_drive_csv
from basebot_plan.drive.flight_recorder import read_flight_recorder_log
from basebot_plan.drive.replay import ReplayDrive
from basebot_plan.errors import LogFormatError, ParameterError

DATA = Path(__file__).parent / "data"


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


CSV_HEADER = "time_s,fl_power,bl_power,br_power,fr_power,battery_volts,par_ticks,perp_ticks,heading_rad"


def _quickstart_with(channel: str, index: int, **fields) -> bytes:
    """quickstart_log(n=5) with ``fields`` of message ``index`` of ``channel`` replaced."""
    log = read_flight_recorder_log(quickstart_log(n=5))
    schemas = {"TWO_DEAD_WHEEL_INPUTS": TWO_DEAD_WHEEL_INPUTS, "MECANUM_COMMAND": MECANUM_COMMAND}
    w = RRLogWriter(1)
    for k in range(5):  # the loop order of quickstart_log
        for name in ("TARGET_POSE", "TWO_DEAD_WHEEL_INPUTS", "ESTIMATED_POSE", "MECANUM_COMMAND"):
            message = dict(log.messages[name][k])
            if (name, k) == (channel, index):
                message.update(fields)
            w.write(name, schemas.get(name, POSE), message)
    return w.bytes()


@pytest.mark.parametrize("volts", [math.nan, 0.0, -12.0, math.inf, 4.9, 20.1, 1e300])
def test_flight_log_voltages_that_are_not_plausible_are_log_format_errors(volts):
    log = read_flight_recorder_log(_quickstart_with("MECANUM_COMMAND", 2, voltage=volts))
    with pytest.raises(
        LogFormatError,
        match=f"<bytes>: MECANUM_COMMAND message 2: field 'voltage' must be a battery voltage in "
        f"\\[5, 20\\] V, got {re.escape(str(volts))}",
    ) as info:
        drive_log_from_flight_log(log)
    assert info.value.entry_index == 2


@pytest.mark.parametrize(
    "log", [None, {"TWO_DEAD_WHEEL_INPUTS": []}, quickstart_log()], ids=["None", "dict", "bytes"]
)
def test_a_log_that_is_not_a_decoded_flight_recorder_log_is_a_parameter_error(log):
    with pytest.raises(ParameterError, match="log must be a FlightRecorderLog .*, got "):
        drive_log_from_flight_log(log)


@pytest.mark.parametrize("volts", [math.nan, 0.0, -1.0, math.inf, "12", 4.0, 21.0])
def test_a_battery_volts_argument_that_is_not_a_plausible_voltage_is_a_parameter_error(volts):
    log = read_flight_recorder_log(_quickstart_with("MECANUM_COMMAND", 0))
    log.messages.pop("MECANUM_COMMAND")
    with pytest.raises(ParameterError, match="battery_volts must be"):
        drive_log_from_flight_log(log, battery_volts=volts)
    assert drive_log_from_flight_log(log, battery_volts=11.5).battery_volts.tolist() == [11.5] * 5


# quickstart_log's stamps: loop k at 5e9 + 2e7 k ns, + 100 (inputs), + 200 (estimate), + 300 (command)
@pytest.mark.parametrize(
    ("channel", "stamp", "previous"),
    [
        ("TWO_DEAD_WHEEL_INPUTS", 5_020_000_000, 5_040_000_100),
        ("TWO_DEAD_WHEEL_INPUTS", 5_040_000_100, 5_040_000_100),  # sensor times must increase
        ("MECANUM_COMMAND", 5_000_000_000, 5_040_000_300),
        ("ESTIMATED_POSE", 5_040_000_199, 5_040_000_200),
        ("TARGET_POSE", -1, 5_040_000_000),
    ],
)
def test_flight_log_times_that_run_backwards_are_log_format_errors(channel, stamp, previous):
    log = read_flight_recorder_log(_quickstart_with(channel, 3, timestamp=stamp))
    with pytest.raises(LogFormatError, match=f"{channel} message 3: .* got {stamp} ns after {previous} ns"):
        drive_log_from_flight_log(log)


def test_flight_log_commands_and_poses_at_one_time_are_accepted():
    # two messages of one channel at the same ns are not backwards: only sensor samples must increase
    for channel, stamp in (("MECANUM_COMMAND", 5_040_000_300), ("TARGET_POSE", 5_040_000_000)):
        log = read_flight_recorder_log(_quickstart_with(channel, 3, timestamp=stamp))
        assert len(drive_log_from_flight_log(log).time_s) == 5


def test_flight_log_fields_that_are_not_numbers_are_log_format_errors():
    w = RRLogWriter(1)
    inputs = {**TWO_DEAD_WHEEL_INPUTS, "yaw": "string"}
    sample = read_flight_recorder_log(quickstart_log(n=1)).messages["TWO_DEAD_WHEEL_INPUTS"][0]
    w.write("TWO_DEAD_WHEEL_INPUTS", inputs, {**sample, "yaw": "north"})
    with pytest.raises(LogFormatError, match="TWO_DEAD_WHEEL_INPUTS message 0: field 'yaw' must be a number"):
        drive_log_from_flight_log(read_flight_recorder_log(w.bytes()), battery_volts=12.0)


@pytest.mark.parametrize(
    ("cell", "words"),
    [
        ("nan", "finite"),
        ("0", r"a battery voltage in \[5, 20\] V, got 0"),
        ("-12", r"a battery voltage in \[5, 20\] V, got -12"),
        ("20.5", r"a battery voltage in \[5, 20\] V, got 20.5"),
        ("inf", "finite"),
    ],
)
def test_csv_battery_voltages_that_are_not_finite_and_plausible_name_line_column_and_value(
    tmp_path, cell, words
):
    bad = tmp_path / "volts.csv"
    bad.write_text(f"# a comment\n{CSV_HEADER}\n0,0,0,0,0,12,0,0,0\n0.02,0,0,0,0,{cell},0,0,0\n")
    with pytest.raises(
        LogFormatError, match=f"volts.csv, line 4: column 'battery_volts' must .*{words}"
    ) as info:
        read_drive_csv(bad)
    assert info.value.offset == 4 and cell in str(info.value)


def test_csv_times_that_run_backwards_name_the_line_and_values(tmp_path):
    bad = tmp_path / "back.csv"
    bad.write_text(f"{CSV_HEADER}\n0,0,0,0,0,12,0,0,0\n0.04,0,0,0,0,12,0,0,0\n0.02,0,0,0,0,12,0,0,0\n")
    with pytest.raises(LogFormatError, match="back.csv, line 4: time_s must increase, got 0.02 after 0.04"):
        read_drive_csv(bad)


@pytest.mark.parametrize(
    ("header", "column", "cells"),
    [
        (f"{CSV_HEADER},time_s", "time_s", "[1, 10]"),
        (f"{CSV_HEADER},heading_rate_rad_per_s,heading_rate_rad_per_s", "heading_rate_rad_per_s", "[10, 11]"),
    ],
)
def test_csv_with_a_column_twice_is_a_log_format_error(tmp_path, header, column, cells):
    bad = tmp_path / "twice.csv"
    extra = header.count(",") - CSV_HEADER.count(",")
    row = "0,0,0,0,0,12,0,0,0" + ",0" * extra
    bad.write_text(f"{header}\n{row}\n{row.replace('0', '1', 1)}\n")
    with pytest.raises(
        LogFormatError, match=f"line 1: column '{column}' appears 2 times \\(cells \\{cells}"
    ) as info:
        read_drive_csv(bad)
    assert info.value.offset == 1


def test_csv_cells_that_are_not_numbers_name_the_column(tmp_path):
    bad = tmp_path / "cell.csv"
    bad.write_text(f"{CSV_HEADER}\n0,0,0,0,0,12,0,0,0\n0.02,0,0,x,0,12,0,0,0\n")
    with pytest.raises(LogFormatError, match="cell.csv, line 3: column 'br_power' must be a number, got 'x'"):
        read_drive_csv(bad)


def test_csv_that_is_not_utf8_names_the_file_line_and_byte_offset(tmp_path):
    bad = tmp_path / "latin1.csv"
    text = f"# café\n{CSV_HEADER}\n0,0,0,0,0,12,0,0,0\n0.02,0,0,0,0,12,0,0,0\n"
    bad.write_bytes(text.encode("latin-1"))  # é is the single byte 0xe9: not UTF-8
    with pytest.raises(
        LogFormatError, match="latin1.csv, line 1: CSV is not UTF-8 text: byte 0xe9 at byte offset 5"
    ):
        read_drive_csv(bad)
    bad.write_bytes(text.encode("utf-8").replace(b"0.02", b"\xff.02"))
    offset = text.encode("utf-8").index(b"0.02")
    with pytest.raises(
        LogFormatError, match=f"line 4: CSV is not UTF-8 text: byte 0xff at byte offset {offset}"
    ) as info:
        read_drive_csv(bad)
    assert info.value.offset == 4


@pytest.mark.parametrize("path", [5, None, [DATA / "sim_follow.csv"], b"sim_follow.csv"])
def test_csv_path_that_is_not_a_path_is_a_parameter_error(path):
    with pytest.raises(
        ParameterError, match=f"path must be a str or an os.PathLike.*got .*\\({type(path).__name__}\\)"
    ):
        read_drive_csv(path)


def test_csv_missing_or_a_folder_is_a_log_format_error(tmp_path):
    assert len(read_drive_csv(str(DATA / "sim_follow.csv")).time_s) > 2
    for bad, reason in ((tmp_path / "missing.csv", "No such file"), (tmp_path, "directory")):
        with pytest.raises(LogFormatError, match=f"{re.escape(str(bad))}: cannot read CSV: .*{reason}"):
            read_drive_csv(bad)
