"""Reading ramp-logger data: RoadRunner 1.0's tuning JSON, or a CSV, as typed arrays.

The files are those of road-runner-ftc's tuning op modes (commit 1f35428, the tuning code of release
0.1.25). Velocities come out ready to fit: hub velocities with the 16-bit overflow
corrected from the positions (:func:`corrected_velocity`), or, where the file has none (Pinpoint, OTOS),
central differences of the positions (:func:`velocity_from_positions`).

::

    log = read_ramp_log("FIRST/RoadRunner/tuning/forward-ramp/1734000000000.json")
    log.encoders[0].vel_ticks_per_s
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._checks import finite_array
from .._files import check_path, read_json_log, read_log_text
from ..drive.drive_log import (
    BATTERY,
    MOTOR_POWER,
    RATE,
    SPAN,
    SPEED,
    TICKS,
    TIME,
    Plausible,
    encoder_jump_text,
    first_encoder_jump,
)
from ..errors import LogFormatError, ParameterError

#: The hub's velocity register is 16 bits wide: a reported velocity is the true one modulo this (ticks/s).
VELOCITY_WRAP_TICKS_PER_S = 65536

#: Fewest samples a log must hold (a central difference needs three; a fit needs many more).
MIN_SAMPLES = 3

MAX_RAMP_LOG_BYTES = 64 * 2**20
"""Largest ramp log read (bytes, 64 MiB), JSON or CSV: RoadRunner's loggers write a few MB at most (the
simulator's angular ramp, 5 s at 50 Hz with 13 signals, is 107 kB; 20 s at 100 Hz would be under 1 MB), so
a larger file is refused before it is read whole or parsed."""

MAX_JSON_DEPTH = 16
"""Deepest nesting of arrays and objects a JSON ramp log may have: RoadRunner's is 4 (the object, a list
of signals, a signal, its times). Deeper files are refused before parsing, where Python's parser would
end in a RecursionError."""

# kind -> (power keys, encoder groups); a group's keys are <group>EncPositions, <group>EncVels,
# <group>EncFixVels. Forward ramp: one power signal per motor under "powers".
_KINDS = {
    "forward-ramp": (("powers",), ("forward",)),
    "lateral-ramp": (("frontLeftPower", "backLeftPower", "frontRightPower", "backRightPower"), ("perp",)),
    "angular-ramp": (("leftPowers", "rightPowers"), ("left", "right", "par", "perp")),
}
_TYPE_KINDS = {"FORWARD_RAMP": "forward-ramp", "LATERAL_RAMP": "lateral-ramp", "ANGULAR_RAMP": "angular-ramp"}


@dataclass(frozen=True)
class EncoderTrack:
    """One encoder's samples.

    Attributes:
        name: ``"<group><index>"``: ``"forward0"``, ``"perp0"``, ``"par1"``; a CSV column prefix (``"par"``).
        t_s: sample times (n,) (s from the op mode's start), increasing.
        pos_ticks: positions (n,) (ticks, encoder direction applied, as logged).
        raw_vel_ticks_per_s: the logged velocities (n,), or (0,) where the file has none (ticks/s).
        fix_vel: whether the logged velocity wraps at 16 bits (a hub encoder) and was corrected.
        vel_ticks_per_s: the velocity to use (n,) (ticks/s): ``raw_vel_ticks_per_s`` corrected with
            :func:`corrected_velocity` where ``fix_vel``, as logged otherwise, or
            :func:`velocity_from_positions` where none was logged.

    Raises:
        ParameterError: an array that is not numeric and finite.
    """

    name: str
    t_s: np.ndarray
    pos_ticks: np.ndarray
    raw_vel_ticks_per_s: np.ndarray
    fix_vel: bool
    vel_ticks_per_s: np.ndarray

    def __post_init__(self) -> None:
        _check_finite(self, ("t_s", "pos_ticks", "raw_vel_ticks_per_s", "vel_ticks_per_s"))


@dataclass(frozen=True)
class RampLog:
    """A ramp logger's recording.

    Attributes:
        kind: ``"forward-ramp"``, ``"lateral-ramp"`` or ``"angular-ramp"``.
        drive_type: ``"MECANUM"``, ``"TANK"``, or ``""`` where the file does not say (a CSV).
        t_s: the voltage samples' times (n,) (s).
        power: motor powers (n, m) (-1..1), columns as ``power_names``; signed as commanded (the lateral
            ramp's front left is -p).
        power_names: the power columns' names (m,): ``"powers0"`` .. ``"powers3"`` (leftFront, leftBack,
            rightFront, rightBack), ``"frontLeftPower"``, ``"leftPowers0"``, ``"power"`` (a CSV).
        voltage_volts: battery voltage (n,) (V).
        encoders: every encoder (forward / perp / left, right, par, perp), each with n samples.
        ang_vel_rad_per_s: the IMU's x, y, z rates (n, 3) (rad/s) for an angular ramp, else ``None``.
        source: the file read.
        power_t_s: when each row's powers were written (n,) (s): the mean of the motors' stamps (the
            robot writes them one call apart, before it reads the battery and the encoders), or a CSV's
            ``power_t_s`` column; ``None`` (a CSV without it): the ``t_s`` stamps. A power acts from its
            write to the next (zero-order hold).

    Raises:
        ParameterError: an array that is not numeric and finite (:func:`read_ramp_log` checks more).
    """

    kind: str
    drive_type: str
    t_s: np.ndarray
    power: np.ndarray
    power_names: tuple[str, ...]
    voltage_volts: np.ndarray
    encoders: tuple[EncoderTrack, ...]
    ang_vel_rad_per_s: np.ndarray | None
    source: str
    power_t_s: np.ndarray | None = None

    def __post_init__(self) -> None:
        _check_finite(self, ("t_s", "power", "voltage_volts", "ang_vel_rad_per_s", "power_t_s"))

    @property
    def power_times(self) -> np.ndarray:
        """When each power was written (n,) (s): :attr:`power_t_s`, or the voltage's stamps without it."""
        return self.t_s if self.power_t_s is None else self.power_t_s

    def group(self, prefix: str) -> tuple[EncoderTrack, ...]:
        """The encoders whose name starts with ``prefix`` (``"forward"``, ``"par"``)."""
        return tuple(e for e in self.encoders if e.name.startswith(prefix))


def _check_finite(value: object, fields: tuple[str, ...]) -> None:
    """Every array field of ``value`` named in ``fields`` (or ``None``) numeric and finite, so that no fit
    meets a NaN (read_ramp_log's logs are; a log made another way is checked here)."""
    for name in fields:
        if getattr(value, name) is not None:
            finite_array(getattr(value, name), f"{type(value).__name__}.{name}")


def velocity_from_positions(pos_ticks: np.ndarray, t_s: np.ndarray) -> np.ndarray:
    """Velocity (n,) (ticks/s) from positions (n,) (ticks) at times (n,) (s), n >= 2.

    Central differences on the uneven grid, v_i = (x_{i+1} - x_{i-1}) / (t_{i+1} - t_{i-1}), the mean
    velocity over the two intervals around sample i (second-order accurate when the steps are equal);
    one-sided differences (x_1 - x_0) / (t_1 - t_0) and (x_{n-1} - x_{n-2}) / (t_{n-1} - t_{n-2}) at the
    ends.

    Raises:
        ParameterError: shapes differ, fewer than two samples, or times not strictly increasing.
    """
    x = finite_array(pos_ticks, "pos_ticks")
    t = finite_array(t_s, "t_s")
    if x.ndim != 1 or x.shape != t.shape or x.size < 2:
        raise ParameterError(
            f"pos_ticks and t_s must be 1-D of one length >= 2, got shapes {x.shape} and {t.shape}"
        )
    dt = np.diff(t)
    if not np.all(dt > 0.0):
        i = int(np.argmin(dt > 0.0))
        raise ParameterError(f"t_s must increase strictly; t_s[{i + 1}] = {t[i + 1]} after {t[i]}")
    v = np.empty_like(x)
    v[1:-1] = (x[2:] - x[:-2]) / (t[2:] - t[:-2])
    v[0] = (x[1] - x[0]) / dt[0]
    v[-1] = (x[-1] - x[-2]) / dt[-1]
    return v


def corrected_velocity(pos_ticks: np.ndarray, vel_ticks_per_s: np.ndarray, t_s: np.ndarray) -> np.ndarray:
    """Hub velocities (n,) (ticks/s) with the 16-bit overflow undone, from positions (n,) (ticks) at
    times (n,) (s).

    v_i + 65536 k_i with the integer k_i = round((est_i - v_i) / 65536) that brings it nearest the
    finite-difference velocity est_i (:func:`velocity_from_positions`). Exact while |est - true| < 32768
    ticks/s; an unwrapped velocity is returned unchanged. RoadRunner's page first recovers
    k mod 5 from the low bits (the hub's velocity is a multiple of 20 ticks/s) and rounds to 327680;
    that needs hub-made velocities, so this rule, which holds for any velocity, is used instead
    (road-runner-ftc's tuning page, its velocity-overflow fix).

    Raises:
        ParameterError: shapes differ, fewer than two samples, or times not increasing.
    """
    est = velocity_from_positions(pos_ticks, t_s)
    v = finite_array(vel_ticks_per_s, "vel_ticks_per_s")
    if v.shape != est.shape:
        raise ParameterError(f"vel_ticks_per_s has shape {v.shape}, pos_ticks {est.shape}")
    return v + VELOCITY_WRAP_TICKS_PER_S * np.round((est - v) / VELOCITY_WRAP_TICKS_PER_S)


def read_ramp_log(path: str | Path) -> RampLog:
    """A ramp logger's file: RoadRunner 1.0's JSON (``.json``) or this project's CSV (any other name).

    JSON: as ``ForwardRampLogger``, ``LateralRampLogger`` and ``AngularRampLogger`` save it
    (``FIRST/RoadRunner/tuning/<kind>/<epochMillis>.json``). The kind is read from the keys
    (``powers`` + ``forwardEncPositions``; ``frontLeftPower`` ...; ``leftPowers`` ...); ``"type"`` is the
    drive (``"MECANUM"`` / ``"TANK"``, any case), or a kind (``"FORWARD_RAMP"``) that must agree with the
    keys. Every signal is ``{"times": [...], "values": [...]}``; all signals of a log have one length
    (one sample per loop). Encoder groups: ``<group>EncPositions``, ``<group>EncVels`` (a list of
    signals; empty ones for Pinpoint / OTOS), ``<group>EncFixVels`` (booleans).

    CSV (a forward ramp logged another way): a header row, then one row per loop, comma-separated:

    =========================  ====================================================================
    ``t_s``                    time (s), strictly increasing
    ``power``                  the commanded power (-1..1), the same on every motor
    ``voltage``                battery voltage (V)
    ``power_t_s``              optional, when that power was written (s), strictly increasing; absent:
                               at ``t_s``, right after the row's reads (a loop that reads, then
                               writes). A power acts until the next one is written.
    ``<name>_pos_ticks``       one column per forward encoder (``par``, ``par0``, ``left`` ...) (ticks)
    ``<name>_vel_ticks_per_s`` optional, that encoder's velocity (ticks/s); treated as a hub velocity
                               and corrected for the 16-bit overflow (a no-op on a right one); absent
                               or every cell empty: central differences of the positions
    =========================  ====================================================================

    Other columns are ignored. At least :data:`MIN_SAMPLES` rows.

    Both formats refuse the same corruption (the bounds of :mod:`basebot_plan.drive.drive_log`): a power
    outside [-1, 1] (:data:`~basebot_plan.drive.drive_log.POWER_TOLERANCE`), a battery voltage outside
    [:data:`~basebot_plan.drive.drive_log.MIN_BATTERY_VOLTS`,
    :data:`~basebot_plan.drive.drive_log.MAX_BATTERY_VOLTS`], an encoder position past int32, a velocity
    or an encoder step faster than :data:`~basebot_plan.drive.drive_log.MAX_ENCODER_SPEED_TICKS_PER_S`
    (an int32 wrap), an IMU rate past :data:`~basebot_plan.drive.drive_log.MAX_RATE_RAD_PER_S`, a time
    past :data:`~basebot_plan.drive.drive_log.MAX_LOG_TIME_S` or a signal spanning more than
    :data:`~basebot_plan.drive.drive_log.MAX_LOG_SPAN_S`; and a file larger than
    :data:`MAX_RAMP_LOG_BYTES`, or JSON nested deeper than :data:`MAX_JSON_DEPTH`.

    Raises:
        ParameterError: ``path`` is not a str or os.PathLike.
        LogFormatError: the file cannot be read, is too large or not UTF-8, JSON or CSV; a key or column
            is missing or of the wrong type; a signal's times and values, or two signals, differ in
            length; a value is not finite or not plausible (above); times do not increase; fewer than
            :data:`MIN_SAMPLES` samples. The message names the file, the key or column, the value (its
            index or line) and what was expected.
    """
    path = check_path(path, "path")
    if path.suffix.lower() == ".json":
        path, root = read_json_log(path, "ramp log", max_bytes=MAX_RAMP_LOG_BYTES, max_depth=MAX_JSON_DEPTH)
        return _from_json(root, str(path))
    path, text = read_log_text(path, "ramp log", max_bytes=MAX_RAMP_LOG_BYTES)
    return _from_csv(text, str(path))


def _fail(source: str, key: str, message: str) -> LogFormatError:
    return LogFormatError(f"{source}: key '{key}': {message}")


def _array(values: object, source: str, key: str, plausible: Plausible) -> np.ndarray:
    # exact types, read in C (bool is an int subclass and would pass isinstance)
    if not isinstance(values, list) or not set(map(type, values)) <= {int, float}:
        raise _fail(source, key, "must be a list of numbers")
    try:
        out = np.asarray(values, dtype=float)
    except OverflowError:  # an int past the float range: name the first one
        i = next(i for i, v in enumerate(values) if not _fits_float(v))
        bits = values[i].bit_length()
        raise _fail(
            source, key, f"value {i} is an integer of {bits} bits, expected {plausible.expected}"
        ) from None
    bad = plausible.first_bad(out)
    if bad is not None:
        raise _fail(source, key, f"value {bad} is {float(out[bad])}, expected {plausible.expected}")
    return out


def _fits_float(value: int | float) -> bool:
    try:
        float(value)
    except OverflowError:
        return False
    return True


def _signal(obj: object, source: str, key: str, plausible: Plausible) -> tuple[np.ndarray, np.ndarray]:
    if not isinstance(obj, dict) or "times" not in obj or "values" not in obj:
        raise _fail(source, key, 'must be a signal {"times": [...], "values": [...]}')
    times = _array(obj["times"], source, f"{key}.times", TIME)
    values = _array(obj["values"], source, f"{key}.values", plausible)
    if times.size != values.size:
        raise _fail(source, key, f"has {times.size} times but {values.size} values")
    return times, values


def _get(root: dict, key: str, source: str) -> object:
    if key not in root:
        raise _fail(source, key, "missing")
    return root[key]


def _signal_list(root: dict, key: str, source: str) -> list[object]:
    value = _get(root, key, source)
    if not isinstance(value, list) or not value:
        raise _fail(source, key, "must be a non-empty list of signals")
    return value


def _from_json(root: object, source: str) -> RampLog:
    if not isinstance(root, dict):
        raise LogFormatError(f"{source}: expected a JSON object, got {type(root).__name__}")
    kind = next((k for k, (power_keys, _) in _KINDS.items() if power_keys[0] in root), None)
    if kind is None:
        keys = ", ".join(repr(keys[0]) for keys, _ in _KINDS.values())
        raise LogFormatError(f"{source}: not a ramp log: none of the keys {keys}")
    drive_type = _get(root, "type", source)
    if not isinstance(drive_type, str):
        raise _fail(source, "type", f"must be a string, got {drive_type!r}")
    drive_type = drive_type.upper()
    if drive_type in _TYPE_KINDS:
        if _TYPE_KINDS[drive_type] != kind:
            raise _fail(source, "type", f"says {drive_type} but the keys are those of a {kind} log")
        drive_type = ""
    elif drive_type not in ("MECANUM", "TANK"):
        raise _fail(source, "type", f"is {drive_type!r}, expected MECANUM or TANK")

    power_keys, groups = _KINDS[kind]
    lengths: dict[str, int] = {}
    powers, names, power_times = [], [], []
    for key in power_keys:
        signals = _signal_list(root, key, source) if key in ("powers", "leftPowers", "rightPowers") else None
        for i, obj in enumerate(signals if signals is not None else [_get(root, key, source)]):
            name = f"{key}{i}" if signals is not None else key
            times, values = _signal(obj, source, name, MOTOR_POWER)
            power_times.append(times)
            powers.append(values)
            names.append(name)
            lengths[name] = values.size
    t_s, volts = _signal(_get(root, "voltages", source), source, "voltages", BATTERY)
    lengths["voltages"] = volts.size
    encoders = []
    for group in groups:
        positions = _encoder_positions(root, group, kind, source)
        vels = _get(root, f"{group}EncVels", source)
        fixes = _get(root, f"{group}EncFixVels", source)
        if not isinstance(vels, list) or len(vels) != len(positions):
            raise _fail(source, f"{group}EncVels", f"must be a list of {len(positions)} signals")
        if (
            not isinstance(fixes, list)
            or len(fixes) != len(positions)
            or not all(isinstance(f, bool) for f in fixes)
        ):
            raise _fail(source, f"{group}EncFixVels", f"must be a list of {len(positions)} booleans")
        for i, (pos_obj, vel_obj, fix) in enumerate(zip(positions, vels, fixes, strict=True)):
            t, pos = _signal(pos_obj, source, f"{group}EncPositions[{i}]", TICKS)
            _, vel = _signal(vel_obj, source, f"{group}EncVels[{i}]", SPEED)
            if vel.size not in (0, pos.size):
                raise _fail(source, f"{group}EncVels[{i}]", f"has {vel.size} samples, positions {pos.size}")
            lengths[f"{group}EncPositions[{i}]"] = pos.size
            key = f"{group}EncPositions[{i}]"
            encoders.append((f"{group}{i}", t, pos, vel, fix, f"key '{key}.times'", _json_where(key)))
    ang = None
    if kind == "angular-ramp":
        rates = _signal_list(root, "angVels", source)
        if len(rates) != 3:
            raise _fail(source, "angVels", f"must hold 3 signals (x, y, z), got {len(rates)}")
        ang = np.column_stack([_signal(r, source, f"angVels[{i}]", RATE)[1] for i, r in enumerate(rates)])
        lengths["angVels"] = ang.shape[0]
    _common_length(lengths, source, "key")
    _check_times(t_s, source, "key 'voltages.times'")
    power_t_s = np.mean(power_times, axis=0)
    _check_times(power_t_s, source, f"key '{power_keys[0]}' times (the mean of the motors')")
    return RampLog(
        kind=kind,
        drive_type=drive_type,
        t_s=t_s,
        power=np.column_stack(powers),
        power_names=tuple(names),
        voltage_volts=volts,
        encoders=tuple(_track(*e, source) for e in encoders),
        ang_vel_rad_per_s=ang,
        source=source,
        power_t_s=power_t_s,
    )


def _encoder_positions(root: dict, group: str, kind: str, source: str) -> list[object]:
    """A group's position signals. An angular ramp records the drive encoders (left, right) or the dead
    wheels (par, perp), whichever the robot localizes with, and leaves the others empty; at least one
    pair must be there."""
    key = f"{group}EncPositions"
    if kind != "angular-ramp":
        return _signal_list(root, key, source)
    value = _get(root, key, source)
    if not isinstance(value, list):
        raise _fail(source, key, "must be a list of signals")
    pairs = (("leftEncPositions", "rightEncPositions"), ("parEncPositions", "perpEncPositions"))
    if group == "left" and not any(all(root.get(k) for k in pair) for pair in pairs):
        raise LogFormatError(
            f"{source}: an angular ramp needs the drive encoders (leftEncPositions and rightEncPositions) or "
            "the dead wheels (parEncPositions and perpEncPositions); both pairs are empty or missing"
        )
    return value


def _common_length(lengths: dict[str, int], source: str, what: str) -> None:
    n = lengths["voltages"]
    for name, m in lengths.items():
        if m != n:
            raise LogFormatError(f"{source}: {what} '{name}' has {m} samples but 'voltages' has {n}")
    if n < MIN_SAMPLES:
        raise LogFormatError(f"{source}: {what} 'voltages' has {n} samples, need at least {MIN_SAMPLES}")


def _check_times(t: np.ndarray, source: str, where: str) -> None:
    """Times (n,) that increase strictly and span at most
    :data:`~basebot_plan.drive.drive_log.MAX_LOG_SPAN_S`; ``where`` names them."""
    dt = np.diff(t)
    if not np.all(dt > 0.0):
        i = int(np.argmin(dt > 0.0)) + 1
        raise LogFormatError(f"{source}: {where}: sample {i} at {t[i]} s does not follow {t[i - 1]} s")
    i = SPAN.first_bad(t - t[0])
    if i is not None:
        raise LogFormatError(
            f"{source}: {where}: sample {i} at {float(t[i])} s after {float(t[0])} s; "
            f"expected {SPAN.expected}"
        )


def _json_where(key: str) -> Callable[[int], str]:
    return lambda i: f"key '{key}.values', value {i}"


def _track(name, t, pos, vel, fix, where, pos_where: Callable[[int], str], source) -> EncoderTrack:
    """An encoder's track from its times, positions and logged velocities (or none), checked: times as
    :func:`_check_times` (``where`` names them), no step of the positions further than a wheel turns
    (``pos_where(i)`` names sample i)."""
    _check_times(t, source, where)
    jump = first_encoder_jump(pos, t)
    if jump is not None:
        raise LogFormatError(f"{source}: {pos_where(jump)}: {encoder_jump_text(pos, t, jump)}")
    if vel.size == 0:
        use = velocity_from_positions(pos, t)
    elif fix:
        use = corrected_velocity(pos, vel, t)
    else:
        use = vel
    return EncoderTrack(name, t, pos, vel, bool(fix and vel.size), use)


def _from_csv(text: str, source: str) -> RampLog:
    reader = csv.reader(io.StringIO(text))
    try:
        rows = [(reader.line_num, row) for row in reader]
    except csv.Error as exc:  # a cell longer than csv.field_size_limit()
        n = reader.line_num
        raise LogFormatError(f"{source}, line {n}: not a CSV row: {exc}", offset=n) from exc
    if not rows:
        raise LogFormatError(f"{source}: empty CSV, expected a header row t_s,power,voltage,...")
    header = [h.strip() for h in rows[0][1]]
    body = [(n, r) for n, r in rows[1:] if any(cell.strip() for cell in r)]

    def column(name: str, plausible: Plausible, *, optional: bool = False) -> np.ndarray | None:
        if name not in header:
            if optional:
                return None
            raise LogFormatError(f"{source}: column '{name}' missing (header: {','.join(header)})")
        j = header.index(name)
        cells = [r[j].strip() if j < len(r) else "" for _, r in body]
        if optional and not any(cells):
            return None
        out = np.empty(len(cells))
        for i, cell in enumerate(cells):
            try:
                out[i] = float(cell)
            except ValueError:
                out[i] = math.nan
            if not math.isfinite(out[i]):
                raise LogFormatError(
                    f"{source}: column '{name}', line {body[i][0]}: {cell!r} is not a finite number",
                    offset=body[i][0],
                )
        bad = plausible.first_bad(out)
        if bad is not None:
            raise LogFormatError(
                f"{source}: column '{name}', line {body[bad][0]}: {cells[bad]!r} is not {plausible.expected}",
                offset=body[bad][0],
            )
        return out

    if len(body) < MIN_SAMPLES:
        raise LogFormatError(f"{source}: {len(body)} data rows, need at least {MIN_SAMPLES}")
    t_s, power, volts = column("t_s", TIME), column("power", MOTOR_POWER), column("voltage", BATTERY)
    _check_times(t_s, source, "column 't_s'")
    power_t_s = column("power_t_s", TIME, optional=True)
    if power_t_s is not None:
        _check_times(power_t_s, source, "column 'power_t_s'")
    names = [h[: -len("_pos_ticks")] for h in header if h.endswith("_pos_ticks")]
    if not names:
        raise LogFormatError(f"{source}: no encoder column '<name>_pos_ticks' (header: {','.join(header)})")
    encoders = []
    for name in names:
        pos = column(f"{name}_pos_ticks", TICKS)
        vel = column(f"{name}_vel_ticks_per_s", SPEED, optional=True)
        raw = np.empty(0) if vel is None else vel
        where = _csv_where(f"{name}_pos_ticks", [n for n, _ in body])
        encoders.append(_track(name, t_s, pos, raw, vel is not None, "column 't_s'", where, source))
    return RampLog(
        kind="forward-ramp",
        drive_type="",
        t_s=t_s,
        power=power[:, None],
        power_names=("power",),
        voltage_volts=volts,
        encoders=tuple(encoders),
        ang_vel_rad_per_s=None,
        source=source,
        power_t_s=power_t_s,
    )


def _csv_where(column: str, lines: list[int]) -> Callable[[int], str]:
    return lambda i: f"column '{column}', line {lines[i]}"
