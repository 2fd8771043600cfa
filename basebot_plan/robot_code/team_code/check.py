"""A team's auto checked and re-timed (docs/import.md): every leg timed with this project's timing on
exactly the library's geometry, within the team's limits; the same leg timed as the team's library
times it (:mod:`.library_timing`) and checked with ``validate`` against those limits, to say which it
would break; the footprint along it against the walls, goals and bases; the 30 s check; and where a
free path (``optimize_path`` through the same calls' end poses) would save time, leg by leg.

The team's limits: a robot file when one is given, else the tuned BaseBot with the RoadRunner
``MecanumDrive.Params`` values the file declares laid over it (``maxWheelVel`` -> ``max_wheel_speed_in_per_s``
and so on, :data:`~.roadrunner_reader.LIMIT_NAMES`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..._checks import instance_of
from ...errors import BasebotError, InfeasiblePathError, ParameterError
from ...field import Field, load_field
from ...motion.constraints import AngularAccel, SpeedCap, default_constraints
from ...motion.field_check import FieldCollision, field_collisions
from ...motion.moves import turn
from ...motion.timing import time_piece
from ...motion.trajectory import Trajectory
from ...motion.validation import validate
from ...params import RobotParams
from .library_timing import library_segment
from .model import Drive, TeamAction, TeamAuto, TurnInPlace, WaitStill
from .roadrunner_reader import LIMIT_NAMES

TIME_LIMIT_S = 30.0
"""The autonomous period (s)."""

BREAK_RATIO = 1.005
"""A limit counts as broken above this ratio (``validate``'s tolerance)."""

RATE_FLOOR = 1e-6
"""The smallest |heading'| (rad/in) the angular-acceleration rows hand toppra (:class:`_AngularAccelRows`)."""


class _AngularAccelRows(AngularAccel):
    """:class:`~basebot_plan.motion.constraints.AngularAccel` with |heading'| at least :data:`RATE_FLOOR` in
    its u coefficient. RoadRunner's spline heading after a stop starts with heading' = 0 exactly and
    heading'' > 0 (the tangent's rate at a knot, ``splineUntil``), and toppra's Seidel solver then finds
    no controllable speed at s = 0 (seen on the default routine's export: 40 grid points or more fail, 20
    pass; a start rate of 1e-3 rad/in passes). The floor changes the limited quantity by at most
    1e-6 rad/in times |u|, about 1e-4 rad/s^2 against pi."""

    def rows(self, jet):
        rows = super().rows(jet)
        a = np.where(np.abs(rows.a) < RATE_FLOOR, np.where(rows.a < 0.0, -RATE_FLOOR, RATE_FLOOR), rows.a)
        return dataclasses.replace(rows, a=a)


@dataclass(frozen=True)
class LimitBreak:
    """A limit the library's own timing breaks on a leg: ``validate``'s check (name, worst value,
    limit, unit, ratio) and when, from the leg's start (s)."""

    name: str
    worst_value: float
    limit: float
    unit: str
    ratio: float
    t_s: float

    def __str__(self) -> str:
        return (
            f"{self.name} {abs(self.worst_value):.3g} {self.unit} against {self.limit:.3g} "
            f"({self.ratio:.2f}x) at {self.t_s:.2f} s"
        )


@dataclass(frozen=True)
class LegCheck:
    """One step of the auto.

    Attributes:
        index: its place (0-based) among the steps.
        line: the team file's line.
        kind: ``"drive"``, ``"turn"``, ``"wait"`` or ``"action"`` (the team's own, not timed).
        what: a short description.
        ours_s: its time with this project's timing on the library's geometry (s).
        library_s: its time as the team's library times it (s).
        free_path_s: a free path's time between the same poses (s), or ``None`` (not a drive, not asked,
            or it failed: ``free_path_note`` says why).
        breaks: the limits the library's timing breaks here.
        collisions: where the footprint enters a wall or keep-out along it.
        free_path_note: why there is no free path time.
    """

    index: int
    line: int
    kind: str
    what: str
    ours_s: float
    library_s: float
    free_path_s: float | None = None
    breaks: tuple[LimitBreak, ...] = ()
    collisions: tuple[FieldCollision, ...] = ()
    free_path_note: str = ""

    @property
    def saving_s(self) -> float:
        """What a free path saves over our timing of the team's geometry (s; 0 without one)."""
        return 0.0 if self.free_path_s is None else max(0.0, self.ours_s - self.free_path_s)


@dataclass(frozen=True)
class ImportCheck:
    """The auto, its legs' checks and the whole (module docstring).

    Attributes:
        auto: what was read.
        robot: the team's limits used.
        limit_sources: where each value of ``robot`` that is not the default came from.
        legs: one :class:`LegCheck` per step.
        trajectory: the whole auto with this project's timing on the library's geometry.
        library_trajectory: the whole auto as the library times it.
    """

    auto: TeamAuto
    robot: RobotParams
    limit_sources: tuple[str, ...]
    legs: tuple[LegCheck, ...]
    trajectory: Trajectory
    library_trajectory: Trajectory

    @property
    def ours_s(self) -> float:
        return float(sum(leg.ours_s for leg in self.legs))

    @property
    def library_s(self) -> float:
        return float(sum(leg.library_s for leg in self.legs))

    @property
    def free_path_s(self) -> float:
        """The auto with every drive that has a free path time on it (s)."""
        return float(sum(leg.ours_s - leg.saving_s for leg in self.legs))

    @property
    def fits_in_time(self) -> bool:
        """Our timing of the auto fits the 30 s period (the team's actions counted as 0 s)."""
        return self.ours_s <= TIME_LIMIT_S

    @property
    def collisions(self) -> tuple[FieldCollision, ...]:
        return tuple(c for leg in self.legs for c in leg.collisions)

    @property
    def breaks(self) -> tuple[LimitBreak, ...]:
        return tuple(b for leg in self.legs for b in leg.breaks)

    def to_text(self) -> str:
        """The report a team reads (docs/import.md shows one)."""
        a = self.auto
        out = [
            f"{a.source} ({a.library}): {len(a.drives)} drives, {len(self.legs)} steps",
            f"  start ({a.start_pose[0]:.2f}, {a.start_pose[1]:.2f}, "
            f"{math.degrees(a.start_pose[2]):.1f} deg)",
            "  limits: " + ("; ".join(self.limit_sources) or "the tuned BaseBot's (none in the file)"),
            f"  ours {self.ours_s:.2f} s, as {a.library} times it {self.library_s:.2f} s, with free paths "
            f"{self.free_path_s:.2f} s; the team's actions are not timed",
            f"  30 s check: {'fits' if self.fits_in_time else 'DOES NOT FIT'} ({self.ours_s:.2f} s of "
            f"{TIME_LIMIT_S:g} s)",
            "",
            f"  {'#':>2} {'line':>5}  {'step':<44} {'ours s':>7} {'lib s':>7} {'free s':>7}",
        ]
        for leg in self.legs:
            free = "" if leg.free_path_s is None else f"{leg.free_path_s:7.2f}"
            out.append(
                f"  {leg.index:>2} {leg.line:>5}  {leg.what[:44]:<44} {leg.ours_s:7.2f} "
                f"{leg.library_s:7.2f} {free:>7}"
            )
            out += [f"        {a.library} breaks {b}" for b in leg.breaks]
            out += [f"        COLLISION: {c}" for c in leg.collisions]
            if leg.saving_s > 0.005:
                out.append(f"        a free path saves {leg.saving_s:.2f} s here")
            if leg.free_path_note:
                out.append(f"        free path: {leg.free_path_note}")
        out += [f"  note: {n}" for n in a.notes]
        return "\n".join(out)

    def to_dict(self) -> dict:
        """The report as data (``--json``)."""
        return {
            "source": self.auto.source,
            "library": self.auto.library,
            "ours_s": self.ours_s,
            "library_s": self.library_s,
            "free_path_s": self.free_path_s,
            "fits_in_time": self.fits_in_time,
            "time_limit_s": TIME_LIMIT_S,
            "limits": list(self.limit_sources),
            "notes": list(self.auto.notes),
            "legs": [
                {
                    "index": leg.index,
                    "line": leg.line,
                    "kind": leg.kind,
                    "what": leg.what,
                    "ours_s": leg.ours_s,
                    "library_s": leg.library_s,
                    "free_path_s": leg.free_path_s,
                    "breaks": [dataclasses.asdict(b) for b in leg.breaks],
                    "collisions": [str(c) for c in leg.collisions],
                }
                for leg in self.legs
            ],
        }


def team_robot(auto: TeamAuto, robot: RobotParams | None = None) -> tuple[RobotParams, tuple[str, ...]]:
    """The team's limits: ``robot`` when given, else the tuned BaseBot with the file's RoadRunner
    ``MecanumDrive.Params`` values laid over it; and a line per value saying where it came from."""
    if robot is not None:
        if not isinstance(robot, RobotParams):
            raise ParameterError(f"robot must be a RobotParams (load_robot), got {type(robot).__name__}")
        unused = [f"{f.name} (line {f.line})" for f in auto.limits if f.name in LIMIT_NAMES]
        note = f"; the file's {', '.join(unused)} not used" if unused else ""
        return robot, (f"the robot file's{note}",)
    sections: dict[str, dict[str, float]] = {}
    sources = []
    for found in auto.limits:
        if found.name in LIMIT_NAMES:
            section, key = LIMIT_NAMES[found.name]
            sections.setdefault(section, {})[key] = found.value
            sources.append(f"{found.name} = {found.value:g} (line {found.line}) as {key}")
        else:
            sources.append(f"{found.name} = {found.value:g} (line {found.line}) in the {auto.library} model")
    base = RobotParams()
    try:
        replaced = {name: dataclasses.replace(getattr(base, name), **keys) for name, keys in sections.items()}
        return dataclasses.replace(base, **replaced), tuple(sources)
    except ParameterError as exc:
        raise ParameterError(f"{auto.source}: the file's drive values cannot be used: {exc}") from exc


def check_team_auto(
    auto: TeamAuto,
    *,
    robot: RobotParams | None = None,
    field: Field | None = None,
    free_paths: bool = True,
) -> ImportCheck:
    """Time and check a team's auto (module docstring).

    Args:
        auto: what :func:`~.read_team_code` read.
        robot: the team's robot file (``None``: the BaseBot with the file's values, :func:`team_robot`).
        field: the field (the DECODE field by default).
        free_paths: also time a free path (``optimize_path``) for every drive (about 0.5 s each).

    Raises:
        ParameterError: an argument of the wrong type, or the file's drive values out of range.
        InfeasiblePathError: a drive our timing cannot time within the team's limits (naming its line).
    """
    instance_of(auto, TeamAuto, "auto", "read one with read_team_code(path)")
    instance_of(free_paths, bool, "free_paths")
    robot, sources = team_robot(auto, robot)
    field = load_field() if field is None else instance_of(field, Field, "field", "use load_field()")
    constraints = tuple(
        _AngularAccelRows(c.max_accel_rad_per_s2) if isinstance(c, AngularAccel) else c
        for c in default_constraints(robot)
    )
    legs, ours, library = [], [], []
    for index, step in enumerate(auto.steps):
        if isinstance(step, Drive):
            leg, mine, theirs = _drive_leg(index, step, auto, robot, field, constraints, free_paths)
        elif isinstance(step, TurnInPlace):
            leg, mine, theirs = _turn_leg(index, step, robot)
        elif isinstance(step, WaitStill):
            hold = Trajectory.hold(_pose_before(auto, index), step.duration_s, robot)
            leg = LegCheck(
                index,
                step.line,
                "wait",
                f"waitSeconds({step.duration_s:g})",
                step.duration_s,
                step.duration_s,
            )
            mine = theirs = hold
        else:
            leg = LegCheck(index, step.line, "action", _action_what(step), 0.0, 0.0)
            mine = theirs = None
        legs.append(leg)
        ours += [mine] if mine is not None else []
        library += [theirs] if theirs is not None else []
    if not ours:
        ours = library = [Trajectory.hold(auto.start_pose, 0.0, robot)]
    return ImportCheck(auto, robot, sources, tuple(legs), _joined(ours, robot), _joined(library, robot))


def _joined(pieces: list[Trajectory], robot: RobotParams) -> Trajectory:
    return Trajectory([seg for p in pieces for seg in p.segments], robot)


def _action_what(step: TeamAction) -> str:
    return ("(stops) " if step.stops else "") + step.text


def _pose_before(auto: TeamAuto, index: int) -> np.ndarray:
    pose = np.array(auto.start_pose, dtype=float)
    for step in auto.steps[:index]:
        if isinstance(step, Drive):
            pose = step.end_pose
        elif isinstance(step, TurnInPlace):
            pose = np.array([step.x_in, step.y_in, step.heading_rad + step.angle_rad])
    return pose


def _drive_leg(index, drive: Drive, auto, robot, field, constraints, free_paths):
    path = drive.path
    caps = [
        SpeedCap(float(path.knots_s[k]), float(path.knots_s[k + 1]), v.translational_in_per_s)
        for k, v in enumerate(drive.vel_limits)
        if v is not None and v.translational_in_per_s is not None
    ]
    try:
        segment = time_piece(path, (*constraints, *caps), 0.0, path.length_in)
    except InfeasiblePathError as exc:
        raise InfeasiblePathError(
            f"{auto.source}, line {drive.line}: the drive cannot be timed within the team's limits: {exc}",
            exc.return_code,
            exc.s,
        ) from exc
    mine = Trajectory([segment], robot)
    theirs = Trajectory([library_segment(drive, auto, robot)], robot)
    report = validate(theirs, robot=robot)
    breaks = tuple(
        LimitBreak(c.name, c.worst_value, c.limit, c.unit, c.worst_ratio, c.t_s)
        for c in report.checks
        if c.worst_ratio > BREAK_RATIO
    )
    collisions = field_collisions(mine, field, robot)
    calls = ", ".join(dict.fromkeys(p.call for p in path.pieces))
    end = drive.end_pose
    what = f"{calls} to ({end[0]:.1f}, {end[1]:.1f}, {math.degrees(end[2]):.0f} deg)"
    free, note = None, ""
    if free_paths:
        free, note = _free_path(drive, robot, field)
    leg = LegCheck(
        index, drive.line, "drive", what, mine.duration, theirs.duration, free, breaks, collisions, note
    )
    return leg, mine, theirs


def _free_path(drive: Drive, robot: RobotParams, field: Field) -> tuple[float | None, str]:
    """A free path's time through the end pose of each of the drive's calls (the positions passed exactly,
    the headings between them free, the last one's kept), or why there is none (a capped drive keeps its
    path, as routines do)."""
    from ...motion.optimal import optimize_path

    if any(v is not None for v in drive.vel_limits):
        return None, "a capped drive keeps its path"
    try:
        waypoints = drive.path.eval(drive.path.knots_s)
        result = optimize_path(waypoints, robot=robot, field=field)
    except BasebotError as exc:
        return None, f"not planned ({' '.join(str(exc).split())[:120]})"
    return float(result.duration_s), ""


def _turn_leg(index, step: TurnInPlace, robot):
    pose = np.array([step.x_in, step.y_in, step.heading_rad])
    pieces, heading = [], step.heading_rad
    steps = max(1, math.ceil(abs(step.angle_rad) / (math.pi - 1e-6)))
    for k in range(steps):
        target = step.heading_rad + step.angle_rad * (k + 1) / steps
        pieces.append(turn(np.array([pose[0], pose[1], heading]), target, robot=robot))
        heading = target
    trajectory = _joined(pieces, robot)
    what = f"{step.call} {math.degrees(step.angle_rad):+.1f} deg"
    leg = LegCheck(index, step.line, "turn", what, trajectory.duration, trajectory.duration)
    return leg, trajectory, trajectory
