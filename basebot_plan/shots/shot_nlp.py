"""The shot-pose NLP of docs/design.md §5 for one launch-zone piece: its objective terms (travel time,
miss, spin-up) and their weights, its constraints, its seed points and the casadi functions a
:class:`~basebot_plan.shots.planner.ShotPlanner` solves and evaluates (the formulation is written out
in that class's docstring).

Decision vector ``z = (c, [q], n_0, ...)``: the robot centre c (in), with the footprint rule a point q of
the zone piece, and a separating direction per goal base kept in the problem. Parameters ``p = (start
(2), current ticks/s, the 5 weights of :class:`ShotWeights`, margin_ft, 3 per keep-out circle)``. Every
constraint row is ``g >= 0``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .._checks import MAX_POSITION_IN, finite_array, nonnegative_scalar
from ..errors import ParameterError
from ..field import ConvexPolygon, Field, LaunchZone
from ..footprint import field_walls_in
from ..params import IN_PER_FT, RobotParams, ShooterParams
from ..robot.ballistics import (
    MAX_LENGTH_FT,
    drop_coefficient_ft_per_s2,
    launch_speed_squared_expr,
    target_slope_expr,
    ticks_per_ft_s,
    validity_margin_expr,
)
from .arguments import robot_or_default
from .flight import FLYWHEEL_SPEED_ERROR_FRACTION

MAX_WEIGHT = 1e6
"""Largest value of each :class:`ShotWeights` field."""
FEAS_TOL = 1e-6
"""Constraint violation accepted from the solver (in, ft, ticks/s scale)."""
SOLVER_OPTIONS = {
    "ipopt": {
        "ipopt.print_level": 0,
        "print_time": False,
        "ipopt.sb": "yes",
        "ipopt.tol": 1e-9,
        "ipopt.constr_viol_tol": 1e-9,
        "ipopt.max_iter": 200,
    },
    "sqpmethod": {
        "qpsol": "daqp",
        "qpsol_options": {"error_on_fail": False},
        "print_header": False,
        "print_iteration": False,
        "print_time": False,
        "print_status": False,
        "hessian_approximation": "limited-memory",
        "max_iter": 200,
        "tol_pr": 1e-9,
        "tol_du": 1e-9,
    },
}
"""casadi's options for each solver the planner may be built with."""

_SMOOTH_DIST_IN = 0.25  # smoothing of the travel distance at zero (in)
_SMOOTH_TICKS = 1.0  # smoothing of |ticks change| at zero (ticks/s)
_SMOOTH_ABS = 1e-3  # smoothing of |cos|, |sin| in the footprint extent (never below |.|)
_PLANNER_RANGE = (1e-100, 1e100)  # the drive and flywheel values the NLP divides by or squares


@dataclass(frozen=True)
class ShotWeights:
    """Weights of the shot planner's objective, and the error sizes of its sensitivity term.

    J = travel_time_per_s * T_travel + miss_per_in2 * miss_in^2 + spin_up_per_s * T_spin (see
    :class:`ShotPlanner`). Defaults: one second of driving costs 1; a 2 in RMS miss costs 0.2 (as much as
    0.2 s of driving); one second of spin-up costs 0.5 (it overlaps the drive, so it counts for less).

    Fields (each in [0, MAX_WEIGHT]; only their ratios matter, and larger ones overflow the objective):
        travel_time_per_s: weight of the travel-time estimate (1/s).
        miss_per_in2: weight of the squared vertical miss at the target (1/in^2).
        spin_up_per_s: weight of the flywheel spin-up time (1/s).
        range_error_in: sigma_d, the robot's position error along the range (in).
        speed_error_fraction: sigma_v / v0, the flywheel's relative speed error.
    """

    travel_time_per_s: float = 1.0
    miss_per_in2: float = 0.05
    spin_up_per_s: float = 0.5
    range_error_in: float = 2.0
    speed_error_fraction: float = FLYWHEEL_SPEED_ERROR_FRACTION

    def __post_init__(self) -> None:
        for name in (
            "travel_time_per_s",
            "miss_per_in2",
            "spin_up_per_s",
            "range_error_in",
            "speed_error_fraction",
        ):
            nonnegative_scalar(getattr(self, name), f"ShotWeights.{name}", max_abs=MAX_WEIGHT)

    def as_vector(self) -> list[float]:
        return [
            self.travel_time_per_s,
            self.miss_per_in2,
            self.spin_up_per_s,
            self.range_error_in,
            self.speed_error_fraction,
        ]


def planner_robot(robot: object) -> RobotParams:
    """The robot (the tuned BaseBot if None) with the values the NLP uses in a range it can evaluate."""
    robot = robot_or_default(robot)
    lo, hi = _PLANNER_RANGE
    values = {
        "robot.limits.max_wheel_speed_in_per_s": robot.limits.max_wheel_speed_in_per_s,
        "robot.limits.max_accel_in_per_s2": robot.limits.max_accel_in_per_s2,
        "robot.limits.min_accel_in_per_s2": -robot.limits.min_accel_in_per_s2,
        "robot.shooter.flywheel_max_accel_ticks_per_s2": robot.shooter.flywheel_max_accel_ticks_per_s2,
    }
    for name, value in values.items():
        if not lo <= value <= hi:
            raise ParameterError(
                f"{name} must be within [{lo:g}, {hi:g}] in magnitude for the shot planner, got {value:g}"
            )
    if robot.footprint.half_diagonal_in > MAX_POSITION_IN:
        raise ParameterError(
            f"robot.footprint must fit within {MAX_POSITION_IN:g} in of its centre, got "
            f"{robot.footprint.length_in:g} x {robot.footprint.width_in:g} in"
        )
    return robot


def travel_time_s(distance_in: np.ndarray | float, robot: RobotParams | None = None) -> np.ndarray | float:
    """Smooth trapezoid-profile time (s) for straight moves of ``distance_in`` (...) from rest to rest.

    With v = max wheel speed (in/s), a1 = max accel, a2 = |min accel| and k = (1/a1 + 1/a2) / 2, the
    exact time of that profile is P(D) = 2 sqrt(k D) for D <= k v^2 (triangle: v is never reached),
    else D/v + k v; it is C1 at the switch but not differentiable at D = 0. The planner uses
    T(D) = P(sqrt(D^2 + eps^2)) - P(eps) with eps = 0.25 in: T(0) = 0, smooth everywhere, and within
    2 sqrt(k eps) (about 0.16 s) of P(D). The straight-line v is optimistic for strafing (mecanum wheels
    spin faster per in/s sideways) and the turn is assumed to overlap the drive.
    """
    d = finite_array(distance_in, "distance_in", max_abs=MAX_LENGTH_FT * IN_PER_FT)
    out = _travel_time_from_squared(d * d, planner_robot(robot), np.sqrt, np.where)
    return float(out) if np.ndim(out) == 0 else out


def _travel_time_from_squared(distance_sq_in2, robot: RobotParams, sqrt, if_else):
    """:func:`travel_time_s` from the squared distance, for numpy or casadi (``ca.sqrt``, ``ca.if_else``)."""
    lim = robot.limits
    v = lim.max_wheel_speed_in_per_s
    k = 0.5 * (1.0 / lim.max_accel_in_per_s2 + 1.0 / -lim.min_accel_in_per_s2)

    def profile(d):
        return if_else(d <= k * v * v, 2.0 * sqrt(k * d), d / v + k * v)

    return profile(sqrt(distance_sq_in2 + _SMOOTH_DIST_IN**2)) - profile(_SMOOTH_DIST_IN)


def miss_in(distance_ft, height_ft, weights_range_error_in, speed_error_fraction, shooter: ShooterParams):
    """RMS vertical miss at the target (in) from a range error and a flywheel-speed error (eq. 5).

    Differentiating eq. 5 at x = d, v = v0(d) (eq. 9): dy/dx = 2y/d - tan(theta), and
    dy/dv * v0 = 2 (d tan(theta) - y). With sigma_d = range error, f = relative speed error::

        miss^2 = (sigma_d (2y/d - tan(theta)))^2 + (2 f (d tan(theta) - y) * 12)^2    (in^2)

    The range part vanishes at d* = 2y/tan(theta) (the ball is at its apex there); the speed part grows
    with distance. Works on casadi symbols too.
    """
    rng = weights_range_error_in * target_slope_expr(distance_ft, height_ft, shooter)
    spd = 2.0 * speed_error_fraction * validity_margin_expr(distance_ft, height_ft, shooter) * IN_PER_FT
    return (rng * rng + spd * spd) ** 0.5


def build_zone_problem(
    zone: LaunchZone | None,
    *,
    robot: RobotParams,
    field: Field,
    aim: np.ndarray,
    height_ft: float,
    zone_rule: str,
    polygons: tuple[ConvexPolygon, ...],
    max_keep_out: int,
    solver: str,
    n_seeds: int,
) -> dict:
    """The NLP for one zone piece (None: no zone constraint), aiming at ``aim`` (2,) from ``height_ft``
    below it, with the goal bases ``polygons`` and ``max_keep_out`` circle slots.

    Returns:
        A dict: ``zone``; ``solvers`` (casadi ``nlpsol`` functions, ``solver`` first, then IPOPT);
        ``terms`` ``(z, p) -> (f, g, travel, miss, spin, ticks, m)``; ``violation``, ``g ->`` the worst
        constraint violation; ``guess``, :func:`seed_guess`; the ``seeds`` (S, 2); ``seed_guesses``
        (S - 1, nz), the guess of every seed but the last (the solve puts the start or the warm start in
        its place), and ``seed_values``, ``(centre, p) -> (f, violation, z)`` of them all
        (:func:`_seed_values`); ``lbg`` and ``ubg`` (casadi DMs); and ``nz``, the decision vector's size.
    """
    shooter = robot.shooter
    c = ca.SX.sym("c", 2)
    q = ca.SX.sym("q", 2) if zone is not None and zone_rule == "footprint" else None
    normals = [ca.SX.sym(f"n{i}", 2) for i in range(len(polygons))]
    z = ca.vertcat(c, *([] if q is None else [q]), *normals)
    p = ca.SX.sym("p", 3 + 5 + 1 + 3 * max_keep_out)
    start, current, w, margin_req = p[0:2], p[2], p[3:8], p[8]
    off = aim - c
    dist_in = ca.sqrt(ca.sumsqr(off))
    d = dist_in / IN_PER_FT
    m = validity_margin_expr(d, height_ft, shooter)
    ticks = ticks_per_ft_s(shooter) * ca.sqrt(launch_speed_squared_expr(d, ca.fmax(m, 1e-6), shooter))
    travel = _travel_time_from_squared(ca.sumsqr(c - start), robot, ca.sqrt, ca.if_else)
    miss = miss_in(d, height_ft, w[3], w[4], shooter)
    spin = (
        ca.sqrt((ticks - current) ** 2 + _SMOOTH_TICKS**2) - _SMOOTH_TICKS
    ) / shooter.flywheel_max_accel_ticks_per_s2
    f = w[0] * travel + w[1] * miss * miss + w[2] * spin
    rows = [
        *_shot_rows(d, m, margin_req, shooter),
        *_wall_rows(c, off, dist_in, robot, field),
        *_zone_rows(zone, c, q, robot),
        *_keep_out_rows(c, p, normals, polygons, robot.footprint.half_diagonal_in, max_keep_out),
    ]
    g_vec = ca.vertcat(*rows)
    nlp = {"x": z, "p": p, "f": f, "g": g_vec}
    solvers = [
        ca.nlpsol("shot", name, nlp, SOLVER_OPTIONS[name]) for name in dict.fromkeys([solver, "ipopt"])
    ]
    terms = ca.Function("terms", [z, p], [f, g_vec, travel, miss, spin, ticks, m])
    g_sym = ca.SX.sym("g", g_vec.numel())
    violation = ca.Function("violation", [g_sym], [ca.mmax(ca.fmax(-g_sym, 0.0))])  # lbg = 0, ubg = inf
    seeds = zone_seeds(zone, field, n_seeds)
    guess = seed_guess(zone if q is not None else None, polygons)
    guesses = np.array(guess.map(len(seeds) - 1)(seeds[:-1].T)).T
    prob = {
        "zone": zone,
        "solvers": solvers,
        "terms": terms,
        "violation": violation,
        "guess": guess,
        "seeds": seeds,
        "seed_guesses": guesses,
        "seed_values": _seed_values(ca.Function("fv", [z, p], [f, violation(g_vec)]), guess, guesses),
        "lbg": ca.DM.zeros(len(rows)),
        "ubg": ca.DM.inf(len(rows)),
        "nz": z.numel(),
    }
    return prob


def seed_guess(zone: LaunchZone | None, polygons: tuple[ConvexPolygon, ...]) -> ca.Function:
    """``c (2,) -> z``: the decision vector seeded from a centre c: c itself; with the footprint rule
    (``zone`` given) q = c pulled toward the zone's centroid until it is inside; and for each goal base the
    unit vector from its nearest boundary point to c (the best separating direction when c is outside)."""
    c = ca.SX.sym("c", 2)
    parts = [c]
    if zone is not None:
        poly = zone.polygon
        cen = poly.centroid_in
        a_mat, b_vec = poly.halfplanes
        reach = ca.inf
        for a_row, room in zip(a_mat, b_vec - a_mat @ cen, strict=True):
            step = ca.dot(ca.DM(a_row), c - cen)
            reach = ca.fmin(reach, ca.if_else(step > 0.0, room / step, ca.inf))
        parts.append(cen + ca.fmax(ca.fmin(reach, 1.0), 0.0) * (c - cen))
    for poly in polygons:
        nearest, best = None, None
        for a, ab, length_sq in zip(poly.vertices, poly.edges, poly.edge_lengths_sq, strict=True):
            t = ca.fmax(ca.fmin(ca.dot(ca.DM(ab), c - a) / length_sq, 1.0), 0.0)
            point = a + t * ab
            d2 = ca.sumsqr(point - c)
            if nearest is None:
                nearest, best = point, d2
            else:  # the first nearest edge on a tie, as argmin
                nearest, best = ca.if_else(d2 < best, point, nearest), ca.fmin(d2, best)
        away = c - nearest
        parts.append(away / ca.fmax(ca.norm_2(away), 1e-9))
    return ca.Function("seed_guess", [c], [ca.vertcat(*parts)])


def _seed_values(fv: ca.Function, guess: ca.Function, guesses: np.ndarray) -> ca.Function:
    """``(centre (2,), p) -> (f (1, S), violation (1, S), z_last)``: ``fv`` (the objective and the worst
    constraint violation) of every fixed seed's decision vector ``guesses`` (S - 1, nz), built in as
    constants, and of ``z_last``, the ``guess`` from ``centre``, in the last column, in one call."""
    centre, p = ca.SX.sym("centre", 2), ca.SX.sym("p", fv.size1_in(1))
    z_last = guess(centre)
    n = len(guesses) + 1
    columns = ca.horzcat(ca.DM(guesses.T), z_last)
    f, violation = fv.map("fv_seeds", "serial", n, [1], [])(columns, p)  # p is every column's
    return ca.Function("seed_values", [centre, p], [f, violation, z_last])


def _shot_rows(d, m, margin_req, shooter: ShooterParams) -> list:
    """The validity margin (eq. 10) and the flywheel range (eq. 8 times the margin m, so smooth)."""
    k = ticks_per_ft_s(shooter)
    speed2 = k * k * drop_coefficient_ft_per_s2(shooter) * d * d  # K^2 v0^2 m (eq. 8 times m)
    return [
        m - margin_req,
        shooter.usable_max_flywheel_ticks_per_s**2 * m - speed2,
        speed2 - shooter.min_flywheel_ticks_per_s**2 * m,
    ]


def _wall_rows(c, off, dist_in, robot: RobotParams, field: Field) -> list:
    """The footprint, facing along ``off``, inside the walls: c -+ its rotated half extent (smooth |.|)."""
    hl, hw = 0.5 * robot.footprint.length_in, 0.5 * robot.footprint.width_in
    ux = ca.sqrt((off[0] / dist_in) ** 2 + _SMOOTH_ABS**2)
    uy = ca.sqrt((off[1] / dist_in) ** 2 + _SMOOTH_ABS**2)
    ex, ey = hl * ux + hw * uy, hl * uy + hw * ux
    x_min, x_max, y_min, y_max = field_walls_in(field, robot)  # with the robot's wall clearance
    return [c[0] - ex - x_min, x_max - c[0] - ex, c[1] - ey - y_min, y_max - c[1] - ey]


def _zone_rows(zone: LaunchZone | None, c, q, robot: RobotParams) -> list:
    """In the zone piece: c (center rule) or q (footprint rule) inside it, q within the footprint's
    inscribed radius of c."""
    if zone is None:
        return []
    a_mat, b_vec = zone.polygon.halfplanes
    point = c if q is None else q
    rows = [float(b) - ca.dot(ca.DM(a_row), point) for a_row, b in zip(a_mat, b_vec, strict=True)]
    if q is not None:
        r_in = 0.5 * min(robot.footprint.length_in, robot.footprint.width_in)
        rows.append(r_in**2 - ca.sumsqr(c - q))
    return rows


def _keep_out_rows(
    c, p, normals, polygons: tuple[ConvexPolygon, ...], radius: float, max_keep_out: int
) -> list:
    """Clear of each circle slot by the footprint's half diagonal ``radius``, and each goal base behind
    its separating direction n (|n| <= 1) by ``radius``."""
    rows = []
    for i in range(max_keep_out):
        o, r = p[9 + 3 * i : 11 + 3 * i], p[11 + 3 * i]
        rows.append(ca.sumsqr(c - o) - (r + radius) ** 2)
    for n, poly in zip(normals, polygons, strict=True):
        rows += [ca.dot(n, c - ca.DM(v)) - radius for v in poly.vertices]
        rows.append(1.0 - ca.sumsqr(n))
    return rows


def zone_seeds(zone: LaunchZone | None, field: Field, n: int) -> np.ndarray:
    """Seed centres (about n, 2): a lattice over the zone piece (or the field), the piece's centroid last."""
    side = max(2, int(math.ceil(math.sqrt(2 * n))))
    if zone is None:
        gx, gy = np.meshgrid(
            np.linspace(field.x_min_in, field.x_max_in, side + 2)[1:-1],
            np.linspace(field.y_min_in, field.y_max_in, side + 2)[1:-1],
        )
        return np.stack([gx.ravel(), gy.ravel()], axis=1)
    v = zone.polygon.vertices
    lo, hi = v.min(axis=0), v.max(axis=0)
    gx, gy = np.meshgrid(np.linspace(lo[0], hi[0], side + 2)[1:-1], np.linspace(lo[1], hi[1], side + 2)[1:-1])
    pts = np.stack([gx.ravel(), gy.ravel()], axis=1)
    inside = pts[zone.polygon.contains(pts)]
    return np.vstack([inside, zone.polygon.centroid_in[None, :]])
