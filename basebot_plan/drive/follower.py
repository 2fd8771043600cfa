"""The reference's closed loop (Algorithm 4.8) following a Trajectory on any Drive, and its log.

Each loop k, at t_k = k / loop_hz on the drive's clock (docs/design.md §6):

1. target pose, field velocity and robot-frame acceleration from the trajectory at t_k (step 1);
2. pose from the localizer, fed with the drive's reading (step 2; reference §4.7);
3. holonomic command v_cmd = B(theta) v_target + K_pos e + K_vel e_vel in the actual robot frame
   (steps 3-4, eq. 34; :class:`~basebot_plan.robot.holonomic.HolonomicController`);
4. wheel speeds M v_cmd and wheel accelerations M a_robot, with a_robot = d/dt(B v) of the trajectory
   including its rotation term (step 5, eq. 38);
5. powers (kS sign(v) + kV' v + kA' a) / V_battery, clipped to [-1, 1] (steps 6-8, eq. 28-30).

One-step delay: the powers computed from loop k's reading are written at loop k + 1 and act over
[t_{k+1}, t_{k+2}); during loop k the drive runs on loop k - 1's powers (zero at the start). This models
the robot's read-compute-write cycle: its bulk read is at the start of a loop and the motors change only
when the next writes land (``delay_loops=0`` writes at once).

Following ends when the robot has settled after the trajectory's end -- estimated position and heading
within tolerance of the final pose and speed below the threshold -- or ``timeout_after_end_s`` after the
end, never merely when the clock passes the duration. The motors are then set to zero. It stops early,
motors at zero, with a typed error: a reading that is implausible or whose clock jumped (DriveFaultError,
:mod:`~basebot_plan.drive.monitor`), a drive call that raised (DriveCallError), or an estimated pose
further from the target than ``max_tracking_error_in`` / ``max_tracking_error_rad`` (TrackingDivergedError,
with the log so far). Its arguments, gains beyond the sampled loop's stability limit among them, are
refused before it starts (:mod:`~basebot_plan.drive.follow_options`).

Releases (docs/design.md §5): given a routine's planned release times (``releases_s``), the follower
fires the feeder (:class:`~basebot_plan.drive.interface.Feeder`) once per artifact, in the first loop at
most half a loop period before its planned time (so at most half a period off it), after that loop's
powers are written, and logs each release (:class:`Release`: the loop, the times, the estimated pose and,
on a simulator, the true pose and velocity). The routine's ``follow`` passes its shots' release times.

Aim assist (reference §2.2): while shooting (the :class:`AimAssist` windows), the Limelight's rotation
modifier r_mod = t_x / t_x,max * k_steer (eq. 16) becomes a heading-rate command
omega_aim = -r_mod * omega_max (t_x is positive to the right, so the robot turns clockwise toward it;
ASSUMPTION: r_mod is a fraction of full turn speed, omega_max of reference §4.5). It replaces the heading
term of the pose feedback, so the camera, not the odometry's heading, closes the heading loop; it adds to
the trajectory's heading-rate feedforward.

Steps 2-5 call the float forms of the models every loop (``TwoDeadWheelLocalizer.step`` on the checked
reading, ``HolonomicController.step``, ``MecanumKinematics.inverse_float``, ``MotorFeedforward.step``;
each kept equal to its array form by a test) and keep the log's rows in lists, so a 30 s routine at
50 Hz on SimDrive simulates at least 300x faster than real time (docs/design.md §8). Any other localizer
is called through its ``update``.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from ..errors import DriveFaultError, TrackingDivergedError
from ..geometry import rotate_float, wrap_angle, wrap_angle_float
from ..motion.trajectory import Trajectory
from ..params import RobotParams
from ..robot.feedforward import MotorFeedforward
from ..robot.holonomic import HolonomicController
from ..robot.kinematics import MecanumKinematics
from ..robot.odometry import TwoDeadWheelLocalizer
from ..robot.vision import steering_assist
from .follow_options import (
    DEFAULT_MAX_TRACKING_ERROR_IN,
    DEFAULT_MAX_TRACKING_ERROR_RAD,
    AimAssist,
    FollowOptions,
    follow_options,
)
from .interface import Drive, DriveReading
from .monitor import ReadingMonitor, drive_call, stop


@dataclass(frozen=True)
class FollowMetrics:
    """How well a run tracked its trajectory.

    Position errors are distances (in) between the target and the actual position, headings wrapped
    (rad). "Actual" is the drive's true pose where it exposes one (``SimDrive``), else the estimate.

    Attributes:
        max_position_error_in, rms_position_error_in: over every loop.
        final_position_error_in, final_heading_error_rad: at the last loop, against the trajectory's end.
        max_heading_error_rad: over every loop.
        settle_time_s: loop time when the settle test first passed (s), ``None`` if it never did.
        saturated_fraction: fraction of loops where any wheel's power was clipped.
        max_localization_error_in: max |estimated - true| position (in), ``None`` without a true pose.
        pose_source: ``"true"`` or ``"estimated"``: which pose the errors use.
    """

    max_position_error_in: float
    rms_position_error_in: float
    final_position_error_in: float
    final_heading_error_rad: float
    max_heading_error_rad: float
    settle_time_s: float | None
    saturated_fraction: float
    max_localization_error_in: float | None
    pose_source: str


@dataclass(frozen=True)
class Release:
    """One artifact fired by the follower (module doc).

    Attributes:
        planned_s: its planned release time on the trajectory's clock (s).
        time_s: the loop time it was fired at (s), within half a loop period of ``planned_s``.
        loop: the loop it was fired in.
        estimated_pose_field: (3,) the localizer's pose then.
        true_pose_field: (3,) the drive's true pose then, or ``None`` (not a simulator).
        true_vel_field: (3,) the drive's true field velocity then (in/s, in/s, rad/s), or ``None``.
    """

    planned_s: float
    time_s: float
    loop: int
    estimated_pose_field: np.ndarray
    true_pose_field: np.ndarray | None
    true_vel_field: np.ndarray | None


@dataclass(frozen=True)
class FollowLog:
    """One run of :func:`follow`, one row per control loop (K loops).

    Attributes:
        time_s: (K,) loop times from the start of following (s) = the trajectory's clock.
        target_pose_field: (K, 3) trajectory target.
        estimated_pose_field: (K, 3) localizer pose.
        true_pose_field: (K, 3) the drive's true pose at the reading, or ``None`` (not a simulator).
        command_vel_robot: (K, 3) holonomic command (in/s, in/s, rad/s).
        powers: (K, 4) the powers written to the drive at each loop (clipped to [-1, 1]; with
            ``delay_loops`` = 1 those computed at the loop before, zero at the first).
        unclipped_powers: (K, 4) the powers computed at each loop, before clipping.
        clipped: (K, 4) bool, where the computed powers were clipped.
        battery_volts: (K,) the battery voltage read.
        tx_deg: (K,) Limelight t_x with aim assist (NaN without a target or outside the windows), else
            ``None``.
        duration_s: the trajectory's duration (s).
        end_pose_field: (3,) the trajectory's final pose.
        settled: whether the run ended by settling (False = timeout).
        metrics: :class:`FollowMetrics`.
        releases: the artifacts fired (:class:`Release`), in order; fewer than planned only when the
            run stopped early.
    """

    time_s: np.ndarray
    target_pose_field: np.ndarray
    estimated_pose_field: np.ndarray
    true_pose_field: np.ndarray | None
    command_vel_robot: np.ndarray
    powers: np.ndarray
    unclipped_powers: np.ndarray
    clipped: np.ndarray
    battery_volts: np.ndarray
    tx_deg: np.ndarray | None
    duration_s: float
    end_pose_field: np.ndarray
    settled: bool
    metrics: FollowMetrics = field(repr=False)
    releases: tuple[Release, ...] = ()


def follow(
    trajectory: Trajectory,
    drive: Drive,
    *,
    robot: RobotParams | None = None,
    loop_hz: float = 50.0,
    timeout_after_end_s: float = 2.0,
    position_tol_in: float = 0.5,
    heading_tol_rad: float = math.radians(1.0),
    speed_tol_in_per_s: float = 1.0,
    aim: AimAssist | None = None,
    localizer=None,
    controller: HolonomicController | None = None,
    initial_pose_field=None,
    delay_loops: int = 1,
    max_tracking_error_in: float | None = DEFAULT_MAX_TRACKING_ERROR_IN,
    max_tracking_error_rad: float | None = DEFAULT_MAX_TRACKING_ERROR_RAD,
    releases_s=(),
    feeder=None,
) -> FollowLog:
    """Follow ``trajectory`` on ``drive`` with the reference's control loop (module doc) and log it.

    Args:
        trajectory: what to follow; its clock starts at the drive's current time.
        drive: any :class:`~basebot_plan.drive.interface.Drive`.
        robot, loop_hz, timeout_after_end_s, position_tol_in, heading_tol_rad, speed_tol_in_per_s, aim,
            localizer, controller, initial_pose_field, delay_loops, max_tracking_error_in,
            max_tracking_error_rad, releases_s, feeder: the options, as
            :class:`~basebot_plan.drive.follow_options.FollowOptions` describes them
            (``initial_pose_field`` with ``localizer``).

    Returns:
        A :class:`FollowLog` with its :class:`FollowMetrics`.

    Raises:
        ParameterError: a bad argument (checked before the drive is read or written).
        DriveFaultError: a reading that no working robot can give (not finite, a battery voltage
            outside ``robot.safety``'s range, a clock that ran backwards or jumped more than a few loop
            periods, an encoder or heading jump faster than the robot moves in a loop period:
            :class:`~basebot_plan.drive.monitor.ReadingMonitor`), or powers that came out non-finite.
        DriveCallError: the drive's ``read``, ``write`` or ``wait_until``, or the feeder's ``feed``,
            raised (chained ``from`` it; a DriveFaultError too).
        TrackingDivergedError: the tracking bound was passed (with the partial log).

    Every way out (the end, a fault, an exception from the drive or the localizer, KeyboardInterrupt,
    which propagates unwrapped) writes zero power to the drive first.
    """
    options = follow_options(
        trajectory,
        drive,
        robot=robot,
        loop_hz=loop_hz,
        timeout_after_end_s=timeout_after_end_s,
        position_tol_in=position_tol_in,
        heading_tol_rad=heading_tol_rad,
        speed_tol_in_per_s=speed_tol_in_per_s,
        aim=aim,
        localizer=localizer,
        controller=controller,
        initial_pose_field=initial_pose_field,
        delay_loops=delay_loops,
        max_tracking_error_in=max_tracking_error_in,
        max_tracking_error_rad=max_tracking_error_rad,
        releases_s=releases_s,
        feeder=feeder,
    )
    run = _FollowRun(trajectory, drive, options)
    monitor, times = run.monitor, run.loop_times
    k = 0
    try:
        t0 = monitor.check(drive_call(drive, "read", 0), 0).time_s
        for k in range(options.n_loops):
            drive_call(drive, "wait_until", k, t0 + times[k])
            if not run.period(k, monitor.check(drive_call(drive, "read", k), k)):
                break
    finally:
        stop(drive, k)
    log = run.log(k + 1)
    if run.diverged is not None:
        raise _diverged_error(run.diverged, k, times[k], options, log)
    return log


_NO_COMMAND, _NO_POWERS = (math.nan,) * 3, (math.nan,) * 4
_ZERO_POWERS = (0.0,) * 4


class _FollowRun:
    """One run of :func:`follow`: its set-up (the trajectory sampled at every loop time, the models, the
    reading monitor), one control period with its end check, and the log.

    The loop works on Python floats (the models' float forms) and keeps each loop's row of the log in a
    list, made into the log's arrays at the end: numpy's per-call cost on 3- and 4-vectors would be most
    of a loop's time."""

    def __init__(self, trajectory: Trajectory, drive: Drive, options: FollowOptions):
        robot, n_max = options.robot, options.n_loops
        self.drive, self.options = drive, options
        self.aim, self.localizer, self.controller = options.aim, options.localizer, options.controller
        self.duration = trajectory.duration
        self.times = np.arange(n_max) * options.loop_period_s
        self.loop_times = self.times.tolist()
        sample = trajectory.sample(self.times)
        self.target_pose = sample.pose_field
        self.target_pose_rows, self.target_vel = self.target_pose.tolist(), sample.vel_field.tolist()
        self.kinematics = MecanumKinematics.from_drive(robot.drive)
        self.wheel_acc = self.kinematics.inverse(sample.acc_robot).tolist()
        self.feedforward = MotorFeedforward.from_params(robot)
        self.end_pose = trajectory.end_pose_field
        self.omega_max = robot.limits.max_angular_speed_rad_per_s
        # the reading's localizer step: the two-dead-wheel one's float form on the checked reading, or any
        # other localizer's update
        self.locate = self._step if type(self.localizer) is TwoDeadWheelLocalizer else self._update
        self.est: list[tuple[float, ...]] = []
        self.truth: list[np.ndarray] | None = [] if hasattr(drive, "true_pose_field") else None
        self.cmd: list[tuple[float, ...]] = []
        self.unclipped: list[list[float] | tuple[float, ...]] = []
        self.volts: list[float] = []
        self.written: list[list[float] | tuple[float, ...]] = []
        self.tx_log = np.full(n_max, np.nan) if self.aim is not None else None
        self.pending: deque[list[float]] = deque([[0.0] * 4] * options.delay_loops)
        self.monitor = ReadingMonitor(robot, loop_period_s=options.loop_period_s)
        self.settle_time: float | None = None
        self.diverged: tuple[float, float] | None = None
        self.due = deque(options.releases_s)
        self.releases: list[Release] = []

    def _step(self, reading: DriveReading) -> tuple[tuple[float, ...], tuple[float, ...]]:
        par_vel = reading.par_vel_ticks_per_s
        rates = (
            None
            if par_vel is None
            else (par_vel, reading.perp_vel_ticks_per_s, reading.heading_rate_rad_per_s)
        )
        return self.localizer.step(
            reading.par_ticks, reading.perp_ticks, reading.heading_rad, rates, reading.time_s
        )

    def _update(self, reading: DriveReading) -> tuple[list[float], list[float]]:
        pose = self.localizer.update(
            reading.par_ticks,
            reading.perp_ticks,
            reading.heading_rad,
            par_vel_ticks_per_s=reading.par_vel_ticks_per_s,
            perp_vel_ticks_per_s=reading.perp_vel_ticks_per_s,
            heading_rate_rad_per_s=(
                None if reading.par_vel_ticks_per_s is None else reading.heading_rate_rad_per_s
            ),
            time_s=reading.time_s,
        )
        vel = self.localizer.vel_robot
        return np.asarray(pose, dtype=float).tolist(), np.asarray(vel, dtype=float).tolist()

    def period(self, k: int, reading: DriveReading) -> bool:
        """Loop ``k`` on its checked reading (module doc, steps 2-5): the pose, the tracking bound, the
        command and its powers, the powers due written, then the end check (settled after the
        trajectory's end, :func:`_settled`); whether following goes on (False: diverged or settled)."""
        pose, vel = self.locate(reading)
        battery_volts = reading.battery_volts
        self.est.append(pose)
        self.volts.append(battery_volts)
        if self.truth is not None:
            self.truth.append(self.drive.true_pose_field)
        target = self.target_pose_rows[k]
        self.diverged = _tracking_error(target, pose, self.options)
        if self.diverged is not None:  # none computed; the stop writes zero
            self.cmd.append(_NO_COMMAND)
            self.unclipped.append(_NO_POWERS)
            self.written.append(_ZERO_POWERS)
            return False
        omega_aim = None
        aim = self.aim
        if aim is not None and aim.active(self.loop_times[k]):
            seen = aim.camera.read(self.drive)
            if seen.has_target:
                self.tx_log[k] = seen.tx_deg
                omega_aim = -float(steering_assist(seen.tx_deg, mode=aim.mode)) * self.omega_max
        command = self.controller.step(target, self.target_vel[k], pose, vel, omega_aim)
        wheel_vel = self.kinematics.inverse_float(*command)
        powers = self.feedforward.step(wheel_vel, self.wheel_acc[k], battery_volts)
        self.cmd.append(command)
        self.unclipped.append(powers)
        if not all(map(math.isfinite, powers)):
            raise DriveFaultError(
                f"loop {k}: the computed powers {powers} are not finite (localizer pose {list(pose)}, "
                f"velocity {list(vel)})",
                "powers",
                powers,
                k,
            )
        self.pending.append([min(1.0, max(-1.0, p)) for p in powers])
        written = self.pending.popleft()
        self.written.append(written)
        drive_call(self.drive, "write", k, np.array(written))
        t_k = self.loop_times[k]
        if self.due:
            self.fire_due(k, pose)
        if t_k >= self.duration - 1e-9 and _settled(pose, vel, self.end_pose, self.options):
            self.settle_time = t_k
            return False
        return True

    def fire_due(self, k: int, pose: tuple[float, ...]) -> None:
        """Fire the feeder for every release due by loop ``k`` (at most half a period ahead), and log it."""
        t_k, half = self.loop_times[k], 0.5 * self.options.loop_period_s
        while self.due and self.due[0] <= t_k + half:
            planned = self.due.popleft()
            if self.options.feeder is not None:
                drive_call(self.options.feeder, "feed", k)
            truth = None if self.truth is None else self.truth[k].copy()
            vel = None
            if truth is not None and hasattr(self.drive, "true_vel_robot"):
                vx, vy, omega = (float(v) for v in self.drive.true_vel_robot)
                vel = np.array([*rotate_float(vx, vy, float(truth[2])), omega])
            self.releases.append(Release(planned, t_k, k, np.array(pose, dtype=float), truth, vel))

    def log(self, n: int) -> FollowLog:
        """The log of loops 0 to ``n`` - 1 (the rows kept so far), with its metrics."""
        target_pose, est = self.target_pose[:n], np.array(self.est, dtype=float)
        unclipped = np.array(self.unclipped, dtype=float)
        clipped = np.abs(unclipped) > 1.0
        truth = None if self.truth is None else np.array(self.truth, dtype=float)
        return FollowLog(
            time_s=self.times[:n],
            target_pose_field=target_pose,
            estimated_pose_field=est,
            true_pose_field=truth,
            command_vel_robot=np.array(self.cmd, dtype=float),
            powers=np.array(self.written, dtype=float),
            unclipped_powers=unclipped,
            clipped=clipped,
            battery_volts=np.array(self.volts, dtype=float),
            tx_deg=None if self.tx_log is None else self.tx_log[:n],
            duration_s=self.duration,
            end_pose_field=self.end_pose,
            settled=self.settle_time is not None,
            metrics=_metrics(target_pose, est, truth, self.end_pose, self.settle_time, clipped),
            releases=tuple(self.releases),
        )


def _tracking_error(target, pose, options: FollowOptions) -> tuple[float, float] | None:
    """``(position_error_in, heading_error_rad)`` of ``pose`` against ``target`` when either passes its
    bound in ``options``, else ``None``."""
    max_in, max_rad = options.max_tracking_error_in, options.max_tracking_error_rad
    position = math.hypot(target[0] - pose[0], target[1] - pose[1])
    heading = abs(wrap_angle_float(target[2] - pose[2]))
    if (max_in is not None and position > max_in) or (max_rad is not None and heading > max_rad):
        return position, heading
    return None


def _diverged_error(
    errors: tuple[float, float], loop: int, time_s: float, options: FollowOptions, log: FollowLog
) -> TrackingDivergedError:
    position, heading = errors
    max_in, max_rad = options.max_tracking_error_in, options.max_tracking_error_rad
    limits = []
    if max_in is not None:
        limits.append(f"max_tracking_error_in = {max_in:g} in")
    if max_rad is not None:
        limits.append(f"max_tracking_error_rad = {max_rad:.4g} rad")
    bounds = " and ".join(limits)
    return TrackingDivergedError(
        f"loop {loop} (t = {time_s:.3f} s): the estimated pose "
        f"{np.round(log.estimated_pose_field[-1], 3).tolist()} is {position:.3g} in and "
        f"{math.degrees(heading):.3g} deg from the target {np.round(log.target_pose_field[-1], 3).tolist()}; "
        f"expected at most {bounds} (follow's options). The follower wrote zero power and stopped: check "
        "the gains, the motor directions and the localizer, or pass max_tracking_error_in=None to log such "
        "a run to its end",
        loop=loop,
        time_s=time_s,
        position_error_in=position,
        heading_error_rad=heading,
        max_tracking_error_in=max_in,
        max_tracking_error_rad=max_rad,
        partial_log=log,
    )


def _settled(pose, vel, end_pose, options: FollowOptions) -> bool:
    """The settle test (module doc): ``pose`` within ``options``' position and heading tolerances of
    ``end_pose``, the speed of ``vel`` within its threshold."""
    if math.hypot(pose[0] - end_pose[0], pose[1] - end_pose[1]) > options.position_tol_in:
        return False
    if abs(wrap_angle_float(end_pose[2] - pose[2])) > options.heading_tol_rad:
        return False
    return math.hypot(vel[0], vel[1]) <= options.speed_tol_in_per_s


def _metrics(
    target: np.ndarray,
    est: np.ndarray,
    truth: np.ndarray | None,
    end_pose: np.ndarray,
    settle_time: float | None,
    clipped: np.ndarray,
) -> FollowMetrics:
    actual = est if truth is None else truth
    position_error = np.hypot(*(target[:, :2] - actual[:, :2]).T)
    heading_error = np.abs(np.asarray(wrap_angle(target[:, 2] - actual[:, 2])))
    final = actual[-1]
    return FollowMetrics(
        max_position_error_in=float(position_error.max()),
        rms_position_error_in=float(np.sqrt(np.mean(position_error**2))),
        final_position_error_in=float(np.hypot(*(final[:2] - end_pose[:2]))),
        final_heading_error_rad=abs(float(wrap_angle(end_pose[2] - final[2]))),
        max_heading_error_rad=float(heading_error.max()),
        settle_time_s=settle_time,
        saturated_fraction=float(np.mean(clipped.any(axis=1))),
        max_localization_error_in=(
            None if truth is None else float(np.hypot(*(est[:, :2] - truth[:, :2]).T).max())
        ),
        pose_source="estimated" if truth is None else "true",
    )
