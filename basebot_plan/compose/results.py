"""What :func:`~basebot_plan.compose.composer.compose` answers: the winner (its routine, file text, plan,
expected score and simulate's check), the best few routines found, and what the search cost."""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from pathlib import Path

from .._files import check_path, write_atomic
from ..errors import ParameterError
from ..routines.game import ScoreParts
from ..routines.records import RoutinePlan
from ..routines.routine import Routine
from ..simulate import MonteCarloReport
from .expected import ExpectedScore
from .search import Step


@dataclass(frozen=True)
class ComposedCandidate:
    """One of the best routines found, planned as its file.

    Attributes:
        summary: its sources in order (``"preload, goal_side, gate, leave"``).
        steps: its volleys (source, pose index, artifacts); park: whether it parks for LEAVE.
        duration_s: its plan's time (s); search_duration_s: the sum of its stages' times the search
            ranked it by (equal up to rounding).
        slack_s: the time limit less ``duration_s`` (s).
        expected: its expected score from its plan; score_parts: its plan's score, every artifact in.
        artifacts: how many it launches.
        fits: its plan passes every check within the time limit less the slack.
    """

    summary: str
    steps: tuple[Step, ...]
    park: bool
    duration_s: float
    search_duration_s: float
    slack_s: float
    expected: ExpectedScore
    score_parts: ScoreParts
    artifacts: int
    fits: bool

    def to_dict(self) -> dict:
        return {
            "summary": self.summary,
            "duration_s": self.duration_s,
            "search_duration_s": self.search_duration_s,
            "slack_s": self.slack_s,
            "expected": self.expected.to_dict(),
            "score_parts": self.score_parts.to_dict(),
            "artifacts": self.artifacts,
            "fits": self.fits,
        }


@dataclass(frozen=True)
class ComposeStats:
    """What the search did and where its time went (s): candidate poses, stages planned and reused,
    nodes expanded, children dropped by time and by the bound before their stage was planned, complete
    routines scored; planning stages, scoring (probabilities and expected points), the search's own
    bookkeeping, planning the best again as files, simulate's check, and the whole call."""

    poses: int
    stages_planned: int
    stages_reused: int
    nodes: int
    pruned_by_time: int
    pruned_by_bound: int
    completions: int
    leg_planning_s: float
    scoring_s: float
    search_s: float
    replanning_s: float
    check_s: float
    total_s: float

    def finished(self, check_s: float, total_s: float) -> ComposeStats:
        return dataclasses.replace(self, check_s=check_s, total_s=total_s)


@dataclass(frozen=True)
class ComposedRoutine:
    """The best routine compose found, or why none fits.

    Attributes:
        alliance, start, time_limit_s, slack_s, motif: as asked.
        routine: the winner as read back from :attr:`text` (``None`` when nothing fits).
        text: the winner's routine file (TOML, with a header saying how it was composed).
        plan: the winner's plan (:func:`~basebot_plan.routines.planner.plan_routine` of :attr:`routine`).
        expected: its expected score (:func:`~.expected.expected_score`).
        candidates: the best routines found, planned as their files, best first (the winner first).
        check: simulate's report on the winner (``None`` when no check was asked for).
        stats: what the search did and cost.
        poses: the candidate shot poses ``(x_in, y_in, heading_rad)`` a :class:`~.search.Step` indexes.
        from_pose: per source (``"preload"``, a spike row's name, ``"gate"``), the index of the pose shot
            from after it.
        reason: why nothing fits (``""`` when something does).
    """

    alliance: str
    start: str
    time_limit_s: float
    slack_s: float
    motif: str | None
    candidates: tuple[ComposedCandidate, ...]
    stats: ComposeStats
    poses: tuple[tuple[float, float, float], ...] = ()
    from_pose: dict[str, int] = dataclasses.field(default_factory=dict)
    routine: Routine | None = None
    text: str = ""
    plan: RoutinePlan | None = None
    expected: ExpectedScore | None = None
    check: MonteCarloReport | None = None
    reason: str = ""

    @property
    def feasible(self) -> bool:
        """True when a routine fits."""
        return self.routine is not None

    def write(self, path: str | os.PathLike) -> Path:
        """Write the winner's routine file to ``path`` (atomically).

        Raises:
            ParameterError: a bad path, or nothing fits (there is no routine to write; :attr:`reason`).
        """
        path = check_path(path, "path")
        if self.plan is None:
            raise ParameterError(f"no composed routine to write to {str(path)!r}: {self.reason}")
        data = self.text.encode("utf-8")
        return write_atomic(path, lambda handle: handle.write(data))

    def to_dict(self) -> dict:
        """The answer as JSON-able data: the winner's file and plan, the candidates, the check, the costs."""
        out = {
            "alliance": self.alliance,
            "start": self.start,
            "time_limit_s": self.time_limit_s,
            "slack_s": self.slack_s,
            "motif": self.motif,
            "feasible": self.feasible,
            "reason": self.reason,
            "candidates": [c.to_dict() for c in self.candidates],
            "stats": dataclasses.asdict(self.stats),
        }
        if self.plan is not None:
            out |= {
                "routine_file": self.text,
                "plan": self.plan.to_dict(),
                "expected": self.expected.to_dict(),
            }
        if self.check is not None:
            report = dataclasses.asdict(self.check)
            report.pop("results")
            out["check"] = report
        return out
