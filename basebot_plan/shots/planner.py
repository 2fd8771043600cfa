"""Shot pose optimisation: docs/design.md §5's NLP in casadi.

Decision: the shot position (the heading faces the aim point). Objective: weighted travel time from the
current pose, the shot's sensitivity to range and flywheel-speed error, and the flywheel speed change.
Constraints: a launch zone (convex pieces, each solved, the best kept), the field less the robot's
half-size, keep-out circles, the validity margin (eq. 10) and the flywheel range. The problem is built
once per zone (:class:`ShotPlanner`; its rows, seeds and casadi functions are
:mod:`basebot_plan.shots.shot_nlp`'s) and re-solved with parameters; launch feasibility itself lives in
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
from ..footprint import KeepOutCircle, keep_outs
from ..motion.moves import check_on_field, turn
from ..motion.solver_stats import solver_stats
from ..motion.spinup import flywheel_spinup
from ..params import IN_PER_FT, RobotParams
from ..robot.ballistics import MAX_LENGTH_FT
from .arguments import field_or_default, goal_or_default, zone_rule_or_default, zones_or_default
from .feasibility import DEFAULT_MARGIN_FT, DistanceInterval, feasible_distance_interval, shot_feasibility
from .shot_nlp import (
    FEAS_TOL,
    SOLVER_OPTIONS,
    ShotWeights,
    build_zone_problem,
    planner_robot,
)

MAX_SEEDS_PER_ZONE = 4096
"""Largest ``seeds_per_zone`` of :class:`ShotPlanner` (each seed is one column of a mapped evaluation)."""
MAX_KEEP_OUT = 64
"""Largest ``max_keep_out`` of :class:`ShotPlanner` (each circle adds a constraint and 3 parameters)."""
MAX_CYCLES = 1000
"""Largest integer ``cycles`` of :func:`plan_shot_sequence`."""
MAX_TICKS_FACTOR = 10.0
"""``current_ticks_per_s`` may be at most this times ``max_flywheel_ticks_per_s`` (a measured speed)."""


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
            is the drive alone (:func:`~basebot_plan.shots.shot_nlp.travel_time_s`); see ``turn_time_s``
            and :attr:`time_away_s`.
        spin_up_s: the flywheel's jerk-limited spin-up from the current speed to ``ticks_per_s``,
            exactly :func:`~basebot_plan.motion.spinup.flywheel_spinup`'s duration (the objective uses a
            smooth speed-change / acceleration estimate of it, which the solver can differentiate).
        zone: the launch zone piece it lies in (``"anywhere"`` when planned without zones).
        status: the solver's return status for that zone; iterations: its iteration count.
        attempts: every zone piece tried.
        start_pose_field: (3,) where the robot came from; current_ticks_per_s: the flywheel speed then.
        robot: the robot it was planned for.
        turn_time_s: the jerk-limited turn in place from the start heading to the shot's, the shortest
            way round, within the angular limits (:func:`~basebot_plan.motion.moves.turn`'s duration;
            worked out when first asked for: the routine planner times its own turns).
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
    robot: RobotParams = field(repr=False)

    @functools.cached_property
    def turn_time_s(self) -> float:
        return turn(self.start_pose_field, float(self.pose_field[2]), robot=self.robot).duration

    @property
    def time_away_s(self) -> float:
        """How long until the robot is at the shot pose (s): the longer of the drive and the turn, which
        overlap (the routine planner turns on the way); a pose already reached still needs its turn."""
        return max(self.travel_time_s, self.turn_time_s)


class ShotPlanner:
    """The shot-pose NLP (docs/design.md §5), built once per field, robot, goal and zone rule.

    Decision: the robot centre c = (x, y) in inches; the heading faces the aim point g. With
    D = |c - start|, d = |g - c| / 12 and the terms of :func:`~basebot_plan.shots.shot_nlp.travel_time_s`
    and :func:`~basebot_plan.shots.shot_nlp.miss_in`::

        min   w_t T_travel(D) + w_m miss(d)^2 + w_s |ticks(d) - current| / flywheel_max_accel
        s.t.  d tan(theta) - y >= margin_ft                           (eq. 10)
              min_ticks^2 m <= K^2 g d^2 / (2 c^2) <= usable_max^2 m  (flywheel range, eq. 8 times m)
              c in the zone piece (center rule: A c <= b; footprint rule: a point q of the piece within
              the footprint's inscribed radius of c, a sufficient condition for overlap)
              walls: c -+ rotated half extent inside the walls (smooth |.| from above)
              keep-out circles: |c - o|^2 >= (r + R)^2, R = the footprint's half diagonal
              goal bases: a separating direction n, |n| <= 1, with n.(c - v_k) >= R for every vertex

    One casadi ``nlpsol`` per zone piece, with the start, flywheel speed, weights, margin and up to
    ``max_keep_out`` circles as parameters. ``solver="sqpmethod"`` (the default: SQP with the DAQP
    QP solver and a BFGS Hessian, about 7x faster than IPOPT on these tiny problems) falls back to IPOPT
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
        self.field = field_or_default(field)
        self.robot = planner_robot(robot)
        self.goal = goal_or_default(goal, self.field)
        self.zone_rule = zone_rule_or_default(zone_rule, self.field)
        self.zones = zones_or_default(self.field, zones)
        if not isinstance(solver, str) or solver not in SOLVER_OPTIONS:
            raise ParameterError(f"solver must be one of {sorted(SOLVER_OPTIONS)}, got {solver!r}")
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
        self._intervals: dict[float, DistanceInterval] = {0.0: self._interval0}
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
            self._problems = tuple(
                build_zone_problem(
                    piece,
                    robot=self.robot,
                    field=self.field,
                    aim=self.goal.aim,
                    height_ft=self.height_ft,
                    zone_rule=self.zone_rule,
                    polygons=self._polygons,
                    max_keep_out=self.max_keep_out,
                    solver=self.solver,
                    n_seeds=seeds_per_zone,
                )
                for piece in pieces
            )
        except (RuntimeError, ArithmeticError) as exc:
            raise ParameterError(
                f"the shot NLP cannot be built for field {self.field.name!r}, the {self.goal.alliance} "
                f"goal and this robot ({type(exc).__name__}: {exc}); check the robot's footprint, "
                f"limits and shooter values"
            ) from exc
        self._aim_distances = tuple(self._aim_distances_in(p["zone"]) for p in self._problems)

    def _params(
        self,
        start_xy: np.ndarray,
        current_ticks: float,
        weights: ShotWeights,
        margin_ft: float,
        circles: tuple[KeepOutCircle, ...],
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

    def plan(
        self,
        start_pose_field: np.ndarray,
        *,
        current_ticks_per_s: float = 0.0,
        weights: ShotWeights | None = None,
        keep_out: Iterable[KeepOutCircle | tuple[float, float, float]] = (),
        margin_ft: float = DEFAULT_MARGIN_FT,
        warm_start: ShotPlan | None = None,
    ) -> ShotPlan:
        """Solve for the best shot pose from ``start_pose_field`` (3,); the arguments are those of
        :func:`plan_shot` (``current_ticks_per_s``: the flywheel's speed now; ``keep_out``: circles
        ``(x_in, y_in, radius_in)`` or :class:`KeepOutCircle`, at most ``max_keep_out``)."""
        start = pose_vector(start_pose_field, "start_pose_field")
        check_on_field(start, "start_pose_field")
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
        p_dm = ca.DM(params)  # converted once for every casadi call of this solve
        if margin not in self._intervals:  # a pure function of the shooter and the margin: once per margin
            self._intervals[margin] = feasible_distance_interval(
                self.height_ft, shooter=self.robot.shooter, margin_ft=margin
            )
        interval = self._intervals[margin]
        attempts: list[ZoneAttempt] = []
        best: tuple[float, dict, np.ndarray] | None = None
        failed_status, last = "", None
        for prob, aim_distances_in in zip(self._problems, self._aim_distances, strict=True):
            name = "anywhere" if prob["zone"] is None else prob["zone"].name
            if not self._in_reach(aim_distances_in, interval):
                attempts.append(ZoneAttempt(name, "out_of_range", math.nan, 0))
                continue
            x0, seed_ok = self._initial_guess(prob, p_dm, start[:2], warm_start)
            for solver in prob["solvers"]:
                sol, stats = self._solve(solver, prob, x0, params, p_dm, name)
                z = sol["x"].full().ravel()
                viol = float(prob["violation"](sol["g"]))
                solved = stats.success and viol <= FEAS_TOL and math.isfinite(float(sol["f"]))
                if solved:
                    break
            status, obj = stats.status, float(sol["f"])
            attempts.append(ZoneAttempt(name, status, obj if solved else math.nan, stats.iterations))
            if solved:
                if best is None or obj < best[0]:
                    best = (obj, prob, z)
            elif seed_ok and not stats.infeasible:
                # A feasible start was known, so this is the solver failing, not an empty zone.
                failed_status, last = failed_status or status, z
        if failed_status:
            raise SolverError(f"shot planner failed in a zone piece ({attempts})", failed_status, last)
        if best is None:
            raise self._infeasible(attempts, interval)
        return self._result(best, p_dm, start, current, attempts, circles, margin)

    def _solve(
        self, solver: ca.Function, prob: dict, x0: np.ndarray, params: np.ndarray, p_dm: ca.DM, name: str
    ):
        """One casadi solve and its :class:`~basebot_plan.motion.solver_stats.SolverStats`, its exceptions (a
        RuntimeError from a failing plugin) as a SolverError; ``p_dm`` is ``params`` as a casadi DM."""
        try:
            sol = solver(x0=x0, p=p_dm, lbg=prob["lbg"], ubg=prob["ubg"])
        except (RuntimeError, ArithmeticError) as exc:
            raise SolverError(
                f"the shot NLP for zone piece {name!r} raised {type(exc).__name__}: {exc}; solver "
                f"parameters (start, current_ticks_per_s, weights, margin_ft, keep-outs) {params.tolist()}",
                "exception",
                x0,
            ) from exc
        return sol, solver_stats(solver)

    def _aim_distances_in(self, zone: LaunchZone | None) -> tuple[float, float]:
        """The nearest and farthest points of the piece from the aim point (in); (0, inf) for no zone."""
        if zone is None:
            return 0.0, math.inf
        near_in = max(float(zone.polygon.signed_distance_in(self.goal.aim)), 0.0)
        return near_in, float(np.max(np.linalg.norm(zone.polygon.vertices - self.goal.aim, axis=1)))

    @staticmethod
    def _in_reach(aim_distances_in: tuple[float, float], interval: DistanceInterval) -> bool:
        """Whether some point of a piece whose nearest and farthest points are ``aim_distances_in`` from
        the aim point is at a feasible distance (a necessary test)."""
        near_in, far_in = aim_distances_in
        return near_in <= interval.d_hi_ft * IN_PER_FT and far_in >= interval.d_lo_ft * IN_PER_FT

    def _initial_guess(
        self, prob: dict, params: ca.DM, start_xy: np.ndarray, warm_start: ShotPlan | None
    ) -> tuple[np.ndarray, bool]:
        """The best seed (decision vector) and whether it is feasible: the problem's fixed seeds (their
        decision vectors built with it) and the start or the warm start in the last one's place."""
        centre = start_xy if warm_start is None else warm_start.pose_field[:2]
        f, viol, last = (v.full().ravel() for v in prob["seed_values"](centre, params))
        viol[~np.isfinite(f)] = np.inf  # NaN rows (the centre on the aim point): never feasible
        ok = viol <= FEAS_TOL
        pick = int(np.argmin(np.where(ok, f, np.inf))) if np.any(ok) else int(np.argmin(viol))
        guess = last if pick == len(prob["seed_guesses"]) else prob["seed_guesses"][pick].copy()
        return guess, bool(np.any(ok))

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
        params: ca.DM,
        start: np.ndarray,
        current: float,
        attempts: list[ZoneAttempt],
        circles: tuple[KeepOutCircle, ...],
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
            margin_ft=margin_ft - FEAS_TOL,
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
            self.robot,
        )


def plan_shot(
    start_pose_field: np.ndarray,
    *,
    goal: Goal | None = None,
    field: Field | None = None,
    robot: RobotParams | None = None,
    current_ticks_per_s: float = 0.0,
    weights: ShotWeights | None = None,
    keep_out: Iterable[KeepOutCircle | tuple[float, float, float]] = (),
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
        keep_out: circles (other robots), any iterable of ``KeepOutCircle`` or ``(x_in, y_in, radius_in)``.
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
    if planner is None and defaults and len(keep_out) <= _default_planner().max_keep_out:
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


SHOT_PLANNERS_KEPT = 8
"""How many built shot planners :func:`shot_planner_for` keeps (one per field, robot, goal and zone rule),
the least recently used dropped first."""
_PLANNERS: list[tuple[tuple, ShotPlanner]] = []


def shot_planner_for(field: Field, robot: RobotParams, goal: Goal, zone_rule: str) -> ShotPlanner:
    """A :class:`ShotPlanner` for ``field``, ``robot``, ``goal`` and ``zone_rule``, built once: equal
    arguments (a routine planned again, a field file read again) share it, since a build costs 20-40 ms
    and a solve about 2 ms. Its other arguments are the defaults."""
    key = (field, robot, goal, zone_rule)
    for i, (kept, planner) in enumerate(_PLANNERS):
        if kept == key:
            _PLANNERS.append(_PLANNERS.pop(i))
            return planner
    planner = ShotPlanner(field, robot, goal, zone_rule=zone_rule)
    _PLANNERS.append((key, planner))
    del _PLANNERS[:-SHOT_PLANNERS_KEPT]
    return planner


@functools.cache
def _default_planner() -> ShotPlanner:
    """The planner for the default field, robot and red goal: :func:`shot_planner_for`'s, so a routine
    on the default field shares its build, and held here so that ``plan_shot(pose)`` with default
    arguments reaches it without comparing any (a build costs 20-80 ms, a solve about 2 ms)."""
    field = field_or_default(None)
    return shot_planner_for(
        field, RobotParams(), goal_or_default(None, field), zone_rule_or_default(None, field)
    )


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
    keep_out: Iterable[KeepOutCircle | tuple[float, float, float]] = (),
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
