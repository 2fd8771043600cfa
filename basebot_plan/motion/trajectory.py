"""One trajectory type for everything the planner emits, and an independent check of its limits.

A :class:`Trajectory` is a sequence of segments (toppra paths, ruckig moves, holds) laid end to end
in time. Each segment implements the :class:`Segment` protocol: a duration and a vectorised
``sample_field(t_s)`` giving pose, velocity and acceleration in the field frame at local times.
:meth:`Trajectory.sample` adds the robot-frame twist, its time derivative and the wheel speeds
(reference §4.4, eq. 38; docs/design.md §4 and §6):

    vel_robot = B(heading) vel_field,   B = [[c, s, 0], [-s, c, 0], [0, 0, 1]]
    acc_robot = d/dt vel_robot = B acc_field + omega * (v_y, -v_x, 0)     (v_x, v_y = vel_robot[:2])
    wheel_speeds = M vel_robot                                            (M of eq. 38, FL BL BR FR)

Its limits are checked independently by :func:`~basebot_plan.motion.validation.validate`.
"""

from __future__ import annotations

import functools
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from .._checks import finite_array, nonnegative_scalar, params_or_default, single_vector
from ..errors import InfeasiblePathError, ParameterError
from ..geometry import rotate_cos_sin, turn_offset, wrap_angle_float
from ..params import DriveModel, RobotParams
from ..robot.feedforward import MotorFeedforward
from ..robot.kinematics import MecanumKinematics

MAX_HOLD_S = 3600.0
"""Longest :meth:`Trajectory.hold` (s): an hour, far beyond any match."""
MAX_SAMPLE_COUNT = 10_000_000
"""Most times one :meth:`Trajectory.sample` call takes (about 2 GB of working arrays and 20 s; sample a
longer array in chunks)."""
JOIN_TOL = 1e-6
"""Largest gap (in, rad, in/s, rad/s) at a join that :meth:`Trajectory.then` accepts and :func:`validate`
counts as continuous by default."""


class Segment(Protocol):
    """A piece of motion with its own local clock, t in [0, duration]."""

    @property
    def duration(self) -> float:
        """Length of the segment in seconds (>= 0)."""
        ...

    def sample_field(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Local times (N,) in [0, duration] -> pose_field, vel_field, acc_field, each (N, 3).

        Rows are ``[x_in, y_in, heading_rad]`` and their first and second time derivatives in the
        field frame; the heading is continuous (not wrapped).
        """
        ...


@functools.lru_cache(maxsize=32)
def _wheel_matrix_t(drive: DriveModel) -> np.ndarray:
    """M.T (3, 4) of a drive's kinematics (eq. 38), read-only: a trajectory samples its wheel speeds as
    ``vel_robot @ M.T``, and every trajectory of one drive shares it."""
    matrix = MecanumKinematics.from_drive(drive).matrix.T
    matrix.flags.writeable = False
    return matrix


@dataclass(frozen=True)
class TrajectorySample:
    """A trajectory's state at some times. Shapes: ``t_s`` (...), every other array (..., k).

    Attributes:
        t_s: the times asked for (s), before clamping to [0, duration].
        pose_field: (..., 3) ``[x_in, y_in, heading_rad]``, heading continuous (not wrapped).
        vel_field: (..., 3) ``[in/s, in/s, rad/s]`` in the field frame.
        acc_field: (..., 3) ``[in/s^2, in/s^2, rad/s^2]`` in the field frame.
        vel_robot: (..., 3) robot twist ``B(heading) vel_field`` (+x forward, +y left).
        acc_robot: (..., 3) ``d/dt vel_robot = B acc_field + omega * (v_y, -v_x, 0)`` (docs/design.md §6).
        wheel_speeds: (..., 4) in/s, FL BL BR FR (eq. 38 with w and m of the drive).
    """

    t_s: np.ndarray | float
    pose_field: np.ndarray
    vel_field: np.ndarray
    acc_field: np.ndarray
    vel_robot: np.ndarray
    acc_robot: np.ndarray
    wheel_speeds: np.ndarray


@dataclass(frozen=True)
class _HoldSegment:
    """Stay at one pose, at rest, for ``duration`` seconds."""

    pose_field: np.ndarray
    duration: float

    def sample_field(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        n = np.shape(t_s)[0]
        zeros = np.zeros((n, 3))
        return np.broadcast_to(self.pose_field, (n, 3)).copy(), zeros, zeros.copy()


def robot_twist(
    pose_field: np.ndarray, vel_field: np.ndarray, acc_field: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Robot-frame twist and its time derivative from field-frame states, all (..., 3).

    vel_robot = B(theta) v with B = [[c, s, 0], [-s, c, 0], [0, 0, 1]];
    acc_robot = B(theta) a + theta_dot * dB/dtheta v = B a + omega * (v_y, -v_x, 0) in robot
    coordinates (docs/design.md §6).
    """
    c, s = np.cos(pose_field[..., 2]), np.sin(pose_field[..., 2])
    v, a = twist_components(c, s, *np.moveaxis(vel_field, -1, 0), *np.moveaxis(acc_field, -1, 0))
    return np.stack(v, axis=-1), np.stack(a, axis=-1)


def twist_components(c, s, vx, vy, omega, ax, ay, alpha) -> tuple[tuple, tuple]:
    """:func:`robot_twist` on components, for any arithmetic (numpy arrays, casadi symbols): with
    ``c, s`` = cos, sin of the heading and the field-frame velocity and acceleration components, the
    robot-frame ``(v_x, v_y, omega)`` and ``(a_x + omega v_y, a_y - omega v_x, alpha)``."""
    rvx, rvy = rotate_cos_sin(vx, vy, c, -s)  # B(theta) rotates by -theta
    rax, ray = rotate_cos_sin(ax, ay, c, -s)
    return (rvx, rvy, omega), (rax + omega * rvy, ray - omega * rvx, alpha)


def wheel_powers(vel_robot: np.ndarray, acc_robot: np.ndarray, robot: RobotParams) -> np.ndarray:
    """Each wheel's feedforward power at the nominal battery, (..., 3) twists -> (..., 4), FL BL BR FR.

    power = (kS sign(v) + kV' v + kA' a) / V_nominal (reference eq. 28-30, :class:`MotorFeedforward`)
    with wheel speeds v = M vel_robot and accelerations a = M acc_robot (eq. 38, docs/design.md §6),
    V_nominal = ``robot.feedforward.nominal_battery_volts``; unclipped. :func:`validate` and the
    ruckig moves check this against ``1 - feedforward_power_margin``; the timing's
    :class:`~.constraints.WheelVoltage` rows bound it from above.
    """
    matrix = MecanumKinematics.from_drive(robot.drive).matrix.T
    volts = MotorFeedforward.from_params(robot).volts(vel_robot @ matrix, acc_robot @ matrix)
    return np.asarray(volts) / robot.feedforward.nominal_battery_volts


def join_gaps(
    end_pose_field: np.ndarray,
    end_vel_field: np.ndarray,
    start_pose_field: np.ndarray,
    start_vel_field: np.ndarray,
) -> tuple[float, float, float, float]:
    """The jump where one segment ends (pose, velocity (3,)) and the next starts (pose, velocity (3,)).

    Returns (position gap in, heading gap rad wrapped to [0, pi], (vx, vy) gap in/s, omega gap rad/s).
    """
    return (
        float(np.hypot(*(start_pose_field[:2] - end_pose_field[:2]))),
        abs(wrap_angle_float(start_pose_field[2] - end_pose_field[2])),
        float(np.hypot(*(start_vel_field[:2] - end_vel_field[:2]))),
        float(abs(start_vel_field[2] - end_vel_field[2])),
    )


def joins_continuous(gaps: tuple[float, float, float, float], join_tol: float) -> bool:
    """Every gap of :func:`join_gaps` finite and within ``join_tol``."""
    return bool(np.all(np.isfinite(gaps)) and max(gaps) <= join_tol)


def horizontal_accel(acc_field: np.ndarray) -> np.ndarray:
    """|(a_x, a_y)| (...) in in/s^2 of field accelerations (..., 3): what traction must supply."""
    return np.hypot(acc_field[..., 0], acc_field[..., 1])


class Trajectory:
    """Segments laid end to end in time; immutable.

    ``Trajectory(segments, robot=None)``: ``segments`` is a non-empty iterable of :class:`Segment`
    objects, ``robot`` (:class:`RobotParams`) gives the drive for wheel speeds (the reference's tuned
    robot by default).
    Each segment's heading is shifted by a whole number of turns so that the heading is continuous
    across joins (a segment may start at heading -pi + 0.1 where the previous ended at pi + 0.1).

    Times outside [0, duration] are clamped: before the start the sample is the start state, after
    the end it is the end state (at rest for a rest-to-rest trajectory; a trajectory that ends
    moving reports its final velocity at the final pose).
    """

    __slots__ = ("_segments", "_robot", "_starts", "_heading_offsets", "_wheel_matrix_t")

    def __init__(self, segments: Iterable[Segment], robot: RobotParams | None = None):
        if not isinstance(segments, Iterable):
            raise ParameterError(f"segments must be an iterable of Segment, got {type(segments).__name__}")
        segments = tuple(segments)
        if not segments:
            raise ParameterError("segments must hold at least one segment, got none")
        for i, seg in enumerate(segments):
            if not (hasattr(seg, "duration") and callable(getattr(seg, "sample_field", None))):
                raise ParameterError(
                    f"segments[{i}] must implement Segment (duration, sample_field), got {type(seg).__name__}"
                )
            nonnegative_scalar(seg.duration, f"segments[{i}].duration")
        self._segments = segments
        self._robot = params_or_default(robot, RobotParams, "robot")
        self._wheel_matrix_t = _wheel_matrix_t(self._robot.drive)
        durations = np.array([float(seg.duration) for seg in segments])
        self._starts = np.concatenate([[0.0], np.cumsum(durations)])
        offsets = np.zeros(len(segments))
        for i in range(1, len(segments)):
            prev_end = segments[i - 1].sample_field(np.array([durations[i - 1]]))[0][0, 2] + offsets[i - 1]
            start = segments[i].sample_field(np.array([0.0]))[0][0, 2]
            offsets[i] = turn_offset(start, prev_end)
        self._heading_offsets = offsets

    # --- construction -------------------------------------------------------------------------
    @classmethod
    def hold(cls, pose_field: np.ndarray, duration_s: float, robot: RobotParams | None = None) -> Trajectory:
        """Stay still at ``pose_field`` (3,) ``[x_in, y_in, heading_rad]`` for ``duration_s`` seconds,
        in [0, 3600] (``MAX_HOLD_S``)."""
        pose = single_vector(pose_field, "pose_field")
        duration = nonnegative_scalar(duration_s, "duration_s")
        if duration > MAX_HOLD_S:
            raise ParameterError(f"duration_s must be <= {MAX_HOLD_S:g} s, got {duration}")
        return cls([_HoldSegment(pose.copy(), duration)], robot)

    def then(self, *others: Trajectory) -> Trajectory:
        """This trajectory followed by ``others``, one after another (with this one's robot).

        Each of ``others`` must start where the trajectory before it ends: pose and velocity within
        ``JOIN_TOL`` (the gaps of :func:`validate`'s join check: (x, y) distance in, wrapped heading
        difference rad, (vx, vy) difference in/s, omega difference rad/s). The joins inside each
        trajectory are not checked again. ``Trajectory(segments)`` joins segments without any check,
        for a deliberate gap that :func:`validate` should report.

        Raises:
            ParameterError: an element of ``others`` is not a Trajectory.
            InfeasiblePathError: a join jumps (``return_code="discontinuous_join"``); the message names
                the join (segment i -> i + 1 of the result, and which of ``others``) and every gap.
        """
        for i, traj in enumerate(others):
            if not isinstance(traj, Trajectory):
                raise ParameterError(f"others[{i}] must be a Trajectory, got {type(traj).__name__}")
        offset = len(self._segments)
        t_s = self.duration
        previous = self
        for k, traj in enumerate(others):
            last = len(previous.segments) - 1
            end = previous.sample_segment(last, np.array([float(previous.segments[last].duration)]))
            start = traj.sample_segment(0, np.array([0.0]))
            gaps = join_gaps(end[0][0], end[1][0], start[0][0], start[1][0])
            if not joins_continuous(gaps, JOIN_TOL):
                dpos, dhead, dvel, domega = gaps
                raise InfeasiblePathError(
                    f"others[{k}] does not start where the trajectory before it ends (join {offset - 1}->"
                    f"{offset} at t = {t_s:.4f} s): position gap {dpos:.3g} in, heading gap {dhead:.3g} "
                    f"rad, velocity gap {dvel:.3g} in/s, omega gap {domega:.3g} rad/s (JOIN_TOL = "
                    f"{JOIN_TOL:g}); plan the next piece from the previous one's end pose and velocity",
                    return_code="discontinuous_join",
                )
            offset += len(traj.segments)
            t_s += traj.duration
            previous = traj
        return Trajectory([seg for traj in (self, *others) for seg in traj.segments], self._robot)

    # --- properties ---------------------------------------------------------------------------
    @property
    def segments(self) -> tuple[Segment, ...]:
        return self._segments

    @property
    def robot(self) -> RobotParams:
        return self._robot

    @property
    def duration(self) -> float:
        """Total duration (s)."""
        return float(self._starts[-1])

    @property
    def segment_start_times(self) -> np.ndarray:
        """(n_segments + 1,) start time of each segment and, last, the total duration (s)."""
        return self._starts.copy()

    @property
    def start_pose_field(self) -> np.ndarray:
        return self.sample(0.0).pose_field

    @property
    def end_pose_field(self) -> np.ndarray:
        return self.sample(self.duration).pose_field

    @property
    def start_vel_field(self) -> np.ndarray:
        return self.sample(0.0).vel_field

    @property
    def end_vel_field(self) -> np.ndarray:
        return self.sample(self.duration).vel_field

    # --- sampling -----------------------------------------------------------------------------
    def sample_segment(self, index: int, t_local_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Segment ``index``'s field states at its local times (N,), heading made continuous."""
        pose, vel, acc = self._segments[index].sample_field(np.asarray(t_local_s, dtype=float))
        if self._heading_offsets[index] != 0.0:
            pose = pose.copy()
            pose[:, 2] += self._heading_offsets[index]
        return pose, vel, acc

    def sample(self, t_s: np.ndarray | float) -> TrajectorySample:
        """The state at times ``t_s`` (...) in seconds; a scalar gives (3,) and (4,) arrays.

        Times are clamped to [0, duration]. Each time goes to the segment it falls in
        (``np.searchsorted`` on the segment start times), and each segment is sampled once for all
        of its times.

        Raises:
            ParameterError: a time that is not finite, or more than :data:`MAX_SAMPLE_COUNT` times
                (checked before anything is computed).
        """
        if isinstance(t_s, np.ndarray):  # before finite_array's copies; a list is already in memory
            check_sample_count(t_s.size)
        t_in = finite_array(t_s, "t_s")
        check_sample_count(t_in.size)
        t = np.clip(t_in.reshape(-1), 0.0, self.duration)
        index = np.clip(np.searchsorted(self._starts, t, side="right") - 1, 0, len(self._segments) - 1)
        pose = np.empty((t.size, 3))
        vel = np.empty((t.size, 3))
        acc = np.empty((t.size, 3))
        if len(self._segments) == 1:
            pose[:], vel[:], acc[:] = self.sample_segment(0, t)
        else:
            order = np.argsort(index, kind="stable")
            bounds = np.searchsorted(index[order], np.arange(len(self._segments) + 1))
            for i in np.flatnonzero(np.diff(bounds)):
                rows = order[bounds[i] : bounds[i + 1]]
                local = np.clip(t[rows] - self._starts[i], 0.0, self._segments[i].duration)
                pose[rows], vel[rows], acc[rows] = self.sample_segment(int(i), local)
        vel_robot, acc_robot = robot_twist(pose, vel, acc)
        wheels = vel_robot @ self._wheel_matrix_t
        shape = t_in.shape
        out = TrajectorySample(
            t_s=float(t_in) if t_in.ndim == 0 else t_in,
            pose_field=pose.reshape(*shape, 3),
            vel_field=vel.reshape(*shape, 3),
            acc_field=acc.reshape(*shape, 3),
            vel_robot=vel_robot.reshape(*shape, 3),
            acc_robot=acc_robot.reshape(*shape, 3),
            wheel_speeds=wheels.reshape(*shape, 4),
        )
        return out

    def __repr__(self) -> str:
        kinds = ", ".join(type(seg).__name__.lstrip("_") for seg in self._segments)
        return f"Trajectory(duration={self.duration:.4f} s, segments=[{kinds}])"


def check_sample_count(count: int) -> None:
    if count > MAX_SAMPLE_COUNT:
        raise ParameterError(
            f"t_s has {count} times, more than MAX_SAMPLE_COUNT = {MAX_SAMPLE_COUNT:,}; sample them in chunks"
        )
