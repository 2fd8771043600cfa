"""Export a planned routine as Java for Pedro Pathing (com.pedropathing 2.x): one PathChain per drive
from rest to rest (the parts the plan runs through at speed are paths of one chain).

Frame (docs/decode-field facts, "Frame"): Pedro's origin is the audience/red-wall corner, so a field pose
(x, y, heading) is, in Pedro's inches and radians,

    x_p = 72 + y,   y_p = 72 - x,   heading_p = heading - pi/2,

a rotation by -90 deg (Pedro's tangent heading of a curve is its field tangent heading less pi/2, as
for any pose). :func:`field_to_pedro` and :func:`pedro_to_field` are that map and its inverse.

Legs. The path's translation is a quintic B-spline in s (:class:`~basebot_plan.motion.paths.GeometricPath`),
one polynomial p(s) per knot interval (a knot about every 0.5 in). A leg whose control points all lie on its
chord is straight and becomes one ``BezierLine``; any other leg becomes one degree-5 ``BezierCurve`` per
knot interval, exact: with u = (s - s_lo) / h on an interval of length h, the power-basis coefficients
are a_k = p^(k)(s_lo) h^k / k! and the Bezier control points are (e.g. Farouki, "The Bernstein
polynomial basis", CAGD 29 (2012), eq. 9)

    P_j = sum_{k <= j} C(j, k) / C(5, k) a_k,   j = 0..5.

Heading per leg: ``Constant`` -> ``setConstantHeadingInterpolation``; ``Tangent()`` ->
``setTangentHeadingInterpolation`` (``Tangent(pi)`` adds ``setReversed``); ``Face`` without offset ->
``HeadingInterpolator.facingPoint``; everything else (Linear, Spline, other offsets, ruckig moves) ->
``setLinearHeadingInterpolation`` between the headings at each piece's ends. Pedro interpolates linearly
in its parameter t, not in our s, and takes the shorter way round, so between the ends the heading
differs from the plan's spline heading (the generated code says so where it matters).

A free path (:class:`~basebot_plan.motion.optimal_segment.OptimalSegment`, constant acceleration between
knots) becomes one quadratic ``BezierCurve`` per interval, exact (P0 = q_k, P1 = q_k + v_k dt / 2, P2 =
q_{k+1}), each with a linear heading between its ends.

Turns in place become ``follower.turnTo(heading_p)`` comments (Pedro has no zero-length path), holds
become ``// wait`` comments naming what the robot waits for (flywheel spin-up to n ticks/s, feeding n
artifacts) when a :class:`~basebot_plan.routines.records.RoutinePlan` is given.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

from .._files import check_path, write_atomic
from ..errors import ParameterError
from ..geometry import wrap_angle_float
from ..motion.moves import RuckigSegment
from ..motion.optimal_segment import OptimalSegment
from ..motion.paths import Constant, Face, GeometricPath, Tangent
from ..motion.timing import PathSegment
from ..motion.trajectory import Trajectory
from ..routines.records import RoutinePlan
from .java import (
    STILL_TOL,
    PlanPart,
    class_name_for_file,
    end_speeds,
    free_path_pieces,
    java_class_name,
    java_comment,
    note,
    parts_of_segments,
    plan_and_trajectory,
    runs_on,
    segment_still,
    segment_straight,
    within_chord,
)

PEDRO_OFFSET_IN = 72.0
"""Pedro's origin is 72 in from the field centre along both axes (the audience/red-wall corner)."""

_DEGREE = 5
# M[j, k] = C(j, k) / C(5, k) for k <= j: power-basis coefficients on u in [0, 1] -> Bezier points.
_POWER_TO_BEZIER = np.array(
    [[math.comb(j, k) / math.comb(_DEGREE, k) if k <= j else 0.0 for k in range(6)] for j in range(6)]
)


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


@dataclass(frozen=True)
class BezierPieces:
    """A stretch of a path's translation as quintic Bezier curves, one per knot interval.

    Attributes:
        s_lo_in, s_hi_in: (M,) each piece's s-range (in); piece i is the path on [s_lo[i], s_hi[i]]
            reparametrised to u = (s - s_lo) / (s_hi - s_lo) in [0, 1].
        control_points_field: (M, 6, 2) the control points (in, field frame).
    """

    s_lo_in: np.ndarray
    s_hi_in: np.ndarray
    control_points_field: np.ndarray


def bezier_pieces(path: GeometricPath, s_start_in: float, s_end_in: float) -> BezierPieces:
    """The translation of ``path`` on [s_start_in, s_end_in] as exact quintic Bezier pieces.

    a_k = p^(k)(s_lo) h^k / k! (Taylor at the piece's start, right-hand derivatives, exact for the
    quintic), then P = M a with M[j, k] = C(j, k) / C(5, k) (module docstring).

    Raises:
        ParameterError: the range is empty or outside the path, or the translation is not quintic.
    """
    spline = path.translation
    if getattr(spline, "k", None) != _DEGREE:
        raise ParameterError(f"path.translation must be a quintic B-spline, got {type(spline).__name__}")
    if not 0.0 <= s_start_in < s_end_in <= path.length_in + 1e-9:
        raise ParameterError(
            f"the s-range must lie in [0, {path.length_in}] and be non-empty, got [{s_start_in}, {s_end_in}]"
        )
    knots = np.unique(spline.t)
    inner = knots[(knots > s_start_in + 1e-9) & (knots < s_end_in - 1e-9)]
    edges = np.concatenate([[s_start_in], inner, [s_end_in]])
    lo, hi = edges[:-1], edges[1:]
    h = hi - lo
    coeffs = np.stack(
        [spline(lo, k) * (h**k / math.factorial(k))[:, None] for k in range(_DEGREE + 1)], axis=1
    )
    return BezierPieces(lo, hi, np.einsum("jk,mkd->mjd", _POWER_TO_BEZIER, coeffs))


def export_pedro(
    plan_or_trajectory: RoutinePlan | Trajectory,
    path: str | os.PathLike | None = None,
    *,
    class_name: str | None = None,
) -> str:
    """Java source for Pedro Pathing that drives ``plan_or_trajectory``'s legs (module docstring).

    The class has ``START_POSE`` (pass it to ``follower.setStartingPose``), ``LEG_COUNT`` and
    ``buildLegs(Follower)``, which returns one ``PathChain`` per driving leg; the comments between the
    legs give the order of everything else (waits, turns in place) to put in the OpMode's state machine.

    Args:
        plan_or_trajectory: a :class:`~basebot_plan.routines.records.RoutinePlan` (its comments name the
            routine's actions) or a :class:`~basebot_plan.motion.trajectory.Trajectory`.
        path: when given, the .java file to write (atomically: a temp file in its folder, then
            ``os.replace``; ordinary permissions); its folder must exist.
        class_name: the Java class's name (a Java identifier; the file name should match it); by default
            the file's name (``MyAuto.java`` holds ``MyAuto``; a file name that is not a Java class name is
            a ParameterError suggesting one), ``BasebotAuto`` without a file.

    Returns:
        The Java source.

    Raises:
        ParameterError: a bad argument, a segment that neither drives a path, turns in place, moves in
            a straight line nor holds still, or a file that cannot be written.
    """
    if class_name is None:
        class_name = "BasebotAuto" if path is None else class_name_for_file(check_path(path, "path"))
    class_name = java_class_name(class_name)
    plan, trajectory = plan_and_trajectory(plan_or_trajectory)
    target = None if path is None else check_path(path, "path")
    source = _java(trajectory, plan, class_name)
    if target is not None:
        write_atomic(target, lambda handle: handle.write(source.encode("utf-8")))
    return source


# --- code generation --------------------------------------------------------------------------------


def _num(value: float) -> str:
    text = f"{value:.10f}".rstrip("0")
    return text + "0" if text.endswith(".") else text


def _pose(xy_field: np.ndarray) -> str:
    x, y = field_to_pedro(xy_field)
    return f"new Pose({_num(x)}, {_num(y)})"


def _heading(heading_field_rad: float) -> str:
    return _num(wrap_angle_float(heading_field_rad - math.pi / 2))


def _java(trajectory: Trajectory, plan: RoutinePlan | None, class_name: str) -> str:
    body: list[str] = []
    imports = {"follower.Follower", "geometry.Pose", "paths.PathChain"}
    parts = parts_of_segments(plan)
    n_legs, previous, open_leg = 0, None, False
    for segment in trajectory.segments:
        what = parts.get(id(segment))
        pose0, pose1 = (segment.sample_field(np.array([t]))[0][0] for t in (0.0, segment.duration))
        joined = (
            isinstance(segment, PathSegment)
            and isinstance(previous, PathSegment)
            and runs_on(previous, segment)
        )
        previous = segment
        if open_leg and not joined:
            body.append("        .build();")
            open_leg = False
        if not isinstance(segment, PathSegment) and segment_still(segment, pose0):
            if abs(pose1[2] - pose0[2]) <= STILL_TOL:
                body.append(f"// wait {segment.duration:.3f} s{_hold_note(plan, what)}")
            else:
                body.append(
                    f"// turn in place{note(what)}: follower.turnTo({_heading(pose1[2])}); "
                    f"(from {_heading(pose0[2])}, {segment.duration:.3f} s in the plan)"
                )
            continue
        lines, used = _moving_lines(segment, pose0, pose1, len(body))
        imports |= used
        where = (
            f"field ({pose0[0]:.2f}, {pose0[1]:.2f}) -> ({pose1[0]:.2f}, {pose1[1]:.2f}), "
            f"{segment.duration:.3f} s in the plan{_cap_note(what)}"
        )
        if joined:
            body.append(
                f"        // then{note(what)}: {where}; runs on at {end_speeds(segment)[0]:.1f} in/s "
                "(no stop: the same PathChain)"
            )
        else:
            body.append(f"// leg {n_legs}{note(what)}: {where}")
            body.append(f"legs[{n_legs}] = follower.pathBuilder()")
            n_legs += 1
        body.extend("        " + line for line in lines)
        open_leg = True
    if open_leg:
        body.append("        .build();")
    start = field_to_pedro(trajectory.start_pose_field)
    title = plan.routine.name if plan is not None else "a trajectory"
    out = [f"import com.pedropathing.{name};" for name in sorted(imports)]
    out += [
        "",
        "/**",
        f" * Generated by basebot_plan.robot_code.pedro from {java_comment(title)}.",
        " * Pedro coordinates: x_p = 72 + y, y_p = 72 - x, heading_p = heading - 90 deg (inches, radians).",
        " * Follow legs[i] in order (follower.followPath(legs[i], true)); the comments between the legs say",
        " * what the robot does in between. Where the plan runs on at speed from one part to the next (into",
        " * and out of a spike row), the parts are paths of one PathChain, which Pedro follows without",
        " * stopping; each PathChain ends where the plan stops.",
        " */",
        f"public class {class_name} {{",
        f"    public static final Pose START_POSE = new Pose({_num(start[0])}, {_num(start[1])}, "
        f"{_num(wrap_angle_float(start[2]))});",
        f"    public static final int LEG_COUNT = {n_legs};",
        "",
        "    public static PathChain[] buildLegs(Follower follower) {",
        f"        PathChain[] legs = new PathChain[{n_legs}];",
        *("        " + line for line in body),
        "        return legs;",
        "    }",
        "}",
        "",
    ]
    return "\n".join(out)


def _moving_lines(segment, pose0: np.ndarray, pose1: np.ndarray, at: int) -> tuple[list[str], set[str]]:
    """Builder lines (and the imports they use) for a segment that moves: a path, a free path, a
    straight move; ParameterError for anything else (``at``: where, for the message)."""
    if isinstance(segment, PathSegment):
        return _path_leg(segment.path, float(segment.s_grid_in[0]), float(segment.s_grid_in[-1]))
    if isinstance(segment, OptimalSegment):
        lines = ["// a free path (optimize_path): each piece is its exact curve; Pedro turns linearly in t"]
        for p0, p1, p2, h0, h1 in free_path_pieces(segment):
            lines.append(f".addPath(new BezierCurve({_pose(p0)}, {_pose(p1)}, {_pose(p2)}))")
            lines.append(f".setLinearHeadingInterpolation({_heading(h0)}, {_heading(h1)})")
        return lines, {"geometry.BezierCurve"}
    if isinstance(segment, RuckigSegment) and segment_straight(segment, pose0, pose1):
        lines = [
            f".addPath(new BezierLine({_pose(pose0[:2])}, {_pose(pose1[:2])}))",
            f".setLinearHeadingInterpolation({_heading(pose0[2])}, {_heading(pose1[2])})",
        ]
        return lines, {"geometry.BezierLine"}
    raise ParameterError(
        f"segment {at} ({type(segment).__name__}) moves along a curve that is not a path: "
        f"only paths, straight moves, turns in place and holds can be exported"
    )


def _path_leg(path: GeometricPath, s0: float, s1: float) -> tuple[list[str], set[str]]:
    """Builder lines for the path on [s0, s1]: one BezierLine when straight, else a quintic per piece."""
    pieces = bezier_pieces(path, s0, s1)
    points = pieces.control_points_field
    ends = path.eval(np.array([s0, s1]))
    straight = within_chord(points, ends[0, :2], ends[1, :2])
    modes = [path.modes[int(i)] for i in path.segment_index(0.5 * (pieces.s_lo_in + pieces.s_hi_in))]
    if straight:
        # One line per waypoint segment, so that each keeps its own heading mode; p is linear in s.
        cuts = path.knots_s[(path.knots_s > s0 + 1e-9) & (path.knots_s < s1 - 1e-9)]
        edges = np.concatenate([[s0], cuts, [s1]])
        xy = path.eval(edges)[:, :2]
        spans = [
            (lo, hi, [_pose(xy[i]), _pose(xy[i + 1])], path.modes[int(path.segment_index(np.array([lo]))[0])])
            for i, (lo, hi) in enumerate(zip(edges[:-1], edges[1:], strict=True))
        ]
        used = {"geometry.BezierLine"}
    else:
        spans = [
            (lo, hi, [_pose(p) for p in cps], mode)
            for lo, hi, cps, mode in zip(pieces.s_lo_in, pieces.s_hi_in, points, modes, strict=True)
        ]
        used = {"geometry.BezierCurve"}
    lines: list[str] = []
    for lo, hi, poses, mode in spans:
        kind = "BezierLine" if straight else "BezierCurve"
        lines.append(f".addPath(new {kind}({', '.join(poses)}))")
        heading_line = _heading_line(path, mode, lo, hi)
        if "facingPoint" in heading_line:
            used.add("paths.HeadingInterpolator")
            lines.append("// check facingPoint in your Pedro version: some 2.0.x releases swap x and y in it")
        lines.append(heading_line)
        if isinstance(mode, Tangent) and abs(wrap_angle_float(mode.offset_rad - math.pi)) < 1e-12:
            lines.append(".setReversed()")
    linear = [
        (lo, hi) for lo, hi, _, mode in spans if _heading_line(path, mode, lo, hi).startswith(".setLin")
    ]
    gap = max((_linear_gap(path, lo, hi) for lo, hi in linear), default=0.0)
    if gap > STILL_TOL:
        first = next(i for i, line in enumerate(lines) if line.startswith(".setLinear"))
        lines.insert(
            first,
            f"// Pedro turns linearly in t (the shorter way); the plan's heading (spline, blend) is not: "
            f"up to {gap:.2g} rad apart",
        )
    return lines, used


def _linear_gap(path: GeometricPath, lo: float, hi: float) -> float:
    """Largest |plan heading - linear-in-u heading| on [lo, hi] (rad), u = (s - lo) / (hi - lo)."""
    u = np.linspace(0.0, 1.0, 17)
    h = path.eval(lo + u * (hi - lo))[:, 2]
    return float(np.max(np.abs(h - (h[0] + u * (h[-1] - h[0])))))


def _heading_line(path: GeometricPath, mode: object, lo: float, hi: float) -> str:
    h0, h1 = path.eval(np.array([lo, hi]))[:, 2]
    if isinstance(mode, Constant):
        return f".setConstantHeadingInterpolation({_heading(h0)})"
    if (
        isinstance(mode, Tangent)
        and min(abs(wrap_angle_float(mode.offset_rad - offset)) for offset in (0.0, math.pi)) < 1e-12
        and lo >= path.blend_in
    ):
        return ".setTangentHeadingInterpolation()"
    if isinstance(mode, Face) and abs(mode.offset_rad) < 1e-12 and lo >= path.blend_in:
        x, y = field_to_pedro(np.asarray(mode.point_field, dtype=float))
        return f".setHeadingInterpolation(HeadingInterpolator.facingPoint(new Pose({_num(x)}, {_num(y)})))"
    return f".setLinearHeadingInterpolation({_heading(h0)}, {_heading(h1)})"


# --- what the routine is doing ------------------------------------------------------------------------


def _cap_note(what: PlanPart | None) -> str:
    """``"; the plan caps it at v in/s ..."`` for a capped part (Pedro has no per-path speed cap)."""
    if what is None or what.speed_cap_in_per_s is None:
        return ""
    return (
        f"; the plan caps it at {what.speed_cap_in_per_s:g} in/s (Pedro has no per-path speed cap: "
        "limit it in your OpMode)"
    )


def _hold_note(plan: RoutinePlan | None, what: PlanPart | None) -> str:
    if plan is None or what is None:
        return ""
    shot = next((s for s in plan.shots if s.index == what.index), None)
    if shot is not None and what.part == "flywheel":
        return f": flywheel spin-up to {shot.ticks_per_s:.0f} ticks/s (action {what.index}, {what.label})"
    if shot is not None and what.part == "feed":
        return (
            f": feed {shot.balls} artifact(s) at {shot.ticks_per_s:.0f} ticks/s "
            f"(action {what.index}, {what.label})"
        )
    return what.note()
