"""Time-optimal timing of a geometric path with toppra (docs/design.md §4 and §9).

toppra (TOPP-RA, reachability analysis) finds, on a grid s_0 < ... < s_K of the path, the fastest
path speeds s_dot_k such that every constraint of :mod:`.constraints` holds; between grid points the
path acceleration u = s_ddot is constant, so x = s_dot^2 is linear in s and

    t_{k+1} - t_k = 2 (s_{k+1} - s_k) / (s_dot_k + s_dot_{k+1}),
    u_k = (x_{k+1} - x_k) / (2 (s_{k+1} - s_k)).

:class:`PathSegment` is that profile composed with the path: pose q(s(t)), velocity q' s_dot,
acceleration q'' s_dot^2 + q' s_ddot (field frame).

The grid: spacing ``min(max_spacing_in, angle_step_rad / (|curvature| + |heading'|))``, so points are
dense where the direction of travel or the heading changes fast (like RoadRunner's 0.25 in /
0.1 rad sampling, but with a time-optimal solver on top), plus the waypoints (as a pair of points a
hair either side, because heading'' may jump there) and the ends of speed caps. Constraints hold only
at grid points, so after each solve every interval is checked at interior points with its own (u, x)
and the intervals where a limit slips by more than ``slip_tol`` are halved and the path solved again.

A limit linearised about a reference profile (:class:`~.constraints.LinearisedConstraint`, the wheel
voltage) is first drawn at the largest x the other limits allow at u = 0, then re-drawn at the solution
and solved again while a binding row overstates its quantity by more than 0.1 % (at most
``_MAX_RELINEARISATIONS`` times). Every linearisation is conservative, so each solution is feasible and
each re-linearisation can only speed the path up (docs/design.md §4).

The two passes of TOPP-RA run here (:func:`_solve`) over toppra's Seidel solver wrapper, as
``toppra.algorithm.TOPPRA`` runs them, without its per-stage Python overhead.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import numpy as np
from toppra.algorithm.algorithm import ParameterizationReturnCode
from toppra.solverwrapper.cy_seidel_solverwrapper import seidelWrapper

from .._checks import nonnegative_scalar, params_or_default, positive_scalar
from ..errors import InfeasiblePathError, ParameterError
from ..field import Field
from ..params import RobotParams
from .constraints import (
    X_UNBOUNDED,
    LinearRows,
    PathConstraint,
    SpeedCap,
    default_constraints,
    is_linearised,
    is_path_constraint,
    to_toppra_merged,
    worst_ratio,
)
from .field_check import require_clear
from .paths import GeometricPath, PathJet, Spline, make_path
from .trajectory import Trajectory

_KNOT_GAP_IN = 1e-4
_CHECK_POINTS = 7
_MAX_REFINEMENTS = 6
_SLIP_FAIL = 0.004
_MAX_RELINEARISATIONS = 3
_LINEARISATION_TOL = 1e-3
_MAX_GRID_POINTS = 20_000
_COUNT_ROUNDING = 1e-9  # a whole number of intervals is not rounded up by a rounding error in the count
_UNCONTROLLABLE = ParameterizationReturnCode.FailUncontrollable
_FORWARD_FAILED = ParameterizationReturnCode.ErrUnknown
_SMALL, _TINY, _MAX_FORWARD_TRIES = 1e-5, 1e-8, 10  # toppra.constants SMALL, TINY, MAX_TRIES


@dataclass(frozen=True)
class GridOptions:
    """How the toppra grid is chosen and checked.

    Attributes:
        max_spacing_in: largest grid spacing (in), in [0.05, 24].
        angle_step_rad: largest change of travel direction plus heading between grid points (rad),
            in [0.005, 1].
        min_points: fewest grid points on a path piece, an int in [2, 10000].
        slip_tol: a limit may be exceeded by this fraction between grid points before the interval
            is halved (0.002 = 0.2 %), in (0, 0.1].

    A piece's grid holds at most 20,000 points whatever the options (InfeasiblePathError beyond).
    """

    max_spacing_in: float = 1.5
    angle_step_rad: float = 0.05
    min_points: int = 30
    slip_tol: float = 2e-3

    def __post_init__(self) -> None:
        for name, low, high in (("max_spacing_in", 0.05, 24.0), ("angle_step_rad", 0.005, 1.0)):
            value = positive_scalar(getattr(self, name), name)
            if not low <= value <= high:
                raise ParameterError(f"{name} must be in [{low}, {high}], got {value}")
        if (
            isinstance(self.min_points, bool)
            or not isinstance(self.min_points, int)
            or not 2 <= self.min_points <= 10_000
        ):
            raise ParameterError(f"min_points must be an int in [2, 10000], got {self.min_points!r}")
        if not positive_scalar(self.slip_tol, "slip_tol") <= 0.1:
            raise ParameterError(f"slip_tol must be in (0, 0.1], got {self.slip_tol}")


@dataclass(frozen=True)
class PathSegment:
    """A piece of a path timed by toppra: constant path acceleration between grid points.

    Implements the trajectory ``Segment`` protocol (``duration``, ``sample_field``).

    Attributes:
        path: the geometric path.
        s_grid_in: (K,) grid points on the path (in), increasing; the piece is [s_grid[0], s_grid[-1]].
        sd_grid: (K,) path speed s_dot at the grid points (in/s when s is arc length), >= 0.
    """

    path: GeometricPath
    s_grid_in: np.ndarray
    sd_grid: np.ndarray

    @property
    def t_grid_s(self) -> np.ndarray:
        """(K,) time at each grid point (s), from 0."""
        dt = 2.0 * np.diff(self.s_grid_in) / (self.sd_grid[:-1] + self.sd_grid[1:])
        return np.concatenate([[0.0], np.cumsum(dt)])

    @property
    def sdd_grid(self) -> np.ndarray:
        """(K - 1,) path acceleration u_k on each interval: (x_{k+1} - x_k) / (2 (s_{k+1} - s_k))."""
        return 0.5 * np.diff(self.sd_grid**2) / np.diff(self.s_grid_in)

    @property
    def duration(self) -> float:
        """Time to run the piece (s)."""
        return float(self.t_grid_s[-1])

    def sample_path(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """s, s_dot, s_ddot at local times (N,) (clamped to [0, duration]), each (N,)."""
        t_grid = self.t_grid_s
        t = np.clip(np.asarray(t_s, dtype=float).reshape(-1), 0.0, t_grid[-1])
        k = np.clip(np.searchsorted(t_grid, t, side="right") - 1, 0, len(t_grid) - 2)
        tau = t - t_grid[k]
        u = self.sdd_grid[k]
        sd = self.sd_grid[k] + u * tau
        s = np.minimum(self.s_grid_in[k] + self.sd_grid[k] * tau + 0.5 * u * tau**2, self.s_grid_in[k + 1])
        return s, np.maximum(sd, 0.0), u

    def sample_field(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Local times (N,) -> pose_field, vel_field, acc_field (N, 3).

        q(s), q' s_dot and q'' s_dot^2 + q' s_ddot, field frame.
        """
        s, sd, sdd = self.sample_path(t_s)
        q, dq, ddq = self.path.derivatives(s)
        return q, dq * sd[:, None], ddq * (sd**2)[:, None] + dq * sdd[:, None]


def make_grid(
    path: GeometricPath,
    s_start: float,
    s_end: float,
    options: GridOptions,
    extra_points: Sequence[float] = (),
) -> np.ndarray:
    """Grid points (K,) on [s_start, s_end]: dense where curvature + heading' is large (module docstring)."""
    fine = np.linspace(s_start, s_end, max(64, int(2 * (s_end - s_start))))
    _, dq, ddq = path.derivatives(fine)
    speed = np.hypot(dq[:, 0], dq[:, 1])
    curvature = np.abs(dq[:, 0] * ddq[:, 1] - dq[:, 1] * ddq[:, 0]) / speed**3
    turning = curvature + np.abs(dq[:, 2])
    density = np.maximum(1.0 / options.max_spacing_in, turning / options.angle_step_rad)
    count = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]) * np.diff(fine))])
    n = max(options.min_points - 1, int(math.ceil(count[-1] - _COUNT_ROUNDING)))
    if n > _MAX_GRID_POINTS:
        raise InfeasiblePathError(
            f"the path between s = {s_start:.3f} and {s_end:.3f} in turns too much to time: it needs "
            f"{n} grid points (at most {_MAX_GRID_POINTS}); smooth it or use fewer waypoints",
            return_code="grid_too_large",
            s=s_start,
        )
    grid = np.interp(np.linspace(0.0, count[-1], n + 1), count, fine)
    knots = path.knots_s[
        (path.knots_s > s_start + 2 * _KNOT_GAP_IN) & (path.knots_s < s_end - 2 * _KNOT_GAP_IN)
    ]
    inner = [p for p in extra_points if s_start < p < s_end]
    grid = np.unique(
        np.concatenate([grid, knots - _KNOT_GAP_IN, knots + _KNOT_GAP_IN, inner, [s_start, s_end]])
    )
    keep = np.concatenate([[True], np.diff(grid) > 0.5 * _KNOT_GAP_IN])
    return grid[keep]


def _solve(
    constraints: Sequence[PathConstraint],
    jet: PathJet,
    sd_start: float,
    sd_end: float,
    rows: Sequence[LinearRows | None] | None = None,
) -> np.ndarray:
    """TOPP-RA's path speeds (K,) on the grid ``jet.s``; InfeasiblePathError with the return code and
    where if none.

    The two passes of ``toppra.algorithm.TOPPRA.compute_parameterization`` (toppra 0.6), driven here
    over toppra's Seidel solver wrapper: the backward pass gives each grid point's controllable set
    [x_lo, x_hi] from the end speed, the forward pass takes the largest u that stays controllable
    (shrinking x by 0.1 % up to 10 times where rounding makes a step infeasible, as toppra does). The
    same solver on the same rows; toppra's own driver spends most of its time in per-stage Python.
    Ending at rest, every x_lo is 0 (rest is feasible at every grid point) and is not solved for.
    ``rows``: the constraints' rows on ``jet.s`` where already computed (``None`` entries are computed).
    """
    grid = jet.s
    rows = rows or [None] * len(constraints)
    rows = [c.rows(jet) if r is None else r for c, r in zip(constraints, rows, strict=True)]
    wrapper = seidelWrapper(
        to_toppra_merged(constraints, jet, rows),
        _ToppraPathInterval(grid[0], grid[-1]),
        grid,
        solve_lp1d=True,
    )
    solve = wrapper.solve_stagewise_optim
    n = len(grid) - 1
    nan = math.nan
    x_lo, x_hi = [0.0] * (n + 1), [0.0] * (n + 1)
    x_lo[n] = x_hi[n] = sd_end**2
    up, down = np.array([1e-9, -1.0]), np.array([-1e-9, 1.0])
    for i in range(n - 1, -1, -1):
        lo, hi = x_lo[i + 1], x_hi[i + 1]
        top = solve(i, None, up, nan, nan, lo, hi)[1]
        bottom = solve(i, None, down, nan, nan, lo, hi)[1] if sd_end else 0.0
        if math.isnan(top) or math.isnan(bottom):
            raise InfeasiblePathError(
                f"toppra cannot time the path ({_UNCONTROLLABLE}): no controllable speed at s = "
                f"{grid[i]:.3f} in (pose {jet.q[i].round(3).tolist()}); the end speed may be too high or the "
                f"limits inconsistent",
                return_code=_UNCONTROLLABLE,
                s=float(grid[i]),
            )
        x_lo[i], x_hi[i] = max(bottom, 0.0), top
    xs = [0.0] * (n + 1)
    xs[0] = sd_start**2
    if not x_lo[0] - _SMALL <= xs[0] <= x_hi[0] + _SMALL:
        low, high = np.sqrt(np.maximum([x_lo[0], x_hi[0]], 0.0)) * float(np.hypot(*jet.dq[0, :2]))
        raise InfeasiblePathError(
            f"toppra cannot time the path ({_UNCONTROLLABLE}): the start speed is not controllable at s = "
            f"{grid[0]:.3f} in (it must lie between about {low:.3f} and {high:.3f} in/s there to reach the "
            f"end speed within the limits)",
            return_code=_UNCONTROLLABLE,
            s=float(grid[0]),
        )
    two_deltas = (2.0 * np.diff(grid)).tolist()
    objective = np.array([0.0, -1.0])  # the largest x_{i+1} = x_i + 2 delta_i u: minimise -(2 delta_i u + x)
    i, tries = 0, 0
    while i < n:
        lo, hi = x_lo[i + 1], x_hi[i + 1]
        objective[0] = -two_deltas[i]
        u = solve(i, None, objective, xs[i], xs[i], lo, hi)[0]
        if math.isnan(u):
            if tries == _MAX_FORWARD_TRIES:
                raise InfeasiblePathError(
                    f"toppra's forward pass failed ({_FORWARD_FAILED}) at s = {grid[i]:.3f} in",
                    return_code=_FORWARD_FAILED,
                    s=float(grid[i]),
                )
            xs[i] = max(xs[i] - _TINY, 0.999 * xs[i])
            tries += 1
            continue
        x_next = xs[i] + two_deltas[i] * u
        xs[i + 1] = min(hi, max(lo, x_next - _TINY, 0.9999 * x_next))
        i, tries = i + 1, 0
    return np.sqrt(np.maximum(xs, 0.0))


class _ToppraPathInterval:
    """The little of a toppra path the algorithm reads itself: its interval (our constraints use our path)."""

    def __init__(self, s_start: float, s_end: float):
        self.path_interval = np.array([s_start, s_end])
        self.dof = 3


def _linearised(
    constraints: Sequence[PathConstraint], jet: PathJet, x: np.ndarray
) -> tuple[PathConstraint, ...]:
    """``constraints`` with every :class:`~.constraints.LinearisedConstraint` drawn at the profile x (K,)
    on ``jet.s``."""
    return tuple(c.linearised_at(jet.s, x) if is_linearised(c) else c for c in constraints)


def _linearisation_gain(constraints: Sequence[PathConstraint], jet: PathJet, sd: np.ndarray) -> float:
    """The worst overstatement of a binding linearised row at the solution sd (K,) (fraction of the limit)."""
    x = sd**2
    u = 0.5 * np.diff(x) / np.diff(jet.s)
    u = np.append(u, u[-1])
    gains = [c.linearisation_error(jet, u, x) for c in constraints if is_linearised(c)]
    return max((float(np.max(g)) for g in gains), default=0.0)


def _solve_linearised(
    constraints: Sequence[PathConstraint], jet: PathJet, sd_start: float, sd_end: float
) -> tuple[np.ndarray, tuple[PathConstraint, ...]]:
    """Solve on the grid ``jet.s`` with the linearised limits drawn first at the largest x the other
    limits allow at u = 0 (the speed limits and caps, traction in curves), then re-drawn at the solution
    (module docstring); the speeds (K,) and the constraints last used."""
    rows = [None if is_linearised(c) else c.rows(jet) for c in constraints]
    reference = np.full(len(jet.s), X_UNBOUNDED)
    for r in rows:
        if r is not None:
            reference = np.minimum(reference, r.x_upper_bound())
    constraints = _linearised(constraints, jet, reference)
    sd = _solve(constraints, jet, sd_start, sd_end, rows)
    for _ in range(_MAX_RELINEARISATIONS):
        if _linearisation_gain(constraints, jet, sd) <= _LINEARISATION_TOL:
            break
        constraints = _linearised(constraints, jet, sd**2)
        sd = _solve(constraints, jet, sd_start, sd_end, rows)
    return sd, constraints


def _slip(
    path: GeometricPath, constraints: Sequence[PathConstraint], grid: np.ndarray, sd: np.ndarray
) -> np.ndarray:
    """Worst ratio to any limit on each interval (K - 1,) past its start, at its constant u and linear x."""
    x = sd**2
    u = 0.5 * np.diff(x) / np.diff(grid)
    frac = np.linspace(0.0, 1.0, _CHECK_POINTS + 1)[1:]
    s = grid[:-1, None] + np.diff(grid)[:, None] * frac[None, :]
    xs = x[:-1, None] + 2.0 * u[:, None] * (s - grid[:-1, None])
    ratio = worst_ratio(constraints, path.jet(s.reshape(-1)), np.repeat(u, frac.size), xs.reshape(-1))
    return ratio.reshape(s.shape).max(axis=1)


def time_piece(
    path: GeometricPath,
    constraints: Sequence[PathConstraint],
    s_start: float,
    s_end: float,
    *,
    sd_start: float = 0.0,
    sd_end: float = 0.0,
    options: GridOptions | None = None,
    grid: np.ndarray | None = None,
) -> PathSegment:
    """Time the path between s_start and s_end (no break inside) with toppra; refine where limits slip.

    Linearised limits (:class:`~.constraints.LinearisedConstraint`) are drawn at the largest x the
    other limits allow at u = 0 first and re-linearised at the solution (module docstring); the refined
    grids keep the last linearisation.

    Args:
        path: the geometric path.
        constraints: the limits (see :func:`~basebot_plan.motion.constraints.default_constraints`).
        s_start, s_end: the piece of the path (in).
        sd_start, sd_end: path speed s_dot at the ends (0 = at rest).
        options: grid choice and slip tolerance (defaults of :class:`GridOptions`).
        grid: use these grid points (K,) instead of choosing them (no refinement then).

    Raises:
        InfeasiblePathError: toppra finds no parameterisation (with its return code and s), or a limit
            still slips by more than 0.4 % between grid points after the refinements
            (``return_code="limit_slip"``).
    """
    options = options or GridOptions()
    fixed = grid is not None
    if grid is None:
        caps = [p for c in constraints if isinstance(c, SpeedCap) for p in (c.s_start_in, c.s_end_in)]
        grid = make_grid(path, s_start, s_end, options, caps)
    sd, constraints = _solve_linearised(constraints, path.jet(grid), sd_start, sd_end)
    slip = np.zeros(1) if fixed else _slip(path, constraints, grid, sd)
    for _ in range(0 if fixed else _MAX_REFINEMENTS):
        bad = np.flatnonzero(slip > 1.0 + options.slip_tol)
        if bad.size == 0:
            break
        grid = np.sort(np.concatenate([grid, 0.5 * (grid[bad] + grid[bad + 1])]))
        sd = _solve(constraints, path.jet(grid), sd_start, sd_end)
        slip = _slip(path, constraints, grid, sd)
    if not fixed and np.max(slip) > 1.0 + _SLIP_FAIL:
        k = int(np.argmax(slip))
        raise InfeasiblePathError(
            f"a limit slips by {100 * (slip[k] - 1):.2f} % between toppra's grid points near s = "
            f"{grid[k]:.3f} in even after {_MAX_REFINEMENTS} refinements; smooth the path there",
            return_code="limit_slip",
            s=float(grid[k]),
        )
    if np.any((sd[:-1] + sd[1:]) <= 0.0):
        k = int(np.flatnonzero((sd[:-1] + sd[1:]) <= 0.0)[0])
        raise InfeasiblePathError(
            f"toppra stalls (path speed 0) between s = {grid[k]:.3f} and {grid[k + 1]:.3f} in",
            s=float(grid[k]),
        )
    return PathSegment(path, grid, sd)


def time_path(
    path: GeometricPath,
    constraints: Sequence[PathConstraint] | None = None,
    *,
    robot: RobotParams | None = None,
    start_speed_in_per_s: float = 0.0,
    end_speed_in_per_s: float = 0.0,
    options: GridOptions | None = None,
) -> tuple[PathSegment, ...]:
    """Time a whole path: one :class:`PathSegment` per piece between breaks (stopping at each break).

    Args:
        path: the geometric path (:func:`~.paths.make_path`).
        constraints: the limits, any iterable of :class:`~.constraints.PathConstraint`
            (:func:`~.constraints.default_constraints` for ``robot`` by default).
        robot: the robot for the default constraints.
        start_speed_in_per_s, end_speed_in_per_s: translational speed along the path at its ends
            (0 = rest; non-zero to chain paths). With a break in the path the robot stops there anyway.
        options: grid choice (:class:`GridOptions`).

    Raises:
        ParameterError: ``path`` is not a GeometricPath, a constraint is not a PathConstraint, or
            ``options`` is not GridOptions.
        InfeasiblePathError: see :func:`time_piece`.
    """
    if not isinstance(path, GeometricPath):
        raise ParameterError(f"path must be a GeometricPath (make_path), got {type(path).__name__}")
    if options is not None and not isinstance(options, GridOptions):
        raise ParameterError(f"options must be GridOptions or None, got {type(options).__name__}")
    if constraints is None:
        constraints = default_constraints(params_or_default(robot, RobotParams, "robot"))
    else:
        constraints = _items(constraints, "constraints", "PathConstraint", is_path_constraint)
    v_start = nonnegative_scalar(start_speed_in_per_s, "start_speed_in_per_s")
    v_end = nonnegative_scalar(end_speed_in_per_s, "end_speed_in_per_s")
    ends = [0.0, *path.breaks_s, path.length_in]
    speeds = np.hypot(*path.translation(np.array([0.0, path.length_in]), 1).T)
    pieces = []
    for i in range(len(ends) - 1):
        sd_start = v_start / speeds[0] if i == 0 else 0.0
        sd_end = v_end / speeds[1] if i == len(ends) - 2 else 0.0
        pieces.append(
            time_piece(
                path, constraints, ends[i], ends[i + 1], sd_start=sd_start, sd_end=sd_end, options=options
            )
        )
    return tuple(pieces)


def _items(
    items: object, name: str, kind: str, accept: Callable[[object], bool]
) -> tuple[PathConstraint, ...]:
    """``items`` (any iterable, not a single constraint) as a tuple, each ``accept``-ed (a ``kind``)."""
    if is_path_constraint(items) or isinstance(items, (str, bytes)) or not isinstance(items, Iterable):
        raise ParameterError(f"{name} must be an iterable of {kind} (a list, even for one), got {items!r}")
    out = tuple(items)
    for i, item in enumerate(out):
        if not accept(item):
            raise ParameterError(f"{name}[{i}] must be a {kind}, got {item!r}")
    return out


def plan_path(
    waypoints: np.ndarray,
    *,
    heading: object = Spline(),
    robot: RobotParams | None = None,
    start_speed_in_per_s: float = 0.0,
    end_speed_in_per_s: float = 0.0,
    speed_caps: Iterable[SpeedCap] = (),
    extra_constraints: Iterable[PathConstraint] = (),
    start_tangent_rad: float | None = None,
    end_tangent_rad: float | None = None,
    tangents_rad: Sequence[float | None] | None = None,
    options: GridOptions | None = None,
    field: Field | None = None,
) -> Trajectory:
    """The time-optimal trajectory through ``waypoints`` within the drive's limits.

    Args:
        waypoints: (N, 3) ``[x_in, y_in, heading_rad]``, N >= 2 (see :func:`~.paths.make_path`).
        heading: heading mode(s): one for all segments or one per segment; by default a C2 spline
            through the waypoints' headings.
        robot: the robot (drive geometry and limits); the reference's tuned BaseBot by default.
        start_speed_in_per_s, end_speed_in_per_s: speed along the path at the ends (0 = rest).
        speed_caps: :class:`~.constraints.SpeedCap` stretches (slow while intaking), any iterable.
        extra_constraints: more limits (any iterable of :class:`~.constraints.PathConstraint`), e.g.
            :class:`~.constraints.WheelAccel`, :class:`~.constraints.LateralAccel`. The defaults
            (:func:`~.constraints.default_constraints`: the reference's limits, every wheel's
            feedforward voltage and traction) always apply.
        start_tangent_rad, end_tangent_rad: direction of travel at the ends (natural spline ends if None).
        tangents_rad: direction of travel at every waypoint (``None`` entries: automatic); see
            :func:`~.paths.make_path`.
        options: toppra grid choice (:class:`GridOptions`).
        field: check the robot's footprint against this field's walls and keep-outs
            (:func:`~.field_check.field_collisions`); ``None``: no field check.

    Returns:
        A :class:`~.trajectory.Trajectory` of one :class:`PathSegment` per piece between path breaks.

    Raises:
        ParameterError, InfeasiblePathError: see :func:`~.paths.make_path` and :func:`time_piece`;
            InfeasiblePathError also when the footprint hits the field (obstacle, time, pose, depth).
    """
    robot = params_or_default(robot, RobotParams, "robot")
    caps = _items(speed_caps, "speed_caps", "SpeedCap", lambda c: isinstance(c, SpeedCap))
    extra = _items(extra_constraints, "extra_constraints", "PathConstraint", is_path_constraint)
    path = make_path(
        waypoints,
        heading=heading,
        start_tangent_rad=start_tangent_rad,
        end_tangent_rad=end_tangent_rad,
        tangents_rad=tangents_rad,
    )
    constraints = (*default_constraints(robot), *caps, *extra)
    pieces = time_path(
        path,
        constraints,
        start_speed_in_per_s=start_speed_in_per_s,
        end_speed_in_per_s=end_speed_in_per_s,
        options=options,
    )
    return require_clear(Trajectory(pieces, robot), field, "the path")
