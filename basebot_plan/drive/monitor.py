"""Plausibility checks of every drive reading, before the follower uses it (docs/design.md §6).

A reading is a fault when any value is not finite, the battery voltage is outside the robot file's
plausible range (:class:`~basebot_plan.params.SafetyParams`), the clock runs backwards, or an encoder
or the heading moved further since the previous reading than the robot can move in that time::

    |d_ticks| * inPerTick  <=  max_dead_wheel_speed_in_per_s * dt + slack_in
    |wrap(d_heading)|      <=  max_heading_rate_rad_per_s * dt + slack_rad

(the slack covers encoder quantisation and sensor noise; both are named constants below). A NaN must
never reach a power: ``min(1, max(-1, nan))`` is -1, full reverse.
"""

from __future__ import annotations

import math

from .._checks import params_or_default
from ..errors import DriveFaultError
from ..geometry import wrap_angle_float
from ..params import RobotParams
from .interface import DriveReading

COUNT_SLACK_TICKS = 20.0
"""ASSUMPTION: encoder jump allowed on top of the speed bound (quantisation and noise, ticks)."""

HEADING_SLACK_RAD = 0.05
"""ASSUMPTION: heading jump allowed on top of the rate bound (IMU noise, rad)."""

_FIELDS = (
    "time_s",
    "par_ticks",
    "perp_ticks",
    "heading_rad",
    "heading_rate_rad_per_s",
    "battery_volts",
    "par_vel_ticks_per_s",
    "perp_vel_ticks_per_s",
)


class ReadingMonitor:
    """Checks each :class:`~basebot_plan.drive.interface.DriveReading` against the one before it.

    Args:
        robot: the drive (inPerTick) and its plausible readings (``robot.safety``); the tuned BaseBot
            by default.
    """

    def __init__(self, robot: RobotParams | None = None):
        robot = params_or_default(robot, RobotParams, "robot")
        self._safety = robot.safety
        self._in_per_tick = robot.drive.in_per_tick
        self._last: DriveReading | None = None

    def check(self, reading: object, loop: int) -> DriveReading:
        """``reading`` if it is plausible, else :class:`~basebot_plan.errors.DriveFaultError`.

        Args:
            reading: what the drive's ``read()`` returned.
            loop: the control loop it belongs to (named in the error).
        """
        if not isinstance(reading, DriveReading):
            raise DriveFaultError(
                f"loop {loop}: the drive's reading must be a DriveReading, got {type(reading).__name__}",
                "reading",
                reading,
                loop,
            )
        for name in _FIELDS:
            value = getattr(reading, name)
            if value is None and name.endswith("vel_ticks_per_s"):
                continue
            if not _finite(value):
                raise self._fault(loop, name, value, "a finite number")
        safety = self._safety
        volts = reading.battery_volts
        if not safety.min_battery_volts <= volts <= safety.max_battery_volts:
            raise self._fault(
                loop,
                "battery_volts",
                volts,
                f"a plausible battery voltage in [{safety.min_battery_volts}, {safety.max_battery_volts}] V "
                "(robot file: safety.min_battery_volts, safety.max_battery_volts)",
            )
        max_ticks_per_s = safety.max_dead_wheel_speed_in_per_s / self._in_per_tick
        for name in ("par_vel_ticks_per_s", "perp_vel_ticks_per_s"):
            value = getattr(reading, name)
            if value is not None and abs(value) > max_ticks_per_s:
                raise self._fault(loop, name, value, f"at most {max_ticks_per_s:.0f} ticks/s in magnitude")
        if abs(reading.heading_rate_rad_per_s) > safety.max_heading_rate_rad_per_s:
            raise self._fault(
                loop,
                "heading_rate_rad_per_s",
                reading.heading_rate_rad_per_s,
                f"at most {safety.max_heading_rate_rad_per_s} rad/s in magnitude",
            )
        if self._last is not None:
            self._check_motion(reading, loop, max_ticks_per_s)
        self._last = reading
        return reading

    def _check_motion(self, reading: DriveReading, loop: int, max_ticks_per_s: float) -> None:
        last = self._last
        dt = reading.time_s - last.time_s
        if dt < 0.0:
            raise self._fault(
                loop, "time_s", reading.time_s, f"at least the previous reading's {last.time_s} s"
            )
        for name in ("par_ticks", "perp_ticks"):
            jump = abs(getattr(reading, name) - getattr(last, name))
            bound = max_ticks_per_s * dt + COUNT_SLACK_TICKS
            if jump > bound:
                raise self._fault(
                    loop,
                    name,
                    getattr(reading, name),
                    f"within {bound:.0f} ticks of the previous {getattr(last, name)} ({dt:.4g} s earlier)",
                )
        turned = abs(wrap_angle_float(reading.heading_rad - last.heading_rad))
        bound = self._safety.max_heading_rate_rad_per_s * dt + HEADING_SLACK_RAD
        if turned > bound:
            raise self._fault(
                loop,
                "heading_rad",
                reading.heading_rad,
                f"within {bound:.3g} rad of the previous {last.heading_rad} ({dt:.4g} s earlier)",
            )

    @staticmethod
    def _fault(loop: int, name: str, value: object, expected: str) -> DriveFaultError:
        return DriveFaultError(
            f"loop {loop}: drive reading {name} = {value!r} is implausible; expected {expected}",
            name,
            value,
            loop,
        )


def _finite(value: object) -> bool:
    if isinstance(value, bool):
        return False
    try:
        return math.isfinite(value)  # type: ignore[arg-type]
    except TypeError:
        return False
