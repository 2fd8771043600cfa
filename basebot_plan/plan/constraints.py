"""The drive's limits as constraints linear in toppra's variables (docs/design.md §4, reference §4.5).

Along a path q(s) = (x, y, heading), toppra's variables are u = s_ddot and x = s_dot^2. With
p = (x, y), B = [[c, s, 0], [-s, c, 0], [0, 0, 1]] (c, s of the heading) and M the 4 x 3 mecanum
matrix (reference eq. 38 with w and the lateral multiplier m, docs/design.md §3), every limit is a set of
rows ``lo <= a u + b x <= hi``:

====================  ============================================================  ===============
limit                 row(s)                                                         bounds
====================  ============================================================  ===============
wheel speed           b = (M B q')_i^2, a = 0 (four rows)                            x b <= v_max^2
tangential accel      a = |p'|, b = p'.p'' / |p'|                                    [a_min, a_max]
angular speed         b = heading'^2, a = 0                                          x b <= w_max^2
angular accel         a = heading', b = heading''                                    [-al_max, al_max]
wheel accel (opt.)    a = M B q', b = M (B q'' + heading' (B q')_perp), (four rows)  [-A, A]
lateral accel (opt.)  b = abs(x'y'' - y'x'') / |p'|, a = 0                           x b <= a_lat
speed cap (opt.)      b = |p'|^2 on [s_start, s_end], else 0; a = 0                  x b <= v_cap^2
====================  ============================================================  ===============

with (B q')_perp = ((B q')_y, -(B q')_x, 0): d/dt B = heading_dot dB/dheading and dB/dheading v =
(v_y, -v_x, 0) in robot coordinates (docs/design.md §6). Rows with a = 0 bound x alone and become toppra
``xbound``; the others become a canonical :class:`toppra.constraint.LinearConstraint` with
``F = [I; -I]`` and ``g = [hi; -lo]``, interpolated (each stage's u is also checked at the next grid
point with x_{k+1} = x_k + 2 delta u_k). The tangential row is collocated instead: with s = arc length
its interpolated copy is almost parallel to it (a = 1, b ~ 0 at both points), and the Seidel solver
then reports dense grids (>= 1500 points) as uncontrollable (toppra issues #14, #244); the timing checks
every interval between grid points itself (:func:`worst_ratio`), which covers what collocation skips.

Every constraint implements :class:`PathConstraint`: ``rows(jet)`` gives its rows at any s, which
is what :func:`to_toppra` discretises and what :func:`worst_ratio` checks between grid points.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from toppra.constraint import DiscretizationType, LinearConstraint
from toppra.constraint.linear_constraint import canlinear_colloc_to_interpolate

from .._checks import nonnegative_scalar, positive_scalar
from ..errors import ParameterError
from ..geometry import rotate
from ..params import RobotParams
from ..robot.kinematics import MecanumKinematics
from .paths import PathJet

_X_UNBOUNDED = 1e8
"""Largest x = s_dot^2 handed to toppra where no row bounds x (its Seidel solver's variable range)."""


@dataclass(frozen=True)
class LinearRows:
    """``lo <= a u + b x <= hi`` at M path positions, k rows each.

    Attributes:
        a: (M, k) coefficient of u = s_ddot.
        b: (M, k) coefficient of x = s_dot^2.
        lo: (k,) lower bounds (``-inf`` for rows that bound x from above only).
        hi: (k,) upper bounds.
        x_only: a is zero and b >= 0: the rows only bound x from above.
        squared: the row's quantity is the square of the limited one (speeds), so the ratio to the
            limit is ``sqrt(b x / hi)``.
        interpolate: hand the rows to toppra interpolated (True) or collocated (False).
    """

    a: np.ndarray
    b: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    x_only: bool
    squared: bool
    interpolate: bool = True


class PathConstraint(Protocol):
    """A limit on the motion along a path, linear in (u, x)."""

    @property
    def name(self) -> str:
        """Short name, as in :func:`~basebot_plan.plan.trajectory.validate` where it has one."""
        ...

    def rows(self, jet: PathJet) -> LinearRows:
        """The constraint's rows at the jet's M path positions."""
        ...


def _robot_frame(q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """B(heading) dq for q, dq (M, 3) -> (M, 3)."""
    return rotate(dq, -q[:, 2])


def _x_rows(b: np.ndarray, bound: float, squared: bool) -> LinearRows:
    b = b.reshape(b.shape[0], -1)
    k = b.shape[1]
    return LinearRows(np.zeros_like(b), b, np.full(k, -np.inf), np.full(k, bound), True, squared)


@dataclass(frozen=True)
class WheelSpeed:
    """Every wheel: abs(M B q' s_dot)_i <= ``max_speed_in_per_s`` (reference §4.5, eq. 38)."""

    max_speed_in_per_s: float
    kinematics: MecanumKinematics
    name: str = "wheel_speed"

    def __post_init__(self) -> None:
        positive_scalar(self.max_speed_in_per_s, "max_speed_in_per_s")

    def rows(self, jet: PathJet) -> LinearRows:
        q, dq = jet.q, jet.dq
        wheel = _robot_frame(q, dq) @ self.kinematics.matrix.T
        return _x_rows(wheel**2, self.max_speed_in_per_s**2, True)


@dataclass(frozen=True)
class TangentialAccel:
    """Acceleration along the path, d|p_dot|/dt = |p'| u + (p'.p''/|p'|) x, in [min, max] (in/s^2)."""

    min_accel_in_per_s2: float
    max_accel_in_per_s2: float
    name: str = "tangential_accel"

    def __post_init__(self) -> None:
        if not self.min_accel_in_per_s2 < 0.0:
            raise ParameterError(f"min_accel_in_per_s2 must be < 0, got {self.min_accel_in_per_s2}")
        positive_scalar(self.max_accel_in_per_s2, "max_accel_in_per_s2")

    def rows(self, jet: PathJet) -> LinearRows:
        dq, ddq = jet.dq, jet.ddq
        speed = np.hypot(dq[:, 0], dq[:, 1])
        b = (dq[:, 0] * ddq[:, 0] + dq[:, 1] * ddq[:, 1]) / speed
        return LinearRows(
            speed[:, None],
            b[:, None],
            np.array([self.min_accel_in_per_s2]),
            np.array([self.max_accel_in_per_s2]),
            False,
            False,
            interpolate=False,
        )


@dataclass(frozen=True)
class AngularSpeed:
    """abs(heading' s_dot) <= ``max_speed_rad_per_s``."""

    max_speed_rad_per_s: float
    name: str = "angular_speed"

    def __post_init__(self) -> None:
        positive_scalar(self.max_speed_rad_per_s, "max_speed_rad_per_s")

    def rows(self, jet: PathJet) -> LinearRows:
        return _x_rows(jet.dq[:, 2] ** 2, self.max_speed_rad_per_s**2, True)


@dataclass(frozen=True)
class AngularAccel:
    """abs(heading' u + heading'' x) <= ``max_accel_rad_per_s2``."""

    max_accel_rad_per_s2: float
    name: str = "angular_accel"

    def __post_init__(self) -> None:
        positive_scalar(self.max_accel_rad_per_s2, "max_accel_rad_per_s2")

    def rows(self, jet: PathJet) -> LinearRows:
        dq, ddq = jet.dq, jet.ddq
        bound = self.max_accel_rad_per_s2
        return LinearRows(dq[:, 2:], ddq[:, 2:], np.array([-bound]), np.array([bound]), False, False)


@dataclass(frozen=True)
class WheelAccel:
    """Every wheel's acceleration, M (B q' u + (B q'' + heading' (B q')_perp) x), within +-max (in/s^2)."""

    max_accel_in_per_s2: float
    kinematics: MecanumKinematics
    name: str = "wheel_accel"

    def __post_init__(self) -> None:
        positive_scalar(self.max_accel_in_per_s2, "max_accel_in_per_s2")

    def rows(self, jet: PathJet) -> LinearRows:
        q, dq, ddq = jet.q, jet.dq, jet.ddq
        v = _robot_frame(q, dq)
        perp = np.column_stack([v[:, 1], -v[:, 0], np.zeros(len(v))])
        b = _robot_frame(q, ddq) + dq[:, 2:] * perp
        m = self.kinematics.matrix.T
        bound = np.full(4, self.max_accel_in_per_s2)
        return LinearRows(v @ m, b @ m, -bound, bound, False, False)


@dataclass(frozen=True)
class LateralAccel:
    """Traction: curvature * |p_dot|^2 = abs(x'y'' - y'x'') / |p'| * x <= ``max_accel_in_per_s2``."""

    max_accel_in_per_s2: float
    name: str = "lateral_accel"

    def __post_init__(self) -> None:
        positive_scalar(self.max_accel_in_per_s2, "max_accel_in_per_s2")

    def rows(self, jet: PathJet) -> LinearRows:
        dq, ddq = jet.dq, jet.ddq
        cross = np.abs(dq[:, 0] * ddq[:, 1] - dq[:, 1] * ddq[:, 0]) / np.hypot(dq[:, 0], dq[:, 1])
        return _x_rows(cross, self.max_accel_in_per_s2, False)


@dataclass(frozen=True)
class SpeedCap:
    """Translational speed |p' s_dot| <= ``max_speed_in_per_s`` for s in [s_start_in, s_end_in].

    For a stretch of path where the robot must go slowly (intaking). s is about the arc length from
    the path's start; :attr:`GeometricPath.knots_s` gives s at each waypoint.
    """

    s_start_in: float
    s_end_in: float
    max_speed_in_per_s: float
    name: str = "speed_cap"

    def __post_init__(self) -> None:
        nonnegative_scalar(self.s_start_in, "s_start_in")
        if not nonnegative_scalar(self.s_end_in, "s_end_in") > self.s_start_in:
            raise ParameterError(f"s_end_in must be > s_start_in ({self.s_start_in}), got {self.s_end_in}")
        positive_scalar(self.max_speed_in_per_s, "max_speed_in_per_s")

    def rows(self, jet: PathJet) -> LinearRows:
        dq = jet.dq
        inside = (jet.s >= self.s_start_in) & (jet.s <= self.s_end_in)
        return _x_rows(np.where(inside, dq[:, 0] ** 2 + dq[:, 1] ** 2, 0.0), self.max_speed_in_per_s**2, True)


def default_constraints(robot: RobotParams | None = None) -> tuple[PathConstraint, ...]:
    """The four limits of reference §4.5 for ``robot`` (tuned BaseBot by default)."""
    robot = robot or RobotParams()
    limits = robot.limits
    kinematics = MecanumKinematics.from_drive(robot.drive)
    return (
        WheelSpeed(limits.max_wheel_speed_in_per_s, kinematics),
        TangentialAccel(limits.min_accel_in_per_s2, limits.max_accel_in_per_s2),
        AngularSpeed(limits.max_angular_speed_rad_per_s),
        AngularAccel(limits.max_angular_accel_rad_per_s2),
    )


class _ToppraRows(LinearConstraint):
    """A :class:`PathConstraint` evaluated on our own path at toppra's grid points."""

    def __init__(self, constraint: PathConstraint, jet: PathJet):
        super().__init__()
        self._constraint = constraint
        self._jet = jet
        self.dof = 3
        self._format_string = f"    {constraint.name}\n"
        self.set_discretization_type(DiscretizationType.Interpolation)
        self.identical = True

    def compute_constraint_params(
        self, path: object, gridpoints: np.ndarray, *args: object, **kwargs: object
    ):
        if not np.array_equal(np.asarray(gridpoints, dtype=float), self._jet.s):
            raise ParameterError("toppra's grid differs from the grid the constraint was evaluated on")
        rows = self._constraint.rows(self._jet)
        if rows.x_only:
            with np.errstate(divide="ignore"):
                x_max = np.min(np.where(rows.b > 0.0, rows.hi / rows.b, _X_UNBOUNDED), axis=1)
            xbound = np.column_stack([np.zeros(len(x_max)), np.minimum(x_max, _X_UNBOUNDED)])
            return None, None, None, None, None, None, xbound
        k = rows.a.shape[1]
        f = np.vstack([np.eye(k), -np.eye(k)])
        g = np.concatenate([rows.hi, -rows.lo])
        if not rows.interpolate:
            return rows.a, rows.b, np.zeros_like(rows.a), f, g, None, None
        return canlinear_colloc_to_interpolate(
            rows.a,
            rows.b,
            np.zeros_like(rows.a),
            f,
            g,
            None,
            None,
            np.asarray(gridpoints, dtype=float),
            identical=True,
        )


def to_toppra(constraint: PathConstraint, jet: PathJet) -> LinearConstraint:
    """``constraint`` at the grid ``jet.s`` as a toppra ``LinearConstraint`` (xbound or canonical rows)."""
    return _ToppraRows(constraint, jet)


def worst_ratio(
    constraints: Sequence[PathConstraint], jet: PathJet, u: np.ndarray, x: np.ndarray
) -> np.ndarray:
    """Worst ratio to the limit over ``constraints`` at states (jet.s, u, x), each (M,) -> (M,).

    A row's ratio is ``(a u + b x) / hi`` when that is >= 0 and ``(a u + b x) / lo`` otherwise;
    speed rows (``squared``) report the square root, so 1.0 means exactly at the limit either way.
    """
    worst = np.zeros(len(jet.s))
    for constraint in constraints:
        rows = constraint.rows(jet)
        value = rows.a * u[:, None] + rows.b * x[:, None]
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(value >= 0.0, value / rows.hi, value / rows.lo)
        ratio = np.nan_to_num(ratio, nan=0.0, posinf=0.0)
        if rows.squared:
            ratio = np.sqrt(np.maximum(ratio, 0.0))
        worst = np.maximum(worst, np.max(ratio, axis=1))
    return worst
