"""Two-dead-wheel + IMU localizer (reference §4.7; docs/design.md §3).

One parallel wheel (reads robot-x motion) and one perpendicular wheel (reads robot-y motion); heading
comes from the IMU alone. Per update, with tick deltas d_par, d_perp and the wrapped IMU delta
d_heading::

    dx = inPerTick * (d_par  - parYTicks  * d_heading)
    dy = inPerTick * (d_perp - perpXTicks * d_heading)
    pose_field <- pose_field * exp((dx, dy, d_heading))

parYTicks and perpXTicks are the tuner's fitted slopes: a parallel wheel at left-positive y_par reads
(vx - omega * y_par) / inPerTick ticks/s, so parYTicks = -y_par / inPerTick; a perpendicular wheel at
forward-positive x_perp reads (vy + omega * x_perp) / inPerTick, so perpXTicks = x_perp / inPerTick.
The same formula with encoder velocities (ticks/s) and the heading rate (rad/s) gives the robot-frame
velocity, exactly as RoadRunner's TwoDeadWheelLocalizer.
"""

from __future__ import annotations

import math

import numpy as np

from .._checks import finite_scalar, params_or_default, single_vector
from ..errors import ParameterError
from ..geometry import compose_exp_float, wrap_angle_float
from ..params import RobotParams


class TwoDeadWheelLocalizer:
    """Dead-reckoning pose from two dead-wheel encoders and an IMU yaw, one call per control loop.

    The first :meth:`update` only latches the readings (as RoadRunner does): the pose stays at
    ``initial_pose_field`` and the IMU yaw read then counts as that pose's heading.

    Velocity estimate ``vel_robot`` (3,), robot frame (in/s, in/s, rad/s), from each update:

    - with ``par_vel_ticks_per_s``, ``perp_vel_ticks_per_s`` and ``heading_rate_rad_per_s`` (all three
      or none): the localizer formula applied to the velocities;
    - else with ``time_s`` on this and the previous update: this update's twist / (time elapsed), the
      constant velocity that moves the robot along this step's arc;
    - else unknown: NaN. Before the second update (nothing to difference yet) it is zero, the robot
      being assumed at rest when the readings are latched.

    Args:
        robot: drive (inPerTick) and odometry (parYTicks, perpXTicks) parameters; tuned BaseBot if None.
        initial_pose_field: (3,) starting pose (in, in, rad), field frame.
    """

    def __init__(
        self, robot: RobotParams | None = None, initial_pose_field: np.ndarray = (0.0, 0.0, 0.0)
    ) -> None:
        robot = params_or_default(robot, RobotParams, "robot")
        self._in_per_tick = robot.drive.in_per_tick
        self._par_y_ticks = robot.odometry.par_y_ticks
        self._perp_x_ticks = robot.odometry.perp_x_ticks
        self._set_pose(initial_pose_field, "initial_pose_field")
        self._last: tuple[float, float, float] | None = None
        self._last_time_s: float | None = None

    def reset(self, pose_field: np.ndarray) -> None:
        """Set the pose (3,) and zero the velocity; the latched readings are kept, so motion since the
        last update still counts."""
        self._set_pose(pose_field, "pose_field")

    def _set_pose(self, pose_field: np.ndarray, name: str) -> None:
        pose = single_vector(pose_field, name)
        self._pose = (float(pose[0]), float(pose[1]), wrap_angle_float(float(pose[2])))
        self._vel = (0.0, 0.0, 0.0)

    @property
    def pose_field(self) -> np.ndarray:
        """(3,) current pose (in, in, rad), field frame, heading in [-pi, pi)."""
        return np.array(self._pose)

    @property
    def vel_robot(self) -> np.ndarray:
        """(3,) velocity estimate (in/s, in/s, rad/s), robot frame; NaN when it cannot be estimated."""
        return np.array(self._vel)

    def twist(self, d_par: float, d_perp: float, d_heading: float) -> tuple[float, float, float]:
        """The robot-frame motion (dx_in, dy_in, dheading) of wheel changes (ticks) and a heading change
        (rad), the module's dx, dy; with rates (ticks/s, rad/s) it is the robot-frame velocity."""
        return (
            self._in_per_tick * (d_par - self._par_y_ticks * d_heading),
            self._in_per_tick * (d_perp - self._perp_x_ticks * d_heading),
            d_heading,
        )

    def update(
        self,
        par_ticks: float,
        perp_ticks: float,
        heading_rad: float,
        *,
        par_vel_ticks_per_s: float | None = None,
        perp_vel_ticks_per_s: float | None = None,
        heading_rate_rad_per_s: float | None = None,
        time_s: float | None = None,
    ) -> np.ndarray:
        """Advance by one loop's readings and return the new pose (3,) (in, in, rad), field frame.

        Args:
            par_ticks, perp_ticks: encoder positions (ticks), parallel and perpendicular wheel.
            heading_rad: IMU yaw (rad), any range; its change is wrapped to [-pi, pi).
            par_vel_ticks_per_s, perp_vel_ticks_per_s, heading_rate_rad_per_s: encoder velocities and
                IMU yaw rate, all three or none.
            time_s: time of these readings (s), strictly increasing; used for the velocity estimate only
                when the encoder velocities are not given.
        """
        reading = (
            finite_scalar(par_ticks, "par_ticks"),
            finite_scalar(perp_ticks, "perp_ticks"),
            finite_scalar(heading_rad, "heading_rad"),
        )
        rates = self._rates(par_vel_ticks_per_s, perp_vel_ticks_per_s, heading_rate_rad_per_s)
        now = None if time_s is None else finite_scalar(time_s, "time_s")
        return np.array(self.step(*reading, rates, now)[0])

    def step(
        self,
        par_ticks: float,
        perp_ticks: float,
        heading_rad: float,
        rates: tuple[float, float, float] | None,
        time_s: float | None,
    ) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """:meth:`update` for one control loop, on Python floats and unchecked (the caller has checked the
        reading: the follower's :class:`~basebot_plan.drive.monitor.ReadingMonitor`).

        ``rates`` is ``(par_vel_ticks_per_s, perp_vel_ticks_per_s, heading_rate_rad_per_s)`` or ``None``;
        the other arguments are :meth:`update`'s. Returns ``(pose_field, vel_robot)``, the new pose and
        velocity estimate as three floats each (numpy's per-call cost on 3-vectors would dominate a loop
        that must run far faster than real time). :meth:`update` calls it, so the two are one method.
        """
        if time_s is not None and self._last_time_s is not None and time_s <= self._last_time_s:
            raise ParameterError(
                f"time_s must increase between updates (previous {self._last_time_s}), got {time_s}"
            )
        reading = (par_ticks, perp_ticks, heading_rad)
        if self._last is None:
            self._last, self._last_time_s = reading, time_s
            if rates is not None:
                self._vel = self.twist(*rates)
            return self._pose, self._vel
        d_heading = wrap_angle_float(heading_rad - self._last[2])
        twist = self.twist(par_ticks - self._last[0], perp_ticks - self._last[1], d_heading)
        self._pose = compose_exp_float(self._pose, twist)
        if rates is not None:
            self._vel = self.twist(*rates)
        elif time_s is not None and self._last_time_s is not None:
            elapsed = time_s - self._last_time_s
            self._vel = (twist[0] / elapsed, twist[1] / elapsed, twist[2] / elapsed)
        else:
            self._vel = (math.nan, math.nan, math.nan)
        self._last, self._last_time_s = reading, time_s
        return self._pose, self._vel

    @staticmethod
    def _rates(
        par: float | None, perp: float | None, heading: float | None
    ) -> tuple[float, float, float] | None:
        given = {"par_vel_ticks_per_s": par, "perp_vel_ticks_per_s": perp, "heading_rate_rad_per_s": heading}
        missing = [name for name, value in given.items() if value is None]
        if len(missing) == 3:
            return None
        if missing:
            raise ParameterError(
                f"{', '.join(missing)} must be given together with the other encoder velocities, got None"
            )
        return tuple(finite_scalar(value, name) for name, value in given.items())  # type: ignore[return-value]
