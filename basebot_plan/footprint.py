"""The robot's footprint against the field: the one home for walls, keep-outs and zones (docs/design.md §10).

The footprint is the robot file's rectangle (``Footprint.length_in`` along the heading, ``width_in``
across it), centred on the pose and rotated with the heading. For any poses:

- **walls**: each corner stays ``Footprint.wall_clearance_in`` inside the walls (0 = the nominal
  144 in field; 1.5 plans for the measured 141 in). Depth = how far the worst corner is past that line
  (in).
- **keep-outs** (the goals' bases, any convex polygon of the field): the rectangle must not overlap
  the polygon. Depth = the separating-axis overlap, the shortest distance the robot would have to move
  to clear it (in): for convex shapes, min over the edge normals of both of
  ``min(max_A, max_B) - max(min_A, min_B)``.
- **circles** (:class:`KeepOutCircle`: another robot, a structure): depth = the radius less the distance from
  the centre to the rectangle.

The trajectory-level check (:func:`~basebot_plan.motion.field_check.field_collisions`), the shot
checks, the shot planner, the free-path optimizer and the routine planner all ask this module.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from ._checks import MAX_POSITION_IN, finite_array, finite_scalar, items, nonnegative_scalar
from .errors import ParameterError
from .field import ConvexPolygon, Field
from .geometry import rotate, rotate_cos_sin
from .params import RobotParams

CONTACT_TOL_IN = 1e-3
"""Deepest overlap (in) counted as touching, not a collision: 25 um, far below any robot's build
tolerance, and above the rounding of a heading written to four decimals (1.5708 for pi/2 puts an 18 in
footprint 3e-5 in past the wall it stands against)."""


ZONE_EDGE_TOL_IN = 1e-6
"""A centre this close to a zone's edge, or a footprint touching it, counts as over the zone."""

CORNER_SIGNS = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
"""The footprint's corners in the robot frame, counter-clockwise, as signs of the half length and width."""


@dataclass(frozen=True)
class KeepOutCircle:
    """A keep-out circle (another robot, a structure): the robot's footprint may not enter it.

    Attributes:
        x_in, y_in: centre (in).
        radius_in: radius (in), >= 0.
    """

    x_in: float
    y_in: float
    radius_in: float

    def __post_init__(self) -> None:
        finite_scalar(self.x_in, "KeepOutCircle.x_in", max_abs=MAX_POSITION_IN)
        finite_scalar(self.y_in, "KeepOutCircle.y_in", max_abs=MAX_POSITION_IN)
        nonnegative_scalar(self.radius_in, "KeepOutCircle.radius_in", max_abs=MAX_POSITION_IN)


def keep_outs(keep_out: Iterable[KeepOutCircle | tuple[float, float, float]]) -> tuple[KeepOutCircle, ...]:
    """Any iterable of :class:`KeepOutCircle` or ``(x_in, y_in, radius_in)``, read once, as KeepOuts."""
    out = []
    for i, k in enumerate(items(keep_out, "keep_out", "KeepOutCircle or (x_in, y_in, radius_in) circles")):
        if isinstance(k, KeepOutCircle):
            out.append(k)
        else:
            arr = finite_array(k, f"keep_out[{i}]")
            if arr.shape != (3,):
                raise ParameterError(f"keep_out[{i}] must be (x_in, y_in, radius_in), got {k!r}")
            out.append(KeepOutCircle(*map(float, arr)))
    return tuple(out)


def footprint_corners(pose_field: np.ndarray, robot: RobotParams, grow_in: float = 0.0) -> np.ndarray:
    """The footprint's corners (N, 4, 2), field frame, for poses (N, 3); ``grow_in`` moves every side
    out by that much (a margin)."""
    half = np.array([robot.footprint.length_in, robot.footprint.width_in]) / 2.0 + grow_in
    local = CORNER_SIGNS * half  # (4, 2)
    return rotate(local[None, :, :], pose_field[:, None, 2]) + pose_field[:, None, :2]


def footprint_half_extents_in(robot: RobotParams, heading_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Half extents (x, y) (in) of the footprint rotated by ``heading_rad`` (...): its axis-aligned
    bounding box is centre +- (hl |cos h| + hw |sin h|, hl |sin h| + hw |cos h|)."""
    hl, hw = 0.5 * robot.footprint.length_in, 0.5 * robot.footprint.width_in
    c, s = np.abs(np.cos(heading_rad)), np.abs(np.sin(heading_rad))
    return hl * c + hw * s, hl * s + hw * c


def overlap_depth(
    centres: np.ndarray,
    headings: np.ndarray,
    half_length_in: float,
    half_width_in: float,
    polygon: ConvexPolygon,
) -> np.ndarray:
    """Separating-axis overlap (N,) of rectangles (centres (N, 2), headings (N,), half sizes along and
    across the heading) with one convex polygon; <= 0 = apart.

    On each axis (the polygon's normals, the rectangle's two axes) the overlap of the two projections is
    ``min(max_A, max_B) - max(min_A, min_B)``; the rectangle's projection on a unit axis n is its centre's
    +- (hl |u.n| + hw |w.n|) (u, w its axes), so no corners are formed."""
    # Arrays are (axes or vertices, N): every reduction runs over a short first axis, vectorised over N.
    c, s = np.cos(headings), np.sin(headings)
    normals, _ = polygon.halfplanes
    nx, ny = normals[:, :1], normals[:, 1:]  # (A, 1)
    # The polygon's normals: its own projection is fixed (computed with it), the rectangle's is
    # centre +- radius.
    centre_n = nx * centres[:, 0] + ny * centres[:, 1]  # (A, N)
    radius = half_length_in * np.abs(nx * c + ny * s) + half_width_in * np.abs(ny * c - nx * s)
    lo, hi = polygon.normal_extents
    worst = (np.minimum(centre_n + radius, hi) - np.maximum(centre_n - radius, lo)).min(axis=0)
    # The rectangle's axes u = (c, s), w = (-s, c): the polygon's projection is its vertices'.
    vertices = polygon.vertices
    vx, vy = vertices[:, :1], vertices[:, 1:]  # (V, 1)
    for ax, ay, half in ((c, s, half_length_in), (-s, c, half_width_in)):
        centre_a = centres[:, 0] * ax + centres[:, 1] * ay  # (N,)
        verts = vx * ax + vy * ay  # (V, N)
        along = np.minimum(centre_a + half, verts.max(axis=0)) - np.maximum(
            centre_a - half, verts.min(axis=0)
        )
        worst = np.minimum(worst, along)
    return worst


def polygon_depths_in(
    pose_field: np.ndarray, polygon: ConvexPolygon, robot: RobotParams, *, grow_in: float = 0.0
) -> np.ndarray:
    """How far the footprint (grown by ``grow_in`` on every side) overlaps a convex polygon, for each
    pose (N,) (in): the separating-axis overlap, > 0 overlapping, 0 touching, < 0 apart."""
    pose = np.asarray(pose_field, dtype=float).reshape(-1, 3)
    hl, hw = 0.5 * robot.footprint.length_in + grow_in, 0.5 * robot.footprint.width_in + grow_in
    return overlap_depth(pose[:, :2], pose[:, 2], hl, hw, polygon)


def over_zone(
    pose_field: np.ndarray, polygon: ConvexPolygon, robot: RobotParams, rule: str, *, grow_in: float = 0.0
) -> np.ndarray:
    """Whether each pose (N, 3) is over a zone by the field file's rule (N,) bool: ``"center"``, the
    robot's centre inside or on the zone's edge; ``"footprint"``, any part of the footprint (grown by
    ``grow_in``) over it, touching included."""
    pose = np.asarray(pose_field, dtype=float).reshape(-1, 3)
    if rule == "center":
        return polygon.contains(pose[:, :2], tol_in=ZONE_EDGE_TOL_IN)
    if rule != "footprint":
        raise ParameterError(f"rule must be 'center' or 'footprint', got {rule!r}")
    return polygon_depths_in(pose, polygon, robot, grow_in=grow_in) >= -ZONE_EDGE_TOL_IN


@dataclass(frozen=True)
class FootprintDepths:
    """How far the footprint reaches into each obstacle at each of N poses (in; > ``CONTACT_TOL_IN`` is
    a collision, less is clear or touching).

    Attributes:
        walls_in: (N,) past the walls less the robot file's ``wall_clearance_in``.
        keep_outs_in: the field's keep-out polygons (the goals' bases) by name, each (N,).
        circles_in: (N, C) into each :class:`KeepOutCircle` circle.
    """

    walls_in: np.ndarray
    keep_outs_in: dict[str, np.ndarray]
    circles_in: np.ndarray

    @property
    def worst_in(self) -> np.ndarray:
        """(N,) the deepest of all."""
        return np.max(np.column_stack([self.walls_in, *self.keep_outs_in.values(), self.circles_in]), axis=1)

    @property
    def clear(self) -> np.ndarray:
        """(N,) bool: nothing deeper than ``CONTACT_TOL_IN``."""
        return self.worst_in <= CONTACT_TOL_IN


def footprint_depths_in(
    pose_field: np.ndarray, field: Field, robot: RobotParams, circles: Iterable[KeepOutCircle] = ()
) -> FootprintDepths:
    """The footprint at poses (N, 3) against the field's walls (with the wall clearance), its keep-out
    polygons and any keep-out circles: the one check every planner and :func:`validate` share."""
    pose = np.asarray(pose_field, dtype=float).reshape(-1, 3)
    walls = wall_depths_in(pose, field_walls_in(field, robot), robot)
    polygons = {name: polygon_depths_in(pose, polygon, robot) for name, polygon in field.keep_outs}
    return FootprintDepths(walls, polygons, circle_depths_in(pose, circles, robot))


def field_walls_in(field: Field, robot: RobotParams) -> tuple[float, float, float, float]:
    """``(x_min, x_max, y_min, y_max)`` (in) the footprint's corners must stay within: the field's walls
    moved in by the robot file's ``wall_clearance_in``."""
    clear = robot.footprint.wall_clearance_in
    return (field.x_min_in + clear, field.x_max_in - clear, field.y_min_in + clear, field.y_max_in - clear)


def wall_depths_in(pose_field: np.ndarray, walls_in, robot: RobotParams) -> np.ndarray:
    """How far the footprint's worst corner is past the walls, for each pose (N, 3): the rotated
    rectangle's axis-aligned extents (:func:`footprint_half_extents_in`) against ``walls_in``, ``(x_min,
    x_max, y_min, y_max)`` (in, wall clearance already applied). (N,) depths (in); <= 0 is inside."""
    pose = np.asarray(pose_field, dtype=float).reshape(-1, 3)
    ex, ey = footprint_half_extents_in(robot, pose[:, 2])
    x_min, x_max, y_min, y_max = walls_in
    x, y = pose[:, 0], pose[:, 1]
    return np.max(np.stack([x_min - (x - ex), x + ex - x_max, y_min - (y - ey), y + ey - y_max]), axis=0)


def circle_depths_in(
    pose_field: np.ndarray, circles: Iterable[KeepOutCircle], robot: RobotParams
) -> np.ndarray:
    """How far each circle reaches into the footprint (the robot file's rectangle), for each pose.

    The circle's centre in the robot frame, clamped to the rectangle, is the footprint's nearest point:
    depth = r - that distance (inside the rectangle: r plus the distance to its nearest side).

    Args:
        pose_field: (N, 3) poses.
        circles: :class:`~basebot_plan.footprint.KeepOutCircle` circles (C of them).
        robot: the footprint.

    Returns:
        (N, C) depths (in); <= 0 is clear.
    """
    circles = tuple(circles)
    out = np.zeros((len(pose_field), len(circles)))
    hx, hy = 0.5 * robot.footprint.length_in, 0.5 * robot.footprint.width_in
    c, s = np.cos(pose_field[:, 2]), np.sin(pose_field[:, 2])
    for j, k in enumerate(circles):
        lx, ly = rotate_cos_sin(k.x_in - pose_field[:, 0], k.y_in - pose_field[:, 1], c, -s)
        dx, dy = np.abs(lx) - hx, np.abs(ly) - hy
        outside = np.hypot(np.maximum(dx, 0.0), np.maximum(dy, 0.0))
        inside = np.minimum(np.maximum(dx, dy), 0.0)
        out[:, j] = k.radius_in - (outside + inside)
    return out
