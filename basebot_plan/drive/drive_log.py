"""The drive signals of one run (:class:`DriveLog`), from a FlightRecorder log or a documented CSV.

The RoadRunner quickstart's channels used here (acmerobotics/road-runner-quickstart
``TeamCode/src/main/java/org/firstinspires/ftc/teamcode/TwoDeadWheelLocalizer.java`` and
``MecanumDrive.java``; field names are the public fields of its ``messages/*.java`` classes):
``TWO_DEAD_WHEEL_INPUTS`` {timestamp (``System.nanoTime()``, ns), par and perp (road-runner-ftc
``PositionVelocityPair``: position, velocity in ticks, ticks/s; later versions add rawPosition,
rawVelocity), yaw, pitch, roll (rad), xRotationRate, yRotationRate, zRotationRate (rad/s)}, written every
localizer update; ``MECANUM_COMMAND`` {timestamp, voltage, leftFrontPower, leftBackPower, rightBackPower,
rightFrontPower}, ``ESTIMATED_POSE`` and ``TARGET_POSE`` {timestamp, x, y, heading}, which the quickstart
writes through ``DownsampledWriter(channel, 50_000_000)``: at most one message per 50 ms, not one per loop.

CSV for teams that log their own way (:func:`read_drive_csv`): lines starting with ``#`` are comments,
then a header row naming at least ``time_s, fl_power, bl_power, br_power, fr_power, battery_volts,
par_ticks, perp_ticks, heading_rad`` (any order), optionally ``heading_rate_rad_per_s``,
``par_vel_ticks_per_s`` and ``perp_vel_ticks_per_s``, each once, then one row per control loop. The
file is UTF-8.

Both readers refuse the same corruption, naming the file, the line or message, the column or field, the
value and what was expected: a value that is not finite or not plausible (the bounds below, shared with
the ramp-log reader :mod:`basebot_plan.tune.data`), an encoder that steps further between two samples
than a wheel can turn (an int32 wrap, a corrupt sample), times more than :data:`MAX_LOG_SPAN_S` from the
first sample, and times that run backwards: the sensor samples' times (``time_s``,
TWO_DEAD_WHEEL_INPUTS) must increase, and the other channels' never decrease. Powers are bounded by
:data:`MAX_COMMAND_POWER` in both (the quickstart logs them before ``setPower`` clips them).
"""

from __future__ import annotations

import csv
import math
import operator
import os
import reprlib
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._checks import MAX_HEADING_RAD, MAX_POSITION_IN, in_range
from .._files import check_path, read_csv_lines
from ..errors import LogFormatError, ParameterError
from .flight_recorder import FlightRecorderLog

MIN_BATTERY_VOLTS = 5.0
"""Lowest plausible logged battery voltage (V): an FTC robot runs on a 12 V pack and its Control Hub
browns out near 7 V, so a reading below 5 V (0 V, a negative, a corrupt field) is no battery's."""

MAX_BATTERY_VOLTS = 20.0
"""Highest plausible logged battery voltage (V): a full 12 V pack reads about 14.5 V; 20 V leaves room for
a fresh charge and the sensor's error, while a reading in mV, or 1e300, is refused."""

POWER_TOLERANCE = 1e-3
"""How far past [-1, 1] a power written to a motor may be logged: a written decimal's rounding. The ramp
loggers log the powers they write (RoadRunner's stop at 0.9), so |power| > 1 + this is a corrupt field."""

MAX_COMMAND_POWER = 100.0
"""Largest plausible |power| of a logged drive command. The quickstart logs feedforward / voltage before
``setPower`` clips it to [-1, 1], so a follower pushed off its path logs a few; a hundred times what the
battery gives is a corrupt field."""

MAX_ENCODER_TICKS = 2.0**31
"""Largest plausible |encoder position| (ticks): the hub's ``getCurrentPosition`` and the FlightRecorder's
position fields are Java ints (int32)."""

MAX_ENCODER_SPEED_TICKS_PER_S = 2e6
"""Fastest plausible encoder (ticks/s), for a logged velocity and for the step between two samples,
|x_i - x_{i-1}| <= this * (t_i - t_{i-1}). A REV Through Bore encoder (8192 ticks/rev) on a 35 mm dead
wheel at 150 in/s (over twice a drive's free speed) counts 280,000 ticks/s, road-runner-ftc's fastest
recording (tests/data/rr-encoder-overflow) 290,000; an int32 wrap (2^32 ticks) between two samples exceeds
it unless they are 35 minutes apart."""

MAX_RATE_RAD_PER_S = 100.0
"""Largest plausible |IMU angular rate| (rad/s): the hub's IMUs (BNO055, BHI260AP) saturate at
2000 deg/s (34.9 rad/s)."""

MAX_LOG_TIME_S = 1e10
"""Largest plausible |time| (s) in a log's time column: over 300 years, so Unix time in s fits (at a
2 us resolution), while a time in ms or ns, or 1e300, is refused: a window of a fit cannot be told from
its start in float arithmetic there."""

MAX_LOG_SPAN_S = 86400.0
"""Longest plausible log (s), first sample to last: a day. A ramp lasts seconds to minutes and a match
2.5 min, so an op mode left running all day still fits, while times scaled by 1e300 do not."""


@dataclass(frozen=True)
class Plausible:
    """What one kind of logged value may be: finite and in [low, high].

    Attributes:
        low, high: the bounds (the value's unit).
        expected: the bound in words, for errors (``"a battery voltage in [5, 20] V"``).
    """

    low: float
    high: float
    expected: str

    def first_bad(self, values: np.ndarray) -> int | None:
        """The first index along axis 0 of ``values`` (n,) or (n, m) with a value that is not finite or
        is outside [low, high], or ``None``."""
        ok = (values >= self.low) & (values <= self.high)  # NaN compares False
        if ok.all():
            return None
        return int(np.argmin(ok.reshape(len(values), -1).all(axis=1)))


# The bounds, one per kind of logged value, as every log reader checks them (tune.data's too).
BATTERY = Plausible(
    MIN_BATTERY_VOLTS,
    MAX_BATTERY_VOLTS,
    f"a battery voltage in [{MIN_BATTERY_VOLTS:g}, {MAX_BATTERY_VOLTS:g}] V",
)
MOTOR_POWER = Plausible(-1.0 - POWER_TOLERANCE, 1.0 + POWER_TOLERANCE, "a motor power in [-1, 1]")
COMMAND_POWER = Plausible(-MAX_COMMAND_POWER, MAX_COMMAND_POWER, f"a power within +-{MAX_COMMAND_POWER:g}")
TICKS = Plausible(-MAX_ENCODER_TICKS, MAX_ENCODER_TICKS, "an encoder position within +-2^31 ticks (int32)")
SPEED = Plausible(
    -MAX_ENCODER_SPEED_TICKS_PER_S,
    MAX_ENCODER_SPEED_TICKS_PER_S,
    f"an encoder velocity within +-{MAX_ENCODER_SPEED_TICKS_PER_S:g} ticks/s",
)
RATE = Plausible(
    -MAX_RATE_RAD_PER_S, MAX_RATE_RAD_PER_S, f"an IMU rate within +-{MAX_RATE_RAD_PER_S:g} rad/s"
)
HEADING = Plausible(-MAX_HEADING_RAD, MAX_HEADING_RAD, f"a heading within +-{MAX_HEADING_RAD:g} rad")
FIELD_POSITION = Plausible(-MAX_POSITION_IN, MAX_POSITION_IN, f"a position within +-{MAX_POSITION_IN:g} in")
TIME = Plausible(-MAX_LOG_TIME_S, MAX_LOG_TIME_S, f"a time within +-{MAX_LOG_TIME_S:g} s")
SPAN = Plausible(
    -MAX_LOG_SPAN_S, MAX_LOG_SPAN_S, f"a time within {MAX_LOG_SPAN_S:g} s (a day) of the first sample"
)


def first_encoder_jump(pos_ticks: np.ndarray, t_s: np.ndarray) -> int | None:
    """The first sample i >= 1 of positions (n,) (ticks) at increasing times (n,) (s) that steps further
    from sample i - 1 than :data:`MAX_ENCODER_SPEED_TICKS_PER_S` allows, or ``None``."""
    bad = np.abs(np.diff(pos_ticks)) > MAX_ENCODER_SPEED_TICKS_PER_S * np.diff(t_s)
    return int(np.argmax(bad)) + 1 if bad.any() else None


def encoder_jump_text(pos_ticks: np.ndarray, t_s: np.ndarray, i: int) -> str:
    """What is wrong with sample ``i`` of :func:`first_encoder_jump`, for an error."""
    dt = t_s[i] - t_s[i - 1]
    return (
        f"{float(pos_ticks[i])} ticks, {float(pos_ticks[i] - pos_ticks[i - 1])} from the previous sample "
        f"{dt:.6g} s earlier; expected at most {MAX_ENCODER_SPEED_TICKS_PER_S * dt:.6g} ticks "
        f"({MAX_ENCODER_SPEED_TICKS_PER_S:g} ticks/s, faster than any wheel turns: an int32 wrap or a "
        "corrupt sample?)"
    )


def csv_cells(line: str, path: object, n: int) -> list[str]:
    """The cells of line ``n`` (its text ``line``) of the CSV file ``path``.

    Raises:
        LogFormatError: a line the csv module refuses (a cell longer than ``csv.field_size_limit()``).
    """
    try:
        return next(csv.reader([line]))
    except csv.Error as exc:
        raise LogFormatError(f"{path}, line {n}: not a CSV row: {exc}", offset=n) from exc


@dataclass(frozen=True)
class DriveLog:
    """The drive signals of one run, as numpy arrays; times in s from the first sensor sample.

    Attributes:
        time_s: (N,) sensor sample times.
        par_ticks, perp_ticks: (N,) dead-wheel positions (ticks).
        heading_rad: (N,) IMU yaw (rad).
        heading_rate_rad_per_s: (N,) IMU yaw rate (rad/s).
        par_vel_ticks_per_s, perp_vel_ticks_per_s: (N,) dead-wheel velocities (ticks/s), or ``None``.
        battery_volts: (N,) battery voltage at each sample (the last command's voltage at or before it,
            else the first one).
        command_time_s: (M,) times of the logged motor commands.
        command_powers: (M, 4) logged powers FL, BL, BR, FR.
        estimated_time_s, estimated_pose_field: (K,), (K, 3) the robot's own pose estimate, or empty.
        target_time_s, target_pose_field: (J,), (J, 3) the trajectory's target pose, or empty.
        source: where the data came from (path or description).
    """

    time_s: np.ndarray
    par_ticks: np.ndarray
    perp_ticks: np.ndarray
    heading_rad: np.ndarray
    heading_rate_rad_per_s: np.ndarray
    battery_volts: np.ndarray
    command_time_s: np.ndarray
    command_powers: np.ndarray
    par_vel_ticks_per_s: np.ndarray | None = None
    perp_vel_ticks_per_s: np.ndarray | None = None
    estimated_time_s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    estimated_pose_field: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    target_time_s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    target_pose_field: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    source: str = ""


def _field(message: dict, names: Sequence[str], channel: str, i: int) -> Any:
    value: Any = message
    for name in names:
        if not isinstance(value, dict) or name not in value:
            raise LogFormatError(
                f"{channel} message {i} has no field '{'.'.join(names)}' (fields: {sorted(message)})",
                entry_index=i,
            )
        value = value[name]
    return value


def _number(message: dict, names: Sequence[str], channel: str, i: int) -> float:
    value = _field(message, names, channel, i)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise LogFormatError(
            f"{channel} message {i}: field '{'.'.join(names)}' must be a number, got {value!r}", entry_index=i
        )
    return value


def _plain_field(messages: list, names: Sequence[str]) -> list | None:
    """Every message's field ``names`` (nested), or ``None`` where one lacks it (the checked path then
    names the message)."""
    values = messages
    try:
        for name in names:
            values = [v[name] for v in values]
    except (KeyError, TypeError, IndexError):
        return None
    return values


def _column(messages: list, names: Sequence[str], channel: str) -> np.ndarray:
    values = _plain_field(messages, names)
    # exact types, checked in C; anything else goes through _number, which names the bad message
    if values is not None and set(map(type, values)) <= {int, float}:
        return np.array(values, dtype=float)
    return np.array([float(_number(m, names, channel, i)) for i, m in enumerate(messages)])


def _timestamps(messages: list, channel: str, *, increasing: bool) -> list[int]:
    """The ``timestamp`` fields (ns, exact ints), checked to increase (or, else, never to decrease)."""
    plain = _plain_field(messages, ["timestamp"])
    if plain is not None and set(map(type, plain)) <= {int}:
        order = operator.lt if increasing else operator.le
        if all(map(order, plain, plain[1:])):
            return plain
    stamps: list[int] = []
    for i, m in enumerate(messages):
        stamp = _number(m, ["timestamp"], channel, i)
        if not (isinstance(stamp, int) or stamp.is_integer()):
            raise LogFormatError(
                f"{channel} message {i}: timestamp must be a whole number of ns, got {stamp!r}", entry_index=i
            )
        if stamps and (stamp <= stamps[-1] if increasing else stamp < stamps[-1]):
            raise LogFormatError(
                f"{channel} message {i}: timestamp must {'increase' if increasing else 'never decrease'}, "
                f"got {int(stamp)} ns after {stamps[-1]} ns",
                entry_index=i,
            )
        stamps.append(int(stamp))
    return stamps


def _seconds(stamps_ns: list[int], t0_ns: int) -> np.ndarray:
    """(N,) times (s) from ``t0_ns``; the difference is taken in exact ints (no int64 overflow)."""
    return np.array([stamp - t0_ns for stamp in stamps_ns], dtype=float) * 1e-9


def channel_label(log: FlightRecorderLog, channel: str) -> str:
    """How errors name ``channel`` of ``log``: after its file where the log knows it."""
    return f"{log.source}: {channel}" if log.source else channel


def checked_field(messages: list, names: Sequence[str], label: str, plausible: Plausible) -> np.ndarray:
    """Every message's numeric field ``names`` (n,), each checked :class:`Plausible`."""
    values = _column(messages, names, label)
    i = plausible.first_bad(values)
    if i is not None:
        raise LogFormatError(
            f"{label} message {i}: field '{'.'.join(names)}' must be {plausible.expected}, got {values[i]}",
            entry_index=i,
        )
    return values


def message_times(
    messages: list, label: str, t0_ns: int | None, *, increasing: bool
) -> tuple[int, np.ndarray]:
    """The messages' first stamp (ns) and times (n,) (s) from ``t0_ns`` (their first stamp where
    ``None``), checked to run forwards (:func:`_timestamps`) and to lie within :data:`MAX_LOG_SPAN_S`."""
    stamps = _timestamps(messages, label, increasing=increasing)
    t0_ns = stamps[0] if t0_ns is None else t0_ns
    times = _seconds(stamps, t0_ns)
    i = SPAN.first_bad(times)
    if i is not None:
        raise LogFormatError(
            f"{label} message {i}: field 'timestamp' is {stamps[i]} ns, {times[i]:.6g} s from the first "
            f"sensor sample; expected {SPAN.expected}",
            entry_index=i,
        )
    return stamps[0], times


def mecanum_commands(log: FlightRecorderLog, t0_ns: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """MECANUM_COMMAND: times (m,) (s from ``t0_ns``), voltages (m,) (V) and powers (m, 4) FL, BL, BR,
    FR as logged (unclipped), each checked plausible; (0,), (0,), (0, 4) without the channel."""
    messages = log.messages.get("MECANUM_COMMAND", [])
    if not messages:
        return np.zeros(0), np.zeros(0), np.zeros((0, 4))
    label = channel_label(log, "MECANUM_COMMAND")
    _, times = message_times(messages, label, t0_ns, increasing=False)
    volts = checked_field(messages, ["voltage"], label, BATTERY)
    powers = np.column_stack([checked_field(messages, [k], label, COMMAND_POWER) for k in _COMMAND_FIELDS])
    return times, volts, powers


_COMMAND_FIELDS = ("leftFrontPower", "leftBackPower", "rightBackPower", "rightFrontPower")


def two_dead_wheel_message(stamp_ns: int, reading) -> dict:
    """A TWO_DEAD_WHEEL_INPUTS message, decoded (as :class:`FlightRecorderLog` holds it), of a
    :class:`~basebot_plan.drive.interface.DriveReading`: the encoders' positions and whole-tick
    velocities, and the quickstart's IMU fields (yaw and its z rate; pitch, roll and the other rates 0)."""
    return {
        "timestamp": stamp_ns,
        "par": {"position": reading.par_ticks, "velocity": int(reading.par_vel_ticks_per_s)},
        "perp": {"position": reading.perp_ticks, "velocity": int(reading.perp_vel_ticks_per_s)},
        "yaw": reading.heading_rad,
        "pitch": 0.0,
        "roll": 0.0,
        "xRotationRate": 0.0,
        "yRotationRate": 0.0,
        "zRotationRate": reading.heading_rate_rad_per_s,
    }


def mecanum_command_message(stamp_ns: int, volts: float, powers: Sequence[float]) -> dict:
    """A MECANUM_COMMAND message, decoded: the battery voltage and the four powers FL, BL, BR, FR."""
    return {"timestamp": stamp_ns, "voltage": volts, **dict(zip(_COMMAND_FIELDS, powers, strict=True))}


def _poses(log: FlightRecorderLog, channel: str, t0_ns: int) -> tuple[np.ndarray, np.ndarray]:
    msgs = log.messages.get(channel, [])
    if not msgs:
        return np.zeros(0), np.zeros((0, 3))
    label = channel_label(log, channel)
    _, times = message_times(msgs, label, t0_ns, increasing=False)
    bounds = (("x", FIELD_POSITION), ("y", FIELD_POSITION), ("heading", HEADING))
    pose = np.stack([checked_field(msgs, [k], label, plausible) for k, plausible in bounds], axis=-1)
    return times, pose


def _encoder(messages: list, wheel: str, label: str, time_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A dead wheel's positions and velocities (n,) of TWO_DEAD_WHEEL_INPUTS, checked plausible, the
    positions' steps too (:func:`first_encoder_jump`)."""
    pos = checked_field(messages, [wheel, "position"], label, TICKS)
    i = first_encoder_jump(pos, time_s)
    if i is not None:
        raise LogFormatError(
            f"{label} message {i}: field '{wheel}.position' {encoder_jump_text(pos, time_s, i)}",
            entry_index=i,
        )
    return pos, checked_field(messages, [wheel, "velocity"], label, SPEED)


def drive_log_from_flight_log(log: FlightRecorderLog, *, battery_volts: float | None = None) -> DriveLog:
    """The drive signals of a FlightRecorder log (the quickstart's channels, see the module doc).

    Args:
        log: a decoded log (complete or partial).
        battery_volts: voltage to use when the log has no ``MECANUM_COMMAND`` (V, in
            [:data:`MIN_BATTERY_VOLTS`, :data:`MAX_BATTERY_VOLTS`]); ``None`` = required.

    Raises:
        ParameterError: ``log`` is not a FlightRecorderLog, or ``battery_volts`` not a plausible voltage.
        LogFormatError: no ``TWO_DEAD_WHEEL_INPUTS`` messages, a message without an expected field or
            with a non-numeric one, a value that is not finite and plausible, an encoder step no wheel
            makes, times that run backwards or span more than a day (module doc), or no voltage at all;
            the message names the file (where the log knows it), the channel, the message's index in it,
            the field and the value.
    """
    if not isinstance(log, FlightRecorderLog):
        raise ParameterError(
            f"log must be a FlightRecorderLog (from read_flight_recorder_log), got {reprlib.repr(log)}"
        )
    if battery_volts is not None:
        battery_volts = in_range(battery_volts, "battery_volts", MIN_BATTERY_VOLTS, MAX_BATTERY_VOLTS, "V")
    where = f"{log.source}: " if log.source else ""
    inputs = log.messages.get("TWO_DEAD_WHEEL_INPUTS", [])
    if not inputs:
        raise LogFormatError(
            f"{where}log has no TWO_DEAD_WHEEL_INPUTS messages; channels: {sorted(log.messages)}"
        )
    ch = channel_label(log, "TWO_DEAD_WHEEL_INPUTS")
    t0, time_s = message_times(inputs, ch, None, increasing=True)
    command_time, volts, powers = mecanum_commands(log, t0)
    if command_time.size:
        last = np.clip(np.searchsorted(command_time, time_s, side="right") - 1, 0, None)
        battery = volts[last]
    elif battery_volts is not None:
        battery = np.full(len(inputs), battery_volts)
    else:
        raise LogFormatError(
            f"{where}log has no MECANUM_COMMAND messages to take the battery voltage from; pass battery_volts"
        )
    par, par_vel = _encoder(inputs, "par", ch, time_s)
    perp, perp_vel = _encoder(inputs, "perp", ch, time_s)
    est_t, est = _poses(log, "ESTIMATED_POSE", t0)
    tgt_t, tgt = _poses(log, "TARGET_POSE", t0)
    return DriveLog(
        time_s=time_s,
        par_ticks=par,
        perp_ticks=perp,
        heading_rad=checked_field(inputs, ["yaw"], ch, HEADING),
        heading_rate_rad_per_s=checked_field(inputs, ["zRotationRate"], ch, RATE),
        battery_volts=battery,
        command_time_s=command_time,
        command_powers=powers,
        par_vel_ticks_per_s=par_vel,
        perp_vel_ticks_per_s=perp_vel,
        estimated_time_s=est_t,
        estimated_pose_field=est,
        target_time_s=tgt_t,
        target_pose_field=tgt,
        source=(log.source or "FlightRecorder log") + ("" if log.complete else f" (partial: {log.error})"),
    )


CSV_REQUIRED = (
    "time_s",
    "fl_power",
    "bl_power",
    "br_power",
    "fr_power",
    "battery_volts",
    "par_ticks",
    "perp_ticks",
    "heading_rad",
)
CSV_OPTIONAL = ("heading_rate_rad_per_s", "par_vel_ticks_per_s", "perp_vel_ticks_per_s")
_CSV_BOUNDS = {
    "time_s": TIME,
    **dict.fromkeys(("fl_power", "bl_power", "br_power", "fr_power"), COMMAND_POWER),
    "battery_volts": BATTERY,
    **dict.fromkeys(("par_ticks", "perp_ticks"), TICKS),
    "heading_rad": HEADING,
    "heading_rate_rad_per_s": RATE,
    **dict.fromkeys(("par_vel_ticks_per_s", "perp_vel_ticks_per_s"), SPEED),
}


def read_drive_csv(path: str | os.PathLike) -> DriveLog:
    """Read the documented drive CSV (module doc) into a :class:`DriveLog`.

    Without ``heading_rate_rad_per_s`` the rate is the central difference of the unwrapped heading
    (``numpy.gradient``). Times must increase. Powers are the command of each row's loop.

    Args:
        path: the CSV file (str or os.PathLike).

    Raises:
        ParameterError: ``path`` is not a str or os.PathLike.
        LogFormatError: a missing, folder or unreadable file, one that is not UTF-8 (with the byte offset
            and line), missing, unknown or repeated columns, a non-numeric or non-finite cell, a value
            that is not plausible (module doc), an encoder step no wheel makes, fewer than two rows, or
            times that do not increase or span more than a day; with the line, column and value.
    """
    path = check_path(path, "path")
    numbered = read_csv_lines(path, "CSV")
    if not numbered:
        raise LogFormatError(f"{path}: no header row")
    header = _csv_header(numbered[0][1], path, numbered[0][0])
    table = _csv_table(numbered[1:], path, header)
    col = {name: table[:, header.index(name)] for name in header}
    _check_csv_columns(col, path, [n for n, _ in numbered[1:]])
    time_s = col["time_s"]
    rate = col.get("heading_rate_rad_per_s")
    if rate is None:
        rate = np.gradient(np.unwrap(col["heading_rad"]), time_s)
    return DriveLog(
        time_s=time_s - time_s[0],
        par_ticks=col["par_ticks"],
        perp_ticks=col["perp_ticks"],
        heading_rad=col["heading_rad"],
        heading_rate_rad_per_s=rate,
        battery_volts=col["battery_volts"],
        command_time_s=time_s - time_s[0],
        command_powers=np.stack([col[k] for k in ("fl_power", "bl_power", "br_power", "fr_power")], axis=-1),
        par_vel_ticks_per_s=col.get("par_vel_ticks_per_s"),
        perp_vel_ticks_per_s=col.get("perp_vel_ticks_per_s"),
        source=str(path),
    )


def _csv_header(line: str, path: object, header_line: int) -> list[str]:
    """The column names of the header row (line ``header_line``, its text ``line``), refused where one of
    :data:`CSV_REQUIRED` is missing, one is neither required nor :data:`CSV_OPTIONAL`, or one repeats."""
    header = [h.strip() for h in csv_cells(line, path, header_line)]
    missing = [c for c in CSV_REQUIRED if c not in header]
    if missing:
        raise LogFormatError(
            f"{path}, line {header_line}: missing columns {missing}; header is {header}", offset=header_line
        )
    unknown = [c for c in header if c not in CSV_REQUIRED + CSV_OPTIONAL]
    if unknown:
        raise LogFormatError(
            f"{path}, line {header_line}: unknown columns {unknown}; expected "
            f"{list(CSV_REQUIRED)}, optionally {list(CSV_OPTIONAL)}",
            offset=header_line,
        )
    repeated = next((c for c in header if header.count(c) > 1), None)
    if repeated is not None:
        places = [j + 1 for j, c in enumerate(header) if c == repeated]
        raise LogFormatError(
            f"{path}, line {header_line}: column '{repeated}' appears {len(places)} times (cells {places}); "
            "each column may appear once",
            offset=header_line,
        )
    return header


def _csv_table(numbered: list[tuple[int, str]], path: object, header: list[str]) -> np.ndarray:
    """The data rows ``(line number, text)`` as numbers (rows, columns), each cell a finite number, at
    least two rows."""
    rows = []
    for n, line in numbered:
        cells = csv_cells(line, path, n)
        if len(cells) != len(header):
            raise LogFormatError(
                f"{path}, line {n}: expected {len(header)} cells, got {len(cells)}", offset=n
            )
        values = []
        for name, cell in zip(header, cells, strict=True):
            try:
                value = float(cell)
            except ValueError as exc:
                raise LogFormatError(
                    f"{path}, line {n}: column '{name}' must be a number, got {cell!r}", offset=n
                ) from exc
            if not math.isfinite(value):
                raise LogFormatError(
                    f"{path}, line {n}: column '{name}' must be finite, got {cell!r}", offset=n
                )
            values.append(value)
        rows.append(values)
    if len(rows) < 2:
        raise LogFormatError(f"{path}: needs at least two data rows, got {len(rows)}")
    return np.array(rows)


def _check_csv_columns(col: dict[str, np.ndarray], path: object, lines: list[int]) -> None:
    """Refuse the columns (by name, rows on file lines ``lines``) with a value that is not plausible, times
    that do not increase or span more than a day, or an encoder step no wheel makes (module doc)."""
    for name, values in col.items():
        bad = _CSV_BOUNDS[name].first_bad(values)
        if bad is not None:
            raise LogFormatError(
                f"{path}, line {lines[bad]}: column '{name}' must be {_CSV_BOUNDS[name].expected}, got "
                f"{float(values[bad])}",
                offset=lines[bad],
            )
    time_s = col["time_s"]
    if np.any(np.diff(time_s) <= 0.0):
        bad = int(np.argmax(np.diff(time_s) <= 0.0)) + 1
        raise LogFormatError(
            f"{path}, line {lines[bad]}: time_s must increase, got {time_s[bad]} after {time_s[bad - 1]}",
            offset=lines[bad],
        )
    bad = SPAN.first_bad(time_s - time_s[0])
    if bad is not None:
        raise LogFormatError(
            f"{path}, line {lines[bad]}: column 'time_s' must be {SPAN.expected}, got {float(time_s[bad])} "
            f"after {float(time_s[0])}",
            offset=lines[bad],
        )
    for name in ("par_ticks", "perp_ticks"):
        bad = first_encoder_jump(col[name], time_s)
        if bad is not None:
            raise LogFormatError(
                f"{path}, line {lines[bad]}: column '{name}': {encoder_jump_text(col[name], time_s, bad)}",
                offset=lines[bad],
            )
