"""An independent check of a trajectory against every limit (docs/design.md §4 and §6).

:func:`validate` samples any :class:`~basebot_plan.motion.trajectory.Trajectory` at 1 ms (plus every
segment's endpoints), applies the inverse kinematics itself and reports, for each limit of reference
§4.5 and for the two that make a plan drivable (every wheel's feedforward power,
:func:`~basebot_plan.motion.trajectory.wheel_powers`, and traction), the worst ratio to the limit and
where it happens; it also checks position and velocity continuity where segments join, and, given a
field, the footprint against its walls and keep-outs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._checks import params_or_default, positive_scalar
from ..errors import ParameterError
from ..geometry import heading_deg
from ..params import RobotParams
from ..robot.kinematics import MecanumKinematics
from .field_check import field_collisions
from .trajectory import (
    JOIN_TOL,
    Trajectory,
    horizontal_accel,
    join_gaps,
    joins_continuous,
    robot_twist,
    wheel_powers,
)

VALIDATE_DT_RANGE_S = (1e-4, 0.1)
"""The sampling steps :func:`validate` accepts (s)."""
VALIDATE_MAX_SAMPLES = 1_000_000
"""Most samples :func:`validate` takes (about 400 MB of working arrays): 1000 s at 1 ms."""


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
            (:class:`~basebot_plan.motion.field_check.FieldCollision`: obstacle, time, pose, depth).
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
    walls and keep-outs at every sample (:func:`~basebot_plan.motion.field_check.field_collisions`); each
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
    t, pose, vel, acc, ends = _samples(trajectory, dt_s)
    checks = _limit_checks(t, pose, vel, acc, robot, speed_eps)
    joins = _join_checks(trajectory.segment_start_times, ends, join_tol)
    collisions = ()
    if field is not None:
        collisions = field_collisions(trajectory, field, robot, dt_s=dt_s)
    return ValidationReport(checks, joins, trajectory.duration, int(t.size), tol, collisions)


def _samples(
    trajectory: Trajectory, dt_s: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, list[tuple[np.ndarray, np.ndarray]]]:
    """``(t, pose, vel, acc, ends)``: the trajectory sampled every ``dt_s`` and at both ends of every
    segment (t (M,), the rest (M, 3)), and each segment's ``(pose, vel)`` at its two ends, (2, 3) each."""
    starts = trajectory.segment_start_times
    grid = np.arange(0.0, trajectory.duration + 0.5 * dt_s, dt_s)
    grid_t = np.minimum(grid, trajectory.duration)
    gt, gp, gv, ga = [grid_t], [], [], []
    sample = trajectory.sample(grid_t)
    gp.append(sample.pose_field)
    gv.append(sample.vel_field)
    ga.append(sample.acc_field)
    ends = []
    for i in range(len(trajectory.segments)):
        duration = starts[i + 1] - starts[i]
        pose, vel, acc = trajectory.sample_segment(i, np.array([0.0, duration]))
        gt.append(np.array([starts[i], starts[i + 1]]))
        gp.append(pose)
        gv.append(vel)
        ga.append(acc)
        ends.append((pose, vel))
    return np.concatenate(gt), np.concatenate(gp), np.concatenate(gv), np.concatenate(ga), ends


def _limit_checks(
    t: np.ndarray,
    pose: np.ndarray,
    vel: np.ndarray,
    acc: np.ndarray,
    robot: RobotParams,
    speed_eps: float,
) -> tuple[LimitCheck, ...]:
    """The worst sample of each limit (:func:`validate`'s list), a non-finite sample at ratio inf."""
    limits = robot.limits
    kin = MecanumKinematics.from_drive(robot.drive)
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
    return (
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


def _join_checks(
    starts: np.ndarray, ends: list[tuple[np.ndarray, np.ndarray]], join_tol: float
) -> tuple[JoinCheck, ...]:
    """Continuity at each join: segment ``i``'s end state against segment ``i + 1``'s start state."""
    joins = []
    for i in range(len(ends) - 1):
        (p0, v0), (p1, v1) = ends[i], ends[i + 1]
        gaps = join_gaps(p0[1], v0[1], p1[0], v1[0])
        joins.append(JoinCheck(i, float(starts[i + 1]), *gaps, joins_continuous(gaps, join_tol)))
    return tuple(joins)
