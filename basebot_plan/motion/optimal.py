"""Minimum-time free paths: one casadi NLP chooses the path, the heading and the timing (docs/design.md §12).

toppra (docs/design.md §4) is time-optimal on a path whose shape and heading are fixed. Here the shape
and the heading profile are decision variables too. This module is the entry point, :func:`optimize_path`,
and its solve loop; the pieces are the pass-through conditions (:mod:`~basebot_plan.motion.passes`), the
constant-acceleration segment the answer is (:mod:`~basebot_plan.motion.optimal_segment`), the NLP
(:mod:`~basebot_plan.motion.optimal_nlp`: its transcription and limits) and plan_path's initial guess
(:mod:`~basebot_plan.motion.optimal_guess`).

**The seed, and never worse than it.** The solve starts from a timed fixed path through the same
waypoints, the seed: ``plan_path``'s by default, or the ``seed`` trajectory given (a routine's toppra
leg); its poses (headings included), velocities and time per leg at the knots are the initial guess.
Where the seed meets every condition (it starts and ends in the boundary states, meets the
pass-throughs, passes ``validate`` with the field and clears the circle obstacles), it bounds the
answer: an answer is accepted only if it passes the checks below and is no slower than the seed. An
optimum slower than the seed by more than :data:`TIE_TOL` is another local optimum: the problem is
solved again from the seed with its total time at most the seed's (a row of the problem), so that
IPOPT keeps improving on the seed instead. Where no answer is quicker (a tie: the knots' own loss
against the seed's exact switching, or IPOPT finds nothing as quick on these knots, or fails, or no
answer passes the checks) the seed itself is returned, and the result says so
(``OptimalResult.optimized`` False, ``reason`` why). Where the seed does not meet every condition (it
clips a goal base; plan_path cannot plan the waypoints and straight legs stand in; a boundary velocity
plan_path's spline does not end in) there is no bound and no fallback: a valid answer is accepted
whatever its time, and a failure raises.

**Checks and refinement.** Between knots, wheel speeds, voltages and the footprint can still slip a
little: the answer is sampled by the independent :func:`~basebot_plan.motion.validation.validate` (1 ms,
with the field) and by a circle-clearance check, and each limit that slipped has its bound tightened by
the violation ratio (each collision: its margin grown by the depth) and the problem solved again from
the last answer, at most ``MAX_REFINEMENTS`` times. If that does not make it hold (or a margin would pass
``MAX_MARGIN_IN``), the problem is rebuilt with twice as many knots and the same is tried once more,
then the seed is returned (``refinements`` says what slipped where).

**Boundary velocities.** ``start_vel`` and ``end_vel`` are field velocities the leg starts and ends with
(rest by default), so a leg can join the trajectories around it at speed; ``end_vel=FREE_END`` leaves
the end velocity to the optimiser, within the limits (for a leg the next one takes over from at its
end velocity). A given boundary velocity that breaks a limit by itself is a ParameterError.

**Warm starts** (``warm_start=``, a previous :class:`OptimalResult`): when the structure is the same
(robot, knots per leg, pass-through kinds, obstacles, walls), its built problem is reused; when every
boundary state has moved less than :data:`~basebot_plan.motion.optimal_nlp.WARM_START_RANGE` (a
re-plan), the previous answer, shifted onto the new ends, and its multipliers start IPOPT (warm-start
options, barrier parameter 1e-6); otherwise the seed does. A warm solve that fails is solved again
from the seed.

**Failures** (without a bounding seed). IPOPT's infeasibility statuses become
:class:`~basebot_plan.errors.InfeasiblePathError` naming the row that is violated most at the last
iterate; other failures :class:`~basebot_plan.errors.SolverError` with IPOPT's status.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace
from dataclasses import field as dataclass_field
from functools import cached_property

import numpy as np

from .._checks import (
    MAX_POSITION_IN,
    finite_array,
    finite_scalar,
    integer_in,
    optional_instance,
    params_or_default,
    single_vector,
)
from ..errors import InfeasiblePathError, ParameterError, SolverError
from ..field import Field
from ..footprint import (
    CONTACT_TOL_IN,
    KeepOutCircle,
    circle_depths_in,
    field_walls_in,
    keep_outs,
    polygon_depths_in,
    wall_depths_in,
)
from ..params import RobotParams
from .field_check import FieldCollision
from .optimal_guess import KNOTS_RANGE, Guess, seed_trajectory
from .optimal_nlp import OBSTACLE_MARGIN_IN, WALL_MARGIN_IN, OptimalPlanner
from .optimal_segment import OptimalSegment
from .passes import PassPose, PassThrough, checked_passes
from .paths import FIELD_HALF_SIZE_IN, Spline
from .trajectory import JOIN_TOL, Trajectory, join_gaps, joins_continuous
from .validation import LimitCheck, ValidationReport, validate

MAX_REFINEMENTS = 4
"""Most re-solves with tightened bounds after a failed validation."""
MAX_MARGIN_IN = 3.0
"""Largest obstacle or wall margin (in) refinement may grow to before it gives up."""
OBSTACLE_RANGE_IN = 36.0
"""An obstacle the guess's footprint never comes within this distance (in) of is left out."""
TIE_TOL = 0.01
"""ASSUMPTION: an optimum slower than the seed by less than this fraction is taken for the knots' own loss
against the seed's exact switching times (0.1 % on a straight line at 30 intervals, 0.9 % at 5), and the
seed is returned as it is; a larger gap for another local optimum, and the problem is solved again from
the seed with its total time at most the seed's."""
FREE_END = "free"
"""``end_vel=FREE_END``: the end velocity is the optimiser's choice, within the limits."""


# --- the result ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class OptimalResult:
    """What :func:`optimize_path` found.

    Attributes:
        trajectory: the answer (one :class:`~basebot_plan.motion.optimal_segment.OptimalSegment`), or
            the seed where the seed won.
        optimized: True when the optimiser's answer was accepted; False when the seed was returned.
        status: ``"optimal"`` (the optimiser's answer) or ``"fallback"`` (the seed).
        reason: why the seed was returned (``""`` when the optimiser's answer was): the optimum was not
            quicker, IPOPT found nothing as quick on these knots or failed, or no answer passed the checks.
        solver_status: IPOPT's return status of the last solve.
        iterations: IPOPT iterations over every solve (refinements included).
        solve_time_s: wall time in IPOPT over every solve (s), the build excluded.
        duration_s: the trajectory's duration (s).
        guess_duration_s: the seed's duration (s): plan_path's on the same waypoints (stopped at every
            pass-through that asks for a stop) or the ``seed`` given; NaN where plan_path could not plan
            the waypoints.
        seed: the seed trajectory (where plan_path failed, the straight legs that stood in).
        leg_durations_s: (L,) each leg's time (s).
        waypoint_times_s: (N,) when each waypoint is passed (s): 0, the legs' ends, the duration.
        knots: intervals in all.
        report: ``validate`` of the trajectory (with the field when one was given).
        refinements: one line per failed validation or solve: what slipped where, what was done.
        planner: the built problem (reused by a warm start).
        solution: the decision vector, its bound and constraint multipliers (for a warm start).
        parameters: the problem's parameter vector (boundary states, pass-throughs, circles).
        seed_check: the seed's :class:`SeedCheck` (its report and whether it bounds the answer, worked
            out when first read: :attr:`seed_bounds`).
    """

    trajectory: Trajectory
    optimized: bool
    status: str
    reason: str
    solver_status: str
    iterations: int
    solve_time_s: float
    duration_s: float
    guess_duration_s: float
    seed: Trajectory
    leg_durations_s: tuple[float, ...]
    waypoint_times_s: tuple[float, ...]
    knots: int
    report: ValidationReport
    refinements: tuple[str, ...]
    planner: OptimalPlanner
    solution: tuple[np.ndarray, np.ndarray, np.ndarray]
    parameters: np.ndarray
    seed_check: SeedCheck = dataclass_field(repr=False, compare=False)

    @property
    def seed_bounds(self) -> bool:
        """Whether the seed met every condition and so bounded the answer (module docstring); its checks
        run when this is first read where the answer did not need them."""
        return self.seed_check.bounds

    @property
    def saved_s(self) -> float:
        """Time saved against the seed (s): >= 0 wherever the seed bounds the answer (0 where the seed
        won); NaN where plan_path had no answer."""
        return self.guess_duration_s - self.duration_s

    @property
    def ratio(self) -> float:
        """The answer's duration over the seed's: <= 1 wherever the seed bounds the answer."""
        return self.duration_s / self.guess_duration_s


@dataclass(frozen=True)
class SeedCheck:
    """The seed, its checks (:attr:`report`), and why it does not bound the answer (:attr:`unbounding`,
    ``""`` where it meets every condition and so bounds it). The checks run when first asked: an answer
    that passes its own and is no slower than the seed never needs them.

    Attributes:
        trajectory: the seed.
        failure: why plan_path failed (``""`` where it did not; straight legs then stood in).
        ends: how it misses the boundary states (``""`` where it meets them).
        meets_passes: whether it meets the pass-through conditions.
        field, walls, circles: what it is checked against (:func:`_checked`).
    """

    trajectory: Trajectory
    failure: str
    ends: str
    meets_passes: bool
    field: Field | None
    walls: tuple[float, float, float, float]
    circles: tuple[KeepOutCircle, ...]

    @cached_property
    def report(self) -> ValidationReport:
        """:func:`_checked` of the seed."""
        return _checked(self.trajectory, self.field, self.walls, self.circles)

    @cached_property
    def unbounding(self) -> str:
        """Why the seed does not bound the answer: plan_path failed, it misses the boundary states or a
        pass-through, or it fails a check; ``""`` where it bounds it."""
        if self.failure:
            return f"plan_path failed: {self.failure}"
        if self.ends:
            return f"it misses the boundary states: {self.ends}"
        if not self.meets_passes:
            return "it does not meet the pass-through conditions"
        if not self.report.ok():
            return "it fails validate: " + "; ".join(str(v) for v in self.report.violations)
        return ""

    @property
    def bounds(self) -> bool:
        """Whether the seed meets every condition, so that the answer may never be slower than it."""
        return not self.unbounding


# --- the entry point -------------------------------------------------------------------------------


def _velocity(value: object, name: str) -> np.ndarray:
    return np.zeros(3) if value is None else single_vector(value, name, 3, max_abs=1e4)


def _walls(field: Field | None, robot: RobotParams) -> tuple[float, float, float, float]:
    if field is None:
        h, clear = FIELD_HALF_SIZE_IN, robot.footprint.wall_clearance_in
        return (-h + clear, h - clear, -h + clear, h - clear)
    return field_walls_in(field, robot)


def _check_velocity(name: str, pose: np.ndarray, vel: np.ndarray, robot: RobotParams) -> None:
    """ParameterError naming the limit a boundary velocity breaks by itself: ``validate`` (its
    tolerance) of an instant at that velocity with no acceleration."""
    instant = OptimalSegment.integrate(pose, vel, np.array([1e-9]), np.zeros((1, 3)))
    report = validate(Trajectory([instant], robot))
    for check in report.checks:
        if check.worst_ratio > report.ratio_tol:
            raise ParameterError(
                f"{name} must be a velocity the drive can hold at {pose.tolist()}; {vel.tolist()} breaks "
                f"the {check.name} limit by itself ({check.worst_value:.4g} against {check.limit:g} "
                f"{check.unit}, ratio {check.worst_ratio:.3f})"
            )


def _check_pose(name: str, pose: np.ndarray, robot: RobotParams, walls, field, circles) -> None:
    """InfeasiblePathError naming the obstacle a boundary or pinned pose's footprint is on."""
    past = float(wall_depths_in(pose[None, :], walls, robot)[0])
    if past > CONTACT_TOL_IN:
        raise InfeasiblePathError(
            f"the {name} pose {pose.tolist()} puts the footprint {past:.2f} in past the walls",
            return_code="walls",
        )
    for obstacle, polygon in () if field is None else field.keep_outs:
        if polygon_depths_in(pose, polygon, robot)[0] > CONTACT_TOL_IN:
            raise InfeasiblePathError(
                f"the {name} pose {pose.tolist()} puts the footprint on {obstacle}", return_code="keep_out"
            )
    depth = circle_depths_in(pose[None, :], circles, robot)
    if depth.size and depth.max() > CONTACT_TOL_IN:
        j = int(np.argmax(depth[0]))
        raise InfeasiblePathError(
            f"the {name} pose {pose.tolist()} puts the footprint {depth[0, j]:.2f} in into obstacle circle "
            f"{j}",
            return_code="keep_out",
        )


def _end_gaps(seed: Trajectory, waypoints, start_vel, end_vel) -> str:
    """Where the seed does not start and end in the boundary states within ``JOIN_TOL`` (``end_vel``
    None: the end pose only): ``""`` where it does."""
    out = []
    ends = (("start", 0.0, waypoints[0], start_vel), ("end", seed.duration, waypoints[-1], end_vel))
    for side, t, pose, vel in ends:
        at = seed.sample(t)
        vel = at.vel_field if vel is None else vel
        gaps = join_gaps(pose, vel, at.pose_field, at.vel_field)
        if not joins_continuous(gaps, JOIN_TOL):
            out.append(
                f"it {side}s at ({at.pose_field.tolist()}, {at.vel_field.tolist()}), not at "
                f"({pose.tolist()}, {vel.tolist()}): gaps {', '.join(f'{g:.3g}' for g in gaps)} (in, rad, "
                f"in/s, rad/s) against JOIN_TOL = {JOIN_TOL:g}"
            )
    return "; ".join(out)


def _end_vel(value: object) -> np.ndarray | None:
    """``end_vel`` as a (3,) velocity, or None for :data:`FREE_END`."""
    if isinstance(value, str):
        if value != FREE_END:
            raise ParameterError(
                f"end_vel must be (3,) [vx_in_per_s, vy_in_per_s, omega_rad_per_s], None (rest) or "
                f"{FREE_END!r}, got {value!r}"
            )
        return None
    return _velocity(value, "end_vel")


def _checked(trajectory: Trajectory, field: Field | None, walls, circles) -> ValidationReport:
    """``validate(trajectory, field=field)`` with the circle obstacles (and, without a field, the
    nominal walls) added to its collisions, each at its deepest (1 ms samples)."""
    report = validate(trajectory, field=field)
    if not circles and field is not None:  # validate has checked the field's walls and keep-outs
        return report
    t = np.append(np.arange(0.0, trajectory.duration, 1e-3), trajectory.duration)
    pose = trajectory.sample(t).pose_field
    depths = circle_depths_in(pose, circles, trajectory.robot)
    if field is None:
        depths = np.column_stack([depths, wall_depths_in(pose, walls, trajectory.robot)])
    names = [f"obstacle circle {j}" for j in range(len(circles))] + ["walls"]
    extra = tuple(
        FieldCollision(names[j], float(t[k]), pose[k].copy(), float(depths[k, j]))
        for j, k in enumerate(np.argmax(depths, axis=0))
        if depths[k, j] > CONTACT_TOL_IN
    )
    return replace(report, collisions=report.collisions + extra) if extra else report


def _describe(report: ValidationReport) -> list[str]:
    """What slipped where: one line per violation of ``report``."""
    out = []
    for v in report.violations:
        if isinstance(v, LimitCheck):
            x, y, h = v.pose_field
            out.append(
                f"{v.name} ratio {v.worst_ratio:.4f} at t = {v.t_s:.3f} s ({x:.1f}, {y:.1f}, {h:.2f} rad)"
            )
        elif isinstance(v, FieldCollision):
            out.append(str(v))
        else:
            out.append(f"a discontinuous join at t = {v.t_s:.3f} s")
    return out


def optimize_path(
    waypoints: np.ndarray,
    *,
    heading: object = Spline(),
    robot: RobotParams | None = None,
    field: Field | None = None,
    obstacles: Iterable[KeepOutCircle | tuple[float, float, float]] = (),
    start_vel: np.ndarray | None = None,
    end_vel: np.ndarray | str | None = None,
    passes: Sequence[PassThrough | None] | None = None,
    knots: int | None = None,
    warm_start: OptimalResult | None = None,
    start_tangent_rad: float | None = None,
    end_tangent_rad: float | None = None,
    seed: Trajectory | None = None,
) -> OptimalResult:
    """The minimum-time trajectory through ``waypoints``, its shape, heading and timing all chosen.

    See the module docstring for the problem. The answer passes ``validate`` (with ``field``) and, where
    the seed meets every condition, is never slower than it (the seed is returned otherwise, and the
    result says so).

    Args:
        waypoints: (N, 3) ``[x_in, y_in, heading_rad]``, N >= 2: the first and last are the start and
            end poses; the interior rows seed the guess and, by default, are passed through (position
            exact, heading free).
        heading: plan_path's heading mode(s) for the default seed (a C2 spline by default).
        robot: the robot (the tuned BaseBot if None).
        field: walls and keep-outs for the footprint, and for ``validate`` (``None``: the nominal 144 in
            walls, checked here at 1 ms since ``validate`` then checks no field, and no keep-outs).
        obstacles: circles to stay out of (other robots): :class:`~basebot_plan.footprint.KeepOutCircle` or
            ``(x_in, y_in, radius_in)``.
        start_vel: (3,) field velocity ``[vx_in_per_s, vy_in_per_s, omega_rad_per_s]`` at the start
            (rest if None).
        end_vel: (3,) field velocity at the end (rest if None), or :data:`FREE_END` (``"free"``): the
            optimiser's choice within the limits (the default seed then ends at rest).
        passes: one entry per interior waypoint: :class:`PassPose`, :class:`PassPoint`,
            :class:`PassRegion` or None (the default pass-through of that waypoint).
        knots: total intervals, in ``KNOTS_RANGE`` (default: one per ``DEFAULT_KNOT_DT_S`` of the seed),
            shared among the legs by their seed times (at least ``MIN_KNOTS_PER_LEG`` each).
        warm_start: a previous result: its built problem is reused when the structure (knots per leg,
            pass-through kinds, obstacles, robot, walls, a free end) is the same, and its answer starts
            the solve when the ends have moved less than ``WARM_START_RANGE``; its knots per leg are
            kept unless ``knots`` is given.
        start_tangent_rad, end_tangent_rad: the default seed's direction of travel at the ends
            (plan_path's; the optimiser itself is bound only by ``start_vel`` and ``end_vel``).
        seed: the timed trajectory to start from and never be slower than, instead of plan_path's (then
            ``heading`` and the tangents are not used): planned for ``robot``, starting at
            ``waypoints[0]`` with ``start_vel`` and ending at ``waypoints[-1]`` with ``end_vel`` (any
            velocity with :data:`FREE_END`); each interior waypoint is where it comes nearest.

    Returns:
        An :class:`OptimalResult`.

    Raises:
        ParameterError: bad arguments; a boundary velocity that breaks a drive limit by itself (the
            message names the limit); a seed that does not start or end in the boundary states.
        InfeasiblePathError: a boundary or pinned pose puts the footprint on an obstacle
            (``return_code`` ``"walls"`` or ``"keep_out"``); without a seed that meets every condition,
            IPOPT finds the problem infeasible (``return_code`` is IPOPT's status and the message names
            the row violated most), or no valid answer was found (``"fallback_failed"``: the seed misses
            the boundary states or the pass-throughs, fails validate, or plan_path failed).
        SolverError: without a seed that meets every condition, IPOPT fails otherwise (its ``status``).
    """
    robot = params_or_default(robot, RobotParams, "robot")
    field = optional_instance(field, Field, "field")
    waypoints = finite_array(waypoints, "waypoints", last_dim=3, max_abs=MAX_POSITION_IN)
    if waypoints.ndim != 2 or len(waypoints) < 2:
        raise ParameterError(f"waypoints must have shape (N, 3) with N >= 2, got {waypoints.shape}")
    circles = keep_outs(obstacles)
    start_vel, end_given = _velocity(start_vel, "start_vel"), _end_vel(end_vel)
    free_end = end_given is None
    end_vel = np.zeros(3) if free_end else end_given
    specs = checked_passes(passes, waypoints)
    warm_start = optional_instance(warm_start, OptimalResult, "warm_start")
    seed = optional_instance(seed, Trajectory, "seed")
    total = None if knots is None else integer_in(knots, "knots", *KNOTS_RANGE)
    tangents = tuple(
        None if v is None else finite_scalar(v, name, max_abs=1e3)
        for v, name in ((start_tangent_rad, "start_tangent_rad"), (end_tangent_rad, "end_tangent_rad"))
    )
    walls = _walls(field, robot)
    _check_velocity("start_vel", waypoints[0], start_vel, robot)
    if not free_end:
        _check_velocity("end_vel", waypoints[-1], end_vel, robot)
    _check_pose("start", waypoints[0], robot, walls, field, circles)
    _check_pose("end", waypoints[-1], robot, walls, field, circles)
    for i, spec in enumerate(specs):
        if isinstance(spec, PassPose):
            _check_pose(f"waypoints[{i + 1}]", np.array(spec.pose_field), robot, walls, field, circles)
    if seed is None:
        seed_traj, failure = seed_trajectory(waypoints, heading, robot, start_vel, end_vel, specs, tangents)
    else:
        if seed.robot != robot:
            raise ParameterError("seed must be planned for robot (its RobotParams differ from robot's)")
        seed_traj, failure = seed, ""
    ends = "" if failure else _end_gaps(seed_traj, waypoints, start_vel, end_given)
    if seed is not None and ends:
        raise ParameterError(f"seed must start and end in the boundary states; {ends}")
    first = Guess.cut(seed_traj, failure, waypoints, specs, total, warm_start)
    best = SeedCheck(seed_traj, failure, ends, first.meets_passes, field, walls, circles)

    notes: list[str] = []
    entered: set[str] = set()  # keep-outs an answer entered: in the problem from the next attempt on

    def attempt(guess: Guess, warm_start: OptimalResult | None, last: bool):
        near = _near_obstacles(guess.states[:, :3], field, robot, entered)
        key = OptimalPlanner.structure_key(robot, guess.leg_knots, specs, circles, near, walls, free_end)
        reuse = warm_start is not None and warm_start.planner.key == key
        planner = (
            warm_start.planner
            if reuse
            else _built(
                key, lambda: OptimalPlanner(robot, guess.leg_knots, specs, circles, near, walls, free_end)
            )
        )
        params = planner.parameters(waypoints, start_vel, end_vel, specs, circles, guess.states[:, 2])
        z0 = (planner.initial_guess(guess.states, guess.leg_times_s, circles), None, None)
        if reuse and planner.is_replan(warm_start.parameters, params):  # start from the last answer
            shifted = planner.shifted(warm_start.solution[0], warm_start.parameters, params)
            z0 = (shifted, *warm_start.solution[1:])
        result = _solve_and_check(planner, params, z0, guess, best, field, circles, notes, entered, last)
        return result, planner.n_knots - 1

    result, intervals = attempt(first, warm_start, False)
    if result is None:  # the bounds could not be made to hold between the knots: twice as many knots
        more = min(2 * intervals, KNOTS_RANGE[1])
        notes.append(f"refined from {intervals} to {more} intervals")
        result, _ = attempt(Guess.cut(seed_traj, failure, waypoints, specs, more, None), None, True)
    return result


_BUILT: OrderedDict[tuple, OptimalPlanner] = OrderedDict()
BUILT_PROBLEMS_KEPT = 16
"""How many built problems (one per structure: robot, knots per leg, pass-through kinds, obstacles,
walls, free end) :func:`optimize_path` keeps, the least recently used dropped first: a second leg of a
shape already solved skips the build (casadi's expression graph and IPOPT's set-up)."""


def _built(key: tuple, build) -> OptimalPlanner:
    """The problem built for structure ``key``, from the cache or ``build()`` (then kept)."""
    planner = _BUILT.get(key)
    if planner is None:
        planner = _BUILT[key] = build()
        while len(_BUILT) > BUILT_PROBLEMS_KEPT:
            _BUILT.popitem(last=False)
    else:
        _BUILT.move_to_end(key)
    return planner


@dataclass
class _Run:
    """One solve-validate-tighten loop (:func:`_refine`): the last solve, its answer and what became of it."""

    sol: dict
    trajectory: Trajectory | None = None
    leg_times: np.ndarray | None = None
    report: ValidationReport | None = None
    slipped: tuple[str, ...] = ()
    failed: str = ""
    iterations: int = 0
    solve_time_s: float = 0.0

    @property
    def valid(self) -> bool:
        """A solve succeeded and its answer passed the checks."""
        return not (self.failed or self.slipped)


def _solve_and_check(
    planner: OptimalPlanner,
    params,
    z0,
    guess: Guess,
    seed: SeedCheck,
    field,
    circles,
    notes: list[str],
    entered: set,
    last: bool,
) -> OptimalResult | None:
    """Solve and check (:func:`_refine`); where the answer is slower than a seed that bounds it by more
    than ``TIE_TOL``, solve again from the seed with the total time at most the seed's. The accepted
    answer, else the seed where it bounds the answer, else None where the answer could not be made valid
    and this is not the ``last`` attempt (more knots may help). ``notes`` collects what slipped where,
    ``entered`` the obstacles entered."""
    scales = {"wheel_speed": 1.0, "wheel_power": 1.0, "tangential_accel": 1.0, "traction_accel": 1.0}
    margins = {"obstacle": OBSTACLE_MARGIN_IN, "walls": WALL_MARGIN_IN}
    run = _refine(planner, params, z0, guess, math.inf, field, circles, notes, entered, scales, margins)
    iterations, solve_time = run.iterations, run.solve_time_s
    seed_s = seed.trajectory.duration  # the seed's checks run only where an answer is slower or failed
    if run.valid and run.trajectory.duration > seed_s * (1.0 + TIE_TOL) and seed.bounds:  # another basin
        notes.append(
            f"the optimum {run.trajectory.duration:.4f} s is slower than the seed's {seed_s:.4f} s: solved "
            "again from the seed with the total time at most the seed's"
        )
        z_seed = (planner.initial_guess(guess.states, guess.leg_times_s, circles), None, None)
        run = _refine(planner, params, z_seed, guess, seed_s, field, circles, notes, entered, scales, margins)
        iterations, solve_time = iterations + run.iterations, solve_time + run.solve_time_s
    if run.failed and not seed.bounds:
        lbg, ubg = planner.bounds(scales, margins, math.inf)
        _raise_on_failure(planner, run.sol, params, lbg, ubg)
    if run.slipped and not last:
        return None
    accepted = run.valid and (run.trajectory.duration <= seed_s or not seed.bounds)
    if accepted:
        trajectory, leg_times, report, reason = run.trajectory, run.leg_times, run.report, ""
    else:
        trajectory, leg_times, report = _fallback(guess, seed, notes)
        reason = run.failed or (
            f"no answer passed the checks: {'; '.join(run.slipped)}"
            if run.slipped
            else f"the optimum {run.trajectory.duration:.6f} s is slower than the seed's {seed_s:.6f} s"
        )
    sol = run.sol
    return OptimalResult(
        trajectory=trajectory,
        optimized=accepted,
        status="optimal" if accepted else "fallback",
        reason=reason,
        solver_status=sol["stats"].status,
        iterations=iterations,
        solve_time_s=solve_time,
        duration_s=trajectory.duration,
        guess_duration_s=guess.duration_s,
        seed=seed.trajectory,
        leg_durations_s=tuple(float(v) for v in leg_times),
        waypoint_times_s=tuple(float(v) for v in np.concatenate([[0.0], np.cumsum(leg_times)])),
        knots=planner.n_knots - 1,
        report=report,
        refinements=tuple(notes),
        planner=planner,
        solution=(sol["z"], sol["lam_x"], sol["lam_g"]),
        parameters=params,
        seed_check=seed,
    )


def _refine(
    planner,
    params,
    z0,
    guess: Guess,
    cap_s: float,
    field,
    circles,
    notes,
    entered,
    scales,
    margins,
) -> _Run:
    """Solve with the total time at most ``cap_s``, validate, tighten what slipped (``scales``,
    ``margins``, in place) and solve again from the last answer, at most ``MAX_REFINEMENTS`` times; a
    failed solve ends it (``failed`` says how)."""
    iterations, solve_time = 0, 0.0
    z0, lam_x, lam_g = z0
    for attempt in range(MAX_REFINEMENTS + 1):
        lbg, ubg = planner.bounds(scales, margins, cap_s)
        sol = planner.solve(z0, params, lbg, ubg, lam_x, lam_g)
        if not sol["stats"].success and lam_x is not None:  # a warm start too far from this problem
            notes.append(f"the warm start failed ({sol['stats'].status}): solved again from the seed")
            iterations += sol["stats"].iterations
            solve_time += sol["time_s"]
            z0, lam_x, lam_g = planner.initial_guess(guess.states, guess.leg_times_s, circles), None, None
            sol = planner.solve(z0, params, lbg, ubg)
        iterations += sol["stats"].iterations
        solve_time += sol["time_s"]
        if not sol["stats"].success:
            label, amount = planner.worst_row(sol["z"], params, lbg, ubg)
            bound = "" if math.isinf(cap_s) else f" no slower than the seed's {cap_s:.4f} s"
            failed = (
                f"IPOPT finds no trajectory{bound} on {planner.n_knots - 1} intervals "
                f"({sol['stats'].status}; the row violated most is {label}, by {amount:.3g})"
            )
            notes.append(failed)
            return _Run(sol, failed=failed, iterations=iterations, solve_time_s=solve_time)
        z0, lam_x, lam_g = sol["z"], sol["lam_x"], sol["lam_g"]
        trajectory, leg_times = planner.trajectory(sol["z"], params)
        report = _checked(trajectory, field, planner.walls_in, circles)
        slipped = tuple(_describe(report))
        if not slipped:
            break
        notes.append(f"solve {attempt + 1}: " + "; ".join(slipped))
        entered.update(c.obstacle for c in report.collisions)
        if not _tighten(report, scales, margins):
            break
    return _Run(sol, trajectory, leg_times, report, slipped, "", iterations, solve_time)


def _raise_on_failure(planner: OptimalPlanner, sol: dict, params, lbg, ubg) -> None:
    """InfeasiblePathError for IPOPT's infeasibility statuses, SolverError for any other failure."""
    stats = sol["stats"]
    status = stats.status
    if stats.success:
        return
    label, amount = planner.worst_row(sol["z"], params, lbg, ubg)
    if stats.infeasible:
        raise InfeasiblePathError(
            f"no trajectory meets every condition: IPOPT reports {status}; the row violated most is "
            f"{label} (by {amount:.3g})",
            return_code=status,
        )
    raise SolverError(
        f"IPOPT did not solve the free-path problem ({stats.iterations} iterations; the row "
        f"violated most is {label}, by {amount:.3g})",
        status,
        last_iterate=sol["z"],
    )


def _tighten(report: ValidationReport, scales: dict, margins: dict) -> bool:
    """Scale each slipped limit's bounds by 0.999 / its ratio and grow each entered obstacle's margin by
    its depth; False when nothing can be tightened (the slip is in a limit the knots hold exactly) or a
    margin would pass ``MAX_MARGIN_IN`` (the knots are too far apart for the obstacles)."""
    changed = False
    for v in report.violations:
        if isinstance(v, LimitCheck) and v.name in scales:
            scales[v.name] *= 0.999 / v.worst_ratio
            changed = True
        elif isinstance(v, FieldCollision):
            margins["walls" if v.obstacle == "walls" else "obstacle"] += v.depth_in + 0.01
            changed = True
    return changed and max(margins.values()) <= MAX_MARGIN_IN


def _near_obstacles(guess_pose: np.ndarray, field: Field | None, robot: RobotParams, entered: set) -> tuple:
    """The field's keep-outs the guess's footprint comes within ``OBSTACLE_RANGE_IN`` of, and those named
    in ``entered`` (an earlier answer went into them)."""
    if field is None:
        return ()
    reach = robot.footprint.half_diagonal_in + OBSTACLE_RANGE_IN
    return tuple(
        (name, polygon)
        for name, polygon in field.keep_outs
        if name in entered or float(np.min(polygon.signed_distance_in(guess_pose[:, :2]))) < reach
    )


def _fallback(guess: Guess, seed: SeedCheck, notes: list[str]):
    """The seed's trajectory, its leg times and its report; InfeasiblePathError where it does not bound
    the answer (module docstring)."""
    if not seed.bounds:
        raise InfeasiblePathError(
            f"the optimiser's answer did not pass validate ({' | '.join(notes)}) and the seed cannot stand "
            f"in for it: {seed.unbounding}",
            return_code="fallback_failed",
        )
    return seed.trajectory, guess.leg_times_s, seed.report
