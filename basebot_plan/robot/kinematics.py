"""Mecanum kinematics (reference §4.4, eq. 38; docs/design.md §3).

Wheel order is always FL, BL, BR, FR. With w = inPerTick * trackWidthTicks and RoadRunner's lateral
multiplier m = inPerTick / lateralInPerTick::

    FL = vx - m*vy - w*omega
    BL = vx + m*vy - w*omega
    BR = vx - m*vy + w*omega
    FR = vx + m*vy + w*omega

With m = 1 this is exactly eq. 38. The matrix's columns are orthogonal, so its least-squares inverse
(forward kinematics) is ``diag(1/4, 1/(4 m^2), 1/(4 w^2)) @ M.T``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import MAX_MOTION, finite_array, positive_scalar
from ..params import DriveModel


@dataclass(frozen=True)
class MecanumKinematics:
    """Inverse and forward mecanum kinematics.

    Attributes:
        track_width_in: w of eq. 38 (in); the rotation term is ``w * omega``.
        lateral_multiplier: m, the strafe scale (1 reproduces eq. 38 as printed).
    """

    track_width_in: float
    lateral_multiplier: float = 1.0

    def __post_init__(self) -> None:
        positive_scalar(self.track_width_in, "track_width_in")
        positive_scalar(self.lateral_multiplier, "lateral_multiplier")

    @classmethod
    def from_drive(cls, drive: DriveModel | None = None) -> MecanumKinematics:
        """The kinematics of a drive model (the reference's tuned drive by default)."""
        drive = drive or DriveModel()
        return cls(drive.track_width_in, drive.lateral_multiplier)

    @property
    def matrix(self) -> np.ndarray:
        """M (4, 3): wheel speeds = M @ [vx, vy, omega]."""
        m, w = self.lateral_multiplier, self.track_width_in
        return np.array([[1.0, -m, -w], [1.0, m, -w], [1.0, -m, w], [1.0, m, w]])

    def inverse(self, vel_robot: np.ndarray) -> np.ndarray:
        """Wheel speeds (..., 4) in in/s (FL, BL, BR, FR) from a robot twist (..., 3) [in/s, in/s, rad/s].

        Works for accelerations too (the map is linear).
        """
        vel_robot = finite_array(vel_robot, "vel_robot", last_dim=3, max_abs=MAX_MOTION)
        return vel_robot @ self.matrix.T

    def inverse_float(self, vx: float, vy: float, omega: float) -> tuple[float, float, float, float]:
        """:meth:`inverse` of one twist on Python floats, for per-loop code (a property test keeps them
        equal): wheel speeds FL, BL, BR, FR (in/s)."""
        m, w = self.lateral_multiplier, self.track_width_in
        return (
            vx - m * vy - w * omega,
            vx + m * vy - w * omega,
            vx - m * vy + w * omega,
            vx + m * vy + w * omega,
        )

    def forward(self, wheel_speeds: np.ndarray) -> np.ndarray:
        """Robot twist (..., 3) from wheel speeds (..., 4), the least-squares inverse of :meth:`inverse`."""
        v = finite_array(wheel_speeds, "wheel_speeds", last_dim=4, max_abs=MAX_MOTION)
        m, w = self.lateral_multiplier, self.track_width_in
        fl, bl, br, fr = v[..., 0], v[..., 1], v[..., 2], v[..., 3]
        vx = (fl + bl + br + fr) / 4.0
        vy = (-fl + bl - br + fr) / (4.0 * m)
        omega = (-fl - bl + br + fr) / (4.0 * w)
        return np.stack([vx, vy, omega], axis=-1)
