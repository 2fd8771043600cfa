"""Motor feedforward in inch units, with battery-voltage compensation (reference §3.3 eq. 26, §4.2 eq. 28-30).

Per wheel, with v in in/s and a in in/s^2 (docs/design.md §3)::

    volts = kS * sign(v) + kV' * v + kA' * a          sign(0) = 0          (eq. 26, 28 numerator)
    kV' = kV / inPerTick,  kA' = kA / inPerTick                              (eq. 29, 30)
    power = volts / V_battery, clipped to [-1, 1]                            (eq. 28)

RoadRunner does not clip and silently loses authority when a wheel asks for more than the battery
has; :class:`WheelPowers` reports which wheels were clipped.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .._checks import (
    MAX_MOTION,
    broadcast_together,
    finite_array,
    nonnegative_scalar,
    params_or_default,
    positive_array,
    positive_scalar,
    scalar_or_array,
)
from ..params import RobotParams


@dataclass(frozen=True)
class WheelPowers:
    """Motor powers for the four wheels (FL, BL, BR, FR).

    Attributes:
        powers: (..., 4) the powers sent to the motors, clipped to [-1, 1].
        unclipped: (..., 4) volts / battery volts before clipping (abs > 1 = more than the battery has).
        clipped: (..., 4) bool, True where ``unclipped`` was outside [-1, 1].
    """

    powers: np.ndarray
    unclipped: np.ndarray
    clipped: np.ndarray

    @property
    def any_clipped(self) -> bool:
        """True when any wheel of any sample was clipped."""
        return bool(np.any(self.clipped))


@dataclass(frozen=True)
class MotorFeedforward:
    """kS / kV' / kA' motor feedforward (reference eq. 26, 28).

    Attributes:
        ks_volts: kS, static friction voltage (V), >= 0.
        kv_volts_per_in_per_s: kV' (V per in/s), > 0.
        ka_volts_per_in_per_s2: kA' (V per in/s^2), >= 0.
    """

    ks_volts: float
    kv_volts_per_in_per_s: float
    ka_volts_per_in_per_s2: float

    def __post_init__(self) -> None:
        nonnegative_scalar(self.ks_volts, "ks_volts")
        positive_scalar(self.kv_volts_per_in_per_s, "kv_volts_per_in_per_s")
        nonnegative_scalar(self.ka_volts_per_in_per_s2, "ka_volts_per_in_per_s2")

    @classmethod
    def from_params(cls, robot: RobotParams | None = None) -> MotorFeedforward:
        """The feedforward of a robot (the tuned BaseBot by default), in inch units (eq. 29-30)."""
        robot = params_or_default(robot, RobotParams, "robot")
        return cls(robot.feedforward.ks_volts, robot.kv_volts_per_in_per_s, robot.ka_volts_per_in_per_s2)

    def volts(
        self, vel_in_per_s: np.ndarray | float, accel_in_per_s2: np.ndarray | float
    ) -> np.ndarray | float:
        """kS sign(v) + kV' v + kA' a in volts; v and a broadcast together, scalars in give a float out."""
        v = finite_array(vel_in_per_s, "vel_in_per_s", max_abs=MAX_MOTION)
        a = finite_array(accel_in_per_s2, "accel_in_per_s2", max_abs=MAX_MOTION)
        broadcast_together(vel_in_per_s=v, accel_in_per_s2=a)
        return scalar_or_array(self._volts(v, a))

    def _volts(self, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        return self.ks_volts * np.sign(v) + self.kv_volts_per_in_per_s * v + self.ka_volts_per_in_per_s2 * a

    def step(
        self,
        wheel_vel_in_per_s: Sequence[float],
        wheel_accel_in_per_s2: Sequence[float],
        battery_volts: float,
    ) -> list[float]:
        """:meth:`powers`' ``unclipped`` for one control loop, on Python floats and unchecked.

        The four wheels' speeds (in/s) and accelerations (in/s^2), FL, BL, BR, FR, and the battery
        voltage (V, > 0, checked by the caller); returns the four powers before clipping. The follower
        calls it every loop; a property test keeps it equal to :meth:`powers`.
        """
        ks, kv, ka = self.ks_volts, self.kv_volts_per_in_per_s, self.ka_volts_per_in_per_s2
        return [
            (ks * ((v > 0.0) - (v < 0.0)) + kv * v + ka * a) / battery_volts
            for v, a in zip(wheel_vel_in_per_s, wheel_accel_in_per_s2, strict=True)
        ]

    def powers(
        self,
        wheel_vel_in_per_s: np.ndarray,
        wheel_accel_in_per_s2: np.ndarray,
        battery_volts: np.ndarray | float,
    ) -> WheelPowers:
        """Motor powers (eq. 28) for wheel speeds and accelerations (..., 4), FL, BL, BR, FR.

        ``battery_volts`` (V, > 0) is a float or an array (...) broadcasting against the leading axes
        (one voltage per sample of a log).
        """
        v = finite_array(wheel_vel_in_per_s, "wheel_vel_in_per_s", last_dim=4, max_abs=MAX_MOTION)
        a = finite_array(wheel_accel_in_per_s2, "wheel_accel_in_per_s2", last_dim=4, max_abs=MAX_MOTION)
        battery = positive_array(battery_volts, "battery_volts")
        unclipped = self._volts(v, a) / battery[..., None]
        clipped = np.abs(unclipped) > 1.0
        return WheelPowers(np.clip(unclipped, -1.0, 1.0), unclipped, clipped)
