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
wheel voltage         :class:`WheelVoltage`: 2 rows per wheel, constant term c      |V_ff| <= P
traction              :class:`TractionAccel`: N rows, a half-polygon                |a_xy| <= mu g
lateral accel (opt.)  b = abs(x'y'' - y'x'') / |p'|, a = 0                           x b <= a_lat
speed cap (opt.)      b = |p'|^2 on [s_start, s_end], else 0; a = 0                  x b <= v_cap^2
====================  ============================================================  ===============

with (B q')_perp = ((B q')_y, -(B q')_x, 0): d/dt B = heading_dot dB/dheading and dB/dheading v =
(v_y, -v_x, 0) in robot coordinates (docs/design.md §6). Rows with a = 0 bound x alone and become toppra
``xbound``; the others become a canonical :class:`toppra.constraint.LinearConstraint` with
``F = [I; -I]`` and ``g = [hi; -lo]`` (finite bounds only), interpolated (each stage's u is also
checked at the next grid point with x_{k+1} = x_k + 2 delta u_k). The tangential row is collocated
instead: with s = arc length its interpolated copy is almost parallel to it (a = 1, b ~ 0 at both
points), and the Seidel solver then reports dense grids (>= 1500 points) as uncontrollable (toppra
issues #14, #244); the timing checks every interval between grid points itself (:func:`worst_ratio`),
which covers what collocation skips. P = (1 - feedforward_power_margin) V_nominal is the voltage the
feedforward may ask of a wheel.
A row may carry a constant term c (``lo <= a u + b x + c <= hi``, toppra's canonical form), and a row with
an infinite bound is one-sided.

Every constraint implements :class:`PathConstraint`: ``rows(jet)`` gives its rows at any s, which
is what :func:`to_toppra` discretises and what :func:`worst_ratio` checks between grid points. A limit
that is not linear in (u, x) (the wheel voltage) is linearised conservatively about a reference profile
and implements :class:`LinearisedConstraint` as well, so the timing can re-linearise it at its own
solution (:func:`~basebot_plan.motion.timing.time_piece`).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Protocol

import numpy as np
from toppra.constraint import DiscretizationType, LinearConstraint
from toppra.constraint.linear_constraint import canlinear_colloc_to_interpolate

from .._checks import finite_array, finite_scalar, nonnegative_scalar, params_or_default, positive_scalar
from ..errors import ParameterError
from ..geometry import rotate_cos_sin
from ..params import RobotParams, check_drivable
from ..robot.feedforward import MotorFeedforward
from ..robot.kinematics import MecanumKinematics
from .paths import PathJet

X_UNBOUNDED = 1e8
"""Largest x = s_dot^2 handed to toppra where no row bounds x (its Seidel solver's variable range)."""
_MIN_REFERENCE_SPEED_IN_PER_S = 0.5
"""Lowest wheel speed a :class:`WheelVoltage` tangent is drawn at (the tangent at 0 is vertical)."""
_ACTIVE_FRACTION = 0.98
"""A linearised row within this fraction of its limit counts as active (binding) for re-linearisation."""


@dataclass(frozen=True)
class LinearRows:
    """``lo <= a u + b x <= hi`` at M path positions, k rows each.

    Attributes:
        a: (M, k) coefficient of u = s_ddot.
        b: (M, k) coefficient of x = s_dot^2.
        lo: (k,) lower bounds (``-inf`` for rows bounded from above only).
        hi: (k,) upper bounds (``inf`` for rows bounded from below only).
        x_only: a is zero and b >= 0: the rows only bound x from above.
        squared: the row's quantity is the square of the limited one (speeds), so the ratio to the
            limit is ``sqrt(b x / hi)``.
        interpolate: hand the rows to toppra interpolated (True) or collocated (False).
        c: (M, k) constant term of each row, or ``None`` for none (the row is ``a u + b x + c``).
    """

    a: np.ndarray
    b: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    x_only: bool
    squared: bool
    interpolate: bool = True
    c: np.ndarray | None = None

    def values(self, u: np.ndarray, x: np.ndarray) -> np.ndarray:
        """``a u + b x + c`` (M, k) at states u, x (M,)."""
        value = self.b * x[:, None] if self.x_only else self.a * u[:, None] + self.b * x[:, None]
        return value if self.c is None else value + self.c

    def ratios(self, u: np.ndarray, x: np.ndarray) -> np.ndarray:
        """(M,) the worst ratio of the rows to their bounds at states u, x (M,) (:func:`worst_ratio`):
        per row the larger of value / hi and value / lo, which for lo <= 0 <= hi is value / hi where the
        value is >= 0 and value / lo where it is negative; 0 for an infinite or zero bound or a NaN value."""
        value = np.ascontiguousarray(self.values(u, x).T)  # (k, M): numpy reduces over a long last axis fast
        with np.errstate(invalid="ignore"):
            ratio = np.fmax(value * _inverse(self.hi), value * _inverse(self.lo))
        ratio = np.fmax.reduce(ratio, axis=0)
        return np.sqrt(np.fmax(ratio, 0.0)) if self.squared else ratio

    def x_upper_bound(self) -> np.ndarray:
        """(M,) the largest x the rows allow at u = 0, at most 1e8 (for ``x_only`` rows: at any u).

        ``(hi - c) / b`` where b > 0 and ``(lo - c) / b`` where b < 0; floored at 0.
        """
        c = 0.0 if self.c is None else self.c
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            bound = np.where(self.b > 0.0, (self.hi - c) / self.b, np.inf)
            if not self.x_only:  # x_only rows have b >= 0: no lower side
                bound = np.minimum(bound, np.where(self.b < 0.0, (self.lo - c) / self.b, np.inf))
        return np.clip(_by_row(np.minimum, bound), 0.0, X_UNBOUNDED)


class PathConstraint(Protocol):
    """A limit on the motion along a path, linear in (u, x)."""

    @property
    def name(self) -> str:
        """Short name, as in :func:`~basebot_plan.motion.validation.validate` where it has one."""
        ...

    def rows(self, jet: PathJet) -> LinearRows:
        """The constraint's rows at the jet's M path positions."""
        ...


class LinearisedConstraint(Protocol):
    """A :class:`PathConstraint` whose rows are a conservative linearisation about a reference profile.

    Every linearisation is conservative (its rows imply the true limit); it is exact where the state
    equals the reference, so the timing re-linearises at its own solution while that gains time.
    """

    @property
    def name(self) -> str: ...

    def rows(self, jet: PathJet) -> LinearRows: ...

    def linearised_at(self, s_in: np.ndarray, x: np.ndarray) -> LinearisedConstraint:
        """The same limit linearised about the profile x(s) (K,) at s_in (K,), linear in s between."""
        ...

    def linearisation_error(self, jet: PathJet, u: np.ndarray, x: np.ndarray) -> np.ndarray:
        """(M,) how much the rows overstate the limited quantity at (u, x) (M,), as a fraction of the
        limit, at rows within 2 % of their limit (0 elsewhere): what re-linearising could gain."""
        ...


def is_path_constraint(value: object) -> bool:
    """``value`` implements :class:`PathConstraint` (a ``name`` and a callable ``rows``)."""
    return isinstance(getattr(value, "name", None), str) and callable(getattr(value, "rows", None))


def is_linearised(value: object) -> bool:
    """``value`` implements :class:`LinearisedConstraint` (``linearised_at`` and ``linearisation_error``)."""
    return callable(getattr(value, "linearised_at", None)) and callable(
        getattr(value, "linearisation_error", None)
    )


def _x_rows(b: np.ndarray, bound: float, squared: bool) -> LinearRows:
    b = b.reshape(b.shape[0], -1)
    k = b.shape[1]
    zero = np.broadcast_to(0.0, b.shape)  # a is zero: a read-only view, not an array to fill
    return LinearRows(zero, b, np.full(k, -np.inf), np.full(k, bound), True, squared)


@dataclass(frozen=True)
class WheelSpeed:
    """Every wheel: abs(M B q' s_dot)_i <= ``max_speed_in_per_s`` (reference §4.5, eq. 38)."""

    max_speed_in_per_s: float
    kinematics: MecanumKinematics
    name: str = "wheel_speed"

    def __post_init__(self) -> None:
        positive_scalar(self.max_speed_in_per_s, "max_speed_in_per_s")

    def rows(self, jet: PathJet) -> LinearRows:
        wheel, _ = wheel_rates(jet, self.kinematics)
        return _x_rows(wheel**2, self.max_speed_in_per_s**2, True)


@dataclass(frozen=True)
class TangentialAccel:
    """Acceleration along the path, d|p_dot|/dt = |p'| u + (p'.p''/|p'|) x, in [min, max] (in/s^2)."""

    min_accel_in_per_s2: float
    max_accel_in_per_s2: float
    name: str = "tangential_accel"

    def __post_init__(self) -> None:
        if not finite_scalar(self.min_accel_in_per_s2, "min_accel_in_per_s2") < 0.0:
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


def wheel_rates(jet: PathJet, kinematics: MecanumKinematics) -> tuple[np.ndarray, np.ndarray]:
    """Wheel speed and acceleration per unit of path motion, each (M, 4) (FL, BL, BR, FR).

    Returns (c, d) with wheel speeds ``c s_dot`` and wheel accelerations ``c u + d x``:
    c = M B q', d = M (B q'' + heading' (B q')_perp) (module docstring). Worked out once per jet and
    kinematics (kept in ``jet.memo``: the wheel-speed and voltage limits both need them), read-only.
    """
    key = ("wheel_rates", kinematics)
    if key not in jet.memo:
        jet.memo[key] = _wheel_rates(jet, kinematics)
    return jet.memo[key]


def _wheel_rates(jet: PathJet, kinematics: MecanumKinematics) -> tuple[np.ndarray, np.ndarray]:
    q, dq, ddq = jet.q, jet.dq, jet.ddq
    cos, sin = np.cos(q[:, 2]), np.sin(q[:, 2])
    vx, vy = rotate_cos_sin(dq[:, 0], dq[:, 1], cos, -sin)
    ax, ay = rotate_cos_sin(ddq[:, 0], ddq[:, 1], cos, -sin)
    w = dq[:, 2]
    m = kinematics.matrix.T
    v = np.column_stack([vx, vy, w])
    b = np.column_stack([ax + w * vy, ay - w * vx, ddq[:, 2]])  # B q'' + heading' (B q')_perp
    rates = v @ m, b @ m
    for array in rates:
        array.flags.writeable = False
    return rates


def _inverse(bounds: np.ndarray) -> np.ndarray:
    """(k, 1) 1 / each bound (k,), 0 for an infinite or zero bound."""
    return np.array([[1.0 / b if math.isfinite(b) and b != 0.0 else 0.0] for b in bounds.tolist()])


def _by_row(ufunc: np.ufunc, values: np.ndarray) -> np.ndarray:
    """(M,) ``ufunc`` (np.maximum, np.minimum) over each row of ``values`` (M, k), column by column:
    numpy reduces a short last axis about ten times slower."""
    return functools.reduce(ufunc, values.T)


@dataclass(frozen=True)
class WheelAccel:
    """Every wheel's acceleration, M (B q' u + (B q'' + heading' (B q')_perp) x), within +-max (in/s^2)."""

    max_accel_in_per_s2: float
    kinematics: MecanumKinematics
    name: str = "wheel_accel"

    def __post_init__(self) -> None:
        positive_scalar(self.max_accel_in_per_s2, "max_accel_in_per_s2")

    def rows(self, jet: PathJet) -> LinearRows:
        c, d = wheel_rates(jet, self.kinematics)
        bound = np.full(4, self.max_accel_in_per_s2)
        return LinearRows(c, d, -bound, bound, False, False)


@dataclass(frozen=True, eq=False)
class WheelVoltage:
    """Every wheel's feedforward voltage within ``max_power`` of the nominal battery (reference eq. 28-30).

    Per wheel i, with c, d of :func:`wheel_rates`, wheel speed v = c s_dot = c sqrt(x) and acceleration
    a = c u + d x, the feedforward asks for volts = kS sign(v) + kV' v + kA' a; the limit is
    |volts| <= P = ``max_power * nominal_battery_volts``. With sigma = sign(c) (the sign of v for every
    x > 0, known at each path position), g = |v| = |c| sqrt(x) >= 0 and
    sigma volts = kS + kV' g + sigma kA' a, the limit is two rows per wheel:

    - motoring (volts along the motion, the side that binds):
      ``sigma kA' (c u + d x) + kS + kV' g <= P``. g is concave in x, so it is bounded above by its
      tangent at a reference speed v_ref = |c| sqrt(x_ref):
      g <= v_ref / 2 + c^2 x / (2 v_ref) (equal at x = x_ref, above it everywhere else), giving
      ``sigma kA' c u + (sigma kA' d + kV' c^2 / (2 v_ref)) x + kS + kV' v_ref / 2 <= P``.
    - braking (volts against the motion): ``sigma kA' (c u + d x) + kV' g >= -P`` without kS, which
      also covers the sample where the wheel stops (sign(0) = 0: volts = kA' a). g is bounded below
      by its chord x c^2 / v_max (equal at g = 0 and g = v_max, below it for g <= v_max, which the
      wheel-speed limit keeps): ``sigma kA' c u + (sigma kA' d + kV' c^2 / v_max) x >= -P``.

    Both rows imply the true limit (they are conservative) for any v_ref > 0; where c = 0 the wheel
    stands still (volts = kA' d x) and the rows drop kS and g. The tangent is drawn at the reference
    profile ``reference_x`` (x at ``reference_s_in``, linear in s between), by default at the
    wheel-speed bound x = (v_max / max_i |c_i|)^2; :func:`~basebot_plan.motion.timing.time_piece`
    re-linearises at its own solution until the rows that bind are within 0.1 % of the true voltage.

    Attributes:
        feedforward: kS, kV', kA' in inch units (:meth:`MotorFeedforward.from_params`).
        nominal_battery_volts: V the powers are computed at (``FeedforwardParams.nominal_battery_volts``).
        max_power: 1 - margin, the largest |power| (``MotionLimits.feedforward_power_margin``).
        max_wheel_speed_in_per_s: v_max of the chord (the wheel-speed limit, which must also hold).
        kinematics: the drive's M.
        reference_s_in, reference_x: (K,) the reference profile, or ``None`` for the wheel-speed bound.
    """

    feedforward: MotorFeedforward
    nominal_battery_volts: float
    max_power: float
    max_wheel_speed_in_per_s: float
    kinematics: MecanumKinematics
    reference_s_in: np.ndarray | None = None
    reference_x: np.ndarray | None = None
    name: str = "wheel_power"

    def __post_init__(self) -> None:
        if not isinstance(self.feedforward, MotorFeedforward):
            raise ParameterError(
                f"feedforward must be a MotorFeedforward, got {type(self.feedforward).__name__}"
            )
        positive_scalar(self.nominal_battery_volts, "nominal_battery_volts")
        if not 0.0 < positive_scalar(self.max_power, "max_power") <= 1.0:
            raise ParameterError(f"max_power must be in (0, 1], got {self.max_power}")
        positive_scalar(self.max_wheel_speed_in_per_s, "max_wheel_speed_in_per_s")
        if (self.reference_s_in is None) != (self.reference_x is None):
            raise ParameterError("reference_s_in and reference_x must be given together")
        if self.reference_s_in is not None:
            s_ref = finite_array(self.reference_s_in, "reference_s_in")
            x_ref = finite_array(self.reference_x, "reference_x")
            if s_ref.ndim != 1 or s_ref.shape != x_ref.shape or s_ref.size < 2:
                raise ParameterError(
                    f"reference_s_in and reference_x must be (K,) arrays of one size K >= 2, got shapes "
                    f"{s_ref.shape} and {x_ref.shape}"
                )
            if np.any(np.diff(s_ref) <= 0.0) or np.any(x_ref < 0.0):
                raise ParameterError("reference_s_in must increase and reference_x must be >= 0")

    @classmethod
    def from_robot(cls, robot: RobotParams | None = None) -> WheelVoltage:
        """The limit of ``robot`` (the tuned BaseBot by default): its feedforward, nominal battery,
        ``1 - feedforward_power_margin`` and wheel-speed limit."""
        robot = params_or_default(robot, RobotParams, "robot")
        return cls(
            MotorFeedforward.from_params(robot),
            robot.feedforward.nominal_battery_volts,
            1.0 - robot.limits.feedforward_power_margin,
            robot.limits.max_wheel_speed_in_per_s,
            MecanumKinematics.from_drive(robot.drive),
        )

    @property
    def max_volts(self) -> float:
        """P = max_power * nominal_battery_volts (V)."""
        return self.max_power * self.nominal_battery_volts

    def _reference_speeds(self, jet: PathJet, c: np.ndarray) -> np.ndarray:
        """v_ref (M, 4): each wheel's speed on the reference profile, at least 0.5 in/s."""
        v_max = self.max_wheel_speed_in_per_s
        if self.reference_x is None:
            v_ref = v_max * np.abs(c) / _by_row(np.maximum, np.abs(c))[:, None]
        else:
            x_ref = np.interp(jet.s, self.reference_s_in, self.reference_x)
            v_ref = np.abs(c) * np.sqrt(x_ref)[:, None]
        return np.clip(v_ref, _MIN_REFERENCE_SPEED_IN_PER_S, v_max)

    def rows(self, jet: PathJet) -> LinearRows:
        c, d = wheel_rates(jet, self.kinematics)
        return self._rows(c, d, self._reference_speeds(jet, c))

    def _rows(self, c: np.ndarray, d: np.ndarray, v_ref: np.ndarray) -> LinearRows:
        """The rows from :func:`wheel_rates`' c, d and the reference speeds v_ref, each (M, 4)."""
        ff, p_max, v_max = self.feedforward, self.max_volts, self.max_wheel_speed_in_per_s
        ka, kv = ff.ka_volts_per_in_per_s2, ff.kv_volts_per_in_per_s
        side_ka = np.where(c < 0.0, -ka, ka)  # sign(c) kA', +kA' where the wheel stands still
        kv_c2 = kv * c**2
        b_side = side_ka * d
        a, b, const = np.empty((len(c), 8)), np.empty((len(c), 8)), np.zeros((len(c), 8))
        a[:, :4] = a[:, 4:] = side_ka * c
        b[:, :4] = b_side + kv_c2 / (2.0 * v_ref)
        b[:, 4:] = b_side + kv_c2 / v_max
        const[:, :4] = np.where(c != 0.0, ff.ks_volts + 0.5 * kv * v_ref, 0.0)
        inf, bound = np.full(4, np.inf), np.full(4, p_max)
        return LinearRows(
            a, b, np.concatenate([-inf, -bound]), np.concatenate([bound, inf]), False, False, c=const
        )

    def linearised_at(self, s_in: np.ndarray, x: np.ndarray) -> WheelVoltage:
        """The limit with its tangents drawn at the profile x(s_in) (both (K,))."""
        return replace(
            self, reference_s_in=np.asarray(s_in, dtype=float), reference_x=np.asarray(x, dtype=float)
        )

    def linearisation_error(self, jet: PathJet, u: np.ndarray, x: np.ndarray) -> np.ndarray:
        """The tangent's overstatement kV' (v_ref - g)^2 / (2 v_ref) over P, at motoring rows within 2 %
        of the limit; (M,)."""
        c, d = wheel_rates(jet, self.kinematics)
        v_ref = self._reference_speeds(jet, c)
        g = np.abs(c) * np.sqrt(np.maximum(x, 0.0))[:, None]
        error = self.feedforward.kv_volts_per_in_per_s * (v_ref - g) ** 2 / (2.0 * v_ref) / self.max_volts
        motoring = self._rows(c, d, v_ref).values(u, x)[:, :4]
        active = (motoring >= _ACTIVE_FRACTION * self.max_volts) & (c != 0.0)
        return _by_row(np.maximum, np.where(active, error, 0.0))


@dataclass(frozen=True)
class TractionAccel:
    """Traction: the total horizontal acceleration |p' u + p'' x| <= ``max_accel_in_per_s2`` (mu g).

    In the path's frame, with t = p'/|p'| and n its left normal, the acceleration has a tangential part
    a_t = |p'| u + (t.p'') x and a normal part a_n = (n.p'') x, and |a|^2 = a_t^2 + a_n^2: a disk of
    radius R = mu g, a second-order cone in (u, x). Since x >= 0, w = |n.p''| x >= 0 and only the half
    disk w >= 0 matters. It is replaced by the inscribed half-polygon with vertices at the angles
    k pi / N, k = 0..N, on the circle (N = ``sides``): N rows
    ``cos(th_j) a_t + sin(th_j) w <= R cos(pi / (2 N))``, th_j = (j + 1/2) pi / N, which imply |a| <= R
    (conservative by at most 1 - cos(pi / (2 N)), 1.9 % for N = 8, and exact for purely tangential
    or purely normal acceleration). Interpolated: unlike the tangential row, its rows are not nearly
    parallel to their copies at the next grid point, and collocated they slip by about 1 % between
    grid points in tight curves.
    """

    max_accel_in_per_s2: float
    sides: int = 8
    name: str = "traction_accel"

    def __post_init__(self) -> None:
        positive_scalar(self.max_accel_in_per_s2, "max_accel_in_per_s2")
        if isinstance(self.sides, bool) or not isinstance(self.sides, int) or not 2 <= self.sides <= 64:
            raise ParameterError(f"sides must be an int in [2, 64], got {self.sides!r}")

    def rows(self, jet: PathJet) -> LinearRows:
        dq, ddq = jet.dq, jet.ddq
        speed = np.hypot(dq[:, 0], dq[:, 1])
        along = (dq[:, 0] * ddq[:, 0] + dq[:, 1] * ddq[:, 1]) / speed
        across = np.abs(dq[:, 0] * ddq[:, 1] - dq[:, 1] * ddq[:, 0]) / speed
        theta = (np.arange(self.sides) + 0.5) * math.pi / self.sides
        cos, sin = np.cos(theta), np.sin(theta)
        bound = self.max_accel_in_per_s2 * math.cos(0.5 * math.pi / self.sides)
        return LinearRows(
            speed[:, None] * cos[None, :],
            along[:, None] * cos[None, :] + across[:, None] * sin[None, :],
            np.full(self.sides, -np.inf),
            np.full(self.sides, bound),
            False,
            False,
            interpolate=True,
        )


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
    """The limits a path is timed within, for ``robot`` (tuned BaseBot by default).

    The four of reference §4.5 (wheel speed, tangential acceleration, angular speed and acceleration),
    then what keeps the path drivable (docs/design.md §4): every wheel's feedforward voltage
    (:class:`WheelVoltage`) and the traction limit mu g on the total acceleration (:class:`TractionAccel`).

    Raises:
        ParameterError: ``robot`` is not a RobotParams, or its drive cannot move within the planning
            voltage (:func:`~basebot_plan.params.check_drivable`, naming the feedforward value).
    """
    robot = check_drivable(params_or_default(robot, RobotParams, "robot"))
    limits = robot.limits
    kinematics = MecanumKinematics.from_drive(robot.drive)
    return (
        WheelSpeed(limits.max_wheel_speed_in_per_s, kinematics),
        TangentialAccel(limits.min_accel_in_per_s2, limits.max_accel_in_per_s2),
        AngularSpeed(limits.max_angular_speed_rad_per_s),
        AngularAccel(limits.max_angular_accel_rad_per_s2),
        WheelVoltage.from_robot(robot),
        TractionAccel(robot.max_traction_accel_in_per_s2),
    )


class _ToppraRows(LinearConstraint):
    """:class:`PathConstraint` s evaluated on our own path at toppra's grid points, as one toppra
    constraint: their x-bounds (the smallest, when every row bounds x alone) or their canonical rows side
    by side (all interpolated or all collocated, as the first one's rows say)."""

    def __init__(
        self, constraints: Sequence[PathConstraint], jet: PathJet, rows: Sequence[LinearRows | None]
    ):
        super().__init__()
        self._constraints = tuple(constraints)
        self._jet = jet
        self._rows = tuple(rows)
        self.dof = 3
        self._format_string = "".join(f"    {c.name}\n" for c in self._constraints)
        self.set_discretization_type(DiscretizationType.Interpolation)
        self.identical = True

    def compute_constraint_params(
        self, path: object, gridpoints: np.ndarray, *args: object, **kwargs: object
    ):
        if not np.array_equal(np.asarray(gridpoints, dtype=float), self._jet.s):
            raise ParameterError("toppra's grid differs from the grid the constraint was evaluated on")
        rows = [
            c.rows(self._jet) if r is None else r for c, r in zip(self._constraints, self._rows, strict=True)
        ]
        if all(r.x_only for r in rows):
            x_max = np.min([r.x_upper_bound() for r in rows], axis=0)
            return None, None, None, None, None, None, np.column_stack([np.zeros(len(x_max)), x_max])
        a = np.hstack([r.a for r in rows])
        hi, lo = np.concatenate([r.hi for r in rows]), np.concatenate([r.lo for r in rows])
        eye = np.eye(a.shape[1])
        upper, lower = np.isfinite(hi), np.isfinite(lo)
        f = np.vstack([eye[upper], -eye[lower]])
        g = np.concatenate([hi[upper], -lo[lower]])
        b = np.hstack([r.b for r in rows])
        c = np.hstack([np.zeros_like(r.a) if r.c is None else r.c for r in rows])
        if not rows[0].interpolate:
            return a, b, c, f, g, None, None
        return canlinear_colloc_to_interpolate(
            a, b, c, f, g, None, None, np.asarray(gridpoints, dtype=float), identical=True
        )


def to_toppra(constraint: PathConstraint, jet: PathJet, rows: LinearRows | None = None) -> LinearConstraint:
    """``constraint`` at the grid ``jet.s`` as a toppra ``LinearConstraint`` (xbound or canonical rows);
    ``rows``: its rows on that grid if already computed."""
    return _ToppraRows((constraint,), jet, (rows,))


def to_toppra_merged(
    constraints: Sequence[PathConstraint], jet: PathJet, rows: Sequence[LinearRows]
) -> list[LinearConstraint]:
    """``constraints`` with their ``rows`` on the grid ``jet.s`` as at most three toppra constraints: every
    x-bound in one (their minimum), the collocated rows in one and the interpolated rows in one. The same
    rows as :func:`to_toppra` of each, so the same solution; toppra's set-up costs per constraint."""
    groups: dict[tuple[bool, bool], list[int]] = {}
    for i, r in enumerate(rows):
        groups.setdefault((r.x_only, r.x_only or r.interpolate), []).append(i)
    return [
        _ToppraRows([constraints[i] for i in group], jet, [rows[i] for i in group])
        for group in groups.values()
    ]


def worst_ratio(
    constraints: Sequence[PathConstraint], jet: PathJet, u: np.ndarray, x: np.ndarray
) -> np.ndarray:
    """Worst ratio to the limit over ``constraints`` at states (jet.s, u, x), each (M,) -> (M,).

    A row's ratio is ``(a u + b x + c) / hi`` when that is >= 0 and ``(a u + b x + c) / lo`` otherwise
    (for lo <= 0 <= hi; 0 on a side without a bound, or with a zero bound, and where the row is NaN;
    :meth:`LinearRows.ratios`); speed rows (``squared``) report the square root, so 1.0 means exactly at
    the limit either way.
    """
    worst = np.zeros(len(jet.s))
    for constraint in constraints:
        worst = np.fmax(worst, constraint.rows(jet).ratios(u, x))
    return worst
