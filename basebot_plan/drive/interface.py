"""The Drive protocol: what the follower needs from a drive, and nothing else (docs/design.md §6).

A drive is read (time, the two dead wheels, the IMU, the battery) and written (four motor powers,
FL, BL, BR, FR, each in [-1, 1]). A :class:`Feeder` pushes one artifact into the flywheel; the follower
calls it at a routine's planned release times. A drive's clock is its own: :meth:`Drive.wait_until`
lets time pass until the next control loop, which on a robot is a sleep, on
:class:`~basebot_plan.drive.sim.SimDrive` is physics integration, and on
:class:`~basebot_plan.drive.replay.ReplayDrive` is moving to the next logged sample. A hardware
port implements these three methods (and a Feeder).

What the follower expects of them (:mod:`~basebot_plan.drive.monitor`): each ``wait_until`` lets about
one loop period pass, so consecutive readings' ``time_s`` never go back and advance by at most a few
loop periods; an exception from any of the three stops the drive and comes out of the follower as a
:class:`~basebot_plan.errors.DriveCallError` chained to it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np


@dataclass(frozen=True)
class DriveReading:
    """One read of a drive's sensors (the inputs of the reference's §4.7 localizer, plus the battery).

    Attributes:
        time_s: the drive's clock (s).
        par_ticks: parallel dead-wheel position (encoder ticks, integer).
        perp_ticks: perpendicular dead-wheel position (encoder ticks, integer).
        heading_rad: IMU yaw (rad, CCW positive, in [-pi, pi)).
        heading_rate_rad_per_s: IMU yaw rate (rad/s, CCW positive).
        battery_volts: battery voltage V of eq. 28 (V).
        par_vel_ticks_per_s: parallel dead-wheel velocity (ticks/s), ``None`` where not measured.
        perp_vel_ticks_per_s: perpendicular dead-wheel velocity (ticks/s), ``None`` where not measured.
    """

    time_s: float
    par_ticks: int
    perp_ticks: int
    heading_rad: float
    heading_rate_rad_per_s: float
    battery_volts: float
    par_vel_ticks_per_s: float | None = None
    perp_vel_ticks_per_s: float | None = None


@runtime_checkable
class Drive(Protocol):
    """A mecanum drive with two dead wheels and an IMU, as the follower sees it."""

    def read(self) -> DriveReading:
        """The sensors now."""
        ...

    def write(self, powers: np.ndarray) -> None:
        """Set the four motor powers (4,) FL, BL, BR, FR; each is clipped to [-1, 1] by the drive."""
        ...

    def wait_until(self, time_s: float) -> None:
        """Let the drive's clock run to ``time_s`` (s) with the powers last written."""
        ...


@runtime_checkable
class Feeder(Protocol):
    """The launcher's feeder as the follower sees it: one call, one artifact into the flywheel."""

    def feed(self) -> None:
        """Push the next artifact into the flywheel now."""
        ...
