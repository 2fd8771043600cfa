"""The free-path NLP (docs/design.md §12): one casadi problem whose decision variables are the path, the
heading and the timing, built once per structure and solved with parameters.

**Transcription: piecewise-constant acceleration (multiple shooting, integrated exactly).** The state
at knot k is ``X_k = (x, y, theta, vx, vy, omega)`` in the field frame (heading continuous), the control
on interval k is the field acceleration ``U_k = (ax, ay, alpha)``, constant on the interval. Leg l
(waypoint l to waypoint l + 1) has ``N_l`` intervals of equal length ``dt_l = T_l / N_l``, and its time
``T_l`` is free. Between knots the motion is exactly::

    q(t_k + tau) = q_k + v_k tau + U_k tau^2 / 2,     v(t_k + tau) = v_k + U_k tau,    0 <= tau <= dt_l

and the knots are joined by that formula (the shooting constraints). The start state is fixed; the end
pose is, and so is the end velocity unless it is free (``free_end``: then only the limits bound it).
:class:`OptimalSegment` samples the solution with the same formula, so what is checked is what was
optimised. The objective is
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
- the total time ``sum_l T_l`` at most a bound given with the other bounds (:meth:`OptimalPlanner.bounds`:
  the seed's duration, so the answer cannot be slower than the seed, or none);
- the footprint (the robot file's rectangle, rotated with the heading) inside the walls at every knot
  but pinned ones, and outside every keep-out of the field (the goal bases) and every circle obstacle
  (other robots, :class:`~basebot_plan.footprint.KeepOutCircle`): per obstacle and interval, a separating
  direction ``n`` (``|n| <= 1``) and offset ``b`` with ``n . c_j - b >= margin`` for the footprint's
  corners at both ends of the interval and ``n . v - b <= 0`` for the polygon's vertices (a circle:
  ``n . (c_j - o) >= r + margin``), the technique of the shot planner (docs/design.md §5). Keep-outs
  the guess never comes within :data:`~basebot_plan.motion.optimal.OBSTACLE_RANGE_IN` of are left out
  (and put back in if an answer enters one).

**Solving.** SX symbols throughout (docs/design.md §9: MX with trigonometry in every row is many times
slower), IPOPT (MUMPS) with the exact Hessian, printing off. A problem is built once per structure
(:class:`OptimalPlanner`: robot, field, knots per leg, pass-through kinds, obstacles) and solved with
parameters (the boundary states, the pass-throughs' values, the circles); a warm solve (the previous
answer and its multipliers, barrier parameter 1e-6) has its own solver, built on the first re-plan.
The solve loop around it (validation, refinement, fallback) is
:func:`~basebot_plan.motion.optimal.optimize_path`'s.
"""

from __future__ import annotations

import math
import time

import casadi as ca
import numpy as np

from ..errors import ParameterError, SolverError
from ..field import ConvexPolygon
from ..footprint import CORNER_SIGNS, KeepOutCircle
from ..geometry import rotate_cos_sin, turn_offset
from ..params import RobotParams
from ..robot.kinematics import MecanumKinematics
from .optimal_segment import OptimalSegment
from .passes import PassPoint, PassPose, PassThrough
from .solver_stats import solver_stats
from .trajectory import Trajectory, twist_components

SMOOTHING_WEIGHT = 1e-5
"""ASSUMPTION: weight (s) of the squared control change per interval, each axis scaled by its limit
(a_max, alpha_max): small enough to cost well under a millisecond, large enough to make cruising unique."""
OBSTACLE_MARGIN_IN = 0.25
"""ASSUMPTION: clearance (in) kept at the knots between the footprint and every obstacle, for the
motion between knots."""
WALL_MARGIN_IN = 1e-3
"""Clearance (in) kept from the walls at free knots (between them the motion may come a little closer)."""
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
    # IPOPT refines every linear solve at least once by default; MUMPS's first solve is already within
    # its residual tolerance here, so the extra back-solve is skipped (it still refines when it is not):
    # the same answers (to 3e-7 s over the shipped routines' and the standard routes' 45 solves) 11 %
    # sooner (docs/design.md §12)
    "ipopt.min_refinement_steps": 0,
    # the multipliers take the full Newton step rather than the primal step length: over the same 45
    # solves 25 % fewer iterations, no answer slower and one quicker (another local optimum;
    # docs/design.md §12)
    "ipopt.alpha_for_y": "full",
}
_WARM_OPTIONS = {
    **_IPOPT_OPTIONS,
    "ipopt.warm_start_init_point": "yes",
    "ipopt.warm_start_bound_push": 1e-9,
    "ipopt.warm_start_slack_bound_push": 1e-9,
    "ipopt.warm_start_mult_bound_push": 1e-9,
    "ipopt.mu_init": 1e-6,
}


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

    Built by :func:`~basebot_plan.motion.optimal.optimize_path`, which checks its arguments, and reused
    through :attr:`~basebot_plan.motion.optimal.OptimalResult.planner` (``warm_start=``); the arguments
    are not checked again here.

    Args:
        robot: the robot (limits, drive, feedforward, footprint).
        leg_knots: intervals per leg (each >= :data:`~basebot_plan.motion.optimal_guess.MIN_KNOTS_PER_LEG`).
        passes: one pass-through per interior waypoint (``len(leg_knots) - 1`` of them).
        circles: the circle obstacles (their number shapes the problem; centres and radii are parameters).
        polygons: ``(name, ConvexPolygon)`` keep-outs of the field to stay out of.
        walls_in: ``(x_min, x_max, y_min, y_max)`` the footprint stays within (wall clearance included).
        free_end: the end velocity is free (a decision variable within the limits: the wheel speeds,
            the angular speed and the wheel voltages at the last knot) rather than the end state's.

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
        circles: tuple[KeepOutCircle, ...],
        polygons: tuple[tuple[str, ConvexPolygon], ...],
        walls_in: tuple[float, float, float, float],
        free_end: bool = False,
    ):
        self.robot = robot
        self.leg_knots = leg_knots
        self.n_circles = len(circles)
        self.polygons = polygons
        self.walls_in = walls_in
        self.free_end = free_end
        self.key = self.structure_key(robot, leg_knots, passes, circles, polygons, walls_in, free_end)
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

    @staticmethod
    def structure_key(
        robot: RobotParams,
        leg_knots: tuple[int, ...],
        passes: tuple[PassThrough, ...],
        circles: tuple[KeepOutCircle, ...],
        polygons: tuple[tuple[str, ConvexPolygon], ...],
        walls_in: tuple[float, float, float, float],
        free_end: bool = False,
    ) -> tuple:
        """The :attr:`key` of the planner these arguments would build (its arguments' order)."""
        passes_key = tuple(_pass_key(p) for p in passes)
        return (robot, leg_knots, passes_key, len(circles), polygons, walls_in, free_end)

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
        end = slice(0, 3) if self.free_end else slice(0, _STATE)  # a free end: its pose only
        rows.add(X[end, -1] - p[_STATE : 2 * _STATE][end], 0.0, 0.0, "the end state", "end")

        per_leg = np.zeros((self.n_legs, n_int))
        per_leg[self._leg_of, np.arange(n_int)] = 1.0 / np.asarray(self.leg_knots)[self._leg_of]
        dt = ca.mtimes(T.T, ca.DM(per_leg))  # (1, n_int) interval lengths
        interval, blocks = self._interval_function()
        rows.add_mapped(interval.map(n_int)(X[:, :-1], X[:, 1:], U, dt), blocks)
        speed_end = ca.mtimes(self._matrix, _robot_twist_sx(X[2, -1], X[3:6, -1], U[:, -1])[0])
        rows.add(speed_end / lim.max_wheel_speed_in_per_s, -1.0, 1.0, "wheel_speed at the end", "wheel_speed")
        rows.add(ca.sum1(T), 0.0, ca.inf, "the total time", "total_time")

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

    def bounds(
        self, scales: dict[str, float], margins: dict[str, float], time_cap_s: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """lbg, ubg with the limits of each kind scaled (refinement), the obstacle margin grown and the
        total time at most ``time_cap_s`` (s; ``math.inf``: unbounded)."""
        lbg, ubg = self.lbg.copy(), self.ubg.copy()
        ubg[self._kinds == "total_time"] = time_cap_s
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

    def solve(self, z0, p, lbg, ubg, lam_x0=None, lam_g0=None) -> dict:
        """One IPOPT solve; a warm one when multipliers are given. Returns the decision vector ``z``, its
        multipliers ``lam_x`` and ``lam_g``, the solver's ``stats`` (a
        :class:`~basebot_plan.motion.solver_stats.SolverStats`) and the wall time ``time_s``."""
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
        return {
            "z": np.array(sol["x"]).ravel(),
            "lam_x": np.array(sol["lam_x"]).ravel(),
            "lam_g": np.array(sol["lam_g"]).ravel(),
            "stats": solver_stats(solver),
            "time_s": elapsed,
        }

    def worst_row(self, z, p, lbg=None, ubg=None) -> tuple[str, float]:
        """The label and amount of the most violated row at ``z`` (the unscaled bounds by default)."""
        lbg = self.lbg if lbg is None else lbg
        ubg = self.ubg if ubg is None else ubg
        g = np.array(self._g_fun(z, p)).ravel()
        over = np.maximum(lbg - g, g - ubg)
        k = int(np.argmax(over))
        return self._rows.labels[k], float(over[k])

    def parameters(self, waypoints, start_vel, end_vel, specs, circles, guess_headings) -> np.ndarray:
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

    def is_replan(self, old_params: np.ndarray, new_params: np.ndarray) -> bool:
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

    def shifted(self, z: np.ndarray, old_params: np.ndarray, new_params: np.ndarray) -> np.ndarray:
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

    def initial_guess(
        self, states: np.ndarray, leg_times_s: np.ndarray, circles: tuple[KeepOutCircle, ...]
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
