"""What :func:`~basebot_plan.drive.follower.follow` accepts: its options and their limits, the aim assist,
and every check of its arguments, made in one place before the drive is read or written.

:func:`follow_options` turns ``follow``'s arguments into a :class:`FollowOptions` (the defaults filled in:
the robot, the controller and the localizer), or raises a ParameterError naming the first bad one. Beyond
the ranges below it refuses controller gains the sampled loop cannot hold (:func:`check_gains`) and a
simulator that is not where the localizer starts. The follower's checks while it
runs, of every reading and every drive call, are :mod:`~basebot_plan.drive.monitor`'s.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from .._checks import finite_array, in_range, integer_in, params_or_default, positive_scalar
from ..errors import ParameterError
from ..geometry import wrap_angle_float
from ..motion.trajectory import Trajectory
from ..params import ControllerGains, RobotParams
from ..robot.holonomic import HolonomicController
from ..robot.odometry import TwoDeadWheelLocalizer
from .interface import Drive

MIN_LOOP_HZ, MAX_LOOP_HZ = 5.0, 1000.0
"""The control loop rates :func:`~basebot_plan.drive.follower.follow` accepts (Hz); a Control Hub runs
25-100 Hz. Below 5 Hz a loop (200 ms, two motor time constants of the tuned drive) is too slow to track
anything: the tuned gains (up to 7/s) pass the stability bound of :func:`max_position_gain_per_s` below
7 Hz, and the robot moves up to 13 in blind between corrections at its free speed. Above 1000 Hz the loop
is finer than :class:`~basebot_plan.drive.sim.SimDrive`'s 1 ms physics step and any robot's sensor
updates."""

DEFAULT_MAX_TRACKING_ERROR_IN = 24.0
"""ASSUMPTION: :func:`~basebot_plan.drive.follower.follow`'s default bound on |target - estimated|
position (in): two robot lengths, fifty times the settle tolerance and far beyond any run that still
follows its path (the tuned robot tracks the default routine within about 1 in, its legs joined at
speed, and within 4.1 in with 10 % model mismatch: ``simulate --runs 200``)."""

DEFAULT_MAX_TRACKING_ERROR_RAD = math.radians(90.0)
"""ASSUMPTION: :func:`~basebot_plan.drive.follower.follow`'s default bound on |target - estimated|
heading (rad): a quarter turn, far beyond the Limelight aim assist's +-27.25 deg field of view."""

MAX_TIMEOUT_AFTER_END_S = 60.0
"""The longest :func:`~basebot_plan.drive.follower.follow` waits after the trajectory's end for the robot
to settle (s)."""

MAX_DELAY_LOOPS = 100
"""The largest read-to-write delay :func:`~basebot_plan.drive.follower.follow` models (loops)."""

MAX_LOOPS = 2_000_000
"""The most control loops one :func:`~basebot_plan.drive.follower.follow` runs (its log is allocated up
front)."""

MAX_START_OFFSET_IN = 1.0
MAX_START_OFFSET_RAD = math.radians(2.0)
"""How far a simulated robot may be from where the localizer starts (in, rad; :func:`_check_start`)."""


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
class FollowOptions:
    """:func:`~basebot_plan.drive.follower.follow`'s options, checked and with the defaults filled in
    (made by :func:`follow_options`).

    Attributes:
        robot: the tuned values the robot's code uses (feedforward, gains, kinematics, odometry);
            the trajectory's robot by default.
        loop_hz: control loop rate (Hz; 50 default, 25-100 realistic on a Control Hub), in
            [:data:`MIN_LOOP_HZ`, :data:`MAX_LOOP_HZ`] = [5, 1000].
        timeout_after_end_s: stop this long after the trajectory's end if not settled (s), at most
            :data:`MAX_TIMEOUT_AFTER_END_S`.
        n_loops: the most loops the run takes, to ``timeout_after_end_s`` after the trajectory's end (at
            most :data:`MAX_LOOPS`).
        position_tol_in, heading_tol_rad, speed_tol_in_per_s: the settle test, on the estimated pose and
            velocity against the trajectory's end pose.
        aim: aim assist while shooting, or ``None``.
        localizer: an object with ``update(par_ticks, perp_ticks, heading_rad, *, par_vel_ticks_per_s,
            perp_vel_ticks_per_s, heading_rate_rad_per_s, time_s)`` returning the pose (3,) and a
            ``vel_robot`` (3,) attribute; by default the two-dead-wheel localizer of reference §4.7 at
            ``follow``'s ``initial_pose_field`` ((3,), the trajectory's start by default; ignored when a
            localizer is given) (:class:`~basebot_plan.robot.odometry.TwoDeadWheelLocalizer`'s formulas
            on floats).
        controller: the holonomic controller (the robot's tuned gains by default). Its position gains
            must be at most :func:`max_position_gain_per_s` (``loop_hz``, ``delay_loops``), its velocity
            gains at most :data:`MAX_VELOCITY_GAIN`: beyond them the loop diverges.
        delay_loops: loops between a reading and the powers computed from it acting (1 default,
            0 to :data:`MAX_DELAY_LOOPS`).
        max_tracking_error_in, max_tracking_error_rad: end the run with a TrackingDivergedError when the
            estimated pose is further than this from the target, in position (in, > 0; 24 by default)
            or heading (rad, in (0, pi]; 90 deg by default); ``None`` does not check. ASSUMPTION: the
            defaults (:data:`DEFAULT_MAX_TRACKING_ERROR_IN`, :data:`DEFAULT_MAX_TRACKING_ERROR_RAD`)
            are far beyond any run that still follows its path; a drive that cannot keep up with its
            trajectory passes them too (pass ``None`` to log such a run to its timeout).
        releases_s: the planned release times on the trajectory's clock (s), non-decreasing, within
            [0, duration]: at each the follower calls ``feeder.feed()`` (in the first loop at most half
            a loop period before it) and logs the release (:class:`~.follower.Release`). Empty: none.
        feeder: a :class:`~basebot_plan.drive.interface.Feeder` (``feed()``), or ``None`` (the releases
            are logged only, as in simulation).
    """

    robot: RobotParams
    loop_hz: float
    timeout_after_end_s: float
    n_loops: int
    position_tol_in: float
    heading_tol_rad: float
    speed_tol_in_per_s: float
    aim: AimAssist | None
    localizer: object
    controller: HolonomicController
    delay_loops: int
    max_tracking_error_in: float | None
    max_tracking_error_rad: float | None
    releases_s: tuple[float, ...] = ()
    feeder: object | None = None

    @property
    def loop_period_s(self) -> float:
        """1 / ``loop_hz`` (s)."""
        return 1.0 / self.loop_hz


def follow_options(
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
    releases_s=(),
    feeder=None,
) -> FollowOptions:
    """:func:`~basebot_plan.drive.follower.follow`'s arguments checked, in this order (a ParameterError
    naming the first bad one, before the drive is read or written), as :class:`FollowOptions`; a
    default localizer places an unplaced SimDrive at its start (:func:`_check_start`)."""
    _check_trajectory_and_drive(trajectory, drive)
    robot = trajectory.robot if robot is None else params_or_default(robot, RobotParams, "robot")
    loop_hz = in_range(loop_hz, "loop_hz", MIN_LOOP_HZ, MAX_LOOP_HZ, "Hz")
    timeout = in_range(timeout_after_end_s, "timeout_after_end_s", 0.0, MAX_TIMEOUT_AFTER_END_S, "s")
    delay_loops = integer_in(delay_loops, "delay_loops", 0, MAX_DELAY_LOOPS)
    if aim is not None and not isinstance(aim, AimAssist):
        raise ParameterError(f"aim must be an AimAssist or None, got {type(aim).__name__}")
    controller = _controller(controller, robot, loop_hz, delay_loops)
    n_loops = _n_loops(trajectory.duration, loop_hz, timeout)
    position_tol_in = positive_scalar(position_tol_in, "position_tol_in")
    heading_tol_rad = positive_scalar(heading_tol_rad, "heading_tol_rad")
    speed_tol_in_per_s = positive_scalar(speed_tol_in_per_s, "speed_tol_in_per_s")
    if max_tracking_error_in is not None:
        max_tracking_error_in = positive_scalar(max_tracking_error_in, "max_tracking_error_in")
    if max_tracking_error_rad is not None:
        max_tracking_error_rad = _heading_bound(max_tracking_error_rad, "max_tracking_error_rad")
    localizer = _localizer(localizer, trajectory, drive, robot, initial_pose_field)
    releases_s = _releases(releases_s, trajectory.duration)
    if feeder is not None and not callable(getattr(feeder, "feed", None)):
        raise ParameterError(
            f"feeder must have a feed() method (a Feeder) or be None, got {type(feeder).__name__}"
        )
    return FollowOptions(
        robot=robot,
        loop_hz=loop_hz,
        timeout_after_end_s=timeout,
        n_loops=n_loops,
        position_tol_in=position_tol_in,
        heading_tol_rad=heading_tol_rad,
        speed_tol_in_per_s=speed_tol_in_per_s,
        aim=aim,
        localizer=localizer,
        controller=controller,
        delay_loops=delay_loops,
        max_tracking_error_in=max_tracking_error_in,
        max_tracking_error_rad=max_tracking_error_rad,
        releases_s=releases_s,
        feeder=feeder,
    )


def _releases(releases_s: object, duration_s: float) -> tuple[float, ...]:
    """``releases_s`` as a tuple of floats, non-decreasing, within [0, ``duration_s``]."""
    if isinstance(releases_s, str) or not isinstance(releases_s, Iterable):
        raise ParameterError(f"releases_s must be an iterable of times (s), got {releases_s!r}")
    times = finite_array(list(releases_s), "releases_s")
    if times.ndim != 1:
        raise ParameterError(f"releases_s must be a flat sequence of times (s), got shape {times.shape}")
    if times.size and (times.min() < 0.0 or times.max() > duration_s + 1e-9 or (np.diff(times) < 0).any()):
        raise ParameterError(
            f"releases_s must be non-decreasing times within the trajectory's [0, {duration_s:.3f}] s, "
            f"got {times.tolist()}"
        )
    return tuple(float(t) for t in times)


def _check_trajectory_and_drive(trajectory: object, drive: object) -> None:
    if not isinstance(trajectory, Trajectory):
        raise ParameterError(f"trajectory must be a Trajectory, got {type(trajectory).__name__}")
    for method in ("read", "write", "wait_until"):
        if not callable(getattr(drive, method, None)):
            raise ParameterError(
                f"drive must implement Drive (read, write, wait_until), got "
                f"{type(drive).__name__} without {method}()"
            )


def _controller(
    controller: object, robot: RobotParams, loop_hz: float, delay_loops: int
) -> HolonomicController:
    """The given controller (a HolonomicController), else one with the robot's tuned gains; its gains
    within the loop's bounds (:func:`check_gains`)."""
    if controller is None:
        controller = HolonomicController(robot.gains)
    elif not isinstance(controller, HolonomicController):
        raise ParameterError(
            f"controller must be a HolonomicController or None, got {type(controller).__name__}"
        )
    check_gains(controller.gains, loop_hz, delay_loops)
    return controller


def _n_loops(duration_s: float, loop_hz: float, timeout_s: float) -> int:
    """The loops at ``loop_hz`` from 0 to ``timeout_s`` after the trajectory's end (at most
    :data:`MAX_LOOPS`)."""
    n_loops = int(math.floor((duration_s + timeout_s) / (1.0 / loop_hz) + 1e-9)) + 1
    if n_loops > MAX_LOOPS:
        raise ParameterError(
            f"loop_hz * (trajectory duration + timeout_after_end_s) must be at most {MAX_LOOPS} loops, got "
            f"{n_loops} ({loop_hz} Hz for {duration_s + timeout_s:.1f} s)"
        )
    return n_loops


def _heading_bound(value: object, name: str) -> float:
    number = positive_scalar(value, name)
    if number > math.pi:
        raise ParameterError(f"{name} must be in (0, pi] rad (a wrapped heading error), got {number}")
    return number


def _localizer(
    localizer: object, trajectory: Trajectory, drive: Drive, robot: RobotParams, initial_pose_field
):
    """The given localizer (with ``update`` and ``vel_robot``), else the two-dead-wheel one at
    ``initial_pose_field`` (the trajectory's start by default), the drive placed or checked there."""
    if localizer is None:
        start = trajectory.start_pose_field if initial_pose_field is None else initial_pose_field
        # the localizer checks the pose (and names it initial_pose_field)
        localizer = TwoDeadWheelLocalizer(robot, start)
        _check_start(drive, localizer.pose_field)
        return localizer
    if not callable(getattr(localizer, "update", None)) or not hasattr(localizer, "vel_robot"):
        raise ParameterError(
            f"localizer must have update(...) and vel_robot (like TwoDeadWheelLocalizer), got "
            f"{type(localizer).__name__}"
        )
    return localizer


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


# --- gains ------------------------------------------------------------------------------------------

MAX_VELOCITY_GAIN = 1.0
"""The largest velocity gain (axial, lateral, heading; dimensionless) the follower accepts. The velocity
loop's gain is K_vel times the drive's response to a commanded speed, whose magnitude is at most 1 at
every frequency for a first-order motor lag, held over a loop and delayed (SimDrive's plant; the
feedforward makes its DC gain 1): K_vel <= 1 keeps that loop stable whatever the lag and delay (the
small-gain theorem). ASSUMPTION: larger velocity gains are mistakes (the tuned ones are zero)."""


def max_position_gain_per_s(loop_hz: float, delay_loops: int) -> float:
    """The largest position gain K (1/s, each axis) the follower accepts at ``loop_hz`` and ``delay_loops``.

    With an ideal drive (the commanded speed reached at once) each axis' error, sampled at T = 1 /
    ``loop_hz`` with the command acting d = ``delay_loops`` loops after its reading, obeys
    e_{k+1} = e_k - K T e_{k-d}, which is stable iff

        K T  <  2 sin(pi / (2 (2 d + 1)))        (Kuruklis 1994, x_{n+1} - x_n + b x_{n-d} = 0)

    (2 for d = 0, 1 for the default d = 1). The motor lag only lowers the limit, so a gain above it
    diverges on any drive: a necessary bound, not a tuning guide (the tuning search finds oscillation
    from a quarter to a fifth of it: :mod:`basebot_plan.tune.feedback`).
    """
    return 2.0 * math.sin(math.pi / (2.0 * (2 * delay_loops + 1))) * loop_hz


_POSITION_GAINS = ("axial_gain_per_s", "lateral_gain_per_s", "heading_gain_per_s")
_VELOCITY_GAINS = ("axial_vel_gain", "lateral_vel_gain", "heading_vel_gain")


def check_gains(gains: ControllerGains, loop_hz: float, delay_loops: int) -> None:
    """Position gains within :func:`max_position_gain_per_s`, velocity gains within
    :data:`MAX_VELOCITY_GAIN`; else a ParameterError naming the gain, its value and the bound."""
    max_position = max_position_gain_per_s(loop_hz, delay_loops)
    for name in _POSITION_GAINS:
        value = getattr(gains, name)
        if value > max_position:
            raise ParameterError(
                f"controller gain {name} = {value:g} 1/s must be at most {max_position:g} 1/s at "
                f"loop_hz = {loop_hz:g} with delay_loops = {delay_loops} (K / loop_hz <= "
                f"2 sin(pi / (2 (2 delay_loops + 1))): beyond it the sampled loop diverges on any drive)"
            )
    for name in _VELOCITY_GAINS:
        value = getattr(gains, name)
        if value > MAX_VELOCITY_GAIN:
            raise ParameterError(
                f"controller gain {name} = {value:g} must be at most {MAX_VELOCITY_GAIN:g} (a velocity "
                "gain, dimensionless; the velocity loop is stable for any motor lag within it)"
            )
