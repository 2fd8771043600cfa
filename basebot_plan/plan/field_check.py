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

from dataclasses import dataclass

import numpy as np

from .._checks import in_range, instance_of
from ..errors import InfeasiblePathError
from ..field import Field
from ..geometry import rotate
from ..params import RobotParams
from .trajectory import Trajectory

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
    clearance = robot.footprint.wall_clearance_in
    past = np.stack(
        [
            field.x_min_in + clearance - corners[..., 0],
            corners[..., 0] - (field.x_max_in - clearance),
            field.y_min_in + clearance - corners[..., 1],
            corners[..., 1] - (field.y_max_in - clearance),
        ],
        axis=-1,
    ).max(axis=(1, 2))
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
