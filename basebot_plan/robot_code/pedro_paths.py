"""Pedro Pathing's side of a planned path: its frame, and a segment of the plan as the paths (a line or a
Bezier curve each, with its heading) of a PathChain's builder.

Frame (docs/decode-field facts, "Frame"): Pedro's origin is the audience/red-wall corner, so a field pose
(x, y, heading) is, in Pedro's inches and radians,

    x_p = 72 + y,   y_p = 72 - x,   heading_p = heading - pi/2,

a rotation by -90 deg (Pedro's tangent heading of a curve is its field tangent heading less pi/2, as
for any pose). :func:`field_to_pedro` and :func:`pedro_to_field` are that map and its inverse.

Paths. Each leg is cut where its heading mode changes, and each stretch becomes the fewest lines and
curves that stay within :data:`~.bezier_fit.FIT_TOL_IN` of it (:mod:`.bezier_fit`: one line, or one curve
matching the plan's tangent and curvature at both ends, where one fits). Where a path's heading is
linear (below), a path is also cut until it turns by less than pi (Pedro's linear interpolation takes
the shorter way round, so each path then turns the way the plan does), strays at most
:data:`HEADING_TOL_RAD` from the plan's heading, and holds no waypoint of a ``Linear`` heading inside
(its headings at the waypoints are the plan's).

Heading per path: ``Constant`` -> ``setConstantHeadingInterpolation``; ``Tangent()`` ->
``setTangentHeadingInterpolation`` (``Tangent(pi)`` adds ``setReversed``); ``Face`` without offset ->
``HeadingInterpolator.facingPoint``; everything else (Linear, Spline, other offsets, ruckig moves) ->
``setLinearHeadingInterpolation`` between the headings at each path's ends. Pedro interpolates linearly
in its parameter t (which the fit keeps proportional to the plan's arc length), so a Spline heading
differs from the plan's between the ends (the generated code says by how much).

A free path (:class:`~basebot_plan.motion.optimal_segment.OptimalSegment`, constant acceleration between
knots) is fitted the same way on its arc length (:class:`FreePathCurve`), each curve with a linear
heading between its ends.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterError
from ..geometry import wrap_angle_float
from ..motion.moves import RuckigSegment
from ..motion.optimal_segment import OptimalSegment
from ..motion.paths import Constant, Face, GeometricPath, Linear, Tangent
from ..motion.timing import PathSegment
from .bezier_fit import FIT_TOL_IN, fit_pieces
from .java import SHORT_WAY_LIMIT_RAD, STILL_TOL, segment_straight, straight_steps

HEADING_TOL_RAD = 0.2
"""ASSUMPTION: how far Pedro's heading, linear in t along a path between the plan's headings at its ends,
may stray from the plan's spline heading inside it (rad, about 11 deg) before the path is cut in two.
The headings at stops, at the ends of every path and at a Linear heading's waypoints are the plan's
either way. Measured on the shipped routines: at 0.15 rad one leg needs four paths, at 0.2 rad none
more than two (the issue's bound), and the largest gap left is 0.2 rad."""


class FreePathCurve:
    """An :class:`~basebot_plan.motion.OptimalSegment`'s translation and heading on its arc length s
    (in), for :func:`~.bezier_fit.fit_pieces`: the segment sampled at ``samples_per_interval`` times per
    knot interval (exact: constant acceleration between knots), the points that move (a step over
    :data:`STILL_TOL`) at their cumulative chord length, a cubic spline through them (``translation(s,
    k)`` -> (M, 2), its k-th derivative) and the heading interpolated linearly in s. At 32 samples an
    interval the chord is the arc length within about 1e-5 of it on the optimiser's paths.
    """

    def __init__(self, segment, samples_per_interval: int = 32):
        from scipy.interpolate import CubicSpline

        t = segment.t_knots_s
        times = np.unique(np.linspace(t[:-1], t[1:], samples_per_interval + 1, axis=1).ravel())
        poses = segment.sample_field(times)[0]
        steps = np.hypot(*np.diff(poses[:, :2], axis=0).T)
        moving = np.concatenate([[True], steps > STILL_TOL])
        self.s_in = np.concatenate([[0.0], np.cumsum(steps[steps > STILL_TOL])])
        self.headings_rad = poses[moving, 2]
        self.length_in = float(self.s_in[-1])
        self._spline = CubicSpline(self.s_in, poses[moving, :2])

    def translation(self, s_in: np.ndarray, k: int = 0) -> np.ndarray:
        """The translation's k-th derivative in s at ``s_in`` (M,) -> (M, 2)."""
        return self._spline(s_in, k)

    def heading(self, s_in: np.ndarray) -> np.ndarray:
        """The planned heading (rad) at ``s_in`` (M,) -> (M,)."""
        return np.interp(s_in, self.s_in, self.headings_rad)


PEDRO_OFFSET_IN = 72.0
"""Pedro's origin is 72 in from the field centre along both axes (the audience/red-wall corner)."""


def field_to_pedro(pose_field: np.ndarray) -> np.ndarray:
    """Field (..., 2) ``[x_in, y_in]`` or (..., 3) ``[x_in, y_in, heading_rad]`` -> Pedro, same shape:
    x_p = 72 + y, y_p = 72 - x, heading_p = heading - pi/2 (module docstring; heading not wrapped)."""
    pose = np.asarray(pose_field, dtype=float)
    out = np.empty_like(pose)
    out[..., 0] = PEDRO_OFFSET_IN + pose[..., 1]
    out[..., 1] = PEDRO_OFFSET_IN - pose[..., 0]
    if pose.shape[-1] == 3:
        out[..., 2] = pose[..., 2] - math.pi / 2
    return out


def pedro_to_field(pose_pedro: np.ndarray) -> np.ndarray:
    """The inverse of :func:`field_to_pedro`: x = 72 - y_p, y = x_p - 72, heading = heading_p + pi/2."""
    pose = np.asarray(pose_pedro, dtype=float)
    out = np.empty_like(pose)
    out[..., 0] = PEDRO_OFFSET_IN - pose[..., 1]
    out[..., 1] = pose[..., 0] - PEDRO_OFFSET_IN
    if pose.shape[-1] == 3:
        out[..., 2] = pose[..., 2] + math.pi / 2
    return out


def num(value: float) -> str:
    """A Java double literal with 10 decimals (no trailing zeros)."""
    text = f"{value:.10f}".rstrip("0")
    return text + "0" if text.endswith(".") else text


def pose_literal(xy_field: np.ndarray) -> str:
    """``new Pose(x_p, y_p)`` of a field position (2,)."""
    x, y = field_to_pedro(xy_field)
    return f"new Pose({num(x)}, {num(y)})"


def heading_literal(heading_field_rad: float) -> str:
    """A field heading (rad) in Pedro's frame, wrapped, as a Java literal."""
    return num(wrap_angle_float(heading_field_rad - math.pi / 2))


def moving_lines(
    segment, pose0: np.ndarray, pose1: np.ndarray, at: int, imports: set[str]
) -> list[tuple[float, list[str]]]:
    """``(length (in), builder lines)`` per path (``addPath`` and its heading) of a segment that moves: a
    path, a free path, a straight move; ParameterError for anything else (``at``: its index, for the
    message)."""
    if isinstance(segment, PathSegment):
        return _path_leg(segment.path, float(segment.s_grid_in[0]), float(segment.s_grid_in[-1]), imports)
    if isinstance(segment, OptimalSegment):
        return _free_path_leg(FreePathCurve(segment), imports)
    if isinstance(segment, RuckigSegment) and segment_straight(segment, pose0, pose1):
        imports.add("geometry.BezierLine")
        poses = np.vstack([pose0, straight_steps(pose0, pose1)])
        return [
            (
                float(np.hypot(*(b[:2] - a[:2]))),
                [
                    f".addPath(new BezierLine({pose_literal(a[:2])}, {pose_literal(b[:2])}))",
                    f".setLinearHeadingInterpolation({heading_literal(a[2])}, {heading_literal(b[2])})",
                ],
            )
            for a, b in zip(poses[:-1], poses[1:], strict=True)
        ]
    raise ParameterError(
        f"segment {at} ({type(segment).__name__}) moves along a curve that is not a path: "
        f"only paths, straight moves, turns in place and holds can be exported"
    )


def _spans(path: GeometricPath, s0: float, s1: float) -> list[tuple[float, float, object]]:
    """The stretches of the path on [s0, s1] with one heading mode each, ``(lo, hi, mode)``: cut at the
    waypoints where the mode changes."""
    cuts = [s0]
    for k, knot in enumerate(path.knots_s[1:-1], start=1):
        if s0 + 1e-9 < knot < s1 - 1e-9 and path.modes[k - 1] != path.modes[k]:
            cuts.append(float(knot))
    cuts.append(s1)
    return [
        (lo, hi, path.modes[int(path.segment_index(np.array([0.5 * (lo + hi)]))[0])])
        for lo, hi in zip(cuts[:-1], cuts[1:], strict=True)
    ]


def _followsheading_literal(heading_at, lo: float, hi: float) -> bool:
    """Whether Pedro's linear heading between the plan's at lo and hi follows the plan's on [lo, hi]: it
    turns by less than pi (Pedro turns the shorter way, so the plan's way) and strays at most
    :data:`HEADING_TOL_RAD` from it. ``heading_at(s)`` (M,) -> (M,): the plan's heading (rad)."""
    h = heading_at(np.array([lo, hi]))
    return abs(h[1] - h[0]) < SHORT_WAY_LIMIT_RAD and _linear_gap(heading_at, lo, hi) <= HEADING_TOL_RAD


def _path_leg(path: GeometricPath, s0: float, s1: float, imports: set[str]) -> list[tuple[float, list[str]]]:
    """Builder lines per path for the path on [s0, s1]: per stretch of :func:`_spans`, the fewest lines
    and curves within :data:`~.bezier_fit.FIT_TOL_IN` of it (:func:`~.bezier_fit.fit_pieces`, cut at the
    waypoints first) whose heading follows the plan's (:func:`_follows_heading`, where it is linear)."""
    groups: list[tuple[float, list[str]]] = []
    gap = 0.0

    def heading_at(s):
        return path.eval(s)[:, 2]

    waypoints = path.knots_s
    for lo, hi, mode in _spans(path, s0, s1):

        def accept(a, b, mode=mode):
            linear = _heading_line(path, mode, a, b).startswith(".setLinear")
            inside = waypoints[(waypoints > a + 1e-6) & (waypoints < b - 1e-6)]
            return not linear or (
                _followsheading_literal(heading_at, a, b) and not (isinstance(mode, Linear) and inside.size)
            )

        for a, b, points in fit_pieces(path.translation, lo, hi, path.knots_s, accept=accept):
            kind = "BezierLine" if len(points) == 2 else "BezierCurve"
            imports.add(f"geometry.{kind}")
            heading_line = _heading_line(path, mode, a, b)
            group = [f".addPath(new {kind}({', '.join(pose_literal(p) for p in points)}))", heading_line]
            if "facingPoint" in heading_line:
                imports.add("paths.HeadingInterpolator")
            if isinstance(mode, Tangent) and abs(wrap_angle_float(mode.offset_rad - math.pi)) < 1e-12:
                group.append(".setReversed()")
            if heading_line.startswith(".setLinear"):
                gap = max(gap, _linear_gap(heading_at, a, b))
            groups.append((b - a, group))
    if gap > STILL_TOL:
        groups[0][1].insert(
            0,
            f"// Pedro turns linearly in t (the shorter way); the plan's heading (spline, blend) is not: "
            f"up to {gap:.2g} rad apart",
        )
    return groups


def _free_path_leg(curve: FreePathCurve, imports: set[str]) -> list[tuple[float, list[str]]]:
    """Builder lines per path for a free path: the fewest BezierCurves within
    :data:`~.bezier_fit.FIT_TOL_IN` of it (:func:`~.bezier_fit.fit_pieces` on its arc length) whose
    linear heading between its ends follows the plan's (:func:`_follows_heading`)."""
    groups, gap = [], 0.0
    for a, b, points in fit_pieces(
        curve.translation,
        0.0,
        curve.length_in,
        np.array([]),
        accept=lambda lo, hi: _followsheading_literal(curve.heading, lo, hi),
    ):
        kind = "BezierLine" if len(points) == 2 else "BezierCurve"
        imports.add(f"geometry.{kind}")
        h0, h1 = curve.heading(np.array([a, b]))
        groups.append(
            (
                b - a,
                [
                    f".addPath(new {kind}({', '.join(pose_literal(p) for p in points)}))",
                    f".setLinearHeadingInterpolation({heading_literal(h0)}, {heading_literal(h1)})",
                ],
            )
        )
        gap = max(gap, _linear_gap(curve.heading, a, b))
    groups[0][1].insert(
        0,
        f"// a free path (optimize_path), fitted within {FIT_TOL_IN:g} in; Pedro turns linearly in t, the "
        f"plan's heading up to {gap:.2g} rad from that",
    )
    return groups


def _linear_gap(heading_at, lo: float, hi: float) -> float:
    """Largest |plan heading - linear-in-u heading| on [lo, hi] (rad), u = (s - lo) / (hi - lo);
    ``heading_at(s)`` (M,) -> (M,)."""
    u = np.linspace(0.0, 1.0, 17)
    h = heading_at(lo + u * (hi - lo))
    return float(np.max(np.abs(h - (h[0] + u * (h[-1] - h[0])))))


def _heading_line(path: GeometricPath, mode: object, lo: float, hi: float) -> str:
    h0, h1 = path.eval(np.array([lo, hi]))[:, 2]
    if isinstance(mode, Constant):
        return f".setConstantHeadingInterpolation({heading_literal(h0)})"
    if (
        isinstance(mode, Tangent)
        and min(abs(wrap_angle_float(mode.offset_rad - offset)) for offset in (0.0, math.pi)) < 1e-12
        and lo >= path.blend_in
    ):
        return ".setTangentHeadingInterpolation()"
    if isinstance(mode, Face) and abs(mode.offset_rad) < 1e-12 and lo >= path.blend_in:
        x, y = field_to_pedro(np.asarray(mode.point_field, dtype=float))
        return f".setHeadingInterpolation(HeadingInterpolator.facingPoint(new Pose({num(x)}, {num(y)})))"
    return f".setLinearHeadingInterpolation({heading_literal(h0)}, {heading_literal(h1)})"
