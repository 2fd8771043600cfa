"""How the team's own library times its drives, so that what it would ask of the robot can be checked
(docs/import.md, "The library's limits").

RoadRunner 1.0 (``Profiles.kt``): a displacement profile at most 0.25 in a step, the path speed at each
step at most the velocity constraint (by default the least of ``maxWheelVel`` over the fastest wheel of
the mecanum kinematics at unit path speed and ``maxAngVel`` over |heading'|; a call's override replaces
it, ``MinVelConstraint`` takes the least), then forward at ``maxProfileAccel`` and backward at
``minProfileAccel`` from rest to rest. It bounds no angular acceleration along a path and no motor
voltage, which is what the check finds it asking for. A turn is its trapezoid at ``maxAngVel`` and
``maxAngAccel`` (here the robot's ruckig turn within the same limits).

Pedro Pathing (ASSUMPTION, a model: Pedro has no time profile): it drives at ``maxPower`` of full power,
so the path speed is at most the full-power speed in the robot's direction of travel (an ellipse through
``xVelocity`` forward and ``yVelocity`` sideways, each times ``maxPower``; the robot file's top speed
(P - kS) / kV' where the file gives none), accelerating as the motors do at that power ((maxPower V - kS
- kV' v) / kA', at most the traction limit mu g: the tyres slip beyond it) and braking at its zero-power
deceleration (``forwardZeroPowerAcceleration``; the robot file's ``min_accel_in_per_s2`` where the file
gives none). It bounds no turn rate.

Both are written as toppra-style profiles on a grid of the path, x = s_dot^2 linear between grid points,
so a :class:`~basebot_plan.motion.timing.PathSegment` samples them.
"""

from __future__ import annotations

import math

import numpy as np

from ...motion.timing import PathSegment
from ...params import RobotParams
from ...robot.kinematics import MecanumKinematics
from .model import Drive, TeamAuto

RESOLUTION_IN = 0.25
"""RoadRunner's ``dispResolution``: the largest profile step (in)."""


def library_segment(drive: Drive, auto: TeamAuto, robot: RobotParams) -> PathSegment:
    """The drive as the team's library would time it (module docstring), on ``robot``'s values."""
    path = drive.path
    n = max(8, int(math.ceil(path.length_in / RESOLUTION_IN)))
    grid = np.unique(np.concatenate([np.linspace(0.0, path.length_in, n + 1), path.knots_s]))
    jet = path.jet(grid)
    which = np.clip(np.searchsorted(path.knots_s, grid, side="right") - 1, 0, len(path.pieces) - 1)
    heading = jet.q[:, 2]
    c, s = np.cos(heading), np.sin(heading)
    vx = c * jet.dq[:, 0] + s * jet.dq[:, 1]  # robot-frame velocity per unit path speed
    vy = -s * jet.dq[:, 0] + c * jet.dq[:, 1]
    if auto.library == "roadrunner":
        v_max, a_up, a_down = _roadrunner_limits(drive, robot, which, vx, vy, jet.dq[:, 2])
    else:
        v_max, a_up, a_down = _pedro_limits(auto, robot, vx, vy)
    x = np.minimum(v_max, 1e6) ** 2
    ds = np.diff(grid)
    fwd = np.zeros_like(x)
    for k in range(len(grid) - 1):
        up = a_up(math.sqrt(fwd[k])) if callable(a_up) else a_up[k]
        fwd[k + 1] = min(x[k + 1], fwd[k] + 2.0 * max(up, 0.0) * ds[k])
    back = np.zeros_like(x)
    for k in range(len(grid) - 2, -1, -1):
        back[k] = min(fwd[k], back[k + 1] + 2.0 * a_down[k] * ds[k])
    back[-1] = 0.0
    return PathSegment(path, grid, np.sqrt(back))


def _roadrunner_limits(drive: Drive, robot: RobotParams, which, vx, vy, h_s):
    limits = robot.limits
    kinematics = MecanumKinematics.from_drive(robot.drive)
    wheels = np.abs(kinematics.inverse(np.column_stack([vx, vy, h_s]))).max(axis=1)
    default = np.minimum(
        limits.max_wheel_speed_in_per_s / np.maximum(wheels, 1e-12),
        limits.max_angular_speed_rad_per_s / np.maximum(np.abs(h_s), 1e-12),
    )
    v_max = default.copy()
    a_up = np.full(len(which), limits.max_accel_in_per_s2)
    a_down = np.full(len(which), -limits.min_accel_in_per_s2)
    for k, (vel, accel) in enumerate(zip(drive.vel_limits, drive.accel_limits, strict=True)):
        here = which == k
        if vel is not None:
            caps = [default[here]] if vel.default else [np.full(here.sum(), np.inf)]
            if vel.translational_in_per_s is not None:
                caps.append(np.full(here.sum(), vel.translational_in_per_s))
            if vel.angular_rad_per_s is not None:
                caps.append(vel.angular_rad_per_s / np.maximum(np.abs(h_s[here]), 1e-12))
            v_max[here] = np.minimum.reduce(caps)
        if accel is not None:
            if accel.max_in_per_s2 is not None:
                a_up[here] = accel.max_in_per_s2
            if accel.min_in_per_s2 is not None:
                a_down[here] = -accel.min_in_per_s2
    return v_max, a_up, a_down


def pedro_settings(auto: TeamAuto, robot: RobotParams) -> dict[str, float]:
    """Pedro's settings the model uses: the file's, else the robot file's equivalents (module docstring)."""
    found = {limit.name: limit.value for limit in auto.limits}
    power = found.get("maxPower", 1.0)
    volts = robot.feedforward.nominal_battery_volts
    top = (volts - robot.feedforward.ks_volts) / robot.kv_volts_per_in_per_s
    return {
        "maxPower": power,
        "xVelocity": found.get("xVelocity", top),
        "yVelocity": found.get("yVelocity", top / robot.drive.lateral_multiplier),
        "forwardZeroPowerAcceleration": found.get(
            "forwardZeroPowerAcceleration", robot.limits.min_accel_in_per_s2
        ),
    }


def _pedro_limits(auto: TeamAuto, robot: RobotParams, vx, vy):
    settings = pedro_settings(auto, robot)
    power = settings["maxPower"]
    fx, fy = power * settings["xVelocity"], power * settings["yVelocity"]
    v_max = 1.0 / np.maximum(np.hypot(vx / fx, vy / fy), 1e-12)
    volts = power * robot.feedforward.nominal_battery_volts
    ks, kv, ka = robot.feedforward.ks_volts, robot.kv_volts_per_in_per_s, robot.ka_volts_per_in_per_s2

    traction = robot.max_traction_accel_in_per_s2

    def a_up(v: float) -> float:
        return min(traction, (volts - ks - kv * v) / ka)

    a_down = np.full(len(vx), abs(settings["forwardZeroPowerAcceleration"]))
    return v_max, a_up, a_down
