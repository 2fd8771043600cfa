"""The translation of a path: the quintic spline p(s) through the waypoints' (x, y), re-parameterised by
arc length (docs/design.md §4, Paths), for :func:`~basebot_plan.motion.paths.make_path`.

Between waypoints with a given direction of travel (anchors) the curve is one quintic spline; the pieces
meet with p' = that direction and p'' = 0 (C2, RoadRunner's convention), and an end without a direction
is natural (p'' = p''' = 0). The knots are refitted until every segment's Gauss-Legendre arc length
equals its knot interval; then the curve is sampled densely and interpolated again with those arc
lengths as its parameter, so |p'(s)| = 1 to interpolation accuracy. Every curve is kept as a scipy
``PPoly`` (one polynomial per interval), which evaluates any derivative order in one vectorised call.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.interpolate import BSpline, PPoly, make_interp_spline

from ..errors import InfeasiblePathError

_CUSP_ADVICE = "move or add waypoints (for a hairpin, stop there: plan two paths and join them with .then())"
_GAUSS_NODES, _GAUSS_WEIGHTS = np.polynomial.legendre.leggauss(16)
_ARC_LENGTH_ITERATIONS = 12
_ARC_LENGTH_RTOL = 1e-4
_MAX_LENGTH_OVER_CHORD = 10.0
_CUSP_SPEED_RATIO = 0.1
_CUSP_SAMPLES = 1024  # per segment
_REFIT_SAMPLES = 256  # per segment
_REFIT_MIN_POINTS = 8
_REFIT_SPACING_IN = 0.5
_REFIT_TURN_RAD = 0.02
_REFIT_MAX_POINTS = 20_000


def _polynomial_coefficients(spline: BSpline, x: np.ndarray) -> np.ndarray:
    """PPoly coefficients (k + 1, len(x) - 1, 2) of ``spline`` on the breakpoints ``x`` (its knots):
    on [x_i, x_i+1] the polynomial sum_m p^(m)(x_i) (s - x_i)^m / m!, highest power first."""
    k = spline.k
    return np.stack([spline(x[:-1], m) / math.factorial(m) for m in range(k, -1, -1)])


def _hermite_inverse(start_given: bool, end_given: bool) -> np.ndarray:
    """The inverse of the 6 x 6 conditions on a quintic sum_j alpha_j tau^j on [0, 1]: the value at 0,
    then at each end (p', p'') where its tangent is given or (p'', p''') where it is natural, then the
    value at 1."""
    rows = [(0, 0.0), *(((1, 0.0), (2, 0.0)) if start_given else ((2, 0.0), (3, 0.0)))]
    rows += [*(((1, 1.0), (2, 1.0)) if end_given else ((2, 1.0), (3, 1.0))), (0, 1.0)]
    matrix = [[math.perm(j, m) * tau ** (j - m) if j >= m else 0.0 for j in range(6)] for m, tau in rows]
    return np.linalg.inv(np.array(matrix))


_HERMITE_INVERSES = np.stack([_hermite_inverse(s, e) for s in (False, True) for e in (False, True)])
"""(4, 6, 6) :func:`_hermite_inverse` for (start given, end given) at index 2 * start + end."""


def _two_point_pieces(
    knots: np.ndarray, xy: np.ndarray, dirs: list[np.ndarray | None], starts: list[int]
) -> np.ndarray:
    """PPoly coefficients (6, len(starts), 2) of the quintics on the segments ``starts`` (a, a + 1) whose
    ends are both anchors: the unique quintic through both waypoints with p' = the given direction and
    p'' = 0 at a given tangent, p'' = p''' = 0 at a natural end (what make_interp_spline gives on two
    points), solved in tau = (s - s_a) / h so the 6 x 6 systems stay well conditioned."""
    a = np.array(starts)
    h = knots[a + 1] - knots[a]
    given = np.array([d is not None for d in dirs])
    unit = np.array([np.zeros(2) if d is None else d for d in dirs])
    rhs = np.zeros((len(starts), 6, 2))
    rhs[:, 0], rhs[:, 5] = xy[a], xy[a + 1]
    rhs[:, 1], rhs[:, 3] = h[:, None] * unit[a], h[:, None] * unit[a + 1]  # zero where natural
    alpha = _HERMITE_INVERSES[2 * given[a] + given[a + 1]] @ rhs  # (n, 6, 2), alpha_j of tau^j
    scale = h[:, None] ** -np.arange(6.0)[None, :]  # tau^j = (s - s_a)^j / h^j
    return np.moveaxis(alpha * scale[:, :, None], 1, 0)[::-1]


def _shape(knots: np.ndarray, xy: np.ndarray, dirs: list[np.ndarray | None]) -> PPoly:
    """The quintic spline through ``xy`` (N, 2) at ``knots`` (N,) with the unit tangents ``dirs`` (N,
    ``None`` = automatic); an end whose tangent is automatic is natural (zero 2nd and 3rd derivative).

    Between consecutive waypoints with a given tangent (anchors) it is one quintic spline
    (make_interp_spline; closed form for two points); the pieces meet with p' = that direction and
    p'' = 0, so the whole is C2 (RoadRunner's spline convention at a given tangent). Returned as one
    PPoly on ``knots``.
    """
    zero = np.zeros(2)

    def bc(direction: np.ndarray | None) -> list[tuple[int, np.ndarray]]:
        return [(1, direction), (2, zero)] if direction is not None else [(2, zero), (3, zero)]

    anchors = [0, *(i for i in range(1, len(dirs) - 1) if dirs[i] is not None), len(dirs) - 1]
    coeffs = np.empty((6, len(knots) - 1, 2))
    pairs = list(zip(anchors[:-1], anchors[1:], strict=True))
    short = [a for a, b in pairs if b == a + 1]
    if short:
        coeffs[:, short] = _two_point_pieces(knots, xy, dirs, short)
    for a, b in pairs:
        if b > a + 1:
            piece = make_interp_spline(
                knots[a : b + 1], xy[a : b + 1], k=5, bc_type=(bc(dirs[a]), bc(dirs[b]))
            )
            coeffs[:, a:b] = _polynomial_coefficients(piece, knots[a : b + 1])
    return PPoly.construct_fast(coeffs, knots)


def fit_translation(xy: np.ndarray, dirs: list[np.ndarray | None]) -> tuple[PPoly, np.ndarray]:
    """Quintic interpolating spline through xy (N, 2), re-parameterised by arc length.

    ``dirs`` (N,) are the given unit tangents (``None`` = automatic). First the knots are refitted until
    each segment's knot interval equals its arc length; then the curve is sampled at
    :func:`_refit_points` and interpolated again with those arc lengths as its parameter (one C4
    quintic), so |p'(s)| = 1 to interpolation accuracy everywhere. Returns the spline (as a PPoly on the
    refit points) and s (N,) at the waypoints.
    """
    chords = np.hypot(*np.diff(xy, axis=0).T)
    knots = np.concatenate([[0.0], np.cumsum(chords)])
    for _ in range(_ARC_LENGTH_ITERATIONS):
        shape = _shape(knots, xy, dirs)
        lengths = _arc_lengths(shape, knots)
        sane = np.isfinite(lengths) & (lengths > 1e-6) & (lengths < _MAX_LENGTH_OVER_CHORD * chords)
        if not np.all(sane):
            i = int(np.flatnonzero(~sane)[0])
            raise InfeasiblePathError(
                f"cusp between waypoints[{i}] and waypoints[{i + 1}]: no smooth spline "
                f"through the waypoints there; {_CUSP_ADVICE}"
            )
        new_knots = np.concatenate([[0.0], np.cumsum(lengths)])
        converged = np.max(np.abs(new_knots - knots)) <= _ARC_LENGTH_RTOL * new_knots[-1]
        if converged:
            break
        if _ == _ARC_LENGTH_ITERATIONS - 1:
            i = int(np.argmax(np.abs(np.diff(new_knots) - np.diff(knots))))
            raise InfeasiblePathError(
                f"the spline between waypoints[{i}] and waypoints[{i + 1}] does not "
                f"settle (it loops or cusps); {_CUSP_ADVICE}"
            )
        knots = new_knots
    knots = new_knots
    shape = _shape(knots, xy, dirs)
    _check_cusps(shape, knots)
    fine_u = _refit_points(shape, knots)
    fine_s = np.concatenate([[0.0], np.cumsum(_arc_lengths(shape, fine_u))])
    flat = np.flatnonzero(np.diff(fine_s) <= 1e-9 * fine_s[-1])
    if flat.size:
        i = int(np.searchsorted(knots, fine_u[flat[0]], side="right") - 1)
        raise InfeasiblePathError(
            f"cusp between waypoints[{i}] and waypoints[{i + 1}]: the spline turns "
            f"back on itself there; {_CUSP_ADVICE}",
            s=float(fine_s[flat[0]]),
        )
    ends = []
    for u in (knots[0], knots[-1]):
        d1, d2 = shape(u, 1), shape(u, 2)
        speed = math.hypot(*d1)
        tangent = d1 / speed
        ends.append([(1, tangent), (2, (d2 - tangent * (tangent @ d2)) / speed**2)])
    path = make_interp_spline(fine_s, shape(fine_u), k=5, bc_type=(ends[0], ends[1]))
    return PPoly.construct_fast(_polynomial_coefficients(path, fine_s), fine_s), fine_s[
        np.searchsorted(fine_u, knots)
    ]


def _refit_points(shape: PPoly, knots: np.ndarray) -> np.ndarray:
    """Parameters (K,) to refit at: every ``_REFIT_SPACING_IN`` and every ``_REFIT_TURN_RAD`` of turning.

    Dense where the curve turns fast (a hairpin's tip), so that |p'| stays 1 there too; the waypoints'
    knots are among them.
    """
    u = np.linspace(0.0, 1.0, _REFIT_SAMPLES)
    s = knots[:-1, None] + u[None, :] * np.diff(knots)[:, None]  # (segments, samples)
    d1, d2 = shape(s, 1), shape(s, 2)
    speed = np.sqrt(d1[..., 0] ** 2 + d1[..., 1] ** 2)
    turn_rate = np.abs(d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]) / speed**2
    density = speed / _REFIT_SPACING_IN + turn_rate / _REFIT_TURN_RAD
    steps = 0.5 * (density[:, 1:] + density[:, :-1]) * np.diff(s, axis=1)
    count = np.concatenate([np.zeros((len(s), 1)), np.cumsum(steps, axis=1)], axis=1)
    points = []
    for count_i, s_i in zip(count, s, strict=True):
        n = int(np.clip(math.ceil(count_i[-1]), _REFIT_MIN_POINTS, _REFIT_MAX_POINTS))
        points.append(np.interp(np.linspace(0.0, count_i[-1], n, endpoint=False), count_i, s_i))
    return np.concatenate([*points, knots[-1:]])


def _check_cusps(shape: PPoly, knots: np.ndarray) -> None:
    """|dp/du| must stay well above 0 (it averages 1 on every segment): else the direction reverses."""
    u = np.linspace(0.0, 1.0, _CUSP_SAMPLES)
    s = knots[:-1, None] + u[None, :] * np.diff(knots)[:, None]  # (segments, samples)
    d1 = shape(s, 1)
    speed = np.sqrt(d1[..., 0] ** 2 + d1[..., 1] ** 2)
    low = np.flatnonzero(np.min(speed, axis=1) < _CUSP_SPEED_RATIO)
    if low.size:
        i = int(low[0])
        raise InfeasiblePathError(
            f"cusp between waypoints[{i}] and waypoints[{i + 1}]: the spline's direction reverses "
            f"(|dp/ds| = {np.min(speed[i]):.3g}, expected about 1); {_CUSP_ADVICE}, or change the tangents",
            s=float(s[i, np.argmin(speed[i])]),
        )


def _arc_lengths(spline: PPoly, knots: np.ndarray) -> np.ndarray:
    """Arc length of ``spline`` between consecutive ``knots`` (M,) -> (M - 1,), 16-point Gauss-Legendre."""
    half = 0.5 * np.diff(knots)
    mid = 0.5 * (knots[1:] + knots[:-1])
    s = mid[:, None] + half[:, None] * _GAUSS_NODES[None, :]
    d1 = spline(s, 1)
    speed = np.sqrt(d1[..., 0] ** 2 + d1[..., 1] ** 2)
    return half * (speed @ _GAUSS_WEIGHTS)
