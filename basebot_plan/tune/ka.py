"""k_A with k_S and k_V: from a step test, and from the FlightRecorder log of an ordinary run.

The model is the forward fit's (:mod:`basebot_plan.tune.forward` (1); reference Appendix B.1, §4.2.1,
eq. 28-30): per wheel, the applied volts

    V = p * V_batt = k_S sign(v) + k_V v + k_A a                                       (1)

with v in ticks/s and a in ticks/s^2, fitted by forward.py's integrated-window fit (2), the same code
(``forward.three_term_fit``), over windows [t_i, t_j] on which V is known:

    (1/T) int V dt = k_S (1/T) int sign(v) dt + k_V (x_j - x_i) / T + k_A (v_j - v_i) / T      (2)

**The held power.** A motor keeps the power last written until the next write (a zero-order hold), so
V is a step function that changes where the robot writes, and the windows' volts are its exact
integrals (forward.py's ``volts_integral``), not the trapezoid rule on the samples: that reads each held
power half a loop early, and a lead d puts k_V d into k_A (V(t + d) ~ V + d (k_V a + k_A da/dt)), a
relative k_A error of d / tau with tau = k_A / k_V ~ 0.1 s on the BaseBot: +5 % at a 100 Hz loop,
+10 % at 50 Hz.

**Step test** (:func:`fit_ka_step`): a forward-ramp-format log (RoadRunner's JSON or the CSV of
:func:`~basebot_plan.tune.data.read_ramp_log`) whose power steps instead of ramping: fit_forward with
k_A required, whose held power (``forward.applied_volts``: every write logged, each power from its own
stamp) is already exact; the steps give the acceleration contrast a ramp lacks.

**FlightRecorder log** (:func:`fit_feedforward_flight_log`): the RoadRunner quickstart's
``MECANUM_COMMAND`` {timestamp, voltage, leftFrontPower, leftBackPower, rightBackPower, rightFrontPower}
against its localizer inputs, written every loop (``MecanumDrive.java``, ``TwoDeadWheelLocalizer.java``;
the test writer's schemas in tests/rrlog_writer.py):

- ``MECANUM_LOCALIZER_INPUTS`` {timestamp, leftFront, leftBack, rightBack, rightFront (each a
  ``PositionVelocityPair``: position, velocity in drive-encoder ticks, ticks/s), yaw, pitch, roll}:
  each wheel's own velocity; one fit of all four wheels' windows together, in drive-encoder ticks.
- ``TWO_DEAD_WHEEL_INPUTS`` (par, perp, the IMU's yaw and rates): the robot twist from the wheels'
  velocities and the z rate by the odometry formula of :mod:`basebot_plan.robot.odometry`, each
  wheel's surface speed from it by the kinematics M of :mod:`basebot_plan.robot.kinematics` (eq. 38),
  in the robot file's dead-wheel ticks (in / inPerTick). Three readings see only M's range: the
  wheels' speeds are seen projected, v' = P v with P = M M^+. The part of V off that range drives only
  the wheels against each other (which moves nothing), so V and sign(v) are projected alike: the fit is
  of P V = k_S P sign(v') + k_V v' + k_A a', exact where sign(v') = sign(v) on every wheel. P couples
  the wheels, so a sample is kept only if all four are.

The quickstart writes ``MECANUM_COMMAND`` through ``DownsampledWriter(50 ms)``: at most one message per
50 ms slot, while the robot writes every loop, so most loops' powers are not in the log, and holding a
logged command until the next logged one would be wrong. A logged command gives V over the loop it was
written in only, [t_k, t_{k+1}] between the localizer samples around its timestamp, and the windows
are by default that one loop (``window_s=None``). Inside that loop the previous command acts until the
command's timestamp: where it is in the log (the previous loop's) it is used, else it is taken equal to
this one (ASSUMPTION: the read-to-write time is small against the loop; it is about 2 us in the tests).
An interval longer than ``max_hold_s`` is no loop (the robot was between actions, and wrote zero power
unlogged) and is not used. Logged powers are clipped to [-1, 1], as ``setPower`` clips them; the logged
voltage is the one read before the write, so a battery that sags with the new powers puts a little of
the sag into the fit (0.1 V per unit of summed power: ~0.5 % in the tests).

**Travel.** The windows' travel x_j - x_i is the trapezoid of the logged velocities, not the difference
of two position readings: over one loop (20 ms) a position's noise and its tick (0.024 in on a drive
motor's encoder) divided by the loop is a velocity error of some 50-100 ticks/s, which biases k_V low
and k_S high (errors in the variables: 1.3 % and 5 % in the tests), while the trapezoid's own error,
with the volts constant over the loop (the wheel's speed exponential with time constant tau), is
a dt^2 / (12 tau), which puts k_V dt^2 / (12 tau) into k_A: +0.3 % at 50 Hz.

**Windows.** The fit is forward.py's ``three_term_fit`` on every wheel's samples together: for each wheel,
each run of consecutive known intervals (samples a..b) is followed by a separator sample that is not
kept, so no window crosses an interval whose volts are unknown, and each wheel's times are shifted past
the previous wheel's, so no window joins two wheels; the volts' integral is the held volts' running sum.

Kept samples (forward.py's rule): |v| >= ``min_speed_fraction`` of the fastest wheel speed, and every
power acting in the interval below ``max_power`` in magnitude (saturation).
"""

from __future__ import annotations

import os
import reprlib
from dataclasses import dataclass, replace

import numpy as np

from .._checks import params_or_default, positive_scalar
from ..drive.drive_log import RATE, SPEED, channel_label, checked_field, mecanum_commands, message_times
from ..drive.flight_recorder import FlightRecorderLog, read_flight_recorder_log
from ..errors import LogFormatError, ParameterError
from ..params import RobotParams
from ..robot.kinematics import MecanumKinematics
from ..robot.odometry import TwoDeadWheelLocalizer
from .data import RampLog, read_ramp_log
from .forward import (
    MIN_FIT_SAMPLES,
    BestOfTwoFits,
    FeedforwardFit,
    ForwardFit,
    feedforward_lstsq,
    fit_forward,
    held_volts,
    three_term_fit,
)

#: The localizer channels :func:`fit_feedforward_flight_log` reads, in order of preference.
LOCALIZER_CHANNELS = ("MECANUM_LOCALIZER_INPUTS", "TWO_DEAD_WHEEL_INPUTS")

_WHEELS = ("leftFront", "leftBack", "rightBack", "rightFront")  # FL, BL, BR, FR, the kinematics' order


def _stacked_fit(t, x, v, sign, volts, kept, window_s, source) -> tuple[FeedforwardFit | None, str]:
    """forward.py's three-term fit (2) over every wheel's windows together (module doc, "Windows").

    Args:
        t: sample times (n,) (s); x, v, sign: positions, velocities, sign (n, q) per wheel.
        volts: mean volts per interval (n - 1, q), NaN where unknown; kept: the exclusion rule (n, q).
    """
    dt = np.diff(t)
    columns, shifts, offset = [], [], 0.0
    for i in range(x.shape[1]):
        known = np.isfinite(volts[:, i])
        # each run of known intervals a..b-1: its samples a..b, then a copy of sample b that is not kept
        edges = np.flatnonzero(np.diff(np.concatenate([[0], known.astype(np.int8), [0]])))
        a, b = edges[::2], edges[1::2]
        sizes = b - a + 2
        step = np.arange(sizes.sum()) - np.repeat(np.cumsum(sizes) - sizes, sizes)
        separator = step == np.repeat(sizes - 1, sizes)
        idx = np.repeat(a, sizes) + np.minimum(step, np.repeat(b - a, sizes))
        integral = np.concatenate([[0.0], np.cumsum(np.where(known, volts[:, i], 0.0) * dt)])
        shift = offset - t[0]
        shifts.append(shift)
        held = np.append(np.where(known, volts[:, i], 0.0), 0.0)
        columns.append(
            (
                t[idx] + shift,
                x[idx, i],
                v[idx, i],
                sign[idx, i],
                held[idx],
                kept[idx, i] & ~separator,
                integral[idx],
            )
        )
        offset = t[-1] + shift + 2.0 * window_s + 1.0
    tt, xx, vv, ss, uu, kk, ii = (np.concatenate(c) for c in zip(*columns, strict=True))
    fit, reason = three_term_fit(tt, xx, vv, ss, uu, kk, window_s, source, volts_integral=ii)
    if fit is None or fit.row_t_s is None:
        return fit, reason
    # the rows' times back on the log's clock
    starts = np.array(shifts) + t[0]
    wheel = np.searchsorted(starts, fit.row_t_s, side="right") - 1
    return replace(fit, row_t_s=fit.row_t_s - np.array(shifts)[wheel]), reason


def _two_term_rows(t, x, sign, volts, kept) -> tuple[np.ndarray, np.ndarray]:
    """The two-term fit's rows, one per known interval with both ends kept: its mean sign and mean
    velocity (x_{k+1} - x_k) / (t_{k+1} - t_k) (k, 2), against its mean volts (k,)."""
    use = np.isfinite(volts) & kept[:-1] & kept[1:]
    mean_sign = 0.5 * (sign[:-1] + sign[1:])
    mean_vel = np.diff(x) / np.diff(t)
    return np.column_stack([mean_sign[use], mean_vel[use]]), volts[use]


def _two_term(rows: list[tuple[np.ndarray, np.ndarray]], source: str) -> FeedforwardFit:
    """V = k_S sign(v) + k_V v over every series' rows together (forward.py's least squares)."""
    a = np.concatenate([r[0] for r in rows])
    y = np.concatenate([r[1] for r in rows])
    if y.size < MIN_FIT_SAMPLES:
        raise ParameterError(
            f"{source}: {y.size} loops with known volts and kept samples (all wheels); need {MIN_FIT_SAMPLES}"
        )
    return feedforward_lstsq(a, y, source)


def _check_fraction(name: str, value: object, low_open: bool) -> float:
    ok = isinstance(value, int | float) and not isinstance(value, bool)
    ok = ok and ((0.0 < value <= 1.0) if low_open else (0.0 <= value < 1.0))
    if not ok:
        raise ParameterError(f"{name} must be in {'(0, 1]' if low_open else '[0, 1)'}, got {value!r}")
    return float(value)


def _optional_positive(name: str, value: object) -> float | None:
    return None if value is None else positive_scalar(value, name)


def _default_hold(t: np.ndarray, max_hold_s: float | None) -> float:
    """``max_hold_s``, or ASSUMPTION: twice the median interval (a loop rarely takes twice the usual)."""
    return 2.0 * float(np.median(np.diff(t))) if max_hold_s is None else max_hold_s


def fit_ka_step(
    log: RampLog | str | os.PathLike,
    *,
    min_speed_fraction: float = 0.05,
    max_power: float = 0.99,
    window_s: float = 0.25,
) -> ForwardFit:
    """k_S, k_V and k_A from a step test: a forward-ramp-format log whose power steps (module doc).

    :func:`~basebot_plan.tune.forward.fit_forward` with k_A required: its checks, exclusion rule,
    two-term fit and held-power windowed fit (2).

    Args:
        log: a :class:`~basebot_plan.tune.data.RampLog`, or a file for
            :func:`~basebot_plan.tune.data.read_ramp_log` (RoadRunner's JSON or the CSV).
        min_speed_fraction, max_power, window_s: as :func:`~basebot_plan.tune.forward.fit_forward`.

    Returns:
        A :class:`~basebot_plan.tune.forward.ForwardFit` with its ``three_term`` fit.

    Raises:
        ParameterError: what fit_forward raises (no motion, too few samples, k_V <= 0 ...), and k_A
            that cannot be told (too little acceleration independent of velocity, or too noisy), with
            the reason.
        LogFormatError: the file cannot be read (:func:`~basebot_plan.tune.data.read_ramp_log`).
    """
    if isinstance(log, str | os.PathLike):
        log = read_ramp_log(log)
    return fit_forward(
        log, min_speed_fraction=min_speed_fraction, max_power=max_power, window_s=window_s, require_ka=True
    )


@dataclass(frozen=True)
class FlightLogFit(BestOfTwoFits):
    """:func:`fit_feedforward_flight_log`'s result.

    Attributes:
        two_term: V = k_S sign(v) + k_V v, one row per kept loop of every wheel (k_A read as k_S).
        three_term: forward.py's windowed fit (2) of k_S, k_V, k_A, or ``None`` (``three_term_reason``).
        three_term_reason: why there is no three-term fit, ``""`` where there is.
        localizer: the channel read, ``"MECANUM_LOCALIZER_INPUTS"`` or ``"TWO_DEAD_WHEEL_INPUTS"``.
        t_s: localizer sample times (n,) (s from the first).
        wheel_pos_ticks: the wheels' travel since the first sample (n, 4) FL, BL, BR, FR (ticks): the
            running trapezoid of ``wheel_vel_ticks_per_s`` (module doc, "Travel").
        wheel_vel_ticks_per_s: wheel velocities (n, 4) (ticks/s): the drive encoders', or each wheel's
            surface speed from the dead wheels and the IMU (module doc).
        loop_volts: the mean applied volts over each interval between samples (n - 1, 4) (V), NaN where
            unknown (no command logged in it, or no loop); projected on M's range for dead wheels.
        kept: the samples the exclusion rule keeps (n, 4); a fit's row also needs known loop volts.
        commands: MECANUM_COMMAND messages inside the localizer's time span.
        window_s: the windows' length (s); the shortest interval's half for one-loop windows.
        source: the file (or log) read.
    """

    two_term: FeedforwardFit
    three_term: FeedforwardFit | None
    three_term_reason: str
    localizer: str
    t_s: np.ndarray
    wheel_pos_ticks: np.ndarray
    wheel_vel_ticks_per_s: np.ndarray
    loop_volts: np.ndarray
    kept: np.ndarray
    commands: int
    window_s: float
    source: str


def _drive_encoders(log: FlightRecorderLog):
    """Times (n,) (s from the first sample) and wheel velocities (n, 4) (drive-encoder ticks/s) of
    MECANUM_LOCALIZER_INPUTS, its first stamp (ns), and no projection."""
    messages = log.messages["MECANUM_LOCALIZER_INPUTS"]
    label = channel_label(log, "MECANUM_LOCALIZER_INPUTS")
    t0_ns, t = message_times(messages, label, None, increasing=True)
    vel = np.column_stack([checked_field(messages, [w, "velocity"], label, SPEED) for w in _WHEELS])
    return t0_ns, t, vel, None


def _dead_wheels(log: FlightRecorderLog, robot: RobotParams):
    """Times, wheel velocities (n, 4) (dead-wheel ticks/s) from TWO_DEAD_WHEEL_INPUTS by the odometry
    formula and the kinematics, the first stamp, and the projection P = M M^+ (4, 4)."""
    messages = log.messages["TWO_DEAD_WHEEL_INPUTS"]
    label = channel_label(log, "TWO_DEAD_WHEEL_INPUTS")
    t0_ns, t = message_times(messages, label, None, increasing=True)
    twist = TwoDeadWheelLocalizer(robot).twist(
        *(
            checked_field(messages, names, label, plausible)
            for names, plausible in (
                (["par", "velocity"], SPEED),
                (["perp", "velocity"], SPEED),
                (["zRotationRate"], RATE),
            )
        )
    )
    kinematics = MecanumKinematics.from_drive(robot.drive)
    vel = kinematics.inverse(np.column_stack(twist)) / robot.drive.in_per_tick
    projection = kinematics.inverse(kinematics.forward(np.eye(4)))
    return t0_ns, t, vel, projection


def _flight_log(path_or_log: object) -> tuple[FlightRecorderLog, str]:
    """The log, read where given as a file (path or bytes), and how errors name it."""
    if isinstance(path_or_log, FlightRecorderLog):
        return path_or_log, path_or_log.source or "FlightRecorder log"
    if isinstance(path_or_log, bytes | bytearray | str | os.PathLike):
        source = "<bytes>" if isinstance(path_or_log, bytes | bytearray) else str(path_or_log)
        return read_flight_recorder_log(path_or_log), source
    raise ParameterError(
        f"path_or_log must be a FlightRecorderLog, a path or the log's bytes, got {reprlib.repr(path_or_log)}"
    )


def _wheel_velocities(log: FlightRecorderLog, robot: RobotParams, source: str):
    """The localizer channel read (the first of :data:`LOCALIZER_CHANNELS` in the log), its first stamp
    (ns), times (n,) (s), wheel velocities (n, 4) (ticks/s) and projection (:func:`_drive_encoders`,
    :func:`_dead_wheels`), with at least :data:`MIN_FIT_SAMPLES` samples."""
    channel = next((ch for ch in LOCALIZER_CHANNELS if log.messages.get(ch)), None)
    if channel is None:
        raise LogFormatError(
            f"{source}: no {' or '.join(LOCALIZER_CHANNELS)} messages; channels: {sorted(log.messages)}"
        )
    t0_ns, t, vel, projection = (
        _drive_encoders(log) if channel == LOCALIZER_CHANNELS[0] else _dead_wheels(log, robot)
    )
    if t.size < MIN_FIT_SAMPLES:
        raise ParameterError(f"{source}: {t.size} {channel} samples, need {MIN_FIT_SAMPLES}")
    return channel, t0_ns, t, vel, projection


def _loop_volts(
    log: FlightRecorderLog,
    t0_ns: int,
    t: np.ndarray,
    max_power: float,
    hold: float,
    source: str,
    channel: str,
) -> tuple[np.ndarray, int]:
    """The mean applied volts of each wheel over each interval of the localizer times ``t`` (n - 1, 4)
    (V), from the logged commands held (module doc), NaN where unknown or saturated (a power at or above
    ``max_power``); and the number of commands inside the times' span."""
    cmd_t, cmd_volts, cmd_powers = mecanum_commands(log, t0_ns)
    if cmd_t.size == 0:
        raise LogFormatError(f"{source}: no MECANUM_COMMAND messages; channels: {sorted(log.messages)}")
    cmd_powers = np.clip(cmd_powers, -1.0, 1.0)  # as setPower clips them (module doc)
    span = (cmd_t >= t[0]) & (cmd_t < t[-1])
    if not span.any():
        raise ParameterError(f"{source}: no MECANUM_COMMAND inside the {channel} samples' time span")
    volts = held_volts(t, cmd_t, cmd_powers * cmd_volts[:, None], hold)
    saturated = held_volts(t, cmd_t, (np.abs(cmd_powers) >= max_power).astype(float), hold) > 0.0
    volts[saturated] = np.nan
    return volts, int(span.sum())


def _kept_samples(vel: np.ndarray, min_speed_fraction: float, projected: bool, source: str) -> np.ndarray:
    """The exclusion rule (module doc) on the wheel velocities (n, 4): each wheel's sample, or with the
    dead wheels' projection (``projected``) every wheel's, at least ``min_speed_fraction`` of the fastest."""
    speed_max = float(np.max(np.abs(vel)))
    if speed_max == 0.0:
        raise ParameterError(f"{source}: no motion: every wheel velocity is 0")
    kept = (np.abs(vel) >= min_speed_fraction * speed_max) & (np.abs(vel) > 0.0)
    if projected:
        # P couples the wheels: one that is stopped (static friction, not k_S sign(v)) or whose seen
        # sign may be wrong would leak into the others' rows
        kept &= kept.all(axis=1, keepdims=True)
    return kept


def fit_feedforward_flight_log(
    path_or_log: FlightRecorderLog | str | os.PathLike | bytes,
    robot: RobotParams | None = None,
    *,
    min_speed_fraction: float = 0.05,
    max_power: float = 0.99,
    window_s: float | None = None,
    max_hold_s: float | None = None,
    require_ka: bool = False,
) -> FlightLogFit:
    """k_S, k_V, k_A (and the two-term fit) from a FlightRecorder log of an ordinary run (module doc).

    Args:
        path_or_log: a decoded :class:`~basebot_plan.drive.flight_recorder.FlightRecorderLog`, or a
            ``.log`` file (path or bytes) for
            :func:`~basebot_plan.drive.flight_recorder.read_flight_recorder_log`.
        robot: the robot file's values (inPerTick, parYTicks, perpXTicks, kinematics), used for
            ``TWO_DEAD_WHEEL_INPUTS``; the tuned BaseBot by default.
        min_speed_fraction: samples slower than this fraction of the fastest wheel are dropped, [0, 1).
        max_power: loops with a power at or above this in magnitude are dropped as saturated, (0, 1].
        window_s: the windows' length (s), > 0; ``None``: one loop. Longer windows need every loop's
            command in the log (a quickstart without ``DownsampledWriter`` on MECANUM_COMMAND).
        max_hold_s: the longest interval between localizer samples counted as one loop (s); ``None``:
            twice the median interval (ASSUMPTION).
        require_ka: raise instead of returning ``three_term = None``.

    Returns:
        A :class:`FlightLogFit`, in the localizer's tick units (module doc).

    Raises:
        ParameterError: bad arguments; too few kept loops; no motion; k_V <= 0; with ``require_ka``,
            k_A cannot be told (the reason).
        LogFormatError: the file cannot be read; no localizer channel of :data:`LOCALIZER_CHANNELS`; no
            MECANUM_COMMAND; a missing or non-numeric field, a value that is not plausible (a voltage,
            a power, a velocity or a rate past the bounds of :mod:`basebot_plan.drive.drive_log`), times
            that run backwards or span more than a day (naming the file, channel, message and field).
    """
    robot = params_or_default(robot, RobotParams, "robot")
    min_speed_fraction = _check_fraction("min_speed_fraction", min_speed_fraction, low_open=False)
    max_power = _check_fraction("max_power", max_power, low_open=True)
    window = _optional_positive("window_s", window_s)
    hold = _optional_positive("max_hold_s", max_hold_s)
    log, source = _flight_log(path_or_log)
    channel, t0_ns, t, vel, projection = _wheel_velocities(log, robot, source)
    # the wheels' travel, the running trapezoid of their velocities (module doc, "Travel")
    pos = np.vstack([np.zeros(4), np.cumsum(0.5 * (vel[1:] + vel[:-1]) * np.diff(t)[:, None], axis=0)])
    volts, commands = _loop_volts(log, t0_ns, t, max_power, _default_hold(t, hold), source, channel)
    sign = np.sign(vel)
    if projection is not None:
        volts = volts @ projection.T
        sign = sign @ projection.T
    kept = _kept_samples(vel, min_speed_fraction, projection is not None, source)
    two = _two_term(
        [_two_term_rows(t, pos[:, i], sign[:, i], volts[:, i], kept[:, i]) for i in range(4)], source
    )
    window = 0.5 * float(np.min(np.diff(t))) if window is None else window
    three, reason = _stacked_fit(t, pos, vel, sign, volts, kept, window, source)
    if three is None and require_ka:
        raise ParameterError(f"{source}: k_A cannot be fitted: {reason}")
    return FlightLogFit(
        two_term=two,
        three_term=three,
        three_term_reason=reason,
        localizer=channel,
        t_s=t,
        wheel_pos_ticks=pos,
        wheel_vel_ticks_per_s=vel,
        loop_volts=volts,
        kept=kept,
        commands=commands,
        window_s=window,
        source=source,
    )
