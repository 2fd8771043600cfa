"""Every tuned value of the technical reference, in one place, as frozen dataclasses.

Defaults are the reference's tuned values (section numbers in each class). Anything the reference
does not give is a named field whose docstring line starts with "ASSUMPTION". Units are in field
names: inches, seconds and radians unless the name says otherwise (docs/design.md §1).

A robot file (TOML, see ``problems/robots/basebot.toml``) overrides any field; :func:`load_robot`
reads one, rejecting unknown keys, wrong types and out-of-range values with the key path.

Two ranges per field. The hard range (``gt``, ``ge``, ``lt``, ``le`` of :func:`_num`) is what the models
can evaluate at all (finite, the right sign, no overflow); every dataclass checks it when it is made, so
code and tests can still describe unusual or broken hardware (a simulated drive whose k_S exceeds its
battery). The plausible range (``plausible``) is what a real FTC robot can have, generous enough for any
of them and for the reference's tuned values; a robot file describes a real robot, so :func:`load_robot`
checks it, and so does :func:`check_plausible`. So do the rules across sections (:func:`_robot_problem`):
the drive must be able to move within the planning voltage, and its track width, strafe multiplier and
dead-wheel positions must be of a robot's size.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ._checks import instance_of
from ._files import default_problem_file, read_toml, toml_key_line
from .errors import ParameterError, ProblemFileError

IN_PER_FT = 12.0
"""Inches per foot: field positions are inches, the ballistic model works in feet (docs/design.md §1)."""

MIN_TOP_SPEED_IN_PER_S = 5.0
"""Slowest plausible top wheel speed (in/s) at the planning voltage, (P - k_S) / k'_V: a drive this slow
takes 30 s to cross the field; the tuned robot's is 57 in/s."""
MIN_STALL_ACCEL_IN_PER_S2 = 5.0
"""Smallest plausible wheel acceleration from rest (in/s^2) at the planning voltage, (P - k_S) / k'_A
(the tuned robot's is 574 in/s^2)."""
TRACK_WIDTH_RANGE_IN = (1.0, 72.0)
"""Plausible w = inPerTick * trackWidthTicks (in): RoadRunner's fitted value can exceed the robot's
18 in, but not half the field (the tuned robot's is 10.8 in)."""
LATERAL_MULTIPLIER_RANGE = (0.2, 5.0)
"""Plausible inPerTick / lateralInPerTick: mecanum strafing loses some distance (the tuned 1.245)."""
MAX_DEAD_WHEEL_OFFSET_IN = 36.0
"""Largest plausible |inPerTick * parYTicks|, |inPerTick * perpXTicks| (in): twice the 18 in robot."""


def _num(
    default: float,
    *,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
    plausible: tuple[float, float],
    unit: str = "",
) -> Any:
    """A numeric dataclass field with its hard range (checked in ``__post_init__``) and its plausible
    range ``[low, high]`` in ``unit`` (checked on robot files; module docstring)."""
    metadata = {"gt": gt, "ge": ge, "lt": lt, "le": le, "plausible": plausible, "unit": unit}
    return field(default=default, metadata=metadata)


class _Params:
    """Shared validation: every field is a finite number inside its hard range."""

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

    def _implausible(self) -> tuple[str, str] | None:
        """(field name, message) of the first field outside its plausible range, or ``None``."""
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            value = getattr(self, f.name)
            low, high = f.metadata["plausible"]
            if not low <= value <= high:
                unit = f" {f.metadata['unit']}" if f.metadata["unit"] else ""
                return f.name, (
                    f"{f.name}={value!r} is outside the plausible range [{low:g}, {high:g}]{unit} of an FTC "
                    f"robot ({type(self).__name__}'s docstring says why)"
                )
        return None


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
        launcher_x_in, launcher_y_in: ASSUMPTION: where the artifact leaves the launcher, in the robot
            frame from the robot's centre (+x forward, +y left; 0, 0: at the centre, as the stationary
            shot planner and ``simulate`` take it). A shot on the move adds the velocity of this point,
            v + omega x R(heading) r, to the artifact's (:mod:`basebot_plan.shots.moving`).
        moving_shot_speed_in_per_s: ASSUMPTION: the speed cap while a volley is fired on the move
            (24 in/s, a little above the intake pass's 20 in/s; docs/design.md §5): slow enough that the
            follower tracks the pass closely, fast enough that the volley costs little time.

    Plausible ranges: a launch angle of 5-85 deg (flatter or steeper reaches no goal); a target within
    12 ft above or below the launcher (a field is 12 ft across; also the hard range, so a 10 ft shot
    cannot come out at 1e-149 ft/s); g within a factor 2 of 32.2 (room for a fitted effective g); a
    0.6-12 in wheel; k_emp and k_magic within two orders of magnitude of 1.2 and 120; 1 to 1e5 counts
    per revolution (an 8192-count encoder read in quadrature) and a 1:100 to 100:1 gear ratio; up to
    1e6 ticks/s (6000 rpm at 8192 counts is 8.2e5), reached in at least 0.1 s; a headroom of at most
    half; a feed time of 0.01 to 10 s; a launcher within 18 in of the centre along each axis (an 18 in
    robot's launcher is within 9 in; twice that for one that reaches out), at most 72 in (half the
    field) as the hard range; a moving-shot speed of 1 to 120 in/s (a fast FTC drive's top speed).
    """

    launch_angle_deg: float = _num(48.0, gt=0.0, lt=90.0, plausible=(5.0, 85.0), unit="deg")
    target_height_ft: float = _num(3.875, ge=-12.0, le=12.0, plausible=(-12.0, 12.0), unit="ft")
    gravity_ft_per_s2: float = _num(32.2, gt=0.0, plausible=(16.0, 64.0), unit="ft/s^2")
    wheel_diameter_ft: float = _num(0.315, gt=0.0, plausible=(0.05, 1.0), unit="ft")
    empirical_factor: float = _num(1.2, gt=0.0, plausible=(0.1, 10.0))
    gearing_constant: float = _num(120.0, gt=0.0, plausible=(1.0, 1e4))
    counts_per_motor_rev: float = _num(28, gt=0.0, plausible=(1.0, 1e5), unit="counts")
    gear_ratio: float = _num(30 / 24, gt=0.0, plausible=(0.01, 100.0))
    max_flywheel_ticks_per_s: float = _num(2800.0, gt=0.0, plausible=(1.0, 1e6), unit="ticks/s")
    min_flywheel_ticks_per_s: float = _num(0.0, ge=0.0, plausible=(0.0, 1e6), unit="ticks/s")
    flywheel_headroom_fraction: float = _num(0.05, ge=0.0, lt=1.0, plausible=(0.0, 0.5))
    flywheel_max_accel_ticks_per_s2: float = _num(3000.0, gt=0.0, plausible=(1.0, 1e7), unit="ticks/s^2")
    flywheel_max_jerk_ticks_per_s3: float = _num(15000.0, gt=0.0, plausible=(1.0, 1e9), unit="ticks/s^3")
    feed_time_per_artifact_s: float = _num(0.4, gt=0.0, le=10.0, plausible=(0.01, 10.0), unit="s")
    launcher_x_in: float = _num(0.0, ge=-72.0, le=72.0, plausible=(-18.0, 18.0), unit="in")
    launcher_y_in: float = _num(0.0, ge=-72.0, le=72.0, plausible=(-18.0, 18.0), unit="in")
    moving_shot_speed_in_per_s: float = _num(24.0, gt=0.0, le=1000.0, plausible=(1.0, 120.0), unit="in/s")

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

    Plausible ranges: a half field of view of 5-60 deg (Limelight 3: 31.25); gains of 0-10 (the
    commands they scale are normalised to 1); |A|, |C| <= 1e6 in the robot code's speed units (the fit's
    own bound on speeds) and |B| <= 7 per %, so that exp(B t_a) stays finite up to t_a = 100 %.
    """

    tx_max_deg: float = _num(27.25, gt=0.0, lt=90.0, plausible=(5.0, 60.0), unit="deg")
    steer_gain_single: float = _num(0.8, ge=0.0, plausible=(0.0, 10.0))
    steer_gain_dual: float = _num(0.4, ge=0.0, plausible=(0.0, 10.0))
    turn_gain: float = _num(0.6, ge=0.0, plausible=(0.0, 10.0))
    curve_a: float = _num(0.2273, plausible=(-1e6, 1e6))
    curve_b: float = _num(-0.8680, plausible=(-7.0, 7.0), unit="per %")
    curve_c: float = _num(0.49, plausible=(-1e6, 1e6))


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

    Plausible ranges: kS of 0-20 V and a battery of 6-16 V (a 12 V pack reads about 14 V full and
    browns out near 7 V); kV and kA in tick units span every encoder (k_V 1e-7 to 10 V per tick/s). What
    they must give in inches is a rule across sections (:func:`check_drivable`): kS below the planning
    voltage P = (1 - feedforward_power_margin) V, a top speed (P - kS) / k'_V of at least
    :data:`MIN_TOP_SPEED_IN_PER_S` and an acceleration from rest (P - kS) / k'_A of at least
    :data:`MIN_STALL_ACCEL_IN_PER_S2`. The hard ranges stay wide: a simulated "true" drive may be one
    that cannot move.
    """

    ks_volts: float = _num(0.7277143118850069, ge=0.0, plausible=(0.0, 20.0), unit="V")
    kv_volts_per_tick_per_s: float = _num(
        0.0005548815688021238, gt=0.0, plausible=(1e-7, 10.0), unit="V per tick/s"
    )
    ka_volts_per_tick_per_s2: float = _num(0.000055, ge=0.0, plausible=(0.0, 10.0), unit="V per tick/s^2")
    nominal_battery_volts: float = _num(12.0, gt=0.0, plausible=(6.0, 16.0), unit="V")


@dataclass(frozen=True)
class ControllerGains(_Params):
    """Holonomic controller gains (reference §4.3.4, eq. 34-37).

    Position gains are in 1/s (inches of error -> in/s of command; radians -> rad/s); velocity gains
    are dimensionless. The tuned velocity gains are zero: a pure proportional controller.

    Plausible ranges: position gains up to 1000/s and velocity gains up to 100, far above any gain an
    FTC loop holds; the bound that matters depends on the loop rate and is the follower's
    (:func:`~basebot_plan.drive.follower.follow` refuses gains its loop cannot hold).
    """

    axial_gain_per_s: float = _num(5.0, ge=0.0, plausible=(0.0, 1000.0), unit="1/s")
    lateral_gain_per_s: float = _num(7.0, ge=0.0, plausible=(0.0, 1000.0), unit="1/s")
    heading_gain_per_s: float = _num(6.0, ge=0.0, plausible=(0.0, 1000.0), unit="1/s")
    axial_vel_gain: float = _num(0.0, ge=0.0, plausible=(0.0, 100.0))
    lateral_vel_gain: float = _num(0.0, ge=0.0, plausible=(0.0, 100.0))
    heading_vel_gain: float = _num(0.0, ge=0.0, plausible=(0.0, 100.0))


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

    Plausible ranges: wheel speeds of 1-500 in/s (the fastest FTC drives free-run near 250 in/s);
    accelerations of 1-2000 in/s^2 (mu g is 770 in/s^2 at mu = 2); turn rates of 0.1-100 rad/s and
    0.1-1000 rad/s^2; jerks of 1-1e6 in/s^3 and 0.1-1e5 rad/s^3; a power margin of at most half the
    battery; mu of 0.05 (ice) to 2 (sticky tread).
    """

    max_wheel_speed_in_per_s: float = _num(50.0, gt=0.0, le=1e4, plausible=(1.0, 500.0), unit="in/s")
    min_accel_in_per_s2: float = _num(-30.0, lt=0.0, ge=-1e5, plausible=(-2000.0, -1.0), unit="in/s^2")
    max_accel_in_per_s2: float = _num(50.0, gt=0.0, le=1e5, plausible=(1.0, 2000.0), unit="in/s^2")
    max_angular_speed_rad_per_s: float = _num(math.pi, gt=0.0, le=1e3, plausible=(0.1, 100.0), unit="rad/s")
    max_angular_accel_rad_per_s2: float = _num(
        math.pi, gt=0.0, le=1e4, plausible=(0.1, 1000.0), unit="rad/s^2"
    )
    max_angular_jerk_rad_per_s3: float = _num(
        4 * math.pi, gt=0.0, le=1e6, plausible=(0.1, 1e5), unit="rad/s^3"
    )
    max_jerk_in_per_s3: float = _num(400.0, gt=0.0, le=1e7, plausible=(1.0, 1e6), unit="in/s^3")
    feedforward_power_margin: float = _num(0.05, ge=0.0, lt=1.0, plausible=(0.0, 0.5))
    traction_coefficient: float = _num(0.7, gt=0.0, plausible=(0.05, 2.0))


@dataclass(frozen=True)
class DriveModel(_Params):
    """Drive geometry in encoder ticks (reference §4.6) and its derived inch values (docs/design.md §3).

    Fields:
        in_per_tick: inches per encoder tick (0.002958762251124946).
        lateral_in_per_tick: lateral inches per tick (0.00237698919596079).
        track_width_ticks: track width in ticks (3651.249759136032).

    Plausible ranges: 1e-4 to 1 in per tick (10,000 to 1 ticks per inch: any encoder on any wheel) and
    up to 1e7 ticks; in inches, w within :data:`TRACK_WIDTH_RANGE_IN` and the lateral multiplier within
    :data:`LATERAL_MULTIPLIER_RANGE` (rules across fields, :func:`check_plausible`).
    """

    in_per_tick: float = _num(0.002958762251124946, gt=0.0, plausible=(1e-4, 1.0), unit="in")
    lateral_in_per_tick: float = _num(0.00237698919596079, gt=0.0, plausible=(1e-4, 1.0), unit="in")
    track_width_ticks: float = _num(3651.249759136032, gt=0.0, plausible=(1.0, 1e7), unit="ticks")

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

    Plausible ranges: within 1e7 ticks, and in inches (times the drive's in_per_tick) within
    :data:`MAX_DEAD_WHEEL_OFFSET_IN` of the centre (:func:`check_plausible`).
    """

    par_y_ticks: float = _num(-953.3323765076996, plausible=(-1e7, 1e7), unit="ticks")
    perp_x_ticks: float = _num(-580.0203235462603, plausible=(-1e7, 1e7), unit="ticks")


@dataclass(frozen=True)
class Footprint(_Params):
    """The robot's outline for field-bound and launch-zone checks.

    Fields:
        length_in: ASSUMPTION: front-to-back size (18 in, the FTC sizing-cube limit).
        width_in: ASSUMPTION: side-to-side size (18 in).
        wall_clearance_in: ASSUMPTION: extra distance kept from every wall (0 = plan for the nominal
            144 in field; 1.5 plans for the measured 141 in).

    Plausible ranges: 1-72 in a side (half the field) and a clearance of at most 24 in.
    """

    length_in: float = _num(18.0, gt=0.0, plausible=(1.0, 72.0), unit="in")
    width_in: float = _num(18.0, gt=0.0, plausible=(1.0, 72.0), unit="in")
    wall_clearance_in: float = _num(0.0, ge=0.0, plausible=(0.0, 24.0), unit="in")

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

    Plausible ranges: a lowest reading of 1-14 V and a highest of 8-20 V around a 12 V pack; a dead
    wheel of up to 1e4 in/s and a heading rate of up to 1000 rad/s (far beyond any robot: these bound
    what counts as a sensor fault, not motion).
    """

    min_battery_volts: float = _num(7.0, gt=0.0, plausible=(1.0, 14.0), unit="V")
    max_battery_volts: float = _num(15.0, gt=0.0, plausible=(8.0, 20.0), unit="V")
    max_dead_wheel_speed_in_per_s: float = _num(150.0, gt=0.0, plausible=(1.0, 1e4), unit="in/s")
    max_heading_rate_rad_per_s: float = _num(15.0, gt=0.0, plausible=(0.1, 1000.0), unit="rad/s")

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.min_battery_volts >= self.max_battery_volts:
            raise ParameterError(
                f"SafetyParams.min_battery_volts must be below max_battery_volts "
                f"({self.max_battery_volts}), got {self.min_battery_volts}"
            )


@dataclass(frozen=True)
class IntakeParams(_Params):
    """What the robot can hold (the game model, docs/design.md §10).

    Fields:
        capacity: ASSUMPTION: the most artifacts the robot holds at once (3, as teams preload and run;
            the reference does not say). Checked at every intake and gate visit of a routine.

    Plausible range: 1-10 artifacts (an integer).
    """

    capacity: int = _num(3, ge=1, plausible=(1, 10), unit="artifacts")

    def __post_init__(self) -> None:
        super().__post_init__()
        if not isinstance(self.capacity, int):
            raise ParameterError(f"IntakeParams.capacity must be an integer, got {self.capacity!r}")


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
    "intake": IntakeParams,
}


@dataclass(frozen=True)
class RobotParams:
    """Everything that describes one robot. Defaults are the reference's tuned BaseBot.

    Each section must be of its dataclass (a ParameterError naming the section and the type given).
    """

    shooter: ShooterParams = field(default_factory=ShooterParams)
    vision: VisionParams = field(default_factory=VisionParams)
    feedforward: FeedforwardParams = field(default_factory=FeedforwardParams)
    gains: ControllerGains = field(default_factory=ControllerGains)
    limits: MotionLimits = field(default_factory=MotionLimits)
    drive: DriveModel = field(default_factory=DriveModel)
    odometry: OdometryParams = field(default_factory=OdometryParams)
    footprint: Footprint = field(default_factory=Footprint)
    safety: SafetyParams = field(default_factory=SafetyParams)
    intake: IntakeParams = field(default_factory=IntakeParams)

    def __post_init__(self) -> None:
        for name, cls in _SECTION_CLASSES.items():
            instance_of(getattr(self, name), cls, f"RobotParams.{name}", f"write {name}={cls.__name__}(...)")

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

    @property
    def planning_volts(self) -> float:
        """P = (1 - feedforward_power_margin) * nominal_battery_volts: the most the feedforward may ask of
        a wheel (docs/design.md §4; 11.4 V for the tuned robot)."""
        return (1.0 - self.limits.feedforward_power_margin) * self.feedforward.nominal_battery_volts


def _drive_problem(robot: RobotParams) -> tuple[str, str] | None:
    """(key path, message) where the drive cannot move within the planning voltage P (FeedforwardParams'
    rules), or ``None``."""
    ff, volts = robot.feedforward, robot.planning_volts
    spare = volts - ff.ks_volts
    where = (
        f"the planning voltage P = (1 - limits.feedforward_power_margin) * feedforward.nominal_battery_volts"
        f" = {volts:.4g} V"
    )
    if spare <= 0.0:
        return (
            "feedforward.ks_volts",
            f"ks_volts={ff.ks_volts!r} leaves the drive no voltage: expected below {where}",
        )
    top = spare / robot.kv_volts_per_in_per_s
    if top < MIN_TOP_SPEED_IN_PER_S:
        return "feedforward.kv_volts_per_tick_per_s", (
            f"kv_volts_per_tick_per_s={ff.kv_volts_per_tick_per_s!r} gives a top speed (P - ks_volts) / "
            f"(kv_volts_per_tick_per_s / drive.in_per_tick) of {top:.3g} in/s at {where}; expected at least "
            f"{MIN_TOP_SPEED_IN_PER_S:g} in/s"
        )
    if ff.ka_volts_per_tick_per_s2 > 0.0 and spare / robot.ka_volts_per_in_per_s2 < MIN_STALL_ACCEL_IN_PER_S2:
        return "feedforward.ka_volts_per_tick_per_s2", (
            f"ka_volts_per_tick_per_s2={ff.ka_volts_per_tick_per_s2!r} gives an acceleration from rest "
            f"(P - ks_volts) / (ka_volts_per_tick_per_s2 / drive.in_per_tick) of "
            f"{spare / robot.ka_volts_per_in_per_s2:.3g} in/s^2 at {where}; expected at least "
            f"{MIN_STALL_ACCEL_IN_PER_S2:g} in/s^2"
        )
    return None


def _geometry_problem(robot: RobotParams) -> tuple[str, str] | None:
    """(key path, message) where the drive's tick values give a robot of no plausible size, or ``None``."""
    drive, odo = robot.drive, robot.odometry
    low, high = TRACK_WIDTH_RANGE_IN
    if not low <= drive.track_width_in <= high:
        return "drive.track_width_ticks", (
            f"track_width_ticks={drive.track_width_ticks!r} gives a track width in_per_tick * "
            f"track_width_ticks of {drive.track_width_in:.4g} in; expected in [{low:g}, {high:g}] in"
        )
    low, high = LATERAL_MULTIPLIER_RANGE
    if not low <= drive.lateral_multiplier <= high:
        return "drive.lateral_in_per_tick", (
            f"lateral_in_per_tick={drive.lateral_in_per_tick!r} gives a lateral multiplier in_per_tick / "
            f"lateral_in_per_tick of {drive.lateral_multiplier:.4g}; expected in [{low:g}, {high:g}]"
        )
    for name in ("par_y_ticks", "perp_x_ticks"):
        ticks = getattr(odo, name)
        if abs(drive.in_per_tick * ticks) > MAX_DEAD_WHEEL_OFFSET_IN:
            return f"odometry.{name}", (
                f"{name}={ticks!r} puts the dead wheel {abs(drive.in_per_tick * ticks):.4g} in from the "
                f"centre (times drive.in_per_tick); expected at most {MAX_DEAD_WHEEL_OFFSET_IN:g} in"
            )
    return None


def _robot_problem(robot: RobotParams) -> tuple[str, str] | None:
    """(key path, message) of the first implausible value of ``robot``: each field's plausible range, then
    the rules across sections; ``None`` if there is none."""
    for name in _SECTION_CLASSES:
        found = getattr(robot, name)._implausible()
        if found is not None:
            return f"{name}.{found[0]}", found[1]
    return _drive_problem(robot) or _geometry_problem(robot)


def check_plausible(robot: RobotParams) -> RobotParams:
    """``robot`` if every value is one a real FTC robot can have (what :func:`load_robot` checks of a
    robot file: the plausible range of each field and the rules across sections, module docstring).

    Raises:
        ParameterError: the first value that is not, as ``robot.<section>.<field>: <what>`` (the value and
            the range or rule).
    """
    robot = instance_of(robot, RobotParams, "robot")
    found = _robot_problem(robot)
    if found is not None:
        raise ParameterError(f"robot.{found[0]}: {found[1]}")
    return robot


def check_drivable(robot: RobotParams) -> RobotParams:
    """``robot`` if its drive can move within the planning voltage (:attr:`RobotParams.planning_volts`):
    kS below it, and the top speed and the acceleration from rest it leaves at least
    :data:`MIN_TOP_SPEED_IN_PER_S` and :data:`MIN_STALL_ACCEL_IN_PER_S2`. The planners check this before
    they time a path, so that a drive that cannot move is named rather than "cannot time the path".

    Raises:
        ParameterError: ``robot`` is not a RobotParams; a drive that cannot move, as
            ``robot.feedforward.<field>: <what>``.
    """
    robot = instance_of(robot, RobotParams, "robot")
    found = _drive_problem(robot)
    if found is not None:
        raise ParameterError(f"robot.{found[0]}: {found[1]}")
    return robot


def _sections(data: dict[str, Any], source: str) -> dict[str, Any]:
    """The sections of a robot file's mapping, each built and its keys checked against their hard and
    plausible ranges (ProblemFileError naming ``source`` and the key path)."""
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
        found = sections[name]._implausible()
        if found is not None:
            raise ProblemFileError(source, f"{name}.{found[0]}", found[1])
    return sections


def robot_from_mapping(data: dict[str, Any], source: str = "<mapping>") -> RobotParams:
    """Build :class:`RobotParams` from a nested mapping shaped like a robot file.

    Missing sections and keys keep the reference's defaults. Raises :class:`ProblemFileError` naming
    ``source`` and the key path for an unknown section or key, a wrong type, a value outside its hard or
    plausible range, or a robot that breaks a rule across sections (:func:`check_plausible`).
    """
    robot = RobotParams(**_sections(data, source))
    found = _robot_problem(robot)
    if found is not None:
        raise ProblemFileError(source, *found)
    return robot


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

    Every value must lie in its field's plausible range, and the robot must keep the rules across
    sections (:func:`check_plausible`): a robot file describes a real robot.

    Raises:
        ProblemFileError: a file is missing or not TOML (with its line), or has an unknown key, a wrong
            type, a value outside its field's range or a robot that breaks a rule across sections (with the
            file, the key path and the key's line); a rule that only the merge breaks (a fragment's key
            against the others) names the last file that sets the key (else the last file).
    """
    files = (path, *fragments)
    data: dict[str, Any] = {}
    read: list[tuple[str | Path, dict[str, Any]]] = []
    for file in files:
        more = read_toml(file, "robot file")
        _with_line(file, _sections, more, str(file))
        read.append((file, more))
        for section, table in more.items():
            data[section] = {**data.get(section, {}), **table}
    try:
        return robot_from_mapping(data, source=str(files[-1]))
    except ProblemFileError as exc:  # a rule across sections: every key has passed in its own file
        section, _, key = exc.key_path.partition(".")
        setter = next((f for f, d in reversed(read) if key in d.get(section, {})), files[-1])
        raise _located(exc, setter) from exc


def _with_line(file: str | Path, build: Callable[..., dict], *args: Any) -> Any:
    """``build(*args)``; a ProblemFileError it raises for a key gets the key's line in ``file``."""
    try:
        return build(*args)
    except ProblemFileError as exc:
        if exc.line is not None or not exc.key_path:
            raise
        raise _located(exc, file) from exc


def _located(exc: ProblemFileError, file: str | Path) -> ProblemFileError:
    """``exc`` (for a key, without a line) as an error of ``file`` at the line of its key there."""
    message = str(exc).removeprefix(f"{exc.path}, key '{exc.key_path}': ")
    return ProblemFileError(str(file), exc.key_path, message, line=toml_key_line(file, exc.key_path))
