"""Shots: launch feasibility, the feasible distance interval, scoring windows, maps and shot poses.

The ballistic model is the reference's §1 (eq. 5, 9, 10, 13-15; :mod:`basebot_plan.robot.ballistics`):
with theta the launch angle, T = tan(theta), c = cos(theta), y the aim point's height above the
launcher (ft) and d the horizontal distance from the robot's centre to the aim point (ft)::

    margin m(d) = d T - y                       (eq. 10, must exceed ``margin_ft``)
    v0(d)       = sqrt(g d^2 / (2 c^2 m))        (eq. 9)
    ticks(d)    = K v0(d),  K = k_magic k_emp T_rev / (60 pi d_wheel)    (eq. 13-15)

A shot is feasible when the margin holds, ``min_flywheel_ticks_per_s <= ticks(d) <= usable maximum``
(the maximum less the headroom fraction), the robot is in a launch zone (``zone_rule``: its centre, or
any part of its footprint; the field file's ``launch_rule`` by default) and its heading faces the aim
point within :func:`opening_heading_tolerance_rad`. The launcher fires along the robot's
+x axis (ASSUMPTION: the BaseBot's shooter faces forward). Field positions are inches; ballistic
quantities are feet as in the reference (docs/design.md §1).

Arguments are checked on entry (a :class:`~basebot_plan.errors.ParameterError` naming the argument):
``field``, ``goal`` and ``robot`` must be a :class:`Field`, a :class:`Goal` and a
:class:`~basebot_plan.params.RobotParams` (or ``None`` for the defaults); ``zones`` and ``keep_out`` any
iterable of their items, read once; positions within +-1e6 in and headings within +-1e3 rad
(:func:`~basebot_plan._checks.pose_vector`); distances, heights and margins within the ballistic model's
ranges (:mod:`basebot_plan.robot.ballistics`); map sizes ``nx``, ``ny`` in [2, :data:`MAX_GRID_CELLS`].

The shot planner that chooses where to shoot from is in :mod:`basebot_plan.shots.planner`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from .._checks import (
    MAX_POSITION_IN,
    finite_array,
    finite_scalar,
    instance_of,
    integer_in,
    items,
    nonnegative_scalar,
    optional_instance,
    params_or_default,
    pose_vector,
    positive_array,
    positive_scalar,
)
from ..errors import InfeasibleShotError, ParameterError
from ..field import ZONE_RULES, Field, Goal, LaunchZone, load_field
from ..footprint import CONTACT_TOL_IN, KeepOut, footprint_depths_in, keep_outs, over_zone
from ..geometry import wrap_angle
from ..params import IN_PER_FT, RobotParams, ShooterParams
from ..robot.ballistics import (
    MAX_LENGTH_FT,
    MAX_SPEED_FT_S,
    MIN_DISTANCE_FT,
    checked_distance_ft,
    checked_shooter,
    drop_coefficient_ft_per_s2,
    launch_solution,
    min_speed_distance_ft,
    ticks_expr,
    ticks_per_ft_s,
)

DEFAULT_MARGIN_FT = 0.25
"""Default validity margin: the target must be at least 3 in below the launch line (eq. 10)."""

OPENING_WIDTH_AT_AIM = 2.0 / 3.0
"""The goal opening's width at the aim point, as a fraction of its full width: the opening is roughly
a triangle (field facts) and the aim point its centre, where a triangle is 2/3 as wide as its base."""

MAX_GRID_CELLS = 2000
"""Largest ``nx`` or ``ny`` of :func:`feasibility_map` (2000 x 2000 cells: about 0.9 GB at the peak, 7 s)."""


# --- the arguments every shot function shares ----------------------------------------------------------


def _field(field: object) -> Field:
    """``field`` (the default DECODE field if None), its walls within +-MAX_POSITION_IN."""
    field = optional_instance(field, Field, "field", "read one with load_field(path)")
    if field is None:
        return load_field()
    walls = (field.x_min_in, field.x_max_in, field.y_min_in, field.y_max_in)
    if not all(abs(w) <= MAX_POSITION_IN for w in walls):
        raise ParameterError(
            f"field {field.name!r} walls must be within +-{MAX_POSITION_IN:g} in, got {walls}"
        )
    return field


def _goal(goal: object, field: Field) -> Goal:
    """``goal``, or the field's red goal if None."""
    goal = optional_instance(goal, Goal, "goal", "pass field.goal('red') or field.goal('blue')")
    if goal is None:
        return field.goal("red")
    if not all(abs(c) <= MAX_POSITION_IN for c in goal.aim_xy_in):
        raise ParameterError(f"goal aim_xy_in must be within +-{MAX_POSITION_IN:g} in, got {goal.aim_xy_in}")
    return goal


def _robot(robot: object) -> RobotParams:
    """``robot`` (the tuned BaseBot if None), its shooter checked as the ballistic model needs."""
    robot = params_or_default(robot, RobotParams, "robot")
    checked_shooter(robot.shooter)
    return robot


# --- feasible distance interval ---------------------------------------------------------------------


@dataclass(frozen=True)
class DistanceInterval:
    """Distances (ft) from which a shot is possible, for one shooter and target height.

    Attributes:
        d_lo_ft, d_hi_ft: the interval [d_lo, d_hi]: validity margin holds and the flywheel can reach
            the speed (``d_hi_ft`` is where ticks(d) reaches the usable maximum).
        lo_limit: what sets ``d_lo_ft``: ``"validity_margin"`` or ``"flywheel_max"``.
        min_speed_distance_ft: d* = 2y / tan(theta), where dv0/dd = 0 (least sensitive to range).
        min_speed_ticks_per_s: ticks(d*), the slowest flywheel speed that reaches the target.
        excluded_ft: ``(a, b)`` inside the interval where ticks(d) is below the flywheel's minimum
            (then the feasible set is [d_lo, a] and [b, d_hi]), or ``None``.
        height_ft: y, the target height above the launcher (ft).
        margin_ft: the validity margin used (ft).
    """

    d_lo_ft: float
    d_hi_ft: float
    lo_limit: str
    min_speed_distance_ft: float
    min_speed_ticks_per_s: float
    excluded_ft: tuple[float, float] | None
    height_ft: float
    margin_ft: float

    def contains(self, distance_ft: np.ndarray | float) -> np.ndarray:
        """True where a distance (...) is feasible; shape (...)."""
        d = finite_array(distance_ft, "distance_ft")
        inside = (d >= self.d_lo_ft) & (d <= self.d_hi_ft)
        if self.excluded_ft is not None:
            inside &= ~((d > self.excluded_ft[0]) & (d < self.excluded_ft[1]))
        return inside


def _crossings(a, height_ft, shooter: ShooterParams):
    """Where the ball passes height y (ft): the roots of a x^2 - T x + y = 0 (eq. 5), near one first.

    ``a`` is :func:`~basebot_plan.robot.ballistics.drop_coefficient_ft_per_s2` / V^2 for launch speed V;
    NaN where the ball never gets that high. Arrays broadcast (...).
    """
    t = math.tan(shooter.launch_angle_rad)
    with np.errstate(divide="ignore", invalid="ignore"):
        root = np.sqrt(t * t - 4.0 * a * height_ft)
        # Stable forms of (t -+ root) / (2a): the small root as 2y / (t + root).
        return 2.0 * height_ft / (t + root), (t + root) / (2.0 * a)


def _speed_roots(height_ft: float, speed_ft_s: float, shooter: ShooterParams) -> tuple[float, float] | None:
    """Distances where v0(d) = V (eq. 8 solved for d, see :func:`_crossings`), or None if none."""
    a = drop_coefficient_ft_per_s2(shooter) / (speed_ft_s * speed_ft_s)
    near, far = _crossings(a, height_ft, shooter)
    return None if np.isnan(far) else (float(near), float(far))


def feasible_distance_interval(
    height_ft: float | None = None,
    *,
    shooter: ShooterParams | None = None,
    margin_ft: float = DEFAULT_MARGIN_FT,
) -> DistanceInterval:
    """The exact interval [d_lo, d_hi] (ft) where a shot is possible (eq. 9, 10, 13-15), closed form.

    The margin gives d > (y + margin) / tan(theta). With V the launch speed of the usable maximum
    ticks/s, ticks(d) <= max is v0^2 <= V^2, i.e. (multiplying eq. 8 by the positive margin)
    a d^2 - tan(theta) d + y <= 0 with a = g / (2 cos^2(theta) V^2): d between the quadratic's roots.
    The minimum flywheel speed excludes the roots' interval of its own quadratic, if any.

    Args:
        height_ft: y, the target's height above the launcher (ft), in (0, 1e6]; the shooter's by default.
        shooter: the tuned shooter by default.
        margin_ft: required d tan(theta) - y (ft), in [0, 1e6].

    Raises:
        ParameterError: bad arguments.
        InfeasibleShotError: no distance works (reason ``"flywheel_above_max"``: even d* needs more
            than the usable maximum, or the margin pushes d_lo beyond d_hi).
    """
    shooter = checked_shooter(shooter)
    height = shooter.target_height_ft if height_ft is None else height_ft
    y = positive_scalar(height, "height_ft", max_abs=MAX_LENGTH_FT)
    margin = nonnegative_scalar(margin_ft, "margin_ft", max_abs=MAX_LENGTH_FT)
    k = ticks_per_ft_s(shooter)
    d_star = float(min_speed_distance_ft(y, shooter=shooter))
    ticks_star = float(ticks_expr(d_star, y, shooter))
    usable = shooter.usable_max_flywheel_ticks_per_s
    roots = _speed_roots(y, usable / k, shooter)
    if roots is None:
        raise InfeasibleShotError(
            "flywheel_above_max",
            f"the slowest shot at height_ft={y:g} needs {ticks_star:.1f} ticks/s (at {d_star:.3f} ft), above "
            f"the usable maximum {usable:.1f} ticks/s",
            amount=ticks_star - usable,
        )
    d_margin = (y + margin) / math.tan(shooter.launch_angle_rad)
    lo_limit = "validity_margin" if d_margin >= roots[0] else "flywheel_max"
    d_lo, d_hi = max(d_margin, roots[0]), roots[1]
    if d_lo > d_hi:
        raise InfeasibleShotError(
            "not_below_launch_line",
            f"margin_ft={margin:g} needs d >= {d_margin:.3f} ft, beyond the flywheel's reach {d_hi:.3f} ft",
            amount=d_lo - d_hi,
        )
    excluded = None
    if shooter.min_flywheel_ticks_per_s > 0.0:
        slow = _speed_roots(y, shooter.min_flywheel_ticks_per_s / k, shooter)
        if slow is not None and slow[1] > d_lo and slow[0] < d_hi:
            excluded = (max(slow[0], d_lo), min(slow[1], d_hi))
    return DistanceInterval(d_lo, d_hi, lo_limit, d_star, ticks_star, excluded, y, margin)


# --- scoring window (eq. 5) --------------------------------------------------------------------------


@dataclass(frozen=True)
class ScoringWindow:
    """Flywheel speeds that still score at each distance, given the opening's height tolerance.

    A ball launched at v passes x = d at height y(d; v) = d tan(theta) - g d^2 / (2 v^2 cos^2(theta))
    (eq. 5), rising with v; it scores when |y(d; v) - y| <= tol, so v runs from v0(d, y - tol) to
    v0(d, y + tol) (eq. 9 at the two heights). Arrays have the shape of ``distance_ft``.

    Attributes:
        distance_ft: d (ft).
        ticks_per_s: the nominal ticks(d); NaN where the aim point is not below the launch line.
        ticks_lo_per_s, ticks_hi_per_s: the band; ``inf`` above when every faster shot still passes
            below y + tol, NaN both when no speed scores.
        height_tolerance_ft: tol (ft).
    """

    distance_ft: np.ndarray
    ticks_per_s: np.ndarray
    ticks_lo_per_s: np.ndarray
    ticks_hi_per_s: np.ndarray
    height_tolerance_ft: float


def _tolerance_ft(goal: object, height_tolerance_ft: float | None) -> float:
    goal = optional_instance(goal, Goal, "goal", "pass field.goal('red') or field.goal('blue')")
    if height_tolerance_ft is not None:
        return positive_scalar(height_tolerance_ft, "height_tolerance_ft", max_abs=MAX_LENGTH_FT)
    goal = goal or load_field().goal("red")
    return goal.opening_height_tolerance_in / IN_PER_FT


def _height_ft(height_ft: object, shooter: ShooterParams) -> float:
    if height_ft is None:
        return shooter.target_height_ft
    return finite_scalar(height_ft, "height_ft", max_abs=MAX_LENGTH_FT)


def scoring_window(
    distance_ft: np.ndarray | float,
    *,
    goal: Goal | None = None,
    height_tolerance_ft: float | None = None,
    height_ft: float | None = None,
    shooter: ShooterParams | None = None,
) -> ScoringWindow:
    """The band of flywheel ticks/s that scores at each distance (eq. 5 and 9).

    Args:
        distance_ft: d (ft), in [1e-6, 1e6]; shape (...).
        goal: supplies ``opening_height_tolerance_in`` (the default field's red goal by default).
        height_tolerance_ft: overrides the goal's tolerance (ft), in (0, 1e6].
        height_ft: y above the launcher (ft), within +-1e6; the shooter's by default.
        shooter: the tuned shooter by default.
    """
    shooter = checked_shooter(shooter)
    tol = _tolerance_ft(goal, height_tolerance_ft)
    y = _height_ft(height_ft, shooter)
    k = ticks_per_ft_s(shooter)
    nominal = launch_solution(distance_ft, y, shooter=shooter)
    low = launch_solution(distance_ft, y - tol, shooter=shooter)
    high = launch_solution(distance_ft, y + tol, shooter=shooter)
    hi = np.where(high.feasible, k * high.speed_ft_s, np.where(low.feasible, np.inf, np.nan))
    return ScoringWindow(
        np.asarray(distance_ft, dtype=float) + 0.0 * nominal.margin_ft,
        k * nominal.speed_ft_s,
        k * low.speed_ft_s,
        hi,
        tol,
    )


@dataclass(frozen=True)
class RangeTolerance:
    """Distances from which a ball at a fixed flywheel speed still scores (eq. 5).

    At speed v the height y(x) = x tan(theta) - a x^2, a = g / (2 v^2 cos^2(theta)), is a parabola with
    its apex at x_a = tan(theta) / (2a). The window is the connected piece of {x : |y(x) - y| <= tol}
    that holds the planned distance: on the rising side (d <= x_a) or the falling side.

    Attributes:
        distance_ft: the planned d (ft).
        ticks_per_s: the flywheel speed (ticks/s).
        d_lo_ft, d_hi_ft: the window (ft); NaN where the ball does not pass d within the tolerance.
        short_ft, long_ft: d - d_lo and d_hi - d (ft): how far short or long the robot may stand.
    """

    distance_ft: np.ndarray
    ticks_per_s: np.ndarray
    d_lo_ft: np.ndarray
    d_hi_ft: np.ndarray
    short_ft: np.ndarray
    long_ft: np.ndarray


def range_tolerance(
    distance_ft: np.ndarray | float,
    ticks_per_s: np.ndarray | float | None = None,
    *,
    goal: Goal | None = None,
    height_tolerance_ft: float | None = None,
    height_ft: float | None = None,
    shooter: ShooterParams | None = None,
) -> RangeTolerance:
    """The range window at a flywheel speed (the planned distance's ticks(d) by default), from eq. 5.

    Args:
        distance_ft: planned d (ft), in [1e-6, 1e6]; shape (...).
        ticks_per_s: flywheel speed (ticks/s), > 0 and at most K * 1e6 (a launch speed of 1e6 ft/s),
            broadcasting against ``distance_ft``; ticks(d) if None.
        goal, height_tolerance_ft, height_ft, shooter: as :func:`scoring_window`.
    """
    shooter = checked_shooter(shooter)
    tol = _tolerance_ft(goal, height_tolerance_ft)
    y = _height_ft(height_ft, shooter)
    d = checked_distance_ft(distance_ft)
    k = ticks_per_ft_s(shooter)
    if ticks_per_s is None:
        ticks = k * launch_solution(d, y, shooter=shooter).speed_ft_s
    else:
        ticks = positive_array(ticks_per_s, "ticks_per_s", max_abs=k * MAX_SPEED_FT_S)
        try:
            ticks = ticks + 0.0 * d
        except ValueError as exc:
            raise ParameterError(
                f"ticks_per_s must broadcast against distance_ft {d.shape}, got shape {ticks.shape}"
            ) from exc
    v = ticks / k
    t = math.tan(shooter.launch_angle_rad)
    with np.errstate(divide="ignore", invalid="ignore"):
        a = drop_coefficient_ft_per_s2(shooter) / (v * v)
        apex_x, apex_y = t / (2.0 * a), t * t / (4.0 * a)
        x1, x2 = _crossings(a, y - tol, shooter)
        x3, x4 = _crossings(a, y + tol, shooter)
        whole = apex_y <= y + tol
        lo = np.where(whole | (d > apex_x), np.where(whole, x1, x4), x1)
        hi = np.where(whole | (d > apex_x), x2, x3)
        lo = np.maximum(lo, 0.0)
        ok = np.isfinite(lo) & np.isfinite(hi) & (d >= lo - 1e-12) & (d <= hi + 1e-12)
    lo, hi = np.where(ok, lo, np.nan), np.where(ok, hi, np.nan)
    return RangeTolerance(d + 0.0 * ticks, ticks, lo, hi, d - lo, hi - d)


# --- feasibility of one pose ---------------------------------------------------------------------


@dataclass(frozen=True)
class ShotFailure:
    """One reason a shot fails.

    Attributes:
        reason: ``"not_below_launch_line"``, ``"flywheel_above_max"``, ``"flywheel_below_min"``,
            ``"outside_launch_zone"``, ``"heading_off_goal"``, ``"out_of_bounds"``, ``"in_keep_out"``.
        amount: by how much the condition is missed, in ``unit``.
        unit: ``"ft"``, ``"ticks/s"``, ``"in"`` or ``"rad"``.
        message: a sentence for people.
    """

    reason: str
    amount: float
    unit: str
    message: str


@dataclass(frozen=True)
class ShotFeasibility:
    """Whether a shot from one pose works, and every reason it does not.

    Attributes:
        feasible: True iff ``failures`` is empty.
        failures: every failing condition, with its amount.
        distance_ft: robot centre to aim point (ft).
        margin_ft: d tan(theta) - y (ft).
        ticks_per_s: ticks(d), NaN when not below the launch line.
        heading_error_rad: heading minus the bearing to the aim point, wrapped to [-pi, pi).
        zones: names of the launch zones the pose satisfies under the zone rule.
    """

    feasible: bool
    failures: tuple[ShotFailure, ...]
    distance_ft: float
    margin_ft: float
    ticks_per_s: float
    heading_error_rad: float
    zones: tuple[str, ...]

    def raise_if_infeasible(self) -> None:
        """Raise :class:`InfeasibleShotError` with the first reason and every message."""
        if self.failures:
            first = self.failures[0]
            raise InfeasibleShotError(first.reason, "; ".join(f.message for f in self.failures), first.amount)


def _zone_rule(zone_rule: str | None, field: Field) -> str:
    """``zone_rule``, or the field file's launch rule for ``None``."""
    if zone_rule is None:
        return field.rules.zone_rule
    if not isinstance(zone_rule, str) or zone_rule not in ZONE_RULES:
        raise ParameterError(f"zone_rule must be one of {list(ZONE_RULES)} or None, got {zone_rule!r}")
    return zone_rule


def opening_heading_tolerance_rad(goal: Goal, distance_in: float, artifact_diameter_in: float) -> float:
    """How far the heading may be off the aim point with the artifact still through the opening (rad).

    ``atan(max(0, (w_aim - d_artifact) / 2) / distance)``: the artifact's centre may pass up to half the
    opening's width at the aim point (``OPENING_WIDTH_AT_AIM`` of ``goal.opening_width_in``) less its
    radius to either side of the aim point, at the horizontal ``distance_in`` from the robot's centre.
    About 7.3 deg at 4 ft and 3.0 deg at 10 ft for the DECODE goal.
    """
    instance_of(goal, Goal, "goal", "pass field.goal('red') or field.goal('blue')")
    artifact_diameter_in = nonnegative_scalar(
        artifact_diameter_in, "artifact_diameter_in", max_abs=MAX_POSITION_IN
    )
    slack_in = max(0.0, (OPENING_WIDTH_AT_AIM * goal.opening_width_in - artifact_diameter_in) / 2.0)
    return math.atan2(slack_in, positive_scalar(distance_in, "distance_in"))


def _zones(field: Field, zones: Iterable[LaunchZone] | None) -> tuple[LaunchZone, ...]:
    """The launch zones to use: the field's by default; ``()`` means anywhere on the field."""
    if zones is None:
        return field.launch_zones
    return tuple(
        instance_of(z, LaunchZone, f"zones[{i}]", "get one with field.zone(name), e.g. field.zone('near')")
        for i, z in enumerate(items(zones, "zones", "LaunchZone objects"))
    )


def shot_feasibility(
    pose_field: np.ndarray,
    *,
    goal: Goal | None = None,
    field: Field | None = None,
    robot: RobotParams | None = None,
    zone_rule: str | None = None,
    zones: Iterable[LaunchZone] | None = None,
    keep_out: Iterable[KeepOut | tuple[float, float, float]] = (),
    heading_tolerance_rad: float | None = None,
    margin_ft: float = DEFAULT_MARGIN_FT,
    height_ft: float | None = None,
) -> ShotFeasibility:
    """Check a shot from ``pose_field`` and list every failing condition with its amount.

    Conditions: margin d tan(theta) - y >= ``margin_ft`` (eq. 10); ticks(d) within
    [min_flywheel_ticks_per_s, usable maximum] (eq. 9, 13-15); inside a launch zone under ``zone_rule``
    (``"center"``: the robot's centre; ``"footprint"``: any part of its rectangle); heading within
    ``heading_tolerance_rad`` of the bearing to the aim point (by default the opening's own,
    :func:`opening_heading_tolerance_rad` at this distance); the footprint inside the walls and clear
    of the goals' footprints and of the ``keep_out`` circles.

    Args:
        pose_field: (3,) ``[x_in, y_in, heading_rad]``, positions within +-1e6 in, heading within +-1e3 rad.
        goal: the goal aimed at (a :class:`Goal`, e.g. ``field.goal("blue")``); the field's red goal by
            default.
        field: the default DECODE field if None.
        robot: the tuned BaseBot if None.
        zone_rule: ``"center"``, ``"footprint"``, or ``None``: the field file's launch rule.
        zones: launch zones to accept, any iterable of :class:`LaunchZone` (the field's by default;
            ``()`` = anywhere).
        keep_out: circles, any iterable of ``KeepOut`` or ``(x_in, y_in, radius_in)``.
        heading_tolerance_rad: >= 0, or ``None``: the opening's at this distance.
        margin_ft: validity margin (ft), in [0, 1e6].
        height_ft: aim height above the launcher (ft), within +-1e6; the shooter's tuned value by default.
    """
    pose = pose_vector(pose_field, "pose_field")
    field = _field(field)
    goal = _goal(goal, field)
    robot = _robot(robot)
    shooter = robot.shooter
    zone_rule = _zone_rule(zone_rule, field)
    tol = (
        None
        if heading_tolerance_rad is None
        else nonnegative_scalar(heading_tolerance_rad, "heading_tolerance_rad")
    )
    margin_req = nonnegative_scalar(margin_ft, "margin_ft", max_abs=MAX_LENGTH_FT)
    y = _height_ft(height_ft, shooter)
    circles = keep_outs(keep_out)
    chosen = _zones(field, zones)
    xy, heading = pose[:2], pose[2]
    offset = goal.aim - xy
    dist_in = float(np.hypot(*offset))
    if dist_in < MIN_DISTANCE_FT * IN_PER_FT:
        raise ParameterError(f"pose_field {pose.tolist()} is on the aim point {goal.aim_xy_in}")
    d = dist_in / IN_PER_FT
    if tol is None:
        tol = opening_heading_tolerance_rad(goal, dist_in, field.artifact_diameter_in)
    sol = launch_solution(d, y, shooter=shooter)
    margin = float(sol.margin_ft)
    ticks = float(ticks_per_ft_s(shooter) * sol.speed_ft_s)
    failures: list[ShotFailure] = []
    if margin < margin_req:
        failures.append(
            ShotFailure(
                "not_below_launch_line",
                margin_req - margin,
                "ft",
                f"d tan(theta) - y = {margin:.3f} ft at {d:.3f} ft, below the margin {margin_req:g} ft",
            )
        )
    usable = shooter.usable_max_flywheel_ticks_per_s
    if np.isfinite(ticks) and ticks > usable:
        failures.append(
            ShotFailure(
                "flywheel_above_max",
                ticks - usable,
                "ticks/s",
                f"needs {ticks:.1f} ticks/s, above the usable maximum {usable:.1f}",
            )
        )
    if np.isfinite(ticks) and ticks < shooter.min_flywheel_ticks_per_s:
        failures.append(
            ShotFailure(
                "flywheel_below_min",
                shooter.min_flywheel_ticks_per_s - ticks,
                "ticks/s",
                f"needs {ticks:.1f} ticks/s, below the minimum {shooter.min_flywheel_ticks_per_s:.1f}",
            )
        )
    pose = np.array([xy[0], xy[1], heading])
    inside = tuple(z.name for z in chosen if bool(over_zone(pose, z.polygon, robot, zone_rule)[0]))
    if chosen and not inside:
        gap = min(float(z.polygon.signed_distance_in(xy)) for z in chosen)
        failures.append(
            ShotFailure(
                "outside_launch_zone",
                gap,
                "in",
                f"outside every launch zone ({zone_rule} rule); centre {gap:.2f} in from the nearest",
            )
        )
    bearing = math.atan2(offset[1], offset[0])
    heading_error = float(wrap_angle(heading - bearing))
    if abs(heading_error) > tol:
        failures.append(
            ShotFailure(
                "heading_off_goal",
                abs(heading_error) - tol,
                "rad",
                f"heading is {math.degrees(heading_error):+.1f} deg off the aim point (the opening allows "
                f"{math.degrees(tol):.1f} deg at {d:.2f} ft)",
            )
        )
    depths = footprint_depths_in(pose, field, robot, circles)
    if depths.walls_in[0] > CONTACT_TOL_IN:
        over = float(depths.walls_in[0])
        message = f"the footprint crosses a wall by {over:.2f} in"
        failures.append(ShotFailure("out_of_bounds", over, "in", message))
    for name, depth in depths.keep_outs_in.items():
        if depth[0] > CONTACT_TOL_IN:
            failures.append(
                ShotFailure(
                    "in_keep_out",
                    float(depth[0]),
                    "in",
                    f"the footprint overlaps {name.replace('_', ' ')}'s base by {float(depth[0]):.2f} in",
                )
            )
    for k, depth in zip(circles, depths.circles_in[0], strict=True):
        if depth > CONTACT_TOL_IN:
            failures.append(
                ShotFailure(
                    "in_keep_out",
                    float(depth),
                    "in",
                    f"the footprint enters the keep-out circle at ({k.x_in:g}, {k.y_in:g}) r={k.radius_in:g} "
                    f"by {float(depth):.2f} in",
                )
            )
    return ShotFeasibility(not failures, tuple(failures), d, margin, ticks, heading_error, inside)


# --- feasibility map -------------------------------------------------------------------------------


@dataclass(frozen=True)
class FeasibilityMap:
    """Shot feasibility over a grid of robot centres, heading facing the aim point.

    Arrays over the grid are (ny, nx), row j at ``y_in[j]``, column i at ``x_in[i]``.

    Attributes:
        x_in (nx,), y_in (ny,): cell centres (in).
        distance_ft: to the aim point (ft).
        ticks_per_s: ticks(d), NaN where not below the launch line.
        margin_ft: d tan(theta) - y (ft).
        in_zone: in some launch zone under ``zone_rule``.
        clear: footprint inside the walls and off both goals' bases.
        feasible: margin, flywheel range, zone and clear all hold.
        goal: the goal aimed at. zone_rule, margin_ft: as used.
    """

    x_in: np.ndarray
    y_in: np.ndarray
    distance_ft: np.ndarray
    ticks_per_s: np.ndarray
    margin_ft: np.ndarray
    in_zone: np.ndarray
    clear: np.ndarray
    feasible: np.ndarray
    goal: Goal
    zone_rule: str
    margin_req_ft: float


def feasibility_map(
    field: Field | None = None,
    goal: Goal | None = None,
    robot: RobotParams | None = None,
    nx: int = 200,
    ny: int = 200,
    *,
    zone_rule: str | None = None,
    margin_ft: float = DEFAULT_MARGIN_FT,
    height_ft: float | None = None,
) -> FeasibilityMap:
    """Vectorised :func:`shot_feasibility` (heading facing the goal) over an ``ny x nx`` grid of the field.

    Args:
        field: the default DECODE field if None.
        goal: the field's red goal if None.
        robot: the tuned BaseBot if None.
        nx, ny: grid cells along x and y, integers in [2, MAX_GRID_CELLS] (checked before anything is
            allocated); cell centres span the walls.
        zone_rule, margin_ft, height_ft: as :func:`shot_feasibility`.
    """
    nx = integer_in(nx, "nx", 2, MAX_GRID_CELLS)
    ny = integer_in(ny, "ny", 2, MAX_GRID_CELLS)
    field = _field(field)
    goal = _goal(goal, field)
    robot = _robot(robot)
    shooter = robot.shooter
    zone_rule = _zone_rule(zone_rule, field)
    margin_req = nonnegative_scalar(margin_ft, "margin_ft", max_abs=MAX_LENGTH_FT)
    y = _height_ft(height_ft, shooter)
    dx, dy = (field.x_max_in - field.x_min_in) / nx, (field.y_max_in - field.y_min_in) / ny
    xs = field.x_min_in + dx * (np.arange(nx) + 0.5)
    ys = field.y_min_in + dy * (np.arange(ny) + 0.5)
    xy = np.stack(np.meshgrid(xs, ys), axis=-1)
    offset = goal.aim - xy
    dist_in = np.maximum(np.hypot(offset[..., 0], offset[..., 1]), MIN_DISTANCE_FT * IN_PER_FT)
    heading = np.arctan2(offset[..., 1], offset[..., 0])
    sol = launch_solution(dist_in / IN_PER_FT, y, shooter=shooter)
    ticks = ticks_per_ft_s(shooter) * sol.speed_ft_s
    with np.errstate(invalid="ignore"):
        flywheel_ok = (ticks <= shooter.usable_max_flywheel_ticks_per_s) & (
            ticks >= shooter.min_flywheel_ticks_per_s
        )
    poses = np.column_stack([xy.reshape(-1, 2), heading.ravel()])
    in_zone = np.zeros(xy.shape[:-1], dtype=bool)
    for zone in field.launch_zones:
        in_zone |= over_zone(poses, zone.polygon, robot, zone_rule).reshape(xy.shape[:-1])
    clear = footprint_depths_in(poses, field, robot).clear.reshape(xy.shape[:-1])
    feasible = (sol.margin_ft >= margin_req) & flywheel_ok & in_zone & clear
    return FeasibilityMap(
        xs,
        ys,
        dist_in / IN_PER_FT,
        ticks,
        sol.margin_ft,
        in_zone,
        clear,
        feasible,
        goal,
        zone_rule,
        margin_req,
    )
