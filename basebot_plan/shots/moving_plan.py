"""Releases on the move along a planned trajectory: casadi chooses when to fire a volley, and each artifact's
heading and flywheel speed (issue 18, part 2; the physics is :mod:`basebot_plan.shots.moving`'s).

**Decision.** The first release time t_r within a window of a given :class:`~basebot_plan.motion.Trajectory`
(the leg's motion is fixed), and per artifact k = 0 .. N-1, released at ``t_k = t_r + k t_feed`` (t_feed =
``feed_time_per_artifact_s``): the heading offset delta_k from the trajectory's heading at t_k, the exit
speed v0_k and the flight time tau_k. The robot's state at t_k is the trajectory's: casadi evaluates a
cubic B-spline interpolant of its samples over the window (every :data:`GRID_STEP_S` s, at most
:data:`MAX_GRID_POINTS` of them), of x, y, heading and the field velocity (vx, vy, omega).

**Constraints.** Per artifact, the three intercept equations (module doc of :mod:`~.moving`) at the heading
``h_k = heading(t_k) + delta_k``, the launcher turning with it and moving with the trajectory's velocity and
omega; the flywheel range ``min <= K v0_k <= usable max``; the moving-frame margin (tau_k >=
sqrt(2 margin / g)); |delta_k| <= ``max_heading_offset_rad``; every release inside the window; and
between artifacts a flywheel speed change that the jerk-limited spin-up
(:func:`~basebot_plan.motion.spinup.flywheel_spinup`, from rest acceleration to rest acceleration) makes
within t_feed: ``|K v0_k - K v0_(k-1)| <= A (t_feed - A/J)`` when t_feed >= 2 A/J, else ``J t_feed^2 / 4``
(:func:`max_speed_change_ticks_per_s`).

**Objective** (:class:`ReleaseWeights`)::

    J = w_spin sum_k ((K v0_k - K v0_(k-1)) / A)^2 + w_heading sum_k delta_k^2 + w_time (t_r - t_lo)

with K v0_(-1) = ``current_ticks_per_s`` (that term is dropped when it is None), A the flywheel's
acceleration limit: the flywheel changes as little as it can, the heading profile the planner adds later
turns as little as it can, and the volley starts early.

**Solving and checking.** The window is scanned at :data:`SEEDS` first release times, each artifact solved
exactly on the trajectory's own samples (:func:`~.moving.shot_from_state`); IPOPT starts from the best seed.
Its release times are then re-checked the same way, exactly (no interpolant): each artifact's heading,
speed and flight solved again at the sampled state, every constraint checked without the solver's
back-off. The better of that answer and the best seed is returned (``source``: ``"nlp"`` or ``"seed"``);
when neither passes, an :class:`~basebot_plan.errors.InfeasibleShotError` carries the reason.

ASSUMPTIONS: the omega of the release state is the trajectory's (the heading offset is to be supplied by
a heading profile the routine planner adds, which changes omega; re-plan on the new trajectory); the
flywheel does not droop when an artifact leaves it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .._checks import in_range, instance_of, integer_in, items, nonnegative_scalar, optional_instance
from ..errors import InfeasibleShotError, ParameterError, SolverError
from ..field import Field, Goal
from ..motion.spinup import flywheel_spinup
from ..motion.trajectory import Trajectory
from ..params import IN_PER_FT, RobotParams, ShooterParams
from ..robot.ballistics import MAX_LENGTH_FT, ticks_per_ft_s
from .arguments import field_or_default, goal_or_default, height_or_default, robot_or_default
from .feasibility import DEFAULT_MARGIN_FT, ShotFailure
from .moving import (
    MIN_SPEED_FT_S,
    MovingShotSolution,
    intercept_residual_expr,
    launcher_point_expr,
    min_time_of_flight_s,
    shot_from_state,
)
from .planner import MAX_TICKS_FACTOR
from .shot_nlp import MAX_WEIGHT

MAX_BALLS = 20
"""Most artifacts one volley may hold (``balls`` of :func:`plan_moving_release`)."""
GRID_STEP_S = 0.005
"""Spacing of the trajectory samples the casadi interpolant is fitted to (s), unless the window is long."""
MAX_GRID_POINTS = 4001
"""Most trajectory samples in the interpolant (a 20 s window at :data:`GRID_STEP_S`)."""
SEEDS = 33
"""First release times scanned over the window for the NLP's start (and as a fallback answer)."""
MAX_TIME_OF_FLIGHT_S = 20.0
"""Upper bound of each flight time in the NLP (s); a shot across the field flies about 1 s."""
BACKOFF_TICKS_PER_S = 0.05
"""How far inside the flywheel limits the NLP stays (ticks/s), so that the exact re-check passes them."""
BACKOFF_RAD = 1e-6
"""How far inside the heading-offset bound the NLP stays (rad); the margin gets 1e-6 s of flight."""
IPOPT_OPTIONS = {
    "ipopt.print_level": 0,
    "print_time": False,
    "ipopt.sb": "yes",
    "ipopt.tol": 1e-10,
    "ipopt.constr_viol_tol": 1e-10,
    "ipopt.max_iter": 200,
    "show_eval_warnings": False,  # IPOPT steps back from a NaN; the answer is re-checked anyway
}


@dataclass(frozen=True)
class ReleaseWeights:
    """Weights of the release planner's objective (module doc); each in [0, MAX_WEIGHT].

    Fields:
        spin_per_s2: per s^2 of (flywheel speed change / its acceleration limit), squared, per artifact.
        heading_per_rad2: per rad^2 of heading offset from the trajectory, per artifact.
        time_per_s: per second the volley starts after the window opens.
    """

    spin_per_s2: float = 1.0
    heading_per_rad2: float = 1.0
    time_per_s: float = 0.1

    def __post_init__(self) -> None:
        for name in ("spin_per_s2", "heading_per_rad2", "time_per_s"):
            nonnegative_scalar(getattr(self, name), f"ReleaseWeights.{name}", max_abs=MAX_WEIGHT)


@dataclass(frozen=True)
class MovingRelease:
    """One artifact's release: when, the trajectory's planned state then, and the shot from it.

    Attributes:
        t_s: the release time on the trajectory's clock (s).
        pose_field: (3,) the trajectory's pose at ``t_s`` (its heading, before any heading offset).
        vel_field: (3,) the trajectory's field velocity at ``t_s`` (in/s, rad/s).
        shot: the :class:`~basebot_plan.shots.moving.MovingShotSolution` from that state: the aim heading
            (``shot.heading_rad``), the offset to add to the trajectory's heading, the flywheel speed, the
            flight time and the :class:`~basebot_plan.shots.moving.ReleaseState` (``shot.release``).
    """

    t_s: float
    pose_field: np.ndarray
    vel_field: np.ndarray
    shot: MovingShotSolution


@dataclass(frozen=True)
class MovingReleasePlan:
    """A volley fired on the move (module doc).

    Attributes:
        releases: one :class:`MovingRelease` per artifact, ``feed_time_per_artifact_s`` apart.
        t_window: the window (t_lo, t_hi) asked for (s).
        objective: J at the answer, evaluated on the exact re-check (module doc).
        seed_objective: J of the best scanned release time (NaN if no seed passed the checks).
        source: ``"nlp"`` (IPOPT's answer, re-checked) or ``"seed"`` (the best scanned time was better).
        status: IPOPT's return status; iterations: its iteration count.
        current_ticks_per_s: the flywheel speed before the volley (None: not given).
        spin_up_s: the jerk-limited spin-up from ``current_ticks_per_s`` to the first artifact's speed
            (:func:`~basebot_plan.motion.spinup.flywheel_spinup`; 0 without a current speed).
    """

    releases: tuple[MovingRelease, ...]
    t_window: tuple[float, float]
    objective: float
    seed_objective: float
    source: str
    status: str
    iterations: int
    current_ticks_per_s: float | None
    spin_up_s: float

    @property
    def t_s(self) -> np.ndarray:
        """(N,) release times (s)."""
        return np.array([r.t_s for r in self.releases])

    @property
    def ticks_per_s(self) -> np.ndarray:
        """(N,) flywheel speed at each release (ticks/s)."""
        return np.array([r.shot.ticks_per_s for r in self.releases])

    @property
    def heading_rad(self) -> np.ndarray:
        """(N,) the aim heading at each release (rad)."""
        return np.array([r.shot.heading_rad for r in self.releases])

    @property
    def heading_offset_rad(self) -> np.ndarray:
        """(N,) how far each aim heading is from the trajectory's (rad): what a heading profile must add."""
        return np.array([r.shot.heading_offset_rad for r in self.releases])


def max_speed_change_ticks_per_s(interval_s: float, shooter: ShooterParams) -> float:
    """The largest flywheel speed change a jerk-limited spin-up from rest acceleration to rest acceleration
    makes within ``interval_s`` (the inverse of :func:`~basebot_plan.motion.spinup.flywheel_spinup`'s
    closed form): A (t - A/J) for t >= 2 A/J, else J t^2 / 4 (ticks/s). Unchecked (a checked shooter and
    a time >= 0)."""
    a, j = shooter.flywheel_max_accel_ticks_per_s2, shooter.flywheel_max_jerk_ticks_per_s3
    t = float(interval_s)
    return a * (t - a / j) if t >= 2.0 * a / j else 0.25 * j * t * t


@dataclass(frozen=True)
class _Context:
    """Everything one plan needs, checked."""

    trajectory: Trajectory
    shooter: ShooterParams
    aim_xy_in: np.ndarray
    height_ft: float
    margin_ft: float
    balls: int
    feed_s: float
    t_lo: float
    t_hi: float
    current: float | None
    max_offset_rad: float
    weights: ReleaseWeights

    @property
    def last_start_s(self) -> float:
        """The latest first release time that keeps every release in the window."""
        return max(self.t_lo, self.t_hi - (self.balls - 1) * self.feed_s)

    @property
    def max_change(self) -> float:
        return max_speed_change_ticks_per_s(self.feed_s, self.shooter)


@dataclass(frozen=True)
class _Candidate:
    """A first release time, checked exactly: the releases, their failures and the objective."""

    t_r: float
    releases: tuple[MovingRelease, ...]
    failures: tuple[tuple[int, ShotFailure], ...]
    objective: float

    @property
    def feasible(self) -> bool:
        return not self.failures and math.isfinite(self.objective)

    def rank(self) -> tuple:
        if self.feasible:
            return (0, self.objective)
        return (1, len(self.failures), sum(f.amount for _, f in self.failures))


def _release_objective(ticks, offsets, t_r, ctx: _Context):
    """J of the module doc for per-artifact ticks/s and heading offsets (floats or casadi symbols)."""
    w, a = ctx.weights, ctx.shooter.flywheel_max_accel_ticks_per_s2
    total = w.time_per_s * (t_r - ctx.t_lo)
    previous = ctx.current
    for tick, offset in zip(ticks, offsets, strict=True):
        if previous is not None:
            total = total + w.spin_per_s2 * ((tick - previous) / a) ** 2
        previous = tick
        total = total + w.heading_per_rad2 * offset * offset
    return total


def _evaluate(ctx: _Context, t_r: float, heading_guesses: np.ndarray | None = None) -> _Candidate:
    """The releases from ``t_r``, each solved exactly at the trajectory's sampled state, and every check."""
    times = t_r + ctx.feed_s * np.arange(ctx.balls)
    sample = ctx.trajectory.sample(times)
    releases, failures = [], []
    for k, t in enumerate(times):
        pose, vel = sample.pose_field[k], sample.vel_field[k]
        guess = None if heading_guesses is None else float(heading_guesses[k])
        try:
            shot = shot_from_state(pose, vel, ctx.aim_xy_in, ctx.height_ft, ctx.margin_ft, ctx.shooter, guess)
        except SolverError as exc:
            failures.append((k, ShotFailure("no_convergence", math.inf, "ft", str(exc))))
            continue
        releases.append(MovingRelease(float(t), pose.copy(), vel.copy(), shot))
        failures += [(k, f) for f in shot.failures]
        if abs(shot.heading_offset_rad) > ctx.max_offset_rad:
            over = abs(shot.heading_offset_rad) - ctx.max_offset_rad
            message = (
                f"the aim is {shot.heading_offset_rad:+.4f} rad off the trajectory's heading, more than "
                f"max_heading_offset_rad={ctx.max_offset_rad:g}"
            )
            failures.append((k, ShotFailure("heading_off_goal", over, "rad", message)))
    if len(releases) == ctx.balls:
        ticks = [r.shot.ticks_per_s for r in releases]
        for k in range(1, ctx.balls):
            over = abs(ticks[k] - ticks[k - 1]) - ctx.max_change
            if over > 0.0:
                message = (
                    f"the flywheel must change by {ticks[k] - ticks[k - 1]:+.1f} ticks/s in "
                    f"{ctx.feed_s:g} s, more than its spin-up makes ({ctx.max_change:.1f})"
                )
                failures.append((k, ShotFailure("flywheel_accel_above_max", over, "ticks/s", message)))
        offsets = [r.shot.heading_offset_rad for r in releases]
        objective = float(_release_objective(ticks, offsets, t_r, ctx))
    else:
        objective = math.nan
    return _Candidate(float(t_r), tuple(releases), tuple(failures), objective)


def _interpolant(ctx: _Context) -> ca.Function:
    """A cubic B-spline of the trajectory's (x, y, heading, vx, vy, omega) over the window, padded."""
    span = ctx.t_hi - ctx.t_lo + 4.0 * GRID_STEP_S
    count = int(min(MAX_GRID_POINTS, max(8, math.ceil(span / GRID_STEP_S) + 1)))
    grid = np.linspace(ctx.t_lo - 2.0 * GRID_STEP_S, ctx.t_hi + 2.0 * GRID_STEP_S, count)
    sample = ctx.trajectory.sample(grid)  # clamped to [0, duration] outside it
    values = np.hstack([sample.pose_field, sample.vel_field])  # (count, 6): outputs vary fastest
    return ca.interpolant("trajectory_state", "bspline", [grid], values.ravel())


def _nlp_problem(ctx: _Context) -> tuple:
    """The decision vector ``(t_r, delta (N), v0 (N), tau (N))``, the objective, the constraint rows (3 N
    intercept equations, N - 1 flywheel changes) and the trajectory's heading at each release (MX)."""
    shooter, n = ctx.shooter, ctx.balls
    k_ticks = ticks_per_ft_s(shooter)
    state = _interpolant(ctx)
    t_r, delta, v0, tau = (ca.MX.sym(name, size) for name, size in (("t_r", 1), ("d", n), ("v", n), ("T", n)))
    offset = (shooter.launcher_x_in / IN_PER_FT, shooter.launcher_y_in / IN_PER_FT)
    ax, ay = ctx.aim_xy_in / IN_PER_FT
    equations, headings = [], []
    for k in range(n):
        s = state(t_r + k * ctx.feed_s)
        h = s[2] + delta[k]
        headings.append(s[2])
        x_ft, y_ft, vx_ft, vy_ft = (s[i] / IN_PER_FT for i in (0, 1, 3, 4))
        launcher = launcher_point_expr(x_ft, y_ft, h, vx_ft, vy_ft, s[5], *offset, ca.cos, ca.sin)
        equations += intercept_residual_expr(
            *launcher, h, v0[k], tau[k], ax, ay, ctx.height_ft, shooter, ca.cos, ca.sin
        )
    ticks = [k_ticks * v0[k] for k in range(n)]
    rates = [ticks[k] - ticks[k - 1] for k in range(1, n)]
    objective = _release_objective(ticks, [delta[k] for k in range(n)], t_r, ctx)
    return ca.vertcat(t_r, delta, v0, tau), objective, ca.vertcat(*equations, *rates), ca.vertcat(*headings)


def _nlp_bounds(ctx: _Context) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``lbx, ubx, lbg, ubg`` of :func:`_nlp_problem`, backed off inside the limits (module doc)."""
    shooter, n = ctx.shooter, ctx.balls
    k_ticks = ticks_per_ft_s(shooter)
    v_lo = max(shooter.min_flywheel_ticks_per_s + BACKOFF_TICKS_PER_S, 0.0) / k_ticks
    v_hi = (shooter.usable_max_flywheel_ticks_per_s - BACKOFF_TICKS_PER_S) / k_ticks
    off = max(ctx.max_offset_rad - BACKOFF_RAD, 0.0)
    tau_lo = min_time_of_flight_s(ctx.margin_ft, shooter) + 1e-6
    change = max(ctx.max_change - BACKOFF_TICKS_PER_S, 0.0)
    lbx = np.array([ctx.t_lo] + [-off] * n + [max(v_lo, MIN_SPEED_FT_S)] * n + [tau_lo] * n)
    ubx = np.array(
        [ctx.last_start_s] + [off] * n + [max(v_hi, MIN_SPEED_FT_S)] * n + [MAX_TIME_OF_FLIGHT_S] * n
    )
    ubx = np.maximum(ubx, lbx)  # a margin needing longer flights than any: the re-check reports it
    lbg = np.array([0.0] * (3 * n) + [-change] * (n - 1))
    ubg = np.array([0.0] * (3 * n) + [change] * (n - 1))
    return lbx, ubx, lbg, ubg


def _nlp(ctx: _Context, seed: _Candidate) -> tuple[float, np.ndarray, str, int] | None:
    """IPOPT from ``seed`` (module doc): the first release time, the heading of each release (the seed's
    branch), IPOPT's status and iterations; None when fixed bounds leave more equations than unknowns
    (the scan's answer is then all there is)."""
    n = ctx.balls
    lbx, ubx, lbg, ubg = _nlp_bounds(ctx)
    if np.count_nonzero(lbx == ubx) + np.count_nonzero(lbg == ubg) > lbx.size:
        return None
    x, objective, rows, headings = _nlp_problem(ctx)
    shots = [r.shot for r in seed.releases]
    x0 = np.concatenate(
        [
            [seed.t_r],
            [s.heading_offset_rad for s in shots],
            [s.speed_ft_s for s in shots],
            [s.time_of_flight_s for s in shots],
        ]
    )
    try:
        solver = ca.nlpsol("moving_release", "ipopt", {"x": x, "f": objective, "g": rows}, IPOPT_OPTIONS)
        sol = solver(x0=np.clip(x0, lbx, ubx), lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
        planned = np.asarray(ca.Function("headings", [x], [headings])(sol["x"]), dtype=float).ravel()
    except RuntimeError as exc:  # casadi's own failure, not bad input (checked before)
        raise SolverError(f"casadi failed to solve the moving release: {exc}", status="casadi_error") from exc
    stats = solver.stats()
    z = np.asarray(sol["x"], dtype=float).ravel()
    start = float(np.clip(z[0], ctx.t_lo, ctx.last_start_s))
    return (
        start,
        planned + z[1 : 1 + n],
        str(stats.get("return_status", "unknown")),
        int(stats.get("iter_count", 0)),
    )


def _window(t_window: object, duration_s: float, balls: int, feed_s: float) -> tuple[float, float]:
    pair = items(t_window, "t_window", "two times (t_lo, t_hi) in seconds")
    if len(pair) != 2:
        raise ParameterError(f"t_window must be (t_lo, t_hi), got {len(pair)} values")
    t_lo = in_range(pair[0], "t_window[0]", 0.0, duration_s, "s")
    t_hi = in_range(pair[1], "t_window[1]", t_lo, duration_s, "s")
    need = (balls - 1) * feed_s
    if t_hi - t_lo < need - 1e-12:
        raise ParameterError(
            f"t_window ({t_lo:g}, {t_hi:g}) s is {t_hi - t_lo:g} s long; {balls} artifacts fed "
            f"{feed_s:g} s apart need at least {need:g} s"
        )
    return t_lo, t_hi


def _context(
    trajectory, t_window, balls, current, goal, field, robot, height_ft, margin_ft, max_off, weights
):
    """The checked arguments of :func:`plan_moving_release` (its Raises)."""
    traj = instance_of(trajectory, Trajectory, "trajectory", "plan one with plan_path or a routine")
    robot = robot_or_default(traj.robot if robot is None else robot)
    shooter = robot.shooter
    field = field_or_default(field)
    goal = goal_or_default(goal, field)
    n = integer_in(balls, "balls", 1, MAX_BALLS)
    t_lo, t_hi = _window(t_window, traj.duration, n, shooter.feed_time_per_artifact_s)
    if current is not None:
        top = MAX_TICKS_FACTOR * shooter.max_flywheel_ticks_per_s
        current = in_range(current, "current_ticks_per_s", 0.0, top, "ticks/s")
    max_off = math.pi if max_off is None else in_range(max_off, "max_heading_offset_rad", 0.0, math.pi, "rad")
    weights = optional_instance(weights, ReleaseWeights, "weights") or ReleaseWeights()
    return _Context(
        traj,
        shooter,
        np.asarray(goal.aim_xy_in, dtype=float),
        height_or_default(height_ft, shooter),
        nonnegative_scalar(margin_ft, "margin_ft", max_abs=MAX_LENGTH_FT),
        n,
        shooter.feed_time_per_artifact_s,
        t_lo,
        t_hi,
        current,
        max_off,
        weights,
    )


def _plan(ctx: _Context) -> MovingReleasePlan:
    """Scan, solve, re-check and choose (module doc, "Solving and checking")."""
    starts = np.linspace(ctx.t_lo, ctx.last_start_s, SEEDS) if ctx.last_start_s > ctx.t_lo else [ctx.t_lo]
    seeds = sorted((_evaluate(ctx, float(t)) for t in starts), key=_Candidate.rank)
    best_seed, candidates = seeds[0], [seeds[0]]
    status, iterations = "not_run", 0
    solved = _nlp(ctx, best_seed) if len(best_seed.releases) == ctx.balls else None  # a start for each
    if solved is not None:
        t_r, headings, status, iterations = solved
        candidates.insert(0, _evaluate(ctx, t_r, headings))
    chosen = min(candidates, key=_Candidate.rank)
    if not chosen.feasible:
        k, first = chosen.failures[0]
        raise InfeasibleShotError(
            first.reason,
            f"no volley of {ctx.balls} in t_window ({ctx.t_lo:g}, {ctx.t_hi:g}) s passes every check; the "
            f"best, from t = {chosen.t_r:.4f} s, fails at artifact {k}: "
            + "; ".join(f"[{i}] {f.message}" for i, f in chosen.failures),
            first.amount,
        )
    first_ticks = chosen.releases[0].shot.ticks_per_s
    spin = (
        0.0
        if ctx.current is None
        else flywheel_spinup(ctx.current, first_ticks, shooter=ctx.shooter).duration_s
    )
    return MovingReleasePlan(
        chosen.releases,
        (ctx.t_lo, ctx.t_hi),
        chosen.objective,
        best_seed.objective if best_seed.feasible else math.nan,
        "nlp" if chosen is candidates[0] and len(candidates) == 2 else "seed",
        status,
        iterations,
        ctx.current,
        spin,
    )


def plan_moving_release(
    trajectory: Trajectory,
    t_window: tuple[float, float],
    *,
    balls: int = 1,
    current_ticks_per_s: float | None = None,
    goal: Goal | None = None,
    field: Field | None = None,
    robot: RobotParams | None = None,
    height_ft: float | None = None,
    margin_ft: float = DEFAULT_MARGIN_FT,
    max_heading_offset_rad: float | None = None,
    weights: ReleaseWeights | None = None,
) -> MovingReleasePlan:
    """When to fire a volley of ``balls`` artifacts within ``t_window`` of ``trajectory``, and each one's
    heading and flywheel speed, so that every artifact flies through the aim point (module doc).

    Args:
        trajectory: the leg's :class:`~basebot_plan.motion.Trajectory` (its motion is kept as planned).
        t_window: (t_lo, t_hi) on the trajectory's clock (s), 0 <= t_lo <= t_hi <= duration, at least
            (balls - 1) feed times long: every release falls inside it.
        balls: artifacts in the volley, an integer in [1, :data:`MAX_BALLS`], fed
            ``feed_time_per_artifact_s`` apart.
        current_ticks_per_s: the flywheel's speed before the volley (ticks/s, in [0, 10 x the maximum]);
            None drops the first artifact's spin term.
        goal, field: the goal aimed at (the field's red goal by default) and the field.
        robot: the shooter and its launcher offset; the trajectory's robot by default.
        height_ft: the aim height above the launcher (ft), within +-1e6; the shooter's by default.
        margin_ft: the required moving-frame margin (ft), in [0, 1e6].
        max_heading_offset_rad: the largest heading offset from the trajectory an artifact may need, in
            [0, pi] (rad); None: pi.
        weights: :class:`ReleaseWeights` (the defaults if None).

    Returns:
        A :class:`MovingReleasePlan`.

    Raises:
        ParameterError: a bad argument (named).
        InfeasibleShotError: no release time in the window passes every check; ``reason`` is the best
            candidate's first failure (``"not_below_launch_line"``, ``"flywheel_above_max"``,
            ``"flywheel_below_min"``, ``"no_solution"``, ``"heading_off_goal"``,
            ``"flywheel_accel_above_max"``).
        SolverError: casadi itself failed.
    """
    ctx = _context(
        trajectory,
        t_window,
        balls,
        current_ticks_per_s,
        goal,
        field,
        robot,
        height_ft,
        margin_ft,
        max_heading_offset_rad,
        weights,
    )
    return _plan(ctx)
