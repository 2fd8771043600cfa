"""The free-path optimizer's seed and initial guess (docs/design.md §12), and how many knots each leg gets.

The seed is a timed fixed path through the same waypoints: by default ``plan_path``'s (``heading`` is
its heading mode), in pieces stopped at every pass-through that asks for a stop; or a trajectory the
caller gives (a routine's toppra leg). Each leg's time is the time the seed takes between the
waypoints, and the seed's poses (headings included) and velocities at the knots start the solve. Where
plan_path cannot plan the waypoints at all (a start velocity its spline cannot follow), straight
rest-to-rest legs stand in. The legs share ``knots`` by their seed times (at least
``MIN_KNOTS_PER_LEG`` each; a warm start keeps its own).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InfeasiblePathError
from ..geometry import turn_offset
from ..params import RobotParams
from .optimal_segment import OptimalSegment
from .passes import pass_met
from .timing import plan_path
from .trajectory import Trajectory

DEFAULT_KNOT_DT_S = 0.06
"""Target knot spacing (s) when ``knots`` is not given: about 50 intervals for a 3 s leg."""
KNOTS_RANGE = (4, 600)
"""Total intervals ``knots`` may ask for."""
MIN_KNOTS_PER_LEG = 4
"""Fewest intervals on one leg."""


def seed_trajectory(waypoints, heading, robot, start_vel, end_vel, specs, tangents) -> tuple[Trajectory, str]:
    """The default seed: plan_path's trajectory on the waypoints (see
    :func:`~basebot_plan.motion.optimal.optimize_path`), and ``""``; where plan_path cannot plan them,
    straight rest-to-rest legs and why plan_path failed."""
    try:
        return _guess_trajectory(waypoints, heading, robot, start_vel, end_vel, specs, tangents), ""
    except InfeasiblePathError as exc:  # e.g. a start velocity the spline cannot follow
        return _straight_guess(waypoints, robot), str(exc)


@dataclass(frozen=True)
class Guess:
    """The seed (plan_path's answer, a given trajectory, or, where plan_path fails, a straight
    rest-to-rest guess with ``failure`` saying why), whether it meets the pass-throughs, and its states
    at the knots of its legs."""

    trajectory: Trajectory
    failure: str
    meets_passes: bool
    leg_times_s: np.ndarray
    leg_knots: tuple[int, ...]
    states: np.ndarray

    @classmethod
    def cut(cls, traj: Trajectory, failure: str, waypoints, specs, total, warm_start) -> Guess:
        """Cut the seed ``traj`` at the waypoints into legs of ``total`` knots in all (see
        :func:`~basebot_plan.motion.optimal.optimize_path`; a warm start's knots per leg when it has as
        many legs), each leg's time the seed's time between its waypoints."""
        pass_t = _pass_times(traj, waypoints)
        at = traj.sample(pass_t[1:-1])
        meets = not failure and all(
            pass_met(spec, at.pose_field[i], at.vel_field[i]) for i, spec in enumerate(specs)
        )
        leg_t = np.diff(pass_t)
        if warm_start is not None and total is None and len(warm_start.planner.leg_knots) == len(leg_t):
            leg_knots = warm_start.planner.leg_knots  # re-planning keeps the problem it warm-starts from
        else:
            if total is None:
                total = int(np.clip(math.ceil(traj.duration / DEFAULT_KNOT_DT_S), *KNOTS_RANGE))
            leg_knots = tuple(int(max(MIN_KNOTS_PER_LEG, round(total * t / traj.duration))) for t in leg_t)
        t_knots = np.concatenate(
            [np.linspace(pass_t[i], pass_t[i + 1], n + 1)[(1 if i else 0) :] for i, n in enumerate(leg_knots)]
        )
        sample = traj.sample(t_knots)
        states = np.hstack([sample.pose_field, sample.vel_field])
        states[:, 2] += turn_offset(states[0, 2], waypoints[0, 2])  # on the start heading's branch
        return cls(traj, failure, meets, leg_t, leg_knots, states)

    @property
    def duration_s(self) -> float:
        """The seed's duration (s); NaN when plan_path could not plan the waypoints."""
        return math.nan if self.failure else self.trajectory.duration


def _pass_times(guess: Trajectory, waypoints: np.ndarray) -> np.ndarray:
    """When the guess passes each waypoint: (N,) times, the first 0 and the last its duration; each the
    nearest approach after the one before, found on a 1 ms grid and then to 1 us around it."""
    t = np.linspace(0.0, guess.duration, max(2, int(guess.duration / 1e-3) + 1))
    xy = guess.sample(t).pose_field[:, :2]
    times = [0.0]
    for w in waypoints[1:-1]:
        later = t > times[-1]
        coarse = t[int(np.argmin(np.where(later, np.linalg.norm(xy - w[:2], axis=1), np.inf)))]
        fine = np.clip(np.linspace(coarse - 1e-3, coarse + 1e-3, 2001), times[-1], guess.duration)
        near = np.linalg.norm(guess.sample(fine).pose_field[:, :2] - w[:2], axis=1)
        times.append(float(fine[int(np.argmin(near))]))
    times.append(guess.duration)
    return np.array(times)


def _guess_trajectory(waypoints, heading, robot, start_vel, end_vel, specs, tangents) -> Trajectory:
    """plan_path on the waypoints, starting and ending along the boundary velocities, in pieces that
    end at rest at every pass-through that asks for a stop (joined with ``then``)."""
    cuts = [0] + [i + 1 for i, spec in enumerate(specs) if spec.stop] + [len(waypoints) - 1]
    modes = heading if isinstance(heading, list | tuple) else None
    pieces = []
    for a, b in zip(cuts[:-1], cuts[1:], strict=True):
        kwargs = {}
        if a == 0 and tangents[0] is not None:
            kwargs["start_tangent_rad"] = tangents[0]
        if b == len(waypoints) - 1 and tangents[1] is not None:
            kwargs["end_tangent_rad"] = tangents[1]
        for side, vel, here in (("start", start_vel, a == 0), ("end", end_vel, b == len(waypoints) - 1)):
            speed = float(np.hypot(vel[0], vel[1]))
            if here and speed > 0.0:
                kwargs[f"{side}_speed_in_per_s"] = speed
                kwargs[f"{side}_tangent_rad"] = math.atan2(vel[1], vel[0])
        mode = heading if modes is None else list(modes[a:b])
        pieces.append(plan_path(waypoints[a : b + 1], heading=mode, robot=robot, **kwargs))
    return pieces[0].then(*pieces[1:]) if len(pieces) > 1 else pieces[0]


def _straight_guess(waypoints: np.ndarray, robot: RobotParams) -> Trajectory:
    """Straight legs between the waypoints, each from rest to rest with x, y and heading on one
    accelerate-then-brake profile (half the drive's limits): a guess where plan_path has none."""
    lim = robot.limits
    accel = 0.5 * min(lim.max_accel_in_per_s2, -lim.min_accel_in_per_s2)
    alpha = 0.5 * lim.max_angular_accel_rad_per_s2
    controls, dts = [], []
    for a, b in zip(waypoints[:-1], waypoints[1:], strict=True):
        delta = b - a
        leg = max(2.0 * math.sqrt(np.hypot(*delta[:2]) / accel), 2.0 * math.sqrt(abs(delta[2]) / alpha), 0.5)
        peak = 4.0 * delta / leg**2
        controls += [peak, -peak]
        dts += [0.5 * leg, 0.5 * leg]
    segment = OptimalSegment.integrate(waypoints[0], np.zeros(3), np.array(dts), np.array(controls))
    return Trajectory([segment], robot)
