"""Log replay: a Drive that plays a DriveLog back, and this project's localizer run over one.

:class:`ReplayDrive` gives a follower the logged sensors (and records the powers it writes);
:func:`replay_localization` compares this project's localizer with the robot's own estimate and the plan.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._checks import finite_scalar, single_vector
from ..errors import ParameterError
from ..geometry import wrap_angle
from ..params import RobotParams
from ..robot.odometry import TwoDeadWheelLocalizer
from .drive_log import DriveLog, drive_log_from_flight_log, read_drive_csv
from .flight_recorder import read_flight_recorder_log
from .interface import DriveReading

_CLOCK_TOL_S = 1e-6


class ReplayDrive:
    """A :class:`~basebot_plan.drive.interface.Drive` that plays a :class:`DriveLog` back.

    :meth:`read` gives the logged sample last at or before the clock; :meth:`wait_until` moves the clock
    (it stays on the last sample past the end); :meth:`write` records the powers a follower asks for,
    which do not change what was logged (the robot's motion is the log's). Compare
    :attr:`written_powers` with the log's ``command_powers``.
    """

    def __init__(self, log: DriveLog):
        if not isinstance(log, DriveLog):
            raise ParameterError(f"log must be a DriveLog, got {log!r}")
        self.log = log
        self.time_s = float(log.time_s[0])
        self._index = 0
        self._written_t: list[float] = []
        self._written: list[np.ndarray] = []

    @classmethod
    def from_file(cls, path: str | Path, *, battery_volts: float | None = None) -> ReplayDrive:
        """A replay of the file at ``path``: a ``.log`` FlightRecorder file or a ``.csv`` drive CSV (by its
        suffix); ``battery_volts`` as for :func:`drive_log_from_flight_log` (ignored for a CSV)."""
        if Path(path).suffix.lower() == ".csv":
            return cls(read_drive_csv(path))
        return cls(drive_log_from_flight_log(read_flight_recorder_log(path), battery_volts=battery_volts))

    def read(self) -> DriveReading:
        """The logged sample last at or before the clock."""
        k, log = self._index, self.log
        return DriveReading(
            time_s=float(log.time_s[k]),
            par_ticks=int(round(log.par_ticks[k])),
            perp_ticks=int(round(log.perp_ticks[k])),
            heading_rad=float(log.heading_rad[k]),
            heading_rate_rad_per_s=float(log.heading_rate_rad_per_s[k]),
            battery_volts=float(log.battery_volts[k]),
            par_vel_ticks_per_s=(
                None if log.par_vel_ticks_per_s is None else float(log.par_vel_ticks_per_s[k])
            ),
            perp_vel_ticks_per_s=(
                None if log.perp_vel_ticks_per_s is None else float(log.perp_vel_ticks_per_s[k])
            ),
        )

    def write(self, powers: np.ndarray) -> None:
        """Record the powers (4,) at the current clock."""
        self._written_t.append(self.time_s)
        self._written.append(np.clip(single_vector(powers, "powers", size=4), -1.0, 1.0))

    def wait_until(self, time_s: float) -> None:
        """Move the clock to ``time_s`` (s); a sample logged up to 1 us after it counts as at it (the
        nanosecond timestamps and a loop's k / loop_hz differ by rounding)."""
        self.time_s = max(self.time_s, finite_scalar(time_s, "time_s"))
        index = int(np.searchsorted(self.log.time_s, self.time_s + _CLOCK_TOL_S, side="right")) - 1
        self._index = max(0, index)

    @property
    def written_powers(self) -> tuple[np.ndarray, np.ndarray]:
        """``(times (W,), powers (W, 4))`` of every :meth:`write` so far."""
        return np.array(self._written_t), np.array(self._written).reshape(-1, 4)


@dataclass(frozen=True)
class ReplayComparison:
    """This project's localizer run over a log, against the robot's own estimate and the plan.

    Attributes:
        time_s: (N,) sensor sample times (s).
        replayed_pose_field: (N, 3) pose from this project's localizer.
        logged_pose_field: (N, 3) the robot's estimate written just after each sample (NaN where none).
        target_pose_field: (N, 3) the target written last before each sample (NaN where none).
        max_position_difference_in: max |replayed - logged| position (in) (NaN without estimates).
        max_heading_difference_rad: max |wrapped replayed - logged| heading (rad) (NaN without).
        max_position_error_to_target_in: max |replayed - target| position (in) (NaN without targets).
        final_position_error_to_target_in: the same at the last sample with a target (NaN without).
    """

    time_s: np.ndarray
    replayed_pose_field: np.ndarray
    logged_pose_field: np.ndarray
    target_pose_field: np.ndarray
    max_position_difference_in: float
    max_heading_difference_rad: float
    max_position_error_to_target_in: float
    final_position_error_to_target_in: float


def _match(times: np.ndarray, poses: np.ndarray, at: np.ndarray, *, after: bool) -> np.ndarray:
    out = np.full((len(at), 3), np.nan)
    if len(times) == 0:
        return out
    if after:
        idx = np.searchsorted(times, at, side="left")
        ok = idx < len(times)
    else:
        idx = np.searchsorted(times, at, side="right") - 1
        ok = idx >= 0
    out[ok] = poses[idx[ok]]
    return out


def _nanmax(values: np.ndarray) -> float:
    finite = values[np.isfinite(values)]
    return float(finite.max()) if finite.size else math.nan


def replay_localization(
    log: DriveLog, robot: RobotParams | None = None, *, initial_pose_field: np.ndarray | None = None
) -> ReplayComparison:
    """Run :class:`~basebot_plan.robot.odometry.TwoDeadWheelLocalizer` (reference §4.7) over ``log``.

    Args:
        log: the drive signals.
        robot: the robot's odometry parameters (tuned BaseBot by default).
        initial_pose_field: (3,) starting pose; default the log's first estimated pose, else the origin.
    """
    if not isinstance(log, DriveLog):
        raise ParameterError(
            f"log must be a DriveLog (read_drive_csv, drive_log_from_flight_log), got {type(log).__name__}"
        )
    logged = _match(log.estimated_time_s, log.estimated_pose_field, log.time_s, after=True)
    target = _match(log.target_time_s, log.target_pose_field, log.time_s, after=False)
    if initial_pose_field is None:
        initial_pose_field = logged[0] if np.all(np.isfinite(logged[0])) else np.zeros(3)
    localizer = TwoDeadWheelLocalizer(robot, initial_pose_field)
    replayed = np.empty((len(log.time_s), 3))
    for k in range(len(log.time_s)):
        replayed[k] = localizer.update(log.par_ticks[k], log.perp_ticks[k], log.heading_rad[k])
    diff = np.hypot(*(replayed[:, :2] - logged[:, :2]).T)
    heading_diff = np.abs(np.asarray(wrap_angle(replayed[:, 2] - np.nan_to_num(logged[:, 2]))))
    heading_diff[np.isnan(logged[:, 2])] = np.nan
    to_target = np.hypot(*(replayed[:, :2] - target[:, :2]).T)
    with_target = np.flatnonzero(np.isfinite(to_target))
    return ReplayComparison(
        time_s=log.time_s,
        replayed_pose_field=replayed,
        logged_pose_field=logged,
        target_pose_field=target,
        max_position_difference_in=_nanmax(diff),
        max_heading_difference_rad=_nanmax(heading_diff),
        max_position_error_to_target_in=_nanmax(to_target),
        final_position_error_to_target_in=float(to_target[with_target[-1]]) if with_target.size else math.nan,
    )
