"""A stretch of a planned path as the fewest Bezier curves that follow it within a tolerance.

Pedro Pathing follows one Bezier curve per path; its follower moves on to the next path of a chain at
most once per ``update()`` and resets its controllers there, so a leg made of many short curves stutters
at speed. A leg therefore becomes one line where its chord is within the tolerance, else one curve of
degree n (5 <= n <= :data:`MAX_DEGREE`) where one fits, else two (cut at a waypoint, or at a fraction of
it, where each side fits as one), else it is cut at the middle and each half fitted the same way.

The fit, on u = (s - s_lo) / L in [0, 1] over a stretch of length L of the path p(s): the Bezier curve
B(u) = sum_j C(n, j) u^j (1 - u)^(n - j) P_j. The line (n = 1) is P_0 = p(s_lo), P_1 = p(s_hi). A curve
(n >= 5) matches p and its first two derivatives at both ends, d^k B / du^k = L^k p^(k)(s), which fixes

    P_0 = p(s_lo),  P_1 = P_0 + L p'(s_lo) / n,  P_2 = 2 P_1 - P_0 + L^2 p''(s_lo) / (n (n - 1)),

and the mirror image at the end (P_n, P_(n-1), P_(n-2)); the inner points P_3 .. P_(n-3) are the least
squares solution of B(u_k) = p(s_lo + u_k L) on a uniform grid. The curves of a chain so meet with the
plan's tangent and curvature, and a curve's parameter runs with the path's arc length (which Pedro's
interpolation of the heading in t, and its parametric callbacks, rely on). A fit is accepted when
max_k |B(u_k) - p(s_k)| <= the tolerance on a grid twice as fine: a bound on how far the curve strays
from the plan at the same u, and so from the plan's path.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterError

FIT_TOL_IN = 0.05
"""How far a fitted curve may stray from the planned path (in), point by point at the same u."""

MAX_DEGREE = 14
"""The highest degree tried before a stretch is halved."""

CUT_FRACTIONS = np.array([0.5, 0.4, 0.6, 0.3, 0.7, 0.2, 0.8, 0.1, 0.9])
"""Where a stretch that no one piece fits is tried cut in two, after its waypoints (fractions of it)."""

_FIT_SAMPLES = 65
_CHECK_SAMPLES = 129


def bernstein(n: int, u: np.ndarray) -> np.ndarray:
    """The degree-n Bernstein basis at u (M,) -> (M, n + 1): C(n, j) u^j (1 - u)^(n - j)."""
    j = np.arange(n + 1)
    binom = np.array([math.comb(n, k) for k in j], dtype=float)
    return binom * u[:, None] ** j * (1.0 - u[:, None]) ** (n - j)


def fit_curve(translation, s_lo: float, s_hi: float, degree: int) -> tuple[np.ndarray, float]:
    """The degree-``degree`` fit of ``translation`` on [s_lo, s_hi] (module docstring).

    Args:
        translation: the path's translation, ``translation(s, k)`` -> (M, 2) its k-th derivative in s.
        s_lo, s_hi: the stretch (in), s_lo < s_hi.
        degree: 1 (the chord) or n >= 5.

    Returns:
        ``(control points (n + 1, 2), max error (in) on the check grid)``.
    """
    n = degree
    length = s_hi - s_lo
    if n == 1:
        points = translation(np.array([s_lo, s_hi]), 0)
    else:
        points = _curve_points(translation, s_lo, length, n)
    u = np.linspace(0.0, 1.0, _CHECK_SAMPLES)
    error = np.hypot(*(bernstein(n, u) @ points - translation(s_lo + u * length, 0)).T)
    return points, float(error.max())


def _curve_points(translation, s_lo: float, length: float, n: int) -> np.ndarray:
    """The control points (n + 1, 2) of the degree-n curve (n >= 5) of the module docstring."""
    d_lo = [translation(np.array([s_lo]), k)[0] * length**k for k in range(3)]
    d_hi = [translation(np.array([s_lo + length]), k)[0] * length**k for k in range(3)]
    points = np.zeros((n + 1, 2))
    points[0] = d_lo[0]
    points[1] = points[0] + d_lo[1] / n
    points[2] = 2 * points[1] - points[0] + d_lo[2] / (n * (n - 1))
    points[n] = d_hi[0]
    points[n - 1] = points[n] - d_hi[1] / n
    points[n - 2] = 2 * points[n - 1] - points[n] + d_hi[2] / (n * (n - 1))
    free = np.arange(3, n - 2)
    if free.size:
        u = np.linspace(0.0, 1.0, _FIT_SAMPLES)
        basis = bernstein(n, u)
        fixed = np.setdiff1d(np.arange(n + 1), free)
        rhs = translation(s_lo + u * length, 0) - basis[:, fixed] @ points[fixed]
        points[free] = np.linalg.lstsq(basis[:, free], rhs, rcond=None)[0]
    return points


def fit_pieces(
    translation,
    s_lo: float,
    s_hi: float,
    waypoints_s: np.ndarray,
    tol_in: float = FIT_TOL_IN,
    accept=None,
) -> list[tuple[float, float, np.ndarray]]:
    """The fewest-pieces fit of [s_lo, s_hi]: one piece (:func:`fit_one`) where one fits; else two,
    cut at the first of the candidates (the waypoints of ``waypoints_s`` inside the stretch, then
    :data:`CUT_FRACTIONS` of it) where each side fits as one; else cut at the middle and each half
    fitted the same way.

    Args:
        translation, s_lo, s_hi: as :func:`fit_curve`; waypoints_s: the path's waypoints (in).
        tol_in: how far a piece may stray from the path (in).
        accept: ``accept(lo, hi)`` -> whether [lo, hi] may be one piece at all (the heading the caller
            gives a piece: true where it follows the plan's); ``None``: any.

    Returns:
        ``[(s_lo, s_hi, control points (n + 1, 2)), ...]`` in order, covering the stretch.
    """
    if not s_hi > s_lo:
        raise ParameterError(f"the stretch must be non-empty, got [{s_lo}, {s_hi}]")
    one = fit_one(translation, s_lo, s_hi, tol_in, accept)
    if one is not None:
        return [(s_lo, s_hi, one)]
    inner = waypoints_s[(waypoints_s > s_lo + 1e-6) & (waypoints_s < s_hi - 1e-6)]
    mid = 0.5 * (s_lo + s_hi)
    for cut in [*inner[np.argsort(np.abs(inner - mid))], *(s_lo + CUT_FRACTIONS * (s_hi - s_lo))]:
        left = fit_one(translation, s_lo, float(cut), tol_in, accept)
        right = None if left is None else fit_one(translation, float(cut), s_hi, tol_in, accept)
        if right is not None:
            return [(s_lo, float(cut), left), (float(cut), s_hi, right)]
    return fit_pieces(translation, s_lo, mid, waypoints_s, tol_in, accept) + fit_pieces(
        translation, mid, s_hi, waypoints_s, tol_in, accept
    )


def fit_one(translation, s_lo: float, s_hi: float, tol_in: float, accept=None) -> np.ndarray | None:
    """The control points of the line, else of the curve of the lowest degree in 5..:data:`MAX_DEGREE`,
    that fits [s_lo, s_hi] within ``tol_in``; ``None`` where none does or ``accept`` refuses the
    stretch (:func:`fit_pieces`)."""
    if accept is not None and not accept(s_lo, s_hi):
        return None
    for degree in (1, *range(5, MAX_DEGREE + 1)):
        points, error = fit_curve(translation, s_lo, s_hi, degree)
        if error <= tol_in:
            return points
    return None
