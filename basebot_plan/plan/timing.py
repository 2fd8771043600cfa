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
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import toppra.algorithm as toppra_algorithm

from .._checks import nonnegative_scalar, positive_scalar
from ..errors import InfeasiblePathError, ParameterError
from ..params import RobotParams
from .constraints import PathConstraint, SpeedCap, default_constraints, to_toppra, worst_ratio
from .paths import GeometricPath, Spline, make_path
from .trajectory import Trajectory

_KNOT_GAP_IN = 1e-4
_CHECK_POINTS = 7
_MAX_REFINEMENTS = 6
_SLIP_FAIL = 0.004


@dataclass(frozen=True)
class GridOptions:
    """How the toppra grid is chosen and checked.

    Attributes:
        max_spacing_in: largest grid spacing (in).
        angle_step_rad: largest change of travel direction plus heading between grid points (rad).
        min_points: fewest grid points on a path piece.
        slip_tol: a limit may be exceeded by this fraction between grid points before the interval
            is halved (0.002 = 0.2 %).
    """

    max_spacing_in: float = 1.5
    angle_step_rad: float = 0.05
    min_points: int = 30
    slip_tol: float = 2e-3

    def __post_init__(self) -> None:
        positive_scalar(self.max_spacing_in, "max_spacing_in")
        positive_scalar(self.angle_step_rad, "angle_step_rad")
        if isinstance(self.min_points, bool) or not isinstance(self.min_points, int) or self.min_points < 2:
            raise ParameterError(f"min_points must be an int >= 2, got {self.min_points!r}")
        positive_scalar(self.slip_tol, "slip_tol")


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
    n = max(options.min_points - 1, int(math.ceil(count[-1])))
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
    path: GeometricPath,
    constraints: Sequence[PathConstraint],
    grid: np.ndarray,
    sd_start: float,
    sd_end: float,
) -> np.ndarray:
    """toppra's path speeds (K,) on ``grid``; InfeasiblePathError with the return code and where if none."""
    toppra_path = _ToppraPathInterval(grid[0], grid[-1])
    jet = path.jet(grid)
    instance = toppra_algorithm.TOPPRA(
        [to_toppra(c, jet) for c in constraints], toppra_path, gridpoints=grid, solver_wrapper="seidel"
    )
    _, sd, _, controllable = instance.compute_parameterization(sd_start, sd_end, return_data=True)
    code = instance.problem_data.return_code
    if sd is not None and np.all(np.isfinite(sd)):
        return np.maximum(np.asarray(sd, dtype=float), 0.0)
    if np.isnan(controllable).any():
        k = int(np.flatnonzero(np.isnan(controllable).any(axis=1)).max())
        raise InfeasiblePathError(
            f"toppra cannot time the path ({code}): no controllable speed at s = {grid[k]:.3f} in "
            f"(pose {path.eval(grid[k : k + 1])[0].round(3).tolist()}); the end speed may be too high or "
            f"the limits inconsistent",
            return_code=code,
            s=float(grid[k]),
        )
    if sd is None:
        top = math.sqrt(max(controllable[0, 1], 0.0)) * float(np.hypot(*path.deriv(grid[:1], 1)[0, :2]))
        raise InfeasiblePathError(
            f"toppra cannot time the path ({code}): the start speed is not controllable at s = "
            f"{grid[0]:.3f} in (at most about {top:.3f} in/s there)",
            return_code=code,
            s=float(grid[0]),
        )
    k = int(np.flatnonzero(~np.isfinite(sd))[0])
    raise InfeasiblePathError(
        f"toppra's forward pass failed ({code}) at s = {grid[k]:.3f} in", return_code=code, s=float(grid[k])
    )


class _ToppraPathInterval:
    """The little of a toppra path the algorithm reads itself: its interval (our constraints use our path)."""

    def __init__(self, s_start: float, s_end: float):
        self.path_interval = np.array([s_start, s_end])
        self.dof = 3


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

    Args:
        path: the geometric path.
        constraints: the limits (see :func:`~basebot_plan.plan.constraints.default_constraints`).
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
    sd = _solve(path, constraints, grid, sd_start, sd_end)
    slip = np.zeros(1) if fixed else _slip(path, constraints, grid, sd)
    for _ in range(0 if fixed else _MAX_REFINEMENTS):
        bad = np.flatnonzero(slip > 1.0 + options.slip_tol)
        if bad.size == 0:
            break
        grid = np.sort(np.concatenate([grid, 0.5 * (grid[bad] + grid[bad + 1])]))
        sd = _solve(path, constraints, grid, sd_start, sd_end)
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
        path: the geometric path.
        constraints: the limits (the four of reference §4.5 for ``robot`` by default).
        robot: the robot for the default constraints.
        start_speed_in_per_s, end_speed_in_per_s: translational speed along the path at its ends
            (0 = rest; non-zero to chain paths). With a break in the path the robot stops there anyway.
        options: grid choice (:class:`GridOptions`).
    """
    constraints = tuple(constraints) if constraints is not None else default_constraints(robot)
    v_start = nonnegative_scalar(start_speed_in_per_s, "start_speed_in_per_s")
    v_end = nonnegative_scalar(end_speed_in_per_s, "end_speed_in_per_s")
    ends = [0.0, *path.breaks_s, path.length_in]
    speeds = np.hypot(*path.deriv(np.array([0.0, path.length_in]), 1)[:, :2].T)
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


def plan_path(
    waypoints: np.ndarray,
    *,
    heading: object = Spline(),
    robot: RobotParams | None = None,
    start_speed_in_per_s: float = 0.0,
    end_speed_in_per_s: float = 0.0,
    speed_caps: Sequence[SpeedCap] = (),
    extra_constraints: Sequence[PathConstraint] = (),
    start_tangent_rad: float | None = None,
    end_tangent_rad: float | None = None,
    tangents_rad: Sequence[float | None] | None = None,
    options: GridOptions | None = None,
) -> Trajectory:
    """The time-optimal trajectory through ``waypoints`` within the drive's limits.

    Args:
        waypoints: (N, 3) ``[x_in, y_in, heading_rad]``, N >= 2 (see :func:`~.paths.make_path`).
        heading: heading mode(s): one for all segments or one per segment; by default a C2 spline
            through the waypoints' headings.
        robot: the robot (drive geometry and limits); the reference's tuned BaseBot by default.
        start_speed_in_per_s, end_speed_in_per_s: speed along the path at the ends (0 = rest).
        speed_caps: :class:`~.constraints.SpeedCap` stretches (slow while intaking).
        extra_constraints: more limits, e.g. :class:`~.constraints.WheelAccel`,
            :class:`~.constraints.LateralAccel`.
        start_tangent_rad, end_tangent_rad: direction of travel at the ends (natural spline ends if None).
        tangents_rad: direction of travel at every waypoint (``None`` entries: automatic); see
            :func:`~.paths.make_path`.
        options: toppra grid choice (:class:`GridOptions`).

    Returns:
        A :class:`~.trajectory.Trajectory` of one :class:`PathSegment` per piece between path breaks.

    Raises:
        ParameterError, InfeasiblePathError: see :func:`~.paths.make_path` and :func:`time_piece`.
    """
    robot = robot or RobotParams()
    path = make_path(
        waypoints,
        heading=heading,
        start_tangent_rad=start_tangent_rad,
        end_tangent_rad=end_tangent_rad,
        tangents_rad=tangents_rad,
    )
    for i, cap in enumerate(speed_caps):
        if not isinstance(cap, SpeedCap):
            raise ParameterError(f"speed_caps[{i}] must be a SpeedCap, got {cap!r}")
    constraints = (*default_constraints(robot), *speed_caps, *extra_constraints)
    pieces = time_path(
        path,
        constraints,
        start_speed_in_per_s=start_speed_in_per_s,
        end_speed_in_per_s=end_speed_in_per_s,
        options=options,
    )
    return Trajectory(pieces, robot)
