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
from ..geometry import compose_exp_chain, wrap_angle, wrap_angle_float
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
        self._twist_from_wheels = kinematics.forward(np.eye(4)).T  # (3, 4), linear map
        in_per_tick = robot.drive.in_per_tick
        # encoder ticks from the robot-frame displacement (dx, dy, dheading): (2, 3)
        self._ticks_from_twist = np.array(
            [
                [1.0 / in_per_tick, 0.0, robot.odometry.par_y_ticks],
                [0.0, 1.0 / in_per_tick, robot.odometry.perp_x_ticks],
            ]
        )

        self.needs_placing = initial_pose_field is None
        pose = (
            np.zeros(3)
            if initial_pose_field is None
            else _start_pose(initial_pose_field, "initial_pose_field")
        )
        self._pose = pose.copy()
        self._pose[2] = wrap_angle(pose[2])
        self._heading_unwrapped = float(pose[2])
        self._wheel_v = np.zeros(4)
        self._wheel_x = np.zeros(4)
        self._encoders = np.zeros(2)
        self._powers = np.zeros(4)
        self.time_s = 0.0

    def place(self, pose_field) -> None:
        """Put the robot at ``pose_field`` (3,) before it has moved (a SimDrive made without a pose), within
        the bounds of ``initial_pose_field``."""
        if not self.needs_placing:
            raise ParameterError("place() is for a SimDrive made without initial_pose_field, before it moves")
        pose = _start_pose(pose_field, "pose_field")
        self._pose = np.array([pose[0], pose[1], wrap_angle_float(float(pose[2]))])
        self._heading_unwrapped = float(pose[2])
        self.needs_placing = False

    # --- state exposed for logs and tests ---------------------------------------------------------

    @property
    def true_pose_field(self) -> np.ndarray:
        """The true pose (3,) [in, in, rad], heading in [-pi, pi)."""
        return self._pose.copy()

    @property
    def true_vel_robot(self) -> np.ndarray:
        """The true robot-frame twist (3,) [in/s, in/s, rad/s]."""
        return self._twist_from_wheels @ self._wheel_v

    @property
    def wheel_vel_in_per_s(self) -> np.ndarray:
        """True wheel surface speeds (4,) FL, BL, BR, FR (in/s)."""
        return self._wheel_v.copy()

    @property
    def wheel_position_in(self) -> np.ndarray:
        """True wheel surface positions (4,) FL, BL, BR, FR (in): the integral of
        :attr:`wheel_vel_in_per_s` since the start (what a drive motor's encoder counts)."""
        return self._wheel_x.copy()

    @property
    def powers(self) -> np.ndarray:
        """The saturated powers (4,) acting now."""
        return self._powers.copy()

    @property
    def battery_volts(self) -> float:
        """Battery voltage under the present load (V)."""
        return self._battery_volts - self._sag * float(np.abs(self._powers).sum())

    # --- the Drive protocol -----------------------------------------------------------------------

    def read(self) -> DriveReading:
        """Sensors now: encoder ticks rounded to integers, IMU heading and rate with noise and drift,
        battery volts."""
        ticks = self._encoders
        vel = self._ticks_from_twist @ self.true_vel_robot
        omega = float(self._twist_from_wheels[2] @ self._wheel_v)
        drift = self._imu_drift * self.time_s
        heading = self._heading_unwrapped + drift
        rate = omega + self._imu_drift
        if self._enc_noise > 0.0:
            noise = self._rng.normal(0.0, self._enc_noise, 4)
            ticks = ticks + noise[:2]
            vel = vel + noise[2:]
        if self._imu_noise > 0.0:
            noise = self._rng.normal(0.0, self._imu_noise, 2)
            heading += noise[0]
            rate += noise[1]
        return DriveReading(
            time_s=self.time_s,
            par_ticks=round(float(ticks[0])),
            perp_ticks=round(float(ticks[1])),
            heading_rad=wrap_angle_float(heading),
            heading_rate_rad_per_s=rate,
            battery_volts=self.battery_volts,
            par_vel_ticks_per_s=float(round(vel[0])),
            perp_vel_ticks_per_s=float(round(vel[1])),
        )

    def write(self, powers: np.ndarray) -> None:
        """Set the motor powers (4,) FL, BL, BR, FR; they saturate at +-1 and act until the next write."""
        self._powers = np.clip(single_vector(powers, "powers", size=4), -1.0, 1.0)

    def wait_until(self, time_s: float) -> None:
        """Integrate the plant from :attr:`time_s` to ``time_s`` with the powers last written (at most
        :data:`MAX_WAIT_S` ahead per call)."""
        duration = finite_scalar(time_s, "time_s") - self.time_s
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
        substeps = max(1, math.ceil(duration_s / self._physics_dt - 1e-9))
        t = np.arange(substeps + 1) * (duration_s / substeps)
        v_end, x = wheel_response(
            self._wheel_v, self.battery_volts * self._powers, t, self._ks, self._kv, self._tau
        )
        # cumulative robot-frame motion (substeps + 1, 3); each sub-step moves along the arc of its
        # mean twist (the SE(2) exponential), from where the one before it ended
        motion = x @ self._twist_from_wheels.T
        total = motion[-1]
        self._pose = compose_exp_chain(self._pose, np.diff(motion, axis=0))
        self._heading_unwrapped += float(total[2])
        self._encoders = self._encoders + self._ticks_from_twist @ total
        self._wheel_x = self._wheel_x + x[-1]
        self._wheel_v = v_end
        self.time_s += duration_s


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
