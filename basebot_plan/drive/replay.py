"""Data from the real robot: RoadRunner FlightRecorder logs, a documented CSV, and ReplayDrive.

FlightRecorder ``.log`` layout, checked against the writers' source (repository, path):

- revision 0: acmerobotics/road-runner-ftc ``RoadRunner/src/main/java/com/acmerobotics/roadrunner/ftc/
  LogFile.kt`` (``LogWriter``, ``StructSchema``, ``PrimitiveSchema``, ``EnumSchema``, ``ArraySchema``,
  ``schemaOfClass``) and its byte-exact test ``RoadRunner/src/test/java/com/acmerobotics/roadrunner/ftc/
  LogWriterTest.kt``; the padding bug is road-runner-ftc issue 22 ("ArraySchema writes 4 mysterious empty
  bytes");
- revision 1: acmerobotics/ftc-dashboard ``DashboardCore/src/main/java/com/acmerobotics/dashboard/log/
  LogWriter.kt`` (``VERSION: Short = 1``), ``LogSchemas.kt`` (``EntrySchema.Registry``) and ``LogReader.kt``;
  written by ``FtcDashboard/src/main/java/com/acmerobotics/dashboard/log/FlightRecorder.kt``;
- a reader of both: Mechanical-Advantage/AdvantageScope ``src/hub/dataSources/roadrunnerlog/RRLOGDecoder.ts``.

Every integer is big-endian (``java.nio.ByteBuffer``); a string is an int32 UTF-8 byte count then the bytes::

    file    = "RR" int16 revision (0 or 1), then entries until the end of the file
    entry   = int32 0, string channel name, schema            channel definition (index = count so far)
            | int32 1, int32 channel index, value              message on that channel
    schema  = int32 0, int32 n, n * (string field name, schema)   struct
            | int32 1 int | 2 long | 3 double | 4 string | 5 boolean
            | int32 6, int32 n, n * string constant name           enum (constants in ordinal order)
            | int32 7, schema                                      array of the element schema
    value   = struct: each field's value in the schema's field order; int: int32; long: int64;
              double: float64; string: string; boolean: one byte (0 = false, written 0 or 1);
              enum: int32 ordinal; array: int32 n, then n values

Struct fields are read in the order the schema lists them: revision 0 sorts them by name (a ``TreeMap``),
revision 1 keeps its reflection's order (``associate``, no sorting). Revision 0's quirk: the writer
allocates each definition with ``ArraySchema.encodedSize() = 8 + element`` but ``encode`` writes only the
4-byte tag, and the whole zero-filled buffer is written, so each channel definition is followed by 4 zero
bytes per array schema it contains (nested ones included). Revision 1 sizes arrays as ``4 + element`` and
checks the buffer is full: no padding; tags, entries and values are otherwise the same. A second "RR"
header where an entry would start (entries start with a 0x00 byte) begins a new log (files joined end to
end, as AdvantageScope allows); channel indices restart there.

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
import struct
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import BasebotError, ParameterError
from ..geometry import wrap_angle
from ..params import RobotParams
from ..robot.odometry import TwoDeadWheelLocalizer
from .interface import DriveReading

_MAGIC = b"RR"
_SUPPORTED_REVISIONS = (0, 1)
_PRIMITIVES = {1: "int", 2: "long", 3: "double", 4: "string", 5: "boolean"}
_CLOCK_TOL_S = 1e-6


class LogFormatError(BasebotError):
    """A robot log cannot be read past some point.

    Attributes:
        offset: byte offset (FlightRecorder) or line number (CSV) of the entry that failed.
        entry_index: index of that entry (0 = the first after the header), or ``None``.
        partial: what was read before the failure (a :class:`FlightRecorderLog` with ``error`` set, or
            ``None`` where nothing is usable).
    """

    def __init__(
        self,
        message: str,
        *,
        offset: int | None = None,
        entry_index: int | None = None,
        partial: object = None,
    ):
        super().__init__(message)
        self.offset = offset
        self.entry_index = entry_index
        self.partial = partial


# --- schemas --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class StructSchema:
    """A struct: named fields, in the order they are stored."""

    fields: tuple[tuple[str, object], ...]


@dataclass(frozen=True)
class EnumSchema:
    """An enum: its constants' names, by ordinal."""

    constants: tuple[str, ...]


@dataclass(frozen=True)
class ArraySchema:
    """An array of one element schema."""

    element: object


def _array_count(schema: object) -> int:
    if isinstance(schema, StructSchema):
        return sum(_array_count(s) for _, s in schema.fields)
    if isinstance(schema, ArraySchema):
        return 1 + _array_count(schema.element)
    return 0


class _Truncated(Exception):
    pass


class _Reader:
    """Big-endian reads over a bytes object; raises _Truncated / ValueError on bad data."""

    def __init__(self, data: bytes, offset: int):
        self.data = data
        self.offset = offset

    def take(self, fmt: str, size: int) -> Any:
        if self.offset + size > len(self.data):
            raise _Truncated(f"needs {size} bytes at offset {self.offset}, the file ends at {len(self.data)}")
        value = struct.unpack_from(fmt, self.data, self.offset)[0]
        self.offset += size
        return value

    def count(self, what: str) -> int:
        n = self.take(">i", 4)
        if n < 0:
            raise ValueError(f"negative {what} {n} at offset {self.offset - 4}")
        return n

    def string(self) -> str:
        n = self.count("string length")
        if self.offset + n > len(self.data):
            raise _Truncated(
                f"a string of {n} bytes at offset {self.offset} runs past the end ({len(self.data)})"
            )
        raw = self.data[self.offset : self.offset + n]
        self.offset += n
        return raw.decode("utf-8")

    def schema(self, depth: int = 0) -> object:
        if depth > 64:
            raise ValueError("schemas nested deeper than 64 levels")
        tag = self.take(">i", 4)
        if tag == 0:
            n = self.count("struct field count")
            return StructSchema(tuple((self.string(), self.schema(depth + 1)) for _ in range(n)))
        if tag in _PRIMITIVES:
            return _PRIMITIVES[tag]
        if tag == 6:
            n = self.count("enum constant count")
            return EnumSchema(tuple(self.string() for _ in range(n)))
        if tag == 7:
            return ArraySchema(self.schema(depth + 1))
        raise ValueError(f"unknown schema tag {tag} at offset {self.offset - 4}")

    def value(self, schema: object) -> Any:
        if isinstance(schema, StructSchema):
            return {name: self.value(s) for name, s in schema.fields}
        if schema == "double":
            return self.take(">d", 8)
        if schema == "int":
            return self.take(">i", 4)
        if schema == "long":
            return self.take(">q", 8)
        if schema == "boolean":
            return self.take(">B", 1) != 0
        if schema == "string":
            return self.string()
        if isinstance(schema, EnumSchema):
            ordinal = self.take(">i", 4)
            if not 0 <= ordinal < len(schema.constants):
                raise ValueError(f"enum ordinal {ordinal} outside 0..{len(schema.constants) - 1}")
            return schema.constants[ordinal]
        if isinstance(schema, ArraySchema):
            return [self.value(schema.element) for _ in range(self.count("array length"))]
        raise ValueError(f"unknown schema {schema!r}")


@dataclass(frozen=True)
class FlightRecorderLog:
    """A decoded FlightRecorder log.

    Attributes:
        revision: the file's log revision (0 or 1; the last header's, for joined files).
        schemas: channel name -> schema (:class:`StructSchema`, :class:`EnumSchema`,
            :class:`ArraySchema` or a primitive's name ``"int"``, ``"long"``, ``"double"``, ``"string"``,
            ``"boolean"``).
        messages: channel name -> its messages in file order (struct -> dict, enum -> constant name,
            array -> list, long/int -> int, double -> float).
        error: ``None`` for a complete log, else where and why reading stopped (the messages before it
            are all here).
    """

    revision: int
    schemas: dict[str, object]
    messages: dict[str, list]
    error: str | None = None

    @property
    def complete(self) -> bool:
        """True when the whole file was read."""
        return self.error is None


def read_flight_recorder_log(source: str | Path | bytes, *, strict: bool = True) -> FlightRecorderLog:
    """Decode a RoadRunner FlightRecorder ``.log`` file (path) or its bytes (format in the module doc).

    Args:
        source: a path, or the file's bytes.
        strict: raise on a truncated or corrupt file (default); with False, return what was read before
            the failure with :attr:`FlightRecorderLog.error` set, and warn.

    Raises:
        LogFormatError: not a FlightRecorder log (no "RR" magic, unknown revision), or (strict) truncated
            or corrupt; the error says at which byte offset and entry, and carries the partial log.
    """
    if isinstance(source, (bytes, bytearray)):
        data, name = bytes(source), "<bytes>"
    else:
        name = str(source)
        try:
            data = Path(source).read_bytes()
        except OSError as exc:
            raise LogFormatError(f"{name}: cannot read log file: {exc.strerror}") from exc
    if data[:2] != _MAGIC:
        raise LogFormatError(
            f"{name}: not a FlightRecorder log: expected magic b'RR' and a 16-bit revision, got {data[:4]!r}",
            offset=0,
        )
    schemas: dict[str, object] = {}
    messages: dict[str, list] = {}
    index: list[str] = []
    reader = _Reader(data, 2)
    revision = _header_revision(reader, name)
    entry = 0
    error = None
    while reader.offset < len(data):
        start = reader.offset
        try:
            if data[start : start + 2] == _MAGIC:
                reader.offset += 2
                revision = _header_revision(reader, name)
                index = []
                continue
            kind = reader.take(">i", 4)
            if kind == 0:
                channel = reader.string()
                schema = reader.schema()
                if revision == 0:
                    padding = 4 * _array_count(schema)
                    if reader.take(f">{padding}s", padding) != bytes(padding):
                        raise ValueError(
                            f"expected {padding} zero bytes of revision-0 padding after the "
                            f"definition of {channel!r}"
                        )
                index.append(channel)
                schemas[channel] = schema
                messages.setdefault(channel, [])
            elif kind == 1:
                channel_index = reader.take(">i", 4)
                if not 0 <= channel_index < len(index):
                    raise ValueError(
                        f"message on channel index {channel_index}, but only {len(index)} "
                        "channels are defined"
                    )
                channel = index[channel_index]
                messages[channel].append(reader.value(schemas[channel]))
            else:
                raise ValueError(f"unknown entry type {kind}")
        except LogFormatError:
            raise
        except (_Truncated, ValueError, struct.error, UnicodeDecodeError) as exc:
            kind_text = "truncated" if isinstance(exc, _Truncated) else "corrupt"
            error = f"{name}: {kind_text} log at entry {entry} (byte offset {start}): {exc}"
            partial = FlightRecorderLog(revision, schemas, messages, error)
            if strict:
                raise LogFormatError(error, offset=start, entry_index=entry, partial=partial) from exc
            warnings.warn(error, stacklevel=2)
            return partial
        entry += 1
    return FlightRecorderLog(revision, schemas, messages, error)


def _header_revision(reader: _Reader, name: str) -> int:
    start = reader.offset
    try:
        revision = reader.take(">h", 2)
    except _Truncated as exc:
        raise LogFormatError(f"{name}: truncated log header at byte offset {start}", offset=start) from exc
    if revision not in _SUPPORTED_REVISIONS:
        raise LogFormatError(
            f"{name}: unsupported FlightRecorder log revision {revision} at byte offset "
            f"{start}; expected one of {_SUPPORTED_REVISIONS}",
            offset=start,
        )
    return revision


# --- drive signals ---------------------------------------------------------------------------------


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


# --- replay ----------------------------------------------------------------------------------------


class ReplayDrive:
    """A :class:`~basebot_plan.drive.interface.Drive` that plays a :class:`DriveLog` back.

    :meth:`read` gives the logged sample last at or before the clock; :meth:`wait_until` moves the clock
    (it stays on the last sample past the end); :meth:`write` records the powers a follower asks for,
    which do not change what was logged (the robot's motion is the log's). Compare
    :attr:`written_powers` with the log's ``command_powers``.
    """

    def __init__(self, log: DriveLog):
        if not isinstance(log, DriveLog):
            raise ParameterError(f"log must be a DriveLog, got {log!r}")
        self.log = log
        self.time_s = float(log.time_s[0])
        self._index = 0
        self._written_t: list[float] = []
        self._written: list[np.ndarray] = []

    @classmethod
    def from_file(cls, path: str | Path, *, battery_volts: float | None = None) -> ReplayDrive:
        """A replay of the file at ``path``: a ``.log`` FlightRecorder file or a ``.csv`` drive CSV (by its
        suffix); ``battery_volts`` as for :func:`drive_log_from_flight_log` (ignored for a CSV)."""
        if Path(path).suffix.lower() == ".csv":
            return cls(read_drive_csv(path))
        return cls(drive_log_from_flight_log(read_flight_recorder_log(path), battery_volts=battery_volts))

    @property
    def finished(self) -> bool:
        """True once the clock has passed the last sample."""
        return self.time_s >= float(self.log.time_s[-1])

    def read(self) -> DriveReading:
        """The logged sample last at or before the clock."""
        k, log = self._index, self.log
        return DriveReading(
            time_s=float(log.time_s[k]),
            par_ticks=int(round(log.par_ticks[k])),
            perp_ticks=int(round(log.perp_ticks[k])),
            heading_rad=float(log.heading_rad[k]),
            heading_rate_rad_per_s=float(log.heading_rate_rad_per_s[k]),
            battery_volts=float(log.battery_volts[k]),
            par_vel_ticks_per_s=(
                None if log.par_vel_ticks_per_s is None else float(log.par_vel_ticks_per_s[k])
            ),
            perp_vel_ticks_per_s=(
                None if log.perp_vel_ticks_per_s is None else float(log.perp_vel_ticks_per_s[k])
            ),
        )

    def write(self, powers: np.ndarray) -> None:
        """Record the powers (4,) at the current clock."""
        self._written_t.append(self.time_s)
        self._written.append(np.clip(np.asarray(powers, dtype=float), -1.0, 1.0))

    def wait_until(self, time_s: float) -> None:
        """Move the clock to ``time_s`` (s); a sample logged up to 1 us after it counts as at it (the
        nanosecond timestamps and a loop's k / loop_hz differ by rounding)."""
        self.time_s = max(self.time_s, float(time_s))
        index = int(np.searchsorted(self.log.time_s, self.time_s + _CLOCK_TOL_S, side="right")) - 1
        self._index = max(0, index)

    @property
    def written_powers(self) -> tuple[np.ndarray, np.ndarray]:
        """``(times (W,), powers (W, 4))`` of every :meth:`write` so far."""
        return np.array(self._written_t), np.array(self._written).reshape(-1, 4)


@dataclass(frozen=True)
class ReplayComparison:
    """This project's localizer run over a log, against the robot's own estimate and the plan.

    Attributes:
        time_s: (N,) sensor sample times (s).
        replayed_pose_field: (N, 3) pose from this project's localizer.
        logged_pose_field: (N, 3) the robot's estimate written just after each sample (NaN where none).
        target_pose_field: (N, 3) the target written last before each sample (NaN where none).
        max_position_difference_in: max |replayed - logged| position (in) (NaN without estimates).
        max_heading_difference_rad: max |wrapped replayed - logged| heading (rad) (NaN without).
        max_position_error_to_target_in: max |replayed - target| position (in) (NaN without targets).
        final_position_error_to_target_in: the same at the last sample with a target (NaN without).
    """

    time_s: np.ndarray
    replayed_pose_field: np.ndarray
    logged_pose_field: np.ndarray
    target_pose_field: np.ndarray
    max_position_difference_in: float
    max_heading_difference_rad: float
    max_position_error_to_target_in: float
    final_position_error_to_target_in: float


def _match(times: np.ndarray, poses: np.ndarray, at: np.ndarray, *, after: bool) -> np.ndarray:
    out = np.full((len(at), 3), np.nan)
    if len(times) == 0:
        return out
    if after:
        idx = np.searchsorted(times, at, side="left")
        ok = idx < len(times)
    else:
        idx = np.searchsorted(times, at, side="right") - 1
        ok = idx >= 0
    out[ok] = poses[idx[ok]]
    return out


def _nanmax(values: np.ndarray) -> float:
    finite = values[np.isfinite(values)]
    return float(finite.max()) if finite.size else math.nan


def replay_localization(
    log: DriveLog, robot: RobotParams | None = None, *, initial_pose_field: np.ndarray | None = None
) -> ReplayComparison:
    """Run :class:`~basebot_plan.robot.odometry.TwoDeadWheelLocalizer` (reference §4.7) over ``log``.

    Args:
        log: the drive signals.
        robot: the robot's odometry parameters (tuned BaseBot by default).
        initial_pose_field: (3,) starting pose; default the log's first estimated pose, else the origin.
    """
    logged = _match(log.estimated_time_s, log.estimated_pose_field, log.time_s, after=True)
    target = _match(log.target_time_s, log.target_pose_field, log.time_s, after=False)
    if initial_pose_field is None:
        initial_pose_field = logged[0] if np.all(np.isfinite(logged[0])) else np.zeros(3)
    localizer = TwoDeadWheelLocalizer(robot, initial_pose_field)
    replayed = np.empty((len(log.time_s), 3))
    for k in range(len(log.time_s)):
        replayed[k] = localizer.update(log.par_ticks[k], log.perp_ticks[k], log.heading_rad[k])
    diff = np.hypot(*(replayed[:, :2] - logged[:, :2]).T)
    heading_diff = np.abs(np.asarray(wrap_angle(replayed[:, 2] - np.nan_to_num(logged[:, 2]))))
    heading_diff[np.isnan(logged[:, 2])] = np.nan
    to_target = np.hypot(*(replayed[:, :2] - target[:, :2]).T)
    with_target = np.flatnonzero(np.isfinite(to_target))
    return ReplayComparison(
        time_s=log.time_s,
        replayed_pose_field=replayed,
        logged_pose_field=logged,
        target_pose_field=target,
        max_position_difference_in=_nanmax(diff),
        max_heading_difference_rad=_nanmax(heading_diff),
        max_position_error_to_target_in=_nanmax(to_target),
        final_position_error_to_target_in=float(to_target[with_target[-1]]) if with_target.size else math.nan,
    )
