"""The sampled table of a plan: every state at a fixed period, written to CSV or JSON and read back.

:func:`sample_table` samples a :class:`~basebot_plan.routines.records.RoutinePlan` or a
:class:`~basebot_plan.motion.trajectory.Trajectory` every ``period_s`` seconds (and at the end) into a
:class:`SampledTable`; :func:`export_table` writes that table atomically (a temp file in the target
folder, then ``os.replace``, docs/design.md §7) and :func:`read_table` reads either format back, every
value exactly (floats are written at ``repr`` precision).

Columns (``COLUMNS``, units in the names and in the header's ``units``): time; pose, velocity and
acceleration in the field frame; velocity and acceleration in the robot frame (``acc_robot`` includes
the rotation term, docs/design.md §6); the four wheel speeds and feedforward powers, FL BL BR FR
(:func:`~basebot_plan.motion.trajectory.wheel_powers`: ``(kS sign(v) + kV' v + kA' a) / V_nominal``,
reference eq. 28-30, unclipped); the flywheel target; and an ``activity`` code.

- ``flywheel_ticks_per_s``: for a plan, each shot's ``ticks_per_s`` from the start of the action that
  leads to the shot until the next shot's action begins (kept after the last shot), 0 before the first
  shot's action; for a bare trajectory, 0 throughout.
- ``activity`` (an integer column in both formats): ``ACTIVITY_CODES``, 1 while a shot feeds artifacts
  (its feed slots, one feed time around each artifact's release: the ``"feed"`` part of a volley fired
  stopped, a stretch of the ``"shoot"`` pass of one fired on the move), 2 while intaking (the
  ``"intake"`` part), 0 otherwise; each interval is ``[start, end)``. The exact times are the events
  (:class:`TableEvent`): ``shoot_start``, ``shoot_end``, ``intake_start``, ``intake_end``, and a
  ``release`` at each artifact's planned release (``ShotRecord.release_s``), each with its action's
  index (none for a trajectory).

File formats:

- JSON: ``{"header": {...}, "columns": {name: [values, ...]}, "events": [{"t_s", "kind",
  "action_index"}, ...]}``.
- CSV: a block of comment lines, each ``"# "`` followed by a line of the JSON document
  ``{"header": {...}, "events": [...]}``; then one row of column names; then one row per sample.

The header holds the format and its version, ``basebot_plan.__version__``, what was sampled (and the
routine's name), the period, duration and number of samples, the unit of every column, the activity
codes, the nominal battery voltage of the powers, the robot's values (``dataclasses.asdict``) and their
``robot_sha256`` (SHA-256 of their canonical JSON: sorted keys, no spaces), and the field's name
(a plan's field by default; ``null`` for a trajectory unless given).
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._checks import in_range, optional_instance
from .._files import check_path, read_error, write_atomic
from ..errors import LogFormatError, ParameterError
from ..motion.trajectory import Trajectory, wheel_powers
from ..params import RobotParams
from ..robot.kinematics import MecanumKinematics
from ..routines.records import RoutinePlan

FORMAT_NAME = "basebot-plan sampled table"
FORMAT_VERSION = 1
PERIOD_RANGE_S = (1e-3, 1.0)
"""The sampling periods :func:`sample_table` accepts (s)."""
MAX_SAMPLES = 1_000_000
"""Most rows a table holds (checked before sampling): 1000 s at 1 ms."""
MAX_FILE_BYTES = 1 << 30
"""Largest file :func:`read_table` reads (1 GiB; a full table at repr precision is about 500 MB)."""
FORMATS = ("csv", "json")

_WHEELS = ("fl", "bl", "br", "fr")
_UNITS = {
    "t_s": "s",
    "x_in": "in",
    "y_in": "in",
    "heading_rad": "rad",
    "vx_field_in_per_s": "in/s",
    "vy_field_in_per_s": "in/s",
    "omega_field_rad_per_s": "rad/s",
    "ax_field_in_per_s2": "in/s^2",
    "ay_field_in_per_s2": "in/s^2",
    "alpha_field_rad_per_s2": "rad/s^2",
    "vx_robot_in_per_s": "in/s",
    "vy_robot_in_per_s": "in/s",
    "omega_robot_rad_per_s": "rad/s",
    "ax_robot_in_per_s2": "in/s^2",
    "ay_robot_in_per_s2": "in/s^2",
    "alpha_robot_rad_per_s2": "rad/s^2",
    **{f"{w}_wheel_in_per_s": "in/s" for w in _WHEELS},
    **{f"{w}_power": "fraction of the nominal battery voltage, unclipped" for w in _WHEELS},
    "flywheel_ticks_per_s": "ticks/s",
    "activity": "code (ACTIVITY_CODES)",
}
COLUMNS = tuple(_UNITS)
"""Every column, in file order."""
ACTIVITY_CODES = {0: "none", 1: "shoot", 2: "intake"}
"""The ``activity`` column's codes: what the robot is doing (``"shoot"`` = feeding artifacts)."""
EVENT_KINDS = ("shoot_start", "shoot_end", "intake_start", "intake_end", "release")


@dataclass(frozen=True)
class TableEvent:
    """A marker on the table's clock: ``kind`` (one of ``EVENT_KINDS``) at ``t_s`` (s), in the routine
    action ``action_index``."""

    t_s: float
    kind: str
    action_index: int


@dataclass(frozen=True)
class SampledTable:
    """A sampled plan. Shapes: every column (N,), N = ``header["n_samples"]``.

    Attributes:
        header: the JSON-able header (module docstring): units, version, robot, field, period.
        columns: ``{name: array}`` for every name of ``COLUMNS`` (``activity`` is an int array, the rest
            float).
        events: the shoot and intake markers, in time order.
    """

    header: dict
    columns: dict[str, np.ndarray]
    events: tuple[TableEvent, ...]

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    @property
    def n_samples(self) -> int:
        return int(self.columns["t_s"].size)


def sample_times(duration_s: float, period_s: float) -> np.ndarray:
    """(N,) times ``0, period, 2 period, ...`` up to ``duration_s``, plus ``duration_s`` itself (s)."""
    steps = np.arange(math.floor(duration_s / period_s * (1.0 + 1e-12)) + 1) * period_s
    steps = steps[steps < duration_s - 1e-9 * period_s]
    return np.append(steps, duration_s)


def sample_table(
    plan_or_trajectory: RoutinePlan | Trajectory,
    *,
    period_s: float = 0.01,
    robot: RobotParams | None = None,
    field_name: str | None = None,
) -> SampledTable:
    """The table of a plan or trajectory, sampled every ``period_s`` seconds and at its end.

    Args:
        plan_or_trajectory: a :class:`RoutinePlan` (its trajectory, shots and timeline) or a
            :class:`Trajectory` (flywheel 0, activity 0, no events).
        period_s: sampling period (s), in [1e-3, 1] (``PERIOD_RANGE_S``); at most ``MAX_SAMPLES`` rows.
        robot: the robot for the wheel speeds and powers and the header (the trajectory's by default).
        field_name: the header's field name (a plan's field's name by default, else ``None``).

    Raises:
        ParameterError: a bad argument, or more than ``MAX_SAMPLES`` rows.
    """
    if isinstance(plan_or_trajectory, RoutinePlan):
        plan, trajectory = plan_or_trajectory, plan_or_trajectory.trajectory
    elif isinstance(plan_or_trajectory, Trajectory):
        plan, trajectory = None, plan_or_trajectory
    else:
        raise ParameterError(
            "plan_or_trajectory must be a RoutinePlan or a Trajectory, got "
            f"{type(plan_or_trajectory).__name__}"
        )
    period_s = in_range(period_s, "period_s", *PERIOD_RANGE_S, "s")
    robot = optional_instance(robot, RobotParams, "robot") or trajectory.robot
    if field_name is None and plan is not None:
        field_name = plan.field.name
    if field_name is not None and not isinstance(field_name, str):
        raise ParameterError(f"field_name must be a str or None, got {type(field_name).__name__}")
    n_rows = math.floor(trajectory.duration / period_s) + 2
    if n_rows > MAX_SAMPLES:
        raise ParameterError(
            f"period_s = {period_s:g} s on a {trajectory.duration:.1f} s trajectory needs {n_rows} rows, "
            f"more than {MAX_SAMPLES}; pass a larger period_s"
        )

    t = sample_times(trajectory.duration, period_s)
    sample = trajectory.sample(t)
    kinematics = MecanumKinematics.from_drive(robot.drive)
    columns = dict(
        zip(
            COLUMNS[:16],
            [t, *sample.pose_field.T, *sample.vel_field.T, *sample.acc_field.T]
            + [*sample.vel_robot.T, *sample.acc_robot.T],
            strict=True,
        )
    )
    columns |= zip(COLUMNS[16:20], kinematics.inverse(sample.vel_robot).T, strict=True)
    columns |= zip(COLUMNS[20:24], wheel_powers(sample.vel_robot, sample.acc_robot, robot).T, strict=True)
    events, intervals = _events(plan)
    columns["flywheel_ticks_per_s"] = _flywheel(plan, t)
    activity = np.zeros(t.size, dtype=np.int64)
    for start, end, code in intervals:
        activity[(t >= start) & (t < end)] = code
    columns["activity"] = activity
    columns = {name: np.ascontiguousarray(columns[name]) for name in COLUMNS}
    return SampledTable(_header(plan, trajectory, robot, field_name, period_s, t.size), columns, events)


def _events(plan: RoutinePlan | None) -> tuple[tuple[TableEvent, ...], list[tuple[float, float, int]]]:
    """The plan's volleys (their feed slots and releases) and intake parts: their events, in time order,
    and (start, end, code) intervals."""
    events, intervals = [], []
    if plan is None:
        return (), intervals
    half_slot_s = plan.trajectory.robot.shooter.feed_time_per_artifact_s / 2.0
    for shot in plan.shots:
        if not shot.release_s:
            continue
        start, end = shot.release_s[0] - half_slot_s, shot.release_s[-1] + half_slot_s
        events += [TableEvent(float(start), "shoot_start", shot.index)]
        events += [TableEvent(float(t), "release", shot.index) for t in shot.release_s]
        events += [TableEvent(float(end), "shoot_end", shot.index)]
        intervals.append((start, end, 1))
    for entry in plan.timeline:
        t_s = entry.start_s
        for part in entry.parts:
            if part.what == "intake":
                events += [
                    TableEvent(float(t_s), "intake_start", entry.index),
                    TableEvent(float(t_s + part.duration_s), "intake_end", entry.index),
                ]
                intervals.append((t_s, t_s + part.duration_s, 2))
            t_s += part.duration_s
    return tuple(sorted(events, key=lambda e: e.t_s)), intervals


def _flywheel(plan: RoutinePlan | None, t: np.ndarray) -> np.ndarray:
    """Each shot's ticks/s from the start of its action until the next shot's action begins (N,)."""
    if plan is None or not plan.shots:
        return np.zeros(t.size)
    starts = {entry.index: entry.start_s for entry in plan.timeline}
    begins = np.array([starts[shot.index] for shot in plan.shots])
    ticks = np.array([0.0] + [float(shot.ticks_per_s) for shot in plan.shots])
    return ticks[np.searchsorted(begins, t, side="right")]


def _header(
    plan: RoutinePlan | None,
    trajectory: Trajectory,
    robot: RobotParams,
    field_name: str | None,
    period_s: float,
    n_samples: int,
) -> dict:
    from .._version import __version__

    robot_values = dataclasses.asdict(robot)
    canonical = json.dumps(robot_values, sort_keys=True, separators=(",", ":"), allow_nan=False)
    header = {
        "format": FORMAT_NAME,
        "format_version": FORMAT_VERSION,
        "basebot_plan_version": __version__,
        "source": "RoutinePlan" if plan is not None else "Trajectory",
        "routine": plan.routine.name if plan is not None else None,
        "field": field_name,
        "period_s": period_s,
        "duration_s": trajectory.duration,
        "n_samples": n_samples,
        "units": dict(_UNITS),
        "activity_codes": {str(code): name for code, name in ACTIVITY_CODES.items()},
        "nominal_battery_volts": robot.feedforward.nominal_battery_volts,
        "robot_sha256": hashlib.sha256(canonical.encode()).hexdigest(),
        "robot": robot_values,
    }
    return json.loads(json.dumps(header, allow_nan=False))  # as a file gives it back (tuples -> lists)


def export_table(
    plan_or_trajectory: RoutinePlan | Trajectory,
    path: str | os.PathLike,
    *,
    format: str | None = None,
    period_s: float = 0.01,
    robot: RobotParams | None = None,
    field_name: str | None = None,
) -> Path:
    """Write the :func:`sample_table` of ``plan_or_trajectory`` to ``path``, atomically; returns the path.

    Args:
        plan_or_trajectory, period_s, robot, field_name: as for :func:`sample_table`.
        path: the file; its folder must exist.
        format: ``"csv"`` or ``"json"`` (module docstring); ``None`` takes it from the suffix (.csv, .json).

    Raises:
        ParameterError: a bad argument, an unknown format or suffix, a missing folder, or a file that
            cannot be written (with the OS's reason).
    """
    path = check_path(path, "path")
    kind = _format(path, format)
    folder = path.resolve().parent
    if not folder.is_dir():
        raise ParameterError(f"path's folder {str(folder)!r} does not exist")
    table = sample_table(plan_or_trajectory, period_s=period_s, robot=robot, field_name=field_name)
    events = [dataclasses.asdict(e) for e in table.events]

    def write(handle) -> None:
        text = io.TextIOWrapper(handle, encoding="utf-8", newline="\n")
        if kind == "json":
            columns = {name: values.tolist() for name, values in table.columns.items()}
            json.dump({"header": table.header, "columns": columns, "events": events}, text, allow_nan=False)
        else:
            _write_csv(text, table, events)
        text.flush()
        text.detach()

    write_atomic(path, write)
    return path


def _write_csv(handle, table: SampledTable, events: list[dict]) -> None:
    block = json.dumps({"header": table.header, "events": events}, indent=1, allow_nan=False)
    handle.write("".join(f"# {line}\n" for line in block.splitlines()))
    handle.write(",".join(COLUMNS) + "\n")
    cells = [
        list(map(str if values.dtype.kind == "i" else repr, values.tolist()))
        for values in table.columns.values()
    ]
    handle.writelines(",".join(row) + "\n" for row in zip(*cells, strict=True))


def _format(path: Path, format: str | None) -> str:
    if format is None:
        kind = path.suffix.lower().lstrip(".")
        if kind not in FORMATS:
            raise ParameterError(
                f"path {str(path)!r} must end in .csv or .json (or pass format=), got suffix {path.suffix!r}"
            )
        return kind
    if format not in FORMATS:
        raise ParameterError(f"format must be one of {list(FORMATS)} or None, got {format!r}")
    return format


def read_table(path: str | os.PathLike, *, format: str | None = None) -> SampledTable:
    """Read a table written by :func:`export_table` (CSV or JSON, from the suffix unless ``format``).

    Every column must be present, once, with ``header["n_samples"]`` finite numbers, times increasing
    and activity codes of ``ACTIVITY_CODES``.

    Raises:
        ParameterError: ``path`` is not a path, or the format or suffix is unknown.
        LogFormatError: the file cannot be read, is larger than ``MAX_FILE_BYTES`` or not UTF-8, or its
            content is wrong; the message names the file and what is wrong (``offset`` is the CSV line).
    """
    path = check_path(path, "path")
    kind = _format(path, format)
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise LogFormatError(f"{path}: {size} bytes, more than the {MAX_FILE_BYTES} a table may have")
        text = path.read_bytes().decode("utf-8")
    except (OSError, ValueError) as exc:
        if isinstance(exc, UnicodeDecodeError):
            raise LogFormatError(f"{path}: not UTF-8 text ({exc.reason} at byte {exc.start})") from exc
        raise LogFormatError(f"{path}: cannot read the table: {read_error(exc)}") from exc
    doc, columns = _parse_json(path, text) if kind == "json" else _parse_csv(path, text)
    return _table(path, doc, columns)


def _reject_constant(name: str) -> float:
    raise ValueError(f"{name} is not a finite number")


def _parse_json(path: Path, text: str) -> tuple[dict, dict]:
    try:
        doc = json.loads(text, parse_constant=_reject_constant)
    except ValueError as exc:
        raise LogFormatError(f"{path}: not a JSON table: {exc}") from exc
    if not isinstance(doc, dict) or set(doc) != {"header", "columns", "events"}:
        got = sorted(doc) if isinstance(doc, dict) else type(doc).__name__
        raise LogFormatError(
            f"{path}: expected an object with keys ['columns', 'events', 'header'], got {got}"
        )
    columns = doc.pop("columns")
    if not isinstance(columns, dict):
        raise LogFormatError(f"{path}: 'columns' must be an object of lists, got {type(columns).__name__}")
    _check_names(path, list(columns))
    out = {}
    for name, values in columns.items():
        if not isinstance(values, list):
            raise LogFormatError(f"{path}: column {name!r} must be a list, got {type(values).__name__}")
        for i, value in enumerate(values):
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise LogFormatError(f"{path}: column {name!r}, row {i}: not a number: {value!r}")
        out[name] = np.array(values, dtype=float)
    return doc, out


def _parse_csv(path: Path, text: str) -> tuple[dict, dict]:
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    n_comment = 0
    while n_comment < len(lines) and lines[n_comment].startswith("#"):
        n_comment += 1
    try:
        doc = json.loads("\n".join(line[2:] for line in lines[:n_comment]), parse_constant=_reject_constant)
    except ValueError as exc:
        raise LogFormatError(f"{path}: the '# ' header block is not JSON: {exc}", offset=1) from exc
    if not isinstance(doc, dict) or set(doc) != {"header", "events"}:
        got = sorted(doc) if isinstance(doc, dict) else type(doc).__name__
        raise LogFormatError(
            f"{path}: the header block must hold keys ['events', 'header'], got {got}", offset=1
        )
    if n_comment == len(lines):
        raise LogFormatError(f"{path}: no row of column names after the header block", offset=n_comment + 1)
    names = lines[n_comment].split(",")
    _check_names(path, names, line=n_comment + 1)
    rows = np.empty((len(lines) - n_comment - 1, len(names)))
    for i, line in enumerate(lines[n_comment + 1 :]):
        line_no = n_comment + 2 + i
        cells = line.split(",")
        if len(cells) != len(names):
            raise LogFormatError(
                f"{path}, line {line_no}: {len(cells)} cells, expected {len(names)}",
                offset=line_no,
                entry_index=i,
            )
        for j, cell in enumerate(cells):
            try:
                rows[i, j] = float(cell)
            except ValueError:
                raise LogFormatError(
                    f"{path}, line {line_no}, column {names[j]!r}: not a number: {cell!r}",
                    offset=line_no,
                    entry_index=i,
                ) from None
    return doc, dict(zip(names, rows.T, strict=True))


def _check_names(path: Path, names: list[str], line: int | None = None) -> None:
    where = f"{path}, line {line}" if line is not None else str(path)
    missing = [n for n in COLUMNS if n not in names]
    extra = [n for n in names if n not in _UNITS]
    twice = sorted({n for n in names if names.count(n) > 1})
    if missing or extra or twice:
        raise LogFormatError(
            f"{where}: the columns must be {list(COLUMNS)}; missing {missing}, extra {extra}, twice {twice}",
            offset=line,
        )


def _table(path: Path, doc: dict, columns: dict[str, np.ndarray]) -> SampledTable:
    header, raw_events = doc["header"], doc["events"]
    if not isinstance(header, dict) or header.get("format") != FORMAT_NAME:
        raise LogFormatError(f"{path}: the header's 'format' must be {FORMAT_NAME!r}")
    if header.get("format_version") != FORMAT_VERSION:
        raise LogFormatError(
            f"{path}: format_version {header.get('format_version')!r}, this reader reads {FORMAT_VERSION}"
        )
    n = header.get("n_samples")
    for name, values in columns.items():
        if values.size != n:
            raise LogFormatError(f"{path}: column {name!r} has {values.size} values, the header says {n}")
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            raise LogFormatError(f"{path}: column {name!r}, row {bad[0]}: not finite: {values[bad[0]]}")
    if np.any(np.diff(columns["t_s"]) <= 0.0):
        row = int(np.flatnonzero(np.diff(columns["t_s"]) <= 0.0)[0]) + 1
        raise LogFormatError(f"{path}: t_s does not increase at row {row}")
    activity = columns["activity"]
    if not np.all(np.isin(activity, list(ACTIVITY_CODES))):
        row = int(np.flatnonzero(~np.isin(activity, list(ACTIVITY_CODES)))[0])
        raise LogFormatError(
            f"{path}: activity, row {row}: {activity[row]} is not one of {list(ACTIVITY_CODES)}"
        )
    columns = {name: columns[name] for name in COLUMNS} | {"activity": activity.astype(np.int64)}
    return SampledTable(header, columns, _read_events(path, raw_events))


def _read_events(path: Path, raw: object) -> tuple[TableEvent, ...]:
    if not isinstance(raw, list):
        raise LogFormatError(f"{path}: 'events' must be a list, got {type(raw).__name__}")
    events = []
    for i, event in enumerate(raw):
        ok = (
            isinstance(event, dict)
            and set(event) == {"t_s", "kind", "action_index"}
            and isinstance(event["t_s"], int | float)
            and not isinstance(event["t_s"], bool)
            and event["kind"] in EVENT_KINDS
            and type(event["action_index"]) is int
        )
        if not ok:
            raise LogFormatError(
                f"{path}: events[{i}] must be {{'t_s': seconds, 'kind': one of {list(EVENT_KINDS)}, "
                f"'action_index': int}}, got {event!r}"
            )
        events.append(TableEvent(float(event["t_s"]), event["kind"], event["action_index"]))
    return tuple(events)
