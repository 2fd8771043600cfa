"""Holonomic position controller (reference §4.3 eq. 34, Algorithm 4.8 step 4; docs/design.md §3).

All vectors are (x, y, heading) and the command is in the ACTUAL robot frame::

    e      = actual^-1 * target                     pose error seen from the robot, heading wrapped
    v_ff   = B(theta_ff) v_target_field             B(t) = [[c, s, 0], [-s, c, 0], [0, 0, 1]]
    e_vel  = v_ff - v_actual_robot
    v_cmd  = v_ff + K_pos e + K_vel e_vel           K_pos, K_vel diagonal (axial, lateral, heading)

theta_ff is the actual heading by default: the target's field velocity expressed in the frame the
command acts in. RoadRunner uses the target heading instead (it adds the target's own-frame velocity
without re-rotating it); ``rotate_feedforward=False`` reproduces that. The two agree when the actual
and target headings agree.

Aim override: with ``heading_feedback_rad_per_s`` given (the follower's Limelight aim assist, reference
§2.2), that heading rate replaces the heading term of the pose feedback, K_pos[2] * e[2], so the camera
rather than the odometry closes the heading loop; the feedforward and velocity feedback stay.

:meth:`HolonomicController.command` works on arrays (many steps at once, checked);
:meth:`HolonomicController.step` is the same arithmetic on Python floats for one control loop, unchecked,
which the follower calls every loop (a property test keeps the two equal).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import MAX_MOTION, MAX_POSITION_IN, broadcast_together, finite_array
from ..errors import ParameterError
from ..geometry import relative, rotate, rotate_float, wrap_angle_float
from ..params import ControllerGains


@dataclass(frozen=True)
class HolonomicCommand:
    """One controller output; every array is (..., 3) = (x in/s or in, y, heading rad/s or rad), robot frame.

    Attributes:
        vel_robot: the commanded robot twist v_cmd (in/s, in/s, rad/s).
        pose_error_robot: e = actual^-1 * target (in, in, rad), heading wrapped to [-pi, pi).
        vel_error_robot: e_vel = v_ff - v_actual (in/s, in/s, rad/s); v_actual = 0 when not given.
        feedforward_vel_robot: v_ff, the target velocity rotated into the robot frame (in/s, in/s, rad/s).
    """

    vel_robot: np.ndarray
    pose_error_robot: np.ndarray
    vel_error_robot: np.ndarray
    feedforward_vel_robot: np.ndarray


@dataclass(frozen=True)
class HolonomicController:
    """Feedforward + proportional (+ optional velocity) feedback on each robot axis (reference eq. 34).

    Attributes:
        gains: axial / lateral / heading position and velocity gains (the reference's tuned gains
            when ``None``).
        rotate_feedforward: True (default) rotates the target's field velocity by the actual heading;
            False by the target heading, exactly as RoadRunner's HolonomicController.
    """

    gains: ControllerGains | None = None
    rotate_feedforward: bool = True

    def __post_init__(self) -> None:
        if self.gains is None:
            object.__setattr__(self, "gains", ControllerGains())
        elif not isinstance(self.gains, ControllerGains):
            raise ParameterError(f"gains must be a ControllerGains or None, got {self.gains!r}")
        if not isinstance(self.rotate_feedforward, bool):
            raise ParameterError(f"rotate_feedforward must be True or False, got {self.rotate_feedforward!r}")
        # the gains as floats, for step()
        object.__setattr__(self, "_kp", tuple(self.position_gains_per_s.tolist()))
        object.__setattr__(self, "_kv", tuple(self.velocity_gains.tolist()))

    @property
    def position_gains_per_s(self) -> np.ndarray:
        """diag of K_pos (3,): axial, lateral (1/s), heading (1/s)."""
        g = self.gains
        return np.array([g.axial_gain_per_s, g.lateral_gain_per_s, g.heading_gain_per_s])

    @property
    def velocity_gains(self) -> np.ndarray:
        """diag of K_vel (3,): axial, lateral, heading (dimensionless)."""
        g = self.gains
        return np.array([g.axial_vel_gain, g.lateral_vel_gain, g.heading_vel_gain])

    def command(
        self,
        target_pose_field: np.ndarray,
        target_vel_field: np.ndarray,
        actual_pose_field: np.ndarray,
        actual_vel_robot: np.ndarray | None = None,
        heading_feedback_rad_per_s: np.ndarray | float | None = None,
    ) -> HolonomicCommand:
        """The robot-frame velocity command for one (or many) control steps.

        Args:
            target_pose_field: (..., 3) target pose (in, in, rad), field frame.
            target_vel_field: (..., 3) target velocity (in/s, in/s, rad/s), field frame.
            actual_pose_field: (..., 3) localizer pose (in, in, rad), field frame.
            actual_vel_robot: (..., 3) measured robot-frame twist, or ``None`` (treated as zero).
            heading_feedback_rad_per_s: (...) a heading rate (rad/s) that replaces the heading term of
                the pose feedback (the aim override, module doc), or ``None`` for K_pos[2] * e[2].

        All arrays broadcast against each other; the result has their broadcast shape.
        """
        target = finite_array(target_pose_field, "target_pose_field", last_dim=3, max_abs=MAX_POSITION_IN)
        target_vel = finite_array(target_vel_field, "target_vel_field", last_dim=3, max_abs=MAX_MOTION)
        actual = finite_array(actual_pose_field, "actual_pose_field", last_dim=3, max_abs=MAX_POSITION_IN)
        actual_vel = (
            np.zeros(3)
            if actual_vel_robot is None
            else finite_array(actual_vel_robot, "actual_vel_robot", last_dim=3, max_abs=MAX_MOTION)
        )
        target, target_vel, actual, actual_vel = broadcast_together(
            target_pose_field=target,
            target_vel_field=target_vel,
            actual_pose_field=actual,
            actual_vel_robot=actual_vel,
        )
        pose_error = relative(actual, target)
        ff_heading = actual[..., 2] if self.rotate_feedforward else target[..., 2]
        feedforward = rotate(target_vel, -ff_heading)
        vel_error = feedforward - actual_vel
        feedback = self.position_gains_per_s * pose_error
        if heading_feedback_rad_per_s is not None:
            aim = finite_array(heading_feedback_rad_per_s, "heading_feedback_rad_per_s", max_abs=MAX_MOTION)
            feedback[..., 2] = aim
        vel = feedforward + feedback + self.velocity_gains * vel_error
        return HolonomicCommand(vel, pose_error, vel_error, feedforward)

    def step(
        self,
        target_pose_field: tuple[float, float, float],
        target_vel_field: tuple[float, float, float],
        actual_pose_field: tuple[float, float, float],
        actual_vel_robot: tuple[float, float, float],
        heading_feedback_rad_per_s: float | None = None,
    ) -> tuple[float, float, float]:
        """:meth:`command`'s ``vel_robot`` for one control loop, on Python floats and unchecked.

        Each argument is three floats (a tuple, list or (3,) array) in the units of :meth:`command`;
        the caller has checked them. Returns v_cmd (in/s, in/s, rad/s), robot frame.
        """
        xt, yt, tht = target_pose_field
        xa, ya, tha = actual_pose_field
        ex, ey = rotate_float(xt - xa, yt - ya, -tha)
        eh = wrap_angle_float(tht - tha)
        vx, vy, omega = target_vel_field
        ffx, ffy = rotate_float(vx, vy, -(tha if self.rotate_feedforward else tht))
        kp, kv = self._kp, self._kv
        heading_feedback = kp[2] * eh if heading_feedback_rad_per_s is None else heading_feedback_rad_per_s
        return (
            ffx + kp[0] * ex + kv[0] * (ffx - actual_vel_robot[0]),
            ffy + kp[1] * ey + kv[1] * (ffy - actual_vel_robot[1]),
            omega + heading_feedback + kv[2] * (omega - actual_vel_robot[2]),
        )
