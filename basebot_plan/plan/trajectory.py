"""One trajectory type for everything the planner emits, and an independent check of its limits.

A :class:`Trajectory` is a sequence of segments (toppra paths, ruckig moves, holds) laid end to end
in time. Each segment implements the :class:`Segment` protocol: a duration and a vectorised
``sample_field(t_s)`` giving pose, velocity and acceleration in the field frame at local times.
:meth:`Trajectory.sample` adds the robot-frame twist, its time derivative and the wheel speeds
(reference §4.4, eq. 38; docs/design.md §4 and §6):

    vel_robot = B(heading) vel_field,   B = [[c, s, 0], [-s, c, 0], [0, 0, 1]]
    acc_robot = d/dt vel_robot = B acc_field + omega * (v_y, -v_x, 0)     (v_x, v_y = vel_robot[:2])
    wheel_speeds = M vel_robot                                            (M of eq. 38, FL BL BR FR)

:func:`validate` samples any trajectory at 1 ms (plus every segment's endpoints), applies the inverse
kinematics itself and reports, for each limit of reference §4.5 and for the two that make a plan
drivable (every wheel's feedforward power, :func:`wheel_powers`, and traction), the worst ratio to the
limit and where it happens; it also checks position and velocity continuity where segments join.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from .._checks import finite_array, nonnegative_scalar, params_or_default, positive_scalar, single_vector
from ..errors import InfeasiblePathError, ParameterError
from ..geometry import rotate_cos_sin, turn_offset, wrap_angle_float
from ..params import RobotParams
from ..robot.feedforward import MotorFeedforward
from ..robot.kinematics import MecanumKinematics

MAX_HOLD_S = 3600.0
"""Longest :meth:`Trajectory.hold` (s): an hour, far beyond any match."""
VALIDATE_DT_RANGE_S = (1e-4, 0.1)
"""The sampling steps :func:`validate` accepts (s)."""
VALIDATE_MAX_SAMPLES = 1_000_000
"""Most samples :func:`validate` takes (about 400 MB of working arrays): 1000 s at 1 ms."""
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


def _join_gaps(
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


def _continuous(gaps: tuple[float, float, float, float], join_tol: float) -> bool:
    """Every gap of :func:`_join_gaps` finite and within ``join_tol``."""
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

    __slots__ = ("_segments", "_robot", "_starts", "_heading_offsets", "_kinematics")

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
        self._kinematics = MecanumKinematics.from_drive(self._robot.drive)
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
            gaps = _join_gaps(end[0][0], end[1][0], start[0][0], start[1][0])
            if not _continuous(gaps, JOIN_TOL):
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
            _check_sample_count(t_s.size)
        t_in = finite_array(t_s, "t_s")
        _check_sample_count(t_in.size)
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
        wheels = vel_robot @ self._kinematics.matrix.T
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


def _check_sample_count(count: int) -> None:
    if count > MAX_SAMPLE_COUNT:
        raise ParameterError(
            f"t_s has {count} times, more than MAX_SAMPLE_COUNT = {MAX_SAMPLE_COUNT:,}; sample them in chunks"
        )


# --- validation -------------------------------------------------------------------------------


@dataclass(frozen=True)
class LimitCheck:
    """The worst sample for one limit.

    Attributes:
        name: ``"wheel_speed"``, ``"tangential_accel"``, ``"angular_speed"``, ``"angular_accel"``,
            ``"wheel_power"`` or ``"traction_accel"``.
        limit: the limit's magnitude in its unit (for ``tangential_accel`` the bound on the side
            where the worst ratio happened: ``max_accel`` or ``min_accel``).
        unit: the unit of ``limit`` and ``worst_value`` (``"power"``: a fraction of the nominal
            battery voltage).
        worst_value: the sampled value with the largest ratio (signed; NaN for a non-finite sample).
        worst_ratio: ``worst_value / limit`` (>= 0; 1.0 is exactly at the limit; ``inf`` where a
            sample is not finite).
        t_s: time of that sample (s).
        pose_field: (3,) pose at that time.
    """

    name: str
    limit: float
    unit: str
    worst_value: float
    worst_ratio: float
    t_s: float
    pose_field: np.ndarray


@dataclass(frozen=True)
class JoinCheck:
    """Continuity where segment ``index`` ends and segment ``index + 1`` starts.

    Attributes:
        index: the earlier segment's index.
        t_s: time of the join (s).
        position_gap_in: distance between the two (x, y) positions.
        heading_gap_rad: heading difference, wrapped to [0, pi].
        velocity_gap_in_per_s: norm of the (vx, vy) difference.
        angular_velocity_gap_rad_per_s: absolute omega difference.
        continuous: every gap is within the validation's ``join_tol``.
    """

    index: int
    t_s: float
    position_gap_in: float
    heading_gap_rad: float
    velocity_gap_in_per_s: float
    angular_velocity_gap_rad_per_s: float
    continuous: bool


@dataclass(frozen=True)
class ValidationReport:
    """Worst ratio to each limit, and continuity at each join.

    Attributes:
        checks: one :class:`LimitCheck` per limit.
        joins: one :class:`JoinCheck` per join between segments.
        duration_s: the trajectory's duration.
        n_samples: how many times were sampled.
        ratio_tol: the tolerance ``ok()`` and ``violations`` use unless told otherwise.
        collisions: with ``validate(..., field=...)``, every obstacle the robot's footprint enters
            (:class:`~basebot_plan.plan.field_check.FieldCollision`: obstacle, time, pose, depth).
    """

    checks: tuple[LimitCheck, ...]
    joins: tuple[JoinCheck, ...]
    duration_s: float
    n_samples: int
    ratio_tol: float = 1.005
    collisions: tuple = ()

    def check(self, name: str) -> LimitCheck:
        """The :class:`LimitCheck` called ``name``."""
        for c in self.checks:
            if c.name == name:
                return c
        raise ParameterError(f"name must be one of {[c.name for c in self.checks]}, got {name!r}")

    def worst_ratio(self, name: str) -> float:
        """Worst ratio of the limit ``name`` (1.0 = exactly at the limit)."""
        return self.check(name).worst_ratio

    def ok(self, tol: float | None = None) -> bool:
        """Every ratio <= ``tol`` (default ``ratio_tol``), every join continuous, no field collision."""
        return not self._violations(self.ratio_tol if tol is None else tol)

    @property
    def violations(self) -> tuple[LimitCheck | JoinCheck, ...]:
        """The limit checks over ``ratio_tol``, the joins that are not continuous, the field collisions."""
        return self._violations(self.ratio_tol)

    def _violations(self, tol: float) -> tuple[LimitCheck | JoinCheck, ...]:
        return (
            tuple(c for c in self.checks if c.worst_ratio > tol)
            + tuple(j for j in self.joins if not j.continuous)
            + tuple(self.collisions)
        )

    def __str__(self) -> str:
        """The report for a person: angles in degrees, headings wrapped to (-180, 180] (the fields keep
        radians), and what a pass allows."""
        lines = [
            f"validation of a {self.duration_s:.3f} s trajectory ({self.n_samples} samples)",
            f"passes when every ratio <= {self.ratio_tol:g}: the timing holds each limit at its grid "
            "points and refines the grid where it slips",
            f"more than 0.2 % between them (docs/design.md §4), so a limit may be passed by up to "
            f"{100 * (self.ratio_tol - 1):.1f} % at the samples",
            f"{'limit':<18}{'worst':>12}{'limit':>10}  {'unit':<9}{'ratio':>7}{'t (s)':>9}  "
            "pose (in, in, deg)",
        ]
        for c in self.checks:
            scale, unit = _DEGREE_UNITS.get(c.unit, (1.0, c.unit))
            x, y, heading = c.pose_field
            pose = f"{x:.2f}, {y:.2f}, {heading_deg(heading):.1f}"
            flag = ""
            if c.worst_ratio > self.ratio_tol:
                flag = "  <-- over"
            elif round(c.worst_ratio, 4) > 1.0:
                flag = "  (over 1, within the tolerance)"
            lines.append(
                f"{c.name:<18}{scale * c.worst_value:>12.4f}{scale * c.limit:>10.4f}  {unit:<9}"
                f"{c.worst_ratio:>7.4f}{c.t_s:>9.4f}  ({pose}){flag}"
            )
        for j in self.joins:
            state = "ok" if j.continuous else "DISCONTINUOUS"
            lines.append(
                f"join {j.index}->{j.index + 1} at {j.t_s:.4f} s: position gap "
                f"{j.position_gap_in:.2e} in, heading {math.degrees(j.heading_gap_rad):.2e} deg, velocity "
                f"{j.velocity_gap_in_per_s:.2e} in/s, omega "
                f"{math.degrees(j.angular_velocity_gap_rad_per_s):.2e} deg/s: {state}"
            )
        lines += [f"field: {c}" for c in self.collisions]
        return "\n".join(lines)


_DEGREE_UNITS = {"rad/s": (180.0 / math.pi, "deg/s"), "rad/s^2": (180.0 / math.pi, "deg/s^2")}


def heading_deg(heading_rad: float) -> float:
    """A heading in degrees wrapped to (-180, 180], as a person reads it (7.89 rad is 92.1 deg)."""
    deg = math.degrees(math.remainder(float(heading_rad), 2.0 * math.pi))
    return 180.0 if deg <= -180.0 else deg


def _worst(
    name: str,
    values: np.ndarray,
    limits: np.ndarray,
    unit: str,
    t: np.ndarray,
    pose: np.ndarray,
    broken: np.ndarray,
) -> LimitCheck:
    """The sample with the largest ratio; a ``broken`` (non-finite) sample has ratio inf."""
    ratio = np.where(broken, np.inf, values / limits)
    k = int(np.argmax(ratio))
    value = math.nan if broken[k] else float(values[k])
    return LimitCheck(name, float(abs(limits[k])), unit, value, float(ratio[k]), float(t[k]), pose[k].copy())


def validate(
    trajectory: Trajectory,
    *,
    robot: RobotParams | None = None,
    dt_s: float = 1e-3,
    join_tol: float = JOIN_TOL,
    speed_eps_in_per_s: float = 1e-3,
    tol: float = 1.005,
    field: object = None,
) -> ValidationReport:
    """Check a trajectory against the drive's limits (and the field), independent of its generator.

    Samples every ``dt_s`` seconds and at both ends of every segment, computes the robot twist
    ``B(theta) v`` and the wheel speeds of eq. 38 itself, and reports for each limit the worst ratio:

    - ``wheel_speed``: max over wheels of |v_w| / max_wheel_speed_in_per_s.
    - ``tangential_accel``: a_t = a.v / |v| over (x, y), where |v| > ``speed_eps_in_per_s``;
      the ratio is a_t / max_accel for a_t >= 0 and a_t / min_accel for a_t < 0.
    - ``angular_speed``: |omega| / max_angular_speed; ``angular_accel``: |alpha| / max_angular_accel.
    - ``wheel_power``: max over wheels of |p| / (1 - feedforward_power_margin), with p the
      feedforward power of :func:`wheel_powers` at the nominal battery (the report's value is p).
    - ``traction_accel``: |(a_x, a_y)| / (mu g) (``RobotParams.max_traction_accel_in_per_s2``).

    A sample that is not finite (a segment returning NaN) is a violation of every limit (ratio inf).

    With ``field`` (a :class:`~basebot_plan.field.Field`), the robot's footprint is checked against its
    walls and keep-outs at every sample (:func:`~basebot_plan.plan.field_check.field_collisions`); each
    obstacle entered is in ``collisions`` and makes the report not ok.

    At each join it compares the end state of one segment with the start state of the next: (x, y)
    distance, wrapped heading difference, (vx, vy) difference and omega difference, each against
    ``join_tol`` (in, rad, in/s, rad/s).

    Args:
        trajectory: what to check.
        robot: the drive for the kinematics and its limits (the trajectory's robot by default).
        dt_s: sampling step (s), 1 ms by default, in [1e-4, 0.1] (``VALIDATE_DT_RANGE_S``); at most
            1,000,000 samples (``VALIDATE_MAX_SAMPLES``) in all.
        join_tol: largest gap at a join counted as continuous (``JOIN_TOL`` by default, as
            :meth:`Trajectory.then` requires).
        speed_eps_in_per_s: below this speed the tangential acceleration is not defined.
        tol: the ratio tolerance stored in the report for ``ok()`` and ``violations``.
        field: check the footprint against this field's walls and keep-outs too (``None``: no check).

    Raises:
        ParameterError: a bad argument, or more samples than ``VALIDATE_MAX_SAMPLES`` (checked before
            anything is sampled).
    """
    if not isinstance(trajectory, Trajectory):
        raise ParameterError(f"trajectory must be a Trajectory, got {type(trajectory).__name__}")
    robot = trajectory.robot if robot is None else params_or_default(robot, RobotParams, "robot")
    limits = robot.limits
    dt_s = positive_scalar(dt_s, "dt_s")
    low, high = VALIDATE_DT_RANGE_S
    if not low <= dt_s <= high:
        raise ParameterError(f"dt_s must be in [{low:g}, {high:g}] s, got {dt_s:g}")
    join_tol = positive_scalar(join_tol, "join_tol")
    speed_eps = positive_scalar(speed_eps_in_per_s, "speed_eps_in_per_s")
    tol = positive_scalar(tol, "tol")
    n_planned = math.floor(trajectory.duration / dt_s + 0.5) + 1 + 2 * len(trajectory.segments)
    if n_planned > VALIDATE_MAX_SAMPLES:
        raise ParameterError(
            f"dt_s = {dt_s:g} s on a {trajectory.duration:.1f} s trajectory needs {n_planned} samples, more "
            f"than {VALIDATE_MAX_SAMPLES}; pass a larger dt_s"
        )
    kin = MecanumKinematics.from_drive(robot.drive)

    starts = trajectory.segment_start_times
    n_seg = len(trajectory.segments)
    grid = np.arange(0.0, trajectory.duration + 0.5 * dt_s, dt_s)
    grid_t = np.minimum(grid, trajectory.duration)
    gt, gp, gv, ga = [grid_t], [], [], []
    sample = trajectory.sample(grid_t)
    gp.append(sample.pose_field)
    gv.append(sample.vel_field)
    ga.append(sample.acc_field)
    ends = []
    for i in range(n_seg):
        duration = starts[i + 1] - starts[i]
        pose, vel, acc = trajectory.sample_segment(i, np.array([0.0, duration]))
        gt.append(np.array([starts[i], starts[i + 1]]))
        gp.append(pose)
        gv.append(vel)
        ga.append(acc)
        ends.append((pose, vel))
    t = np.concatenate(gt)
    pose = np.concatenate(gp)
    vel = np.concatenate(gv)
    acc = np.concatenate(ga)

    broken = ~np.all(np.isfinite(np.concatenate([pose, vel, acc], axis=1)), axis=1)
    samples = (t, pose, broken)  # the poses as sampled, for the report
    if np.any(broken):
        pose, vel, acc = (np.where(broken[:, None], 0.0, a) for a in (pose, vel, acc))
    vel_robot, acc_robot = robot_twist(pose, vel, acc)
    wheel = np.max(np.abs(vel_robot @ kin.matrix.T), axis=-1)
    speed = np.hypot(vel[:, 0], vel[:, 1])
    moving = speed > speed_eps
    a_dot_v = acc[:, 0] * vel[:, 0] + acc[:, 1] * vel[:, 1]
    a_t = np.where(moving, a_dot_v / np.where(moving, speed, 1.0), 0.0)
    a_bound = np.where(a_t >= 0.0, limits.max_accel_in_per_s2, limits.min_accel_in_per_s2)
    powers = wheel_powers(vel_robot, acc_robot, robot)
    power = np.take_along_axis(powers, np.argmax(np.abs(powers), axis=-1)[:, None], axis=-1)[:, 0]
    ones = np.ones_like(t)
    checks = (
        _worst("wheel_speed", wheel, limits.max_wheel_speed_in_per_s * ones, "in/s", *samples),
        _worst("tangential_accel", a_t, a_bound, "in/s^2", *samples),
        _worst(
            "angular_speed", np.abs(vel[:, 2]), limits.max_angular_speed_rad_per_s * ones, "rad/s", *samples
        ),
        _worst(
            "angular_accel",
            np.abs(acc[:, 2]),
            limits.max_angular_accel_rad_per_s2 * ones,
            "rad/s^2",
            *samples,
        ),
        _worst(
            "wheel_power", power, np.copysign(1.0 - limits.feedforward_power_margin, power), "power", *samples
        ),
        _worst(
            "traction_accel",
            horizontal_accel(acc),
            robot.max_traction_accel_in_per_s2 * ones,
            "in/s^2",
            *samples,
        ),
    )

    joins = []
    for i in range(n_seg - 1):
        (p0, v0), (p1, v1) = ends[i], ends[i + 1]
        gaps = _join_gaps(p0[1], v0[1], p1[0], v1[0])
        joins.append(JoinCheck(i, float(starts[i + 1]), *gaps, _continuous(gaps, join_tol)))
    collisions = ()
    if field is not None:
        from .field_check import field_collisions  # field_check builds on this module

        collisions = field_collisions(trajectory, field, robot, dt_s=dt_s)
    return ValidationReport(checks, tuple(joins), trajectory.duration, int(t.size), tol, collisions)
