"""The expected score of a routine: each artifact's scoring probability from a fast model of the shot's
spread, times its points by the game's rules (docs/design.md §10; README.md, "Composing routines").

**The spread**: :class:`~basebot_plan.shots.spread.ShotModel`, simulate's release state, flight and test of
the opening on fixed draws of the errors.

**The points** (:func:`expected_points`): docs/design.md §10's sum over volleys of each artifact's
scoring probability times the points it earns in the ramp state the plan gives it: CLASSIFIED or
OVERFLOW, and PATTERN for the final ramp's slots that match the motif. A miss that would free a ramp slot
for a later artifact is not modelled (second order: the probabilities are near 1 where the planner shoots).
LEAVE counts in full when the plan leaves (its park keeps the field file's leave margin).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .._checks import instance_of, optional_instance
from ..errors import ParameterError
from ..field import ScoringPoints
from ..routines.game import Volley
from ..routines.records import LegKind, RoutinePlan
from ..shots.spread import ShotModel


@dataclass(frozen=True)
class ExpectedScore:
    """A routine's expected points by kind (module doc) and each volley's scoring probability.

    Attributes:
        classified, overflow, pattern, leave: expected points of each kind.
        shot_probability: per volley, in order, its artifacts' mean probability of scoring (as
            :attr:`~basebot_plan.simulate.MonteCarloReport.shot_probability` counts it).
    """

    classified: float
    overflow: float
    pattern: float
    leave: float
    shot_probability: tuple[float, ...] = ()

    @property
    def total(self) -> float:
        """All the expected points."""
        return self.classified + self.overflow + self.pattern + self.leave

    def to_dict(self) -> dict:
        return {
            "total": self.total,
            "classified": self.classified,
            "overflow": self.overflow,
            "pattern": self.pattern,
            "leave": self.leave,
            "shot_probability": list(self.shot_probability),
        }


def expected_points(
    events: Sequence[tuple[Volley, Sequence[float]] | None],
    points: ScoringPoints,
    motif: str | None,
    leaves: bool,
) -> ExpectedScore:
    """The expected points of a routine's ``events`` in order: ``(volley, probabilities)`` for a shot,
    one probability per artifact in launch order, and ``None`` where a gate emptied the ramp (module
    doc); ``motif`` ``None`` scores no PATTERN.

    With p_i the i-th artifact's probability and c the volley's classified count, a volley adds
    ``3 sum_{i<c} p_i`` CLASSIFIED, ``1 sum_{i>=c} p_i`` OVERFLOW (the field file's points) and its first c
    colours, each with its p_i, to the ramp; PATTERN is ``2 sum p`` over the final ramp's slots whose
    colour matches the motif's.
    """
    classified = overflow = 0.0
    ramp: list[tuple[str, float]] = []  # the final ramp's slots: colour, and its artifact's probability
    probabilities = []
    for event in events:
        if event is None:
            ramp = []
            continue
        volley, p = event
        if len(p) != len(volley.colours):
            raise ParameterError(
                f"events: a volley of {len(volley.colours)} artifacts needs as many probabilities, "
                f"got {len(p)}"
            )
        probabilities.append(float(np.mean(p)))
        c = volley.classified
        classified += sum(p[:c]) * points.classified
        overflow += sum(p[c : c + volley.overflow]) * points.overflow
        ramp += list(zip(volley.colours[:c], p[:c], strict=True))
    pattern = 0.0
    if motif:
        pattern = sum(p * points.pattern for i, (c, p) in enumerate(ramp) if c == motif[i % len(motif)])
    return ExpectedScore(
        classified, overflow, pattern, float(points.leave if leaves else 0), tuple(probabilities)
    )


def expected_score(plan: RoutinePlan, model: ShotModel | None = None) -> ExpectedScore:
    """The expected score of a planned routine: its volleys, gate visits and LEAVE as planned, each
    artifact's probability from ``model`` (the default :class:`ShotModel`) at its planned release (the
    plan's pose and velocity at :attr:`~basebot_plan.routines.records.ShotRecord.release_s`, the flywheel
    at ``release_ticks_per_s``), stopped or on the move; a shot the planner found no pose for scores with
    probability 0."""
    plan = instance_of(plan, RoutinePlan, "plan", "plan a routine with plan_routine")
    model = optional_instance(model, ShotModel, "model") or ShotModel()
    shots = {s.index: s for s in plan.shots}
    goal, shooter = plan.field.goal(plan.routine.alliance), plan.trajectory.robot.shooter
    start = plan.trajectory.start_pose_field
    events: list[tuple[Volley, Sequence[float]] | None] = []
    for leg in plan.timeline:
        if leg.kind is LegKind.GATE:
            events.append(None)
        elif leg.volley is not None:
            shot = shots.get(leg.index)
            if shot is None:
                events.append((leg.volley, (0.0,) * len(leg.volley.colours)))
                continue
            at = plan.trajectory.sample(np.asarray(shot.release_s, dtype=float))
            events.append(
                (
                    leg.volley,
                    tuple(
                        model.probability(pose, ticks, start, goal, shooter, vel)
                        for pose, vel, ticks in zip(
                            at.pose_field, at.vel_field, shot.release_ticks_per_s, strict=True
                        )
                    ),
                )
            )
    return expected_points(events, plan.field.points, plan.routine.motif, plan.score_parts.leave > 0)
