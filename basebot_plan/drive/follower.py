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
with the log so far). Gains beyond the sampled loop's stability limit are refused before it starts.

Aim assist (reference §2.2): while shooting (the :class:`AimAssist` windows), the Limelight's rotation
modifier r_mod = t_x / t_x,max * k_steer (eq. 16) becomes a heading-rate command
omega_aim = -r_mod * omega_max (t_x is positive to the right, so the robot turns clockwise toward it;
ASSUMPTION: r_mod is a fraction of full turn speed, omega_max of reference §4.5). It replaces the heading
term of the pose feedback, so the camera, not the odometry's heading, closes the heading loop; it adds to
the trajectory's heading-rate feedforward.

Steps 3-5 call the float forms of the models every loop (``HolonomicController.step``,
``MecanumKinematics.inverse_float``, ``MotorFeedforward.step``; each kept equal to its array form by a
property test), so a 30 s routine at 50 Hz simulates far faster than real time.
"""

from __future__ import annotations

import dataclasses
import math
from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from .._checks import finite_array, in_range, integer_in, params_or_default, positive_scalar
from ..errors import DriveFaultError, ParameterError, TrackingDivergedError
from ..geometry import wrap_angle, wrap_angle_float
from ..motion.trajectory import Trajectory
from ..params import RobotParams
from ..robot.feedforward import MotorFeedforward
from ..robot.holonomic import HolonomicController
from ..robot.kinematics import MecanumKinematics
from ..robot.odometry import TwoDeadWheelLocalizer
from ..robot.vision import steering_assist
from .interface import Drive
from .monitor import ReadingMonitor, check_gains, drive_call, stop

MIN_LOOP_HZ, MAX_LOOP_HZ = 5.0, 1000.0
"""The control loop rates :func:`follow` accepts (Hz); a Control Hub runs 25-100 Hz. Below 5 Hz a loop
(200 ms, two motor time constants of the tuned drive) is too slow to track anything: the tuned gains
(up to 7/s) pass the stability bound of :func:`~basebot_plan.drive.monitor.max_position_gain_per_s`
below 7 Hz, and the robot moves up to 13 in blind between corrections at its free speed. Above 1000 Hz
the loop is finer than :class:`~basebot_plan.drive.sim.SimDrive`'s 1 ms physics step and any robot's
sensor updates."""

DEFAULT_MAX_TRACKING_ERROR_IN = 24.0
"""ASSUMPTION: :func:`follow`'s default bound on |target - estimated| position (in): two robot
lengths, fifty times the settle tolerance and far beyond any run that still follows its path (the tuned
robot tracks within 0.5 in, within 2 in with 10 % model mismatch)."""

DEFAULT_MAX_TRACKING_ERROR_RAD = math.radians(90.0)
"""ASSUMPTION: :func:`follow`'s default bound on |target - estimated| heading (rad): a quarter turn,
far beyond the Limelight aim assist's +-27.25 deg field of view."""

MAX_TIMEOUT_AFTER_END_S = 60.0
"""The longest :func:`follow` waits after the trajectory's end for the robot to settle (s)."""

MAX_DELAY_LOOPS = 100
"""The largest read-to-write delay :func:`follow` models (loops)."""

MAX_LOOPS = 2_000_000
"""The most control loops one :func:`follow` runs (its log is allocated up front)."""


@dataclass(frozen=True)
class AimAssist:
    """Limelight steering while shooting.

    Attributes:
        camera: an object with ``read(drive) -> reading`` where the reading has ``has_target`` and
            ``tx_deg`` (e.g. :class:`~basebot_plan.drive.sim.SimLimelight`).
        windows_s: ``((start, end), ...)`` times on the trajectory's clock (s) when the robot shoots; the
            assist acts inside them. Empty = the whole run.
        mode: ``"single"`` or ``"dual"`` driver gain k_steer (reference §2.3).
    """

    camera: object
    windows_s: tuple[tuple[float, float], ...] = ()
    mode: str = "single"

    def __post_init__(self) -> None:
        if not callable(getattr(self.camera, "read", None)):
            raise ParameterError(
                f"camera must have a read(drive) method (e.g. SimLimelight), got {type(self.camera).__name__}"
            )
        if self.mode not in ("single", "dual"):
            raise ParameterError(f"mode must be 'single' or 'dual', got {self.mode!r}")
        object.__setattr__(self, "windows_s", _windows(self.windows_s))

    def active(self, t_s: float) -> bool:
        """Whether the assist acts at trajectory time ``t_s``."""
        return not self.windows_s or any(a <= t_s <= b for a, b in self.windows_s)


def _windows(windows_s: object) -> tuple[tuple[float, float], ...]:
    """``windows_s`` as a tuple of (start, end) pairs, start <= end, finite (any iterable of pairs)."""
    if isinstance(windows_s, str) or not isinstance(windows_s, Iterable):
        raise ParameterError(f"windows_s must be an iterable of (start_s, end_s) pairs, got {windows_s!r}")
    out = []
    for i, window in enumerate(windows_s):
        pair = finite_array(window, f"windows_s[{i}]")
        if pair.shape != (2,) or pair[0] > pair[1]:
            raise ParameterError(
                f"windows_s[{i}] must be a (start_s, end_s) pair with start <= end, got {window!r}"
            )
        out.append((float(pair[0]), float(pair[1])))
    return tuple(out)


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
) -> FollowLog:
    """Follow ``trajectory`` on ``drive`` with the reference's control loop (module doc) and log it.

    Args:
        trajectory: what to follow; its clock starts at the drive's current time.
        drive: any :class:`~basebot_plan.drive.interface.Drive`.
        robot: the tuned values the robot's code uses (feedforward, gains, kinematics, odometry);
            the trajectory's robot by default.
        loop_hz: control loop rate (Hz; 50 default, 25-100 realistic on a Control Hub), in
            [:data:`MIN_LOOP_HZ`, :data:`MAX_LOOP_HZ`] = [5, 1000].
        timeout_after_end_s: stop this long after the trajectory's end if not settled (s).
        position_tol_in, heading_tol_rad, speed_tol_in_per_s: the settle test, on the estimated pose and
            velocity against the trajectory's end pose.
        aim: aim assist while shooting, or ``None``.
        localizer: an object with ``update(par_ticks, perp_ticks, heading_rad, *, par_vel_ticks_per_s,
            perp_vel_ticks_per_s, heading_rate_rad_per_s, time_s)`` returning the pose (3,) and a
            ``vel_robot`` (3,) attribute; by default the two-dead-wheel localizer of reference §4.7 at
            ``initial_pose_field`` (:class:`~basebot_plan.robot.odometry.TwoDeadWheelLocalizer`'s
            formulas on floats, module doc).
        controller: the holonomic controller (the robot's tuned gains by default). Its position gains
            must be at most :func:`~basebot_plan.drive.monitor.max_position_gain_per_s` (``loop_hz``,
            ``delay_loops``), its velocity gains at most
            :data:`~basebot_plan.drive.monitor.MAX_VELOCITY_GAIN`: beyond them the loop diverges.
        initial_pose_field: (3,) where the default localizer starts (the trajectory's start by default);
            ignored when ``localizer`` is given.
        delay_loops: loops between a reading and the powers computed from it acting (1 default,
            0 to :data:`MAX_DELAY_LOOPS`).
        max_tracking_error_in, max_tracking_error_rad: end the run with a TrackingDivergedError when the
            estimated pose is further than this from the target, in position (in, > 0; 24 by default)
            or heading (rad, in (0, pi]; 90 deg by default); ``None`` does not check. ASSUMPTION: the
            defaults (:data:`DEFAULT_MAX_TRACKING_ERROR_IN`, :data:`DEFAULT_MAX_TRACKING_ERROR_RAD`)
            are far beyond any run that still follows its path; a drive that cannot keep up with its
            trajectory passes them too (pass ``None`` to log such a run to its timeout).

    Returns:
        A :class:`FollowLog` with its :class:`FollowMetrics`.

    Raises:
        ParameterError: a bad argument (checked before the drive is read or written).
        DriveFaultError: a reading that no working robot can give (not finite, a battery voltage
            outside ``robot.safety``'s range, a clock that ran backwards or jumped more than a few loop
            periods, an encoder or heading jump faster than the robot moves in a loop period:
            :class:`~basebot_plan.drive.monitor.ReadingMonitor`), or powers that came out non-finite.
        DriveCallError: the drive's ``read``, ``write`` or ``wait_until`` raised (chained ``from`` it; a
            DriveFaultError too).
        TrackingDivergedError: the tracking bound was passed (with the partial log).

    Every way out (the end, a fault, an exception from the drive or the localizer, KeyboardInterrupt,
    which propagates unwrapped) writes zero power to the drive first.
    """
    args = _follow_arguments(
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
    )
    robot, aim, localizer, controller = args.robot, args.aim, args.localizer, args.controller
    duration, n_max = trajectory.duration, args.n_loops
    times = np.arange(n_max) * args.loop_period_s
    sample = trajectory.sample(times)
    target_pose = sample.pose_field
    target_pose_rows, target_vel = target_pose.tolist(), sample.vel_field.tolist()
    kinematics = MecanumKinematics.from_drive(robot.drive)
    wheel_acc = kinematics.inverse(sample.acc_robot).tolist()
    feedforward = MotorFeedforward.from_params(robot)
    end_pose = trajectory.end_pose_field
    omega_max = robot.limits.max_angular_speed_rad_per_s
    has_truth = hasattr(drive, "true_pose_field")

    est = np.full((n_max, 3), np.nan)
    truth = np.full((n_max, 3), np.nan) if has_truth else None
    cmd = np.zeros((n_max, 3))
    unclipped = np.zeros((n_max, 4))
    volts = np.zeros(n_max)
    written = np.zeros((n_max, 4))
    tx_log = np.full(n_max, np.nan) if aim is not None else None
    pending: deque[list[float]] = deque([[0.0] * 4] * args.delay_loops)
    monitor = ReadingMonitor(robot, loop_period_s=args.loop_period_s)
    settle_time = None
    diverged = None
    k = 0
    try:
        t0 = monitor.check(drive_call(drive, "read", 0), 0).time_s
        for k in range(n_max):
            drive_call(drive, "wait_until", k, t0 + times[k])
            reading = monitor.check(drive_call(drive, "read", k), k)
            pose = localizer.update(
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
            vel = localizer.vel_robot
            est[k], volts[k] = pose, reading.battery_volts
            if truth is not None:
                truth[k] = drive.true_pose_field
            diverged = _tracking_error(target_pose_rows[k], pose, args)
            if diverged is not None:
                cmd[k], unclipped[k] = math.nan, math.nan  # none computed; the stop writes zero
                break
            omega_aim = None
            if aim is not None and aim.active(times[k]):
                seen = aim.camera.read(drive)
                if seen.has_target:
                    tx_log[k] = seen.tx_deg
                    omega_aim = -float(steering_assist(seen.tx_deg, mode=aim.mode)) * omega_max
            command = controller.step(
                target_pose_rows[k], target_vel[k], pose.tolist(), vel.tolist(), omega_aim
            )
            wheel_vel = kinematics.inverse_float(*command)
            powers = feedforward.step(wheel_vel, wheel_acc[k], reading.battery_volts)
            cmd[k], unclipped[k] = command, powers
            if not all(math.isfinite(p) for p in powers):
                raise DriveFaultError(
                    f"loop {k}: the computed powers {powers} are not finite (localizer pose "
                    f"{pose.tolist()}, velocity {vel.tolist()})",
                    "powers",
                    powers,
                    k,
                )
            pending.append([min(1.0, max(-1.0, p)) for p in powers])
            written[k] = pending.popleft()
            drive_call(drive, "write", k, written[k].copy())
            if (
                times[k] >= duration - 1e-9
                and settle_time is None
                and _settled(pose, vel, end_pose, args.position_tol_in, args.heading_tol_rad, args.speed_tol)
            ):
                settle_time = float(times[k])
                break
    finally:
        stop(drive, k)
    n = k + 1
    clipped = np.abs(unclipped[:n]) > 1.0
    log_truth = None if truth is None else truth[:n]
    log = FollowLog(
        time_s=times[:n],
        target_pose_field=target_pose[:n],
        estimated_pose_field=est[:n],
        true_pose_field=log_truth,
        command_vel_robot=cmd[:n],
        powers=written[:n],
        unclipped_powers=unclipped[:n],
        clipped=clipped,
        battery_volts=volts[:n],
        tx_deg=None if tx_log is None else tx_log[:n],
        duration_s=duration,
        end_pose_field=end_pose,
        settled=settle_time is not None,
        metrics=_metrics(target_pose[:n], est[:n], log_truth, end_pose, settle_time, clipped),
    )
    if diverged is not None:
        raise _diverged_error(diverged, k, float(times[k]), args, log)
    return log


@dataclass(frozen=True)
class _FollowArguments:
    """:func:`follow`'s arguments, checked (:func:`_follow_arguments`)."""

    robot: RobotParams
    loop_period_s: float
    n_loops: int
    position_tol_in: float
    heading_tol_rad: float
    speed_tol: float
    delay_loops: int
    aim: AimAssist | None
    localizer: object
    controller: HolonomicController
    max_tracking_error_in: float | None
    max_tracking_error_rad: float | None


def _follow_arguments(
    trajectory,
    drive,
    *,
    robot,
    loop_hz,
    timeout_after_end_s,
    position_tol_in,
    heading_tol_rad,
    speed_tol_in_per_s,
    aim,
    localizer,
    controller,
    initial_pose_field,
    delay_loops,
    max_tracking_error_in,
    max_tracking_error_rad,
) -> _FollowArguments:
    """:func:`follow`'s arguments checked (a ParameterError naming the first bad one, before the drive is
    read or written), with the defaults filled in: the robot, controller and localizer (a default
    localizer places an unplaced SimDrive at its start, :func:`_check_start`)."""
    if not isinstance(trajectory, Trajectory):
        raise ParameterError(f"trajectory must be a Trajectory, got {type(trajectory).__name__}")
    for method in ("read", "write", "wait_until"):
        if not callable(getattr(drive, method, None)):
            raise ParameterError(
                f"drive must implement Drive (read, write, wait_until), got "
                f"{type(drive).__name__} without {method}()"
            )
    robot = trajectory.robot if robot is None else params_or_default(robot, RobotParams, "robot")
    loop_hz = in_range(loop_hz, "loop_hz", MIN_LOOP_HZ, MAX_LOOP_HZ, "Hz")
    timeout = in_range(timeout_after_end_s, "timeout_after_end_s", 0.0, MAX_TIMEOUT_AFTER_END_S, "s")
    delay_loops = integer_in(delay_loops, "delay_loops", 0, MAX_DELAY_LOOPS)
    if aim is not None and not isinstance(aim, AimAssist):
        raise ParameterError(f"aim must be an AimAssist or None, got {type(aim).__name__}")
    if controller is None:
        controller = HolonomicController(robot.gains)
    elif not isinstance(controller, HolonomicController):
        raise ParameterError(
            f"controller must be a HolonomicController or None, got {type(controller).__name__}"
        )
    check_gains(controller.gains, loop_hz, delay_loops)
    dt = 1.0 / loop_hz
    n_loops = int(math.floor((trajectory.duration + timeout) / dt + 1e-9)) + 1
    if n_loops > MAX_LOOPS:
        raise ParameterError(
            f"loop_hz * (trajectory duration + timeout_after_end_s) must be at most {MAX_LOOPS} loops, got "
            f"{n_loops} ({loop_hz} Hz for {trajectory.duration + timeout:.1f} s)"
        )
    args = _FollowArguments(
        robot=robot,
        loop_period_s=dt,
        n_loops=n_loops,
        position_tol_in=positive_scalar(position_tol_in, "position_tol_in"),
        heading_tol_rad=positive_scalar(heading_tol_rad, "heading_tol_rad"),
        speed_tol=positive_scalar(speed_tol_in_per_s, "speed_tol_in_per_s"),
        delay_loops=delay_loops,
        aim=aim,
        localizer=localizer,
        controller=controller,
        max_tracking_error_in=(
            None
            if max_tracking_error_in is None
            else positive_scalar(max_tracking_error_in, "max_tracking_error_in")
        ),
        max_tracking_error_rad=(
            None
            if max_tracking_error_rad is None
            else _heading_bound(max_tracking_error_rad, "max_tracking_error_rad")
        ),
    )
    if localizer is None:
        start = trajectory.start_pose_field if initial_pose_field is None else initial_pose_field
        # the localizer checks the pose (and names it initial_pose_field)
        localizer = TwoDeadWheelLocalizer(robot, start)
        _check_start(drive, localizer.pose_field)
        return dataclasses.replace(args, localizer=localizer)
    if not callable(getattr(localizer, "update", None)) or not hasattr(localizer, "vel_robot"):
        raise ParameterError(
            f"localizer must have update(...) and vel_robot (like TwoDeadWheelLocalizer), got "
            f"{type(localizer).__name__}"
        )
    return args


def _heading_bound(value: object, name: str) -> float:
    number = positive_scalar(value, name)
    if number > math.pi:
        raise ParameterError(f"{name} must be in (0, pi] rad (a wrapped heading error), got {number}")
    return number


def _tracking_error(target, pose, args: _FollowArguments) -> tuple[float, float] | None:
    """``(position_error_in, heading_error_rad)`` of ``pose`` against ``target`` when either passes its
    bound in ``args``, else ``None``."""
    max_in, max_rad = args.max_tracking_error_in, args.max_tracking_error_rad
    position = math.hypot(target[0] - pose[0], target[1] - pose[1])
    heading = abs(wrap_angle_float(target[2] - pose[2]))
    if (max_in is not None and position > max_in) or (max_rad is not None and heading > max_rad):
        return position, heading
    return None


def _diverged_error(
    errors: tuple[float, float], loop: int, time_s: float, args: _FollowArguments, log: FollowLog
) -> TrackingDivergedError:
    position, heading = errors
    max_in, max_rad = args.max_tracking_error_in, args.max_tracking_error_rad
    bounds = " and ".join(
        text
        for text, bound in (
            (f"max_tracking_error_in = {max_in:g} in", max_in),
            (f"max_tracking_error_rad = {max_rad:.4g} rad", max_rad),
        )
        if bound is not None
    )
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


MAX_START_OFFSET_IN = 1.0
MAX_START_OFFSET_RAD = math.radians(2.0)


def _check_start(drive: Drive, start_pose_field: np.ndarray) -> None:
    """Place a simulator made without a pose at the localizer's start; refuse one that is elsewhere.

    A simulated robot far from where the localizer believes it starts makes every error in the log
    meaningless (an 88 in "error" while the estimate says it is on the path), so more than
    :data:`MAX_START_OFFSET_IN` or :data:`MAX_START_OFFSET_RAD` apart is a ParameterError.
    """
    if getattr(drive, "needs_placing", False):
        drive.place(start_pose_field)
        return
    true_pose = getattr(drive, "true_pose_field", None)
    if true_pose is None:
        return
    offset = float(np.hypot(*(np.asarray(true_pose)[:2] - start_pose_field[:2])))
    turned = abs(wrap_angle_float(float(true_pose[2] - start_pose_field[2])))
    if offset > MAX_START_OFFSET_IN or turned > MAX_START_OFFSET_RAD:
        raise ParameterError(
            f"the simulated robot is at {np.round(true_pose, 2).tolist()} but the localizer starts at "
            f"{np.round(start_pose_field, 2).tolist()} ({offset:.1f} in, {math.degrees(turned):.1f} deg "
            "apart; "
            f"at most {MAX_START_OFFSET_IN:g} in and {math.degrees(MAX_START_OFFSET_RAD):g} deg): make the "
            "SimDrive without initial_pose_field (it starts on the trajectory) or give follow() the same "
            "initial_pose_field"
        )


def _settled(pose, vel, end_pose, pos_tol: float, heading_tol: float, speed_tol: float) -> bool:
    if math.hypot(pose[0] - end_pose[0], pose[1] - end_pose[1]) > pos_tol:
        return False
    if abs(wrap_angle_float(end_pose[2] - pose[2])) > heading_tol:
        return False
    return math.hypot(vel[0], vel[1]) <= speed_tol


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
