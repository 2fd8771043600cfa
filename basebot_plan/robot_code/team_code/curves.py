"""The team's path as its library draws it, on the arc length s, for toppra, ``validate`` and the field
check: q(s) = (x_in, y_in, heading_rad) and its s-derivatives, field frame.

Translation. Every piece is a Bezier curve p(t), t in [0, 1], of any degree (Pedro's ``BezierLine`` and
``BezierCurve``; RoadRunner's lines, and its ``splineTo`` quintic Hermite as its six Bezier points,
:func:`hermite_quintic_points`). Its derivatives are Bezier curves of the control points' forward
differences, d^k p/dt^k = n!/(n-k)! sum_j B_{j,n-k}(t) Delta^k P_j, on
:func:`~basebot_plan.robot_code.bezier_fit.bernstein`. The arc length s(t) = int_0^t |p'| is Gauss-Legendre
quadrature (8 nodes on each of 64 intervals), t(s) its inverse by Newton's method, and the derivatives in
s follow by the chain rule with sigma = |p'|, sigma' = p'.p''/sigma:

    p_s = p'/sigma,   p_ss = (p'' sigma - p' sigma') / sigma^3,   p_sss = (d p_ss / dt) / sigma,

and a heading given in t (Pedro's) as h_s = h_t / sigma, h_ss = (h_tt - h_s sigma') / sigma^2.

Heading (one :class:`HeadingSpec` per piece): RoadRunner's tangent (the tangent plus a fixed offset),
constant, linear in s (``LinearHeadingPath``) and quintic-spline in s (``SplineHeadingPath``); Pedro's
constant, tangent (reversed: + pi), linear in its parameter t up to an end time, and facing a point. An
angle of a vector d(s) has the derivatives theta_s = (d x d_s) / |d|^2 and
theta_ss = (d x d_ss) / |d|^2 - 2 (d x d_s)(d . d_s) / |d|^4 (:func:`angle_derivatives`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...geometry import turn_offset
from ...motion.paths import PathJet
from ..bezier_fit import bernstein

_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)
_INTERVALS = 64
_NEWTON_STEPS = 4


def hermite_quintic_points(p0: np.ndarray, d0: np.ndarray, p1: np.ndarray, d1: np.ndarray) -> np.ndarray:
    """The six Bezier points (6, 2) of the quintic from ``p0`` with first derivative ``d0`` to ``p1`` with
    ``d1`` (in t in [0, 1]), second derivatives zero at both ends: RoadRunner 1.0's ``splineTo``
    (``QuinticSpline1d`` from ``(pos, deriv, 0)`` at both ends, ``Builders.kt``). A quintic's Bezier
    points from its end jets: P1 = p0 + d0/5, P2 = p0 + 2 d0/5 + a0/20, and mirrored at the end."""
    p0, d0, p1, d1 = (np.asarray(v, dtype=float) for v in (p0, d0, p1, d1))
    return np.array([p0, p0 + d0 / 5.0, p0 + 2.0 * d0 / 5.0, p1 - 2.0 * d1 / 5.0, p1 - d1 / 5.0, p1])


def bezier_derivative(points: np.ndarray, t: np.ndarray, k: int) -> np.ndarray:
    """d^k p / dt^k of the Bezier curve with ``points`` (n + 1, 2) at t (M,) -> (M, 2) (zero for k > n)."""
    n = len(points) - 1
    if k > n:
        return np.zeros((len(t), 2))
    diffs = np.diff(points, n=k, axis=0) * (math.factorial(n) / math.factorial(n - k))
    return bernstein(n - k, t) @ diffs


def angle_derivatives(d0: np.ndarray, d1: np.ndarray, d2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(theta_s, theta_ss) (M,) of the angle of a vector d (M, 2) with derivatives d1, d2 (module
    docstring)."""
    n2 = np.einsum("ij,ij->i", d0, d0)
    cross1 = d0[:, 0] * d1[:, 1] - d0[:, 1] * d1[:, 0]
    cross2 = d0[:, 0] * d2[:, 1] - d0[:, 1] * d2[:, 0]
    dot1 = np.einsum("ij,ij->i", d0, d1)
    return cross1 / n2, cross2 / n2 - 2.0 * cross1 * dot1 / n2**2


@dataclass(frozen=True)
class HeadingSpec:
    """One piece's heading, unwrapped (rad).

    Attributes:
        kind: ``"tangent"`` (the tangent's angle + ``offset``, on the branch of ``start``), ``"constant"``
            (``start``), ``"linear_s"`` (``start + delta * s / L``), ``"spline_s"`` (``start + sum_k
            coeffs[k] u^k``, u = s / L, RoadRunner's ``SplineHeadingPath``), ``"linear_t"`` (``start +
            delta * min(t / end_t, 1)``, Pedro's linear interpolation), ``"facing"`` (toward ``point``).
        start: the heading at the piece's start.
        delta: the turn of a linear heading.
        offset: the tangent heading's offset (rad).
        coeffs: the spline heading's quintic in u, power basis (6,).
        end_t: Pedro's end time of a linear interpolation.
        point: the point a facing heading looks at (field frame, in).
    """

    kind: str
    start: float
    delta: float = 0.0
    offset: float = 0.0
    coeffs: tuple[float, ...] = ()
    end_t: float = 1.0
    point: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class Piece:
    """One Bezier piece (``points`` (n + 1, 2), field frame) with its heading, and where it came from
    (the team file's ``line`` and ``call``)."""

    points: np.ndarray
    heading: HeadingSpec
    line: int = 0
    call: str = ""


class PieceGeometry:
    """A piece on its arc length: the (t, s) table and the inverse s -> t (module docstring)."""

    def __init__(self, piece: Piece):
        self.piece = piece
        edges = np.linspace(0.0, 1.0, _INTERVALS + 1)
        self.t_table = edges
        self.s_table = np.concatenate([[0.0], np.cumsum(self._integral(edges[:-1], edges[1:]))])
        self.length_in = float(self.s_table[-1])

    def speed(self, t: np.ndarray) -> np.ndarray:
        return np.hypot(*bezier_derivative(self.piece.points, t, 1).T)

    def _integral(self, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        half = 0.5 * (hi - lo)
        nodes = 0.5 * (hi + lo)[:, None] + half[:, None] * _GL_X[None, :]
        return half * (self.speed(nodes.ravel()).reshape(nodes.shape) @ _GL_W)

    def t_of_s(self, s: np.ndarray) -> np.ndarray:
        """t (M,) at arc lengths s (M,) in [0, length_in]."""
        s = np.clip(s, 0.0, self.length_in)
        k = np.clip(np.searchsorted(self.s_table, s, side="right") - 1, 0, _INTERVALS - 1)
        lo_s, hi_s = self.s_table[k], self.s_table[k + 1]
        lo_t, hi_t = self.t_table[k], self.t_table[k + 1]
        t = lo_t + (hi_t - lo_t) * (s - lo_s) / np.where(hi_s > lo_s, hi_s - lo_s, 1.0)
        for _ in range(_NEWTON_STEPS):
            t = np.clip(t - (lo_s + self._integral(lo_t, t) - s) / self.speed(t), lo_t, hi_t)
        return t

    def translation_derivatives(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """p_s, p_ss, p_sss (each (M, 2)) at the piece's arc lengths s (M,)."""
        t = self.t_of_s(s)
        d = [bezier_derivative(self.piece.points, t, k) for k in range(1, 4)]
        return _in_arclength(*d)[:3]

    def derivatives(self, s: np.ndarray, reference: np.ndarray | None = None):
        """q, q_s, q_ss (each (M, 3)) at the piece's arc lengths s (M,); ``reference`` (M,) picks the turn
        of an angle-valued heading (default: the piece's start heading)."""
        t = self.t_of_s(s)
        pts = self.piece.points
        d = [bezier_derivative(pts, t, k) for k in range(4)]
        p_s, p_ss, p_sss, sigma, sigma_t = _in_arclength(d[1], d[2], d[3])
        h, h_s, h_ss = self._heading(s, t, d[0], p_s, p_ss, p_sss, sigma, sigma_t, reference)
        return (
            np.column_stack([d[0], h]),
            np.column_stack([p_s, h_s]),
            np.column_stack([p_ss, h_ss]),
        )

    def _heading(self, s, t, p, p_s, p_ss, p_sss, sigma, sigma_t, reference):
        spec = self.piece.heading
        zero = np.zeros(len(s))
        if spec.kind == "constant":
            return zero + spec.start, zero, zero
        if spec.kind == "linear_s":
            return spec.start + spec.delta * s / self.length_in, zero + spec.delta / self.length_in, zero
        if spec.kind == "spline_s":
            poly = np.polynomial.Polynomial(spec.coeffs)
            u = s / self.length_in
            return (
                spec.start + poly(u),
                poly.deriv(1)(u) / self.length_in,
                poly.deriv(2)(u) / self.length_in**2,
            )
        if spec.kind == "linear_t":
            moving = t < spec.end_t
            h_t = np.where(moving, spec.delta / spec.end_t, 0.0)
            h = spec.start + spec.delta * np.minimum(t / spec.end_t, 1.0)
            h_s = h_t / sigma
            return h, h_s, -h_s * sigma_t / sigma**2
        if spec.kind == "tangent":
            d0, d1, d2 = p_s, p_ss, p_sss
            raw = np.arctan2(p_s[:, 1], p_s[:, 0]) + spec.offset
        else:  # facing a point
            d0 = np.asarray(spec.point, dtype=float) - p
            d1, d2 = -p_s, -p_ss
            raw = np.arctan2(d0[:, 1], d0[:, 0])
        h_s, h_ss = angle_derivatives(d0, d1, d2)
        ref = np.full(len(s), spec.start) if reference is None else reference
        return raw + turn_offset(raw, ref), h_s, h_ss


def _in_arclength(v: np.ndarray, a: np.ndarray, j: np.ndarray):
    """p_s, p_ss, p_sss (each (M, 2)), sigma and sigma_t (M,) from p', p'', p''' in t (module docstring)."""
    sigma = np.hypot(v[:, 0], v[:, 1])
    va = np.einsum("ij,ij->i", v, a)
    sigma_t = va / sigma
    sigma_tt = (np.einsum("ij,ij->i", a, a) + np.einsum("ij,ij->i", v, j)) / sigma - va**2 / sigma**3
    s1, s2 = sigma[:, None], sigma_t[:, None]
    p_s = v / s1
    g = (a * s1 - v * s2) / s1**3  # p_ss
    g_t = (j * s1 - v * sigma_tt[:, None]) / s1**3 - 3.0 * (a * s1 - v * s2) * s2 / s1**4
    return p_s, g, g_t / s1, sigma, sigma_t


class TeamPath:
    """The pieces of one drive from rest to rest, end to end on the arc length s (in): the path
    protocol toppra's timing reads (``derivatives``, ``jet``, ``eval``, ``deriv``, ``knots_s``,
    ``length_in``).

    Attributes:
        pieces: the pieces, in order.
        knots_s: (P + 1,) s at each piece's start and at the end.
    """

    def __init__(self, pieces: tuple[Piece, ...]):
        self.pieces = tuple(pieces)
        self._geometry = tuple(PieceGeometry(p) for p in self.pieces)
        lengths = [g.length_in for g in self._geometry]
        self.knots_s = np.concatenate([[0.0], np.cumsum(lengths)])
        samples = [np.linspace(0.0, g.length_in, 33) for g in self._geometry]
        # the continuous heading on a coarse table, to pick the turn of angle-valued headings
        table_s, table_h = [], []
        for k, (g, s) in enumerate(zip(self._geometry, samples, strict=True)):
            q = g.derivatives(s)[0]
            h = np.unwrap(q[:, 2]) + (turn_offset(q[0, 2], self.pieces[k].heading.start))
            table_s.append(s + self.knots_s[k])
            table_h.append(h)
        self._table_s = np.concatenate(table_s)
        self._table_h = np.concatenate(table_h)

    @property
    def length_in(self) -> float:
        """The path's length (in)."""
        return float(self.knots_s[-1])

    def geometry(self, k: int) -> PieceGeometry:
        """Piece k on its own arc length."""
        return self._geometry[k]

    def derivatives(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q, q_s, q_ss (each (M, 3)) at s (M,), clipped to the path."""
        s = np.clip(np.asarray(s, dtype=float).reshape(-1), 0.0, self.length_in)
        which = np.clip(np.searchsorted(self.knots_s, s, side="right") - 1, 0, len(self.pieces) - 1)
        out = [np.empty((len(s), 3)) for _ in range(3)]
        reference = np.interp(s, self._table_s, self._table_h)
        for k, geometry in enumerate(self._geometry):
            mask = which == k
            if np.any(mask):
                values = geometry.derivatives(s[mask] - self.knots_s[k], reference[mask])
                for o, v in zip(out, values, strict=True):
                    o[mask] = v
        return out[0], out[1], out[2]

    def eval(self, s: np.ndarray) -> np.ndarray:
        """q(s) (M, 3)."""
        return self.derivatives(s)[0]

    def deriv(self, s: np.ndarray, order: int) -> np.ndarray:
        """d^order q / ds^order (M, 3), order 0, 1 or 2."""
        return self.derivatives(s)[order]

    def jet(self, s: np.ndarray) -> PathJet:
        """q, q', q'' at s (M,) as a :class:`~basebot_plan.motion.paths.PathJet` (s clipped)."""
        s = np.clip(np.asarray(s, dtype=float).reshape(-1), 0.0, self.length_in)
        return PathJet(s, *self.derivatives(s))
