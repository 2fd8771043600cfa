"""Errors a user can cause, all under one base class (docs/design.md §7).

Every message names the input, its value and what was expected, so a student reading a traceback in
a notebook knows which argument to change.
"""

from __future__ import annotations


class BasebotError(Exception):
    """Base class of every error basebot-plan raises on purpose."""


class ParameterError(BasebotError, ValueError):
    """A parameter or argument is out of range, not finite, or of the wrong type or shape."""


class ProblemFileError(BasebotError):
    """A robot, field or routine file cannot be used.

    Attributes:
        path: the file.
        key_path: the dotted key inside it (``"shooter.launch_angle_deg"``), or ``""`` for the whole file.
        line: the line number where the file's parser knows it, else ``None``.
    """

    def __init__(self, path: str, key_path: str, message: str, line: int | None = None):
        where = str(path)
        if line is not None:
            where += f", line {line}"
        if key_path:
            where += f", key '{key_path}'"
        super().__init__(f"{where}: {message}")
        self.path = str(path)
        self.key_path = key_path
        self.line = line


class LogFormatError(BasebotError):
    """A robot log cannot be read past some point.

    Attributes:
        offset: byte offset (FlightRecorder) or line number (CSV) of the entry that failed.
        entry_index: index of that entry (0 = the first after the header), or ``None``.
        partial: what was read before the failure (a
            :class:`~basebot_plan.drive.flight_recorder.FlightRecorderLog` with ``error`` set, or ``None``
            where nothing is usable).
    """

    def __init__(
        self,
        message: str,
        *,
        offset: int | None = None,
        entry_index: int | None = None,
        partial: object = None,
    ):
        super().__init__(message)
        self.offset = offset
        self.entry_index = entry_index
        self.partial = partial


class InfeasibleShotError(BasebotError):
    """No launch can reach the target from here.

    Attributes:
        reason: a short machine-readable reason, e.g. ``"not_below_launch_line"``, ``"flywheel_above_max"``,
            ``"outside_launch_zone"``.
        amount: by how much the condition is missed, in the unit the message names (or ``None``).
    """

    def __init__(self, reason: str, message: str, amount: float | None = None):
        super().__init__(message)
        self.reason = reason
        self.amount = amount


class InfeasiblePathError(BasebotError):
    """A path cannot be timed within the drive's limits, or is malformed.

    Attributes:
        return_code: the time parameterisation's return code where one exists, else ``None``.
        s: the path parameter (in) where the failure was found, else ``None``.
    """

    def __init__(self, message: str, return_code: object = None, s: float | None = None):
        super().__init__(message)
        self.return_code = return_code
        self.s = s


class SolverError(BasebotError):
    """A numerical solver failed. Never returned silently as a bad answer.

    Attributes:
        status: the solver's own status string (IPOPT's ``return_status`` for casadi).
        last_iterate: the solver's last iterate where it has one, else ``None``.
    """

    def __init__(self, message: str, status: str, last_iterate: object = None):
        super().__init__(f"{message} (solver status: {status})")
        self.status = status
        self.last_iterate = last_iterate


class DriveFaultError(BasebotError):
    """The drive reported something no working robot can: the follower stopped it (zero power).

    Raised by :func:`~basebot_plan.drive.follower.follow` after it has written zero power, for a
    reading that is not finite, a battery voltage outside the robot file's plausible range, a clock
    that ran backwards or jumped far beyond the loop period, an encoder or heading that jumped further
    in one loop than the robot can move, or a drive that failed to return a reading
    (:class:`DriveCallError`: one whose call raised).

    Attributes:
        reading: the name of the bad reading (``"battery_volts"``, ``"par_ticks"``, ...).
        value: what the drive reported.
        loop: the control loop (0-based) at which the fault was found.
    """

    def __init__(self, message: str, reading: str, value: object, loop: int):
        super().__init__(message)
        self.reading = reading
        self.value = value
        self.loop = loop


class DriveCallError(DriveFaultError):
    """The drive's ``read``, ``write`` or ``wait_until`` raised: the follower stopped it (zero power).

    Raised by :func:`~basebot_plan.drive.follower.follow` from the drive's exception (its
    ``__cause__``), after zero power was written; or when that stop itself raised, so the motors may
    still be powered. A KeyboardInterrupt is not wrapped: it propagates as it is, after the stop.

    Attributes:
        method: the drive method that raised (``"read"``, ``"write"``, ``"wait_until"``); also
            :attr:`reading`.
        original: the drive's exception; also :attr:`value` and ``__cause__``.
        loop: the control loop (0-based) of the call.
    """

    def __init__(self, message: str, method: str, original: BaseException, loop: int):
        super().__init__(message, method, original, loop)
        self.method = method
        self.original = original


class TrackingDivergedError(BasebotError):
    """The robot left its trajectory further than the follower's bound: it stopped the drive (zero power).

    Raised by :func:`~basebot_plan.drive.follower.follow` (its ``max_tracking_error_in`` and
    ``max_tracking_error_rad`` options) instead of returning a run that no longer follows anything.

    Attributes:
        loop: the control loop (0-based) at which the bound was passed.
        time_s: that loop's time on the trajectory's clock (s).
        position_error_in: |target - estimated| position there (in).
        heading_error_rad: |wrap(target - estimated)| heading there (rad).
        max_tracking_error_in, max_tracking_error_rad: the bounds (``None`` = not checked).
        partial_log: the :class:`~basebot_plan.drive.follower.FollowLog` of loops 0 to ``loop``.
    """

    def __init__(
        self,
        message: str,
        *,
        loop: int,
        time_s: float,
        position_error_in: float,
        heading_error_rad: float,
        max_tracking_error_in: float | None,
        max_tracking_error_rad: float | None,
        partial_log: object = None,
    ):
        super().__init__(message)
        self.loop = loop
        self.time_s = time_s
        self.position_error_in = position_error_in
        self.heading_error_rad = heading_error_rad
        self.max_tracking_error_in = max_tracking_error_in
        self.max_tracking_error_rad = max_tracking_error_rad
        self.partial_log = partial_log


class RoutineInfeasibleError(BasebotError):
    """A planned routine failed its checks (``RoutinePlan.assert_feasible``).

    Attributes:
        plan: the :class:`~basebot_plan.routines.records.RoutinePlan`.
        checks: every failing check (action index, reason, message).
    """

    def __init__(self, plan):
        lines = [
            f"  action {c.index}: {c.message}" if c.index >= 0 else f"  {c.message}" for c in plan.checks
        ]
        super().__init__(f"routine {plan.routine.name!r} is not feasible:\n" + "\n".join(lines))
        self.plan = plan
        self.checks = plan.checks


class GameRuleError(BasebotError):
    """A routine asks for what the game does not allow: an intake of an emptied spike row, a gate opened
    on an empty ramp, more artifacts than the robot holds or can hold.

    Attributes:
        index: the action (0-based) that asks for it.
        reason: a short machine-readable reason (``"row_empty"``, ``"ramp_empty"``, ``"over_capacity"``,
            ``"robot_full"``, ``"not_enough_artifacts"``).
    """

    def __init__(self, index: int, reason: str, message: str):
        super().__init__(message)
        self.index = index
        self.reason = reason
