"""Shot pose optimisation: docs/design.md §5's NLP in casadi.

Decision: the shot position (the heading faces the aim point). Objective: weighted travel time from the
current pose, the shot's sensitivity to range and flywheel-speed error, and the flywheel speed change.
Constraints: a launch zone (convex pieces, each solved, the best kept), the field less the robot's
half-size, keep-out circles, the validity margin (eq. 10) and the flywheel range. The problem is built
once per zone (:class:`ShotPlanner`) and re-solved with parameters; launch feasibility itself lives in
:mod:`basebot_plan.shots.feasibility`, and every answer is re-checked there.

Arguments are checked as in :mod:`basebot_plan.shots.feasibility` (types, iterables read once, positions and
headings bounded); sizes have documented ranges (``seeds_per_zone`` in [1, :data:`MAX_SEEDS_PER_ZONE`],
``max_keep_out`` in [0, :data:`MAX_KEEP_OUT`], ``cycles`` in [1, :data:`MAX_CYCLES`]), and
``current_ticks_per_s`` is at most :data:`MAX_TICKS_FACTOR` times the flywheel's maximum. An exception
casadi raises while building or solving becomes a :class:`~basebot_plan.errors.ParameterError` (build)
or :class:`~basebot_plan.errors.SolverError` (solve) that names the inputs.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .._checks import (
    MAX_POSITION_IN,
    finite_array,
    integer_in,
    items,
    nonnegative_scalar,
    optional_instance,
    params_or_default,
    pose_vector,
    positive_scalar,
)
from ..errors import InfeasibleShotError, ParameterError, SolverError
from ..field import Field, Goal, LaunchZone
from ..footprint import KeepOut, field_walls_in, keep_outs
from ..motion.moves import flywheel_spinup, turn
from ..params import IN_PER_FT, RobotParams, ShooterParams
from ..robot.ballistics import (
    MAX_LENGTH_FT,
    drop_coefficient_ft_per_s2,
    launch_speed_squared_expr,
    target_slope_expr,
    ticks_per_ft_s,
    validity_margin_expr,
)
from .feasibility import (
    DEFAULT_MARGIN_FT,
    DistanceInterval,
    _field,
    _goal,
    _robot,
    _zone_rule,
    _zones,
    feasible_distance_interval,
    shot_feasibility,
)

MAX_SEEDS_PER_ZONE = 4096
"""Largest ``seeds_per_zone`` of :class:`ShotPlanner` (each seed is one column of a mapped evaluation)."""
MAX_KEEP_OUT = 64
"""Largest ``max_keep_out`` of :class:`ShotPlanner` (each circle adds a constraint and 3 parameters)."""
MAX_CYCLES = 1000
"""Largest integer ``cycles`` of :func:`plan_shot_sequence`."""
MAX_WEIGHT = 1e6
"""Largest value of each :class:`ShotWeights` field."""
MAX_TICKS_FACTOR = 10.0
"""``current_ticks_per_s`` may be at most this times ``max_flywheel_ticks_per_s`` (a measured speed)."""

_SMOOTH_DIST_IN = 0.25  # smoothing of the travel distance at zero (in)
_SMOOTH_TICKS = 1.0  # smoothing of |ticks change| at zero (ticks/s)
_SMOOTH_ABS = 1e-3  # smoothing of |cos|, |sin| in the footprint extent (never below |.|)
_SOLVER_OPTIONS = {
    "ipopt": {
        "ipopt.print_level": 0,
        "print_time": False,
        "ipopt.sb": "yes",
        "ipopt.tol": 1e-9,
        "ipopt.constr_viol_tol": 1e-9,
        "ipopt.max_iter": 200,
    },
    "sqpmethod": {
        "qpsol": "qrqp",
        "qpsol_options": {"print_iter": False, "print_header": False, "error_on_fail": False},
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
_INFEASIBLE_STATUSES = ("Infeasible_Problem_Detected", "Local_Infeasibility")
_FEAS_TOL = 1e-6  # constraint tolerance accepted from the solver (in, ft, ticks/s scale)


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
    speed_error_fraction: float = 0.02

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


@dataclass(frozen=True)
class ZoneAttempt:
    """One zone piece's solve: its name, solver status, objective (NaN if none) and iterations."""

    zone: str
    status: str
    objective: float
    iterations: int


@dataclass(frozen=True)
class ShotPlan:
    """A chosen shot pose.

    Attributes:
        pose_field: (3,) ``[x_in, y_in, heading_rad]``, heading facing the aim point.
        distance_ft: to the aim point (ft).
        ticks_per_s: flywheel speed ticks(d).
        margin_ft: d tan(theta) - y (ft).
        flywheel_headroom_ticks_per_s: usable maximum minus ``ticks_per_s``.
        objective: J at the solution; travel_time_s, miss_in: its terms (unweighted). ``travel_time_s``
            is the drive alone (:func:`travel_time_s`); see ``turn_time_s`` and :attr:`time_away_s`.
        spin_up_s: the flywheel's jerk-limited spin-up from the current speed to ``ticks_per_s``,
            exactly :func:`~basebot_plan.motion.moves.flywheel_spinup`'s duration (the objective uses a
            smooth speed-change / acceleration estimate of it, which the solver can differentiate).
        zone: the launch zone piece it lies in (``"anywhere"`` when planned without zones).
        status: the solver's return status for that zone; iterations: its iteration count.
        attempts: every zone piece tried.
        start_pose_field: (3,) where the robot came from; current_ticks_per_s: the flywheel speed then.
        turn_time_s: the jerk-limited turn in place from the start heading to the shot's, the shortest
            way round, within the angular limits (:func:`~basebot_plan.motion.moves.turn`'s duration).
    """

    pose_field: np.ndarray
    distance_ft: float
    ticks_per_s: float
    margin_ft: float
    flywheel_headroom_ticks_per_s: float
    objective: float
    travel_time_s: float
    miss_in: float
    spin_up_s: float
    zone: str
    status: str
    iterations: int
    attempts: tuple[ZoneAttempt, ...]
    start_pose_field: np.ndarray
    current_ticks_per_s: float
    turn_time_s: float = 0.0

    @property
    def time_away_s(self) -> float:
        """How long until the robot is at the shot pose (s): the longer of the drive and the turn, which
        overlap (the routine planner turns on the way); a pose already reached still needs its turn."""
        return max(self.travel_time_s, self.turn_time_s)


_PLANNER_RANGE = (1e-100, 1e100)  # the drive and flywheel values the NLP divides by or squares


def _planner_robot(robot: object) -> RobotParams:
    """The robot (the tuned BaseBot if None) with the values the NLP uses in a range it can evaluate."""
    robot = _robot(robot)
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
    out = _travel_time_from_squared(d * d, _planner_robot(robot), np.sqrt, np.where)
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


class ShotPlanner:
    """The shot-pose NLP (docs/design.md §5), built once per field, robot, goal and zone rule.

    Decision: the robot centre c = (x, y) in inches; the heading faces the aim point g. With
    D = |c - start|, d = |g - c| / 12 and the terms of :func:`travel_time_s` and :func:`miss_in`::

        min   w_t T_travel(D) + w_m miss(d)^2 + w_s |ticks(d) - current| / flywheel_max_accel
        s.t.  d tan(theta) - y >= margin_ft                           (eq. 10)
              min_ticks^2 m <= K^2 g d^2 / (2 c^2) <= usable_max^2 m  (flywheel range, eq. 8 times m)
              c in the zone piece (center rule: A c <= b; footprint rule: a point q of the piece within
              the footprint's inscribed radius of c, a sufficient condition for overlap)
              walls: c -+ rotated half extent inside the walls (smooth |.| from above)
              keep-out circles: |c - o|^2 >= (r + R)^2, R = the footprint's half diagonal
              goal bases: a separating direction n, |n| <= 1, with n.(c - v_k) >= R for every vertex

    One casadi ``nlpsol`` per zone piece, with the start, flywheel speed, weights, margin and up to
    ``max_keep_out`` circles as parameters. ``solver="sqpmethod"`` (the default: SQP with casadi's
    qrqp and a BFGS Hessian, about 3x faster than IPOPT on these tiny problems) falls back to IPOPT
    when it fails; ``solver="ipopt"`` uses IPOPT alone. Each solve starts from the best of a fixed set of
    seed points inside the piece (objective and constraints evaluated in one mapped casadi call) or the
    ``warm_start`` plan, so the local solver lands in the best basin; the best piece is kept.

    Goal bases that cannot come near a feasible shot (within d_lo of their own aim point even with the
    robot's radius added) are left out of the problem.

    Args:
        field: a :class:`Field` (the default DECODE field if None).
        robot: a :class:`~basebot_plan.params.RobotParams` (the tuned BaseBot if None).
        goal: a :class:`Goal` of the field, e.g. ``field.goal("blue")`` (the red goal if None).
        zone_rule: ``"center"``, ``"footprint"``, or ``None``: the field file's launch rule.
        zones: any iterable of :class:`LaunchZone` (the field's if None; ``()`` = anywhere).
        max_keep_out: keep-out circles a solve may take, an integer in [0, MAX_KEEP_OUT].
        height_ft: the aim height above the launcher (ft), in (0, 1e6]; the shooter's if None.
        seeds_per_zone: an integer in [1, MAX_SEEDS_PER_ZONE].
        solver: ``"sqpmethod"`` or ``"ipopt"``.

    Attributes:
        field, robot, goal, zone_rule, max_keep_out, height_ft: as built.
        zones: the zone pieces (``()`` = anywhere on the field).
        solver: ``"sqpmethod"`` or ``"ipopt"``.
        seeds_per_zone: how many seed points per zone piece the initial guess is chosen from.

    Raises:
        ParameterError: a bad argument, or casadi failing to build the problem for these values.
    """

    def __init__(
        self,
        field: Field | None = None,
        robot: RobotParams | None = None,
        goal: Goal | None = None,
        *,
        zone_rule: str | None = None,
        zones: Iterable[LaunchZone] | None = None,
        max_keep_out: int = 4,
        height_ft: float | None = None,
        seeds_per_zone: int = 64,
        solver: str = "sqpmethod",
    ):
        self.field = _field(field)
        self.robot = _planner_robot(robot)
        self.goal = _goal(goal, self.field)
        self.zone_rule = _zone_rule(zone_rule, self.field)
        self.zones = _zones(self.field, zones)
        if not isinstance(solver, str) or solver not in _SOLVER_OPTIONS:
            raise ParameterError(f"solver must be one of {sorted(_SOLVER_OPTIONS)}, got {solver!r}")
        self.solver = solver
        self.max_keep_out = integer_in(max_keep_out, "max_keep_out", 0, MAX_KEEP_OUT)
        seeds_per_zone = integer_in(seeds_per_zone, "seeds_per_zone", 1, MAX_SEEDS_PER_ZONE)
        shooter = self.robot.shooter
        self.height_ft = (
            shooter.target_height_ft
            if height_ft is None
            else positive_scalar(height_ft, "height_ft", max_abs=MAX_LENGTH_FT)
        )
        self._interval0 = feasible_distance_interval(self.height_ft, shooter=shooter, margin_ft=0.0)
        reach_in = self._interval0.d_lo_ft * IN_PER_FT
        radius = self.robot.footprint.half_diagonal_in
        self._polygons = tuple(
            g.footprint
            for g in self.field.goals.values()
            if not (g is self.goal or g.aim_xy_in == self.goal.aim_xy_in)
            or float(np.max(np.linalg.norm(g.footprint.vertices - self.goal.aim, axis=1))) + radius > reach_in
        )
        pieces = self.zones or (None,)
        try:
            self._problems = tuple(self._build(piece, seeds_per_zone) for piece in pieces)
        except (RuntimeError, ArithmeticError) as exc:
            raise ParameterError(
                f"the shot NLP cannot be built for field {self.field.name!r}, the {self.goal.alliance} "
                f"goal and this robot ({type(exc).__name__}: {exc}); check the robot's footprint, "
                f"limits and shooter values"
            ) from exc

    # The problem for one zone piece (None = no zone constraint).
    def _build(self, zone: LaunchZone | None, n_seeds: int) -> dict:
        robot, shooter, field = self.robot, self.robot.shooter, self.field
        k = ticks_per_ft_s(shooter)
        c = ca.SX.sym("c", 2)
        extra = []
        q = ca.SX.sym("q", 2) if zone is not None and self.zone_rule == "footprint" else None
        if q is not None:
            extra.append(q)
        normals = [ca.SX.sym(f"n{i}", 2) for i in range(len(self._polygons))]
        z = ca.vertcat(c, *extra, *normals)
        p = ca.SX.sym("p", 3 + 5 + 1 + 3 * self.max_keep_out)
        start, current, w, margin_req = p[0:2], p[2], p[3:8], p[8]
        aim = self.goal.aim
        off = aim - c
        dist_in = ca.sqrt(ca.sumsqr(off))
        d = dist_in / IN_PER_FT
        y = self.height_ft
        m = validity_margin_expr(d, y, shooter)
        ticks = k * ca.sqrt(launch_speed_squared_expr(d, ca.fmax(m, 1e-6), shooter))
        travel = _travel_time_from_squared(ca.sumsqr(c - start), robot, ca.sqrt, ca.if_else)
        miss = miss_in(d, y, w[3], w[4], shooter)
        spin = (
            ca.sqrt((ticks - current) ** 2 + _SMOOTH_TICKS**2) - _SMOOTH_TICKS
        ) / shooter.flywheel_max_accel_ticks_per_s2
        f = w[0] * travel + w[1] * miss * miss + w[2] * spin
        g, lbg, ubg = [], [], []

        def add(expr, lo, hi):
            g.append(expr)
            lbg.append(lo)
            ubg.append(hi)

        add(m - margin_req, 0.0, ca.inf)
        speed2 = k * k * drop_coefficient_ft_per_s2(shooter) * d * d  # K^2 v0^2 m (eq. 8 times m)
        add(shooter.usable_max_flywheel_ticks_per_s**2 * m - speed2, 0.0, ca.inf)
        add(speed2 - shooter.min_flywheel_ticks_per_s**2 * m, 0.0, ca.inf)
        hl, hw = 0.5 * robot.footprint.length_in, 0.5 * robot.footprint.width_in
        ux = ca.sqrt((off[0] / dist_in) ** 2 + _SMOOTH_ABS**2)
        uy = ca.sqrt((off[1] / dist_in) ** 2 + _SMOOTH_ABS**2)
        ex, ey = hl * ux + hw * uy, hl * uy + hw * ux
        x_min, x_max, y_min, y_max = field_walls_in(field, robot)  # with the robot's wall clearance
        add(c[0] - ex - x_min, 0.0, ca.inf)
        add(x_max - c[0] - ex, 0.0, ca.inf)
        add(c[1] - ey - y_min, 0.0, ca.inf)
        add(y_max - c[1] - ey, 0.0, ca.inf)
        if zone is not None:
            a_mat, b_vec = zone.polygon.halfplanes
            point = c if q is None else q
            for a_row, b in zip(a_mat, b_vec, strict=True):
                add(float(b) - ca.dot(ca.DM(a_row), point), 0.0, ca.inf)
            if q is not None:
                r_in = 0.5 * min(robot.footprint.length_in, robot.footprint.width_in)
                add(r_in**2 - ca.sumsqr(c - q), 0.0, ca.inf)
        radius = robot.footprint.half_diagonal_in
        for i in range(self.max_keep_out):
            o, r = p[9 + 3 * i : 11 + 3 * i], p[11 + 3 * i]
            add(ca.sumsqr(c - o) - (r + radius) ** 2, 0.0, ca.inf)
        for n, poly in zip(normals, self._polygons, strict=True):
            for v in poly.vertices:
                add(ca.dot(n, c - ca.DM(v)) - radius, 0.0, ca.inf)
            add(1.0 - ca.sumsqr(n), 0.0, ca.inf)
        g_vec = ca.vertcat(*g)
        nlp = {"x": z, "p": p, "f": f, "g": g_vec}
        solvers = [
            ca.nlpsol("shot", name, nlp, _SOLVER_OPTIONS[name])
            for name in dict.fromkeys([self.solver, "ipopt"])
        ]
        terms = ca.Function("terms", [z, p], [f, g_vec, travel, miss, spin, ticks, m])
        seeds = self._seeds(zone, n_seeds)
        return {
            "zone": zone,
            "solvers": solvers,
            "terms": terms,
            "batch": terms.map(len(seeds)),
            "seeds": seeds,
            "lbg": np.array(lbg),
            "ubg": np.array(ubg),
            "nz": z.numel(),
            "has_q": q is not None,
        }

    def _seeds(self, zone: LaunchZone | None, n: int) -> np.ndarray:
        """Seed centres (n, 2): a lattice over the zone piece (or the field)."""
        side = max(2, int(math.ceil(math.sqrt(2 * n))))
        if zone is None:
            f = self.field
            gx, gy = np.meshgrid(
                np.linspace(f.x_min_in, f.x_max_in, side + 2)[1:-1],
                np.linspace(f.y_min_in, f.y_max_in, side + 2)[1:-1],
            )
            return np.stack([gx.ravel(), gy.ravel()], axis=1)
        v = zone.polygon.vertices
        lo, hi = v.min(axis=0), v.max(axis=0)
        gx, gy = np.meshgrid(
            np.linspace(lo[0], hi[0], side + 2)[1:-1], np.linspace(lo[1], hi[1], side + 2)[1:-1]
        )
        pts = np.stack([gx.ravel(), gy.ravel()], axis=1)
        inside = pts[zone.polygon.contains(pts)]
        return np.vstack([inside, zone.polygon.centroid_in[None, :]])

    def _full_guess(self, prob: dict, centres: np.ndarray) -> np.ndarray:
        """Decision vectors (N, nz) for centres (N, 2): q = c pulled into the zone, n = the unit vector from
        each goal base's nearest point (the best separating direction when c is outside it)."""
        parts = [centres]
        if prob["has_q"]:
            poly = prob["zone"].polygon
            cen = poly.centroid_in
            a_mat, b_vec = poly.halfplanes
            step = (centres - cen) @ a_mat.T
            with np.errstate(divide="ignore", invalid="ignore"):
                s = np.where(step > 0.0, (b_vec - cen @ a_mat.T) / step, np.inf)
            s = np.clip(np.min(s, axis=1), 0.0, 1.0)
            parts.append(cen + s[:, None] * (centres - cen))
        for poly in self._polygons:
            away = centres - poly.closest_boundary_point_in(centres)
            parts.append(away / np.maximum(np.linalg.norm(away, axis=1, keepdims=True), 1e-9))
        return np.hstack(parts)

    def _params(
        self,
        start_xy: np.ndarray,
        current_ticks: float,
        weights: ShotWeights,
        margin_ft: float,
        circles: tuple[KeepOut, ...],
    ) -> np.ndarray:
        if len(circles) > self.max_keep_out:
            raise ParameterError(
                f"keep_out has {len(circles)} circles, more than this planner's "
                f"max_keep_out={self.max_keep_out}; build a ShotPlanner with more"
            )
        far = np.array([10.0 * (self.field.x_max_in - self.field.x_min_in), 0.0, 0.0])
        slots = [np.array([k.x_in, k.y_in, k.radius_in]) for k in circles]
        slots += [far] * (self.max_keep_out - len(circles))
        return np.concatenate([start_xy, [current_ticks], weights.as_vector(), [margin_ft], *slots])

    def _violation(self, prob: dict, g: np.ndarray) -> np.ndarray:
        """Worst constraint violation per column of ``g``; NaN (never feasible) where g has NaN."""
        lbg, ubg = prob["lbg"][:, None], prob["ubg"][:, None]
        with np.errstate(invalid="ignore"):
            return np.max(np.maximum(lbg - g, 0.0) + np.maximum(g - ubg, 0.0), axis=0)

    def plan(
        self,
        start_pose_field: np.ndarray,
        *,
        current_ticks_per_s: float = 0.0,
        weights: ShotWeights | None = None,
        keep_out: Iterable[KeepOut | tuple[float, float, float]] = (),
        margin_ft: float = DEFAULT_MARGIN_FT,
        warm_start: ShotPlan | None = None,
    ) -> ShotPlan:
        """Solve for the best shot pose from ``start_pose_field`` (3,); the arguments are those of
        :func:`plan_shot` (``current_ticks_per_s``: the flywheel's speed now; ``keep_out``: circles
        ``(x_in, y_in, radius_in)`` or :class:`KeepOut`, at most ``max_keep_out``)."""
        start = pose_vector(start_pose_field, "start_pose_field")
        max_ticks = MAX_TICKS_FACTOR * self.robot.shooter.max_flywheel_ticks_per_s
        current = nonnegative_scalar(current_ticks_per_s, "current_ticks_per_s", max_abs=max_ticks)
        weights = params_or_default(weights, ShotWeights, "weights")
        margin = nonnegative_scalar(margin_ft, "margin_ft", max_abs=MAX_LENGTH_FT)
        warm_start = optional_instance(
            warm_start, ShotPlan, "warm_start", "pass a plan this planner returned"
        )
        if warm_start is not None:
            pose_vector(warm_start.pose_field, "warm_start.pose_field")
        circles = keep_outs(keep_out)
        params = self._params(start[:2], current, weights, margin, circles)
        interval = feasible_distance_interval(self.height_ft, shooter=self.robot.shooter, margin_ft=margin)
        attempts: list[ZoneAttempt] = []
        best: tuple[float, dict, np.ndarray] | None = None
        failed_status, last = "", None
        for prob in self._problems:
            name = "anywhere" if prob["zone"] is None else prob["zone"].name
            if not self._zone_in_reach(prob["zone"], interval):
                attempts.append(ZoneAttempt(name, "out_of_range", math.nan, 0))
                continue
            x0, seed_ok = self._initial_guess(prob, params, start[:2], warm_start)
            for solver in prob["solvers"]:
                sol, stats = self._solve(solver, prob, x0, params, name)
                z = np.asarray(sol["x"]).ravel()
                viol = float(self._violation(prob, np.asarray(sol["g"]))[0])
                solved = bool(stats["success"]) and viol <= _FEAS_TOL
                if solved:
                    break
            status, obj = stats["return_status"], float(sol["f"])
            attempts.append(
                ZoneAttempt(name, status, obj if solved else math.nan, int(stats.get("iter_count", 0)))
            )
            if solved:
                if best is None or obj < best[0]:
                    best = (obj, prob, z)
            elif seed_ok and status not in _INFEASIBLE_STATUSES:
                # A feasible start was known, so this is the solver failing, not an empty zone.
                failed_status, last = failed_status or status, z
        if failed_status:
            raise SolverError(f"shot planner failed in a zone piece ({attempts})", failed_status, last)
        if best is None:
            raise self._infeasible(attempts, interval)
        return self._result(best, params, start, current, attempts, circles, margin)

    def _solve(self, solver: ca.Function, prob: dict, x0: np.ndarray, params: np.ndarray, name: str):
        """One casadi solve, its exceptions (a RuntimeError from a failing plugin) as a SolverError."""
        try:
            sol = solver(x0=x0, p=params, lbg=prob["lbg"], ubg=prob["ubg"])
        except (RuntimeError, ArithmeticError) as exc:
            raise SolverError(
                f"the shot NLP for zone piece {name!r} raised {type(exc).__name__}: {exc}; solver "
                f"parameters (start, current_ticks_per_s, weights, margin_ft, keep-outs) {params.tolist()}",
                "exception",
                x0,
            ) from exc
        return sol, solver.stats()

    def _zone_in_reach(self, zone: LaunchZone | None, interval: DistanceInterval) -> bool:
        """Whether some point of the piece is at a feasible distance from the aim point (a necessary test)."""
        if zone is None:
            return True
        near_in = max(float(zone.polygon.signed_distance_in(self.goal.aim)), 0.0)
        far_in = float(np.max(np.linalg.norm(zone.polygon.vertices - self.goal.aim, axis=1)))
        return near_in <= interval.d_hi_ft * IN_PER_FT and far_in >= interval.d_lo_ft * IN_PER_FT

    def _initial_guess(
        self, prob: dict, params: np.ndarray, start_xy: np.ndarray, warm_start: ShotPlan | None
    ) -> tuple[np.ndarray, bool]:
        """The best seed (decision vector) and whether it is feasible."""
        centres = prob["seeds"].copy()
        centres[-1] = start_xy if warm_start is None else warm_start.pose_field[:2]
        guesses = self._full_guess(prob, centres)
        f, g = prob["batch"](guesses.T, params)[:2]
        f, viol = np.asarray(f).ravel(), self._violation(prob, np.asarray(g))
        ok = viol <= _FEAS_TOL
        pick = int(np.argmin(np.where(ok, f, np.inf))) if np.any(ok) else int(np.argmin(viol))
        return guesses[pick], bool(np.any(ok))

    def _infeasible(self, attempts: list[ZoneAttempt], interval: DistanceInterval) -> InfeasibleShotError:
        if all(a.status == "out_of_range" for a in attempts):
            reason = "flywheel_above_max" if interval.lo_limit == "flywheel_max" else "not_below_launch_line"
            return InfeasibleShotError(
                reason,
                f"no launch zone has a point at a feasible distance [{interval.d_lo_ft:.3f}, "
                f"{interval.d_hi_ft:.3f}] ft from the {self.goal.alliance} aim point",
            )
        return InfeasibleShotError(
            "outside_launch_zone",
            "no pose in any launch zone satisfies the walls, keep-outs, margin and "
            f"flywheel range: {[(a.zone, a.status) for a in attempts]}",
        )

    def _result(
        self,
        best: tuple[float, dict, np.ndarray],
        params: np.ndarray,
        start: np.ndarray,
        current: float,
        attempts: list[ZoneAttempt],
        circles: tuple[KeepOut, ...],
        margin_ft: float,
    ) -> ShotPlan:
        obj, prob, z = best
        out = prob["terms"](z, params)
        f, travel, miss, spin, ticks, m = (float(out[i]) for i in (0, 2, 3, 4, 5, 6))
        c = z[:2]
        off = self.goal.aim - c
        pose = np.array([c[0], c[1], math.atan2(off[1], off[0])])
        name = "anywhere" if prob["zone"] is None else prob["zone"].name
        att = next(a for a in attempts if a.zone == name)
        check = shot_feasibility(
            pose,
            goal=self.goal,
            field=self.field,
            robot=self.robot,
            zone_rule=self.zone_rule,
            zones=self.zones,
            keep_out=circles,
            heading_tolerance_rad=0.0,
            margin_ft=margin_ft - _FEAS_TOL,
            height_ft=self.height_ft,
        )
        if not check.feasible:
            raise SolverError(
                f"the solver's shot pose {pose.tolist()} fails the feasibility check: "
                f"{[f.message for f in check.failures]}",
                "verification_failed",
                z,
            )
        return ShotPlan(
            pose,
            float(np.hypot(*off)) / IN_PER_FT,
            ticks,
            m,
            self.robot.shooter.usable_max_flywheel_ticks_per_s - ticks,
            f,
            travel,
            miss,
            flywheel_spinup(current, ticks, shooter=self.robot.shooter).duration_s,
            name,
            att.status,
            att.iterations,
            tuple(attempts),
            start.copy(),
            current,
            turn(start, float(pose[2]), robot=self.robot).duration,
        )


def plan_shot(
    start_pose_field: np.ndarray,
    *,
    goal: Goal | None = None,
    field: Field | None = None,
    robot: RobotParams | None = None,
    current_ticks_per_s: float = 0.0,
    weights: ShotWeights | None = None,
    keep_out: Iterable[KeepOut | tuple[float, float, float]] = (),
    zone_rule: str | None = None,
    zones: Iterable[LaunchZone] | None = None,
    margin_ft: float = DEFAULT_MARGIN_FT,
    planner: ShotPlanner | None = None,
    warm_start: ShotPlan | None = None,
) -> ShotPlan:
    """The best shot pose from ``start_pose_field`` (docs/design.md §5; the NLP of :class:`ShotPlanner`).

    Building the casadi problems costs far more than a solve: pass ``planner=`` (built once with
    ``ShotPlanner(field, robot, goal, zone_rule=..., zones=...)``) to reuse them; then ``goal``,
    ``field``, ``robot``, ``zone_rule`` and ``zones`` are the planner's and must not be given.

    Args:
        start_pose_field: (3,) where the robot is now, ``[x_in, y_in, heading_rad]``; positions within
            +-1e6 in, heading within +-1e3 rad.
        goal: the goal aimed at, a :class:`Goal` such as ``field.goal("blue")`` (the field's red goal by
            default).
        field: the default DECODE field if None; its launch zones are the pieces.
        robot: the tuned BaseBot if None.
        current_ticks_per_s: the flywheel's speed now (ticks/s), in [0, MAX_TICKS_FACTOR * maximum].
        weights: the objective's weights (:class:`ShotWeights` defaults).
        keep_out: circles (other robots), any iterable of ``KeepOut`` or ``(x_in, y_in, radius_in)``.
        zone_rule: ``"center"``, ``"footprint"`` or ``None``: the field file's (see :class:`ShotPlanner`).
        zones: zone pieces instead of the field's, any iterable of :class:`LaunchZone`; ``()`` =
            anywhere on the field.
        margin_ft: validity margin (ft), in [0, 1e6].
        planner: a built :class:`ShotPlanner` to reuse.
        warm_start: a previous :class:`ShotPlan` whose pose joins the seed points.

    Returns:
        The :class:`ShotPlan`; it passes :func:`shot_feasibility` with the same settings.

    Raises:
        ParameterError: a bad argument (named).
        InfeasibleShotError: no zone piece has a feasible pose (the reason says why).
        SolverError: IPOPT failed for another reason (its ``return_status`` and last iterate).
    """
    planner = optional_instance(
        planner, ShotPlanner, "planner", "build one with ShotPlanner(field, robot, goal)"
    )
    keep_out = keep_outs(keep_out)
    defaults = all(v is None for v in (goal, field, robot, zones, zone_rule))
    if planner is None and defaults and len(keep_out) <= _DEFAULT_MAX_KEEP_OUT:
        planner = _default_planner()
    elif planner is None:
        planner = ShotPlanner(
            field, robot, goal, zone_rule=zone_rule, zones=zones, max_keep_out=max(4, len(keep_out))
        )
    elif any(v is not None for v in (goal, field, robot, zones, zone_rule)):
        raise ParameterError(
            "with planner= given, goal, field, robot, zone_rule and zones come from the "
            "planner; do not pass them"
        )
    return planner.plan(
        start_pose_field,
        current_ticks_per_s=current_ticks_per_s,
        weights=weights,
        keep_out=keep_out,
        margin_ft=margin_ft,
        warm_start=warm_start,
    )


_DEFAULT_MAX_KEEP_OUT = 4


@functools.cache
def _default_planner() -> ShotPlanner:
    """The planner for the default field, robot and red goal, built once: ``plan_shot(pose)`` with
    default arguments reuses it (a build costs 20-80 ms, a solve about 2 ms)."""
    return ShotPlanner(max_keep_out=_DEFAULT_MAX_KEEP_OUT)


@dataclass(frozen=True)
class ShotSequence:
    """Shot poses of several cycles.

    Attributes:
        plans: one :class:`ShotPlan` per cycle, in order.
        total_objective: the sum of their objectives.
    """

    plans: tuple[ShotPlan, ...] = field(default_factory=tuple)
    total_objective: float = 0.0


def plan_shot_sequence(
    start_pose_field: np.ndarray,
    cycles: int | Iterable[np.ndarray],
    *,
    planner: ShotPlanner | None = None,
    current_ticks_per_s: float = 0.0,
    weights: ShotWeights | None = None,
    keep_out: Iterable[KeepOut | tuple[float, float, float]] = (),
    margin_ft: float = DEFAULT_MARGIN_FT,
) -> ShotSequence:
    """Shot poses for several cycles, each starting where the last action ends.

    With a list of intake poses: the first shot starts at ``start_pose_field``; after shot i the robot
    drives to intake pose i and the next shot starts there (``1 + len(cycles)`` shots). With an integer
    n: n shots, each starting at the previous shot pose. The flywheel's speed carries over from shot to
    shot (it keeps spinning). Greedy: each cycle's pose is optimal given where that cycle starts.

    Args:
        start_pose_field: (3,) the robot's pose now.
        cycles: an integer n in [1, MAX_CYCLES], or intake poses: any iterable of (3,) poses (read once).
        planner: a built :class:`ShotPlanner` (the default field, robot and red goal if None).
        current_ticks_per_s, weights, keep_out, margin_ft: as :func:`plan_shot`.
    """
    planner = optional_instance(
        planner, ShotPlanner, "planner", "build one with ShotPlanner(field, robot, goal)"
    )
    keep_out = keep_outs(keep_out)
    if isinstance(cycles, (int, np.integer)) and not isinstance(cycles, (bool, np.bool_)):
        intakes: list[np.ndarray | None] = [None] * (integer_in(cycles, "cycles", 1, MAX_CYCLES) - 1)
    else:
        poses = items(
            cycles, "cycles", f"intake poses (x_in, y_in, heading_rad), or an integer in [1, {MAX_CYCLES}]"
        )
        intakes = [pose_vector(p, f"cycles[{i}]") for i, p in enumerate(poses)]
    pose = pose_vector(start_pose_field, "start_pose_field")
    planner = planner or ShotPlanner(max_keep_out=max(4, len(keep_out)))
    ticks = current_ticks_per_s
    plans: list[ShotPlan] = []
    for intake in [None, *intakes]:
        if intake is not None:
            pose = intake
        plan = planner.plan(
            pose,
            current_ticks_per_s=ticks,
            weights=weights,
            keep_out=keep_out,
            margin_ft=margin_ft,
            warm_start=plans[-1] if plans else None,
        )
        plans.append(plan)
        pose, ticks = plan.pose_field, plan.ticks_per_s
    return ShotSequence(tuple(plans), float(sum(p.objective for p in plans)))
