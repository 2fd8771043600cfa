"""Geometric paths q(s) = (x(s), y(s), heading(s)) through waypoints, with heading modes (docs/design.md §4).

Translation is a C2 cubic spline through the waypoints' (x, y), one cubic per segment, in a parameter
s (in) that is close to translational arc length: the knots are refitted until every segment's arc
length (Gauss-Legendre quadrature) equals its knot interval, so |p'(s)| is about 1 and averages to 1
on every segment. The ends are natural (p'' = 0) unless a start or end tangent direction is given
(clamped, p' = (cos, sin) of that direction).

The heading is chosen per segment by a heading mode:

- :class:`Tangent` (``offset_rad``): heading = atan2(y', x') + offset; ``Tangent(math.pi)``
  drives the path backwards.
  heading' = (x'y'' - y'x'') / |p'|^2,
  heading'' = (x'y''' - y'x''') / |p'|^2 - 2 (x'y'' - y'x'')(x'x'' + y'y'') / |p'|^4.
- :class:`Face` (``point_field``, ``offset_rad``): always toward a field point (the goal):
  with d = (px - x, py - y), heading = atan2(d_y, d_x) + offset, d' = -p', d'' = -p'',
  heading' = (d_x d_y' - d_y d_x') / |d|^2,
  heading'' = (d_x d_y'' - d_y d_x'') / |d|^2 - 2 (d_x d_y' - d_y d_x')(d_x d_x' + d_y d_y') / |d|^4.
- :class:`Constant`: the heading the segment starts with.
- :class:`Linear`: linear in s from the start heading to the end waypoint's heading.
- :class:`Spline` (the default): a C2 cubic spline in s through the waypoints' headings over each run
  of consecutive spline segments; natural at the path's ends, clamped to the neighbouring segment's
  heading' where the run meets another mode (so the heading stays C1 there).

Headings are unwrapped: each waypoint's heading is moved by whole turns to the nearest of the heading
before it, and derived (tangent, face) headings are made continuous along the path.

Every path starts at its first waypoint's heading (the robot's pose). Where the first segment's
heading comes from the geometry (tangent, face), the path *blends* from it into the mode's heading
h_m(s) instead of jumping (docs/design.md §4):

    heading(s) = h_m(s) + delta0 b(s / s_b) for s < s_b, h_m(s) after,
    delta0 = wrap(heading of waypoints[0] - h_m(0)) in [-pi, pi],
    b(u) = 1 - (10 u^3 - 15 u^4 + 6 u^5), b'(u) = -30 u^2 (1 - u)^2, b''(u) = -60 u (1 - u)(1 - 2 u),
    s_b = min(s_run, max(12 in, 72 in/rad * |delta0|)),

b the quintic smoothstep from 1 to 0 and s_run the end of the leading run of tangent and face
segments. b' = b'' = 0 at u = 0 and 1, so heading' and heading'' stay continuous (no break); the blend
adds delta0 b'(u) / s_b and delta0 b''(u) / s_b^2 to them, at most 15/8 |delta0| / s_b <= 0.026 rad/in
to the rate unless s_run cuts the blend short. The timing holds |omega|, |alpha| and the wheel limits
through it like anywhere else (the heading is part of the path); a blend that cannot be timed raises
InfeasiblePathError. Tangent and face paths end on their mode's heading, not on the last waypoint's:
that is what the mode asks for, and derived segments use no other waypoint's heading. A constant
segment holds the heading it starts with (the first waypoint's on the first segment); linear and
spline segments start at it already.

Where heading' jumps (for example a linear segment meets a tangent one) the path has a *break*: the
robot has to stop there, because an angular speed cannot jump. :attr:`GeometricPath.breaks_s` lists
them; the timing stops the robot at each one.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import CubicSpline, PPoly

from .._checks import MAX_HEADING_RAD, MAX_POSITION_IN, finite_array, finite_scalar, numeric_array
from ..errors import InfeasiblePathError, ParameterError
from ..geometry import turn_offset, wrap_angle_float
from .path_spline import fit_translation

FIELD_HALF_SIZE_IN = 72.0
"""The field's walls are at x, y = +-72 in (docs/design.md §1)."""
_ON_THE_WALL_IN = 1e-9
"""A waypoint on a wall stays on it: the spline's rounding there is not leaving the field."""

_SAMPLES_PER_SEGMENT = 64
_MIN_FACE_DISTANCE_IN = 1.0
_BREAK_TOL_RAD_PER_IN = 1e-7
_BLEND_MIN_IN = 12.0
_BLEND_IN_PER_RAD = 72.0
_BLEND_MIN_RAD = 1e-9


@dataclass(frozen=True)
class Tangent:
    """Heading along the path's direction of travel, plus ``offset_rad`` (pi = driving backwards)."""

    offset_rad: float = 0.0


@dataclass(frozen=True)
class Constant:
    """Keep the heading the segment starts with."""


@dataclass(frozen=True)
class Linear:
    """Heading linear in s, from the segment's start heading to the end waypoint's heading."""


@dataclass(frozen=True)
class Spline:
    """C2 cubic spline through the waypoints' headings (the default)."""


@dataclass(frozen=True)
class Face:
    """Always face ``point_field`` (x_in, y_in), e.g. the goal, plus ``offset_rad``."""

    point_field: tuple[float, float]
    offset_rad: float = 0.0


HeadingMode = Tangent | Constant | Linear | Spline | Face


def _as_mode(mode: object, name: str) -> HeadingMode:
    if isinstance(mode, (Tangent, Constant, Linear, Spline)):
        if isinstance(mode, Tangent):
            finite_scalar(mode.offset_rad, f"{name}.offset_rad", max_abs=MAX_HEADING_RAD)
        return mode
    if isinstance(mode, Face):
        point = finite_array(mode.point_field, f"{name}.point_field", max_abs=MAX_POSITION_IN)
        if point.shape != (2,):
            raise ParameterError(f"{name}.point_field must be (x_in, y_in), got {mode.point_field!r}")
        finite_scalar(mode.offset_rad, f"{name}.offset_rad", max_abs=MAX_HEADING_RAD)
        return mode
    hint = f"; write {mode.capitalize()}()" if isinstance(mode, str) and mode.isalpha() else ""
    raise ParameterError(
        f"{name} must be a heading mode (Tangent(), Constant(), Linear(), Spline() or Face(point)), "
        f"got {mode!r}{hint}"
    )


def _modes(heading: object, n_segments: int) -> tuple[HeadingMode, ...]:
    if isinstance(heading, (str, Tangent, Constant, Linear, Spline, Face)):
        return (_as_mode(heading, "heading"),) * n_segments
    if not isinstance(heading, Sequence):
        raise ParameterError(f"heading must be a heading mode or a sequence of {n_segments}, got {heading!r}")
    if len(heading) != n_segments:
        raise ParameterError(f"heading must hold one mode per segment ({n_segments}), got {len(heading)}")
    return tuple(_as_mode(m, f"heading[{i}]") for i, m in enumerate(heading))


def _check_waypoints(waypoints: object) -> np.ndarray:
    """``waypoints`` as a float (N, 3) array: real numbers (not complex, text or bools), finite, every
    heading within MAX_HEADING_RAD (ParameterError), N >= 2, on the field, no zero-length segment
    (InfeasiblePathError)."""
    wp = numeric_array(waypoints, "waypoints")
    if wp.ndim != 2 or wp.shape[1] != 3:
        raise ParameterError(
            f"waypoints must be an (N, 3) array of [x_in, y_in, heading_rad], got shape {wp.shape}"
        )
    if wp.shape[0] < 2:
        raise InfeasiblePathError(f"waypoints must hold at least two waypoints, got {wp.shape[0]}")
    bad = np.flatnonzero(~np.all(np.isfinite(wp), axis=1))
    if bad.size:
        raise ParameterError(f"waypoints[{bad[0]}] must be finite, got {wp[bad[0]].tolist()}")
    turned = np.flatnonzero(np.abs(wp[:, 2]) > MAX_HEADING_RAD)
    if turned.size:
        raise ParameterError(
            f"waypoints[{turned[0]}] heading_rad must be within [-{MAX_HEADING_RAD:g}, {MAX_HEADING_RAD:g}] "
            f"(MAX_HEADING_RAD, about 159 turns), got {wp[turned[0], 2]:g}"
        )
    outside = np.flatnonzero(np.any(np.abs(wp[:, :2]) > FIELD_HALF_SIZE_IN, axis=1))
    if outside.size:
        raise InfeasiblePathError(
            f"waypoints[{outside[0]}] = {wp[outside[0], :2].tolist()} is outside the "
            f"field (|x|, |y| <= {FIELD_HALF_SIZE_IN} in)"
        )
    chords = np.hypot(*np.diff(wp[:, :2], axis=0).T)
    short = np.flatnonzero(chords < 1e-6)
    if short.size:
        raise InfeasiblePathError(
            f"waypoints[{short[0]}] and waypoints[{short[0] + 1}] coincide "
            f"({wp[short[0], :2].tolist()}): zero-length segment; a pure turn is a "
            f"ruckig move, not a path"
        )
    return wp


@dataclass(frozen=True)
class PathJet:
    """A path and its s-derivatives at M path positions.

    Attributes:
        s: (M,) path positions (in).
        q: (M, 3) ``[x_in, y_in, heading_rad]``.
        dq: (M, 3) dq/ds.
        ddq: (M, 3) d2q/ds2.
        memo: what limits derive from the jet and share (the wheel rates of
            :func:`~basebot_plan.motion.constraints.wheel_rates`), kept with it; not part of its value.
    """

    s: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    ddq: np.ndarray
    memo: dict = field(default_factory=dict, init=False, repr=False, compare=False)


@dataclass(frozen=True)
class GeometricPath:
    """q(s) = (x_in, y_in, heading_rad) for s in [0, length_in]; build it with :func:`make_path`.

    Attributes:
        waypoints: (N, 3) the waypoints, headings unwrapped.
        knots_s: (N,) s at each waypoint (in, about the arc length from the start).
        modes: (N - 1,) the heading mode of each segment.
        translation: the quintic spline p(s) (2 outputs), C4, |p'| = 1 to interpolation accuracy, as a
            PPoly (one polynomial per interval between refit points).
        heading_poly: piecewise cubic heading on the constant, linear and spline segments (zero elsewhere).
        unwrap_s, unwrap_heading: (K,) a dense table of the continuous heading, used to pick the turn
            of atan2 at any s (the table is exact at its points and off by far less than pi between).
        breaks_s: s of the waypoints where heading' jumps (the robot must stop there).
        blend_in: s_b (in), the length of the blend from the first waypoint's heading into the heading
            of a tangent or face start (0: no blend; module docstring).
        blend_rad: delta0 (rad), the first waypoint's heading minus that mode's heading at s = 0.
    """

    waypoints: np.ndarray
    knots_s: np.ndarray
    modes: tuple[HeadingMode, ...]
    translation: PPoly
    heading_poly: PPoly
    unwrap_s: np.ndarray
    unwrap_heading: np.ndarray
    breaks_s: tuple[float, ...]
    blend_in: float = 0.0
    blend_rad: float = 0.0

    @property
    def length_in(self) -> float:
        """s at the last waypoint (in): the path's translational length, to quadrature accuracy."""
        return float(self.knots_s[-1])

    def segment_index(self, s: np.ndarray) -> np.ndarray:
        """Segment of each s (M,) -> (M,) ints in [0, N - 2]."""
        return np.clip(np.searchsorted(self.knots_s, s, side="right") - 1, 0, len(self.modes) - 1)

    def eval(self, s: np.ndarray) -> np.ndarray:
        """q(s): s (M,) in -> (M, 3) ``[x_in, y_in, heading_rad]``."""
        return self.deriv(s, 0)

    def deriv(self, s: np.ndarray, order: int) -> np.ndarray:
        """d^order q / ds^order at s (M,) -> (M, 3), order 0, 1 or 2 (s is clipped to the path)."""
        return self.derivatives(s)[order]

    def jet(self, s: np.ndarray) -> PathJet:
        """q, q', q'' at s (M,) as a :class:`PathJet` (s clipped to the path)."""
        s = np.clip(np.asarray(s, dtype=float).reshape(-1), 0.0, self.length_in)
        return PathJet(s, *self.derivatives(s))

    def derivatives(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q, q', q'' at s (M,), each (M, 3): the translation spline and the heading modes."""
        s = np.clip(np.asarray(s, dtype=float).reshape(-1), 0.0, self.length_in)
        derived = [isinstance(m, (Tangent, Face)) for m in self.modes]
        p = [self.translation(s, k) for k in range(4 if any(derived) else 3)]  # the 3rd: derived heading''
        heading = [self.heading_poly(s, k) for k in range(3)]
        if any(derived):
            seg = self.segment_index(s)
            idx = np.flatnonzero(np.array(derived)[seg])
            values = self._derived_heading(s[idx], seg[idx], [pk[idx] for pk in p])
            for k in range(3):
                heading[k][idx] = values[k]
        if self.blend_in > 0.0:
            inside = s < self.blend_in
            b = _smoothstep_down(s[inside] / self.blend_in)
            for k in range(3):
                heading[k][inside] += self.blend_rad * b[k] / self.blend_in**k
        return tuple(np.column_stack([p[k], heading[k]]) for k in range(3))  # type: ignore[return-value]

    def _derived_heading(
        self, s: np.ndarray, seg: np.ndarray, p: list[np.ndarray]
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Tangent and face headings and their s-derivatives at s (M,) on derived segments seg (M,)."""
        face = np.array([isinstance(m, Face) for m in self.modes])[seg]
        point = np.array([m.point_field if isinstance(m, Face) else (0.0, 0.0) for m in self.modes])[seg]
        offset = np.array([getattr(m, "offset_rad", 0.0) for m in self.modes])[seg]
        f = face[:, None]
        d0 = np.where(f, point - p[0], p[1])
        d1 = np.where(f, -p[1], p[2])
        d2 = np.where(f, -p[2], p[3])
        n2 = np.einsum("ij,ij->i", d0, d0)
        cross1 = d0[:, 0] * d1[:, 1] - d0[:, 1] * d1[:, 0]
        cross2 = d0[:, 0] * d2[:, 1] - d0[:, 1] * d2[:, 0]
        dot1 = np.einsum("ij,ij->i", d0, d1)
        h1 = cross1 / n2
        h2 = cross2 / n2 - 2.0 * cross1 * dot1 / n2**2
        raw = np.arctan2(d0[:, 1], d0[:, 0]) + offset
        ref = np.interp(s, self.unwrap_s, self.unwrap_heading)
        h0 = raw + turn_offset(raw, ref)
        return h0, h1, h2


def _smoothstep_down(u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """b(u) = 1 - (10 u^3 - 15 u^4 + 6 u^5) and its u-derivatives b', b'' at u (M,) in [0, 1].

    From 1 to 0 with b' = b'' = 0 at both ends (the quintic smoothstep); max |b'| = 15/8 at u = 1/2,
    max |b''| = 10 / sqrt(3).
    """
    one_minus = 1.0 - u
    return (
        1.0 - u**3 * (10.0 - 15.0 * u + 6.0 * u**2),
        -30.0 * u**2 * one_minus**2,
        -60.0 * u * one_minus * (1.0 - 2.0 * u),
    )


def make_path(
    waypoints: np.ndarray,
    *,
    heading: object = Spline(),
    start_tangent_rad: float | None = None,
    end_tangent_rad: float | None = None,
    tangents_rad: Sequence[float | None] | None = None,
) -> GeometricPath:
    """A geometric path through ``waypoints`` (N, 3) ``[x_in, y_in, heading_rad]``, N >= 2.

    Args:
        waypoints: (N, 3) waypoints inside the field (|x|, |y| <= 72 in), no two consecutive equal,
            real numbers with |heading| <= MAX_HEADING_RAD (1000 rad: an unwrapped heading never gets
            near it, and below it a float resolves the heading to 1e-13 rad).
        heading: one heading mode for every segment, or a sequence of N - 1 (one per segment): a
            :class:`Tangent` (``Tangent(math.pi)`` drives backwards), :class:`Constant`, :class:`Linear`,
            :class:`Spline` or :class:`Face`. The path starts at the first waypoint's heading in every
            mode (a tangent or face start blends into its mode's heading: module docstring).
        start_tangent_rad: direction of travel at the first waypoint (None: natural end, p'' = 0).
        end_tangent_rad: direction of travel at the last waypoint (None: natural end).
        tangents_rad: direction of travel at every waypoint, N entries, ``None`` where the spline
            chooses; at a given interior tangent the path is C2 with zero curvature there (RoadRunner's
            convention). Its ends may not also be given as start/end_tangent_rad. Every angle given is
            finite (NaN is refused: it is the trace of a failed computation, not "automatic") and
            within MAX_HEADING_RAD.

    Raises:
        ParameterError: a waypoint is not a finite real number or its heading is beyond MAX_HEADING_RAD,
            a tangent is not finite or beyond MAX_HEADING_RAD, a heading mode is malformed, or the
            headings jump at a waypoint (e.g. a tangent segment meets a face segment at different
            headings).
        InfeasiblePathError: fewer than two waypoints, coincident consecutive waypoints, a waypoint or
            the spline between two waypoints outside the field, a cusp (|p'| near 0 inside a segment),
            or a face segment passing within 1 in of its point. The message names the waypoints.
    """
    wp = _check_waypoints(waypoints).copy()
    modes = _modes(heading, wp.shape[0] - 1)
    dirs = _tangent_dirs(wp.shape[0], start_tangent_rad, end_tangent_rad, tangents_rad)
    translation, knots = fit_translation(wp[:, :2], dirs)
    _check_geometry(translation, knots, modes)
    wp[:, 2] = np.unwrap(wp[:, 2])
    return _HeadingFit(wp, knots, modes, translation).path()


def _tangent_dirs(
    n: int,
    start_tangent_rad: float | None,
    end_tangent_rad: float | None,
    tangents_rad: Sequence[float | None] | None,
) -> list[np.ndarray | None]:
    """Unit tangent vectors (N,) from the ways of giving them (``None`` = automatic)."""
    angles: list[float | None] = [None] * n
    if tangents_rad is not None:
        if isinstance(tangents_rad, str) or not isinstance(tangents_rad, Sequence | np.ndarray):
            raise ParameterError(
                f"tangents_rad must be a sequence of {n} angles or None, got {tangents_rad!r}"
            )
        if len(tangents_rad) != n:
            raise ParameterError(
                f"tangents_rad must hold one entry per waypoint ({n}), got {len(tangents_rad)}"
            )
        angles = [
            None if a is None else finite_scalar(a, f"tangents_rad[{i}]", max_abs=MAX_HEADING_RAD)
            for i, a in enumerate(tangents_rad)
        ]
    for index, value, name in (
        (0, start_tangent_rad, "start_tangent_rad"),
        (n - 1, end_tangent_rad, "end_tangent_rad"),
    ):
        if value is None:
            continue
        if angles[index] is not None:
            raise ParameterError(
                f"{name} and tangents_rad[{index}] both give waypoint {index}'s tangent; "
                f"give one, got {value!r} and {angles[index]!r}"
            )
        angles[index] = finite_scalar(value, name, max_abs=MAX_HEADING_RAD)
    return [None if a is None else np.array([math.cos(a), math.sin(a)]) for a in angles]


def _check_geometry(translation: PPoly, knots: np.ndarray, modes: tuple[HeadingMode, ...]) -> None:
    u = np.linspace(0.0, 1.0, _SAMPLES_PER_SEGMENT)
    s_all = knots[:-1, None] + u[None, :] * np.diff(knots)[:, None]  # (segments, samples)
    xy_all = translation(s_all)
    outside = np.any(np.abs(xy_all) > FIELD_HALF_SIZE_IN + _ON_THE_WALL_IN, axis=(1, 2))
    for i, mode in enumerate(modes):
        s, xy = s_all[i], xy_all[i]
        if outside[i]:
            k = int(np.argmax(np.max(np.abs(xy), axis=1)))
            raise InfeasiblePathError(
                f"the path between waypoints[{i}] and waypoints[{i + 1}] leaves the field at "
                f"{xy[k].round(2).tolist()} (|x|, |y| <= {FIELD_HALF_SIZE_IN} in)",
                s=float(s[k]),
            )
        if isinstance(mode, Face):
            dist = np.hypot(*(np.asarray(mode.point_field, dtype=float) - xy).T)
            if np.min(dist) < _MIN_FACE_DISTANCE_IN:
                raise InfeasiblePathError(
                    f"the path between waypoints[{i}] and waypoints[{i + 1}] passes within "
                    f"{np.min(dist):.3g} in of the point it faces {tuple(mode.point_field)}",
                    s=float(s[np.argmin(dist)]),
                )


class _HeadingFit:
    """The headings of a path, resolved segment by segment (see the module docstring) by :meth:`path`:
    each step fills its segments' heading polynomial (``coeffs``) or unwrap table (``tables``) and their
    end headings and rates, and returns the index of the next segment."""

    def __init__(self, wp: np.ndarray, knots: np.ndarray, modes: tuple[HeadingMode, ...], translation: PPoly):
        self.wp, self.knots, self.modes, self.translation = wp, knots, modes, translation
        self.derived = [isinstance(m, (Tangent, Face)) for m in modes]
        self.coeffs = np.zeros((4, len(modes)))
        # A provisional path that evaluates derived headings without unwrapping, to read their end values.
        self.probe = GeometricPath(
            wp,
            knots,
            modes,
            translation,
            PPoly(self.coeffs.copy(), knots),
            np.array([0.0, knots[-1]]),
            np.zeros(2),
            (),
        )
        self.start_h, self.end_h, self.start_rate, self.end_rate = (np.zeros(len(modes)) for _ in range(4))
        self.tables: list[tuple[np.ndarray, np.ndarray]] = []
        self.previous_end: float | None = None

    def derived_ends(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """Derived segment ``i``'s heading (unwrapped along it, not yet shifted) and heading' samples."""
        s = np.linspace(self.knots[i], self.knots[i + 1], _SAMPLES_PER_SEGMENT)
        p = [self.translation(s, k) for k in range(4)]
        h0, h1, _ = self.probe._derived_heading(s, np.full(s.shape, i), p)
        raw = np.unwrap(h0 + turn_offset(h0, 0.0))
        return raw, h1

    def derived_segment(self, i: int) -> int:
        """A tangent or face segment: its samples shifted by whole turns to meet the heading before it."""
        raw, h1 = self.derived_ends(i)
        anchor = self.wp[i, 2] if self.previous_end is None else self.previous_end
        shift = turn_offset(raw[0], anchor)
        if self.previous_end is not None and abs(raw[0] + shift - self.previous_end) > 1e-6:
            raise ParameterError(
                f"heading jumps at waypoints[{i}]: segment {i - 1} ends at {self.previous_end:.6f} rad but "
                f"segment {i} ({type(self.modes[i]).__name__}) starts at {raw[0] + shift:.6f} rad; use a "
                f"linear or spline segment between them"
            )
        self.start_h[i], self.end_h[i] = raw[0] + shift, raw[-1] + shift
        self.start_rate[i], self.end_rate[i] = h1[0], h1[-1]
        self.tables.append((np.linspace(self.knots[i], self.knots[i + 1], _SAMPLES_PER_SEGMENT), raw + shift))
        self.previous_end = self.end_h[i]
        return i + 1

    def spline_run(self, i: int) -> int:
        """The run of spline segments from ``i``: one C2 heading spline over it, clamped where it meets
        other modes."""
        j = i
        while j < len(self.modes) and isinstance(self.modes[j], Spline):
            j += 1
        values = self.wp[i : j + 1, 2].copy()
        if self.previous_end is not None:
            values[0] = self.previous_end
        start_bc: tuple[int, float] = (
            (2, 0.0) if self.previous_end is None else (1, float(self.end_rate[i - 1]))
        )
        end_bc: tuple[int, float] = (2, 0.0)
        if j < len(self.modes):
            if self.derived[j]:
                raw, h1 = self.derived_ends(j)
                values[-1] = raw[0] + turn_offset(raw[0], values[-1])
                end_bc = (1, float(h1[0]))
            elif isinstance(self.modes[j], Constant):
                end_bc = (1, 0.0)
        for k in range(1, values.size):
            values[k] = values[k - 1] + wrap_angle_float(values[k] - values[k - 1])
        self.coeffs[:, i:j] = CubicSpline(self.knots[i : j + 1], values, bc_type=(start_bc, end_bc)).c
        self.start_h[i:j] = self.coeffs[3, i:j]
        self.end_h[i:j] = _segment_end_values(self.coeffs[:, i:j], np.diff(self.knots[i : j + 1]))
        self.previous_end = self.end_h[j - 1]
        return j

    def polynomial_segment(self, i: int) -> int:
        """A constant or linear segment: from the heading before it to the next waypoint's (or the next
        derived segment's start), the shorter way round."""
        start = self.wp[i, 2] if self.previous_end is None else self.previous_end
        if j_next_derived := (i + 1 < len(self.modes) and self.derived[i + 1]):
            end_value = self.derived_ends(i + 1)[0][0]
            end_value += turn_offset(end_value, self.wp[i + 1, 2])
        else:
            end_value = self.wp[i + 1, 2]
        turn = wrap_angle_float(end_value - start)
        constant = isinstance(self.modes[i], Constant)
        end = start if constant else start + turn
        if constant and j_next_derived and abs(turn) > 1e-6:
            raise ParameterError(
                f"heading jumps at waypoints[{i + 1}]: constant segment {i} holds {start:.6f} rad but "
                f"segment {i + 1} ({type(self.modes[i + 1]).__name__}) starts at {end_value:.6f} rad"
            )
        self.coeffs[2, i] = (end - start) / (self.knots[i + 1] - self.knots[i])
        self.coeffs[3, i] = start
        self.start_h[i], self.end_h[i] = start, end
        self.start_rate[i] = self.end_rate[i] = self.coeffs[2, i]
        self.previous_end = end
        return i + 1

    def path(self) -> GeometricPath:
        """Resolve every segment in order, then the path: its breaks (where heading' jumps), start blend."""
        knots, derived, n_seg = self.knots, self.derived, len(self.modes)
        i = 0
        while i < n_seg:
            if derived[i]:
                i = self.derived_segment(i)
            elif isinstance(self.modes[i], Spline):
                i = self.spline_run(i)
            else:
                i = self.polynomial_segment(i)
        heading_poly = PPoly(self.coeffs, knots)
        poly_rates = heading_poly(knots[:-1], 1), heading_poly(knots[1:] - 1e-12 * knots[-1], 1)
        for k in range(n_seg):
            if not derived[k]:
                self.start_rate[k], self.end_rate[k] = poly_rates[0][k], poly_rates[1][k]
        breaks = tuple(
            float(knots[k])
            for k in range(1, n_seg)
            if abs(self.start_rate[k] - self.end_rate[k - 1]) > _BREAK_TOL_RAD_PER_IN
        )
        tables = self.tables
        table_s = np.concatenate([t[0] for t in tables]) if tables else np.array([0.0, knots[-1]])
        table_h = np.concatenate([t[1] for t in tables]) if tables else np.zeros(2)
        blend_in, blend_rad = 0.0, 0.0
        if derived[0]:
            run_end = knots[derived.index(False)] if False in derived else knots[-1]
            blend_in, blend_rad = _start_blend(float(self.wp[0, 2] - self.start_h[0]), float(run_end))
        return GeometricPath(
            self.wp,
            knots,
            self.modes,
            self.translation,
            heading_poly,
            table_s,
            table_h,
            breaks,
            blend_in,
            blend_rad,
        )


def _segment_end_values(coeffs: np.ndarray, widths: np.ndarray) -> np.ndarray:
    """Each PPoly piece (coeffs (k + 1, M), highest power first) at the right end of its interval
    (widths (M,)): sum_j c_j w^(k - j), summed from the constant term up as scipy's PPoly does."""
    value, power = np.zeros(coeffs.shape[1]), np.ones(coeffs.shape[1])
    for c in coeffs[::-1]:
        value = value + c * power
        power = power * widths
    return value


def _start_blend(delta0_rad: float, run_end_in: float) -> tuple[float, float]:
    """(s_b in, delta0 rad) of the start blend (module docstring) for the first waypoint's heading minus
    the mode's heading at s = 0, ``delta0_rad``, and the end of the leading tangent/face run (in);
    (0, 0) when the two headings already agree."""
    if abs(delta0_rad) <= _BLEND_MIN_RAD:
        return 0.0, 0.0
    return min(run_end_in, max(_BLEND_MIN_IN, _BLEND_IN_PER_RAD * abs(delta0_rad))), delta0_rad
