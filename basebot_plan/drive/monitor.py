"""The follower's safety checks while it runs (docs/design.md §6): of every drive reading and of every
call into the drive. Its arguments, the controller gains against the loop rate among them, are checked
before it starts (:mod:`~basebot_plan.drive.follow_options`).

**Readings** (:class:`ReadingMonitor`). A reading is a fault when any value is not finite (or one
dead-wheel velocity is given without the other, which the localizer cannot use), the battery
voltage is outside the robot file's plausible range (:class:`~basebot_plan.params.SafetyParams`), or,
against the previous reading, the clock ran backwards or jumped ahead by more than
:data:`MAX_CLOCK_GAP_LOOPS` loop periods, or an encoder or the heading moved further than the robot can
move in one loop period T::

    0  <=  t - t_prev  <=  MAX_CLOCK_GAP_LOOPS * T
    |d_ticks| * inPerTick  <=  max_dead_wheel_speed_in_per_s * T + slack_in
    |wrap(d_heading)|      <=  max_heading_rate_rad_per_s * T + slack_rad

The motion bounds use the time the loop expects between readings, T, not the drive's own clock: a
drive whose clock jumps ahead would otherwise excuse any encoder jump (10,000 s of "elapsed" time allows
10^6 ticks). A late loop is covered by the margin of the speed bound over the drive's free speed (150 in/s
against about 64 in/s: a loop up to about 2.3 T late at full speed). The slack covers encoder
quantisation and sensor noise; both are named constants below. A NaN must never reach a power:
``min(1, max(-1, nan))`` is -1, full reverse.

**Drive calls** (:func:`drive_call`, :func:`stop`): an exception from the drive becomes a
:class:`~basebot_plan.errors.DriveCallError` chained to it; a KeyboardInterrupt passes as it is.
"""

from __future__ import annotations

import math
from operator import attrgetter

import numpy as np

from .._checks import in_range, params_or_default, positive_scalar
from ..errors import DriveCallError, DriveFaultError
from ..geometry import wrap_angle_float
from ..params import RobotParams
from .interface import Drive, DriveReading

COUNT_SLACK_TICKS = 20.0
"""ASSUMPTION: encoder jump allowed on top of the speed bound (quantisation and noise, ticks)."""

HEADING_SLACK_RAD = 0.05
"""ASSUMPTION: heading jump allowed on top of the rate bound (IMU noise, rad)."""

MAX_CLOCK_GAP_LOOPS = 5.0
"""ASSUMPTION: the most loop periods the drive's clock may advance between two readings (5: 100 ms at
50 Hz). A longer gap means the loop ran blind that long (a stalled robot controller, a clock that
jumped): a fault. Larger gaps would fail the encoder bound at speed anyway (module doc)."""

DEFAULT_LOOP_PERIOD_S = 0.02
"""The loop period T the monitor assumes when not told (s): the follower's default 50 Hz."""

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
_field_values = attrgetter(*_FIELDS)
_PLAIN_NUMBERS = frozenset((float, int))


class ReadingMonitor:
    """Checks each :class:`~basebot_plan.drive.interface.DriveReading` against the one before it.

    Args:
        robot: the drive (inPerTick) and its plausible readings (``robot.safety``); the tuned BaseBot
            by default.
        loop_period_s: T, the time the loop expects between two readings (s, > 0; 1 / loop_hz).
        max_clock_gap_loops: how many loop periods the drive's clock may advance between two readings,
            in [1, 1000] (:data:`MAX_CLOCK_GAP_LOOPS` by default).
    """

    def __init__(
        self,
        robot: RobotParams | None = None,
        *,
        loop_period_s: float = DEFAULT_LOOP_PERIOD_S,
        max_clock_gap_loops: float = MAX_CLOCK_GAP_LOOPS,
    ):
        robot = params_or_default(robot, RobotParams, "robot")
        self._safety = robot.safety
        self._in_per_tick = robot.drive.in_per_tick
        self._period = positive_scalar(loop_period_s, "loop_period_s")
        self._max_gap_loops = in_range(max_clock_gap_loops, "max_clock_gap_loops", 1.0, 1000.0)
        # the bounds of the module doc, worked out once
        self._max_ticks_per_s = robot.safety.max_dead_wheel_speed_in_per_s / self._in_per_tick
        self._max_gap_s = self._max_gap_loops * self._period
        self._max_count_jump = self._max_ticks_per_s * self._period + COUNT_SLACK_TICKS
        self._max_turn_rad = robot.safety.max_heading_rate_rad_per_s * self._period + HEADING_SLACK_RAD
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
        values = _field_values(reading)
        # the common case, every loop, in one test: Python floats and ints (not bools) whose sum is finite
        # (a NaN or an infinity makes it NaN or infinite); anything else is looked at field by field
        if not (_PLAIN_NUMBERS.issuperset(map(type, values)) and math.isfinite(sum(values))):
            for name, value in zip(_FIELDS, values, strict=True):
                if value is None and name.endswith("vel_ticks_per_s"):
                    continue
                if not _finite(value):
                    raise self._fault(loop, name, value, "a finite number")
        if (reading.par_vel_ticks_per_s is None) != (reading.perp_vel_ticks_per_s is None):
            name = "par_vel_ticks_per_s" if reading.par_vel_ticks_per_s is None else "perp_vel_ticks_per_s"
            raise self._fault(
                loop, name, None, "a velocity given with the other dead wheel's (both or neither)"
            )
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
        max_ticks_per_s = self._max_ticks_per_s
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
            self._check_motion(reading, loop)
        self._last = reading
        return reading

    def _check_motion(self, reading: DriveReading, loop: int) -> None:
        last, period = self._last, self._period
        dt = reading.time_s - last.time_s
        if dt < 0.0:
            raise self._fault(
                loop, "time_s", reading.time_s, f"at least the previous reading's {last.time_s} s"
            )
        max_gap = self._max_gap_s
        if dt > max_gap:
            raise self._fault(
                loop,
                "time_s",
                reading.time_s,
                f"at most {max_gap:.4g} s ({self._max_gap_loops:g} loop periods of {period:.4g} s) after the "
                f"previous reading's {last.time_s} s; the drive's clock jumped {dt:.4g} s",
            )
        for name in ("par_ticks", "perp_ticks"):
            jump = abs(getattr(reading, name) - getattr(last, name))
            bound = self._max_count_jump
            if jump > bound:
                raise self._fault(
                    loop,
                    name,
                    getattr(reading, name),
                    f"within {bound:.0f} ticks of the previous {getattr(last, name)} (one loop period of "
                    f"{period:.4g} s at most; the drive's clock says {dt:.4g} s)",
                )
        turned = abs(wrap_angle_float(reading.heading_rad - last.heading_rad))
        bound = self._max_turn_rad
        if turned > bound:
            raise self._fault(
                loop,
                "heading_rad",
                reading.heading_rad,
                f"within {bound:.3g} rad of the previous {last.heading_rad} (one loop period of "
                f"{period:.4g} s at most; the drive's clock says {dt:.4g} s)",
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


# --- drive calls --------------------------------------------------------------------------------------


def drive_call(drive: Drive, method: str, loop: int, *args):
    """``drive.<method>(*args)``, its exception (not a KeyboardInterrupt) as a DriveCallError."""
    try:
        return getattr(drive, method)(*args)
    except Exception as exc:
        raise DriveCallError(
            f"loop {loop}: the drive's {method}() raised {type(exc).__name__}: {exc}; expected it to "
            "return normally. The follower wrote zero power and stopped.",
            method,
            exc,
            loop,
        ) from exc


def stop(drive: Drive, loop: int) -> None:
    """Write zero power; a drive that cannot is a DriveCallError (the motors may still be powered)."""
    try:
        drive.write(np.zeros(4))
    except Exception as exc:
        raise DriveCallError(
            f"loop {loop}: the drive's write() of zero power (the stop) raised {type(exc).__name__}: {exc}; "
            "the motors may still be powered",
            "write",
            exc,
            loop,
        ) from exc
