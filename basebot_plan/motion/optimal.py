"""Minimum-time free paths: one casadi NLP chooses the path, the heading and the timing (docs/design.md §12).

toppra (docs/design.md §4) is time-optimal on a path whose shape and heading are fixed. Here the shape
and the heading profile are decision variables too.

**Transcription: piecewise-constant acceleration (multiple shooting, integrated exactly).** The state
at knot k is ``X_k = (x, y, theta, vx, vy, omega)`` in the field frame (heading continuous), the control
on interval k is the field acceleration ``U_k = (ax, ay, alpha)``, constant on the interval. Leg l
(waypoint l to waypoint l + 1) has ``N_l`` intervals of equal length ``dt_l = T_l / N_l``, and its time
``T_l`` is free. Between knots the motion is exactly::

    q(t_k + tau) = q_k + v_k tau + U_k tau^2 / 2,     v(t_k + tau) = v_k + U_k tau,    0 <= tau <= dt_l

and the knots are joined by that formula (the shooting constraints). :class:`OptimalSegment` samples
the solution with the same formula, so what is checked is what was optimised. The objective is
``sum_l T_l`` plus a small penalty on control changes (``SMOOTHING_WEIGHT``, ASSUMPTION) that makes
singular arcs (cruising, where many controls are optimal) unique.

**Limits** (reference §4.5 and the two of docs/design.md §4 "Drivable by construction"), with B(theta)
the field-to-robot rotation and M the 4 x 3 matrix of eq. 38 (w and the lateral multiplier m):

- wheel speeds ``|M B(theta) v| <= v_max`` at every knot and at every interval's midpoint;
- the acceleration along the motion ``a_t = U_k . v / |v|`` in ``[a_min, a_max]``. Within an interval
  v is affine in t, so ``|v(t)|`` is convex and ``a_t = d|v|/dt`` is non-decreasing: its largest value
  is at the interval's end and its smallest at its start. The two rows
  ``U_k . v_{k+1} <= a_max sqrt(|v_{k+1}|^2 + eps^2)`` and ``U_k . v_k >= a_min sqrt(|v_k|^2 + eps^2)``
  therefore bound it everywhere between the knots, and they stay smooth at rest (eps = 0.001 in/s):
  from rest, ``v_1 = U_0 dt`` makes the first row ``|U_0| <= a_max`` (docs/design.md §12's lesson: a
  bound on v.a at the knots alone leaves the first interval's acceleration free);
- ``|omega| <= omega_max`` at the knots (omega is affine between them, so exact) and
  ``|alpha| <= alpha_max`` on every control (exact);
- traction ``|(ax, ay)| <= mu g`` on every control (exact: the field acceleration is constant);
- each wheel's feedforward voltage (eq. 28-30) ``|kS sign(v_i) + kV' v_i + kA' a_i| <= P``,
  ``P = (1 - margin) V_nominal``, written ``|kV' v_i + kA' a_i| <= P - kS``: exact on the motoring
  side; on the braking side it charges kS against the robot, which binds only where a wheel's
  deceleration alone would ask for P - kS (574 in/s^2 for the tuned robot, beyond what traction allows). Wheel
  speeds ``v = M B v_field`` and accelerations ``a = M (B U + omega (v_y, -v_x, 0))``
  (docs/design.md §6), at each interval's start, midpoint and end with that interval's control;
- the footprint (the robot file's rectangle, rotated with the heading) inside the walls at every knot
  but pinned ones, and outside every keep-out of the field (the goal bases) and every circle obstacle
  (other robots, :class:`~basebot_plan.footprint.KeepOut`): per obstacle and interval, a separating
  direction ``n`` (``|n| <= 1``) and offset ``b`` with ``n . c_j - b >= margin`` for the footprint's
  corners at both ends of the interval and ``n . v - b <= 0`` for the polygon's vertices (a circle:
  ``n . (c_j - o) >= r + margin``), the technique of the shot planner (docs/design.md §5). Keep-outs
  the guess never comes within ``OBSTACLE_RANGE_IN`` of are left out (and put back in if an answer
  enters one).

Between knots, wheel speeds, voltages and the footprint can still slip a little: the answer is
sampled by the independent :func:`~basebot_plan.motion.validation.validate` (1 ms, with the field) and by
a circle-clearance check, and each limit that slipped has its bound tightened by the violation ratio
(each collision: its margin grown by the depth) and the problem solved again from the last answer,
at most ``MAX_REFINEMENTS`` times. If that does not make it hold (or a margin would pass
``MAX_MARGIN_IN``), the problem is rebuilt with twice as many knots and the same is tried once more; if
it still fails, the result falls back to ``plan_path``'s trajectory and says so
(``OptimalResult.optimized`` is False, ``refinements`` says what slipped where).

**Boundary conditions and pass-throughs.** The first and last waypoints are exact poses with the given
field velocities (rest by default). Each interior waypoint is a pass-through: by default its position,
heading free (:class:`PassPoint` with radius 0); or :class:`PassPose` (pose pinned), :class:`PassPoint`
(within r of a point; heading free or within a range), :class:`PassRegion` (a convex polygon, optionally
facing a point at a distance in a range: :func:`shot_region` gives the shot planner's conditions for
a launch zone, facing the goal's aim point at a feasible shot distance, eq. 9-10). Any of them may
require the robot to stop there (``stop``).

**Initial guess** ``plan_path`` on the same waypoints (``heading`` is its heading mode; stopped at every
pass-through that asks for a stop), sampled at the knots, with each leg's time the time plan_path takes
between the waypoints. Where that guess meets every pass-through, the answer is accepted only if it is
no slower (else the guess is returned). Where plan_path cannot plan the waypoints at all (a start
velocity its spline cannot follow), straight rest-to-rest legs stand in and there is no fallback.

**Warm starts** (``warm_start=``, a previous :class:`OptimalResult`): when the structure is the same
(robot, knots per leg, pass-through kinds, obstacles, walls), its built problem is reused; when every
boundary state has moved less than ``WARM_START_RANGE`` (a re-plan), the previous answer, shifted onto
the new ends, and its multipliers start IPOPT (warm-start options, barrier parameter 1e-6); otherwise
plan_path's guess does. A warm solve that fails is solved again from plan_path's guess.

**Solving.** SX symbols throughout (docs/design.md §9: MX with trigonometry in every row is many times
slower), IPOPT (MUMPS) with the exact Hessian, printing off. A problem is built once per structure
(:class:`OptimalPlanner`: robot, field, knots per leg, pass-through kinds, obstacles) and solved with
parameters; the result holds its planner so re-planning does not rebuild. IPOPT's infeasibility
statuses become :class:`~basebot_plan.errors.InfeasiblePathError` naming the row that is violated
most at the last iterate; other failures :class:`~basebot_plan.errors.SolverError` with IPOPT's status.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace

import casadi as ca
import numpy as np

from .._checks import (
    MAX_POSITION_IN,
    finite_array,
    finite_scalar,
    instance_of,
    integer_in,
    nonnegative_scalar,
    optional_instance,
    params_or_default,
    pose_vector,
    single_vector,
)
from ..errors import InfeasiblePathError, ParameterError, SolverError
from ..field import ConvexPolygon, Field
from ..footprint import (
    CONTACT_TOL_IN,
    CORNER_SIGNS,
    KeepOut,
    circle_depths_in,
    field_walls_in,
    keep_outs,
    polygon_depths_in,
    wall_depths_in,
)
from ..geometry import rotate_cos_sin, turn_offset, wrap_angle
from ..params import RobotParams
from ..robot.kinematics import MecanumKinematics
from .field_check import FieldCollision
from .paths import FIELD_HALF_SIZE_IN, Spline
from .timing import plan_path
from .trajectory import Trajectory, robot_twist, twist_components
from .validation import LimitCheck, ValidationReport, validate

DEFAULT_KNOT_DT_S = 0.06
"""Target knot spacing (s) when ``knots`` is not given: about 50 intervals for a 3 s leg."""
KNOTS_RANGE = (4, 600)
"""Total intervals ``knots`` may ask for."""
MIN_KNOTS_PER_LEG = 4
"""Fewest intervals on one leg."""
MAX_REFINEMENTS = 4
"""Most re-solves with tightened bounds after a failed validation."""
SMOOTHING_WEIGHT = 1e-5
"""ASSUMPTION: weight (s) of the squared control change per interval, each axis scaled by its limit
(a_max, alpha_max): small enough to cost well under a millisecond, large enough to make cruising unique."""
OBSTACLE_MARGIN_IN = 0.25
"""ASSUMPTION: clearance (in) kept at the knots between the footprint and every obstacle, for the
motion between knots."""
MAX_MARGIN_IN = 3.0
"""Largest obstacle or wall margin (in) refinement may grow to before it gives up."""
WALL_MARGIN_IN = 1e-3
"""Clearance (in) kept from the walls at free knots (between them the motion may come a little closer)."""
OBSTACLE_RANGE_IN = 36.0
"""An obstacle the guess's footprint never comes within this distance (in) of is left out."""
WARM_START_RANGE = (12.0, 0.5, 12.0, 1.0)
"""How far (in, rad, in/s, rad/s) each boundary position, heading, velocity and angular velocity may
move for a warm start to begin from the previous answer (shifted onto the new ends) rather than from
plan_path's guess (the built problem is reused either way)."""
SPEED_EPS_IN_PER_S = 1e-3
"""Smoothing of |v| at rest in the tangential-acceleration rows (in/s): the bound relaxes by a factor
sqrt(1 + eps^2 / |v|^2), 6e-8 at 3 in/s (a knot from rest is about a_max dt = 3 in/s)."""

_STATE = 6  # x, y, theta, vx, vy, omega
_CONTROL = 3  # ax, ay, alpha
_IPOPT_OPTIONS = {
    "ipopt.print_level": 0,
    "print_time": False,
    "ipopt.sb": "yes",
    "ipopt.tol": 1e-8,
    "ipopt.constr_viol_tol": 1e-9,
    "ipopt.max_iter": 1000,
    "ipopt.mu_strategy": "adaptive",
}
_WARM_OPTIONS = {
    **_IPOPT_OPTIONS,
    "ipopt.warm_start_init_point": "yes",
    "ipopt.warm_start_bound_push": 1e-9,
    "ipopt.warm_start_slack_bound_push": 1e-9,
    "ipopt.warm_start_mult_bound_push": 1e-9,
    "ipopt.mu_init": 1e-6,
}
_SUCCESS = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
_INFEASIBLE = ("Infeasible_Problem_Detected", "Local_Infeasibility")


# --- pass-through conditions ---------------------------------------------------------------------


@dataclass(frozen=True)
class PassPose:
    """Pass through a pose exactly: position and heading pinned.

    Attributes:
        pose_field: (3,) ``[x_in, y_in, heading_rad]``; the heading is met on the guess's branch
            (whole turns added).
        stop: come to rest there (a shot, an intake).
    """

    pose_field: tuple[float, float, float]
    stop: bool = False

    def __post_init__(self) -> None:
        pose = pose_vector(self.pose_field, "PassPose.pose_field")
        object.__setattr__(self, "pose_field", tuple(float(v) for v in pose))
        instance_of(self.stop, bool, "PassPose.stop")


@dataclass(frozen=True)
class PassPoint:
    """Pass within ``radius_in`` of a point, the heading free or within a range.

    Attributes:
        point_in: (2,) ``[x_in, y_in]``.
        radius_in: the tolerance (in), >= 0; 0 passes through the point exactly.
        heading_rad: the heading to keep near (on the guess's branch), or None (free).
        heading_tol_rad: with ``heading_rad``: the heading stays within ``heading_rad +- heading_tol_rad``.
        stop: come to rest there.
    """

    point_in: tuple[float, float]
    radius_in: float = 0.0
    heading_rad: float | None = None
    heading_tol_rad: float = 0.0
    stop: bool = False

    def __post_init__(self) -> None:
        point = single_vector(self.point_in, "PassPoint.point_in", 2, max_abs=MAX_POSITION_IN)
        object.__setattr__(self, "point_in", (float(point[0]), float(point[1])))
        nonnegative_scalar(self.radius_in, "PassPoint.radius_in", max_abs=MAX_POSITION_IN)
        if self.heading_rad is not None:
            finite_scalar(self.heading_rad, "PassPoint.heading_rad", max_abs=1e3)
        nonnegative_scalar(self.heading_tol_rad, "PassPoint.heading_tol_rad", max_abs=math.pi)
        instance_of(self.stop, bool, "PassPoint.stop")


@dataclass(frozen=True)
class PassRegion:
    """Pass with the robot's centre anywhere in a convex polygon, optionally facing a point.

    Attributes:
        polygon: the region (a :class:`~basebot_plan.field.ConvexPolygon`, e.g. a launch zone's).
        face_in: (2,) a point the heading must face there (the goal's aim point), or None (free).
        heading_tol_rad: with ``face_in``: the largest angle between the heading and the bearing to it.
        distance_range_in: with ``face_in``: ``(lo, hi)`` distance to it (in), or None (any).
        stop: come to rest there (a shot).
    """

    polygon: ConvexPolygon
    face_in: tuple[float, float] | None = None
    heading_tol_rad: float = 0.0
    distance_range_in: tuple[float, float] | None = None
    stop: bool = False

    def __post_init__(self) -> None:
        instance_of(self.polygon, ConvexPolygon, "PassRegion.polygon")
        if self.face_in is not None:
            point = single_vector(self.face_in, "PassRegion.face_in", 2, max_abs=MAX_POSITION_IN)
            object.__setattr__(self, "face_in", (float(point[0]), float(point[1])))
        nonnegative_scalar(self.heading_tol_rad, "PassRegion.heading_tol_rad", max_abs=0.5 * math.pi)
        if self.distance_range_in is not None:
            if self.face_in is None:
                raise ParameterError(
                    "PassRegion.distance_range_in needs face_in (the point it is measured to)"
                )
            lo, hi = finite_array(
                self.distance_range_in, "PassRegion.distance_range_in", max_abs=MAX_POSITION_IN
            )
            if not 0.0 < lo <= hi:
                raise ParameterError(
                    "PassRegion.distance_range_in must be (lo, hi) with 0 < lo <= hi, got "
                    f"{self.distance_range_in}"
                )
            object.__setattr__(self, "distance_range_in", (float(lo), float(hi)))
        instance_of(self.stop, bool, "PassRegion.stop")


PassThrough = PassPose | PassPoint | PassRegion


# --- the segment -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class OptimalSegment:
    """The optimiser's answer as a trajectory segment: constant field acceleration between knots.

    Implements the trajectory ``Segment`` protocol. On interval k (``t_k <= t < t_{k+1}``, the last one
    closed) with ``tau = t - t_k``: pose ``q_k + v_k tau + u_k tau^2 / 2``, velocity ``v_k + u_k tau``,
    acceleration ``u_k``, exactly the scheme the problem was transcribed with. The knot states are
    integrated from the first one with the controls, so the motion is C1 everywhere.

    Attributes:
        t_knots_s: (K,) knot times from 0, increasing.
        pose_knots: (K, 3) ``[x_in, y_in, heading_rad]`` at the knots.
        vel_knots: (K, 3) field velocities at the knots.
        controls: (K - 1, 3) field accelerations ``[in/s^2, in/s^2, rad/s^2]`` on each interval.
    """

    t_knots_s: np.ndarray
    pose_knots: np.ndarray
    vel_knots: np.ndarray
    controls: np.ndarray

    @classmethod
    def integrate(
        cls, start_pose: np.ndarray, start_vel: np.ndarray, dt_s: np.ndarray, controls: np.ndarray
    ) -> OptimalSegment:
        """The segment that starts at a state and follows the controls, integrated exactly.

        Args:
            start_pose: (3,) ``[x_in, y_in, heading_rad]`` at t = 0.
            start_vel: (3,) field velocity at t = 0.
            dt_s: (K - 1,) interval lengths (s), > 0.
            controls: (K - 1, 3) field accelerations on the intervals.

        Returns:
            The :class:`OptimalSegment` (unchecked: the optimiser's own output).
        """
        dt = dt_s[:, None]
        vel = start_vel + np.concatenate([np.zeros((1, 3)), np.cumsum(controls * dt, axis=0)])
        steps = vel[:-1] * dt + 0.5 * controls * dt * dt
        pose = start_pose + np.concatenate([np.zeros((1, 3)), np.cumsum(steps, axis=0)])
        return cls(np.concatenate([[0.0], np.cumsum(dt_s)]), pose, vel, controls)

    @property
    def duration(self) -> float:
        return float(self.t_knots_s[-1])

    def sample_field(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Local times (N,) in [0, duration] -> pose_field, vel_field, acc_field, each (N, 3)."""
        t = np.clip(np.asarray(t_s, dtype=float).reshape(-1), 0.0, self.duration)
        k = np.clip(np.searchsorted(self.t_knots_s, t, side="right") - 1, 0, len(self.controls) - 1)
        tau = (t - self.t_knots_s[k])[:, None]
        u = self.controls[k]
        vel = self.vel_knots[k] + u * tau
        pose = self.pose_knots[k] + self.vel_knots[k] * tau + 0.5 * u * tau * tau
        return pose, vel, u.copy()


# --- the problem -------------------------------------------------------------------------------------


def _robot_twist_sx(theta, vel, acc):
    """:func:`~basebot_plan.motion.trajectory.robot_twist` on casadi symbols (its one formula,
    :func:`~basebot_plan.motion.trajectory.twist_components`) for field velocity and acceleration (3,)."""
    v, a = twist_components(ca.cos(theta), ca.sin(theta), vel[0], vel[1], vel[2], acc[0], acc[1], acc[2])
    return ca.vertcat(*v), ca.vertcat(*a)


def _pass_key(spec: PassThrough) -> tuple:
    """What of a pass-through shapes the problem (the rest are parameters)."""
    if isinstance(spec, PassPose):
        return ("pose", spec.stop)
    if isinstance(spec, PassPoint):
        return ("point", spec.stop, spec.heading_rad is not None)
    return ("region", spec.stop, spec.polygon, spec.face_in, spec.distance_range_in is not None)


class _Rows:
    """Constraint rows with their bounds and a label per block (for naming what is infeasible)."""

    def __init__(self) -> None:
        self.exprs: list = []
        self.lo: list[float] = []
        self.hi: list[float] = []
        self.labels: list[str] = []
        self.kinds: list[str] = []

    def add(self, expr, lo: float, hi: float, label: str, kind: str = "") -> None:
        """Rows ``lo <= expr <= hi`` (every entry of ``expr``), all of one kind and label."""
        n = int(expr.numel())
        self.exprs.append(ca.vec(expr))
        self.lo += [lo] * n
        self.hi += [hi] * n
        self.labels += [label] * n
        self.kinds += [kind] * n

    def add_mapped(self, expr, blocks: list[tuple[str, str, int, float, float]]) -> None:
        """The columns of a mapped function's output (m, n), one per interval or knot, each made of
        ``blocks`` (kind, label with ``{k}``, size, lo, hi) in order."""
        n = int(expr.shape[1])
        self.exprs.append(ca.vec(expr))  # column-major: all of column 0, then column 1, ...
        for k in range(n):
            for kind, label, size, lo, hi in blocks:
                self.lo += [lo] * size
                self.hi += [hi] * size
                self.labels += [label.format(k=k)] * size
                self.kinds += [kind] * size


class OptimalPlanner:
    """The free-path NLP for one structure, built once and solved with parameters (docs/design.md §12).

    Built by :func:`optimize_path`, which checks its arguments, and reused through
    :attr:`OptimalResult.planner` (``warm_start=``); the arguments are not checked again here.

    Args:
        robot: the robot (limits, drive, feedforward, footprint).
        leg_knots: intervals per leg (each >= ``MIN_KNOTS_PER_LEG``).
        passes: one pass-through per interior waypoint (``len(leg_knots) - 1`` of them).
        circles: the circle obstacles (their number shapes the problem; centres and radii are parameters).
        polygons: ``(name, ConvexPolygon)`` keep-outs of the field to stay out of.
        walls_in: ``(x_min, x_max, y_min, y_max)`` the footprint stays within (wall clearance included).

    Attributes:
        key: the structure (a planner is reused by a warm start only for the same key).
        n_legs, n_knots: legs and knots (intervals + 1).

    Raises:
        ParameterError: the robot's feedforward leaves no voltage for motion (kS >= P).
    """

    def __init__(
        self,
        robot: RobotParams,
        leg_knots: tuple[int, ...],
        passes: tuple[PassThrough, ...],
        circles: tuple[KeepOut, ...],
        polygons: tuple[tuple[str, ConvexPolygon], ...],
        walls_in: tuple[float, float, float, float],
    ):
        self.robot = robot
        self.leg_knots = leg_knots
        self.passes_key = tuple(_pass_key(p) for p in passes)
        self.n_circles = len(circles)
        self.polygons = polygons
        self.walls_in = walls_in
        self.key = (robot, leg_knots, self.passes_key, self.n_circles, polygons, walls_in)
        self.n_legs = len(leg_knots)
        self.n_knots = sum(leg_knots) + 1
        lim = robot.limits
        self._volts_available = (1.0 - lim.feedforward_power_margin) * robot.feedforward.nominal_battery_volts
        if robot.feedforward.ks_volts >= self._volts_available:
            raise ParameterError(
                f"robot.feedforward.ks_volts ({robot.feedforward.ks_volts:g} V) leaves no voltage for motion "
                f"below the limit {self._volts_available:g} V (1 - feedforward_power_margin of the battery)"
            )
        self._build(passes)

    # layout of the decision vector
    def _slices(self) -> dict[str, slice]:
        k, n_int = self.n_knots, self.n_knots - 1
        sizes = [("X", _STATE * k), ("U", _CONTROL * n_int), ("T", self.n_legs)]
        sizes += [("poly", 3 * n_int * len(self.polygons)), ("circ", 2 * n_int * self.n_circles)]
        out, start = {}, 0
        for name, size in sizes:
            out[name] = slice(start, start + size)
            start += size
        out["all"] = slice(0, start)
        return out

    def _build(self, passes: tuple[PassThrough, ...]) -> None:
        """The NLP: every interval's rows from one mapped casadi function, the footprint's corners from
        another, then the obstacles, pass-throughs and walls (SX throughout)."""
        lim = self.robot.limits
        k_total, n_int = self.n_knots, self.n_knots - 1
        sl = self._slices()
        z = ca.SX.sym("z", sl["all"].stop)
        X = ca.reshape(z[sl["X"]], _STATE, k_total)
        U = ca.reshape(z[sl["U"]], _CONTROL, n_int)
        T = z[sl["T"]]
        # parameters: start state, end state, 5 per pass-through, 3 per circle
        p = ca.SX.sym("p", 2 * _STATE + 5 * len(passes) + 3 * self.n_circles)
        self._leg_of = np.repeat(np.arange(self.n_legs), self.leg_knots)
        self._boundary = np.concatenate([[0], np.cumsum(self.leg_knots)])
        self._fixed = np.zeros(k_total, dtype=bool)
        self._fixed[[0, -1]] = True
        rows = _Rows()
        rows.add(X[:, 0] - p[0:_STATE], 0.0, 0.0, "the start state", "start")
        rows.add(X[:, -1] - p[_STATE : 2 * _STATE], 0.0, 0.0, "the end state", "end")

        per_leg = np.zeros((self.n_legs, n_int))
        per_leg[self._leg_of, np.arange(n_int)] = 1.0 / np.asarray(self.leg_knots)[self._leg_of]
        dt = ca.mtimes(T.T, ca.DM(per_leg))  # (1, n_int) interval lengths
        interval, blocks = self._interval_function()
        rows.add_mapped(interval.map(n_int)(X[:, :-1], X[:, 1:], U, dt), blocks)
        speed_end = ca.mtimes(self._matrix, _robot_twist_sx(X[2, -1], X[3:6, -1], U[:, -1])[0])
        rows.add(speed_end / lim.max_wheel_speed_in_per_s, -1.0, 1.0, "wheel_speed at the end", "wheel_speed")

        corners = self._corner_function().map(k_total)(X)  # (8, K): x0, y0, ..., x3, y3 per knot
        self._add_obstacles(rows, z[sl["poly"]], z[sl["circ"]], corners, p[2 * _STATE + 5 * len(passes) :])
        for i, spec in enumerate(passes):
            knot = int(self._boundary[i + 1])
            q = p[2 * _STATE + 5 * i : 2 * _STATE + 5 * i + 5]
            self._add_pass(rows, spec, X[:, knot], q, f"waypoints[{i + 1}]")
            self._fixed[knot] |= isinstance(spec, PassPose)
        free = [int(k) for k in np.flatnonzero(~self._fixed)]
        x_min, x_max, y_min, y_max = self.walls_in
        for k in free:
            rows.add(corners[0::2, k], x_min, x_max, f"the walls at knot {k}", "walls")
            rows.add(corners[1::2, k], y_min, y_max, f"the walls at knot {k}", "walls")

        scale = ca.DM([1.0 / lim.max_accel_in_per_s2] * 2 + [1.0 / lim.max_angular_accel_rad_per_s2])
        smooth = ca.sumsqr(ca.mtimes(ca.diag(scale), U[:, 1:] - U[:, :-1]))
        g = ca.vertcat(*rows.exprs)
        self._nlp = {"x": z, "p": p, "f": ca.sum1(T) + SMOOTHING_WEIGHT * smooth, "g": g}
        self._solvers = {"cold": ca.nlpsol("optimal_path", "ipopt", self._nlp, _IPOPT_OPTIONS)}
        self._g_fun = ca.Function("g", [z, p], [g])
        self._rows = rows
        self.lbg = np.array(rows.lo, dtype=float)
        self.ubg = np.array(rows.hi, dtype=float)
        self._kinds = np.array(rows.kinds)

    @property
    def _matrix(self) -> ca.DM:
        return ca.DM(MecanumKinematics.from_drive(self.robot.drive).matrix)

    def _interval_function(self) -> tuple[ca.Function, list[tuple[str, str, int, float, float]]]:
        """One interval's rows as a function of (x0, x1, u, dt), and its blocks: (kind, label with
        ``{k}`` for the interval, size, lower bound, upper bound)."""
        robot, lim = self.robot, self.robot.limits
        x0, x1 = ca.SX.sym("x0", _STATE), ca.SX.sym("x1", _STATE)
        u, dt = ca.SX.sym("u", _CONTROL), ca.SX.sym("dt")
        kv, ka = robot.kv_volts_per_in_per_s, robot.ka_volts_per_in_per_s2
        volts_room = self._volts_available - robot.feedforward.ks_volts
        blocks = []

        def block(kind, label, expr, lo, hi):
            blocks.append((kind, label, expr, lo, hi))

        pos1 = x0[0:3] + x0[3:6] * dt + 0.5 * u * dt * dt
        motion = ca.vertcat(x1[0:3] - pos1, x1[3:6] - (x0[3:6] + u * dt))
        block("dynamics", "the motion of interval {k}", motion, 0.0, 0.0)
        mid = ca.vertcat(x0[0:3] + 0.5 * x0[3:6] * dt + 0.125 * u * dt * dt, x0[3:6] + 0.5 * u * dt)
        for where, state in (("start", x0), ("midpoint", mid), ("end", x1)):
            v_r, a_r = _robot_twist_sx(state[2], state[3:6], u)
            speed, accel = ca.mtimes(self._matrix, v_r), ca.mtimes(self._matrix, a_r)
            if where != "end":  # the next interval's start is this end
                label = f"wheel_speed at interval {{k}} {where}"
                block("wheel_speed", label, speed / lim.max_wheel_speed_in_per_s, -1.0, 1.0)
            volts = (kv * speed + ka * accel) / volts_room
            block("wheel_power", f"wheel_power at interval {{k}} {where}", volts, -1.0, 1.0)
        eps2 = SPEED_EPS_IN_PER_S**2
        v0, v1 = x0[3:5], x1[3:5]
        a_t1 = ca.dot(u[0:2], v1) / ca.sqrt(ca.sumsqr(v1) + eps2) / lim.max_accel_in_per_s2
        a_t0 = ca.dot(u[0:2], v0) / ca.sqrt(ca.sumsqr(v0) + eps2) / -lim.min_accel_in_per_s2
        block("tangential_accel", "tangential_accel at the end of interval {k}", a_t1, -ca.inf, 1.0)
        block("tangential_accel", "tangential_accel at the start of interval {k}", a_t0, -1.0, ca.inf)
        traction = ca.sumsqr(u[0:2]) / robot.max_traction_accel_in_per_s2**2
        block("traction_accel", "traction_accel on interval {k}", traction, -ca.inf, 1.0)
        fun = ca.Function("interval", [x0, x1, u, dt], [ca.vertcat(*[b[2] for b in blocks])])
        return fun, [(kind, label, int(e.numel()), lo, hi) for kind, label, e, lo, hi in blocks]

    def _corner_function(self) -> ca.Function:
        """The footprint's four corners (8,) ``x0, y0, ..., x3, y3`` of a state (6,), field frame
        (:func:`~basebot_plan.footprint.footprint_corners` on casadi symbols)."""
        state = ca.SX.sym("state", _STATE)
        half = np.array([self.robot.footprint.length_in, self.robot.footprint.width_in]) / 2.0
        c, s = ca.cos(state[2]), ca.sin(state[2])
        out = []
        for hx, hy in CORNER_SIGNS * half:
            x, y = rotate_cos_sin(float(hx), float(hy), c, s)
            out += [x + state[0], y + state[1]]
        return ca.Function("corners", [state], [ca.vertcat(*out)])

    def _add_obstacles(self, rows: _Rows, poly_z, circ_z, corners, circle_p) -> None:
        """Per interval and obstacle, a separating direction: every corner at both ends of the interval
        at least the margin beyond it (``obstacle`` rows), the obstacle behind it (``separation``)."""
        n_int = self.n_knots - 1
        ends = ca.vertcat(corners[:, :-1], corners[:, 1:])  # (16, n_int)
        points = ca.SX.sym("ends", 16)
        n_poly = len(self.polygons)
        for j, (name, polygon) in enumerate(self.polygons):
            nb = ca.SX.sym("nb", 3)
            vertices = ca.DM(polygon.vertices)
            beyond = ca.vertcat(*[ca.dot(nb[0:2], points[2 * i : 2 * i + 2]) for i in range(8)]) - nb[2]
            behind = ca.mtimes(vertices, nb[0:2]) - nb[2]
            fun = ca.Function("polygon", [points, nb], [ca.vertcat(beyond, behind, ca.sumsqr(nb[0:2]))])
            nbs = ca.reshape(poly_z, 3, n_int * n_poly)[:, list(range(j, n_int * n_poly, n_poly))]
            blocks = [
                ("obstacle", f"{name} on interval {{k}}", 8, OBSTACLE_MARGIN_IN, ca.inf),
                ("separation", f"{name} on interval {{k}}", len(polygon.vertices), -ca.inf, 0.0),
                ("separation", f"{name} on interval {{k}}", 1, -ca.inf, 1.0),
            ]
            rows.add_mapped(fun.map(n_int)(ends, nbs), blocks)
        for j in range(self.n_circles):
            n, o = ca.SX.sym("n", 2), ca.SX.sym("o", 3)
            beyond = ca.vertcat(*[ca.dot(n, points[2 * i : 2 * i + 2] - o[0:2]) for i in range(8)]) - o[2]
            fun = ca.Function("circle", [points, n, o], [ca.vertcat(beyond, ca.sumsqr(n))])
            ns = ca.reshape(circ_z, 2, n_int * self.n_circles)[
                :, list(range(j, n_int * self.n_circles, self.n_circles))
            ]
            blocks = [
                ("obstacle", f"obstacle circle {j} on interval {{k}}", 8, OBSTACLE_MARGIN_IN, ca.inf),
                ("separation", f"obstacle circle {j} on interval {{k}}", 1, -ca.inf, 1.0),
            ]
            o_all = ca.repmat(circle_p[3 * j : 3 * j + 3], 1, n_int)
            rows.add_mapped(fun.map(n_int)(ends, ns, o_all), blocks)

    def _add_pass(self, rows: _Rows, spec: PassThrough, state, q, label: str) -> None:
        """Rows of one pass-through at its knot; ``q`` its 5 parameters (see :meth:`_pass_params`)."""
        if spec.stop:
            rows.add(state[3:6], 0.0, 0.0, f"the stop at {label}", "pass")
        if isinstance(spec, PassPose):
            rows.add(state[0:3] - q[0:3], 0.0, 0.0, f"the pose at {label}", "pass")
        elif isinstance(spec, PassPoint):
            rows.add(
                ca.sumsqr(state[0:2] - q[0:2]) - q[2] ** 2, -ca.inf, 0.0, f"the point at {label}", "pass"
            )
            if spec.heading_rad is not None:
                rows.add(
                    state[2] - q[3],
                    -spec.heading_tol_rad,
                    spec.heading_tol_rad,
                    f"the heading at {label}",
                    "pass",
                )
        else:
            normals, offsets = spec.polygon.halfplanes
            rows.add(
                ca.mtimes(ca.DM(normals), state[0:2]) - ca.DM(offsets),
                -ca.inf,
                0.0,
                f"the region at {label}",
                "pass",
            )
            if spec.face_in is not None:
                d = ca.DM(spec.face_in) - state[0:2]
                dist = ca.sqrt(ca.sumsqr(d) + 1e-9)
                heading = ca.vertcat(ca.cos(state[2]), ca.sin(state[2]))
                cross = (heading[0] * d[1] - heading[1] * d[0]) / dist
                tol = math.sin(spec.heading_tol_rad)
                rows.add(cross, -tol, tol, f"the facing at {label}", "pass")
                rows.add(ca.dot(heading, d), 0.0, ca.inf, f"the facing at {label}", "pass")
                if spec.distance_range_in is not None:
                    lo, hi = spec.distance_range_in
                    rows.add(ca.sumsqr(d), lo * lo, hi * hi, f"the shot distance at {label}", "pass")

    @staticmethod
    def _pass_params(spec: PassThrough, guess_heading_rad: float) -> list[float]:
        """A pass-through's 5 parameters; pinned headings moved to the guess's branch."""
        if isinstance(spec, PassPose):
            x, y, h = spec.pose_field
            return [x, y, h + float(turn_offset(h, guess_heading_rad)), 0.0, 0.0]
        if isinstance(spec, PassPoint):
            h = 0.0 if spec.heading_rad is None else spec.heading_rad
            return [*spec.point_in, spec.radius_in, h + float(turn_offset(h, guess_heading_rad)), 0.0]
        return [0.0] * 5

    def _bounds(self, scales: dict[str, float], margins: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
        """lbg, ubg with the limits of each kind scaled (refinement) and the obstacle margin grown."""
        lbg, ubg = self.lbg.copy(), self.ubg.copy()
        for kind, scale in scales.items():
            sel = self._kinds == kind
            lbg[sel] *= scale
            ubg[sel] *= scale
        sel = self._kinds == "obstacle"
        lbg[sel] = margins["obstacle"]
        sel = self._kinds == "walls"
        lbg[sel] += margins["walls"]
        ubg[sel] -= margins["walls"]
        return lbg, ubg

    def _variable_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """lbx, ubx: |omega| and |alpha| within their limits, leg times positive."""
        sl = self._slices()
        lim = self.robot.limits
        lbx = np.full(sl["all"].stop, -np.inf)
        ubx = np.full(sl["all"].stop, np.inf)
        omega = np.arange(sl["X"].start + 5, sl["X"].stop, _STATE)
        lbx[omega], ubx[omega] = -lim.max_angular_speed_rad_per_s, lim.max_angular_speed_rad_per_s
        alpha = np.arange(sl["U"].start + 2, sl["U"].stop, _CONTROL)
        lbx[alpha], ubx[alpha] = -lim.max_angular_accel_rad_per_s2, lim.max_angular_accel_rad_per_s2
        lbx[sl["T"]], ubx[sl["T"]] = 1e-3, 600.0
        return lbx, ubx

    def _solve(self, z0, p, lbg, ubg, lam_x0=None, lam_g0=None) -> dict:
        """One IPOPT solve; a warm one when multipliers are given. Returns casadi's solution and stats."""
        lbx, ubx = self._variable_bounds()
        args = {"x0": z0, "p": p, "lbg": lbg, "ubg": ubg, "lbx": lbx, "ubx": ubx}
        which = "cold"
        if lam_x0 is not None and lam_g0 is not None:
            args.update(lam_x0=lam_x0, lam_g0=lam_g0)
            which = "warm"
        if which not in self._solvers:  # built on the first re-plan: a one-off plan never pays for it
            self._solvers[which] = ca.nlpsol("optimal_path_warm", "ipopt", self._nlp, _WARM_OPTIONS)
        solver = self._solvers[which]
        t0 = time.perf_counter()
        try:
            sol = solver(**args)
        except RuntimeError as exc:
            raise SolverError(f"IPOPT failed on the free-path problem: {exc}", "exception") from exc
        elapsed = time.perf_counter() - t0
        stats = solver.stats()
        return {
            "z": np.array(sol["x"]).ravel(),
            "lam_x": np.array(sol["lam_x"]).ravel(),
            "lam_g": np.array(sol["lam_g"]).ravel(),
            "status": str(stats["return_status"]),
            "iterations": int(stats.get("iter_count", 0)),
            "time_s": elapsed,
        }

    def _worst_row(self, z, p, lbg=None, ubg=None) -> tuple[str, float]:
        """The label and amount of the most violated row at ``z`` (the unscaled bounds by default)."""
        lbg = self.lbg if lbg is None else lbg
        ubg = self.ubg if ubg is None else ubg
        g = np.array(self._g_fun(z, p)).ravel()
        over = np.maximum(lbg - g, g - ubg)
        k = int(np.argmax(over))
        return self._rows.labels[k], float(over[k])

    def _parameters(self, waypoints, start_vel, end_vel, specs, circles, guess_headings) -> np.ndarray:
        """The parameter vector: start and end states (the end heading on the guess's branch), each
        pass-through's 5 values (:meth:`_pass_params`, at its knot's guess heading), the circles."""
        end = np.concatenate([waypoints[-1], end_vel])
        end[2] += float(turn_offset(end[2], guess_headings[-1]))
        passes = [
            self._pass_params(spec, float(guess_headings[self._boundary[i + 1]]))
            for i, spec in enumerate(specs)
        ]
        return np.concatenate(
            [waypoints[0], start_vel, end, *passes, *[[c.x_in, c.y_in, c.radius_in] for c in circles]]
        )

    def _near(self, old_params: np.ndarray, new_params: np.ndarray) -> bool:
        """Whether new boundary states are a re-plan of old ones: each start and end position, heading,
        velocity and angular velocity within ``WARM_START_RANGE`` (in, rad, in/s, rad/s) of the old."""
        d = (new_params[: 2 * _STATE] - old_params[: 2 * _STATE]).reshape(2, 2, 3)  # end, pose/vel, x y h
        position, heading, speed, omega = WARM_START_RANGE
        return bool(
            np.all(np.hypot(d[:, 0, 0], d[:, 0, 1]) <= position)
            and np.all(np.abs(d[:, 0, 2]) <= heading)
            and np.all(np.hypot(d[:, 1, 0], d[:, 1, 1]) <= speed)
            and np.all(np.abs(d[:, 1, 2]) <= omega)
        )

    def _shifted(self, z: np.ndarray, old_params: np.ndarray, new_params: np.ndarray) -> np.ndarray:
        """A previous solution moved onto new boundary states: each knot's state shifted by the change
        of the start state, blended linearly in time into the change of the end state."""
        x, _, leg_times = self.unpack(z)
        t = np.concatenate([[0.0], np.cumsum(self.interval_dt(leg_times))])
        blend = (t / t[-1])[:, None]
        d_start = new_params[0:_STATE] - old_params[0:_STATE]
        d_end = new_params[_STATE : 2 * _STATE] - old_params[_STATE : 2 * _STATE]
        out = z.copy()
        out[self._slices()["X"]] = (x + (1.0 - blend) * d_start + blend * d_end).ravel()
        return out

    def trajectory(self, z: np.ndarray, params: np.ndarray) -> tuple[Trajectory, np.ndarray]:
        """The solution as a one-segment :class:`Trajectory` integrated from the start state, and the
        leg times (L,)."""
        _, controls, leg_times = self.unpack(z)
        segment = OptimalSegment.integrate(params[0:3], params[3:6], self.interval_dt(leg_times), controls)
        return Trajectory([segment], self.robot), leg_times

    def unpack(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """States (K, 6), controls (K - 1, 3), leg times (L,) from a decision vector."""
        sl = self._slices()
        return (
            z[sl["X"]].reshape(self.n_knots, _STATE),
            z[sl["U"]].reshape(self.n_knots - 1, _CONTROL),
            z[sl["T"]].copy(),
        )

    def interval_dt(self, leg_times_s: np.ndarray) -> np.ndarray:
        """(K - 1,) interval lengths for leg times (L,)."""
        return leg_times_s[self._leg_of] / np.asarray(self.leg_knots)[self._leg_of]

    def _initial_guess(
        self, states: np.ndarray, leg_times_s: np.ndarray, circles: tuple[KeepOut, ...]
    ) -> np.ndarray:
        """A decision vector from knot states (K, 6) and leg times: controls by differencing, separating
        directions pointing from each obstacle to the robot at each interval's midpoint."""
        dt = self.interval_dt(leg_times_s)
        controls = np.diff(states[:, 3:6], axis=0) / dt[:, None]
        mid = 0.5 * (states[:-1, 0:2] + states[1:, 0:2])
        parts = [states.ravel(), controls.ravel(), leg_times_s]
        poly = np.zeros((len(mid), len(self.polygons), 3))
        for j, (_, polygon) in enumerate(self.polygons):
            inside = polygon.contains(mid)
            away = np.where(
                inside[:, None], mid - polygon.centroid_in, mid - polygon.closest_boundary_point_in(mid)
            )
            n = away / np.maximum(np.linalg.norm(away, axis=1, keepdims=True), 1e-9)
            poly[:, j, 0:2] = n
            poly[:, j, 2] = np.max(n @ polygon.vertices.T, axis=1)
        circ = np.zeros((len(mid), self.n_circles, 2))
        for j, c in enumerate(circles):
            away = mid - np.array([c.x_in, c.y_in])
            circ[:, j] = away / np.maximum(np.linalg.norm(away, axis=1, keepdims=True), 1e-9)
        return np.concatenate(parts + [poly.ravel(), circ.ravel()])


# --- the result ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class OptimalResult:
    """What :func:`optimize_path` found.

    Attributes:
        trajectory: the answer (one :class:`OptimalSegment`, or plan_path's segments on a fallback).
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


def _passes(passes: object, waypoints: np.ndarray) -> tuple[PassThrough, ...]:
    n = len(waypoints) - 2
    if passes is None:
        return tuple(PassPoint(tuple(w[:2])) for w in waypoints[1:-1])
    if not isinstance(passes, Sequence) or isinstance(passes, str):
        raise ParameterError(
            f"passes must be a sequence of PassPose, PassPoint, PassRegion or None, got {passes!r}"
        )
    if len(passes) != n:
        raise ParameterError(f"passes must have one entry per interior waypoint ({n}), got {len(passes)}")
    out = []
    for i, spec in enumerate(passes):
        if spec is None:
            spec = PassPoint(tuple(waypoints[i + 1, :2]))
        if not isinstance(spec, PassPose | PassPoint | PassRegion):
            raise ParameterError(f"passes[{i}] must be PassPose, PassPoint, PassRegion or None, got {spec!r}")
        out.append(spec)
    return tuple(out)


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


def _pass_times(guess: Trajectory, waypoints: np.ndarray) -> np.ndarray:
    """When the guess passes each waypoint: (N,) times, the first 0 and the last its duration; each the
    nearest approach after the one before, found on a 1 ms grid and then to 1 us around it."""
    t = np.linspace(0.0, guess.duration, max(2, int(guess.duration / 1e-3) + 1))
    xy = guess.sample(t).pose_field[:, :2]
    times = [0.0]
    for w in waypoints[1:-1]:
        later = t > times[-1]
        coarse = t[int(np.argmin(np.where(later, np.linalg.norm(xy - w[:2], axis=1), np.inf)))]
        fine = np.clip(np.linspace(coarse - 1e-3, coarse + 1e-3, 2001), times[-1], guess.duration)
        near = np.linalg.norm(guess.sample(fine).pose_field[:, :2] - w[:2], axis=1)
        times.append(float(fine[int(np.argmin(near))]))
    times.append(guess.duration)
    return np.array(times)


def _guess_trajectory(waypoints, heading, robot, start_vel, end_vel, specs, tangents) -> Trajectory:
    """plan_path on the waypoints, starting and ending along the boundary velocities, in pieces that
    end at rest at every pass-through that asks for a stop (joined with ``then``)."""
    cuts = [0] + [i + 1 for i, spec in enumerate(specs) if spec.stop] + [len(waypoints) - 1]
    modes = heading if isinstance(heading, list | tuple) else None
    pieces = []
    for a, b in zip(cuts[:-1], cuts[1:], strict=True):
        kwargs = {}
        if a == 0 and tangents[0] is not None:
            kwargs["start_tangent_rad"] = tangents[0]
        if b == len(waypoints) - 1 and tangents[1] is not None:
            kwargs["end_tangent_rad"] = tangents[1]
        for side, vel, here in (("start", start_vel, a == 0), ("end", end_vel, b == len(waypoints) - 1)):
            speed = float(np.hypot(vel[0], vel[1]))
            if here and speed > 0.0:
                kwargs[f"{side}_speed_in_per_s"] = speed
                kwargs[f"{side}_tangent_rad"] = math.atan2(vel[1], vel[0])
        mode = heading if modes is None else list(modes[a:b])
        pieces.append(plan_path(waypoints[a : b + 1], heading=mode, robot=robot, **kwargs))
    return pieces[0].then(*pieces[1:]) if len(pieces) > 1 else pieces[0]


def _straight_guess(waypoints: np.ndarray, robot: RobotParams) -> Trajectory:
    """Straight legs between the waypoints, each from rest to rest with x, y and heading on one
    accelerate-then-brake profile (half the drive's limits): a guess where plan_path has none."""
    lim = robot.limits
    accel = 0.5 * min(lim.max_accel_in_per_s2, -lim.min_accel_in_per_s2)
    alpha = 0.5 * lim.max_angular_accel_rad_per_s2
    controls, dts = [], []
    for a, b in zip(waypoints[:-1], waypoints[1:], strict=True):
        delta = b - a
        leg = max(2.0 * math.sqrt(np.hypot(*delta[:2]) / accel), 2.0 * math.sqrt(abs(delta[2]) / alpha), 0.5)
        peak = 4.0 * delta / leg**2
        controls += [peak, -peak]
        dts += [0.5 * leg, 0.5 * leg]
    segment = OptimalSegment.integrate(waypoints[0], np.zeros(3), np.array(dts), np.array(controls))
    return Trajectory([segment], robot)


def _pass_met(spec: PassThrough, pose: np.ndarray, vel: np.ndarray, tol: float = 1e-3) -> bool:
    """Whether a pose (3,) and velocity (3,) meet a pass-through (to ``tol`` in, rad, in/s)."""
    if spec.stop and np.max(np.abs(vel)) > tol:
        return False
    if isinstance(spec, PassPose):
        target = np.array(spec.pose_field)
        return bool(
            np.hypot(*(pose[:2] - target[:2])) <= tol and abs(float(wrap_angle(pose[2] - target[2]))) <= tol
        )
    if isinstance(spec, PassPoint):
        if np.hypot(*(pose[:2] - np.array(spec.point_in))) > spec.radius_in + tol:
            return False
        return (
            spec.heading_rad is None
            or abs(float(wrap_angle(pose[2] - spec.heading_rad))) <= spec.heading_tol_rad + tol
        )
    if not bool(spec.polygon.contains(pose[:2], tol_in=tol)):
        return False
    if spec.face_in is None:
        return True
    d = np.array(spec.face_in) - pose[:2]
    if abs(float(wrap_angle(math.atan2(d[1], d[0]) - pose[2]))) > spec.heading_tol_rad + tol:
        return False
    if spec.distance_range_in is None:
        return True
    lo, hi = spec.distance_range_in
    return lo - tol <= float(np.hypot(*d)) <= hi + tol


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
    obstacles: Iterable[KeepOut | tuple[float, float, float]] = (),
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
        obstacles: circles to stay out of (other robots): :class:`~basebot_plan.footprint.KeepOut` or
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
    specs = _passes(passes, waypoints)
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
        guess = _Guess.plan(waypoints, heading, robot, start_vel, end_vel, specs, tangents, total, warm_start)
        near = _near_obstacles(guess.states[:, :3], field, robot, entered)
        key = (robot, guess.leg_knots, tuple(_pass_key(s) for s in specs), len(circles), near, walls)
        reuse = warm_start is not None and warm_start.planner.key == key
        planner = (
            warm_start.planner
            if reuse
            else OptimalPlanner(robot, guess.leg_knots, specs, circles, near, walls)
        )
        params = planner._parameters(waypoints, start_vel, end_vel, specs, circles, guess.states[:, 2])
        z0 = (planner._initial_guess(guess.states, guess.leg_times_s, circles), None, None)
        if reuse and planner._near(warm_start.parameters, params):  # a re-plan: start from the last answer
            shifted = planner._shifted(warm_start.solution[0], warm_start.parameters, params)
            z0 = (shifted, *warm_start.solution[1:])
        result = _solve_and_check(planner, params, z0, guess, field, circles, notes, entered, fallback)
        return result, planner.n_knots - 1

    result, intervals = attempt(total, warm_start, False)
    if result is None:  # the bounds could not be made to hold between the knots: twice as many knots
        notes.append(f"refined from {intervals} to {min(2 * intervals, KNOTS_RANGE[1])} intervals")
        result, _ = attempt(min(2 * intervals, KNOTS_RANGE[1]), None, True)
    return result


@dataclass(frozen=True)
class _Guess:
    """plan_path's answer (or, where plan_path fails, ``failure`` says why and a straight rest-to-rest
    guess stands in), whether it meets the pass-throughs, and its states at the knots of its legs."""

    trajectory: Trajectory
    failure: str
    meets_passes: bool
    leg_times_s: np.ndarray
    leg_knots: tuple[int, ...]
    states: np.ndarray

    @classmethod
    def plan(
        cls, waypoints, heading, robot, start_vel, end_vel, specs, tangents, total, warm_start
    ) -> _Guess:
        """Plan the guess and cut it at the waypoints into legs of ``total`` knots in all (see
        :func:`optimize_path`; a warm start's knots per leg when it has as many legs)."""
        try:
            traj = _guess_trajectory(waypoints, heading, robot, start_vel, end_vel, specs, tangents)
            failure = ""
        except InfeasiblePathError as exc:  # e.g. a start velocity the spline cannot follow
            traj, failure = _straight_guess(waypoints, robot), str(exc)
        pass_t = _pass_times(traj, waypoints)
        at = traj.sample(pass_t[1:-1])
        meets = not failure and all(
            _pass_met(spec, at.pose_field[i], at.vel_field[i]) for i, spec in enumerate(specs)
        )
        leg_t = np.diff(pass_t)
        if warm_start is not None and total is None and len(warm_start.planner.leg_knots) == len(leg_t):
            leg_knots = warm_start.planner.leg_knots  # re-planning keeps the problem it warm-starts from
        else:
            if total is None:
                total = int(np.clip(math.ceil(traj.duration / DEFAULT_KNOT_DT_S), *KNOTS_RANGE))
            leg_knots = tuple(int(max(MIN_KNOTS_PER_LEG, round(total * t / traj.duration))) for t in leg_t)
        t_knots = np.concatenate(
            [np.linspace(pass_t[i], pass_t[i + 1], n + 1)[(1 if i else 0) :] for i, n in enumerate(leg_knots)]
        )
        sample = traj.sample(t_knots)
        states = np.hstack([sample.pose_field, sample.vel_field])
        return cls(traj, failure, meets, leg_t, leg_knots, states)

    @property
    def duration_s(self) -> float:
        """plan_path's duration (s); NaN when plan_path could not plan the waypoints."""
        return math.nan if self.failure else self.trajectory.duration


def _solve_and_check(
    planner: OptimalPlanner,
    params,
    z0,
    guess: _Guess,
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
        lbg, ubg = planner._bounds(scales, margins)
        sol = planner._solve(z0, params, lbg, ubg, lam_x, lam_g)
        if sol["status"] not in _SUCCESS and lam_x is not None:  # a warm start too far from this problem
            notes.append(f"the warm start failed ({sol['status']}): solved again from plan_path's guess")
            iterations += sol["iterations"]
            solve_time += sol["time_s"]
            z0, lam_x, lam_g = planner._initial_guess(guess.states, guess.leg_times_s, circles), None, None
            sol = planner._solve(z0, params, lbg, ubg)
        iterations += sol["iterations"]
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
        solver_status=sol["status"],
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
    status = sol["status"]
    if status in _SUCCESS:
        return
    label, amount = planner._worst_row(sol["z"], params, lbg, ubg)
    if status in _INFEASIBLE:
        raise InfeasiblePathError(
            f"no trajectory meets every condition: IPOPT reports {status}; the row violated most is "
            f"{label} (by {amount:.3g})",
            return_code=status,
        )
    raise SolverError(
        f"IPOPT did not solve the free-path problem ({sol['iterations']} iterations; the row "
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


def _fallback(guess: _Guess, field: Field | None, notes: list[str]):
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
