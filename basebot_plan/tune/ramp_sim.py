"""RoadRunner 1.0's ramp loggers run on a :class:`~basebot_plan.drive.sim.SimDrive`: tuning files whose
answer is known.

``ForwardRampLogger``, ``LateralRampLogger`` and ``AngularRampLogger`` of road-runner-ftc (the tuning
code of release 0.1.25) drive the robot with the power ramp (reference Appendix B.1)

    p(t) = min(power_per_s * t, max_power)          (0.1 / s capped at 0.9, RoadRunner's defaults)

on every motor with a sign per motor, and record every loop's powers, the battery voltage and the
encoders. :func:`simulate_ramp` runs the same loop on a ``SimDrive`` whose true robot is given (the
plant of docs/design.md §6: k'_A dv/dt = V p - k_S sign(v) - k'_V v per wheel, V the sagging battery)
and returns the JSON root exactly as the op mode saves it (``FIRST/RoadRunner/tuning/<kind>/*.json``):

- forward-ramp: ``type``, ``powers`` (leftFront, leftBack, rightFront, rightBack: all +p), ``voltages``,
  ``forwardEncPositions``, ``forwardEncVels``, ``forwardEncFixVels`` (the parallel dead wheel);
- lateral-ramp: ``type``, ``frontLeftPower`` (-p), ``backLeftPower`` (+p), ``frontRightPower`` (+p),
  ``backRightPower`` (-p) (strafe left), ``voltages``, ``perpEncPositions``, ``perpEncVels``,
  ``perpEncFixVels``;
- angular-ramp: ``type``, ``leftPowers`` (-p), ``rightPowers`` (+p) (turn counter-clockwise),
  ``voltages``, ``left/right/par/perpEncPositions``, ``...EncVels``, ``...EncFixVels`` and ``angVels``
  (the IMU's x, y, z rates, rad/s).

Every signal is ``{"times": [...], "values": [...]}``; ``"type"`` is ``"MECANUM"`` (the enum's name,
which is what the robot's JSON writer puts there). The robot is the BaseBot's: two dead wheels, the
parallel one the forward encoder and the perpendicular one the lateral encoder, both in hub ports.

The loop, as the op modes run it (one ``MidpointTimer``): the four power writes, one voltage read, one
bulk read of the hub (and, for the angular ramp, one IMU read), each a hardware call; each recorded
value is stamped with the midpoint of its call (the timer's split since the previous call's end), and
each power is ``p(t)`` at its call's start. The simulator's calls take ``1 / (loop_hz * calls)`` each,
times a uniform jitter ``1 +- loop_jitter_fraction``; ASSUMPTION: a write acts, and a read takes its
value, at its call's midpoint (the time its stamp says). So a loop's power, voltage, encoder and IMU
samples are one call apart (3.3 ms at 50 Hz), as on the robot: a fit that pairs them by index reads
that lag into its acceleration term.

Readings (reference §4.7 for the dead wheels, docs/design.md §3):

- dead-wheel positions: ``SimDrive``'s (noise, then whole ticks);
- hub velocities: the encoder's velocity (plus noise), rounded to a multiple of
  :data:`HUB_VELOCITY_STEP_TICKS_PER_S` and wrapped to a signed 16-bit number, as the hub reports them
  (the rule RoadRunner's overflow fix assumes); ``hub_velocity=False`` records none (Pinpoint, OTOS);
- drive-motor encoders (angular ramp): the wheel's surface position times ``motor_ticks_per_in``;
- battery voltage: ``SimDrive``'s sagging battery, rounded to ``voltage_resolution_volts``;
- IMU: z rate = the yaw rate, x and y rates white noise.

:func:`write_ramp_json` writes a root as the robot does (Jackson's default pretty printer);
:func:`write_ramp_csv` writes a forward ramp as the CSV that
:func:`~basebot_plan.tune.data.read_ramp_log` documents. :func:`make_sample_files` regenerates the
sample files of ``tests/data`` (see its README).
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import math
from pathlib import Path
from types import MappingProxyType

import numpy as np

from .._checks import (
    in_range,
    instance_of,
    integer_in,
    nonnegative_scalar,
    params_or_default,
    positive_scalar,
)
from .._files import check_path, write_atomic
from ..drive.sim import SimDrive
from ..errors import ParameterError
from ..params import RobotParams
from .data import VELOCITY_WRAP_TICKS_PER_S

RAMP_KINDS = ("forward-ramp", "lateral-ramp", "angular-ramp")
"""The ramp loggers :func:`simulate_ramp` runs (their folder names on the robot)."""

HUB_VELOCITY_STEP_TICKS_PER_S = 20
"""ASSUMPTION: the hub's velocity is a whole multiple of 20 ticks/s (what RoadRunner's overflow fix
relies on to tell the wraps apart)."""

MOTOR_TICKS_PER_IN = 537.7 / (math.pi * 104.0 / 25.4)
"""ASSUMPTION: drive-motor encoder ticks per inch of wheel travel, a goBILDA 5203 312 rpm motor
(537.7 ticks per output revolution) on a 104 mm mecanum wheel: about 41.80 ticks/in."""

MAX_DURATION_S = 120.0
"""The longest ramp :func:`simulate_ramp` runs (s); the ramp reaches its 0.9 cap at 9 s."""

# SimDrive wheel order FL, BL, BR, FR; per kind the op mode's writes in order as (wheel, sign, key, index)
_FL, _BL, _BR, _FR = range(4)
_WRITES = {
    "forward-ramp": (
        (_FL, 1, "powers", 0),
        (_BL, 1, "powers", 1),
        (_FR, 1, "powers", 2),
        (_BR, 1, "powers", 3),
    ),
    "lateral-ramp": (
        (_FL, -1, "frontLeftPower", None),
        (_FR, 1, "frontRightPower", None),
        (_BL, 1, "backLeftPower", None),
        (_BR, -1, "backRightPower", None),
    ),
    "angular-ramp": (
        (_FL, -1, "leftPowers", 0),
        (_BL, -1, "leftPowers", 1),
        (_FR, 1, "rightPowers", 0),
        (_BR, 1, "rightPowers", 1),
    ),
}

# the power keys in the order of the op mode's saved object
_POWER_KEYS = {
    "forward-ramp": ("powers",),
    "lateral-ramp": ("frontLeftPower", "backLeftPower", "frontRightPower", "backRightPower"),
    "angular-ramp": ("leftPowers", "rightPowers"),
}


class _Signal:
    """One recorded signal, as RoadRunner's ``MutableSignal``."""

    def __init__(self) -> None:
        self.times: list[float] = []
        self.values: list[float] = []

    def add(self, time_s: float, value: float) -> None:
        self.times.append(time_s)
        self.values.append(value)

    def as_json(self) -> dict:
        return {"times": self.times, "values": self.values}


class _Recorder:
    """One op mode's signals, filled by its hardware calls on ``drive`` (module docstring)."""

    def __init__(
        self, kind, drive, rng, *, hub_velocity, drive_encoders, motor_ticks_per_in, noise, resolution
    ):
        self.kind, self.drive, self.rng = kind, drive, rng
        self.hub_velocity, self.motor_ticks_per_in = hub_velocity, motor_ticks_per_in
        self.enc_noise, self.imu_noise = noise
        self.resolution = resolution
        self.motors = kind == "angular-ramp" and drive_encoders
        self.groups = {"forward-ramp": ("forward",), "lateral-ramp": ("perp",)}.get(
            kind, ("left", "right", "par", "perp")
        )
        self.counts = {"forward": 1, "perp": 1, "par": 1, "left": 2 * self.motors, "right": 2 * self.motors}
        self.pos = {g: [_Signal() for _ in range(self.counts[g])] for g in self.groups}
        self.vel = {g: [_Signal() for _ in range(self.counts[g])] for g in self.groups}
        self.powers = {key: [_Signal() for w in _WRITES[kind] if w[2] == key] for key in _POWER_KEYS[kind]}
        self.voltages = _Signal()
        self.ang_vels = [_Signal() for _ in range(3)]
        self.applied = np.zeros(4)
        self.reads = [self.read_voltage, self.read_encoders] + (
            [self.read_imu] if kind == "angular-ramp" else []
        )

    def write(self, j: int, time_s: float, power: float) -> None:
        wheel, _, key, index = _WRITES[self.kind][j]
        self.applied[wheel] = power
        self.drive.write(self.applied)
        self.powers[key][index or 0].add(time_s, power)

    def read_voltage(self, time_s: float) -> None:
        volts = self.drive.battery_volts
        if self.resolution > 0.0:
            volts = round(round(volts / self.resolution) * self.resolution, 12)
        self.voltages.add(time_s, volts)

    def read_encoders(self, time_s: float) -> None:
        reading = self.drive.read()
        par = (reading.par_ticks, reading.par_vel_ticks_per_s)
        dead = {"forward": par, "par": par, "perp": (reading.perp_ticks, reading.perp_vel_ticks_per_s)}
        for group in (g for g in self.groups if g in dead):
            ticks, ticks_per_s = dead[group]
            self.pos[group][0].add(time_s, float(ticks))
            if self.hub_velocity:
                self.vel[group][0].add(time_s, float(hub_velocity_reading(ticks_per_s)))
        if self.motors:
            noise = self.rng.normal(0.0, self.enc_noise, 8) if self.enc_noise > 0.0 else np.zeros(8)
            ticks = np.round(self.drive.wheel_position_in * self.motor_ticks_per_in + noise[:4])
            ticks_per_s = hub_velocity_reading(
                self.drive.wheel_vel_in_per_s * self.motor_ticks_per_in + noise[4:]
            )
            for group, wheels in (("left", (_FL, _BL)), ("right", (_FR, _BR))):
                for i, wheel in enumerate(wheels):
                    self.pos[group][i].add(time_s, float(ticks[wheel]))
                    self.vel[group][i].add(time_s, float(ticks_per_s[wheel]))

    def read_imu(self, time_s: float) -> None:
        xy = self.rng.normal(0.0, self.imu_noise, 2) if self.imu_noise > 0.0 else np.zeros(2)
        rates = (float(xy[0]), float(xy[1]), self.drive.read().heading_rate_rad_per_s)
        for signal, rate in zip(self.ang_vels, rates, strict=True):
            signal.add(time_s, rate)

    def root(self) -> dict:
        """The saved object's fields in the op mode's declaration order."""
        root: dict = {"type": "MECANUM"}
        for key, signals in self.powers.items():
            root[key] = (
                signals[0].as_json() if self.kind == "lateral-ramp" else [s.as_json() for s in signals]
            )
        root["voltages"] = self.voltages.as_json()
        for group in self.groups:
            root[f"{group}EncPositions"] = [s.as_json() for s in self.pos[group]]
        for group in self.groups:
            root[f"{group}EncVels"] = [s.as_json() for s in self.vel[group]]
        for group in self.groups:
            root[f"{group}EncFixVels"] = [group in ("left", "right") or self.hub_velocity] * self.counts[
                group
            ]
        if self.kind == "angular-ramp":
            root["angVels"] = [s.as_json() for s in self.ang_vels]
        return root


def hub_velocity_reading(vel_ticks_per_s: np.ndarray | float) -> np.ndarray:
    """What a hub reports for an encoder turning at ``vel_ticks_per_s`` (any shape) (ticks/s).

    The nearest multiple of :data:`HUB_VELOCITY_STEP_TICKS_PER_S`, wrapped to a signed 16-bit number:
    ``((20 round(v / 20) + 32768) mod 65536) - 32768``.

    Returns:
        The readings, same shape, as floats.
    """
    step = HUB_VELOCITY_STEP_TICKS_PER_S
    half = VELOCITY_WRAP_TICKS_PER_S // 2
    v = step * np.round(np.asarray(vel_ticks_per_s, dtype=float) / step)
    return (v + half) % VELOCITY_WRAP_TICKS_PER_S - half


def simulate_ramp(
    kind: str,
    true_robot: RobotParams | None = None,
    *,
    duration_s: float = 10.0,
    loop_hz: float = 50.0,
    loop_jitter_fraction: float = 0.2,
    power_per_s: float = 0.1,
    max_power: float = 0.9,
    seed: int = 0,
    battery_volts: float = 12.8,
    battery_sag_volts_per_power: float = 0.3,
    voltage_resolution_volts: float = 0.001,
    encoder_noise_ticks: float = 0.5,
    imu_noise_rad_per_s: float = 0.002,
    hub_velocity: bool = True,
    drive_encoders: bool = False,
    motor_ticks_per_in: float = MOTOR_TICKS_PER_IN,
) -> dict:
    """Run one of RoadRunner's ramp loggers on a simulated robot; the JSON root it saves (module docstring).

    Args:
        kind: ``"forward-ramp"``, ``"lateral-ramp"`` or ``"angular-ramp"`` (:data:`RAMP_KINDS`).
        true_robot: the robot as it really is (the tuned BaseBot by default; :func:`draw_true_robot`
            draws one away from it).
        duration_s: when the stop button is pressed (s), in (0, :data:`MAX_DURATION_S`]: loops run
            while their start is earlier.
        loop_hz: the mean loop rate (Hz), in [5, 1000].
        loop_jitter_fraction: ASSUMPTION: each hardware call lasts its mean times a uniform factor in
            [1 - j, 1 + j], j in [0, 0.9] (0.2).
        power_per_s, max_power: the ramp p = min(power_per_s t, max_power); RoadRunner's
            ``POWER_PER_SEC`` (0.1 / s, > 0) and ``POWER_MAX`` (0.9, in (0, 1]).
        seed: seed of the loop timing and of every noise (an integer >= 0); the same arguments and
            seed give the same file.
        battery_volts: ASSUMPTION: resting battery voltage (12.8 V, a charged pack), > 0.
        battery_sag_volts_per_power: ASSUMPTION: the battery reads
            ``battery_volts - sag * sum_i |p_i|`` (0.3 V per unit of summed power: 1.1 V at the cap), >= 0.
        voltage_resolution_volts: ASSUMPTION: the voltage read is rounded to this (0.001 V: the hub
            reports millivolts), >= 0 (0: exact).
        encoder_noise_ticks: standard deviation of white noise on each encoder position before it is
            rounded to whole ticks, and on each velocity (ticks/s) before the hub rounds it (0.5), >= 0.
        imu_noise_rad_per_s: standard deviation of white noise on each IMU rate (0.002 rad/s), >= 0.
        hub_velocity: the dead wheels are hub encoders (velocities recorded, ``...FixVels`` true);
            ``False``: a Pinpoint or OTOS (velocity signals empty, ``...FixVels`` false).
        drive_encoders: angular ramp only: also record the drive motors' encoders (``leftEncPositions``:
            leftFront, leftBack; ``rightEncPositions``: rightFront, rightBack). RoadRunner's ``DriveView``
            records either the drive encoders or the dead wheels, never both, so ``False`` (the default)
            gives exactly the file a two-dead-wheel robot saves (the left and right lists empty);
            ``True`` records both, for tests of the drive-encoder fits.
        motor_ticks_per_in: ASSUMPTION: drive-motor encoder ticks per inch of wheel travel
            (:data:`MOTOR_TICKS_PER_IN`), > 0.

    Returns:
        The JSON root (a dict of lists of floats, booleans and signals) as the op mode saves it; write it
        with :func:`write_ramp_json`.

    Raises:
        ParameterError: a bad argument (named, with its value and what was expected).
    """
    if not isinstance(kind, str) or kind not in RAMP_KINDS:
        raise ParameterError(f"kind must be one of {', '.join(RAMP_KINDS)}, got {kind!r}")
    robot = params_or_default(true_robot, RobotParams, "true_robot")
    duration_s = positive_scalar(duration_s, "duration_s", max_abs=MAX_DURATION_S)
    loop_hz = in_range(loop_hz, "loop_hz", 5.0, 1000.0, "Hz")
    jitter = in_range(loop_jitter_fraction, "loop_jitter_fraction", 0.0, 0.9)
    power_per_s = positive_scalar(power_per_s, "power_per_s")
    max_power = positive_scalar(max_power, "max_power", max_abs=1.0)
    seeds = np.random.SeedSequence(integer_in(seed, "seed", 0, 2**63 - 1)).spawn(2)
    noise = (
        nonnegative_scalar(encoder_noise_ticks, "encoder_noise_ticks"),
        nonnegative_scalar(imu_noise_rad_per_s, "imu_noise_rad_per_s"),
    )
    drive = SimDrive(
        robot,
        initial_pose_field=(0.0, 0.0, 0.0),
        battery_volts=battery_volts,
        battery_sag_volts_per_power=battery_sag_volts_per_power,
        encoder_noise_ticks=noise[0],
        imu_noise_rad=noise[1],
        seed=int(seeds[0].generate_state(1)[0]),
    )
    rng = np.random.default_rng(seeds[1])
    recorder = _Recorder(
        kind,
        drive,
        rng,
        hub_velocity=instance_of(hub_velocity, bool, "hub_velocity"),
        drive_encoders=instance_of(drive_encoders, bool, "drive_encoders"),
        motor_ticks_per_in=positive_scalar(motor_ticks_per_in, "motor_ticks_per_in"),
        noise=noise,
        resolution=nonnegative_scalar(voltage_resolution_volts, "voltage_resolution_volts"),
    )
    writes, reads = len(_WRITES[kind]), recorder.reads
    mean_call_s = 1.0 / (loop_hz * (writes + len(reads)))
    t = 0.0
    while t < duration_s:
        spans = mean_call_s * rng.uniform(1.0 - jitter, 1.0 + jitter, writes + len(reads))
        for j in range(writes):
            power = _WRITES[kind][j][1] * min(power_per_s * t, max_power)  # p(t) at the call's start
            mid, t = t + 0.5 * spans[j], t + spans[j]
            drive.wait_until(mid)
            recorder.write(j, mid, power)
        for span, read in zip(spans[writes:], reads, strict=True):
            mid, t = t + 0.5 * span, t + span
            drive.wait_until(mid)
            read(mid)
    return recorder.root()


def draw_true_robot(seed: int, spread: float = 0.15, base: RobotParams | None = None) -> RobotParams:
    """A robot whose ramp-measured values are drawn away from ``base``'s, for fits on known answers.

    k_S, k_V, k_A, ``lateral_in_per_tick``, ``track_width_ticks``, ``par_y_ticks`` and ``perp_x_ticks``
    are each ``base``'s times an independent uniform factor in [1 - spread, 1 + spread]. ``in_per_tick``
    is kept: the push test measures it, not a ramp (and the tick-unit values are relative to it).

    Args:
        seed: seed of the draw (an integer >= 0).
        spread: the largest relative change, in [0, 0.5].
        base: the robot drawn around (the tuned BaseBot by default).

    Returns:
        The drawn robot (a new ``RobotParams``).

    Raises:
        ParameterError: a bad argument.
    """
    seed = integer_in(seed, "seed", 0, 2**63 - 1)
    spread = in_range(spread, "spread", 0.0, 0.5)
    base = params_or_default(base, RobotParams, "base")
    f = np.random.default_rng(seed).uniform(1.0 - spread, 1.0 + spread, 7).tolist()
    ff, drive, odo = base.feedforward, base.drive, base.odometry
    return dataclasses.replace(
        base,
        feedforward=dataclasses.replace(
            ff,
            ks_volts=ff.ks_volts * f[0],
            kv_volts_per_tick_per_s=ff.kv_volts_per_tick_per_s * f[1],
            ka_volts_per_tick_per_s2=ff.ka_volts_per_tick_per_s2 * f[2],
        ),
        drive=dataclasses.replace(
            drive,
            lateral_in_per_tick=drive.lateral_in_per_tick * f[3],
            track_width_ticks=drive.track_width_ticks * f[4],
        ),
        odometry=dataclasses.replace(
            odo, par_y_ticks=odo.par_y_ticks * f[5], perp_x_ticks=odo.perp_x_ticks * f[6]
        ),
    )


def with_finer_encoders(robot: RobotParams, factor: float) -> RobotParams:
    """The same robot with dead-wheel encoders ``factor`` times finer (more ticks per inch).

    Every tick-unit value changes and the physics does not: ``in_per_tick``, ``lateral_in_per_tick``,
    k_V and k_A (V per tick/s, per tick/s^2) are divided by ``factor``; ``track_width_ticks``,
    ``par_y_ticks`` and ``perp_x_ticks`` multiplied. A factor of 2 or more makes the tuned robot's
    top forward speed (about 18,000 ticks/s) wrap the hub's 16-bit velocity.

    Args:
        robot: the robot.
        factor: ticks of the new encoder per tick of the old, > 0.

    Raises:
        ParameterError: ``robot`` is not a RobotParams or ``factor`` not > 0.
    """
    robot = instance_of(robot, RobotParams, "robot")
    k = positive_scalar(factor, "factor")
    ff, drive, odo = robot.feedforward, robot.drive, robot.odometry
    return dataclasses.replace(
        robot,
        feedforward=dataclasses.replace(
            ff,
            kv_volts_per_tick_per_s=ff.kv_volts_per_tick_per_s / k,
            ka_volts_per_tick_per_s2=ff.ka_volts_per_tick_per_s2 / k,
        ),
        drive=dataclasses.replace(
            drive,
            in_per_tick=drive.in_per_tick / k,
            lateral_in_per_tick=drive.lateral_in_per_tick / k,
            track_width_ticks=drive.track_width_ticks * k,
        ),
        odometry=dataclasses.replace(odo, par_y_ticks=odo.par_y_ticks * k, perp_x_ticks=odo.perp_x_ticks * k),
    )


# --- writing --------------------------------------------------------------------------------------------


def _java_double(x: float) -> str:
    """``x`` as Java's ``Double.toString`` writes it (the robot's JSON): positional in [1e-3, 1e7),
    else ``1.2345E-4``; always with a fraction digit."""
    if x == 0.0 or 1e-3 <= abs(x) < 1e7:
        text = repr(float(x))
        return text if "." in text else text + ".0"
    return (
        np.format_float_scientific(x, unique=True, trim="0", exp_digits=1)
        .replace("e+", "E")
        .replace("e", "E")
    )


def _jackson(value: object, indent: str = "") -> str:
    """``value`` as Jackson's ``DefaultPrettyPrinter`` writes it: objects one key per line indented by two
    spaces, ``"key" : value``, arrays on one line ``[ a, b ]`` (``[ ]`` when empty)."""
    if isinstance(value, dict):
        if not value:
            return "{ }"
        inner = indent + "  "
        body = ",\n".join(f"{inner}{json.dumps(k)} : {_jackson(v, inner)}" for k, v in value.items())
        return "{\n" + body + "\n" + indent + "}"
    if isinstance(value, list | tuple):
        if not value:
            return "[ ]"
        return "[ " + ", ".join(_jackson(v, indent) for v in value) + " ]"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float | np.floating | np.integer):
        if not math.isfinite(value):
            raise ParameterError(f"root holds {value}, which JSON cannot hold")
        return _java_double(float(value))
    if isinstance(value, str):
        return json.dumps(value)
    raise ParameterError(f"root holds a {type(value).__name__} ({value!r}); expected dicts, lists, numbers")


def write_ramp_json(path: str | Path, root: dict) -> Path:
    """Write a ramp logger's JSON root (:func:`simulate_ramp`) to ``path`` as the robot does, atomically.

    The text is that of the robot's writer (Jackson's default pretty printer, numbers as Java doubles),
    which :func:`~basebot_plan.tune.data.read_ramp_log` and RoadRunner's tuning page read.

    Args:
        path: the file (name it ``<epochMillis>.json`` to serve it to RoadRunner's page).
        root: the JSON root: dicts, lists, numbers, booleans and strings.

    Returns:
        The path written.

    Raises:
        ParameterError: ``path`` is not a path or cannot be written (its folder missing); ``root`` is not
            a dict or holds something JSON cannot hold.
    """
    path = check_path(path, "path")
    text = _jackson(instance_of(root, dict, "root"))
    return write_atomic(path, lambda handle: handle.write(text.encode("utf-8")))


def _signals(root: dict, key: str) -> list:
    value = root.get(key)
    if not isinstance(value, list) or not value or not all(isinstance(s, dict) for s in value):
        raise ParameterError(f"root[{key!r}] must be a non-empty list of signals, got {value!r:.80}")
    for i, signal in enumerate(value):
        if not isinstance(signal.get("times"), list) or not isinstance(signal.get("values"), list):
            raise ParameterError(f'root[{key!r}][{i}] must be a signal {{"times": [...], "values": [...]}}')
    return value


def write_ramp_csv(path: str | Path, root: dict) -> Path:
    """Write a forward ramp's JSON root as the CSV of :func:`~basebot_plan.tune.data.read_ramp_log`,
    atomically.

    One row per loop: ``t_s`` (the bulk read's time, that of the encoders; the voltage was read one call
    before), ``power`` (the mean of the four motors' powers that loop), ``power_t_s`` (when they were
    written: the mean of the four writes' stamps, before the reads), ``voltage``, and per forward
    encoder i ``forward<i>_pos_ticks`` and, where the root has velocities, ``forward<i>_vel_ticks_per_s``
    (the hub's raw reading, wrap and all): the names the JSON reader gives the same encoders.

    Args:
        path: the file.
        root: a forward ramp's root (:func:`simulate_ramp` ``("forward-ramp")``).

    Returns:
        The path written.

    Raises:
        ParameterError: ``path`` is not a path or cannot be written; ``root`` is not a forward ramp's, or
            its signals differ in length.
    """
    path = check_path(path, "path")
    root = instance_of(root, dict, "root")
    if "powers" not in root or "forwardEncPositions" not in root:
        raise ParameterError("root must be a forward ramp's (keys 'powers' and 'forwardEncPositions')")
    powers = _signals(root, "powers")
    positions = _signals(root, "forwardEncPositions")
    vels = root.get("forwardEncVels", [])
    if not isinstance(vels, list) or len(vels) != len(positions):
        raise ParameterError(f"root['forwardEncVels'] must be a list of {len(positions)} signals")
    voltages = root.get("voltages")
    if not isinstance(voltages, dict) or not isinstance(voltages.get("values"), list):
        raise ParameterError("root['voltages'] must be a signal")
    columns = {
        "t_s": positions[0]["times"],
        "power": np.mean([s["values"] for s in powers], axis=0).tolist(),
        "power_t_s": np.mean([s["times"] for s in powers], axis=0).tolist(),
        "voltage": voltages["values"],
    }
    for i, (p, v) in enumerate(zip(positions, vels, strict=True)):
        columns[f"forward{i}_pos_ticks"] = p["values"]
        if isinstance(v, dict) and v.get("values"):
            columns[f"forward{i}_vel_ticks_per_s"] = v["values"]
    n = len(columns["t_s"])
    for name, values in columns.items():
        if len(values) != n:
            raise ParameterError(f"root's signal for CSV column {name!r} has {len(values)} samples, t_s {n}")
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(columns)
    writer.writerows(zip(*(map(repr, map(float, values)) for values in columns.values()), strict=True))
    text = out.getvalue()
    return write_atomic(path, lambda handle: handle.write(text.encode("utf-8")))


# --- the sample files of tests/data -------------------------------------------------------------------

SAMPLE_ROBOT_SEED = 12
"""The seed of :func:`draw_true_robot` for the sample files' true robot."""

SAMPLE_SETTINGS = MappingProxyType(
    {
        "forward-ramp": {"duration_s": 5.0, "loop_hz": 50.0, "seed": 1},
        "lateral-ramp": {"duration_s": 5.0, "loop_hz": 50.0, "seed": 2},
        "angular-ramp": {"duration_s": 5.0, "loop_hz": 50.0, "seed": 3},
    }
)
"""The :func:`simulate_ramp` arguments of each sample file (the others are the defaults)."""


def make_sample_files(folder: str | Path) -> tuple[Path, ...]:
    """Write ``sim-forward-ramp.json``, ``sim-lateral-ramp.json`` and ``sim-angular-ramp.json`` into
    ``folder``: made by the simulator, not a real robot (the samples of ``tests/data``)::

        from basebot_plan.tune.ramp_sim import make_sample_files
        make_sample_files("tests/data")

    Each is ``simulate_ramp(kind, draw_true_robot(SAMPLE_ROBOT_SEED), **SAMPLE_SETTINGS[kind])``.

    Returns:
        The three paths.

    Raises:
        ParameterError: ``folder`` is not a path or not a folder.
    """
    folder = check_path(folder, "folder")
    if not folder.is_dir():
        raise ParameterError(f"folder {str(folder)!r} is not a folder")
    robot = draw_true_robot(SAMPLE_ROBOT_SEED)
    return tuple(
        write_ramp_json(folder / f"sim-{kind}.json", simulate_ramp(kind, robot, **SAMPLE_SETTINGS[kind]))
        for kind in RAMP_KINDS
    )
