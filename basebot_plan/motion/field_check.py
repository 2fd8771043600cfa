"""The footprint along a trajectory: every wall and keep-out it enters, each at its deepest.

Each sample's depths come from :mod:`basebot_plan.footprint` (walls less the robot file's
``wall_clearance_in``, the field's keep-out polygons by the separating-axis overlap); this module
samples a trajectory and reports the worst of each.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import in_range, instance_of
from ..errors import InfeasiblePathError
from ..field import Field
from ..footprint import CONTACT_TOL_IN, footprint_depths_in
from ..params import RobotParams
from .trajectory import Trajectory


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
    depths = footprint_depths_in(pose, field, robot)
    out = []
    for name, depth in (("walls", depths.walls_in), *depths.keep_outs_in.items()):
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
