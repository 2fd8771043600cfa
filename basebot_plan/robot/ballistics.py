"""Ballistic solver: launch speed, validity, motor RPM and ticks/s (reference §1, eq. 1-15).

A point mass leaves the launcher at the fixed angle theta with speed v0 and flies without drag under
gravity g. The target is ``distance_ft`` away horizontally and ``height_ft`` above the launcher (feet,
as the reference works; docs/design.md §1). With T = tan(theta) and c = cos(theta)::

    margin  m  = d*T - y                          (eq. 10: the shot exists iff m > 0)
    v0         = sqrt(g d^2 / (2 c^2 m))          (eq. 9)
    n_motor    = k_magic * v0 / (pi d_wheel) * k_emp   (eq. 13, rpm)
    ticks/s    = n_motor * T_rev / 60,  T_rev = C_motor * G_r   (eq. 14-15)

Each formula is written once, in an ``*_expr`` function (or a constant of the shooter) made of operators
only, so the same code evaluates numpy arrays, floats and casadi symbols (SX/MX): the checked functions
below call them, and :mod:`basebot_plan.shots.feasibility` and :mod:`basebot_plan.shots.planner` build their
closed forms and the casadi NLP from them. The ``*_expr`` functions check nothing (a Python float with a
margin m <= 0 gives a complex or infinite v0).

The checked functions take scalars or arrays that broadcast against each other (samples first) and return a
float for scalar input, else an array of the broadcast shape. ``shooter`` defaults to the reference's
tuned :class:`~basebot_plan.params.ShooterParams`; ``height_ft`` defaults to its ``target_height_ft``.
Functions that need v0 raise :class:`~basebot_plan.errors.InfeasibleShotError` (reason
``"not_below_launch_line"``) when any target is on or above the launch line; :func:`launch_solution`
is the non-raising form that masks those targets instead.

Valid ranges (a :class:`~basebot_plan.errors.ParameterError` outside them): distances in
[:data:`MIN_DISTANCE_FT`, :data:`MAX_LENGTH_FT`] (1e-6 to 1e6 ft), heights within +-:data:`MAX_LENGTH_FT`,
launch speeds in [0, :data:`MAX_SPEED_FT_S`], and a shooter whose derived constants (tan(theta), the
drop coefficient a, the ticks per ft/s K and the usable maximum ticks/s) lie in [1e-100, 1e100]
(:func:`checked_shooter`). A result that still comes out infinite or NaN is a ParameterError naming
the target, never an answer.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from .._checks import broadcast_together, finite_array, params_or_default, positive_array, scalar_or_array
from ..errors import InfeasibleShotError, ParameterError
from ..params import ShooterParams

MIN_DISTANCE_FT = 1e-6
"""Smallest distance (ft) the checked functions accept: below it d^2 loses its digits (or underflows)."""
MAX_LENGTH_FT = 1e6
"""Largest distance or |height| (ft) the checked functions accept; a field is 12 ft across."""
MAX_SPEED_FT_S = 1e6
"""Largest launch speed (ft/s) :func:`motor_rpm` and :func:`flywheel_ticks_per_s` accept."""
_DERIVED_RANGE = (1e-100, 1e100)  # a shooter's derived constants: their squares and products stay finite


# --- the formulas, once each: operators only (numpy, floats, casadi SX/MX); no checks ---------------------


def validity_margin_expr(distance_ft, height_ft, shooter: ShooterParams):
    """m = d tan(theta) - y (ft), eq. 10: how far below the launch line the target is; a shot needs m > 0.

    Args:
        distance_ft: d (ft); height_ft: y above the launcher (ft); numpy arrays, floats or casadi symbols.
        shooter: the launch angle theta.
    """
    return distance_ft * math.tan(shooter.launch_angle_rad) - height_ft


def drop_coefficient_ft_per_s2(shooter: ShooterParams) -> float:
    """a = g / (2 cos^2(theta)) in ft/s^2: eq. 5 reads y(x) = x tan(theta) - (a / v0^2) x^2.

    Eq. 8 is v0^2 = a d^2 / m; the inverse (the distances where a launch at speed V reaches height y) are
    the roots of (a / V^2) d^2 - tan(theta) d + y = 0.
    """
    return shooter.gravity_ft_per_s2 / (2.0 * math.cos(shooter.launch_angle_rad) ** 2)


def launch_speed_squared_expr(distance_ft, margin_ft, shooter: ShooterParams):
    """v0^2 = a d^2 / m in ft^2/s^2 (eq. 8), a = :func:`drop_coefficient_ft_per_s2`, m = the margin (> 0).

    Takes the margin rather than the height so that a caller can guard it (the NLP bounds it away from 0).
    """
    return drop_coefficient_ft_per_s2(shooter) * (distance_ft * distance_ft) / margin_ft


def launch_speed_expr(distance_ft, height_ft, shooter: ShooterParams):
    """v0 = sqrt(g d^2 / (2 cos^2(theta) (d tan(theta) - y))) in ft/s (eq. 9), unchecked.

    The checked form is :func:`launch_speed_ft_s`.
    """
    margin = validity_margin_expr(distance_ft, height_ft, shooter)
    return launch_speed_squared_expr(distance_ft, margin, shooter) ** 0.5


def target_slope_expr(distance_ft, height_ft, shooter: ShooterParams):
    """dy/dx = 2y/d - tan(theta) at the target on the eq. 9 trajectory through it (slope of eq. 5 at x = d).

    Negative when the ball is descending there; zero at :func:`min_speed_distance_ft` (the apex).
    """
    return 2.0 * height_ft / distance_ft - math.tan(shooter.launch_angle_rad)


def rpm_per_ft_s(shooter: ShooterParams) -> float:
    """k_magic k_emp / (pi d_wheel): motor rpm per ft/s of launch speed (eq. 13)."""
    return shooter.gearing_constant * shooter.empirical_factor / (math.pi * shooter.wheel_diameter_ft)


def ticks_per_ft_s(shooter: ShooterParams) -> float:
    """K = k_magic k_emp T_rev / (60 pi d_wheel): flywheel ticks/s per ft/s of launch speed (eq. 13-15)."""
    return rpm_per_ft_s(shooter) * (shooter.ticks_per_rev / 60.0)


def ticks_expr(distance_ft, height_ft, shooter: ShooterParams):
    """Flywheel ticks/s K v0(d) (eq. 9, 13-15); unchecked form of :func:`ticks_per_s_for_distance`."""
    return ticks_per_ft_s(shooter) * launch_speed_expr(distance_ft, height_ft, shooter)


# --- checked functions -------------------------------------------------------------------------------------


@dataclass(frozen=True)
class LaunchSolution:
    """Launch speeds for many targets at once, infeasible ones masked (reference §1.2.3-1.2.4).

    All arrays have the broadcast shape of ``distance_ft`` and ``height_ft`` (0-d for scalar inputs).

    Attributes:
        speed_ft_s: v0 of eq. 9 (ft/s); NaN where the target is not below the launch line.
        feasible: True where eq. 10 holds (d*tan(theta) - y > 0). Flywheel range is not checked here.
        margin_ft: d*tan(theta) - y (ft), how far below the launch line the target is.
    """

    speed_ft_s: np.ndarray
    feasible: np.ndarray
    margin_ft: np.ndarray


def checked_shooter(shooter: object) -> ShooterParams:
    """``shooter`` (the tuned one if ``None``), checked to be a ShooterParams whose derived constants
    tan(theta), a (:func:`drop_coefficient_ft_per_s2`), K (:func:`ticks_per_ft_s`), the usable maximum
    ticks/s and a minimum ticks/s other than 0 are within [1e-100, 1e100], so that no formula here
    overflows or divides by zero. A shooter that passed is remembered (it is immutable): the formulas
    here check it on every call."""
    return _checked_shooter(params_or_default(shooter, ShooterParams, "shooter"))


@functools.lru_cache(maxsize=64)
def _checked_shooter(shooter: ShooterParams) -> ShooterParams:
    lo, hi = _DERIVED_RANGE
    derived = [
        ("tan(theta)", math.tan(shooter.launch_angle_rad), ("launch_angle_deg",)),
        (
            "a = g / (2 cos^2(theta))",
            drop_coefficient_ft_per_s2(shooter),
            ("gravity_ft_per_s2", "launch_angle_deg"),
        ),
        (
            "K = k_magic k_emp T_rev / (60 pi d_wheel)",
            ticks_per_ft_s(shooter),
            (
                "gearing_constant",
                "empirical_factor",
                "counts_per_motor_rev",
                "gear_ratio",
                "wheel_diameter_ft",
            ),
        ),
        (
            "the usable maximum ticks/s",
            shooter.usable_max_flywheel_ticks_per_s,
            ("max_flywheel_ticks_per_s", "flywheel_headroom_fraction"),
        ),
    ]
    if shooter.min_flywheel_ticks_per_s > 0.0:  # 0 means "no minimum"
        derived.append(
            ("the minimum ticks/s", shooter.min_flywheel_ticks_per_s, ("min_flywheel_ticks_per_s",))
        )
    for what, value, fields in derived:
        if not lo <= value <= hi:
            given = ", ".join(f"{f}={getattr(shooter, f):g}" for f in fields)
            raise ParameterError(
                f"shooter gives {what} = {value:g} from {given}; the ballistic model needs it in "
                f"[{lo:g}, {hi:g}]"
            )
    return shooter


def _finite_result(value: object, what: str, **inputs: object) -> float | np.ndarray:
    """``value`` (computed with numpy's warnings off) as a float or array, or a ParameterError naming
    the inputs (``distance_ft=d, height_ft=y``) at the first element where it is not finite."""
    arr = np.asarray(value, dtype=float)
    ok = np.isfinite(arr)
    if not np.all(ok):
        index = tuple(int(i) for i in np.argwhere(~ok)[0]) if arr.ndim else ()
        where = ", ".join(f"{k}={float(np.broadcast_to(v, arr.shape)[index]):g}" for k, v in inputs.items())
        raise ParameterError(
            f"{what} is not finite at {where}: outside the range the ballistic model can evaluate"
        )
    return scalar_or_array(arr)


def checked_distance_ft(distance_ft: object, name: str = "distance_ft") -> np.ndarray:
    """``distance_ft`` as a float array, every element in [MIN_DISTANCE_FT, MAX_LENGTH_FT]."""
    d = positive_array(distance_ft, name, max_abs=MAX_LENGTH_FT)
    if d.size and d.min() < MIN_DISTANCE_FT:
        raise ParameterError(
            f"{name} must be >= {MIN_DISTANCE_FT:g} everywhere, got {d[d < MIN_DISTANCE_FT].flat[0]:g}"
        )
    return d


def _target(
    distance_ft: object, height_ft: object, shooter: ShooterParams
) -> tuple[np.ndarray, np.ndarray | float]:
    """Checked ``(d, y)``: d in [MIN_DISTANCE_FT, MAX_LENGTH_FT], |y| <= MAX_LENGTH_FT, broadcasting."""
    d = checked_distance_ft(distance_ft)
    if height_ft is None:
        return d, shooter.target_height_ft
    y = finite_array(height_ft, "height_ft", max_abs=MAX_LENGTH_FT)
    broadcast_together(distance_ft=d, height_ft=y)
    return d, y


def _require_below_launch_line(
    d: np.ndarray, y: np.ndarray | float, margin: np.ndarray, shooter: ShooterParams
) -> None:
    if np.all(margin > 0.0):
        return
    bad = ~(margin > 0.0)
    worst = np.unravel_index(np.argmin(margin), margin.shape) if margin.ndim else ()
    d_bad = float(np.broadcast_to(d, margin.shape)[worst])
    y_bad = float(np.broadcast_to(y, margin.shape)[worst])
    miss = -float(margin[worst])
    tan_theta = math.tan(shooter.launch_angle_rad)
    count = f" ({int(np.count_nonzero(bad))} of {margin.size} targets)" if margin.size > 1 else ""
    raise InfeasibleShotError(
        "not_below_launch_line",
        f"target at distance_ft={d_bad:g}, height_ft={y_bad:g} is not below the "
        f"{shooter.launch_angle_deg:g} deg launch line{count}: d*tan(theta) - y = {-miss:.4g} ft, "
        f"must be > 0 (misses by {miss:.4g} ft; needs distance_ft > {y_bad / tan_theta:.4g})",
        amount=miss,
    )


def _checked_speed(
    distance_ft: object, height_ft: object, shooter: ShooterParams | None
) -> tuple[np.ndarray, np.ndarray | float, np.ndarray, ShooterParams]:
    """``(d, y, v0, shooter)`` with every target checked feasible and v0 finite."""
    shooter = checked_shooter(shooter)
    d, y = _target(distance_ft, height_ft, shooter)
    margin = validity_margin_expr(d, y, shooter)
    _require_below_launch_line(d, y, margin, shooter)
    with np.errstate(all="ignore"):
        v0 = np.sqrt(launch_speed_squared_expr(d, margin, shooter))
    _finite_result(v0, "the launch speed", distance_ft=d, height_ft=y)
    return d, y, v0, shooter


def _launch_speed_array(speed: object, name: str) -> np.ndarray:
    v = finite_array(speed, name)
    if v.size and v.min() < 0.0:
        raise ParameterError(f"{name} must be >= 0 everywhere, got {v[v < 0.0].flat[0]}")
    if v.size and v.max() > MAX_SPEED_FT_S:
        raise ParameterError(f"{name} must be <= {MAX_SPEED_FT_S:g}, got {v[v > MAX_SPEED_FT_S].flat[0]:g}")
    return v


def validity_margin_ft(
    distance_ft: float | np.ndarray,
    height_ft: float | np.ndarray | None = None,
    *,
    shooter: ShooterParams | None = None,
) -> float | np.ndarray:
    """m = d*tan(theta) - y (ft), eq. 10: positive iff the target is below the launch line.

    Args:
        distance_ft: horizontal distance d to the target (ft), in [MIN_DISTANCE_FT,
            MAX_LENGTH_FT]; shape (...).
        height_ft: target height y above the launcher (ft); broadcasts against ``distance_ft``.
        shooter: launch angle theta; the tuned shooter by default.
    """
    shooter = checked_shooter(shooter)
    d, y = _target(distance_ft, height_ft, shooter)
    return scalar_or_array(validity_margin_expr(d, y, shooter))


def launch_solution(
    distance_ft: float | np.ndarray,
    height_ft: float | np.ndarray | None = None,
    *,
    shooter: ShooterParams | None = None,
) -> LaunchSolution:
    """v0 of eq. 9 for every target, NaN (and ``feasible`` False) where eq. 10 fails; never raises for that.

    Args:
        distance_ft: horizontal distance d to each target (ft), in [MIN_DISTANCE_FT,
            MAX_LENGTH_FT]; shape (...).
        height_ft: target height y above the launcher (ft); broadcasts against ``distance_ft``.
        shooter: theta and g; the tuned shooter by default.

    Bad input (NaN, inf, distance <= 0, outside the module's ranges) still raises ParameterError, and so
    does a feasible target whose speed is not finite.
    """
    shooter = checked_shooter(shooter)
    d, y = _target(distance_ft, height_ft, shooter)
    margin = np.asarray(validity_margin_expr(d, y, shooter), dtype=float)
    feasible = margin > 0.0
    with np.errstate(all="ignore"):
        speed = np.where(feasible, np.sqrt(launch_speed_squared_expr(d, margin, shooter)), np.nan)
    _finite_result(np.where(feasible, speed, 0.0), "the launch speed", distance_ft=d, height_ft=y)
    return LaunchSolution(speed_ft_s=speed, feasible=feasible, margin_ft=margin)


def launch_speed_ft_s(
    distance_ft: float | np.ndarray,
    height_ft: float | np.ndarray | None = None,
    *,
    shooter: ShooterParams | None = None,
) -> float | np.ndarray:
    """Launch speed v0 = sqrt(g d^2 / (2 cos^2(theta) (d tan(theta) - y))) in ft/s (eq. 9).

    Args:
        distance_ft: horizontal distance d to the target (ft), in [MIN_DISTANCE_FT, MAX_LENGTH_FT];
            shape (...).
        height_ft: target height y above the launcher (ft), |y| <= MAX_LENGTH_FT; broadcasts against
            ``distance_ft``.
        shooter: theta and g; the tuned shooter by default.

    Raises:
        ParameterError: a distance is not a finite number in [MIN_DISTANCE_FT, MAX_LENGTH_FT], a height
            not a finite number within MAX_LENGTH_FT, or the shooter is not usable (:func:`checked_shooter`).
        InfeasibleShotError: reason ``"not_below_launch_line"`` if any target has d tan(theta) <= y;
            the message gives the worst distance and by how many feet it misses (also ``amount``).
    """
    return scalar_or_array(_checked_speed(distance_ft, height_ft, shooter)[2])


def motor_rpm(
    launch_speed_ft_s: float | np.ndarray, *, shooter: ShooterParams | None = None
) -> float | np.ndarray:
    """n_motor = k_magic * v0 / (pi * d_wheel) * k_emp, in rpm (eq. 13).

    Args:
        launch_speed_ft_s: v0 (ft/s), in [0, MAX_SPEED_FT_S]; shape (...).
        shooter: k_magic, d_wheel, k_emp; the tuned shooter by default.
    """
    shooter = checked_shooter(shooter)
    v = _launch_speed_array(launch_speed_ft_s, "launch_speed_ft_s")
    with np.errstate(all="ignore"):
        rpm = rpm_per_ft_s(shooter) * v
    return _finite_result(rpm, "the motor rpm", launch_speed_ft_s=v)


def flywheel_ticks_per_s(
    launch_speed_ft_s: float | np.ndarray, *, shooter: ShooterParams | None = None
) -> float | np.ndarray:
    """Flywheel encoder speed n_motor * T_rev / 60 in ticks/s, T_rev = C_motor * G_r (eq. 13-15).

    Args:
        launch_speed_ft_s: v0 (ft/s), in [0, MAX_SPEED_FT_S]; shape (...).
        shooter: the eq. 13 constants and T_rev; the tuned shooter by default.
    """
    shooter = checked_shooter(shooter)
    v = _launch_speed_array(launch_speed_ft_s, "launch_speed_ft_s")
    with np.errstate(all="ignore"):
        ticks = ticks_per_ft_s(shooter) * v
    return _finite_result(ticks, "the flywheel ticks/s", launch_speed_ft_s=v)


def ticks_per_s_for_distance(
    distance_ft: float | np.ndarray,
    height_ft: float | np.ndarray | None = None,
    *,
    shooter: ShooterParams | None = None,
) -> float | np.ndarray:
    """Flywheel ticks/s to hit a target at ``distance_ft``: eq. 9 then eq. 13-15.

    This is the reference's Algorithm 1.5 once the distance is known (x_dist = |robot - tower| / 12,
    ``np.hypot(*(robot_xy_in - goal_xy_in)) / IN_PER_FT``).

    Args:
        distance_ft: horizontal distance d to the target (ft), in [MIN_DISTANCE_FT,
            MAX_LENGTH_FT]; shape (...).
        height_ft: target height y above the launcher (ft); broadcasts against ``distance_ft``.
        shooter: the ballistic and flywheel constants; the tuned shooter by default.

    Raises as :func:`launch_speed_ft_s`.
    """
    shooter = checked_shooter(shooter)
    speed = _checked_speed(distance_ft, height_ft, shooter)[2]
    return flywheel_ticks_per_s(scalar_or_array(speed), shooter=shooter)


def time_of_flight_s(
    distance_ft: float | np.ndarray,
    height_ft: float | np.ndarray | None = None,
    *,
    shooter: ShooterParams | None = None,
) -> float | np.ndarray:
    """Flight time to the target, t = d / (v0 cos(theta)) in s (eq. 3 at x = d).

    Raises as :func:`launch_speed_ft_s`.
    """
    d, y, v0, shooter = _checked_speed(distance_ft, height_ft, shooter)
    with np.errstate(all="ignore"):
        t = d / (v0 * math.cos(shooter.launch_angle_rad))
    return _finite_result(t, "the time of flight", distance_ft=d, height_ft=y)


def apex_height_ft(
    distance_ft: float | np.ndarray,
    height_ft: float | np.ndarray | None = None,
    *,
    shooter: ShooterParams | None = None,
) -> float | np.ndarray:
    """Highest point of the trajectory above the launcher, (v0 sin(theta))^2 / (2 g) in ft (from eq. 2).

    The apex lies beyond the target when the ball is still rising there (d < 2y / tan(theta)).
    Raises as :func:`launch_speed_ft_s`.
    """
    d, y, v0, shooter = _checked_speed(distance_ft, height_ft, shooter)
    vy = v0 * math.sin(shooter.launch_angle_rad)
    with np.errstate(all="ignore"):
        apex = vy * vy / (2.0 * shooter.gravity_ft_per_s2)
    return _finite_result(apex, "the apex height", distance_ft=d, height_ft=y)


def descent_angle_rad(
    distance_ft: float | np.ndarray,
    height_ft: float | np.ndarray | None = None,
    *,
    shooter: ShooterParams | None = None,
) -> float | np.ndarray:
    """Angle of the velocity below horizontal at the target, atan(tan(theta) - 2y/d) in rad.

    From the slope of eq. 5 at x = d with v0 of eq. 9: dy/dx = tan(theta) - 2 m / d = 2y/d - tan(theta).
    Positive when the ball is descending at the target, negative while still rising.
    Raises as :func:`launch_speed_ft_s`.
    """
    d, y, _, shooter = _checked_speed(distance_ft, height_ft, shooter)
    with np.errstate(all="ignore"):
        angle = np.arctan(-target_slope_expr(d, y, shooter))
    return _finite_result(angle, "the descent angle", distance_ft=d, height_ft=y)


def launch_speed_sensitivity(
    distance_ft: float | np.ndarray,
    height_ft: float | np.ndarray | None = None,
    *,
    shooter: ShooterParams | None = None,
) -> float | np.ndarray:
    """dv0/dd = v0 (d tan(theta) - 2y) / (2 d (d tan(theta) - y)) in (ft/s)/ft (derivative of eq. 9).

    From d(ln v0)/dd = 1/d - tan(theta) / (2 m), i.e. -v0 s / (2 m) with s the target slope
    (:func:`target_slope_expr`). Zero at :func:`min_speed_distance_ft`.
    Raises as :func:`launch_speed_ft_s`.
    """
    d, y, v0, shooter = _checked_speed(distance_ft, height_ft, shooter)
    m = validity_margin_expr(d, y, shooter)
    with np.errstate(all="ignore"):
        slope = -v0 * target_slope_expr(d, y, shooter) / (2.0 * m)
    return _finite_result(slope, "dv0/dd", distance_ft=d, height_ft=y)


def min_speed_distance_ft(
    height_ft: float | np.ndarray | None = None, *, shooter: ShooterParams | None = None
) -> float | np.ndarray:
    """The distance where v0(d) is least and dv0/dd = 0: d* = 2y / tan(theta) in ft (docs/design.md §5).

    About 6.98 ft for the tuned values. There the ball is at its apex as it reaches the target.

    Args:
        height_ft: target height y above the launcher (ft), in (0, MAX_LENGTH_FT]; the shooter's target
            height by default.
        shooter: the launch angle theta; the tuned shooter by default.

    Raises:
        ParameterError: ``height_ft`` not finite, not > 0 (for y <= 0, v0 grows with d everywhere) or
            above MAX_LENGTH_FT.
    """
    shooter = checked_shooter(shooter)
    height = shooter.target_height_ft if height_ft is None else height_ft
    y = positive_array(height, "height_ft", max_abs=MAX_LENGTH_FT)
    return scalar_or_array(2.0 * y / math.tan(shooter.launch_angle_rad))
