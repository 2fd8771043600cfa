"""Moving parts joined at speed: one path through them, timed at once, cut into a piece per part
(docs/design.md §10).

A routine's consecutive moving parts (the drive to a spike row, the pass through it, the drive out of it
to the shot) form a :class:`Chain`: one path through all their waypoints
(:func:`~basebot_plan.motion.paths.make_path`, a heading mode per segment and, where a part asks for one,
a fixed direction of travel at a waypoint), timed by toppra from rest at its start to rest at its end
with each part's speed caps over its own stretch of s (:func:`time_chain`). Its trajectory is then cut
at the parts' ends, one piece per part (:func:`chain_pieces`). The pieces either side of a cut share the
path and toppra's profile there, so position, heading, velocity and angular velocity are continuous at
every join, and the pieces take exactly the chain's time: between grid points toppra's path
acceleration u is constant, x = s_dot^2 is linear in s, and a cut at s_c with x_c interpolated splits
the interval's time (s_dot_{k+1} - s_dot_k) / u into (s_dot_c - s_dot_k) / u + (s_dot_{k+1} - s_dot_c) / u.

Where the chain arrives along a fixed direction (a row's exit, driven toward the wall) and the next target
lies behind it, a plain spline on from there overshoots toward the wall before it turns (the spline has
zero curvature at a given tangent). :func:`turn_outs` gives the alternatives the planner also times: one
waypoint :data:`TURN_OUT_IN` on from the joint, turned :data:`TURN_OUT_SHARE` of the way toward the
target, with its direction of travel aimed at the target. Of 25 such points (2-6 in, 0.3-0.75 of the
turn) on the red goal-side routines' three exits, these four came within 0.02 s of the best.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..geometry import wrap_angle_float
from ..motion.constraints import PathConstraint, SpeedCap
from ..motion.paths import HeadingMode, Linear, Spline, make_path
from ..motion.timing import PathSegment, time_path
from ..motion.trajectory import Trajectory
from ..params import RobotParams

TURN_OUT_IN = (4.0, 6.0)
"""How far on from a joint with a fixed direction of travel (a row's exit) a turn-out point lies (in)."""
TURN_OUT_SHARE = (0.6, 0.75)
"""How much of the turn toward the next target the bearing of a turn-out point takes."""
TURN_OUT_MIN_RAD = math.radians(30.0)
"""A smaller turn toward the next target than this needs no turn-out point (rad)."""

_CUT_TOL_IN = 1e-9


@dataclass(eq=False)
class Part:
    """A leg part before the routine's clock: its action's index, what it is (``"drive"``, ``"intake"``,
    ...), its speed cap and, once its chain has ended, the trajectory piece that drives it."""

    index: int
    what: str
    cap: float | None = None
    trajectory: Trajectory | None = None


@dataclass(frozen=True, eq=False)
class Stretch:
    """A moving part as its chain's path takes it.

    Attributes:
        part: the part it drives (its cap holds over all of the stretch).
        targets: the waypoints (3,) after its start, in order.
        modes: a heading mode per target (the segment that ends there).
        tangents: the direction of travel at each target (rad), ``None`` where the spline chooses.
        start_tangent: the direction of travel at its start, where it starts a chain or the chain before
            leaves it to the spline.
        slow_end: ``(length_in, speed_in_per_s)``, a cap over its last inches, or ``None``.
    """

    part: Part
    targets: tuple[np.ndarray, ...]
    modes: tuple[HeadingMode, ...]
    tangents: tuple[float | None, ...]
    start_tangent: float | None = None
    slow_end: tuple[float, float] | None = None

    def running_on(self) -> Stretch:
        """The stretch run on from a moving chain: linear headings become a spline, which takes the
        heading rate the chain has at the joint (a linear one would jump there, a break that stops the
        robot)."""
        if not any(isinstance(m, Linear) for m in self.modes):
            return self
        modes = tuple(Spline() if isinstance(m, Linear) else m for m in self.modes)
        return dataclasses.replace(self, modes=modes)

    def through(self, pose: np.ndarray, tangent: float | None) -> Stretch:
        """The stretch through one more waypoint first (a via or turn-out point), with that direction."""
        return dataclasses.replace(
            self,
            targets=(pose, *self.targets),
            modes=(self.modes[0], *self.modes),
            tangents=(tangent, *self.tangents),
        )

    def straight(self) -> Stretch:
        """The stretch with every direction of travel left to the spline."""
        return dataclasses.replace(self, tangents=(None,) * len(self.tangents), start_tangent=None)


@dataclass(eq=False)
class Chain:
    """Stretches driven as one path from rest at ``start`` to rest at the end.

    Attributes:
        start: (3,) the pose it starts from, at rest.
        stretches: its stretches, in order.
        trajectory: all of it, timed.
        bounds_s: s at its start and at each stretch's end (toppra chains).
        free: one free path (:func:`~basebot_plan.motion.optimal.optimize_path`): nothing runs on into
            or out of it.
        fallback: a free path's leg timed by toppra (the chain to run on from instead), or ``None``.
        free_note: where a free path's note is (the action's notes, the note), to change it when the
            fallback runs on instead.
    """

    start: np.ndarray
    stretches: list[Stretch]
    trajectory: Trajectory
    bounds_s: tuple[float, ...] = ()
    free: bool = False
    fallback: Chain | None = None
    free_note: tuple[list[str], str] | None = None

    @property
    def end_tangent(self) -> float | None:
        """The fixed direction of travel at its end (rad), or ``None`` (the spline's)."""
        return self.stretches[-1].tangents[-1]

    def speed_at(self, s: float) -> float:
        """The planned translational speed (in/s) where the path is at ``s`` (0 where no piece times it)."""
        for seg in self.trajectory.segments:
            if isinstance(seg, PathSegment) and seg.s_grid_in[0] <= s <= seg.s_grid_in[-1]:
                sd = math.sqrt(float(np.interp(s, seg.s_grid_in, seg.sd_grid**2)))
                return sd * float(np.hypot(*seg.path.deriv(np.array([s]), 1)[0, :2]))
        return 0.0


def time_chain(
    start: np.ndarray,
    stretches: list[Stretch],
    constraints: tuple[PathConstraint, ...],
    robot: RobotParams,
) -> Chain:
    """``stretches`` as one path from rest at ``start`` to rest, timed by toppra within ``constraints``
    (and each stretch's caps over its own s): at each joint the direction of travel is the earlier
    stretch's, else the later one's, else the spline's.

    Raises:
        BasebotError: no such path (:func:`~basebot_plan.motion.paths.make_path`) or timing
            (:func:`~basebot_plan.motion.timing.time_path`).
    """
    waypoints, modes, tangents, ends = [start], [], [stretches[0].start_tangent], []
    for k, stretch in enumerate(stretches):
        if k and tangents[-1] is None:
            tangents[-1] = stretch.start_tangent
        waypoints += stretch.targets
        modes += stretch.modes
        tangents += stretch.tangents
        ends.append(len(waypoints) - 1)
    path = make_path(np.array(waypoints), heading=modes, tangents_rad=tangents)
    bounds = (0.0, *(float(path.knots_s[e]) for e in ends))
    caps = []
    for stretch, s_from, s_to in zip(stretches, bounds[:-1], bounds[1:], strict=True):
        if stretch.part.cap is not None:
            caps.append(SpeedCap(s_from, s_to, stretch.part.cap))
        if stretch.slow_end is not None:
            caps.append(SpeedCap(max(s_from, s_to - stretch.slow_end[0]), s_to, stretch.slow_end[1]))
    pieces = time_path(path, (*constraints, *caps))
    return Chain(np.asarray(start, dtype=float), list(stretches), Trajectory(pieces, robot), bounds)


def cut_segment(segment: PathSegment, s_from: float, s_to: float) -> PathSegment | None:
    """``segment`` on [s_from, s_to], or ``None`` where they do not overlap. The cut ends become grid
    points with x = s_dot^2 interpolated linearly (module docstring)."""
    s, sd = segment.s_grid_in, segment.sd_grid
    lo, hi = max(s_from, float(s[0])), min(s_to, float(s[-1]))
    if hi - lo <= _CUT_TOL_IN:
        return None
    inside = (s > lo + _CUT_TOL_IN) & (s < hi - _CUT_TOL_IN)
    ends = np.sqrt(np.interp([lo, hi], s, sd**2))
    grid = np.concatenate([[lo], s[inside], [hi]])
    return PathSegment(segment.path, grid, np.concatenate([ends[:1], sd[inside], ends[1:]]))


def chain_pieces(chain: Chain) -> list[Trajectory]:
    """The chain's trajectory cut at its stretches' ends, one piece per stretch (a free path is its one)."""
    if chain.free:
        return [chain.trajectory]
    robot, out = chain.trajectory.robot, []
    for s_from, s_to in zip(chain.bounds_s[:-1], chain.bounds_s[1:], strict=True):
        cut = [c for seg in chain.trajectory.segments if (c := cut_segment(seg, s_from, s_to)) is not None]
        out.append(Trajectory(cut, robot))
    return out


def turn_outs(joint: np.ndarray, tangent: float, stretch: Stretch) -> list[Stretch]:
    """``stretch`` (one target) through each turn-out point from ``joint`` (3,), where the chain arrives
    in the direction ``tangent`` (rad): :data:`TURN_OUT_IN` on, turned :data:`TURN_OUT_SHARE` of the way
    toward the target, aimed at the target, its heading its share of the way there by distance; none
    for a turn under :data:`TURN_OUT_MIN_RAD` or a target nearer than the point."""
    target = stretch.targets[0]
    chord = math.atan2(target[1] - joint[1], target[0] - joint[0])
    turn_rad = wrap_angle_float(chord - tangent)
    if abs(turn_rad) < TURN_OUT_MIN_RAD:
        return []
    out = []
    for reach in TURN_OUT_IN:
        for share in TURN_OUT_SHARE:
            bearing = tangent + share * turn_rad
            point = joint[:2] + reach * np.array([math.cos(bearing), math.sin(bearing)])
            rest = float(np.hypot(*(target[:2] - point)))
            if rest <= reach:
                continue
            heading = joint[2] + reach / (reach + rest) * wrap_angle_float(target[2] - joint[2])
            aim = math.atan2(target[1] - point[1], target[0] - point[0])
            out.append(stretch.through(np.array([point[0], point[1], heading]), aim))
    return out
