"""The game's state and its score (docs/design.md §10): what the robot holds, which spike rows are taken,
what the ramp holds, and the points by the field file's rules.

A :class:`GameState` is an immutable value, and each game action is a function from one state to the
next: :meth:`GameState.intake_row`, :meth:`GameState.open_gate`, :meth:`GameState.launch`. What the game
forbids cannot be written down: an emptied row is among :attr:`GameState.rows_taken`, so a second intake
of it raises :class:`~basebot_plan.errors.GameRuleError` where it is asked for, naming the action.

The rules as read here (the field file's tables, team sources, not the game manual; docs/design.md §10):

- a spike row gives its three artifacts once, picked up in the order the intake pass meets them (from
  the field centre toward the wall);
- the robot launches what it holds first in, first out (ASSUMPTION: :data:`FEED_ORDER`);
- a scored artifact that finds room in the ramp (``rules.ramp_capacity``) is CLASSIFIED and takes the
  next slot; one that finds the ramp full is OVERFLOW;
- opening the gate empties the ramp onto the field: the robot collects the first artifacts released
  (those that entered the ramp first) up to its capacity, and the rest stay on the field, uncounted;
- PATTERN counts each ramp slot whose colour matches the motif (repeated along the ramp) at the end of
  AUTO; LEAVE is earned when no part of the robot is over a launch zone then.

Colours are strings of ``"G"`` and ``"P"`` (:data:`~basebot_plan.field.COLOURS`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

from .._checks import instance_of, integer_in
from ..errors import GameRuleError, ParameterError
from ..field import ScoringPoints, SpikeRow, colour_string

FEED_ORDER = "first in, first out"
"""ASSUMPTION: the order the robot launches what it holds (its first pickup first). A robot that sorts
its artifacts to the motif would score more PATTERN points than this model counts."""


def row_pickup_order(row: SpikeRow) -> str:
    """The row's colours in the order an intake pass from the field centre toward the wall meets them
    (the artifact nearest the centre line first)."""
    order = sorted(range(len(row.colours)), key=lambda i: abs(row.ball_positions_in[i][1]))
    return "".join(row.colours[i] for i in order)


def pattern_matches(ramp: str, motif: str) -> int:
    """How many of the ramp's slots (in order, from the gate end) match ``motif`` repeated along it."""
    colour_string(ramp, "ramp")
    if not colour_string(motif, "motif"):
        raise ParameterError("motif must hold at least one colour, got ''")
    return sum(colour == motif[i % len(motif)] for i, colour in enumerate(ramp))


@dataclass(frozen=True)
class Volley:
    """What one shot action launched and what the ramp made of it.

    Attributes:
        index: the shot's action index.
        colours: the artifacts launched, in order.
        classified: how many found room in the ramp; overflow: how many found it full.
        ramp_after: the ramp's colours after the volley (from the gate end).
        missed: how many did not go in (a simulated run's misses; 0 in a plan).
    """

    index: int
    colours: str
    classified: int
    overflow: int
    ramp_after: str
    missed: int = 0


@dataclass(frozen=True)
class ScoreParts:
    """A routine's points by the field file's rules (``classified + overflow + pattern + leave``).

    Attributes:
        classified, overflow, pattern, leave: points of each kind.
    """

    classified: int
    overflow: int
    pattern: int
    leave: int

    @property
    def total(self) -> int:
        """All the points."""
        return self.classified + self.overflow + self.pattern + self.leave

    def to_dict(self) -> dict[str, int]:
        return {
            "classified": self.classified,
            "overflow": self.overflow,
            "pattern": self.pattern,
            "leave": self.leave,
        }


@dataclass(frozen=True)
class GameState:
    """What the game counts at one moment of a routine.

    Attributes:
        held: the colours the robot holds, in the order they were picked up.
        rows_taken: the names of the alliance's spike rows already picked up.
        ramp: the ramp's colours, from the gate end (the first scored first).
        on_floor: artifacts a gate released that the robot did not collect.
        volleys: every shot's :class:`Volley`, in order.
    """

    held: str = ""
    rows_taken: frozenset[str] = frozenset()
    ramp: str = ""
    on_floor: int = 0
    volleys: tuple[Volley, ...] = ()

    def __post_init__(self) -> None:
        colour_string(self.held, "GameState.held")
        colour_string(self.ramp, "GameState.ramp")
        instance_of(self.rows_taken, frozenset, "GameState.rows_taken")
        integer_in(self.on_floor, "GameState.on_floor", 0, 10**6)
        instance_of(self.volleys, tuple, "GameState.volleys")

    def intake_row(self, row: SpikeRow, capacity: int, index: int, label: str) -> GameState:
        """Pick up all of ``row``'s artifacts (``capacity``: the most the robot holds)."""
        where = f"action {index} ({label})"
        if row.name in self.rows_taken:
            raise GameRuleError(
                index, "row_empty", f"{where}: the {row.name} spike row was already picked up"
            )
        if len(self.held) + len(row.colours) > capacity:
            raise GameRuleError(
                index,
                "over_capacity",
                f"{where}: the robot holds {len(self.held)} and the {row.name} row has {len(row.colours)}, "
                f"more than its capacity of {capacity} (shoot before this intake)",
            )
        return replace(self, held=self.held + row_pickup_order(row), rows_taken=self.rows_taken | {row.name})

    def open_gate(self, capacity: int, index: int, label: str) -> GameState:
        """Empty the ramp onto the field and collect the first of its artifacts up to ``capacity``."""
        where = f"action {index} ({label})"
        if not self.ramp:
            raise GameRuleError(
                index, "ramp_empty", f"{where}: the ramp is empty, so opening the gate releases nothing"
            )
        room = capacity - len(self.held)
        if room <= 0:
            raise GameRuleError(
                index, "robot_full", f"{where}: the robot already holds {len(self.held)} (its capacity)"
            )
        taken = self.ramp[:room]
        released = self.released()
        return replace(released, held=self.held + taken, on_floor=released.on_floor - len(taken))

    def released(self) -> GameState:
        """The ramp emptied onto the field (the gate's lever pushed), nothing collected yet."""
        return replace(self, ramp="", on_floor=self.on_floor + len(self.ramp))

    def launch(
        self, balls: int, ramp_capacity: int, index: int, label: str, scored: Sequence[bool] | None = None
    ) -> GameState:
        """Launch ``balls`` of what the robot holds (first in, first out) into the goal and the ramp.

        ``scored``: per artifact, whether it went in (a simulated run); ``None``: all of them (a plan).
        One that missed leaves the robot but takes no ramp slot.
        """
        if balls > len(self.held):
            raise GameRuleError(
                index,
                "not_enough_artifacts",
                f"action {index} ({label}): shoots {balls} but the robot holds {len(self.held)} "
                "(intake before this shot)",
            )
        shot, rest = self.held[:balls], self.held[balls:]
        went_in = "".join(c for c, ok in zip(shot, scored, strict=True) if ok) if scored is not None else shot
        room = max(0, ramp_capacity - len(self.ramp))
        ramp = self.ramp + went_in[:room]
        classified = min(room, len(went_in))
        volley = Volley(index, shot, classified, len(went_in) - classified, ramp, balls - len(went_in))
        return replace(self, held=rest, ramp=ramp, volleys=(*self.volleys, volley))

    def score(self, points: ScoringPoints, motif: str | None, leaves: bool) -> ScoreParts:
        """The points of this state as the end of AUTO: ``motif`` ``None`` scores no PATTERN."""
        classified = sum(v.classified for v in self.volleys)
        overflow = sum(v.overflow for v in self.volleys)
        pattern = pattern_matches(self.ramp, motif) if motif else 0
        return ScoreParts(
            classified * points.classified,
            overflow * points.overflow,
            pattern * points.pattern,
            points.leave if leaves else 0,
        )
