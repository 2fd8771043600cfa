"""An autonomous routine: where the robot starts and the ordered actions it takes (docs/design.md §10).

A :class:`Routine` is data: an alliance, a start pose (named in the field file or given), a time limit,
the artifacts preloaded, and a tuple of actions. Each action is a small frozen object:

- :class:`Shoot`: launch ``balls`` artifacts, from the best pose the shot planner finds (``pose=None``,
  "auto") or from a given pose;
- :class:`Intake`: drive through one of the alliance's spike rows, intake side leading, at a speed cap;
- :class:`GateVisit`: drive to the alliance's gate, push its lever (the ramp empties) and collect what it
  released;
- :class:`DriveTo`: drive through waypoints (or to a named pose) with a heading mode and a speed cap;
- :class:`Turn`: turn in place to a heading;
- :class:`Wait`: stand still;
- :class:`Park`: end in a named place (``"base"``, ``"leave"``: off every launch zone, or a launch zone).

Names (start poses, spike rows, parking places) are looked up in the field file for the routine's
alliance when it is planned, so one routine serves both alliances: :meth:`Routine.mirrored` maps the
given coordinates (y -> -y, heading -> -heading) and swaps the alliance, never a second file.
Angles are radians here; routine files give degrees (``_deg`` keys).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace

import numpy as np

from .._checks import finite_array, in_range, instance_of, items, optional_instance, positive_scalar
from ..errors import ParameterError
from ..field import ALLIANCES, colour_string
from ..motion.paths import Constant, Face, HeadingMode, Linear, Spline, Tangent

MAX_TIME_LIMIT_S = 600.0
"""The longest time limit a routine may have (s); a match's autonomous period is 30 s."""

MAX_ACTIONS = 200
"""The most actions one routine may hold."""

MAX_ARTIFACTS = 10
"""The most artifacts a routine may count (the robot holds 3)."""

DEFAULT_PRELOAD_COLOURS = "GPP"
"""ASSUMPTION: the preload's colours when a routine does not give them (the field's two purples to one
green), cut to the number preloaded."""


def _pose(value: object, name: str) -> tuple[float, float, float]:
    pose = finite_array(value, name, max_abs=1e6)
    if pose.shape != (3,):
        raise ParameterError(f"{name} must be (x_in, y_in, heading_rad), got shape {pose.shape}")
    return tuple(float(v) for v in pose)  # type: ignore[return-value]


def _mirror_pose(pose: tuple[float, float, float]) -> tuple[float, float, float]:
    return (pose[0], -pose[1], -pose[2])


def _mirror_heading(mode: HeadingMode | None) -> HeadingMode | None:
    if isinstance(mode, Face):
        return Face((mode.point_field[0], -mode.point_field[1]), -mode.offset_rad)
    if isinstance(mode, Tangent):
        return Tangent(-mode.offset_rad)
    return mode


def _count(value: object, name: str, low: int, high: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or not low <= value <= high:
        raise ParameterError(f"{name} must be an integer in [{low}, {high}], got {value!r}")
    return int(value)


def _speed(value: object, name: str) -> float | None:
    return None if value is None else in_range(value, name, 1.0, 1000.0, "in/s")


@dataclass(frozen=True)
class Shoot:
    """Launch ``balls`` artifacts (1 to 3).

    Attributes:
        balls: how many to launch (the robot must hold them).
        pose_field: ``None`` ("auto"): the shot planner chooses the pose from where the robot is, in the
            field's launch zones; or a given ``(x_in, y_in, heading_rad)``.
        on_the_move: fire the volley while driving on through the shot pose toward the next action
            (docs/design.md §5), ``False`` to stop there, ``None``: as the routine says.
        speed_in_per_s: the speed cap while firing on the move (in/s); ``None``: the shooter's
            ``moving_shot_speed_in_per_s``.
    """

    balls: int = 3
    pose_field: tuple[float, float, float] | None = None
    on_the_move: bool | None = None
    speed_in_per_s: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "balls", _count(self.balls, "Shoot.balls", 1, MAX_ARTIFACTS))
        optional_instance(self.on_the_move, bool, "Shoot.on_the_move")
        object.__setattr__(self, "speed_in_per_s", _speed(self.speed_in_per_s, "Shoot.speed_in_per_s"))
        if self.pose_field is not None:
            object.__setattr__(self, "pose_field", _pose(self.pose_field, "Shoot.pose_field"))

    def mirrored(self) -> Shoot:
        return self if self.pose_field is None else replace(self, pose_field=_mirror_pose(self.pose_field))


@dataclass(frozen=True)
class Intake:
    """Drive through a spike row of the routine's alliance, intake side leading, to pick it up.

    Attributes:
        row: the spike row's name in the field file (``"goal_side"``, ``"middle"``, ``"audience_side"``).
        speed_in_per_s: the speed cap while driving through the row (in/s).
    """

    row: str
    speed_in_per_s: float = 20.0

    def __post_init__(self) -> None:
        instance_of(self.row, str, "Intake.row")
        object.__setattr__(self, "speed_in_per_s", _speed(self.speed_in_per_s, "Intake.speed_in_per_s"))

    def mirrored(self) -> Intake:
        return self


@dataclass(frozen=True)
class GateVisit:
    """Drive to the alliance's gate, push its lever (the ramp empties onto the field) and collect up to the
    robot's capacity of what it released, as the field file's gate describes (poses, caps, times).

    Attributes:
        speed_in_per_s: the speed cap of the collecting pass, or ``None``: the field file's.
    """

    speed_in_per_s: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "speed_in_per_s", _speed(self.speed_in_per_s, "GateVisit.speed_in_per_s"))

    def mirrored(self) -> GateVisit:
        return self


@dataclass(frozen=True)
class DriveTo:
    """Drive through waypoints (or to a named pose of the field file).

    Attributes:
        waypoints_field: ``((x_in, y_in, heading_rad), ...)`` after the robot's current pose, or ``()``
            with ``to`` given.
        to: a named pose of the field file (a start pose name), instead of waypoints.
        heading: the heading mode (``None``: a spline through the waypoints' headings).
        speed_in_per_s: a speed cap over the whole drive, or ``None``.
        optimize: plan this drive as a free path (:func:`~basebot_plan.motion.optimal.optimize_path`:
            the shape, the heading between the waypoints and the timing chosen together), ``False``:
            toppra on the spline through the waypoints, ``None``: as the routine says
            (:attr:`Routine.optimize`). A drive with a speed cap is always timed by toppra.
    """

    waypoints_field: tuple[tuple[float, float, float], ...] = ()
    to: str | None = None
    heading: HeadingMode | None = None
    speed_in_per_s: float | None = None
    optimize: bool | None = None

    def __post_init__(self) -> None:
        waypoints = tuple(
            _pose(w, f"DriveTo.waypoints_field[{i}]")
            for i, w in enumerate(items(self.waypoints_field, "DriveTo.waypoints_field", "poses"))
        )
        object.__setattr__(self, "waypoints_field", waypoints)
        if (not waypoints) == (self.to is None):
            raise ParameterError(
                "DriveTo needs either waypoints_field or to (a named pose), not both or neither"
            )
        if self.to is not None:
            instance_of(self.to, str, "DriveTo.to")
        if self.heading is not None and not isinstance(
            self.heading, Tangent | Constant | Linear | Spline | Face
        ):
            raise ParameterError(f"DriveTo.heading must be a heading mode or None, got {self.heading!r}")
        object.__setattr__(self, "speed_in_per_s", _speed(self.speed_in_per_s, "DriveTo.speed_in_per_s"))
        if self.optimize is not None:
            instance_of(self.optimize, bool, "DriveTo.optimize")

    def mirrored(self) -> DriveTo:
        return replace(
            self,
            waypoints_field=tuple(_mirror_pose(w) for w in self.waypoints_field),
            heading=_mirror_heading(self.heading),
        )


@dataclass(frozen=True)
class Turn:
    """Turn in place to ``heading_rad`` (the shortest way round)."""

    heading_rad: float

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "heading_rad", in_range(self.heading_rad, "Turn.heading_rad", -1e3, 1e3, "rad")
        )

    def mirrored(self) -> Turn:
        return Turn(-self.heading_rad)


@dataclass(frozen=True)
class Wait:
    """Stand still for ``duration_s`` seconds."""

    duration_s: float

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "duration_s", in_range(self.duration_s, "Wait.duration_s", 0.0, MAX_TIME_LIMIT_S, "s")
        )

    def mirrored(self) -> Wait:
        return self


@dataclass(frozen=True)
class Park:
    """End the routine in a named place: ``"base"`` (the alliance's base), ``"leave"`` (off the launch
    line: the robot's footprint outside every launch zone, for the LEAVE points) or a launch zone's name.

    Attributes:
        where: the place.
        margin_in: for ``"leave"``, how far the footprint stays from every launch zone (in), so that the
            tracking error does not put a corner back over one; ``None``: the field file's
            (``rules.leave_margin_in``, 2 in).
    """

    where: str = "leave"
    margin_in: float | None = None

    def __post_init__(self) -> None:
        instance_of(self.where, str, "Park.where")
        if self.margin_in is not None:
            object.__setattr__(self, "margin_in", in_range(self.margin_in, "Park.margin_in", 0.0, 36.0, "in"))

    def mirrored(self) -> Park:
        return self


Action = Shoot | Intake | GateVisit | DriveTo | Turn | Wait | Park
ACTIONS = (Shoot, Intake, GateVisit, DriveTo, Turn, Wait, Park)


@dataclass(frozen=True)
class Routine:
    """A whole autonomous routine.

    Attributes:
        name: what the team calls it.
        alliance: ``"red"`` or ``"blue"``.
        start: a named start pose of the field file (``"goal_side"``, ``"audience_side"``) or
            ``(x_in, y_in, heading_rad)``.
        actions: the actions, in order.
        time_limit_s: the time it must fit in (30 s, the autonomous period).
        preloaded: artifacts held at the start (3).
        preload_colours: their colours (``"GPP"``, in the order they are launched), ``None``:
            :data:`DEFAULT_PRELOAD_COLOURS` cut to ``preloaded``.
        motif: the obelisk's motif (``"GPP"``, ``"PGP"``, ``"PPG"``) that PATTERN is scored against, or
            ``None`` (not known when planning: no PATTERN points counted).
        source: the file it was read from, ``""`` if built in code.
        optimize: plan every leg without a speed cap as a free path
            (:func:`~basebot_plan.motion.optimal.optimize_path`) rather than by toppra on a fixed spline;
            a :class:`DriveTo` may say otherwise for itself.
        on_the_move: fire every volley on the move where it can (a :class:`Shoot` may say otherwise for
            itself); off by default.
        on_the_move_max_loss: a volley is fired on the move only where its scoring probability is at
            most this much below the stopped volley's (:class:`~basebot_plan.shots.spread.ShotModel`),
            in [0, 1]; 0.05 by default (issue 18), 1 to take any pass that plans.
    """

    name: str
    alliance: str
    start: str | tuple[float, float, float]
    actions: tuple[Action, ...]
    time_limit_s: float = 30.0
    preloaded: int = 3
    source: str = ""
    optimize: bool = False
    preload_colours: str | None = None
    motif: str | None = None
    on_the_move: bool = False
    on_the_move_max_loss: float = 0.05

    def __post_init__(self) -> None:
        instance_of(self.name, str, "Routine.name")
        if self.alliance not in ALLIANCES:
            raise ParameterError(f"Routine.alliance must be one of {ALLIANCES}, got {self.alliance!r}")
        if not isinstance(self.start, str):
            object.__setattr__(self, "start", _pose(self.start, "Routine.start"))
        actions = items(self.actions, "Routine.actions", "actions")
        if not 1 <= len(actions) <= MAX_ACTIONS:
            raise ParameterError(f"Routine.actions must hold 1 to {MAX_ACTIONS} actions, got {len(actions)}")
        for i, action in enumerate(actions):
            if not isinstance(action, ACTIONS):
                raise ParameterError(
                    f"Routine.actions[{i}] must be one of {[a.__name__ for a in ACTIONS]}, got {action!r}"
                )
        object.__setattr__(self, "actions", actions)
        positive_scalar(self.time_limit_s, "Routine.time_limit_s")
        in_range(self.time_limit_s, "Routine.time_limit_s", 1.0, MAX_TIME_LIMIT_S, "s")
        object.__setattr__(self, "preloaded", _count(self.preloaded, "Routine.preloaded", 0, MAX_ARTIFACTS))
        instance_of(self.optimize, bool, "Routine.optimize")
        instance_of(self.on_the_move, bool, "Routine.on_the_move")
        loss = in_range(self.on_the_move_max_loss, "Routine.on_the_move_max_loss", 0.0, 1.0)
        object.__setattr__(self, "on_the_move_max_loss", loss)
        colours = self.preload_colours
        if colours is None:
            colours = DEFAULT_PRELOAD_COLOURS[: self.preloaded].ljust(self.preloaded, "P")
        colour_string(colours, "Routine.preload_colours", self.preloaded)
        object.__setattr__(self, "preload_colours", colours)
        if self.motif is not None:
            colour_string(self.motif, "Routine.motif", 3)

    def mirrored(self) -> Routine:
        """The same routine for the other alliance: given coordinates mapped y -> -y, heading -> -heading."""
        other = "blue" if self.alliance == "red" else "red"
        return replace(
            self,
            name=_swap_alliance_words(self.name),
            alliance=other,
            start=self.start if isinstance(self.start, str) else _mirror_pose(self.start),
            actions=tuple(a.mirrored() for a in self.actions),
        )

    def for_alliance(self, alliance: str) -> Routine:
        """This routine as ``alliance`` runs it (mirrored when it is the other one)."""
        if alliance not in ALLIANCES:
            raise ParameterError(f"alliance must be one of {ALLIANCES}, got {alliance!r}")
        return self if alliance == self.alliance else self.mirrored()


def _swap_alliance_words(name: str) -> str:
    """``name`` with the words red and blue swapped (case kept), so a mirrored plan's title is right."""
    swap = {"red": "blue", "blue": "red"}

    def one(match: re.Match) -> str:
        word = match.group(0)
        other = swap[word.lower()]
        return other.upper() if word.isupper() else other.capitalize() if word[0].isupper() else other

    return re.sub(r"\b(?i:red|blue)\b", one, name)


def degrees_to_heading(heading_deg: float, name: str) -> float:
    """A routine file's ``_deg`` angle in radians (checked finite and within +-1e5 degrees)."""
    return math.radians(in_range(heading_deg, name, -1e5, 1e5, "deg"))
