"""A routine's legs before and on the clock (docs/design.md §10)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from ..params import ShooterParams
from ..shots.moving_plan import MovingReleasePlan
from .chain import Part
from .game import Volley
from .records import Leg, LegKind, LegPart, ShotRecord


@dataclass
class LegDraft:
    """A :class:`~.records.Leg` before the clock (its parts' pieces are known when their chains end)."""

    index: int
    kind: LegKind
    label: str
    parts: list[Part]
    picked_up: str
    volley: Volley | None
    notes: list[str]  # the action's own list: a free path's note may change when a later leg runs on


def put_on_clock(drafts: list[LegDraft]) -> tuple[Leg, ...]:
    """The legs on the routine's clock: each part starts where the one before ends."""
    legs, clock = [], 0.0
    for draft in drafts:
        began, parts = clock, []
        for part in draft.parts:
            parts.append(LegPart(part.what, clock, part.trajectory.duration, part.trajectory, part.cap))
            clock += part.trajectory.duration
        legs.append(
            Leg(
                draft.index,
                draft.kind,
                draft.label,
                began,
                clock,
                tuple(parts),
                draft.picked_up,
                draft.volley,
                tuple(draft.notes),
            )
        )
    return tuple(legs)


@dataclass(eq=False)
class MovingShot:
    """What a volley on the move's releases are planned from: the drive parts before its pass, the
    flywheel's speed when the action began and the stopped shot's half way along the pass, and the plan
    (from rest at first, planned again when the pass's chain ends)."""

    drive_parts: list[Part]
    from_ticks_per_s: float
    shot_ticks_per_s: float
    plan: MovingReleasePlan


@dataclass(eq=False)
class PlannedShot:
    """A shot before the clock: its record, the part its artifacts leave in (the ``"feed"`` hold, or the
    ``"shoot"`` pass on the move) and, on the move, its :class:`MovingShot`."""

    record: ShotRecord
    part: Part
    moving: MovingShot | None = None


def timed_record(
    shot: PlannedShot, drafts: list[LegDraft], legs: tuple[Leg, ...], shooter: ShooterParams
) -> ShotRecord:
    """The shot's record with each artifact's release time on the routine's clock and its flywheel
    speed: the middle of its feed slot when stopped, the release plan's on the move."""
    position = next(i for i, d in enumerate(drafts) if d.index == shot.record.index)
    start = legs[position].parts[drafts[position].parts.index(shot.part)].start_s
    record = shot.record
    if shot.moving is None:
        feed = shooter.feed_time_per_artifact_s
        times = tuple(start + (k + 0.5) * feed for k in range(record.balls))
        return dataclasses.replace(
            record, release_s=times, release_ticks_per_s=(record.ticks_per_s,) * record.balls
        )
    plan = shot.moving.plan
    return dataclasses.replace(
        record,
        release_s=tuple(start + float(t) for t in plan.t_s),
        release_ticks_per_s=tuple(float(t) for t in plan.ticks_per_s),
    )
