"""Jerk-limited state-to-state moves of the drive with ruckig: turns, point-to-point moves, re-plans.

Every move is one ruckig calculation (:func:`~.ruckig_profiles.solve_ruckig`), wrapped in a
:class:`RuckigSegment` (a :class:`~basebot_plan.motion.trajectory.Segment`) that evaluates ruckig's
piecewise-cubic profiles vectorised with numpy. A failed calculation raises :class:`InfeasiblePathError`
carrying ruckig's ``Result`` (docs/design.md §9). The flywheel's spin-up is :mod:`.spinup`.

Limits (reference §4.5, eq. 38; w = track width, m = lateral multiplier, v_max = 50 in/s):

- Wheel speed. With (vx_r, vy_r) the robot-frame translation (a rotation of the field velocity, so
  of the same norm |v|), each wheel of eq. 38 obeys
  ``|v_w| <= |vx_r| + m |vy_r| + w |omega| <= sqrt(1 + m^2) |v| + w |omega|`` (Cauchy-Schwarz; equality at
  the worst heading). Hence ``sqrt(1 + m^2) V + w Omega <= v_max`` with |v| <= V, |omega| <= Omega
  bounds every wheel at every heading. A turn in place has v = 0, so Omega = min(omega_max, v_max / w).
- Tangential acceleration a_t = a.v/|v| in [a_min, a_max] (a_min = -30, a_max = 50 in/s^2). ruckig's
  ``min_acceleration``/``max_acceleration`` bound each ruckig axis, not the direction of travel, so:
  on a straight line (no velocity or acceleration across the line, moving toward the target) the
  along-line axis gets [a_min, a_max] exactly, since a_t = a_u while v_u >= 0; if v_u changes sign
  somewhere, a_t = -a_u there and the line axis gets the symmetric min(a_max, -a_min). Off a line,
  |a_t| <= |a| <= A_s = min(a_max, -a_min), kept by a box (A_u, A_n) with A_u^2 + A_n^2 = A_s^2.
- Feedforward power and traction (docs/design.md §4). The box says nothing of the motor voltage, so
  every solved move and turn is checked: by a rigorous bound from its profiles' extremes where that
  suffices (:func:`_load_bound`), else sampled every 10 ms and at every phase boundary of every axis
  with the same formulas as :func:`~.trajectory.validate` (:func:`~.trajectory.wheel_powers` against
  1 - ``feedforward_power_margin``, :func:`~.trajectory.horizontal_accel` against mu g). If
  either is exceeded, the box's accelerations are scaled by one factor f and its velocities by
  sqrt(f) (jerk kept; :meth:`MoveLimits.scaled`), f found by bisection (7 steps: within 1 % of the
  largest that holds), and the move solved again. A start state that already asks for more is allowed
  what it asks for, no more (no move can change it). Inside a constant-jerk phase the power is smooth,
  so between samples it exceeds the sampled maximum by about p'' dt^2 / 8 < 2e-4
  (p'' ~ kV' j_wheel / V < 12 /s^2), far below the validation's 0.5 % tolerance.
- Field: the start, the target and every position on the way stay within |x|, |y| <= 72 in, as for a
  path's waypoints (:data:`~.paths.FIELD_HALF_SIZE_IN`).
- Headings: every heading given (a pose's, a turn's target) is within
  :data:`~basebot_plan._checks.MAX_HEADING_RAD` (1000 rad, about 159 turns): an unwrapped heading of a
  whole match stays far below it, and there a float still resolves 1e-13 rad, so the shortest turn
  wrap(target - heading) is exact; a heading of 1e300 rad has no digits left below 2 pi.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import ruckig

from .._checks import (
    MAX_HEADING_RAD,
    finite_scalar,
    params_or_default,
    pose_vector,
    single_vector,
)
from ..errors import InfeasiblePathError, ParameterError
from ..field import Field
from ..geometry import rotate_cos_sin, rotate_float, wrap_angle_float
from ..params import MotionLimits, RobotParams
from .field_check import require_clear
from .paths import FIELD_HALF_SIZE_IN
from .ruckig_profiles import Phases, inputs_text, solve_ruckig
from .trajectory import Trajectory, TrajectorySample, horizontal_accel, robot_twist, wheel_powers

_LINE_TOL = 1e-9  # in/s, in/s^2: a cross-line component below this counts as none
_SPEED_HEADROOM = 0.8  # the current speed may use this fraction of the translational bound
_LOAD_CHECK_DT_S = 0.01  # sampling step of the power and traction check
_SCALE_BISECTIONS = 7
_MOVE_AXES = ("the axis along the move", "the axis across the move", "the heading")
START_OVER_LIMIT = 2.0
"""How far beyond its limit a turn's starting rate and angular acceleration may be, as a factor of the
limit: a measured state a little over (noise, a push) is braked at the jerk limit, but twice the rate
limit is beyond what the drive reaches (it spins freely at about 1.9 pi rad/s at 12 V), and ruckig's
brake from far beyond takes minutes (31 times the rate limit planned a 9-minute turn)."""


@dataclass(frozen=True)
class RuckigSegment:
    """A ruckig move as a :class:`~basebot_plan.motion.trajectory.Segment`.

    ruckig moves three axes (u, n, heading): u and n are field coordinates in a frame rotated by
    ``frame_angle_rad`` about ``origin_xy_in`` (u along the move), so the field pose is
    ``(x, y) = origin + R(frame_angle) (u, n)``.

    Attributes:
        duration: seconds.
        origin_xy_in: (2,) field position of the frame's origin.
        frame_angle_rad: direction of the u axis in the field frame.
        axes: the phases of u, n and heading.
    """

    duration: float
    origin_xy_in: np.ndarray
    frame_angle_rad: float
    axes: tuple[Phases, Phases, Phases] = field(repr=False)

    def sample_field(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Local times (N,) -> pose_field, vel_field, acc_field (N, 3); clamped to [0, duration]."""
        t = np.clip(np.asarray(t_s, dtype=float), 0.0, self.duration)
        (pu, vu, au), (pn, vn, an), (ph, vh, ah) = (axis.evaluate(t) for axis in self.axes)
        c, s = math.cos(self.frame_angle_rad), math.sin(self.frame_angle_rad)
        x0, y0 = self.origin_xy_in
        px, py = rotate_cos_sin(pu, pn, c, s)
        pose = np.stack([x0 + px, y0 + py, ph], axis=-1)
        vel = np.stack([*rotate_cos_sin(vu, vn, c, s), vh], axis=-1)
        acc = np.stack([*rotate_cos_sin(au, an, c, s), ah], axis=-1)
        return pose, vel, acc


def check_on_field(pose: np.ndarray, name: str) -> None:
    """InfeasiblePathError if a pose (3,) is outside |x|, |y| <= 72 in (the rule of a path's waypoints)."""
    if max(abs(float(pose[0])), abs(float(pose[1]))) > FIELD_HALF_SIZE_IN:
        raise InfeasiblePathError(
            f"{name} = {pose[:2].tolist()} is outside the field (|x|, |y| <= {FIELD_HALF_SIZE_IN} in)"
        )


def _line_factor(m: float, phi_lo: float, phi_hi: float) -> float:
    """The largest |cos phi| + m |sin phi| for phi in [phi_lo, phi_hi] (a wheel's speed per unit speed
    along a line seen at phi from the robot, eq. 38). Its maxima sqrt(1 + m^2) lie at +-atan(m) + n pi;
    between them it is largest at the ends."""
    k = math.hypot(1.0, m)
    for peak in (math.atan(m), -math.atan(m)):
        if peak + math.pi * math.ceil((phi_lo - peak) / math.pi) <= phi_hi:
            return k
    return max(abs(math.cos(p)) + m * abs(math.sin(p)) for p in (phi_lo, phi_hi))


def _load_bound(segment: RuckigSegment, robot: RobotParams) -> tuple[float, tuple[float, float]]:
    """A bound on the move's worst power/traction ratio from its profiles alone, and the largest |x|
    and |y| of any position (the corners of the box of u and n positions, :meth:`Phases.extremes`).

    Each wheel of eq. 38 obeys |v_w| <= k' |v| + w |omega| and, with acc_robot = B a + omega (v_y, -v_x)
    (docs/design.md §6), |a_w| <= k' |a| + w |alpha| + k |omega| |v|, with k = sqrt(1 + m^2) (any
    heading, as in :func:`move_limits`) and k' = k, or on a straight line the largest |cos phi| +
    m |sin phi| over the directions of travel phi seen from the robot on the way. So |power| <=
    (kS + kV' (k' V + w W) + kA' (k' A + w Al + k W V)) / V_nom with V, A, W, Al the
    profile's largest |v|, |a|, |omega|, |alpha| (:meth:`Phases.extremes`); and |a_xy| <= A. Loose where
    the speed and acceleration peaks do not coincide, tight enough to pass turns and most moves of the
    tuned robot without sampling.
    """
    drive, ff = robot.drive, robot.feedforward
    (speed_u, accel_u, u_lo, u_hi), (speed_n, accel_n, n_lo, n_hi), (omega, alpha, h_lo, h_hi) = (
        axis.extremes() for axis in segment.axes
    )
    m, w = drive.lateral_multiplier, drive.track_width_in
    k = math.hypot(1.0, m)
    line = speed_n == 0.0 and n_lo == n_hi == 0.0
    k_line = _line_factor(m, segment.frame_angle_rad - h_hi, segment.frame_angle_rad - h_lo) if line else k
    v, a = math.hypot(speed_u, speed_n), math.hypot(accel_u, accel_n)
    wheel_v = k_line * v + w * omega
    wheel_a = k_line * a + w * alpha + k * omega * v
    volts = ff.ks_volts + robot.kv_volts_per_in_per_s * wheel_v + robot.ka_volts_per_in_per_s2 * wheel_a
    ratio = max(
        volts / robot.planning_volts,
        a / robot.max_traction_accel_in_per_s2,
    )
    c, s = math.cos(segment.frame_angle_rad), math.sin(segment.frame_angle_rad)
    x0, y0 = segment.origin_xy_in.tolist()
    corners = [rotate_cos_sin(u, n, c, s) for u in (u_lo, u_hi) for n in (n_lo, n_hi)]
    return ratio, (max(abs(x0 + x) for x, _ in corners), max(abs(y0 + y) for _, y in corners))


def _load(segment: RuckigSegment, robot: RobotParams) -> tuple[np.ndarray, np.ndarray]:
    """The worst of the power and traction ratios (N,) at the check samples, and their poses (N, 3)."""
    limits = robot.limits
    ends = np.concatenate([axis.starts for axis in segment.axes])
    t = np.concatenate(
        [
            np.arange(0.0, segment.duration, _LOAD_CHECK_DT_S),
            ends[ends < segment.duration],
            [segment.duration],
        ]
    )
    pose, vel, acc = segment.sample_field(t)
    vel_robot, acc_robot = robot_twist(pose, vel, acc)
    power = np.max(np.abs(wheel_powers(vel_robot, acc_robot, robot)), axis=-1)
    power /= 1.0 - limits.feedforward_power_margin
    traction = horizontal_accel(acc) / robot.max_traction_accel_in_per_s2
    return np.maximum(power, traction), pose


def _within_load(solve: Callable[[float], RuckigSegment], robot: RobotParams, what: str) -> RuckigSegment:
    """``solve(scale)`` at scale 1, or scaled down by bisection until every wheel's power and the
    traction hold (module docstring); the move must also stay on the field.

    The bound of :func:`_load_bound` decides when it can (power, traction and field); otherwise the
    move is sampled (:func:`_load`)."""
    segment = solve(1.0)
    bound, reach = _load_bound(segment, robot)
    if bound <= 1.0 and max(reach) <= FIELD_HALF_SIZE_IN:
        return segment
    ratio, pose = _load(segment, robot)
    allowed = max(1.0, float(ratio[0]))
    if np.max(ratio) > allowed:
        worst = float(np.max(ratio))
        low, high, best = 0.0, 1.0, None
        for _ in range(_SCALE_BISECTIONS):
            scale = 0.5 * (low + high)
            candidate = solve(scale)
            ratio, pose_c = _load(candidate, robot)
            if np.max(ratio) <= allowed:
                low, best, pose = scale, candidate, pose_c
            else:
                high = scale
        if best is None:
            raise InfeasiblePathError(
                f"{what}: no move keeps every wheel's feedforward power and the traction within their "
                f"limits (worst {worst:.3f} x the limit, still over at {100 * high:.1f} % of the "
                f"acceleration limits)",
                return_code="power_or_traction",
            )
        segment = best
    outside = np.flatnonzero(np.any(np.abs(pose[:, :2]) > FIELD_HALF_SIZE_IN, axis=1))
    if outside.size:
        raise InfeasiblePathError(
            f"{what}: the move leaves the field at {pose[outside[0], :2].round(2).tolist()} "
            f"(|x|, |y| <= {FIELD_HALF_SIZE_IN} in); it cannot stop before the wall from this state"
        )
    return segment


def _start_rate(value: object, name: str, limit: float) -> float:
    """A turn's starting rate or acceleration, within START_OVER_LIMIT times its ``limit``."""
    bound = START_OVER_LIMIT * limit
    number = finite_scalar(value, name)
    if abs(number) > bound:
        raise ParameterError(
            f"{name} must be within +-{bound:.4g} ({START_OVER_LIMIT:g} times the limit {limit:.4g}), got "
            f"{number:g}; a state this far beyond the limits is not one the drive reaches"
        )
    return number


def max_turn_rate_rad_per_s(limits: MotionLimits, robot: RobotParams) -> float:
    """Omega for a turn in place: min(omega_max, v_max / w), since then every |v_w| = w |omega| (eq. 38).

    For the tuned robot w = 10.80 in, 50 / 10.80 = 4.63 rad/s > pi, so pi binds.
    """
    wheel_bound = limits.max_wheel_speed_in_per_s / robot.drive.track_width_in
    return min(limits.max_angular_speed_rad_per_s, wheel_bound)


def turn(
    pose_field: np.ndarray,
    target_heading_rad: float,
    *,
    robot: RobotParams | None = None,
    current_omega_rad_per_s: float = 0.0,
    current_alpha_rad_per_s2: float = 0.0,
    field: Field | None = None,
) -> Trajectory:
    """Turn in place from ``pose_field`` (3,) to ``target_heading_rad``, the shortest way round.

    The heading change is ``wrap(target - heading)`` in [-pi, pi), so the final heading equals the
    target modulo 2 pi (350 deg from 0 turns -10 deg). Limits: |omega| <= Omega (see
    :func:`max_turn_rate_rad_per_s`), |alpha| <= ``max_angular_accel_rad_per_s2``, |jerk| <=
    ``max_angular_jerk_rad_per_s3`` (an ASSUMPTION of :class:`MotionLimits`). The turn starts at
    the given omega and alpha and ends at rest.

    Args:
        pose_field: (3,) where the robot turns (x_in, y_in, heading_rad); x and y stay put; |heading|
            <= MAX_HEADING_RAD (module docstring).
        target_heading_rad: the heading to end at (rad), |target| <= MAX_HEADING_RAD.
        robot: the drive (track width for the wheel bound) and its limits; the tuned BaseBot by default.
        current_omega_rad_per_s, current_alpha_rad_per_s2: the turn rate and angular acceleration now,
            within :data:`START_OVER_LIMIT` times Omega and ``max_angular_accel_rad_per_s2``.
        field: check the robot's footprint (which turns with it) against this field's walls and
            keep-outs; ``None``: no field check.

    Every wheel's feedforward power and the traction are checked and the turn slowed if needed (module
    docstring; with the tuned robot a turn needs at most about 0.68 of the battery, so it never is).

    Raises:
        ParameterError: a non-finite or wrongly shaped input, a heading beyond MAX_HEADING_RAD, a
            starting rate or acceleration beyond START_OVER_LIMIT times its limit, ``robot`` not a
            RobotParams.
        InfeasiblePathError: ``pose_field`` outside the field, or ruckig fails (with its ``Result``).
    """
    robot = params_or_default(robot, RobotParams, "robot")
    limits = robot.limits
    pose = pose_vector(pose_field, "pose_field")
    check_on_field(pose, "pose_field")
    target = finite_scalar(target_heading_rad, "target_heading_rad", max_abs=MAX_HEADING_RAD)
    omega0 = _start_rate(
        current_omega_rad_per_s, "current_omega_rad_per_s", max_turn_rate_rad_per_s(limits, robot)
    )
    alpha0 = _start_rate(
        current_alpha_rad_per_s2, "current_alpha_rad_per_s2", limits.max_angular_accel_rad_per_s2
    )
    inputs = inputs_text(current_omega_rad_per_s=omega0, current_alpha_rad_per_s2=alpha0)

    def solve(scale: float) -> RuckigSegment:
        inp = ruckig.InputParameter(1)
        inp.current_position = [float(pose[2])]
        inp.current_velocity = [omega0]
        inp.current_acceleration = [alpha0]
        inp.target_position = [float(pose[2] + wrap_angle_float(target - float(pose[2])))]
        inp.max_velocity = [math.sqrt(scale) * max_turn_rate_rad_per_s(limits, robot)]
        inp.max_acceleration = [scale * limits.max_angular_accel_rad_per_s2]
        inp.max_jerk = [limits.max_angular_jerk_rad_per_s3]
        traj = solve_ruckig(inp, "turn", inputs, ("the heading",))
        heading = Phases.from_profile(traj.profiles[0][0], traj.duration)
        return RuckigSegment(
            traj.duration, pose[:2].copy(), 0.0, (Phases.constant(0.0), Phases.constant(0.0), heading)
        )

    return require_clear(Trajectory([_within_load(solve, robot, "turn")], robot), field, "the turn")


@dataclass(frozen=True)
class MoveLimits:
    """The ruckig box limits of one move (per axis u, n, heading), derived by :func:`move_limits`.

    Attributes:
        max_velocity: (3,) |v_u|, |v_n| (in/s) and |omega| (rad/s) bounds.
        max_acceleration: (3,) upper acceleration bounds; ``min_acceleration`` (3,) the lower ones.
        max_jerk: (3,) jerk bounds.
        speed_in_per_s: V, the translational speed bound (V_u^2 + V_n^2 = V^2).
        straight: the move runs along the u axis only (n stays 0).
    """

    max_velocity: tuple[float, float, float]
    max_acceleration: tuple[float, float, float]
    min_acceleration: tuple[float, float, float]
    max_jerk: tuple[float, float, float]
    speed_in_per_s: float
    straight: bool

    def scaled(self, scale: float) -> MoveLimits:
        """The box with its accelerations multiplied by ``scale`` and its velocities by sqrt(scale)
        (jerk kept): a move stretched in time by 1 / sqrt(scale), as far as the jerk allows."""
        if scale == 1.0:
            return self
        root = math.sqrt(scale)
        return MoveLimits(
            tuple(root * v for v in self.max_velocity),
            tuple(scale * a for a in self.max_acceleration),
            tuple(scale * a for a in self.min_acceleration),
            self.max_jerk,
            root * self.speed_in_per_s,
            self.straight,
        )


def _split_circle(radius: float, need_u: float, need_n: float) -> tuple[float, float]:
    """(B_u, B_n) with B_u^2 + B_n^2 = radius^2, each at least radius / 4 (so both axes can move).

    Covers |need_u| <= B_u and |need_n| <= B_n when the need lies inside the circle and each part is
    below sqrt(15) / 4 = 97 % of the radius; an even split (radius / sqrt 2 each) by default.
    """
    half, floor = radius / math.sqrt(2.0), 0.25 * radius
    if need_u**2 + need_n**2 > radius**2:
        return half, half
    b_u = max(need_u, min(half, math.sqrt(radius**2 - need_n**2)))
    b_u = min(max(b_u, floor), math.sqrt(radius**2 - floor**2))
    return b_u, math.sqrt(radius**2 - b_u**2)


def move_limits(
    distance_in: float,
    dheading_rad: float,
    vel0_un: np.ndarray,
    acc0_un: np.ndarray,
    velf_un: np.ndarray,
    straight: bool,
    symmetric: bool,
    limits: MotionLimits,
    robot: RobotParams,
    fixed_heading_rad: float | None = None,
) -> MoveLimits:
    """Box limits for a move that keep every wheel and the tangential acceleration within limits.

    Speed budget: k V + w Omega = v_max with k = sqrt(1 + m^2) (module docstring). Omega takes the
    share w |dheading| / (k D + w |dheading|) of v_max (clipped to [5 %, 95 %], so translation and
    rotation take about the same time), lowered so that V covers the current and target speeds
    with 20 % headroom,
    at least the current and target |omega| and 5 %, at most omega_max and 95 %;
    V = (v_max - w Omega) / k. On a straight line |v| = |v_u| <= V_u = V. On a straight line at a
    fixed heading (no heading change, omega and alpha zero), the direction of travel seen from the
    robot is the constant ``fixed_heading_rad`` = line direction - heading, so |v_w| = |v| |cos phi
    -+ m sin phi| <= |v| (|cos phi| + m |sin phi|) and V = v_max / (|cos phi| + m |sin phi|)
    (50 in/s driving forward, 50 / m strafing). Otherwise V is split into
    V_u^2 + V_n^2 = V^2 so that |v| <= V, covering the current and target velocities where they fit.
    Accelerations: see the module docstring (``symmetric`` forces the symmetric line bound).
    Jerk: J along a line; J / sqrt 2 per axis otherwise, so |j| <= J.
    """
    v_max = limits.max_wheel_speed_in_per_s
    w, m = robot.drive.track_width_in, robot.drive.lateral_multiplier
    k = math.hypot(1.0, m)
    need = k * distance_in + w * abs(dheading_rad)
    share = 0.5 if need == 0.0 else min(max(w * abs(dheading_rad) / need, 0.05), 0.95)
    speed_needed = max(math.hypot(vel0_un[0], vel0_un[1]), math.hypot(velf_un[0], velf_un[1]))
    omega = min(share * v_max / w, (v_max - k * speed_needed / _SPEED_HEADROOM) / w)
    omega = max(omega, abs(vel0_un[2]), abs(velf_un[2]), 0.05 * v_max / w)
    omega = min(omega, limits.max_angular_speed_rad_per_s, 0.95 * v_max / w)
    speed = (v_max - w * omega) / k
    if straight and fixed_heading_rad is not None:
        speed = v_max / (abs(math.cos(fixed_heading_rad)) + m * abs(math.sin(fixed_heading_rad)))
    a_sym = min(limits.max_accel_in_per_s2, -limits.min_accel_in_per_s2)
    alpha, jerk = limits.max_angular_accel_rad_per_s2, limits.max_jerk_in_per_s3
    if straight:
        v_u, v_n = speed, speed
        a_hi, a_lo = (
            (a_sym, -a_sym) if symmetric else (limits.max_accel_in_per_s2, limits.min_accel_in_per_s2)
        )
        a_n = a_sym
        j_u = j_n = jerk
    else:
        v_u, v_n = _split_circle(
            speed, max(abs(vel0_un[0]), abs(velf_un[0])), max(abs(vel0_un[1]), abs(velf_un[1]))
        )
        a_hi, a_n = _split_circle(a_sym, abs(acc0_un[0]), abs(acc0_un[1]))
        a_lo = -a_hi
        j_u = j_n = jerk / math.sqrt(2.0)
    return MoveLimits(
        max_velocity=(v_u, v_n, omega),
        max_acceleration=(a_hi, a_n, alpha),
        min_acceleration=(a_lo, -a_n, -alpha),
        max_jerk=(j_u, j_n, limits.max_angular_jerk_rad_per_s3),
        speed_in_per_s=speed,
        straight=straight,
    )


def _solve_move(
    start: np.ndarray,
    vel0: np.ndarray,
    acc0: np.ndarray,
    velf: np.ndarray,
    dpos: np.ndarray,
    dheading: float,
    angle: float,
    straight: bool,
    symmetric: bool,
    limits: MotionLimits,
    robot: RobotParams,
    scale: float,
    inputs: Callable[[], str],
) -> RuckigSegment:
    """One ruckig move in the (u, n, heading) frame of ``angle`` with the box of :func:`move_limits`
    scaled by ``scale``."""
    fixed = dheading == 0.0 and vel0[2] == 0.0 and acc0[2] == 0.0 and velf[2] == 0.0
    box = move_limits(
        float(dpos[0]),
        dheading,
        vel0,
        acc0,
        velf,
        straight,
        symmetric,
        limits,
        robot,
        fixed_heading_rad=angle - float(start[2]) if fixed else None,
    ).scaled(scale)
    inp = ruckig.InputParameter(3)
    inp.current_position = [0.0, 0.0, float(start[2])]
    inp.current_velocity = [float(vel0[0]), float(vel0[1]), float(vel0[2])]
    inp.current_acceleration = [float(acc0[0]), float(acc0[1]), float(acc0[2])]
    inp.target_position = [float(dpos[0]), float(dpos[1]), float(start[2] + dheading)]
    inp.target_velocity = [float(velf[0]), float(velf[1]), float(velf[2])]
    inp.max_velocity = list(box.max_velocity)
    inp.max_acceleration = list(box.max_acceleration)
    inp.min_acceleration = list(box.min_acceleration)
    inp.max_jerk = list(box.max_jerk)
    traj = solve_ruckig(inp, "move_to", inputs, _MOVE_AXES)
    axes = tuple(Phases.from_profile(p, traj.duration) for p in traj.profiles[0])
    return RuckigSegment(traj.duration, start[:2].copy(), angle, axes)


def move_to(
    current_pose_field: np.ndarray,
    target_pose_field: np.ndarray,
    *,
    current_vel_field: np.ndarray = (0.0, 0.0, 0.0),
    current_acc_field: np.ndarray = (0.0, 0.0, 0.0),
    target_vel_field: np.ndarray = (0.0, 0.0, 0.0),
    robot: RobotParams | None = None,
    field: Field | None = None,
) -> Trajectory:
    """Holonomic point-to-point move in the field frame from any state, x, y and heading synchronised.

    ruckig works in a frame whose u axis points from the current to the target position (the
    x axis if they coincide and the robot is still; along the current velocity if it moves), with
    the box limits of :func:`move_limits`; the heading goes the shortest way round to the target
    heading (modulo 2 pi). The wheel limit then holds at every heading on the way, and the
    tangential acceleration within [a_min, a_max], whenever the current and target states lie
    inside the box (k |v| + w |omega| <= v_max, |a| <= min(a_max, -a_min) off a straight line);
    a state outside it is first brought inside at the jerk limit by ruckig's brake profile. Every
    wheel's feedforward power and the traction are checked on the solved move, which is slowed where
    needed (module docstring), and the move must stay on the field.

    Args:
        current_pose_field, target_pose_field: (3,) ``[x_in, y_in, heading_rad]``, |heading| <=
            MAX_HEADING_RAD (module docstring).
        current_vel_field, current_acc_field: (3,) field-frame velocity / acceleration now.
        target_vel_field: (3,) field-frame velocity at the target (rest by default).
        robot: the drive and its limits (the tuned BaseBot by default).
        field: check the robot's footprint against this field's walls and keep-outs; ``None``: none.

    Raises:
        ParameterError: a non-finite or wrongly shaped input, a heading beyond MAX_HEADING_RAD, ``robot``
            not a RobotParams.
        InfeasiblePathError: the current or target pose, or the move, outside the field; ruckig fails
            (e.g. a target velocity outside the box, or a state far beyond the limits), with its
            Result; or no slower move keeps the power and traction limits.
    """
    robot = params_or_default(robot, RobotParams, "robot")
    limits = robot.limits
    start = pose_vector(current_pose_field, "current_pose_field")
    target = pose_vector(target_pose_field, "target_pose_field")
    vel0_f = single_vector(current_vel_field, "current_vel_field")
    acc0_f = single_vector(current_acc_field, "current_acc_field")
    velf_f = single_vector(target_vel_field, "target_vel_field")
    check_on_field(start, "current_pose_field")
    check_on_field(target, "target_pose_field")
    inputs = inputs_text(current_vel_field=vel0_f, current_acc_field=acc0_f, target_vel_field=velf_f)
    dx, dy = float(target[0] - start[0]), float(target[1] - start[1])
    distance = math.hypot(dx, dy)
    if distance > 0.0:
        angle = math.atan2(dy, dx)
    elif math.hypot(vel0_f[0], vel0_f[1]) > 0.0:
        angle = math.atan2(vel0_f[1], vel0_f[0])
    else:
        angle = 0.0
    # (u, n, heading): field vectors in the frame of the move's direction
    vel0, acc0, velf = (np.array([*rotate_float(v[0], v[1], -angle), v[2]]) for v in (vel0_f, acc0_f, velf_f))
    straight = max(abs(vel0[1]), abs(acc0[1]), abs(velf[1])) <= _LINE_TOL
    if straight:
        vel0[1] = acc0[1] = velf[1] = 0.0
    dheading = wrap_angle_float(float(target[2] - start[2]))
    dpos = np.array([distance, 0.0])

    def solve(scale: float) -> RuckigSegment:
        args = (start, vel0, acc0, velf, dpos, dheading, angle, straight)
        segment = _solve_move(*args, False, limits, robot, scale, inputs)
        if straight and segment.axes[0].min_velocity() < -_LINE_TOL:
            segment = _solve_move(*args, True, limits, robot, scale, inputs)
        return segment

    return require_clear(Trajectory([_within_load(solve, robot, "move_to")], robot), field, "the move")


@dataclass(frozen=True)
class MotionState:
    """A measured state of the robot, all field frame.

    Attributes:
        pose_field: (3,) ``[x_in, y_in, heading_rad]``.
        vel_field: (3,) ``[in/s, in/s, rad/s]``.
        acc_field: (3,) ``[in/s^2, in/s^2, rad/s^2]`` (zero if not measured).
    """

    pose_field: np.ndarray
    vel_field: np.ndarray = field(default_factory=lambda: np.zeros(3))
    acc_field: np.ndarray = field(default_factory=lambda: np.zeros(3))


def replan(
    trajectory_or_state: Trajectory | MotionState | TrajectorySample,
    t_s: float | None,
    target_pose_field: np.ndarray,
    *,
    target_vel_field: np.ndarray = (0.0, 0.0, 0.0),
    robot: RobotParams | None = None,
) -> Trajectory:
    """A new move to ``target_pose_field`` from a state in the middle of a motion (online re-plan).

    With a :class:`Trajectory`, the state is its sample at ``t_s`` (pose, velocity, acceleration);
    with a :class:`MotionState` or :class:`TrajectorySample` (a measured state), that state is used
    and ``t_s`` must be ``None``. The result starts exactly at that state (position, velocity and
    acceleration continuous) and is a :func:`move_to` from it; its clock starts at 0.

    Args:
        trajectory_or_state: the trajectory being followed, or a measured state.
        t_s: the time on ``trajectory_or_state`` to re-plan from (s), or ``None`` for a state.
        target_pose_field: (3,) where to go (x_in, y_in, heading_rad).
        target_vel_field: (3,) field velocity to arrive with (at rest by default).
        robot: the drive and its limits; the trajectory's robot, else the tuned BaseBot.

    Raises:
        ParameterError: bad input (``t_s`` missing for a trajectory, given for a state).
        InfeasiblePathError: ruckig fails.
    """
    if isinstance(trajectory_or_state, Trajectory):
        if t_s is None:
            raise ParameterError("t_s must be given when replanning from a Trajectory, got None")
        state = trajectory_or_state.sample(finite_scalar(t_s, "t_s"))
        robot = trajectory_or_state.robot if robot is None else params_or_default(robot, RobotParams, "robot")
    elif isinstance(trajectory_or_state, (MotionState, TrajectorySample)):
        if t_s is not None:
            raise ParameterError(f"t_s must be None when replanning from a measured state, got {t_s!r}")
        state = trajectory_or_state
    else:
        raise ParameterError(
            "trajectory_or_state must be a Trajectory, MotionState or TrajectorySample, "
            f"got {type(trajectory_or_state).__name__}"
        )
    return move_to(
        state.pose_field,
        target_pose_field,
        current_vel_field=state.vel_field,
        current_acc_field=state.acc_field,
        target_vel_field=target_vel_field,
        robot=robot,
    )
