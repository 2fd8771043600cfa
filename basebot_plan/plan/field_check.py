"""The robot's footprint against the field: walls and keep-outs along a trajectory (docs/design.md §10).

The footprint is the robot file's rectangle (``Footprint.length_in`` along the heading, ``width_in``
across it), centred on the pose and rotated with the heading. At every sample:

- **walls**: each corner stays ``Footprint.wall_clearance_in`` inside the walls (0 = the nominal
  144 in field; 1.5 plans for the measured 141 in). Penetration = how far the worst corner is past
  that line (in).
- **keep-outs** (the goals' bases, any convex polygon of the field): the rectangle must not overlap
  the polygon. Penetration = the separating-axis overlap, the shortest distance the robot would have
  to move to clear it (in): for convex shapes, min over the edge normals of both of
  ``min(max_A, max_B) - max(min_A, min_B)``.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .._checks import in_range, instance_of
from ..errors import InfeasiblePathError
from ..field import Field
from ..geometry import rotate, rotate_cos_sin
from ..params import RobotParams
from .trajectory import Trajectory

if TYPE_CHECKING:
    from .shots import KeepOut

_SIGNS = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])  # corners, CCW


@dataclass(frozen=True)
class FieldCollision:
    """The worst overlap with one obstacle.

    Attributes:
        obstacle: ``"walls"`` or the keep-out's name (``"red goal"``).
        time_s: when it is deepest (s, on the trajectory's clock).
        pose_field: (3,) the pose then.
        depth_in: how far into the obstacle (in).
    """

    obstacle: str
    time_s: float
    pose_field: np.ndarray
    depth_in: float

    def __str__(self) -> str:
        x, y, h = self.pose_field
        return (
            f"the footprint enters {self.obstacle} by {self.depth_in:.2f} in at t = {self.time_s:.3f} s "
            f"(pose {x:.1f}, {y:.1f} in, {np.degrees(h):.1f} deg)"
        )


CONTACT_TOL_IN = 1e-3
"""Deepest overlap (in) counted as touching, not a collision: 25 um, far below any robot's build
tolerance, and above the rounding of a heading written to four decimals (1.5708 for pi/2 puts an 18 in
footprint 3e-5 in past the wall it stands against)."""


def footprint_corners(pose_field: np.ndarray, robot: RobotParams) -> np.ndarray:
    """The footprint's corners (N, 4, 2), field frame, for poses (N, 3)."""
    half = np.array([robot.footprint.length_in, robot.footprint.width_in]) / 2.0
    local = _SIGNS * half  # (4, 2)
    return rotate(local[None, :, :], pose_field[:, None, 2]) + pose_field[:, None, :2]


def footprint_half_extents_in(robot: RobotParams, heading_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Half extents (x, y) (in) of the footprint rotated by ``heading_rad`` (...): its axis-aligned
    bounding box is centre +- (hl |cos h| + hw |sin h|, hl |sin h| + hw |cos h|)."""
    hl, hw = 0.5 * robot.footprint.length_in, 0.5 * robot.footprint.width_in
    c, s = np.abs(np.cos(heading_rad)), np.abs(np.sin(heading_rad))
    return hl * c + hw * s, hl * s + hw * c


def _overlap_depth(
    corners: np.ndarray, headings: np.ndarray, vertices: np.ndarray, normals: np.ndarray
) -> np.ndarray:
    """Separating-axis overlap (N,) of rectangles (N, 4, 2) with one convex polygon; <= 0 = apart."""
    axes_rect = np.stack([np.cos(headings), np.sin(headings)], axis=-1)
    axes_rect = np.stack(
        [axes_rect, np.stack([-axes_rect[:, 1], axes_rect[:, 0]], axis=-1)], axis=1
    )  # (N,2,2)
    axes = np.concatenate([np.broadcast_to(normals, (corners.shape[0],) + normals.shape), axes_rect], axis=1)
    proj_rect = np.einsum("nak,nck->nac", axes, corners)  # (N, A, 4)
    proj_poly = np.einsum("nak,vk->nav", axes, vertices)  # (N, A, V)
    overlap = np.minimum(proj_rect.max(-1), proj_poly.max(-1)) - np.maximum(
        proj_rect.min(-1), proj_poly.min(-1)
    )
    return overlap.min(axis=1)


def field_walls_in(field: Field, robot: RobotParams) -> tuple[float, float, float, float]:
    """``(x_min, x_max, y_min, y_max)`` (in) the footprint's corners must stay within: the field's walls
    moved in by the robot file's ``wall_clearance_in``."""
    clear = robot.footprint.wall_clearance_in
    return (field.x_min_in + clear, field.x_max_in - clear, field.y_min_in + clear, field.y_max_in - clear)


def wall_depths_in(
    pose_field: np.ndarray, walls_in, robot: RobotParams, *, corners: np.ndarray | None = None
) -> np.ndarray:
    """How far the footprint's worst corner is past the walls, for each pose.

    Args:
        pose_field: (N, 3) poses.
        walls_in: ``(x_min, x_max, y_min, y_max)`` (in), wall clearance already applied.
        robot: the footprint.
        corners: the poses' :func:`footprint_corners` (N, 4, 2), where the caller has them.

    Returns:
        (N,) depths (in); <= 0 is inside.
    """
    corners = footprint_corners(pose_field, robot) if corners is None else corners
    x_min, x_max, y_min, y_max = walls_in
    past = np.stack(
        [x_min - corners[..., 0], corners[..., 0] - x_max, y_min - corners[..., 1], corners[..., 1] - y_max]
    )
    return past.max(axis=(0, 2))


def circle_depths_in(pose_field: np.ndarray, circles: Iterable[KeepOut], robot: RobotParams) -> np.ndarray:
    """How far each circle reaches into the footprint (the robot file's rectangle), for each pose.

    The circle's centre in the robot frame, clamped to the rectangle, is the footprint's nearest point:
    depth = r - that distance (inside the rectangle: r plus the distance to its nearest side).

    Args:
        pose_field: (N, 3) poses.
        circles: :class:`~basebot_plan.plan.shots.KeepOut` circles (C of them).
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


def field_collisions(
    trajectory: Trajectory, field: Field, robot: RobotParams | None = None, *, dt_s: float = 0.01
) -> tuple[FieldCollision, ...]:
    """Every obstacle the footprint enters along ``trajectory``, each at its deepest (empty = clear).

    Args:
        trajectory: what to check (sampled every ``dt_s`` and at its end).
        field: the walls and keep-outs (``field.keep_outs``).
        robot: the footprint and wall clearance; the trajectory's robot by default.
        dt_s: sampling step (s), in [1e-4, 0.1].
    """
    instance_of(trajectory, Trajectory, "trajectory")
    instance_of(field, Field, "field")
    robot = trajectory.robot if robot is None else instance_of(robot, RobotParams, "robot")
    dt_s = in_range(dt_s, "dt_s", 1e-4, 0.1, "s")
    t = np.append(np.arange(0.0, trajectory.duration, dt_s), trajectory.duration)
    pose = trajectory.sample(t).pose_field
    corners = footprint_corners(pose, robot)
    past = wall_depths_in(pose, field_walls_in(field, robot), robot, corners=corners)
    out = []
    if past.max() > CONTACT_TOL_IN:
        k = int(np.argmax(past))
        out.append(FieldCollision("walls", float(t[k]), pose[k].copy(), float(past[k])))
    for name, polygon in field.keep_outs:
        normals, _ = polygon.halfplanes
        depth = _overlap_depth(corners, pose[:, 2], polygon.vertices, normals)
        if depth.max() > CONTACT_TOL_IN:
            k = int(np.argmax(depth))
            out.append(FieldCollision(name, float(t[k]), pose[k].copy(), float(depth[k])))
    return tuple(out)


def require_clear(trajectory: Trajectory, field: Field | None, what: str) -> Trajectory:
    """``trajectory`` if its footprint stays clear of ``field`` (or ``field`` is None), else
    :class:`~basebot_plan.errors.InfeasiblePathError` naming every obstacle, the time, pose and depth."""
    if field is None:
        return trajectory
    hits = field_collisions(trajectory, field)
    if hits:
        raise InfeasiblePathError(f"{what} hits the field: " + "; ".join(str(h) for h in hits))
    return trajectory
