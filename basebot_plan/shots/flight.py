"""The artifact's flight to the goal's opening, stopped or on the move (reference §1, eq. 1-5, plus the
launcher's velocity), and whether it scores: the one home of that model, which ``simulate``, the
spread model (:mod:`~basebot_plan.shots.spread`) and the tests fly.

**Flight** (:func:`ball_pass`, reference §1, eq. 1-5, plus the launcher's velocity). The launcher fires
along the robot's +x axis (the shot planner's ASSUMPTION, shots/feasibility.py) at the launch angle theta
with v0 = ticks / K (K = :func:`~basebot_plan.robot.ballistics.ticks_per_ft_s`), from the launcher point
and with its velocity, robot rotation included (:func:`~basebot_plan.shots.moving.release_state`, the
one home of that model; at the robot's centre by default). The ball's horizontal velocity is
``u = v0 cos(theta) (cos h, sin h) + u_L``, its vertical speed ``w = v0 sin(theta)``; with s = |u|,
e = u / s and r the aim point relative to the launcher (ft), the ball reaches the aim point's distance
along its flight D = r . e after t = D / s at height ``z = w t - g t^2 / 2`` and passes it ``L = e x r``
to the side. At rest this is eq. 5, ``z = D tan(theta) - g D^2 / (2 v0^2 cos^2(theta))``.

**Scored** when D > 0, ``|z - y| <= goal.opening_height_tolerance_in`` (the band of
:func:`~basebot_plan.shots.scoring.scoring_window`, y = ``robot.shooter.target_height_ft``, the height the
planner aimed at) and ``|L| <= goal.opening_width_in / 2``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..field import Goal
from ..params import IN_PER_FT, ShooterParams
from ..robot.ballistics import checked_shooter

FLYWHEEL_SPEED_ERROR_FRACTION = 0.02
"""Default relative std of the flywheel speed at release (the shot planner's default, docs/design.md §5)."""


@dataclass(frozen=True)
class BallPass:
    """Where a ball passes the aim point's distance (arrays of the broadcast sample shape, or floats).

    Attributes:
        along_ft: D, the aim point's distance along the ball's horizontal flight (ft); <= 0: flying away.
        lateral_ft: L, the aim point's offset to the left (+) or right (-) of the ball's line of flight (ft).
        height_ft: z, the ball's height above the launcher at D (ft); NaN where D <= 0.
    """

    along_ft: np.ndarray | float
    lateral_ft: np.ndarray | float
    height_ft: np.ndarray | float


def ball_pass(
    launch_xy_ft: np.ndarray,
    heading_rad: np.ndarray | float,
    speed_ft_s: np.ndarray | float,
    aim_xy_ft: np.ndarray,
    *,
    vel_field_ft_s: np.ndarray | None = None,
    shooter: ShooterParams | None = None,
) -> BallPass:
    """A point mass launched at theta, carried by the robot's velocity, at the aim point (module doc).

    ``z = w t - g t^2 / 2`` with ``t = D / s``: at rest it is eq. 5 of the reference,
    ``z = D tan(theta) - g D^2 / (2 v0^2 cos^2(theta))``.

    Args:
        launch_xy_ft: the launcher's field position (..., 2), ft.
        heading_rad: the direction the launcher fires (...), rad CCW from +x.
        speed_ft_s: v0 (...), ft/s, > 0.
        aim_xy_ft: the aim point (..., 2), ft.
        vel_field_ft_s: the robot's field velocity (..., 2), ft/s; at rest by default.
        shooter: theta and g; the tuned shooter by default.
    """
    shooter = checked_shooter(shooter)
    theta = shooter.launch_angle_rad
    heading = np.asarray(heading_rad, dtype=float)
    v0 = np.asarray(speed_ft_s, dtype=float)
    u = (v0 * math.cos(theta))[..., None] * np.stack([np.cos(heading), np.sin(heading)], axis=-1)
    if vel_field_ft_s is not None:
        u = u + np.asarray(vel_field_ft_s, dtype=float)
    s = np.linalg.norm(u, axis=-1)
    e = u / s[..., None]
    r = np.asarray(aim_xy_ft, dtype=float) - np.asarray(launch_xy_ft, dtype=float)
    along = np.einsum("...i,...i->...", r, e)
    lateral = e[..., 0] * r[..., 1] - e[..., 1] * r[..., 0]
    t = along / s
    height = np.where(along > 0.0, v0 * math.sin(theta) * t - 0.5 * shooter.gravity_ft_per_s2 * t * t, np.nan)
    if height.ndim == 0:
        return BallPass(float(along), float(lateral), float(height))
    return BallPass(along, lateral, height)


def scored(passed: BallPass, goal: Goal, shooter: ShooterParams) -> np.ndarray | bool:
    """True where a ball passes within the goal's opening: D > 0, |z - y| <= the height tolerance and
    |L| <= half the opening's width (module doc); y = ``shooter.target_height_ft``."""
    tol_ft = goal.opening_height_tolerance_in / IN_PER_FT
    half_width_ft = goal.opening_width_in / 2.0 / IN_PER_FT
    with np.errstate(invalid="ignore"):
        ok = (
            (np.asarray(passed.along_ft) > 0.0)
            & (np.abs(np.asarray(passed.height_ft) - shooter.target_height_ft) <= tol_ft)
            & (np.abs(np.asarray(passed.lateral_ft)) <= half_width_ft)
        )
    return bool(ok) if ok.ndim == 0 else ok
