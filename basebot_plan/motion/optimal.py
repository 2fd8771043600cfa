"""Minimum-time free paths: one casadi NLP chooses the path, the heading and the timing (docs/design.md §12).

toppra (docs/design.md §4) is time-optimal on a path whose shape and heading are fixed. Here the shape
and the heading profile are decision variables too. This module is the entry point, :func:`optimize_path`,
and its solve loop; the pieces are the pass-through conditions (:mod:`~basebot_plan.motion.passes`), the
constant-acceleration segment the answer is (:mod:`~basebot_plan.motion.optimal_segment`), the NLP
(:mod:`~basebot_plan.motion.optimal_nlp`: its transcription and limits) and plan_path's initial guess
(:mod:`~basebot_plan.motion.optimal_guess`).

Between knots, wheel speeds, voltages and the footprint can still slip a little: the answer is
sampled by the independent :func:`~basebot_plan.motion.validation.validate` (1 ms, with the field) and by
a circle-clearance check, and each limit that slipped has its bound tightened by the violation ratio
(each collision: its margin grown by the depth) and the problem solved again from the last answer,
at most ``MAX_REFINEMENTS`` times. If that does not make it hold (or a margin would pass
``MAX_MARGIN_IN``), the problem is rebuilt with twice as many knots and the same is tried once more; if
it still fails, the result falls back to ``plan_path``'s trajectory and says so
(``OptimalResult.optimized`` is False, ``refinements`` says what slipped where).

**The guess as a bound.** Where plan_path's guess meets every pass-through, the answer is accepted only
if it is no slower (else the guess is returned). Where plan_path cannot plan the waypoints at all and
straight legs stand in, there is no fallback.

**Warm starts** (``warm_start=``, a previous :class:`OptimalResult`): when the structure is the same
(robot, knots per leg, pass-through kinds, obstacles, walls), its built problem is reused; when every
boundary state has moved less than :data:`~basebot_plan.motion.optimal_nlp.WARM_START_RANGE` (a
re-plan), the previous answer, shifted onto the new ends, and its multipliers start IPOPT (warm-start
options, barrier parameter 1e-6); otherwise plan_path's guess does. A warm solve that fails is solved
again from plan_path's guess.

**Failures.** IPOPT's infeasibility statuses become :class:`~basebot_plan.errors.InfeasiblePathError`
naming the row that is violated most at the last iterate; other failures
:class:`~basebot_plan.errors.SolverError` with IPOPT's status.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace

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
from ..robot.kinematics import MecanumKinematics
from .field_check import FieldCollision
from .optimal_guess import KNOTS_RANGE, Guess
from .optimal_nlp import OBSTACLE_MARGIN_IN, WALL_MARGIN_IN, OptimalPlanner
from .passes import PassPose, PassThrough, checked_passes
from .paths import FIELD_HALF_SIZE_IN, Spline
from .trajectory import Trajectory, robot_twist
from .validation import LimitCheck, ValidationReport, validate

MAX_REFINEMENTS = 4
"""Most re-solves with tightened bounds after a failed validation."""
MAX_MARGIN_IN = 3.0
"""Largest obstacle or wall margin (in) refinement may grow to before it gives up."""
OBSTACLE_RANGE_IN = 36.0
"""An obstacle the guess's footprint never comes within this distance (in) of is left out."""


# --- the result ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class OptimalResult:
    """What :func:`optimize_path` found.

    Attributes:
        trajectory: the answer (one :class:`~basebot_plan.motion.optimal_segment.OptimalSegment`, or
            plan_path's segments on a fallback).
        optimized: True when the optimiser's answer was accepted; False when it fell back to plan_path.
        status: ``"optimal"`` or ``"fallback"``.
        solver_status: IPOPT's return status of the last solve.
        iterations: IPOPT iterations over every solve (refinements included).
        solve_time_s: wall time in IPOPT over every solve (s), the build excluded.
        duration_s: the trajectory's duration (s).
        guess_duration_s: plan_path's duration on the same waypoints (s), stopped at every pass-through
            that asks for a stop; NaN where plan_path could not plan them.
        leg_durations_s: (L,) each leg's time (s).
        waypoint_times_s: (N,) when each waypoint is passed (s): 0, the legs' ends, the duration.
        knots: intervals in all.
        report: ``validate`` of the trajectory (with the field when one was given).
        refinements: one line per failed validation: what slipped where and what was done about it.
        planner: the built problem (reused by a warm start).
        solution: the decision vector, its bound and constraint multipliers (for a warm start).
        parameters: the problem's parameter vector (boundary states, pass-throughs, circles).
    """

    trajectory: Trajectory
    optimized: bool
    status: str
    solver_status: str
    iterations: int
    solve_time_s: float
    duration_s: float
    guess_duration_s: float
    leg_durations_s: tuple[float, ...]
    waypoint_times_s: tuple[float, ...]
    knots: int
    report: ValidationReport
    refinements: tuple[str, ...]
    planner: OptimalPlanner
    solution: tuple[np.ndarray, np.ndarray, np.ndarray]
    parameters: np.ndarray

    @property
    def saved_s(self) -> float:
        """Time saved against plan_path (s): >= 0 wherever plan_path's trajectory meets the pass-throughs
        (else the comparison is not like for like); NaN where plan_path had no answer."""
        return self.guess_duration_s - self.duration_s


# --- the entry point -------------------------------------------------------------------------------


def _velocity(value: object, name: str) -> np.ndarray:
    return np.zeros(3) if value is None else single_vector(value, name, 3, max_abs=1e4)


def _walls(field: Field | None, robot: RobotParams) -> tuple[float, float, float, float]:
    if field is None:
        h, clear = FIELD_HALF_SIZE_IN, robot.footprint.wall_clearance_in
        return (-h + clear, h - clear, -h + clear, h - clear)
    return field_walls_in(field, robot)


def _check_state(
    name: str, pose: np.ndarray, vel: np.ndarray, robot: RobotParams, walls, field, circles
) -> None:
    """InfeasiblePathError naming the limit a boundary state breaks by itself."""
    lim = robot.limits
    wheel = np.max(
        np.abs(MecanumKinematics.from_drive(robot.drive).matrix @ robot_twist(pose, vel, np.zeros(3))[0])
    )
    if wheel > lim.max_wheel_speed_in_per_s * (1 + 1e-9):
        raise InfeasiblePathError(
            f"the {name} velocity {vel.tolist()} asks a wheel for {wheel:.2f} in/s, over the wheel_speed "
            f"limit {lim.max_wheel_speed_in_per_s:g} in/s",
            return_code="wheel_speed",
        )
    if abs(vel[2]) > lim.max_angular_speed_rad_per_s * (1 + 1e-9):
        raise InfeasiblePathError(
            f"the {name} angular velocity {vel[2]:g} rad/s is over the angular_speed limit "
            f"{lim.max_angular_speed_rad_per_s:g} rad/s",
            return_code="angular_speed",
        )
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


def _checked(trajectory: Trajectory, field: Field | None, walls, circles) -> ValidationReport:
    """``validate(trajectory, field=field)`` with the circle obstacles (and, without a field, the
    nominal walls) added to its collisions, each at its deepest (1 ms samples)."""
    report = validate(trajectory, field=field)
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
    end_vel: np.ndarray | None = None,
    passes: Sequence[PassThrough | None] | None = None,
    knots: int | None = None,
    warm_start: OptimalResult | None = None,
    start_tangent_rad: float | None = None,
    end_tangent_rad: float | None = None,
) -> OptimalResult:
    """The minimum-time trajectory through ``waypoints``, its shape, heading and timing all chosen.

    See the module docstring for the problem. The answer passes ``validate`` (with ``field``) and, where
    plan_path's trajectory on the same waypoints meets the pass-throughs, is never slower than it (it
    falls back to that trajectory otherwise, and says so).

    Args:
        waypoints: (N, 3) ``[x_in, y_in, heading_rad]``, N >= 2: the first and last are the start and
            end poses; the interior rows seed the guess and, by default, are passed through (position
            exact, heading free).
        heading: plan_path's heading mode(s) for the initial guess (a C2 spline by default).
        robot: the robot (the tuned BaseBot if None).
        field: walls and keep-outs for the footprint, and for ``validate`` (``None``: the nominal 144 in
            walls, checked here at 1 ms since ``validate`` then checks no field, and no keep-outs).
        obstacles: circles to stay out of (other robots): :class:`~basebot_plan.footprint.KeepOutCircle` or
            ``(x_in, y_in, radius_in)``.
        start_vel, end_vel: (3,) field velocities ``[vx, vy, omega]`` at the ends (rest if None).
        passes: one entry per interior waypoint: :class:`PassPose`, :class:`PassPoint`,
            :class:`PassRegion` or None (the default pass-through of that waypoint).
        knots: total intervals, in ``KNOTS_RANGE`` (default: one per ``DEFAULT_KNOT_DT_S`` of the guess),
            shared among the legs by their guess times (at least ``MIN_KNOTS_PER_LEG`` each).
        warm_start: a previous result: its built problem is reused when the structure (knots per leg,
            pass-through kinds, obstacles, robot, walls) is the same, and its answer starts the solve
            when the ends have moved less than ``WARM_START_RANGE``; its knots per leg are kept
            unless ``knots`` is given.
        start_tangent_rad, end_tangent_rad: the guess's direction of travel at the ends (plan_path's;
            the optimiser itself is bound only by ``start_vel`` and ``end_vel``).

    Returns:
        An :class:`OptimalResult`.

    Raises:
        ParameterError: bad arguments.
        InfeasiblePathError: a boundary state or pinned pose breaks a limit by itself
            (``return_code`` names it: ``"wheel_speed"``, ``"angular_speed"``, ``"walls"``,
            ``"keep_out"``), or IPOPT finds the problem infeasible (``return_code`` is IPOPT's status and
            the message names the row violated most), or no valid answer was found and plan_path's
            cannot stand in (``"fallback_failed"``: it fails validate or the pass-throughs, or failed).
        SolverError: IPOPT fails otherwise (its ``status`` is IPOPT's return status).
    """
    robot = params_or_default(robot, RobotParams, "robot")
    field = optional_instance(field, Field, "field")
    waypoints = finite_array(waypoints, "waypoints", last_dim=3, max_abs=MAX_POSITION_IN)
    if waypoints.ndim != 2 or len(waypoints) < 2:
        raise ParameterError(f"waypoints must have shape (N, 3) with N >= 2, got {waypoints.shape}")
    circles = keep_outs(obstacles)
    start_vel, end_vel = _velocity(start_vel, "start_vel"), _velocity(end_vel, "end_vel")
    specs = checked_passes(passes, waypoints)
    warm_start = optional_instance(warm_start, OptimalResult, "warm_start")
    total = None if knots is None else integer_in(knots, "knots", *KNOTS_RANGE)
    tangents = tuple(
        None if v is None else finite_scalar(v, name, max_abs=1e3)
        for v, name in ((start_tangent_rad, "start_tangent_rad"), (end_tangent_rad, "end_tangent_rad"))
    )
    walls = _walls(field, robot)
    _check_state("start", waypoints[0], start_vel, robot, walls, field, circles)
    _check_state("end", waypoints[-1], end_vel, robot, walls, field, circles)
    for i, spec in enumerate(specs):
        if isinstance(spec, PassPose):
            pose = np.array(spec.pose_field)
            _check_state(f"waypoints[{i + 1}]", pose, np.zeros(3), robot, walls, field, circles)

    notes: list[str] = []
    entered: set[str] = set()  # keep-outs an answer entered: in the problem from the next attempt on

    def attempt(total: int | None, warm_start: OptimalResult | None, fallback: bool):
        guess = Guess.plan(waypoints, heading, robot, start_vel, end_vel, specs, tangents, total, warm_start)
        near = _near_obstacles(guess.states[:, :3], field, robot, entered)
        key = OptimalPlanner.structure_key(robot, guess.leg_knots, specs, circles, near, walls)
        reuse = warm_start is not None and warm_start.planner.key == key
        planner = (
            warm_start.planner
            if reuse
            else OptimalPlanner(robot, guess.leg_knots, specs, circles, near, walls)
        )
        params = planner.parameters(waypoints, start_vel, end_vel, specs, circles, guess.states[:, 2])
        z0 = (planner.initial_guess(guess.states, guess.leg_times_s, circles), None, None)
        if reuse and planner.is_replan(warm_start.parameters, params):  # start from the last answer
            shifted = planner.shifted(warm_start.solution[0], warm_start.parameters, params)
            z0 = (shifted, *warm_start.solution[1:])
        result = _solve_and_check(planner, params, z0, guess, field, circles, notes, entered, fallback)
        return result, planner.n_knots - 1

    result, intervals = attempt(total, warm_start, False)
    if result is None:  # the bounds could not be made to hold between the knots: twice as many knots
        notes.append(f"refined from {intervals} to {min(2 * intervals, KNOTS_RANGE[1])} intervals")
        result, _ = attempt(min(2 * intervals, KNOTS_RANGE[1]), None, True)
    return result


def _solve_and_check(
    planner: OptimalPlanner,
    params,
    z0,
    guess: Guess,
    field,
    circles,
    notes: list[str],
    entered: set,
    fallback,
) -> OptimalResult | None:
    """Solve, validate, tighten what slipped and solve again (at most ``MAX_REFINEMENTS`` times); the
    accepted answer, or (``fallback``) plan_path's, or None when the answer cannot be made valid (more
    knots may help). ``notes`` collects what slipped where, ``entered`` the obstacles entered."""
    scales = {"wheel_speed": 1.0, "wheel_power": 1.0, "tangential_accel": 1.0, "traction_accel": 1.0}
    margins = {"obstacle": OBSTACLE_MARGIN_IN, "walls": WALL_MARGIN_IN}
    iterations, solve_time = 0, 0.0
    z0, lam_x, lam_g = z0
    for attempt in range(MAX_REFINEMENTS + 1):
        lbg, ubg = planner.bounds(scales, margins)
        sol = planner.solve(z0, params, lbg, ubg, lam_x, lam_g)
        if not sol["stats"].success and lam_x is not None:  # a warm start too far from this problem
            notes.append(
                f"the warm start failed ({sol['stats'].status}): solved again from plan_path's guess"
            )
            iterations += sol["stats"].iterations
            solve_time += sol["time_s"]
            z0, lam_x, lam_g = planner.initial_guess(guess.states, guess.leg_times_s, circles), None, None
            sol = planner.solve(z0, params, lbg, ubg)
        iterations += sol["stats"].iterations
        solve_time += sol["time_s"]
        _raise_on_failure(planner, sol, params, lbg, ubg)
        z0, lam_x, lam_g = sol["z"], sol["lam_x"], sol["lam_g"]
        trajectory, leg_times = planner.trajectory(sol["z"], params)
        report = _checked(trajectory, field, planner.walls_in, circles)
        slipped = _describe(report)
        if not slipped:
            break
        notes.append(f"solve {attempt + 1}: " + "; ".join(slipped))
        entered.update(c.obstacle for c in report.collisions)
        if not _tighten(report, scales, margins):
            break
    accepted = not slipped
    if not (accepted or fallback):
        return None
    if accepted and guess.meets_passes and trajectory.duration > guess.duration_s:
        notes.append(
            f"the optimum {trajectory.duration:.4f} s is slower than plan_path's {guess.duration_s:.4f} s"
        )
        accepted = False
    if not accepted:
        trajectory, leg_times, report = _fallback(guess, field, notes)
    return OptimalResult(
        trajectory=trajectory,
        optimized=accepted,
        status="optimal" if accepted else "fallback",
        solver_status=sol["stats"].status,
        iterations=iterations,
        solve_time_s=solve_time,
        duration_s=trajectory.duration,
        guess_duration_s=guess.duration_s,
        leg_durations_s=tuple(float(v) for v in leg_times),
        waypoint_times_s=tuple(float(v) for v in np.concatenate([[0.0], np.cumsum(leg_times)])),
        knots=planner.n_knots - 1,
        report=report,
        refinements=tuple(notes),
        planner=planner,
        solution=(sol["z"], sol["lam_x"], sol["lam_g"]),
        parameters=params,
    )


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


def _fallback(guess: Guess, field: Field | None, notes: list[str]):
    """plan_path's trajectory, its leg times and its report; InfeasiblePathError if it does not meet the
    pass-throughs or fails ``validate`` (with the field) itself."""
    report = validate(guess.trajectory, field=field)
    if not (guess.meets_passes and report.ok()):
        if guess.failure:
            why = f"failed: {guess.failure}"
        elif not guess.meets_passes:
            why = "does not meet the pass-through conditions"
        else:
            why = "fails validate: " + "; ".join(str(v) for v in report.violations)
        raise InfeasiblePathError(
            f"the optimiser's answer did not pass validate ({' | '.join(notes)}) and plan_path's "
            f"trajectory, the fallback, {why}",
            return_code="fallback_failed",
        )
    return guess.trajectory, guess.leg_times_s, report
