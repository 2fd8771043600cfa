"""The bad-input audit of the log and tuning-file readers: corrupt ramp logs (RoadRunner's JSON and the
documented CSV), drive logs (the drive CSV and FlightRecorder logs) and kA's flight logs are refused with
one LogFormatError naming the file, the sample (value index, line or message), the key, column or field,
the value and what was expected; never fitted or replayed, never a RecursionError, an OverflowError or
numpy's LinAlgError (with LAPACK's lines on stdout). Every corruption is refused alike in both formats."""

import dataclasses
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from rrlog_writer import MECANUM_COMMAND, POSE, TWO_DEAD_WHEEL_INPUTS, RRLogWriter, quickstart_log
from test_tune_data import forward_ramp_json, write_json

from basebot_plan.drive.drive_log import (
    MAX_ENCODER_SPEED_TICKS_PER_S,
    drive_log_from_flight_log,
    read_drive_csv,
)
from basebot_plan.drive.flight_recorder import read_flight_recorder_log
from basebot_plan.drive.replay import ReplayDrive
from basebot_plan.errors import LogFormatError, ParameterError
from basebot_plan.params import FeedforwardParams
from basebot_plan.tune.angular import fit_angular
from basebot_plan.tune.data import MAX_JSON_DEPTH, MAX_RAMP_LOG_BYTES, read_ramp_log
from basebot_plan.tune.forward import fit_forward
from basebot_plan.tune.ka import fit_feedforward_flight_log, fit_ka_step
from basebot_plan.tune.lateral import fit_lateral
from basebot_plan.tune.limelight import read_limelight_csv

DATA = Path(__file__).parent / "data"
K = 100  # the sample a corruption starts at
INT32 = 2**31


# --- ramp logs: one set of signals, written as RoadRunner's JSON and as the CSV ---------------------


def forward_signals():
    """The simulator's forward ramp (tests/data/sim-forward-ramp.json) as columns on the voltage's stamps."""
    root = json.loads((DATA / "sim-forward-ramp.json").read_text())
    return {
        "t": np.array(root["voltages"]["times"]),
        "power": np.array(root["powers"][0]["values"]),
        "volts": np.array(root["voltages"]["values"]),
        "pos": np.array(root["forwardEncPositions"][0]["values"]),
        "vel": np.array(root["forwardEncVels"][0]["values"]),
    }


def write_ramp(tmp_path, fmt, s):
    """The signals ``s`` as a ramp log file of format ``fmt`` ("json" or "csv")."""
    if fmt == "json":
        root = forward_ramp_json(s["t"], s["power"], s["volts"], [s["pos"]], [s["vel"]])
        return write_json(tmp_path / "1734000000000.json", root)
    header = "t_s,power,voltage,forward0_pos_ticks,forward0_vel_ticks_per_s"
    rows = zip(s["t"], s["power"], s["volts"], s["pos"], s["vel"], strict=True)
    path = tmp_path / "ramp.csv"
    path.write_text(header + "\n" + "".join(",".join(repr(float(c)) for c in r) + "\n" for r in rows))
    return path


def _set(name, k, value):
    def change(s):
        s[name][k] = value

    return change


def _wrap_int32(s):
    """The position counts up to 2^31 - 1 at sample K, then wraps to -2^31 (a Java int's overflow)."""
    pos = s["pos"] + (INT32 - 1 - s["pos"][K])
    s["pos"] = (pos + INT32) % 2**32 - INT32


def _scale_times(factor):
    def change(s):
        s["t"] = s["t"] * factor

    return change


def _jump_2_32(s):
    s["pos"][K:] -= 2**32


# (corruption, its id, JSON's message, the CSV's message); the CSV's sample i is on line i + 2
RAMP_CORRUPTIONS = [
    (
        _jump_2_32,
        "position-jumps-2^32",
        rf"key 'forwardEncPositions\[0\].values': value {K} is -42949\d+\.0, expected an encoder position "
        r"within \+-2\^31 ticks",
        rf"column 'forward0_pos_ticks', line {K + 2}: '-42949\d+\.0' is not an encoder position within",
    ),
    (
        _wrap_int32,
        "int32-wrap",
        rf"key 'forwardEncPositions\[0\].values', value {K + 1}: -2147483\d+\.0 ticks, -42949\d+\.0 from the "
        r"previous sample .* s earlier; expected at most .* ticks \(2e\+06 ticks/s",
        rf"column 'forward0_pos_ticks', line {K + 3}: -2147483\d+\.0 ticks, -42949\d+\.0 from the previous",
    ),
    (
        _set("power", K, 1.5),
        "power-above-1",
        rf"key 'powers0.values': value {K} is 1.5, expected a motor power in \[-1, 1\]",
        rf"column 'power', line {K + 2}: '1.5' is not a motor power in \[-1, 1\]",
    ),
    (
        _set("power", K, -1.01),
        "power-below-minus-1",
        rf"key 'powers0.values': value {K} is -1.01, expected a motor power",
        rf"column 'power', line {K + 2}: '-1.01' is not a motor power",
    ),
    (
        _set("volts", K, 1e300),
        "battery-1e300",
        rf"key 'voltages.values': value {K} is 1e\+300, expected a battery voltage in \[5, 20\] V",
        rf"column 'voltage', line {K + 2}: '1e\+300' is not a battery voltage in \[5, 20\] V",
    ),
    (
        _set("volts", K, 0.0),
        "battery-0",
        rf"key 'voltages.values': value {K} is 0.0, expected a battery voltage",
        rf"column 'voltage', line {K + 2}: '0.0' is not a battery voltage",
    ),
    (
        _set("pos", K, 1e300),
        "ticks-1e300",
        rf"key 'forwardEncPositions\[0\].values': value {K} is 1e\+300, expected an encoder position",
        rf"column 'forward0_pos_ticks', line {K + 2}: '1e\+300' is not an encoder position",
    ),
    (
        _set("vel", K, 1e300),
        "velocity-1e300",
        rf"key 'forwardEncVels\[0\].values': value {K} is 1e\+300, expected an encoder velocity within "
        r"\+-2e\+06 ticks/s",
        rf"column 'forward0_vel_ticks_per_s', line {K + 2}: '1e\+300' is not an encoder velocity",
    ),
    (
        _scale_times(1e300),
        "times-x1e300",
        r"key 'powers0.times': value 0 is .*e\+298, expected a time within \+-1e\+10 s",
        r"column 't_s', line 2: '.*e\+298' is not a time within \+-1e\+10 s",
    ),
    (
        _scale_times(1e6),
        "times-x1e6-span-weeks",
        r"key 'voltages.times': sample \d+ at .* s after .* s; expected a time within 86400 s \(a day\)",
        r"column 't_s': sample \d+ at .* s after .* s; expected a time within 86400 s \(a day\)",
    ),
    (
        _scale_times(1e-9),
        "times-x1e-9-too-fast",
        r"key 'forwardEncPositions\[0\].values', value \d+: .* ticks, .* from the previous sample .* s",
        r"column 'forward0_pos_ticks', line \d+: .* ticks, .* from the previous sample",
    ),
]


@pytest.mark.parametrize("fmt", ["json", "csv"])
@pytest.mark.parametrize(
    ("corrupt", "json_match", "csv_match"),
    [pytest.param(c, j, v, id=name) for c, name, j, v in RAMP_CORRUPTIONS],
)
def test_corrupt_ramp_logs_are_refused_alike_in_both_formats(tmp_path, fmt, corrupt, json_match, csv_match):
    signals = forward_signals()
    assert read_ramp_log(write_ramp(tmp_path, fmt, signals)).t_s.size > K + 2  # the bounds pass it as it is
    corrupt(signals)
    path = write_ramp(tmp_path, fmt, signals)
    with pytest.raises(
        LogFormatError, match=re.escape(str(path)) + ".*" + (json_match, csv_match)[fmt == "csv"]
    ):
        read_ramp_log(path)
    # what the CLI's tune forward / tune kA run: refused the same way, before any fit
    with pytest.raises(LogFormatError):
        fit_ka_step(path)


def test_an_int32_wrap_in_an_angular_ramp_is_refused_not_fitted(tmp_path):
    # tune angular fitted it: the par wheel counts down to -2^31 and wraps to 2^31 - 1
    root = json.loads((DATA / "sim-angular-ramp.json").read_text())
    values = np.array(root["parEncPositions"][0]["values"])
    assert np.all(np.diff(values[K:]) <= 0.0) and values[K + 1] < values[K]
    values = (values - INT32 - values[K] + INT32) % 2**32 - INT32
    root["parEncPositions"][0]["values"] = values.tolist()
    path = write_json(tmp_path / "angular.json", root)
    with pytest.raises(
        LogFormatError,
        match=rf"angular.json: key 'parEncPositions\[0\].values', value {K + 1}: .* ticks, .* from the",
    ):
        read_ramp_log(path)


# --- JSON ramp logs: nesting, size, numbers Python cannot hold ------------------------------------


def _sample_json():
    return json.loads((DATA / "sim-forward-ramp.json").read_text())


def test_deeply_nested_json_is_one_log_format_error_not_a_recursion_error(tmp_path):
    path = tmp_path / "deep.json"
    path.write_text('{"type": "MECANUM",\n "powers": ' + "[" * 100_000 + "]" * 100_000 + "}")
    with pytest.raises(
        LogFormatError,
        match=rf"deep.json, line 2: ramp log nests arrays and objects more than {MAX_JSON_DEPTH} deep",
    ) as info:
        read_ramp_log(path)
    assert info.value.offset == 2
    path.write_text("[" * 10_000_000)  # 10 MB of brackets: refused in a moment, not parsed
    with pytest.raises(LogFormatError, match="line 1: ramp log nests"):
        read_ramp_log(path)


def test_nesting_is_counted_outside_strings_up_to_the_bound(tmp_path):
    root = _sample_json()
    root["note"] = '[[[{{{ "quoted" \\ ' * 100  # brackets in a string are text, not nesting
    depth = MAX_JSON_DEPTH - 1  # under the root object
    root["extra"] = json.loads("[" * depth + "]" * depth)
    assert read_ramp_log(write_json(tmp_path / "ok.json", root)).t_s.size > 100
    root["extra"] = [root["extra"]]
    with pytest.raises(LogFormatError, match=f"more than {MAX_JSON_DEPTH} deep"):
        read_ramp_log(write_json(tmp_path / "deep.json", root))


@pytest.mark.parametrize("name", ["huge.json", "huge.csv"])
def test_a_ramp_log_larger_than_the_bound_is_refused_without_reading_it_whole(tmp_path, name):
    path = tmp_path / name
    with path.open("wb") as handle:  # sparse: no disk is used
        handle.truncate(4 * MAX_RAMP_LOG_BYTES)
    with pytest.raises(LogFormatError, match=f"{name}: ramp log is larger than {MAX_RAMP_LOG_BYTES} bytes"):
        read_ramp_log(path)


def test_integers_too_large_for_a_float_or_for_python_are_log_format_errors(tmp_path):
    text = json.dumps(_sample_json())
    root = _sample_json()
    root["voltages"]["values"][3] = 10**400
    with pytest.raises(
        LogFormatError,
        match=r"big.json: key 'voltages.values': value 3 is an integer of 1329 bits, expected a",
    ):
        read_ramp_log(write_json(tmp_path / "big.json", root))
    path = tmp_path / "long.json"
    path.write_text(text.replace('"values": [', '"values": [' + "7" * 5000 + ", ", 1))
    with pytest.raises(
        LogFormatError, match=r"long.json, line 1: ramp log holds an integer of more than 4300"
    ):
        read_ramp_log(path)


@pytest.mark.parametrize("reader", [read_ramp_log, read_drive_csv, read_limelight_csv])
def test_a_csv_cell_longer_than_the_csv_module_reads_is_a_log_format_error(tmp_path, reader):
    # the csv module's field_size_limit (131072 characters) raised _csv.Error
    path = tmp_path / "long.csv"
    path.write_text("t_s," + "x" * 200_000 + "\n0,1\n")
    with pytest.raises(
        LogFormatError, match="long.csv, line 1: not a CSV row: field larger than field limit"
    ):
        reader(path)


# --- fits: no LinAlgError, no LAPACK lines ------------------------------------------------------


def test_a_window_too_short_for_float_arithmetic_never_reaches_lapack(capfd):
    # t + 1e-300 == t: every window was empty, its rows NaN, and lstsq printed DLASCL errors and raised
    forward = read_ramp_log(DATA / "sim-forward-ramp.json")
    fit = fit_forward(forward, window_s=1e-300)
    assert fit.three_term is None and "0 windows" in fit.three_term_reason
    ff = FeedforwardParams()
    with pytest.raises(ParameterError, match="0 windows of 1e-300 s"):
        fit_lateral(read_ramp_log(DATA / "sim-lateral-ramp.json"), ff, in_per_tick=0.003, window_s=1e-300)
    with pytest.raises(ParameterError, match="0 windows of 1e-300 s"):
        fit_angular(read_ramp_log(DATA / "sim-angular-ramp.json"), ff, in_per_tick=0.003, window_s=1e-300)
    out, err = capfd.readouterr()
    assert "DLASCL" not in out + err and "RuntimeWarning" not in err


def test_a_ramp_log_made_in_code_with_a_nan_position_is_a_parameter_error_not_lapack_noise(capfd):
    # a NaN position made every window's row NaN: LAPACK's DLASCL lines on stdout, then LinAlgError
    log = read_ramp_log(DATA / "sim-forward-ramp.json")
    enc = log.encoders[0]
    pos = enc.pos_ticks.copy()
    pos[K] = math.nan
    with pytest.raises(
        ParameterError, match=rf"EncoderTrack.pos_ticks must be finite, got nan at index \({K},\)"
    ):
        fit_forward(dataclasses.replace(log, encoders=(dataclasses.replace(enc, pos_ticks=pos),)))
    out, err = capfd.readouterr()
    assert "DLASCL" not in out + err


# --- drive logs: the drive CSV and the FlightRecorder log -------------------------------------------

CSV_COLUMNS = (
    "time_s,fl_power,bl_power,br_power,fr_power,battery_volts,par_ticks,perp_ticks,heading_rad,"
    "heading_rate_rad_per_s,par_vel_ticks_per_s,perp_vel_ticks_per_s"
).split(",")


def drive_csv(tmp_path, row=3, **cells):
    """Five 50 Hz loops in the drive CSV (the quickstart log's values), ``cells`` replaced in ``row``
    (0-based; on line row + 3, after a comment and the header)."""
    rows = []
    for k in range(5):
        values = dict(
            zip(
                CSV_COLUMNS,
                [0.02 * k, 0.1, 0.2, 0.3, 0.4, 12.5, 100 * k, -k, 0.01 * k, 0.5, 5000, -50],
                strict=True,
            )
        )
        if k == row:
            values.update(cells)
        rows.append(",".join(str(values[c]) for c in CSV_COLUMNS))
    path = tmp_path / "run.csv"
    path.write_text("# a team's own log\n" + ",".join(CSV_COLUMNS) + "\n" + "\n".join(rows) + "\n")
    return path


def flight_log(tmp_path, changes=None, schemas=None):
    """quickstart_log(n=5) on a path, the messages ``changes[(channel, index)]`` updated with their
    fields (nested dicts merged), written with ``schemas`` for the channels given."""
    log = read_flight_recorder_log(quickstart_log(n=5))
    schemas = {
        "TWO_DEAD_WHEEL_INPUTS": TWO_DEAD_WHEEL_INPUTS,
        "MECANUM_COMMAND": MECANUM_COMMAND,
        **(schemas or {}),
    }
    w = RRLogWriter(1)
    for k in range(5):
        for name in ("TARGET_POSE", "TWO_DEAD_WHEEL_INPUTS", "ESTIMATED_POSE", "MECANUM_COMMAND"):
            message = dict(log.messages[name][k])
            for field, value in (changes or {}).get((name, k), {}).items():
                message[field] = {**message[field], **value} if isinstance(value, dict) else value
            w.write(name, schemas.get(name, POSE), message)
    path = tmp_path / "run.log"
    path.write_bytes(w.bytes())
    return path


def _read_flight(path):
    return drive_log_from_flight_log(read_flight_recorder_log(path))


DOUBLE_POSITIONS = {
    "TWO_DEAD_WHEEL_INPUTS": {
        **TWO_DEAD_WHEEL_INPUTS,
        "par": {"position": "double", "velocity": "double"},
        "perp": {"position": "double", "velocity": "double"},
    }
}


# (id, CSV cells of row 3 (line 6), the CSV's message, flight-log changes, schemas, the flight log's message)
DRIVE_CORRUPTIONS = [
    (
        "nan-power",
        {"fl_power": "nan"},
        r"line 6: column 'fl_power' must be finite, got 'nan'",
        {("MECANUM_COMMAND", 3): {"leftFrontPower": math.nan}},
        None,
        r"MECANUM_COMMAND message 3: field 'leftFrontPower' must be a power within \+-100, got nan",
    ),
    (
        "power-1e300",
        {"br_power": 1e300},
        r"line 6: column 'br_power' must be a power within \+-100, got 1e\+300",
        {("MECANUM_COMMAND", 3): {"rightBackPower": 1e300}},
        None,
        r"MECANUM_COMMAND message 3: field 'rightBackPower' must be a power within \+-100, got 1e\+300",
    ),
    (
        "battery-1e300",
        {"battery_volts": 1e300},
        r"line 6: column 'battery_volts' must be a battery voltage in \[5, 20\] V, got 1e\+300",
        {("MECANUM_COMMAND", 3): {"voltage": 1e300}},
        None,
        r"MECANUM_COMMAND message 3: field 'voltage' must be a battery voltage in \[5, 20\] V, got 1e\+300",
    ),
    (
        "ticks-1e300",
        {"par_ticks": 1e300},
        r"line 6: column 'par_ticks' must be an encoder position within \+-2\^31 ticks \(int32\), got 1e\+30",
        {("TWO_DEAD_WHEEL_INPUTS", 3): {"par": {"position": 1e300}}},
        DOUBLE_POSITIONS,
        r"TWO_DEAD_WHEEL_INPUTS message 3: field 'par.position' must be an encoder position .*, got 1e\+300",
    ),
    (
        "int32-wrap",
        {"perp_ticks": -(2**31)},
        r"line 6: column 'perp_ticks': -2147483648.0 ticks, -2147483646.0 from the previous sample 0.02 s "
        r"earlier; expected at most 40000 ticks \(2e\+06 ticks/s",
        {("TWO_DEAD_WHEEL_INPUTS", 3): {"perp": {"position": -(2**31)}}},
        None,
        r"TWO_DEAD_WHEEL_INPUTS message 3: field 'perp.position' -2147483648.0 ticks, -2147483646.0 from the "
        r"previous sample 0.02 s earlier; expected at most 40000 ticks",
    ),
    (
        "heading-1e300",
        {"heading_rad": 1e300},
        r"line 6: column 'heading_rad' must be a heading within \+-1000 rad, got 1e\+300",
        {("TWO_DEAD_WHEEL_INPUTS", 3): {"yaw": 1e300}},
        None,
        r"TWO_DEAD_WHEEL_INPUTS message 3: field 'yaw' must be a heading within \+-1000 rad, got 1e\+300",
    ),
    (
        "rate-1e300",
        {"heading_rate_rad_per_s": -1e300},
        r"line 6: column 'heading_rate_rad_per_s' must be an IMU rate within \+-100 rad/s, got -1e\+300",
        {("TWO_DEAD_WHEEL_INPUTS", 3): {"zRotationRate": -1e300}},
        None,
        r"TWO_DEAD_WHEEL_INPUTS message 3: field 'zRotationRate' must be an IMU rate within \+-100 rad/s",
    ),
    (
        "velocity-past-any-wheel",
        {"par_vel_ticks_per_s": 2**31 - 1},
        r"line 6: column 'par_vel_ticks_per_s' must be an encoder velocity within \+-2e\+06 ticks/s, got 2",
        {("TWO_DEAD_WHEEL_INPUTS", 3): {"par": {"velocity": 2**31 - 1}}},
        None,
        r"TWO_DEAD_WHEEL_INPUTS message 3: field 'par.velocity' must be an encoder velocity within",
    ),
    (
        "time-1e300-or-centuries-later",
        {"time_s": 1e300},
        r"line 6: column 'time_s' must be a time within \+-1e\+10 s, got 1e\+300",
        {
            ("TWO_DEAD_WHEEL_INPUTS", k): {"timestamp": 5_000_000_100 + k * 20_000_000 + 10**18}
            for k in (3, 4)
        },
        None,
        r"TWO_DEAD_WHEEL_INPUTS message 3: field 'timestamp' is 1000000005060000100 ns, 1e\+09 s from the "
        r"first sensor sample; expected a time within 86400 s \(a day\)",
    ),
]


@pytest.mark.parametrize(
    ("cells", "csv_match", "changes", "schemas", "log_match"),
    [pytest.param(*c[1:], id=c[0]) for c in DRIVE_CORRUPTIONS],
)
def test_corrupt_drive_logs_are_refused_alike_in_both_formats(
    tmp_path, cells, csv_match, changes, schemas, log_match
):
    # the bounds pass the clean logs, with the schemas given
    assert read_drive_csv(drive_csv(tmp_path)).par_ticks.tolist() == [0, 100, 200, 300, 400]
    assert _read_flight(flight_log(tmp_path, {}, schemas)).par_ticks.tolist() == [0, 100, 200, 300, 400]
    csv_path = drive_csv(tmp_path, **cells)
    with pytest.raises(LogFormatError, match=re.escape(str(csv_path)) + ", " + csv_match) as info:
        read_drive_csv(csv_path)
    assert info.value.offset == 6
    with pytest.raises(LogFormatError):
        ReplayDrive.from_file(csv_path)
    log_path = flight_log(tmp_path, changes, schemas)
    with pytest.raises(LogFormatError, match=re.escape(str(log_path)) + ": " + log_match) as info:
        _read_flight(log_path)
    assert info.value.entry_index == 3
    with pytest.raises(LogFormatError):
        ReplayDrive.from_file(log_path)


@pytest.mark.parametrize(
    ("channel", "fields", "match"),
    [
        (
            "ESTIMATED_POSE",
            {"x": math.nan},
            r"ESTIMATED_POSE message 2: field 'x' must be a position within \+-1e\+06 in, got nan",
        ),
        (
            "TARGET_POSE",
            {"heading": math.inf},
            r"TARGET_POSE message 2: field 'heading' must be a heading within \+-1000 rad, got inf",
        ),
        (
            "TARGET_POSE",
            {"y": -1e300},
            r"TARGET_POSE message 2: field 'y' must be a position .*, got -1e\+300",
        ),
    ],
    ids=["estimate-x-nan", "target-heading-inf", "target-y-1e300"],
)
def test_poses_that_are_not_finite_or_plausible_are_not_replayed(tmp_path, channel, fields, match):
    path = flight_log(tmp_path, {(channel, 2): fields})
    with pytest.raises(LogFormatError, match=re.escape(str(path)) + ": " + match):
        ReplayDrive.from_file(path)


def test_the_encoder_step_bound_is_the_fastest_wheel_times_the_interval(tmp_path):
    # 0.02 s between samples: a step of exactly the bound is kept, one tick more is refused
    step = MAX_ENCODER_SPEED_TICKS_PER_S * (0.02 * 3 - 0.02 * 2)
    assert read_drive_csv(drive_csv(tmp_path, par_ticks=200 + step)).par_ticks[3] == 200 + step
    with pytest.raises(LogFormatError, match="column 'par_ticks'"):
        read_drive_csv(drive_csv(tmp_path, par_ticks=200 + step + 1))


# --- kA from a FlightRecorder log ------------------------------------------------------------------


def ka_flight_log(n=60, **command_fields):
    """TWO_DEAD_WHEEL_INPUTS and MECANUM_COMMAND of ``n`` 20 ms loops, message 5 of MECANUM_COMMAND
    with ``command_fields`` (``"zRotationRate"`` goes to the inputs)."""
    w = RRLogWriter(1)
    rate = command_fields.pop("zRotationRate", None)
    for k in range(n):
        stamp = 5_000_000_000 + k * 20_000_000
        inputs = {
            "timestamp": stamp,
            "par": {"position": 100 * k, "velocity": 5000 + 100 * k},
            "perp": {"position": 0, "velocity": 0},
            "yaw": 0.0,
            "pitch": 0.0,
            "roll": 0.0,
            "xRotationRate": 0.0,
            "yRotationRate": 0.0,
            "zRotationRate": rate if (rate is not None and k == 5) else 0.0,
        }
        w.write("TWO_DEAD_WHEEL_INPUTS", TWO_DEAD_WHEEL_INPUTS, inputs)
        command = {"timestamp": stamp + 2000, "voltage": 12.0}
        command.update(
            {f"{w_}Power": 0.3 + 0.005 * k for w_ in ("leftFront", "leftBack", "rightBack", "rightFront")}
        )
        if k == 5:
            command.update(command_fields)
        w.write("MECANUM_COMMAND", MECANUM_COMMAND, command)
    return w.bytes()


@pytest.mark.parametrize(
    ("fields", "match"),
    [
        (
            {"voltage": 1e300},
            r"MECANUM_COMMAND message 5: field 'voltage' must be a battery voltage in \[5, 20\] V",
        ),
        (
            {"leftBackPower": 1e300},
            r"MECANUM_COMMAND message 5: field 'leftBackPower' must be a power within",
        ),
        (
            {"zRotationRate": math.nan},
            r"TWO_DEAD_WHEEL_INPUTS message 5: field 'zRotationRate' must be an IMU rate",
        ),
    ],
    ids=["voltage-1e300", "power-1e300", "rate-nan"],
)
def test_ka_refuses_a_flight_log_with_an_implausible_value(tmp_path, fields, match):
    path = tmp_path / "run.log"
    path.write_bytes(ka_flight_log(**fields))
    with pytest.raises(LogFormatError, match=re.escape(str(path)) + ": " + match):
        fit_feedforward_flight_log(path)
