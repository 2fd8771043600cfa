"""Every tuned value of the technical reference, in one place, as frozen dataclasses.

Defaults are the reference's tuned values (section numbers in each class). Anything the reference
does not give is a named field whose docstring line starts with "ASSUMPTION". Units are in field
names: inches, seconds and radians unless the name says otherwise (docs/design.md §1).

A robot file (TOML, see ``problems/robots/basebot.toml``) overrides any field; :func:`load_robot`
reads one, rejecting unknown keys, wrong types and out-of-range values with the key path.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ._files import default_problem_file, read_toml
from .errors import ParameterError, ProblemFileError

IN_PER_FT = 12.0
"""Inches per foot: field positions are inches, the ballistic model works in feet (docs/design.md §1)."""


def _num(
    default: float,
    *,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
) -> Any:
    """A numeric dataclass field with its valid range, checked in ``__post_init__``."""
    return field(default=default, metadata={"gt": gt, "ge": ge, "lt": lt, "le": le})


class _Params:
    """Shared validation: every field is a finite number inside its declared range."""

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            value = getattr(self, f.name)
            where = f"{type(self).__name__}.{f.name}"
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ParameterError(f"{where} must be a number, got {value!r}")
            if not math.isfinite(value):
                raise ParameterError(f"{where} must be finite, got {value}")
            m = f.metadata
            if m.get("gt") is not None and not value > m["gt"]:
                raise ParameterError(f"{where} must be > {m['gt']}, got {value}")
            if m.get("ge") is not None and not value >= m["ge"]:
                raise ParameterError(f"{where} must be >= {m['ge']}, got {value}")
            if m.get("lt") is not None and not value < m["lt"]:
                raise ParameterError(f"{where} must be < {m['lt']}, got {value}")
            if m.get("le") is not None and not value <= m["le"]:
                raise ParameterError(f"{where} must be <= {m['le']}, got {value}")


@dataclass(frozen=True)
class ShooterParams(_Params):
    """Ballistic solver and flywheel (reference §1.4).

    Fields:
        launch_angle_deg: theta, fixed launch angle above horizontal (48 deg; the reference's
            "0.838 rad" is this value rounded, docs/design.md §3).
        target_height_ft: y_target, height of the aim point above the launcher (3.875 ft).
        gravity_ft_per_s2: g (32.2 ft/s^2).
        wheel_diameter_ft: d_wheel, shooter wheel diameter (0.315 ft).
        empirical_factor: k_emp, correction for compression and slip (1.2).
        gearing_constant: k_magic, gearing/conversion constant of eq. 13 (120.0).
        counts_per_motor_rev: C_motor, encoder counts per motor revolution (28).
        gear_ratio: G_r = 30/24 (1.25).
        max_flywheel_ticks_per_s: ASSUMPTION (docs/design.md §3): top flywheel speed of a
            6000 rpm motor at 28 counts/rev, about 2800 ticks/s.
        min_flywheel_ticks_per_s: ASSUMPTION: slowest flywheel speed that launches reliably (0 = none).
        flywheel_headroom_fraction: ASSUMPTION: fraction of the maximum kept in reserve when
            deciding feasibility (0.05 = plan only up to 95 % of the maximum).
        flywheel_max_accel_ticks_per_s2: ASSUMPTION: flywheel spin-up acceleration limit.
        flywheel_max_jerk_ticks_per_s3: ASSUMPTION: flywheel spin-up jerk limit.
        feed_time_per_artifact_s: ASSUMPTION: time the feeder takes to launch one artifact once the
            flywheel is at speed (0.4 s), so a three-ball shot holds the robot 1.2 s.
    """

    launch_angle_deg: float = _num(48.0, gt=0.0, lt=90.0)
    target_height_ft: float = _num(3.875)
    gravity_ft_per_s2: float = _num(32.2, gt=0.0)
    wheel_diameter_ft: float = _num(0.315, gt=0.0)
    empirical_factor: float = _num(1.2, gt=0.0)
    gearing_constant: float = _num(120.0, gt=0.0)
    counts_per_motor_rev: float = _num(28, gt=0.0)
    gear_ratio: float = _num(30 / 24, gt=0.0)
    max_flywheel_ticks_per_s: float = _num(2800.0, gt=0.0)
    min_flywheel_ticks_per_s: float = _num(0.0, ge=0.0)
    flywheel_headroom_fraction: float = _num(0.05, ge=0.0, lt=1.0)
    flywheel_max_accel_ticks_per_s2: float = _num(3000.0, gt=0.0)
    flywheel_max_jerk_ticks_per_s3: float = _num(15000.0, gt=0.0)
    feed_time_per_artifact_s: float = _num(0.4, gt=0.0, le=10.0)

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.min_flywheel_ticks_per_s >= self.max_flywheel_ticks_per_s:
            raise ParameterError(
                f"ShooterParams.min_flywheel_ticks_per_s must be below max_flywheel_ticks_per_s "
                f"({self.max_flywheel_ticks_per_s}), got {self.min_flywheel_ticks_per_s}"
            )

    @property
    def launch_angle_rad(self) -> float:
        """theta in radians, converted from ``launch_angle_deg``."""
        return math.radians(self.launch_angle_deg)

    @property
    def ticks_per_rev(self) -> float:
        """T_rev = C_motor * G_r (eq. 15): 28 * 1.25 = 35 for the tuned values."""
        return self.counts_per_motor_rev * self.gear_ratio

    @property
    def usable_max_flywheel_ticks_per_s(self) -> float:
        """The flywheel speed the planner may ask for: the maximum less the headroom."""
        return self.max_flywheel_ticks_per_s * (1.0 - self.flywheel_headroom_fraction)


@dataclass(frozen=True)
class VisionParams(_Params):
    """Limelight steering assist and empirical speed curve (reference §2.3, §2.5).

    Fields:
        tx_max_deg: t_x,max, half the horizontal field of view (27.25 deg).
        steer_gain_single: k_steer in single-driver mode (0.8).
        steer_gain_dual: k_steer in dual-driver mode (0.4).
        turn_gain: k_turn, base turn speed multiplier of eq. 18 (0.6).
        curve_a: A of eq. 19 (0.2273).
        curve_b: B of eq. 19 (-0.8680), per percent of target area.
        curve_c: C of eq. 19 (0.49).
    """

    tx_max_deg: float = _num(27.25, gt=0.0, lt=90.0)
    steer_gain_single: float = _num(0.8, ge=0.0)
    steer_gain_dual: float = _num(0.4, ge=0.0)
    turn_gain: float = _num(0.6, ge=0.0)
    curve_a: float = _num(0.2273)
    curve_b: float = _num(-0.8680)
    curve_c: float = _num(0.49)


@dataclass(frozen=True)
class FeedforwardParams(_Params):
    """Drive motor feedforward in RoadRunner's tick units (reference §4.2.1, eq. 28).

    volts = ks_volts * sign(v) + kv * v + ka * a with v in ticks/s and a in ticks/s^2; the inch-unit
    gains k'_V = kV / inPerTick and k'_A = kA / inPerTick (eq. 29-30) are on :class:`RobotParams`.

    Fields:
        ks_volts: k_S, static friction (0.7277143118850069 V).
        kv_volts_per_tick_per_s: k_V (0.0005548815688021238 V per tick/s).
        ka_volts_per_tick_per_s2: k_A (0.000055 V per tick/s^2).
        nominal_battery_volts: ASSUMPTION: the battery voltage plans are made for (12 V, a charged
            FTC 12 V pack under load): the feedforward power limit of the planner, the simulator's
            resting voltage and exported powers use it.
    """

    ks_volts: float = _num(0.7277143118850069, ge=0.0)
    kv_volts_per_tick_per_s: float = _num(0.0005548815688021238, gt=0.0)
    ka_volts_per_tick_per_s2: float = _num(0.000055, ge=0.0)
    nominal_battery_volts: float = _num(12.0, gt=0.0)


@dataclass(frozen=True)
class ControllerGains(_Params):
    """Holonomic controller gains (reference §4.3.4, eq. 34-37).

    Position gains are in 1/s (inches of error -> in/s of command; radians -> rad/s); velocity gains
    are dimensionless. The tuned velocity gains are zero: a pure proportional controller.
    """

    axial_gain_per_s: float = _num(5.0, ge=0.0)
    lateral_gain_per_s: float = _num(7.0, ge=0.0)
    heading_gain_per_s: float = _num(6.0, ge=0.0)
    axial_vel_gain: float = _num(0.0, ge=0.0)
    lateral_vel_gain: float = _num(0.0, ge=0.0)
    heading_vel_gain: float = _num(0.0, ge=0.0)


@dataclass(frozen=True)
class MotionLimits(_Params):
    """Motion profile constraints (reference §4.5).

    Each limit has a documented upper bound far beyond any robot (1e4 in/s, 1e5 in/s^2, 1e3 rad/s,
    1e4 rad/s^2, jerks 1e6 rad/s^3 and 1e7 in/s^3), so the planners' arithmetic cannot overflow.

    Fields:
        max_wheel_speed_in_per_s: v_max,wheel (50 in/s), for every wheel at every instant.
        min_accel_in_per_s2: a_min, the largest deceleration along the path (-30 in/s^2).
        max_accel_in_per_s2: a_max (50 in/s^2).
        max_angular_speed_rad_per_s: omega_max (pi rad/s).
        max_angular_accel_rad_per_s2: alpha_max (pi rad/s^2).
        max_angular_jerk_rad_per_s3: ASSUMPTION: jerk limit for ruckig turns (RoadRunner has none).
        max_jerk_in_per_s3: ASSUMPTION: translational jerk limit for ruckig moves.
        feedforward_power_margin: ASSUMPTION: every wheel's feedforward power (kS sign(v) + kV' v +
            kA' a) / V at the nominal battery voltage stays within 1 - margin, leaving the rest for
            feedback (0.05: the reference's own straight-line profile needs at most 0.92).
        traction_coefficient: ASSUMPTION: mu of the tyres on the tiles; the total horizontal
            acceleration stays within mu g (0.7: about 270 in/s^2).
    """

    max_wheel_speed_in_per_s: float = _num(50.0, gt=0.0, le=1e4)
    min_accel_in_per_s2: float = _num(-30.0, lt=0.0, ge=-1e5)
    max_accel_in_per_s2: float = _num(50.0, gt=0.0, le=1e5)
    max_angular_speed_rad_per_s: float = _num(math.pi, gt=0.0, le=1e3)
    max_angular_accel_rad_per_s2: float = _num(math.pi, gt=0.0, le=1e4)
    max_angular_jerk_rad_per_s3: float = _num(4 * math.pi, gt=0.0, le=1e6)
    max_jerk_in_per_s3: float = _num(400.0, gt=0.0, le=1e7)
    feedforward_power_margin: float = _num(0.05, ge=0.0, lt=1.0)
    traction_coefficient: float = _num(0.7, gt=0.0)


@dataclass(frozen=True)
class DriveModel(_Params):
    """Drive geometry in encoder ticks (reference §4.6) and its derived inch values (docs/design.md §3).

    Fields:
        in_per_tick: inches per encoder tick (0.002958762251124946).
        lateral_in_per_tick: lateral inches per tick (0.00237698919596079).
        track_width_ticks: track width in ticks (3651.249759136032).
    """

    in_per_tick: float = _num(0.002958762251124946, gt=0.0)
    lateral_in_per_tick: float = _num(0.00237698919596079, gt=0.0)
    track_width_ticks: float = _num(3651.249759136032, gt=0.0)

    @property
    def track_width_in(self) -> float:
        """w of eq. 38: inPerTick * trackWidthTicks (about 10.80 in; docs/design.md §3)."""
        return self.in_per_tick * self.track_width_ticks

    @property
    def lateral_multiplier(self) -> float:
        """inPerTick / lateralInPerTick (about 1.245), RoadRunner's strafe scale."""
        return self.in_per_tick / self.lateral_in_per_tick


@dataclass(frozen=True)
class OdometryParams(_Params):
    """Two-dead-wheel positions in ticks (reference §4.7).

    Fields:
        par_y_ticks: parallel wheel's fitted y position (-953.3323765076996 ticks; minus the wheel's
            left-positive y, docs/design.md §3).
        perp_x_ticks: perpendicular wheel's x position (-580.0203235462603 ticks).
    """

    par_y_ticks: float = _num(-953.3323765076996)
    perp_x_ticks: float = _num(-580.0203235462603)


@dataclass(frozen=True)
class Footprint(_Params):
    """The robot's outline for field-bound and launch-zone checks.

    Fields:
        length_in: ASSUMPTION: front-to-back size (18 in, the FTC sizing-cube limit).
        width_in: ASSUMPTION: side-to-side size (18 in).
        wall_clearance_in: ASSUMPTION: extra distance kept from every wall (0 = plan for the nominal
            144 in field; 1.5 plans for the measured 141 in).
    """

    length_in: float = _num(18.0, gt=0.0)
    width_in: float = _num(18.0, gt=0.0)
    wall_clearance_in: float = _num(0.0, ge=0.0)

    @property
    def half_diagonal_in(self) -> float:
        """Radius of the circle that holds the footprint at any heading."""
        return 0.5 * math.hypot(self.length_in, self.width_in)


@dataclass(frozen=True)
class SafetyParams(_Params):
    """What a plausible sensor reading is, for the follower's fault checks (docs/design.md §6).

    A reading outside these bounds stops the drive with a DriveFaultError.

    Fields:
        min_battery_volts: ASSUMPTION: lowest plausible battery reading (7 V; a 12 V pack browns
            out the Control Hub near there).
        max_battery_volts: ASSUMPTION: highest plausible battery reading (15 V; a full pack is about
            14 V).
        max_dead_wheel_speed_in_per_s: ASSUMPTION: fastest a dead wheel can plausibly turn (150 in/s;
            the drive's free speed is about 64 in/s at 12 V): a larger count jump in one loop is a fault.
        max_heading_rate_rad_per_s: ASSUMPTION: fastest plausible IMU heading change (15 rad/s; the
            drive spins freely at about 6 rad/s).
    """

    min_battery_volts: float = _num(7.0, gt=0.0)
    max_battery_volts: float = _num(15.0, gt=0.0)
    max_dead_wheel_speed_in_per_s: float = _num(150.0, gt=0.0)
    max_heading_rate_rad_per_s: float = _num(15.0, gt=0.0)

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.min_battery_volts >= self.max_battery_volts:
            raise ParameterError(
                f"SafetyParams.min_battery_volts must be below max_battery_volts "
                f"({self.max_battery_volts}), got {self.min_battery_volts}"
            )


@dataclass(frozen=True)
class RobotParams:
    """Everything that describes one robot. Defaults are the reference's tuned BaseBot."""

    shooter: ShooterParams = field(default_factory=ShooterParams)
    vision: VisionParams = field(default_factory=VisionParams)
    feedforward: FeedforwardParams = field(default_factory=FeedforwardParams)
    gains: ControllerGains = field(default_factory=ControllerGains)
    limits: MotionLimits = field(default_factory=MotionLimits)
    drive: DriveModel = field(default_factory=DriveModel)
    odometry: OdometryParams = field(default_factory=OdometryParams)
    footprint: Footprint = field(default_factory=Footprint)
    safety: SafetyParams = field(default_factory=SafetyParams)

    @property
    def max_traction_accel_in_per_s2(self) -> float:
        """mu g in in/s^2: the traction limit on the total horizontal acceleration (about 270)."""
        return self.limits.traction_coefficient * self.shooter.gravity_ft_per_s2 * IN_PER_FT

    @property
    def kv_volts_per_in_per_s(self) -> float:
        """k'_V = kV / inPerTick (eq. 29)."""
        return self.feedforward.kv_volts_per_tick_per_s / self.drive.in_per_tick

    @property
    def ka_volts_per_in_per_s2(self) -> float:
        """k'_A = kA / inPerTick (eq. 30)."""
        return self.feedforward.ka_volts_per_tick_per_s2 / self.drive.in_per_tick


_SECTION_CLASSES = {
    "shooter": ShooterParams,
    "vision": VisionParams,
    "feedforward": FeedforwardParams,
    "gains": ControllerGains,
    "limits": MotionLimits,
    "drive": DriveModel,
    "odometry": OdometryParams,
    "footprint": Footprint,
    "safety": SafetyParams,
}


def robot_from_mapping(data: dict[str, Any], source: str = "<mapping>") -> RobotParams:
    """Build :class:`RobotParams` from a nested mapping shaped like a robot file.

    Missing sections and keys keep the reference's defaults. Raises :class:`ProblemFileError` naming
    ``source`` and the key path for an unknown section or key, a wrong type, or an out-of-range value.
    """
    sections: dict[str, Any] = {}
    for name, table in data.items():
        if name not in _SECTION_CLASSES:
            expected = sorted(_SECTION_CLASSES)
            raise ProblemFileError(source, name, f"unknown section; expected one of {expected}")
        if not isinstance(table, dict):
            raise ProblemFileError(source, name, f"must be a table, got {table!r}")
        cls = _SECTION_CLASSES[name]
        known = {f.name for f in dataclasses.fields(cls)}
        for key, value in table.items():
            key_path = f"{name}.{key}"
            if key not in known:
                raise ProblemFileError(source, key_path, f"unknown key; expected one of {sorted(known)}")
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ProblemFileError(source, key_path, f"must be a number, got {value!r}")
        try:
            sections[name] = cls(**table)
        except ParameterError as exc:
            bad = next((k for k in table if f".{k} " in str(exc)), "")
            raise ProblemFileError(source, f"{name}.{bad}" if bad else name, str(exc)) from exc
    return RobotParams(**sections)


DEFAULT_ROBOT_PATH = default_problem_file("robots/basebot.toml")
"""``problems/robots/basebot.toml``, shipped inside the package (editable install or wheel): the
reference's robot file, which loads to exactly the defaults."""


def load_robot(path: str | Path, *fragments: str | Path) -> RobotParams:
    """Read a robot file (TOML) into :class:`RobotParams`, with any fragments laid over it.

    The file has one table per section of :class:`RobotParams` (``[shooter]``, ``[drive]`` ...);
    ``problems/robots/basebot.toml`` holds the reference's values and loads to exactly the defaults.
    Each fragment is a robot file holding only some keys (what ``basebot-plan tune`` writes): its keys
    replace those of the files before it, key by key, and every other key keeps its value::

        robot = load_robot("problems/robots/basebot.toml", "tuned-forward.toml")

    Raises:
        ProblemFileError: a file is missing or not TOML (with its line), or has an unknown key, a wrong
            type or an out-of-range value (with the file and the key path); an out-of-range value that
            only the merge makes (a fragment's key against the others) names the last file.
    """
    data = read_toml(path, "robot file")
    robot_from_mapping(data, source=str(path))
    for fragment in fragments:
        more = read_toml(fragment, "robot file")
        robot_from_mapping(more, source=str(fragment))
        for section, table in more.items():
            data[section] = {**data.get(section, {}), **table}
    return robot_from_mapping(data, source=str(fragments[-1] if fragments else path))
