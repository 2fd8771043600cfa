"""Pass-through conditions of a free path (docs/design.md §12): what
:func:`~basebot_plan.motion.optimal.optimize_path` must meet at each interior waypoint, the check of its
``passes`` argument, and the check that a pose meets one.

By default an interior waypoint is passed through at its position, heading free (:class:`PassPoint` with
radius 0). :class:`PassPose` pins the pose; :class:`PassPoint` asks for the centre within r of a point
(heading free or within a range); :class:`PassRegion` for the centre in a convex polygon, optionally
facing a point at a distance in a range (:func:`~basebot_plan.shots.regions.shot_region` gives the shot
planner's conditions for a launch zone: facing the goal's aim point at a feasible shot distance, eq. 9-10).
Any of them may require the robot to stop there (``stop``). How each becomes rows of the problem is
:meth:`~basebot_plan.motion.optimal_nlp.OptimalPlanner`'s.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .._checks import (
    MAX_POSITION_IN,
    finite_array,
    finite_scalar,
    instance_of,
    nonnegative_scalar,
    pose_vector,
    single_vector,
)
from ..errors import ParameterError
from ..field import ConvexPolygon
from ..geometry import wrap_angle


@dataclass(frozen=True)
class PassPose:
    """Pass through a pose exactly: position and heading pinned.

    Attributes:
        pose_field: (3,) ``[x_in, y_in, heading_rad]``; the heading is met on the guess's branch
            (whole turns added).
        stop: come to rest there (a shot, an intake).
    """

    pose_field: tuple[float, float, float]
    stop: bool = False

    def __post_init__(self) -> None:
        pose = pose_vector(self.pose_field, "PassPose.pose_field")
        object.__setattr__(self, "pose_field", tuple(float(v) for v in pose))
        instance_of(self.stop, bool, "PassPose.stop")


@dataclass(frozen=True)
class PassPoint:
    """Pass within ``radius_in`` of a point, the heading free or within a range.

    Attributes:
        point_in: (2,) ``[x_in, y_in]``.
        radius_in: the tolerance (in), >= 0; 0 passes through the point exactly.
        heading_rad: the heading to keep near (on the guess's branch), or None (free).
        heading_tol_rad: with ``heading_rad``: the heading stays within ``heading_rad +- heading_tol_rad``.
        stop: come to rest there.
    """

    point_in: tuple[float, float]
    radius_in: float = 0.0
    heading_rad: float | None = None
    heading_tol_rad: float = 0.0
    stop: bool = False

    def __post_init__(self) -> None:
        point = single_vector(self.point_in, "PassPoint.point_in", 2, max_abs=MAX_POSITION_IN)
        object.__setattr__(self, "point_in", (float(point[0]), float(point[1])))
        nonnegative_scalar(self.radius_in, "PassPoint.radius_in", max_abs=MAX_POSITION_IN)
        if self.heading_rad is not None:
            finite_scalar(self.heading_rad, "PassPoint.heading_rad", max_abs=1e3)
        nonnegative_scalar(self.heading_tol_rad, "PassPoint.heading_tol_rad", max_abs=math.pi)
        instance_of(self.stop, bool, "PassPoint.stop")


@dataclass(frozen=True)
class PassRegion:
    """Pass with the robot's centre anywhere in a convex polygon, optionally facing a point.

    Attributes:
        polygon: the region (a :class:`~basebot_plan.field.ConvexPolygon`, e.g. a launch zone's).
        face_in: (2,) a point the heading must face there (the goal's aim point), or None (free).
        heading_tol_rad: with ``face_in``: the largest angle between the heading and the bearing to it.
        distance_range_in: with ``face_in``: ``(lo, hi)`` distance to it (in), or None (any).
        stop: come to rest there (a shot).
    """

    polygon: ConvexPolygon
    face_in: tuple[float, float] | None = None
    heading_tol_rad: float = 0.0
    distance_range_in: tuple[float, float] | None = None
    stop: bool = False

    def __post_init__(self) -> None:
        instance_of(self.polygon, ConvexPolygon, "PassRegion.polygon")
        if self.face_in is not None:
            point = single_vector(self.face_in, "PassRegion.face_in", 2, max_abs=MAX_POSITION_IN)
            object.__setattr__(self, "face_in", (float(point[0]), float(point[1])))
        nonnegative_scalar(self.heading_tol_rad, "PassRegion.heading_tol_rad", max_abs=0.5 * math.pi)
        if self.distance_range_in is not None:
            if self.face_in is None:
                raise ParameterError(
                    "PassRegion.distance_range_in needs face_in (the point it is measured to)"
                )
            lo, hi = finite_array(
                self.distance_range_in, "PassRegion.distance_range_in", max_abs=MAX_POSITION_IN
            )
            if not 0.0 < lo <= hi:
                raise ParameterError(
                    "PassRegion.distance_range_in must be (lo, hi) with 0 < lo <= hi, got "
                    f"{self.distance_range_in}"
                )
            object.__setattr__(self, "distance_range_in", (float(lo), float(hi)))
        instance_of(self.stop, bool, "PassRegion.stop")


PassThrough = PassPose | PassPoint | PassRegion


def checked_passes(passes: object, waypoints: np.ndarray) -> tuple[PassThrough, ...]:
    """``optimize_path``'s ``passes``: one pass-through per interior waypoint of ``waypoints`` (N, 3), a
    None entry (or ``passes`` None) the default one (its position, heading free)."""
    n = len(waypoints) - 2
    if passes is None:
        return tuple(PassPoint(tuple(w[:2])) for w in waypoints[1:-1])
    if not isinstance(passes, Sequence) or isinstance(passes, str):
        raise ParameterError(
            f"passes must be a sequence of PassPose, PassPoint, PassRegion or None, got {passes!r}"
        )
    if len(passes) != n:
        raise ParameterError(f"passes must have one entry per interior waypoint ({n}), got {len(passes)}")
    out = []
    for i, spec in enumerate(passes):
        if spec is None:
            spec = PassPoint(tuple(waypoints[i + 1, :2]))
        if not isinstance(spec, PassPose | PassPoint | PassRegion):
            raise ParameterError(f"passes[{i}] must be PassPose, PassPoint, PassRegion or None, got {spec!r}")
        out.append(spec)
    return tuple(out)


def pass_met(spec: PassThrough, pose: np.ndarray, vel: np.ndarray, tol: float = 1e-3) -> bool:
    """Whether a pose (3,) and velocity (3,) meet a pass-through (to ``tol`` in, rad, in/s)."""
    if spec.stop and np.max(np.abs(vel)) > tol:
        return False
    if isinstance(spec, PassPose):
        target = np.array(spec.pose_field)
        return bool(
            np.hypot(*(pose[:2] - target[:2])) <= tol and abs(float(wrap_angle(pose[2] - target[2]))) <= tol
        )
    if isinstance(spec, PassPoint):
        if np.hypot(*(pose[:2] - np.array(spec.point_in))) > spec.radius_in + tol:
            return False
        return (
            spec.heading_rad is None
            or abs(float(wrap_angle(pose[2] - spec.heading_rad))) <= spec.heading_tol_rad + tol
        )
    if not bool(spec.polygon.contains(pose[:2], tol_in=tol)):
        return False
    if spec.face_in is None:
        return True
    d = np.array(spec.face_in) - pose[:2]
    if abs(float(wrap_angle(math.atan2(d[1], d[0]) - pose[2]))) > spec.heading_tol_rad + tol:
        return False
    if spec.distance_range_in is None:
        return True
    lo, hi = spec.distance_range_in
    return lo - tol <= float(np.hypot(*d)) <= hi + tol
