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
``par_vel_ticks_per_s`` and ``perp_vel_ticks_per_s``, then one row per control loop.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import LogFormatError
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


def _column(messages: list, names: Sequence[str], channel: str) -> np.ndarray:
    return np.array([float(_field(m, names, channel, i)) for i, m in enumerate(messages)])


def _poses(log: FlightRecorderLog, channel: str, t0_ns: int) -> tuple[np.ndarray, np.ndarray]:
    msgs = log.messages.get(channel, [])
    if not msgs:
        return np.zeros(0), np.zeros((0, 3))
    times = (_column(msgs, ["timestamp"], channel) - t0_ns) * 1e-9
    pose = np.stack([_column(msgs, [k], channel) for k in ("x", "y", "heading")], axis=-1)
    return times, pose


def drive_log_from_flight_log(log: FlightRecorderLog, *, battery_volts: float | None = None) -> DriveLog:
    """The drive signals of a FlightRecorder log (the quickstart's channels, see the module doc).

    Args:
        log: a decoded log (complete or partial).
        battery_volts: voltage to use when the log has no ``MECANUM_COMMAND`` (V); ``None`` = required.

    Raises:
        LogFormatError: no ``TWO_DEAD_WHEEL_INPUTS`` messages, a message without an expected field, or no
            voltage at all.
    """
    inputs = log.messages.get("TWO_DEAD_WHEEL_INPUTS", [])
    if not inputs:
        raise LogFormatError(f"log has no TWO_DEAD_WHEEL_INPUTS messages; channels: {sorted(log.messages)}")
    ch = "TWO_DEAD_WHEEL_INPUTS"
    stamps = np.array([int(_field(m, ["timestamp"], ch, i)) for i, m in enumerate(inputs)], dtype=np.int64)
    t0 = int(stamps[0])
    time_s = (stamps - t0) * 1e-9
    commands = log.messages.get("MECANUM_COMMAND", [])
    cmd_ch = "MECANUM_COMMAND"
    if commands:
        command_time = (_column(commands, ["timestamp"], cmd_ch) - t0) * 1e-9
        powers = np.stack(
            [
                _column(commands, [k], cmd_ch)
                for k in ("leftFrontPower", "leftBackPower", "rightBackPower", "rightFrontPower")
            ],
            axis=-1,
        )
        volts = _column(commands, ["voltage"], cmd_ch)
        last = np.clip(np.searchsorted(command_time, time_s, side="right") - 1, 0, None)
        battery = volts[last]
    elif battery_volts is not None:
        command_time, powers = np.zeros(0), np.zeros((0, 4))
        battery = np.full(len(inputs), float(battery_volts))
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


def read_drive_csv(path: str | Path) -> DriveLog:
    """Read the documented drive CSV (module doc) into a :class:`DriveLog`.

    Without ``heading_rate_rad_per_s`` the rate is the central difference of the unwrapped heading
    (``numpy.gradient``). Times must increase. Powers are the command of each row's loop.

    Args:
        path: the CSV file.

    Raises:
        LogFormatError: unreadable file, missing or unknown columns, a non-numeric or non-finite cell
            (with its line number), fewer than two rows, or times that do not increase.
    """
    path = Path(path)
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        raise LogFormatError(f"{path}: cannot read CSV: {exc.strerror}") from exc
    numbered = [
        (n, line) for n, line in enumerate(lines, start=1) if line.strip() and not line.startswith("#")
    ]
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
    rows = []
    for n, line in numbered[1:]:
        cells = next(csv.reader([line]))
        if len(cells) != len(header):
            raise LogFormatError(
                f"{path}, line {n}: expected {len(header)} cells, got {len(cells)}", offset=n
            )
        try:
            values = [float(c) for c in cells]
        except ValueError as exc:
            raise LogFormatError(f"{path}, line {n}: not a number: {exc}", offset=n) from exc
        if not all(math.isfinite(v) for v in values):
            raise LogFormatError(f"{path}, line {n}: non-finite value in {cells}", offset=n)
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
