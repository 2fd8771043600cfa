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

Both readers refuse a battery voltage that is not finite and > 0 V, and times that run backwards: the
sensor samples' times (``time_s``, TWO_DEAD_WHEEL_INPUTS) must increase, and the other channels' never
decrease.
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

from .._checks import positive_scalar
from .._files import check_path, read_csv_lines
from ..errors import LogFormatError, ParameterError
from .flight_recorder import FlightRecorderLog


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


def _poses(log: FlightRecorderLog, channel: str, t0_ns: int) -> tuple[np.ndarray, np.ndarray]:
    msgs = log.messages.get(channel, [])
    if not msgs:
        return np.zeros(0), np.zeros((0, 3))
    times = _seconds(_timestamps(msgs, channel, increasing=False), t0_ns)
    pose = np.stack([_column(msgs, [k], channel) for k in ("x", "y", "heading")], axis=-1)
    return times, pose


def drive_log_from_flight_log(log: FlightRecorderLog, *, battery_volts: float | None = None) -> DriveLog:
    """The drive signals of a FlightRecorder log (the quickstart's channels, see the module doc).

    Args:
        log: a decoded log (complete or partial).
        battery_volts: voltage to use when the log has no ``MECANUM_COMMAND`` (V, > 0); ``None`` =
            required.

    Raises:
        ParameterError: ``log`` is not a FlightRecorderLog, or ``battery_volts`` not a finite number > 0.
        LogFormatError: no ``TWO_DEAD_WHEEL_INPUTS`` messages, a message without an expected field or
            with a non-numeric one, a voltage that is not finite and > 0, times that run backwards
            (module doc), or no voltage at all; the message names the channel, the message's index in it
            and the value.
    """
    if not isinstance(log, FlightRecorderLog):
        raise ParameterError(
            f"log must be a FlightRecorderLog (from read_flight_recorder_log), got {reprlib.repr(log)}"
        )
    if battery_volts is not None:
        battery_volts = positive_scalar(battery_volts, "battery_volts")
    inputs = log.messages.get("TWO_DEAD_WHEEL_INPUTS", [])
    if not inputs:
        raise LogFormatError(f"log has no TWO_DEAD_WHEEL_INPUTS messages; channels: {sorted(log.messages)}")
    ch = "TWO_DEAD_WHEEL_INPUTS"
    stamps = _timestamps(inputs, ch, increasing=True)
    t0 = stamps[0]
    time_s = _seconds(stamps, t0)
    commands = log.messages.get("MECANUM_COMMAND", [])
    cmd_ch = "MECANUM_COMMAND"
    if commands:
        command_time = _seconds(_timestamps(commands, cmd_ch, increasing=False), t0)
        powers = np.stack(
            [
                _column(commands, [k], cmd_ch)
                for k in ("leftFrontPower", "leftBackPower", "rightBackPower", "rightFrontPower")
            ],
            axis=-1,
        )
        volts = _column(commands, ["voltage"], cmd_ch)
        bad = ~(np.isfinite(volts) & (volts > 0.0))
        if np.any(bad):
            i = int(np.argmax(bad))
            raise LogFormatError(
                f"{cmd_ch} message {i}: voltage must be a finite battery voltage > 0 V, got {volts[i]}",
                entry_index=i,
            )
        last = np.clip(np.searchsorted(command_time, time_s, side="right") - 1, 0, None)
        battery = volts[last]
    elif battery_volts is not None:
        command_time, powers = np.zeros(0), np.zeros((0, 4))
        battery = np.full(len(inputs), battery_volts)
    else:
        raise LogFormatError(
            "log has no MECANUM_COMMAND messages to take the battery voltage from; pass battery_volts"
        )
    est_t, est = _poses(log, "ESTIMATED_POSE", t0)
    tgt_t, tgt = _poses(log, "TARGET_POSE", t0)
    return DriveLog(
        time_s=time_s,
        par_ticks=_column(inputs, ["par", "position"], ch),
        perp_ticks=_column(inputs, ["perp", "position"], ch),
        heading_rad=_column(inputs, ["yaw"], ch),
        heading_rate_rad_per_s=_column(inputs, ["zRotationRate"], ch),
        battery_volts=battery,
        command_time_s=command_time,
        command_powers=powers,
        par_vel_ticks_per_s=_column(inputs, ["par", "velocity"], ch),
        perp_vel_ticks_per_s=_column(inputs, ["perp", "velocity"], ch),
        estimated_time_s=est_t,
        estimated_pose_field=est,
        target_time_s=tgt_t,
        target_pose_field=tgt,
        source="FlightRecorder log" + ("" if log.complete else f" (partial: {log.error})"),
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


def read_drive_csv(path: str | os.PathLike) -> DriveLog:
    """Read the documented drive CSV (module doc) into a :class:`DriveLog`.

    Without ``heading_rate_rad_per_s`` the rate is the central difference of the unwrapped heading
    (``numpy.gradient``). Times must increase. Powers are the command of each row's loop.

    Args:
        path: the CSV file (str or os.PathLike).

    Raises:
        ParameterError: ``path`` is not a str or os.PathLike.
        LogFormatError: a missing, folder or unreadable file, one that is not UTF-8 (with the byte offset
            and line), missing, unknown or repeated columns, a non-numeric or non-finite cell, a battery
            voltage that is not > 0 (with the line and column), fewer than two rows, or times that do not
            increase.
    """
    path = check_path(path, "path")
    numbered = read_csv_lines(path, "CSV")
    if not numbered:
        raise LogFormatError(f"{path}: no header row")
    header_line, header = numbered[0][0], next(csv.reader([numbered[0][1]]))
    header = [h.strip() for h in header]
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
    rows = []
    for n, line in numbered[1:]:
        cells = next(csv.reader([line]))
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
    table = np.array(rows)
    col = {name: table[:, header.index(name)] for name in header}
    time_s = col["time_s"]
    if np.any(np.diff(time_s) <= 0.0):
        bad = int(np.argmax(np.diff(time_s) <= 0.0)) + 1
        raise LogFormatError(
            f"{path}, line {numbered[1 + bad][0]}: time_s must increase, got {time_s[bad]} "
            f"after {time_s[bad - 1]}",
            offset=numbered[1 + bad][0],
        )
    if np.any(col["battery_volts"] <= 0.0):
        bad = int(np.argmax(col["battery_volts"] <= 0.0))
        raise LogFormatError(
            f"{path}, line {numbered[1 + bad][0]}: column 'battery_volts' must be a battery voltage > 0 V, "
            f"got {col['battery_volts'][bad]}",
            offset=numbered[1 + bad][0],
        )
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
