"""Shots: launch feasibility of a pose, the feasible distance interval, and feasibility maps.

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
``field``, ``goal``, ``robot``, ``zone_rule``, ``zones`` and ``height_ft`` as
:mod:`basebot_plan.shots.arguments` says; ``keep_out`` any iterable of its items, read once; positions
within +-1e6 in and headings within +-1e3 rad (:func:`~basebot_plan._checks.pose_vector`); distances,
heights and margins within the ballistic model's ranges (:mod:`basebot_plan.robot.ballistics`); map
sizes ``nx``, ``ny`` in [2, :data:`MAX_GRID_CELLS`].

The flywheel speeds and distances that still score (eq. 5) are in :mod:`basebot_plan.shots.scoring`; the
shot planner that chooses where to shoot from is in :mod:`basebot_plan.shots.planner`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from .._checks import (
    MAX_POSITION_IN,
    finite_array,
    instance_of,
    integer_in,
    nonnegative_scalar,
    pose_vector,
    positive_scalar,
)
from ..errors import InfeasibleShotError, ParameterError
from ..field import Field, Goal, LaunchZone
from ..footprint import CONTACT_TOL_IN, KeepOutCircle, footprint_depths_in, keep_outs, over_zone
from ..geometry import wrap_angle
from ..params import IN_PER_FT, RobotParams, ShooterParams
from ..robot.ballistics import (
    MAX_LENGTH_FT,
    MIN_DISTANCE_FT,
    checked_shooter,
    drop_coefficient_ft_per_s2,
    launch_solution,
    min_speed_distance_ft,
    ticks_expr,
    ticks_per_ft_s,
)
from .arguments import (
    field_or_default,
    goal_or_default,
    height_or_default,
    robot_or_default,
    zone_rule_or_default,
    zones_or_default,
)

DEFAULT_MARGIN_FT = 0.25
"""Default validity margin: the target must be at least 3 in below the launch line (eq. 10)."""

OPENING_WIDTH_AT_AIM = 2.0 / 3.0
"""The goal opening's width at the aim point, as a fraction of its full width: the opening is roughly
a triangle (field facts) and the aim point its centre, where a triangle is 2/3 as wide as its base."""

MAX_GRID_CELLS = 2000
"""Largest ``nx`` or ``ny`` of :func:`feasibility_map` (2000 x 2000 cells: about 0.9 GB at the peak, 7 s)."""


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


def height_crossings_ft(a, height_ft, shooter: ShooterParams):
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
    """Distances where v0(d) = V (eq. 8 solved for d, see :func:`height_crossings_ft`), or None if none."""
    a = drop_coefficient_ft_per_s2(shooter) / (speed_ft_s * speed_ft_s)
    near, far = height_crossings_ft(a, height_ft, shooter)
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


def shot_feasibility(
    pose_field: np.ndarray,
    *,
    goal: Goal | None = None,
    field: Field | None = None,
    robot: RobotParams | None = None,
    zone_rule: str | None = None,
    zones: Iterable[LaunchZone] | None = None,
    keep_out: Iterable[KeepOutCircle | tuple[float, float, float]] = (),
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
        keep_out: circles, any iterable of ``KeepOutCircle`` or ``(x_in, y_in, radius_in)``.
        heading_tolerance_rad: >= 0, or ``None``: the opening's at this distance.
        margin_ft: validity margin (ft), in [0, 1e6].
        height_ft: aim height above the launcher (ft), within +-1e6; the shooter's tuned value by default.
    """
    pose = pose_vector(pose_field, "pose_field")
    field = field_or_default(field)
    goal = goal_or_default(goal, field)
    robot = robot_or_default(robot)
    shooter = robot.shooter
    zone_rule = zone_rule_or_default(zone_rule, field)
    tol = (
        None
        if heading_tolerance_rad is None
        else nonnegative_scalar(heading_tolerance_rad, "heading_tolerance_rad")
    )
    margin_req = nonnegative_scalar(margin_ft, "margin_ft", max_abs=MAX_LENGTH_FT)
    y = height_or_default(height_ft, shooter)
    circles = keep_outs(keep_out)
    chosen = zones_or_default(field, zones)
    offset = goal.aim - pose[:2]
    dist_in = float(np.hypot(*offset))
    if dist_in < MIN_DISTANCE_FT * IN_PER_FT:
        raise ParameterError(f"pose_field {pose.tolist()} is on the aim point {goal.aim_xy_in}")
    d = dist_in / IN_PER_FT
    if tol is None:
        tol = opening_heading_tolerance_rad(goal, dist_in, field.artifact_diameter_in)
    sol = launch_solution(d, y, shooter=shooter)
    margin = float(sol.margin_ft)
    ticks = float(ticks_per_ft_s(shooter) * sol.speed_ft_s)
    inside, zone_failures = _zone_failures(pose, chosen, robot, zone_rule)
    heading_error = float(wrap_angle(pose[2] - math.atan2(offset[1], offset[0])))
    failures = [
        *_launch_failures(d, margin, margin_req, ticks, shooter),
        *zone_failures,
        *_heading_failures(heading_error, tol, d),
        *_footprint_failures(pose, field, robot, circles),
    ]
    return ShotFeasibility(not failures, tuple(failures), d, margin, ticks, heading_error, inside)


def _launch_failures(
    d: float, margin: float, margin_req: float, ticks: float, shooter: ShooterParams
) -> list[ShotFailure]:
    """The validity margin (eq. 10) and the flywheel range (eq. 9, 13-15) of a shot from ``d`` ft."""
    failures = []
    if margin < margin_req:
        failures.append(
            ShotFailure(
                "not_below_launch_line",
                margin_req - margin,
                "ft",
                f"d tan(theta) - y = {margin:.3f} ft at {d:.3f} ft, below the margin {margin_req:g} ft",
            )
        )
    return failures + flywheel_failures(ticks, shooter)


def flywheel_failures(ticks: float, shooter: ShooterParams) -> list[ShotFailure]:
    """The flywheel range (eq. 13-15 against the shooter's limits): a failure when ``ticks`` (a finite
    speed) is above the usable maximum or below the minimum, none otherwise."""
    failures = []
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
    return failures


def _zone_failures(
    pose: np.ndarray, zones: tuple[LaunchZone, ...], robot: RobotParams, zone_rule: str
) -> tuple[tuple[str, ...], list[ShotFailure]]:
    """The names of the ``zones`` the pose (3,) is in under ``zone_rule``, and the failure when there are
    zones and it is in none."""
    inside = tuple(z.name for z in zones if bool(over_zone(pose, z.polygon, robot, zone_rule)[0]))
    if not zones or inside:
        return inside, []
    gap = min(float(z.polygon.signed_distance_in(pose[:2])) for z in zones)
    message = f"outside every launch zone ({zone_rule} rule); centre {gap:.2f} in from the nearest"
    return inside, [ShotFailure("outside_launch_zone", gap, "in", message)]


def _heading_failures(heading_error: float, tol: float, d: float) -> list[ShotFailure]:
    """The heading's failure when it is more than ``tol`` (rad) off the aim point, ``d`` ft away."""
    if abs(heading_error) <= tol:
        return []
    message = (
        f"heading is {math.degrees(heading_error):+.1f} deg off the aim point (the opening allows "
        f"{math.degrees(tol):.1f} deg at {d:.2f} ft)"
    )
    return [ShotFailure("heading_off_goal", abs(heading_error) - tol, "rad", message)]


def _footprint_failures(
    pose: np.ndarray, field: Field, robot: RobotParams, circles: tuple[KeepOutCircle, ...]
) -> list[ShotFailure]:
    """The footprint at the pose (3,) past the walls, on a goal's base, or in a keep-out circle."""
    failures = []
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
    return failures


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
    field = field_or_default(field)
    goal = goal_or_default(goal, field)
    robot = robot_or_default(robot)
    shooter = robot.shooter
    zone_rule = zone_rule_or_default(zone_rule, field)
    margin_req = nonnegative_scalar(margin_ft, "margin_ft", max_abs=MAX_LENGTH_FT)
    y = height_or_default(height_ft, shooter)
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
