"""Lower limits of leg times, for the search's bounds (README.md, "Composing routines").

A leg's time is at least the time a point needs to cover the straight-line distance along its way with
the drive's limits on speed and on the rate of change of speed (the limits toppra keeps along every path,
docs/design.md §4), whatever the path's shape, heading or joins: a path is no shorter than the straight
line, and every other limit (wheel voltage, traction, turning) only slows it further.
"""

from __future__ import annotations

import math

from ..params import RobotParams


def max_translation_speed_in_per_s(robot: RobotParams) -> float:
    """The fastest the robot's centre can move (in/s): every wheel within ``max_wheel_speed_in_per_s``,
    with the mecanum wheel speeds ``vx -+ m vy`` (eq. 38, m the lateral multiplier), is fastest straight
    ahead when m >= 1 and straight sideways, at ``v_max / m``, when m < 1."""
    return robot.limits.max_wheel_speed_in_per_s / min(1.0, robot.drive.lateral_multiplier)


def min_time_s(
    distance_in: float,
    robot: RobotParams,
    *,
    start_speed_in_per_s: float = 0.0,
    end_speed_in_per_s: float = 0.0,
    cap_in_per_s: float | None = None,
) -> float:
    """The least time to cover ``distance_in`` (in, >= 0) starting at no more than
    ``start_speed_in_per_s`` and ending at no more than ``end_speed_in_per_s``, with the speed within
    ``cap_in_per_s`` (``None``: :func:`max_translation_speed_in_per_s`) and its rate of change within
    ``[min_accel_in_per_s2, max_accel_in_per_s2]`` of ``robot.limits``.

    Accelerate at a to the peak v_p, cruise, brake at b; with the boundary speeds v_0, v_1 first cut to
    what the distance can reach (``v_1 <= sqrt(v_0^2 + 2 a d)``, ``v_0 <= sqrt(v_1^2 + 2 b d)``),
    ``v_p = min(v_max, sqrt((2 a b d + b v_0^2 + a v_1^2) / (a + b)))`` and
    ``T = (v_p - v_0) / a + (v_p - v_1) / b + (d - (v_p^2 - v_0^2) / 2a - (v_p^2 - v_1^2) / 2b) / v_p``.
    """
    limits = robot.limits
    v_max = max_translation_speed_in_per_s(robot) if cap_in_per_s is None else cap_in_per_s
    a, b, d = limits.max_accel_in_per_s2, -limits.min_accel_in_per_s2, max(0.0, distance_in)
    if d == 0.0:
        return 0.0
    v0, v1 = min(start_speed_in_per_s, v_max), min(end_speed_in_per_s, v_max)
    v1 = min(v1, math.sqrt(v0 * v0 + 2.0 * a * d))
    v0 = min(v0, math.sqrt(v1 * v1 + 2.0 * b * d))
    vp = min(v_max, math.sqrt((2.0 * a * b * d + b * v0 * v0 + a * v1 * v1) / (a + b)))
    cruise = d - (vp * vp - v0 * v0) / (2.0 * a) - (vp * vp - v1 * v1) / (2.0 * b)
    return (vp - v0) / a + (vp - v1) / b + max(0.0, cruise) / vp
