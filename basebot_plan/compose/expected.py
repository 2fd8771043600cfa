"""The expected score of a routine: each artifact's scoring probability from a fast model of the shot's
spread, times its points by the game's rules (docs/design.md §10; README.md, "Composing routines").

**The spread** (:class:`ShotModel`) is :mod:`basebot_plan.simulate`'s: the same release state
(:func:`~basebot_plan.shots.moving.release_state_unchecked`: the launcher point and its velocity, robot
rotation included), the same flight (:func:`~basebot_plan.simulate.ball_pass`) and the same test of the
opening (:func:`~basebot_plan.simulate.scored`), on a fixed set of ``samples`` draws (the same draws for
every release, so two poses are compared on common random numbers) of the errors that move a shot there:

- the flywheel's speed at release, ``ticks (1 + f e)``, e ~ N(0, 1), f = ``flywheel_speed_error_fraction``;
- the start error the localizer never learns of: a position uniform in a disc of ``start_error_in`` and a
  heading U(-start_error_deg, start_error_deg). The follower drives the estimated pose onto the plan, so
  the robot truly stands at ``S + e + R(dh) (P - S)`` with heading ``P_h + dh`` and moves at
  ``R(dh) v`` (S the planned start, P and v the planned release pose and velocity): the heading error
  turns the whole drive about the start;
- ``settle_error_in``: the tracking error at release (uniform in a disc).

**The points** (:func:`expected_points`): docs/design.md §10's sum over volleys of each artifact's
scoring probability times the points it earns in the ramp state the plan gives it: CLASSIFIED or
OVERFLOW, and PATTERN for the final ramp's slots that match the motif. A miss that would free a ramp slot
for a later artifact is not modelled (second order: the probabilities are near 1 where the planner shoots).
LEAVE counts in full when the plan leaves (its park keeps the field file's leave margin).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .._checks import in_range, instance_of, integer_in, optional_instance
from ..errors import ParameterError
from ..field import Goal, ScoringPoints
from ..params import IN_PER_FT, ShooterParams
from ..routines.game import Volley
from ..routines.records import LegKind, RoutinePlan
from ..shots.moving import release_state_unchecked
from ..simulate import FLYWHEEL_SPEED_ERROR_FRACTION, ball_pass, scored

MAX_SAMPLES = 100_000
"""The most draws :class:`ShotModel` may take."""


@dataclass(frozen=True)
class ShotModel:
    """The spread of a shot, stopped or on the move (module doc), estimated on ``samples`` fixed draws.

    Attributes:
        flywheel_speed_error_fraction: relative std of the flywheel speed at release, in [0, 0.5]
            (:data:`~basebot_plan.simulate.FLYWHEEL_SPEED_ERROR_FRACTION`, simulate's default).
        start_error_in: radius of the start position error (in), in [0, 1] (simulate's default 1).
        start_error_deg: half-width of the start heading error (deg), in [0, 2] (simulate's default 2).
        settle_error_in: ASSUMPTION: radius of the tracking error at release (in), in [0, 6]; 0.5 in
            matches simulate's shot probabilities (tests/test_compose.py).
        samples: how many draws, in [1, :data:`MAX_SAMPLES`].
        seed: the draws' seed.
    """

    flywheel_speed_error_fraction: float = FLYWHEEL_SPEED_ERROR_FRACTION
    start_error_in: float = 1.0
    start_error_deg: float = 2.0
    settle_error_in: float = 0.5
    samples: int = 512
    seed: int = 0

    def __post_init__(self) -> None:
        for name, high in (
            ("flywheel_speed_error_fraction", 0.5),
            ("start_error_in", 1.0),
            ("start_error_deg", 2.0),
            ("settle_error_in", 6.0),
        ):
            object.__setattr__(self, name, in_range(getattr(self, name), f"ShotModel.{name}", 0.0, high))
        integer_in(self.samples, "ShotModel.samples", 1, MAX_SAMPLES)
        integer_in(self.seed, "ShotModel.seed", 0, 2**63 - 1)

    def probability(
        self,
        pose_field: np.ndarray,
        ticks_per_s: float,
        start_pose_field: np.ndarray,
        goal: Goal,
        shooter: ShooterParams,
        vel_field: np.ndarray | None = None,
    ) -> float:
        """The fraction of the draws in which an artifact released at ``pose_field`` (3,) moving at
        ``vel_field`` (3,) (in/s, in/s, rad/s; ``None``: at rest) with the flywheel at ``ticks_per_s``
        scores in ``goal``, on a robot that started at ``start_pose_field`` (3,) (module doc)."""
        rng = np.random.default_rng(self.seed)
        n = self.samples
        speed_error = rng.standard_normal(n) * self.flywheel_speed_error_fraction
        start_xy = _disc(rng, n, self.start_error_in)
        dh = rng.uniform(-1.0, 1.0, n) * math.radians(self.start_error_deg)
        settle_xy = _disc(rng, n, self.settle_error_in)
        pose, start = np.asarray(pose_field, dtype=float), np.asarray(start_pose_field, dtype=float)
        vel = np.zeros(3) if vel_field is None else np.asarray(vel_field, dtype=float)
        cos, sin = np.cos(dh), np.sin(dh)

        def turned(v: np.ndarray) -> np.ndarray:
            return np.stack([cos * v[0] - sin * v[1], sin * v[0] + cos * v[1]], axis=-1)

        xy = start[:2] + start_xy + turned(pose[:2] - start[:2]) + settle_xy
        true_pose = np.column_stack([xy, pose[2] + dh])
        true_vel = np.column_stack([turned(vel[:2]), np.full(n, vel[2])])
        released = release_state_unchecked(true_pose, true_vel, ticks_per_s * (1.0 + speed_error), shooter)
        passed = ball_pass(
            released.launcher_xy_ft,
            true_pose[:, 2],
            np.asarray(released.speed_ft_s),
            np.asarray(goal.aim_xy_in) / IN_PER_FT,
            vel_field_ft_s=released.launcher_vel_in_per_s / IN_PER_FT,
            shooter=shooter,
        )
        return float(np.mean(scored(passed, goal, shooter)))


def _disc(rng: np.random.Generator, n: int, radius: float) -> np.ndarray:
    """``n`` points uniform in a disc of ``radius`` (n, 2)."""
    r = radius * np.sqrt(rng.uniform(size=n))
    angle = rng.uniform(-math.pi, math.pi, n)
    return np.stack([r * np.cos(angle), r * np.sin(angle)], axis=-1)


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
