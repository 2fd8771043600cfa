"""SimDrive, the plant that the reference's feedforward model identifies, and SimLimelight.

Plant (docs/design.md §6; reference §4.2 eq. 28-30, §4.4 eq. 38, §4.7). Each wheel i (FL, BL, BR, FR)
obeys the feedforward model run backwards::

    k'_A * dv_i/dt = V * p_i - k_S * sign(v_i) - k'_V * v_i        (v in in/s, V in volts)

with k'_V = kV / inPerTick and k'_A = kA / inPerTick (eq. 29-30), powers p_i saturated to [-1, 1], and
static friction: a stopped wheel stays stopped while |V p_i| <= k_S. With the powers constant between
writes this is linear, so it is integrated exactly: with tau = k'_A / k'_V and
v_inf = (V p - k_S sign(v)) / k'_V,

    v(t) = v_inf + (v0 - v_inf) exp(-t / tau),   X(t) = v_inf t + (v0 - v_inf) tau (1 - exp(-t / tau)),

switching to the static-friction branch at the instant a decelerating wheel reaches zero. Wheel speeds map
to the robot twist by forward kinematics (the least-squares inverse of eq. 38); the pose is integrated
by the SE(2) exponential over physics sub-steps of at most ``physics_dt_s`` (1 ms), each with the exact
mean twist of that sub-step. Dead-wheel encoders integrate the robot-frame motion at their offsets
(the model of docs/design.md §3, reference §4.7: d_par = dx / inPerTick + parYTicks d_heading,
d_perp = dy / inPerTick + perpXTicks d_heading),
exactly, and are read rounded to integer ticks.

The state is Python floats, and a wait is stepped without numpy where it can be (a wait's few dozen
numbers cost numpy more in calls than in arithmetic): while no wheel reaches zero, each wheel is one
exponential, so sub-step j's twist is a + b q^j with q = exp(-h / tau) and the wait costs little more
than its sub-steps' exponentials; the sub-step in which a wheel reaches zero is stepped wheel by wheel.

Randomness (encoder noise, IMU noise) comes from one seeded ``numpy.random.Generator``: the same seed and
the same writes give the same run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._checks import (
    MAX_HEADING_RAD,
    finite_array,
    finite_scalar,
    in_range,
    nonnegative_scalar,
    params_or_default,
    positive_scalar,
    single_vector,
)
from ..errors import ParameterError
from ..geometry import compose_exp_float, wrap_angle_float
from ..params import IN_PER_FT, RobotParams, VisionParams
from ..robot.kinematics import MecanumKinematics
from .interface import DriveReading

MIN_PHYSICS_DT_S, MAX_PHYSICS_DT_S = 1e-5, 0.05
"""The pose-integration sub-steps :class:`SimDrive` accepts (s)."""

MAX_WAIT_S = 600.0
"""The longest one :meth:`SimDrive.wait_until` may advance the simulation (s)."""

MAX_START_POSITION_IN = 1e4
"""Largest |x|, |y| of a :class:`SimDrive`'s starting pose (in): a field is 144 in across, so this holds
any field with room (about 250 m), and a pose this size keeps a float resolution (2e-12 in) far below a
dead-wheel tick (0.003 in). The heading is bounded by ``_checks.MAX_HEADING_RAD`` (1000 rad)."""


class SimDrive:
    """A simulated BaseBot drive implementing the :class:`~basebot_plan.drive.interface.Drive` protocol.

    Args:
        true_robot: the robot as it really is (default: the reference's tuned values). Give different
            feedforward or drive values to test the follower against model mismatch.
        initial_pose_field: true starting pose (3,) [in, in, rad], |x|, |y| <= :data:`MAX_START_POSITION_IN`,
            |heading| <= 1000 rad; ``None`` (the default): the robot
            is placed where the first trajectory it follows starts (:meth:`place`, which
            :func:`~basebot_plan.drive.follower.follow` calls), so ``follow(trajectory, SimDrive())`` starts
            on the path.
        battery_volts: resting battery voltage (V); the robot file's ``nominal_battery_volts`` (an
            ASSUMPTION, 12 V) by default.
        battery_sag_volts_per_power: ASSUMPTION model of sag under load: the battery reads
            ``battery_volts - battery_sag_volts_per_power * sum_i |p_i|`` (V per unit of summed power;
            0 = a stiff battery).
        encoder_noise_ticks: standard deviation of white noise added to each dead-wheel reading before
            it is rounded to an integer (ticks); the same for velocity readings (ticks/s).
        imu_noise_rad: standard deviation of white noise on each heading reading (rad) and on each
            heading-rate reading (rad/s).
        imu_drift_rad_per_s: gyro bias: the heading reading drifts by this much per second, and the rate
            reading is offset by it.
        physics_dt_s: longest pose-integration sub-step (s), in [:data:`MIN_PHYSICS_DT_S`,
            :data:`MAX_PHYSICS_DT_S`].
        seed: seed of the noise generator.

    Attributes:
        time_s: the simulation clock (s).
    """

    def __init__(
        self,
        true_robot: RobotParams | None = None,
        *,
        initial_pose_field=None,
        battery_volts: float | None = None,
        battery_sag_volts_per_power: float = 0.0,
        encoder_noise_ticks: float = 0.0,
        imu_noise_rad: float = 0.0,
        imu_drift_rad_per_s: float = 0.0,
        physics_dt_s: float = 0.001,
        seed: int = 0,
    ):
        robot = params_or_default(true_robot, RobotParams, "true_robot")
        if robot.feedforward.ka_volts_per_tick_per_s2 <= 0.0:
            raise ParameterError(
                "true_robot.feedforward.ka_volts_per_tick_per_s2 must be > 0 for a plant with inertia, "
                f"got {robot.feedforward.ka_volts_per_tick_per_s2}"
            )
        self.true_robot = robot
        self._battery_volts = positive_scalar(
            robot.feedforward.nominal_battery_volts if battery_volts is None else battery_volts,
            "battery_volts",
        )
        self._sag = nonnegative_scalar(battery_sag_volts_per_power, "battery_sag_volts_per_power")
        self._enc_noise = nonnegative_scalar(encoder_noise_ticks, "encoder_noise_ticks")
        self._imu_noise = nonnegative_scalar(imu_noise_rad, "imu_noise_rad")
        self._imu_drift = finite_scalar(imu_drift_rad_per_s, "imu_drift_rad_per_s")
        self._physics_dt = in_range(physics_dt_s, "physics_dt_s", MIN_PHYSICS_DT_S, MAX_PHYSICS_DT_S, "s")
        if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
            raise ParameterError(f"seed must be an integer >= 0, got {seed!r}")
        self._rng = np.random.default_rng(seed)

        self._ks = robot.feedforward.ks_volts
        self._kv = robot.kv_volts_per_in_per_s
        self._tau = robot.ka_volts_per_in_per_s2 / self._kv
        kinematics = MecanumKinematics.from_drive(robot.drive)
        twist_from_wheels = kinematics.forward(np.eye(4)).T  # (3, 4), linear map
        in_per_tick = robot.drive.in_per_tick
        # encoder ticks from the robot-frame displacement (dx, dy, dheading): (2, 3)
        ticks_from_twist = np.array(
            [
                [1.0 / in_per_tick, 0.0, robot.odometry.par_y_ticks],
                [0.0, 1.0 / in_per_tick, robot.odometry.perp_x_ticks],
            ]
        )
        # the two maps as rows of Python floats, for the float state (module doc)
        self._twist_rows = tuple(tuple(row) for row in twist_from_wheels.tolist())
        self._ticks_rows = tuple(tuple(row) for row in ticks_from_twist.tolist())

        self.needs_placing = initial_pose_field is None
        pose = (
            np.zeros(3)
            if initial_pose_field is None
            else _start_pose(initial_pose_field, "initial_pose_field")
        )
        self._pose = (float(pose[0]), float(pose[1]), wrap_angle_float(float(pose[2])))
        self._heading_unwrapped = float(pose[2])
        self._wheel_v = (0.0, 0.0, 0.0, 0.0)
        self._wheel_x = (0.0, 0.0, 0.0, 0.0)
        self._encoders = (0.0, 0.0)
        self._powers = (0.0, 0.0, 0.0, 0.0)
        self.time_s = 0.0

    def place(self, pose_field) -> None:
        """Put the robot at ``pose_field`` (3,) before it has moved (a SimDrive made without a pose), within
        the bounds of ``initial_pose_field``."""
        if not self.needs_placing:
            raise ParameterError("place() is for a SimDrive made without initial_pose_field, before it moves")
        pose = _start_pose(pose_field, "pose_field")
        self._pose = (float(pose[0]), float(pose[1]), wrap_angle_float(float(pose[2])))
        self._heading_unwrapped = float(pose[2])
        self.needs_placing = False

    # --- state exposed for logs and tests ---------------------------------------------------------

    @property
    def true_pose_field(self) -> np.ndarray:
        """The true pose (3,) [in, in, rad], heading in [-pi, pi)."""
        return np.array(self._pose)

    @property
    def true_vel_robot(self) -> np.ndarray:
        """The true robot-frame twist (3,) [in/s, in/s, rad/s]."""
        return np.array(_of_wheels(self._twist_rows, self._wheel_v))

    @property
    def wheel_vel_in_per_s(self) -> np.ndarray:
        """True wheel surface speeds (4,) FL, BL, BR, FR (in/s)."""
        return np.array(self._wheel_v)

    @property
    def wheel_position_in(self) -> np.ndarray:
        """True wheel surface positions (4,) FL, BL, BR, FR (in): the integral of
        :attr:`wheel_vel_in_per_s` since the start (what a drive motor's encoder counts)."""
        return np.array(self._wheel_x)

    @property
    def powers(self) -> np.ndarray:
        """The saturated powers (4,) acting now."""
        return np.array(self._powers)

    @property
    def battery_volts(self) -> float:
        """Battery voltage under the present load (V)."""
        p0, p1, p2, p3 = self._powers
        return self._battery_volts - self._sag * (abs(p0) + abs(p1) + abs(p2) + abs(p3))

    # --- the Drive protocol -----------------------------------------------------------------------

    def read(self) -> DriveReading:
        """Sensors now: encoder ticks rounded to integers, IMU heading and rate with noise and drift,
        battery volts."""
        par, perp = self._encoders
        twist = _of_wheels(self._twist_rows, self._wheel_v)
        par_vel, perp_vel = _of_twist(self._ticks_rows, twist)
        heading = self._heading_unwrapped + self._imu_drift * self.time_s
        rate = twist[2] + self._imu_drift
        if self._enc_noise > 0.0:
            noise = self._rng.normal(0.0, self._enc_noise, 4).tolist()
            par, perp = par + noise[0], perp + noise[1]
            par_vel, perp_vel = par_vel + noise[2], perp_vel + noise[3]
        if self._imu_noise > 0.0:
            noise = self._rng.normal(0.0, self._imu_noise, 2).tolist()
            heading += noise[0]
            rate += noise[1]
        return DriveReading(  # positional (the fields in order): a loop's reading, once a loop
            self.time_s,
            round(par),
            round(perp),
            wrap_angle_float(heading),
            rate,
            self.battery_volts,
            float(round(par_vel)),
            float(round(perp_vel)),
        )

    def write(self, powers: np.ndarray) -> None:
        """Set the motor powers (4,) FL, BL, BR, FR; they saturate at +-1 and act until the next write."""
        # the follower's (4,) float array, once per loop, is checked by one sum (NaN and infinities
        # propagate through it); anything else, or a sum that is not finite, gets the full check
        fast = type(powers) is np.ndarray and powers.dtype == np.float64 and powers.shape == (4,)
        values = powers.tolist() if fast else None
        if values is None or not math.isfinite(sum(values)):
            values = single_vector(powers, "powers", size=4).tolist()
        self._powers = [min(1.0, max(-1.0, p)) for p in values]

    def wait_until(self, time_s: float) -> None:
        """Integrate the plant from :attr:`time_s` to ``time_s`` with the powers last written (at most
        :data:`MAX_WAIT_S` ahead per call)."""
        # a finite float (x - x is 0 only then), the follower's once a loop, skips the full check
        finite = type(time_s) is float and time_s - time_s == 0.0
        duration = (time_s if finite else finite_scalar(time_s, "time_s")) - self.time_s
        if not 0.0 <= duration <= MAX_WAIT_S:
            raise ParameterError(
                f"time_s must be within [{self.time_s}, {self.time_s + MAX_WAIT_S}] s (the simulation time "
                f"and at most {MAX_WAIT_S:g} s ahead), got {time_s}"
            )
        if duration > 0.0:
            self.needs_placing = False
            self._advance(duration)

    # --- physics ----------------------------------------------------------------------------------

    def _advance(self, duration_s: float) -> None:
        """Move the plant ``duration_s`` on with the powers constant: the wheels exactly (the closed form
        of :func:`wheel_response`, in its float forms), the pose along ``substeps`` arcs, each that of its
        sub-step's mean twist (the SE(2) exponential) from where the one before it ended.

        The sub-steps before a wheel reaches zero are one exponential per wheel (:meth:`_coast`); the
        sub-step in which one does (about 1 wait in 20 on a routine) is :func:`wheel_step_float`'s, which
        switches that wheel's branch at its instant; then the wheels coast on from where it ended."""
        substeps = max(1, math.ceil(duration_s / self._physics_dt - 1e-9))
        step_s = duration_s / substeps
        battery, ks, kv, tau = self.battery_volts, self._ks, self._kv, self._tau
        volts = [battery * p for p in self._powers]
        left = substeps
        while left:
            v_inf, t_stop = wheel_coast_float(self._wheel_v, volts, ks, kv, tau)
            coasting = left if t_stop >= left * step_s else int(t_stop / step_s)
            if coasting:
                self._coast(v_inf, coasting, step_s)
                left -= coasting
            if left:
                steps = [
                    wheel_step_float(v0, u, step_s, ks, kv, tau)
                    for v0, u in zip(self._wheel_v, volts, strict=True)
                ]
                moved = [dx for _, dx in steps]
                motion = _of_wheels(self._twist_rows, moved)
                self._pose = compose_exp_float(self._pose, motion)
                self._wheel_v = [v for v, _ in steps]
                self._moved([x0 + dx for x0, dx in zip(self._wheel_x, moved, strict=True)], motion)
                left -= 1
        self.time_s += duration_s

    def _coast(self, v_inf: list[float], substeps: int, step_s: float) -> None:
        """``substeps`` sub-steps of ``step_s`` with no wheel reaching zero: each on its exponential
        v_inf + (v0 - v_inf) e^(-t/tau), so sub-step j (from 0) moves it v_inf h + (v0 - v_inf) r_j,
        r_j = tau (1 - q) q^j, q = e^(-h/tau) (the difference of :func:`wheel_response`'s distances at
        the sub-step's ends), and the robot by the twist h F v_inf + r_j F (v0 - v_inf), F the wheels'
        map. Written out wheel by wheel: this runs once a wait, and lists cost more than the sums."""
        tau, pose = self._tau, self._pose
        q, decay = math.exp(-step_s / tau), math.exp(-substeps * step_s / tau)
        v0, v1, v2, v3 = v_inf
        w0, w1, w2, w3 = self._wheel_v
        g0, g1, g2, g3 = w0 - v0, w1 - v1, w2 - v2, w3 - v3  # the gaps v0 - v_inf
        fvx, fvy, fvh = _of_wheels(self._twist_rows, v_inf)
        fgx, fgy, fgh = _of_wheels(self._twist_rows, (g0, g1, g2, g3))
        ax, ay, ah = step_s * fvx, step_s * fvy, step_s * fvh
        r_j = tau * (1.0 - q)
        for _ in range(substeps):
            pose = compose_exp_float(pose, (ax + r_j * fgx, ay + r_j * fgy, ah + r_j * fgh))
            r_j *= q
        self._pose = pose
        self._wheel_v = [v0 + g0 * decay, v1 + g1 * decay, v2 + g2 * decay, v3 + g3 * decay]
        t, lag = substeps * step_s, tau * (1.0 - decay)
        x0, x1, x2, x3 = self._wheel_x
        self._moved(
            [x0 + v0 * t + g0 * lag, x1 + v1 * t + g1 * lag, x2 + v2 * t + g2 * lag, x3 + v3 * t + g3 * lag],
            (t * fvx + lag * fgx, t * fvy + lag * fgy, t * fvh + lag * fgh),
        )

    def _moved(self, wheel_x_in: list[float], motion_robot) -> None:
        """Set the wheel positions (4,) (in) after a move of the robot by ``motion_robot`` (3,) (in, in,
        rad, robot frame), and count that move on the unwrapped heading and the dead-wheel encoders."""
        d_par, d_perp = _of_twist(self._ticks_rows, motion_robot)
        self._encoders = (self._encoders[0] + d_par, self._encoders[1] + d_perp)
        self._heading_unwrapped += motion_robot[2]
        self._wheel_x = wheel_x_in


def _of_wheels(rows: tuple[tuple[float, ...], ...], wheels) -> list[float]:
    """The (3, 4) map ``rows`` applied to four wheel values, on Python floats."""
    w0, w1, w2, w3 = wheels
    return [r0 * w0 + r1 * w1 + r2 * w2 + r3 * w3 for r0, r1, r2, r3 in rows]


def _of_twist(rows: tuple[tuple[float, ...], ...], twist) -> list[float]:
    """The (2, 3) map ``rows`` applied to a robot-frame motion (x, y, heading), on Python floats."""
    x, y, heading = twist
    return [rx * x + ry * y + rh * heading for rx, ry, rh in rows]


def _start_pose(value: object, name: str) -> np.ndarray:
    """One finite pose (3,) within :data:`MAX_START_POSITION_IN` and ``MAX_HEADING_RAD``."""
    pose = single_vector(value, name)
    finite_array(pose[:2], f"{name} x_in, y_in", max_abs=MAX_START_POSITION_IN)
    finite_array(pose[2], f"{name} heading_rad", max_abs=MAX_HEADING_RAD)
    return pose


def wheel_response(
    v0: np.ndarray,
    volts: np.ndarray,
    t: np.ndarray,
    ks_volts: float,
    kv_volts_per_in_per_s: float,
    tau_s: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Exact response of wheels obeying k'_A dv/dt = u - k_S sign(v) - k'_V v, u constant.

    Args:
        v0: wheel speeds at t = 0 (4,) or (n,) (in/s).
        volts: applied volts u = V * p per wheel, same shape as ``v0``.
        t: increasing times from 0 (m,) (s).
        ks_volts, kv_volts_per_in_per_s: k_S (V) and k'_V (V per in/s).
        tau_s: tau = k'_A / k'_V (s), > 0.

    Returns:
        ``(v_end, x)``: the speeds at ``t[-1]`` (n,) and the distances travelled since t = 0 at every
        time (m, n) (in). A moving wheel whose drive cannot hold its direction decelerates to zero at
        t0 = tau ln((v0 - v_inf) / -v_inf), then restarts the other way only if |u| > k_S.
    """
    s0 = np.sign(v0)
    start = np.where(np.abs(volts) > ks_volts, np.sign(volts), 0.0)
    at_rest = s0 == 0.0
    s0 = np.where(at_rest, start, s0)
    v_inf1 = (volts - ks_volts * s0) / kv_volts_per_in_per_s
    v_inf1[s0 == 0.0] = 0.0
    tt = t[:, None]
    reverses = (~at_rest) & (v_inf1 * s0 < 0.0)
    if not reverses.any():
        decay = np.exp(-tt / tau_s)
        x = v_inf1 * tt + (v0 - v_inf1) * tau_s * (1.0 - decay)
        return v_inf1 + (v0 - v_inf1) * decay[-1], x
    ratio = np.where(reverses, (v0 - v_inf1) / np.where(reverses, -v_inf1, 1.0), 1.0)
    t0 = np.where(reverses, tau_s * np.log(ratio), np.inf)
    v_inf2 = np.where(start == 0.0, 0.0, (volts - ks_volts * start) / kv_volts_per_in_per_s)
    t1 = np.minimum(tt, t0)
    decay1 = np.exp(-t1 / tau_s)
    x = v_inf1 * t1 + (v0 - v_inf1) * tau_s * (1.0 - decay1)
    t2 = np.maximum(tt - t0, 0.0)
    decay2 = np.exp(-t2 / tau_s)
    x = x + v_inf2 * (t2 - tau_s * (1.0 - decay2))
    v_end = np.where(t[-1] < t0, v_inf1 + (v0 - v_inf1) * decay1[-1], v_inf2 * (1.0 - decay2[-1]))
    return v_end, x


def wheel_coast_float(
    v0: list[float], volts: list[float], ks_volts: float, kv_volts_per_in_per_s: float, tau_s: float
) -> tuple[list[float], float]:
    """:func:`wheel_response`'s first branch for wheels on Python floats: ``(v_inf, t_stop)``.

    Each wheel's speed is v(t) = v_inf + (v0 - v_inf) exp(-t / tau) (in/s, one ``v_inf`` per wheel) until
    ``t_stop`` (s), the first instant a wheel whose drive cannot hold its direction reaches zero (``inf``
    if none does; :func:`wheel_step_float` goes past it). Arguments as :func:`wheel_response`'s, as
    lists; a property test keeps the two equal.
    """
    v_inf, t_stop = [], math.inf
    for v, u in zip(v0, volts, strict=True):
        if v != 0.0:
            direction = 1.0 if v > 0.0 else -1.0
        elif abs(u) > ks_volts:
            direction = 1.0 if u > 0.0 else -1.0
        else:
            v_inf.append(0.0)  # held by static friction
            continue
        speed = (u - ks_volts * direction) / kv_volts_per_in_per_s
        v_inf.append(speed)
        if v != 0.0 and speed * direction < 0.0:
            t_stop = min(t_stop, tau_s * math.log((v - speed) / -speed))
    return v_inf, t_stop


def wheel_step_float(
    v0: float, volts: float, t_s: float, ks_volts: float, kv_volts_per_in_per_s: float, tau_s: float
) -> tuple[float, float]:
    """:func:`wheel_response` of one wheel at one time ``t_s`` (s) on Python floats: ``(v_end, x)``, its
    speed (in/s) and distance (in) then, through the instant it reaches zero if it does. Arguments as
    :func:`wheel_response`'s; a property test keeps the two equal."""
    model = (ks_volts, kv_volts_per_in_per_s, tau_s)
    (v_inf,), t_stop = wheel_coast_float([v0], [volts], *model)
    if t_s <= t_stop:
        decay = math.exp(-t_s / tau_s)
        return v_inf + (v0 - v_inf) * decay, v_inf * t_s + (v0 - v_inf) * tau_s * (1.0 - decay)
    stopped = v_inf * t_stop + (v0 - v_inf) * tau_s * (1.0 - math.exp(-t_stop / tau_s))
    # from rest: the other way if the drive breaks static friction, else held
    (restart,), _ = wheel_coast_float([0.0], [volts], *model)
    rest = t_s - t_stop
    decay = math.exp(-rest / tau_s)
    return restart * (1.0 - decay), stopped + restart * (rest - tau_s * (1.0 - decay))


@dataclass(frozen=True)
class LimelightReading:
    """What the Limelight reports (reference §2.1).

    Attributes:
        has_target: whether the goal is inside the field of view.
        tx_deg: horizontal offset of the target from the crosshair (deg, positive = target to the right);
            0 without a target.
        ty_deg: vertical offset (deg, positive = up); 0 without a target.
        ta_percent: target area (% of the image); 0 without a target.
        distance_in: true horizontal distance camera -> goal (in), for tests and logs.
    """

    has_target: bool
    tx_deg: float
    ty_deg: float
    ta_percent: float
    distance_in: float


class SimLimelight:
    """A Limelight looking forward from the robot's centre at a goal point (reference §2.1).

    tx = -(bearing of the goal in the robot frame) in degrees (Limelight convention: positive to the
    right, while the robot frame's angles are CCW positive); ty = atan2(goal height - camera height,
    distance) - camera pitch; ta = ``ta_scale_percent_ft2 / d_ft**2`` (eq. 20's ta ~ 1/d^2).
    No target outside |tx| <= tx_max (27.25 deg, ``VisionParams.tx_max_deg``) or |ty| <= ``ty_max_deg``.

    Args:
        goal_xy_field: goal point (2,) in the field frame (in).
        goal_height_in: height of the target above the floor (in).
        camera_height_in: ASSUMPTION: lens height above the floor (10 in).
        camera_pitch_deg: ASSUMPTION: camera tilt above horizontal (20 deg).
        ty_max_deg: ASSUMPTION: half the vertical field of view (20.5 deg, a Limelight with the
            reference's 27.25 deg horizontal half-FOV).
        ta_scale_percent_ft2: ASSUMPTION: ta at 1 ft (36 %, so ta = 1 % at 6 ft).
        vision: the tuned vision values (for ``tx_max_deg``).
    """

    def __init__(
        self,
        goal_xy_field,
        *,
        goal_height_in: float = 38.75,
        camera_height_in: float = 10.0,
        camera_pitch_deg: float = 20.0,
        ty_max_deg: float = 20.5,
        ta_scale_percent_ft2: float = 36.0,
        vision: VisionParams | None = None,
    ):
        goal = finite_array(goal_xy_field, "goal_xy_field", last_dim=2)
        if goal.shape != (2,):
            raise ParameterError(f"goal_xy_field must have shape (2,), got {goal.shape}")
        self.goal_xy_field = goal
        self.goal_height_in = finite_scalar(goal_height_in, "goal_height_in")
        self.camera_height_in = finite_scalar(camera_height_in, "camera_height_in")
        self.camera_pitch_deg = finite_scalar(camera_pitch_deg, "camera_pitch_deg")
        self.ty_max_deg = positive_scalar(ty_max_deg, "ty_max_deg")
        self.ta_scale_percent_ft2 = positive_scalar(ta_scale_percent_ft2, "ta_scale_percent_ft2")
        self.tx_max_deg = (vision or VisionParams()).tx_max_deg

    def observe(self, pose_field) -> LimelightReading:
        """The Limelight's reading from the robot at ``pose_field`` (3,)."""
        x, y, heading = single_vector(pose_field, "pose_field").tolist()
        dx, dy = self.goal_xy_field[0] - x, self.goal_xy_field[1] - y
        distance = math.hypot(dx, dy)
        bearing = wrap_angle_float(math.atan2(dy, dx) - heading)
        tx = -math.degrees(bearing)
        ty = math.degrees(math.atan2(self.goal_height_in - self.camera_height_in, distance))
        ty -= self.camera_pitch_deg
        if abs(tx) > self.tx_max_deg or abs(ty) > self.ty_max_deg or distance == 0.0:
            return LimelightReading(False, 0.0, 0.0, 0.0, distance)
        ta = min(100.0, self.ta_scale_percent_ft2 / (distance / IN_PER_FT) ** 2)
        return LimelightReading(True, tx, ty, ta, distance)

    def read(self, drive: SimDrive) -> LimelightReading:
        """The reading from ``drive``'s true pose."""
        return self.observe(drive.true_pose_field)
