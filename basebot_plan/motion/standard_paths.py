"""The standard routes: the paths every comparison of this project is made on (docs/design.md §4's
duration table, the feedback search's tracking report, the optimal paths' comparison, the bench).

::

    from basebot_plan.motion.standard_paths import STANDARD_PATHS
    trajectory = STANDARD_PATHS[1].plan()  # 48 in while turning 90 deg
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..params import RobotParams
from .paths import Constant, HeadingMode, Spline
from .timing import plan_path
from .trajectory import Trajectory


@dataclass(frozen=True)
class StandardPath:
    """A named route, planned for any robot.

    Attributes:
        name: what the report calls it.
        waypoints: ``((x_in, y_in, heading_rad), ...)``, at least two.
        heading: the heading mode (:func:`~basebot_plan.motion.timing.plan_path`'s ``heading``).
        start_tangent_rad, end_tangent_rad: direction of travel at the ends, ``None`` for natural ends.
    """

    name: str
    waypoints: tuple[tuple[float, float, float], ...]
    heading: HeadingMode = Spline()
    start_tangent_rad: float | None = None
    end_tangent_rad: float | None = None

    def plan(self, robot: RobotParams | None = None) -> Trajectory:
        """The time-optimal trajectory of this path for ``robot`` (the tuned robot by default).

        Raises:
            ParameterError, InfeasiblePathError: as :func:`~basebot_plan.motion.timing.plan_path`.
        """
        return plan_path(
            np.array(self.waypoints, dtype=float),
            heading=self.heading,
            robot=robot,
            start_tangent_rad=self.start_tangent_rad,
            end_tangent_rad=self.end_tangent_rad,
        )


STANDARD_PATHS = (
    StandardPath("straight 48 in", ((0.0, 0.0, 0.0), (48.0, 0.0, 0.0)), Constant()),
    StandardPath("48 in turning 90 deg", ((0.0, 0.0, 0.0), (48.0, 0.0, math.pi / 2))),
    StandardPath("wall to shooting spot", ((-12.0, -63.0, math.pi / 2), (-12.0, 12.0, 3 * math.pi / 4))),
    StandardPath(
        "quarter turn, radius 36 in",
        ((0.0, -36.0, 0.0), (36.0, 0.0, math.pi / 2)),
        start_tangent_rad=0.0,
        end_tangent_rad=math.pi / 2,
    ),
    StandardPath(
        "5 waypoints (the bench path)",
        (
            (-12.0, -63.0, 1.5708),
            (-36.0, -30.0, 2.0),
            (-10.0, -5.0, 2.6),
            (20.0, 10.0, 2.2),
            (-12.0, 12.0, 2.3562),
        ),
    ),
)
"""The paths of docs/design.md §4's duration table: straight 48 in (constant heading), 48 in while turning
90 deg (spline heading), the wall to the shooting spot (-12, -63, 90 deg) -> (-12, 12, 135 deg), the
quarter-turn curve of radius 36 in (0, -36) -> (36, 0) with its tangents, and the bench's 5 waypoints."""
