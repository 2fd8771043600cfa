"""The free-path optimizer's trajectory segment: constant field acceleration between knots, the scheme
the problem is transcribed with (docs/design.md §12), so what is checked is what was optimised.

:func:`~basebot_plan.motion.optimal.optimize_path` returns its answer as one :class:`OptimalSegment`; the
robot-code exporters (:mod:`basebot_plan.robot_code`) turn one into the curves of a Java path.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class OptimalSegment:
    """The optimiser's answer as a trajectory segment: constant field acceleration between knots.

    Implements the trajectory ``Segment`` protocol. On interval k (``t_k <= t < t_{k+1}``, the last one
    closed) with ``tau = t - t_k``: pose ``q_k + v_k tau + u_k tau^2 / 2``, velocity ``v_k + u_k tau``,
    acceleration ``u_k``, exactly the scheme the problem was transcribed with. The knot states are
    integrated from the first one with the controls, so the motion is C1 everywhere.

    Attributes:
        t_knots_s: (K,) knot times from 0, increasing.
        pose_knots: (K, 3) ``[x_in, y_in, heading_rad]`` at the knots.
        vel_knots: (K, 3) field velocities at the knots.
        controls: (K - 1, 3) field accelerations ``[in/s^2, in/s^2, rad/s^2]`` on each interval.
    """

    t_knots_s: np.ndarray
    pose_knots: np.ndarray
    vel_knots: np.ndarray
    controls: np.ndarray

    @classmethod
    def integrate(
        cls, start_pose: np.ndarray, start_vel: np.ndarray, dt_s: np.ndarray, controls: np.ndarray
    ) -> OptimalSegment:
        """The segment that starts at a state and follows the controls, integrated exactly.

        Args:
            start_pose: (3,) ``[x_in, y_in, heading_rad]`` at t = 0.
            start_vel: (3,) field velocity at t = 0.
            dt_s: (K - 1,) interval lengths (s), > 0.
            controls: (K - 1, 3) field accelerations on the intervals.

        Returns:
            The :class:`OptimalSegment` (unchecked: the optimiser's own output).
        """
        dt = dt_s[:, None]
        vel = start_vel + np.concatenate([np.zeros((1, 3)), np.cumsum(controls * dt, axis=0)])
        steps = vel[:-1] * dt + 0.5 * controls * dt * dt
        pose = start_pose + np.concatenate([np.zeros((1, 3)), np.cumsum(steps, axis=0)])
        return cls(np.concatenate([[0.0], np.cumsum(dt_s)]), pose, vel, controls)

    @property
    def duration(self) -> float:
        return float(self.t_knots_s[-1])

    def sample_field(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Local times (N,) in [0, duration] -> pose_field, vel_field, acc_field, each (N, 3)."""
        t = np.clip(np.asarray(t_s, dtype=float).reshape(-1), 0.0, self.duration)
        k = np.clip(np.searchsorted(self.t_knots_s, t, side="right") - 1, 0, len(self.controls) - 1)
        tau = (t - self.t_knots_s[k])[:, None]
        u = self.controls[k]
        vel = self.vel_knots[k] + u * tau
        pose = self.pose_knots[k] + self.vel_knots[k] * tau + 0.5 * u * tau * tau
        return pose, vel, u.copy()
