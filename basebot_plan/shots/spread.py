"""A fast model of a shot's scoring probability, stopped or on the move, on fixed draws of the errors
that move it: what the routine planner weighs a volley on the move with, and what ``compose`` scores
routines with.

The spread of a shot (:class:`ShotModel`) is :mod:`basebot_plan.simulate`'s: the same release state
(:func:`~basebot_plan.shots.moving.release_state_unchecked`: the launcher point and its velocity, robot
rotation included), the same flight (:func:`~basebot_plan.shots.flight.ball_pass`) and the same test of the
opening (:func:`~basebot_plan.shots.flight.scored`), on a fixed set of ``samples`` draws (the same draws for
every release, so two poses are compared on common random numbers) of the errors that move a shot there:

- the flywheel's speed at release, ``ticks (1 + f e)``, e ~ N(0, 1), f = ``flywheel_speed_error_fraction``;
- the start error the localizer never learns of: a position uniform in a disc of ``start_error_in`` and a
  heading U(-start_error_deg, start_error_deg). The follower drives the estimated pose onto the plan, so
  the robot truly stands at ``S + e + R(dh) (P - S)`` with heading ``P_h + dh`` and moves at
  ``R(dh) v`` (S the planned start, P and v the planned release pose and velocity): the heading error
  turns the whole drive about the start;
- ``settle_error_in``: the tracking error at release (uniform in a disc).

The tracking velocity error at release is left out: measured on the three-row routine fired on the move
(16 runs of ``simulate``'s drawn robots), it is 0.4 in/s at the median and 1.0 in/s at the 95th
percentile, which moves the artifact about 0.5 in at the opening, against 1.1 in and 2.2 in of position
error, which the start and settle errors above stand for.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._checks import in_range, integer_in
from ..field import Goal
from ..geometry import uniform_disc
from ..params import IN_PER_FT, ShooterParams
from .flight import FLYWHEEL_SPEED_ERROR_FRACTION, ball_pass, scored
from .moving import release_state_unchecked

MAX_SAMPLES = 100_000
"""The most draws :class:`ShotModel` may take."""


@dataclass(frozen=True)
class ShotModel:
    """The spread of a shot, stopped or on the move (module doc), estimated on ``samples`` fixed draws.

    Attributes:
        flywheel_speed_error_fraction: relative std of the flywheel speed at release, in [0, 0.5]
            (:data:`~basebot_plan.shots.flight.FLYWHEEL_SPEED_ERROR_FRACTION`, simulate's default).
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
        start_xy = uniform_disc(rng, n, self.start_error_in)
        dh = rng.uniform(-1.0, 1.0, n) * math.radians(self.start_error_deg)
        settle_xy = uniform_disc(rng, n, self.settle_error_in)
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
