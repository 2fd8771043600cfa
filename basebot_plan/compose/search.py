"""Branch and bound over what the routine does and in which order (README.md, "Composing routines").

A routine is the preload's volley, then cycles of a source (a spike row, each once; the gate, while the
ramp holds something) and a volley of what it gave, then the park or not. Each volley is shot from one
of the candidate poses: the shot planner's from the source just visited, or the one toward the next
source (which then commits the next cycle to that source). A node is the robot at rest after a volley;
its children are the cycles it can take next, each a :class:`~.stages.Stage` whose time the real planner
gives (:class:`~.stages.StagePlanner`). Depth first, children in order of their end time; a child is
dropped, before its stage is planned, when the clock plus its stage's lower limit leaves no time, or when
its score's upper bound cannot beat the best routine found (on expected score, then time).

The upper bound: the expected points already certain (classified and overflow), plus, for the time left
after the child's lower limit, the most artifacts that the remaining sources could give if every cycle
took only its lower limit (the cheapest first, each giving the robot's capacity, each artifact its feed
time), each at the largest probability of any candidate pose and the larger of the CLASSIFIED and
OVERFLOW points; plus PATTERN for every slot the final ramp could hold, and LEAVE.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

from ..errors import GameRuleError
from ..field import ScoringPoints, SpikeRow
from ..routines.game import GameState, Volley
from .expected import ExpectedScore, expected_points
from .stages import GATE, PARK, PRELOAD, START, Stage, StagePlanner

_EPS = 1e-9


@dataclass(frozen=True)
class Step:
    """One volley and where its artifacts came from: ``source`` (:data:`~.stages.PRELOAD`, a spike row's
    name or :data:`~.stages.GATE`), the candidate pose's index and how many it launches."""

    source: str
    pose: int
    balls: int


@dataclass(frozen=True)
class Candidate:
    """A complete routine the search found: its steps, whether it parks for LEAVE, its time (the sum of
    its stages', s), its expected score and the game's state at its end."""

    steps: tuple[Step, ...]
    park: bool
    duration_s: float
    expected: ExpectedScore
    game: GameState

    @property
    def artifacts(self) -> int:
        """How many artifacts it launches."""
        return sum(s.balls for s in self.steps)

    def order(self) -> tuple:
        """What it does, without where it shoots from: the sources in order, and the park."""
        return (tuple(s.source for s in self.steps), self.park)

    def rank(self) -> tuple:
        """The search's order: higher expected score, then quicker, then the steps (a fixed tie-break)."""
        key = tuple((s.source, s.pose) for s in self.steps)
        return (-round(self.expected.total, 9), round(self.duration_s, 9), key, not self.park)


@dataclass(frozen=True)
class Space:
    """What the search chooses among.

    Attributes:
        budget_s: the time a routine must fit in (the time limit less the slack), s.
        rows: the spike rows it may pick up.
        max_gate_visits: the most gate cycles (``None``: as many as fit).
        from_pose: per source (:data:`~.stages.PRELOAD`, each row, :data:`~.stages.GATE`), the index of
            the pose shot from after it, if it has one.
        toward_pose: per source, the index of the pose toward it (shot from before it), if any.
        probability: per pose, an artifact's scoring probability from there.
        points, motif, capacity, ramp_capacity: the game's points, the motif (or ``None``), the robot's
            capacity and the ramp's.
        preload: the robot's colours at the start.
        spike_rows: the alliance's spike rows, by name.
    """

    budget_s: float
    rows: tuple[str, ...]
    max_gate_visits: int | None
    from_pose: dict[str, int]
    toward_pose: dict[str, int]
    probability: tuple[float, ...]
    points: ScoringPoints
    motif: str | None
    capacity: int
    ramp_capacity: int
    preload: str
    spike_rows: dict[str, SpikeRow]


@dataclass
class SearchStats:
    """What the search did: nodes expanded, children dropped by time and by the score bound before
    their stage was planned, complete routines scored, and the seconds spent scoring."""

    nodes: int = 0
    pruned_by_time: int = 0
    pruned_by_bound: int = 0
    completions: int = 0
    scoring_s: float = 0.0


@dataclass(frozen=True)
class _Node:
    pose: int
    game: GameState
    clock_s: float
    steps: tuple[Step, ...]
    events: tuple[tuple[Volley, tuple[float, ...]] | None, ...]
    gates: int
    commit: str | None  # the next source, when the last volley was shot toward it


class Search:
    """One branch-and-bound search over ``space`` (module doc), its stages planned by ``stages``;
    :meth:`run` returns the best ``keep`` routines found, best first."""

    def __init__(self, space: Space, stages: StagePlanner, keep: int):
        self.space, self.stages, self.keep = space, stages, keep
        self.best: list[Candidate] = []
        self.stats = SearchStats()
        p_max = max(space.probability, default=0.0)
        pts = space.points
        self._artifact_ub = p_max * max(pts.classified, pts.overflow)
        self._pattern_ub = p_max * pts.pattern if space.motif else 0.0
        poses = range(len(stages.poses))
        sources = [*space.rows, GATE]
        self._cycle_lb = {  # the least time of a cycle from each source, its feed left out
            s: min(stages.lower_bound_s(Stage(a, s, b, 0)) for a in [START, *poses] for b in poses)
            for s in sources
        }

    def run(self) -> list[Candidate]:
        space = self.space
        root = _Node(START, GameState(held=space.preload), 0.0, (), (), 0, None)
        if space.preload:
            self._expand(root, [PRELOAD])
        else:
            self._expand(root, self._sources(root))
        return self.best

    # --- the tree --------------------------------------------------------------------------------

    def _sources(self, node: _Node) -> list[str]:
        """The sources the robot may visit next from ``node``."""
        if node.commit is not None:
            return [node.commit]
        space, game = self.space, node.game
        out = [r for r in space.rows if r not in game.rows_taken]
        if game.ramp and (space.max_gate_visits is None or node.gates < space.max_gate_visits):
            out.append(GATE)
        return out

    def _expand(self, node: _Node, sources: list[str]) -> None:
        self.stats.nodes += 1
        children = []
        for source in sources:
            children += self._children(node, source)
        survivors = []
        for child, stage in children:
            lb = self.stages.lower_bound_s(stage)
            if node.clock_s + lb > self.space.budget_s + _EPS:
                self.stats.pruned_by_time += 1
            elif not self._promising(child, node.clock_s + lb):
                self.stats.pruned_by_bound += 1
            else:
                survivors.append((child, stage))
        timed = self.stages.times([stage for _, stage in survivors])
        ready = []
        for (child, _), t in zip(survivors, timed, strict=True):
            clock = node.clock_s + t.duration_s
            if not t.failure and clock <= self.space.budget_s + _EPS:
                ready.append(replace(child, clock_s=clock))
        for child in sorted(ready, key=lambda c: (c.clock_s, [(s.source, s.pose) for s in c.steps])):
            if not self._promising(child, child.clock_s):
                self.stats.pruned_by_bound += 1
                continue
            self._complete(child)
            self._expand(child, self._sources(child))

    def _children(self, node: _Node, source: str) -> list[tuple[_Node, Stage]]:
        """The cycles from ``node`` through ``source``: one per pose its volley may be shot from, each with
        its stage (the child's clock is the parent's until the stage is planned)."""
        space, game = self.space, node.game
        index = 2 * len(node.steps)
        try:
            if source == GATE:
                game = game.open_gate(space.capacity, index, GATE)
            elif source != PRELOAD:
                game = game.intake_row(space.spike_rows[source], space.capacity, index, source)
        except GameRuleError:
            return []
        balls = len(game.held)
        if balls == 0:
            return []
        game = game.launch(balls, space.ramp_capacity, index + 1, "shoot")
        gates = node.gates + (source == GATE)
        bare = _Node(node.pose, game, node.clock_s, node.steps, node.events, gates, None)
        options = [] if source not in space.from_pose else [(space.from_pose[source], None)]
        for nxt in self._sources(bare):
            pose = space.toward_pose.get(nxt)
            if pose is not None and pose not in [p for p, _ in options]:
                options.append((pose, nxt))
        out = []
        for pose, commit in options:
            step = Step(source, pose, balls)
            events = (
                *node.events,
                *([None] if source == GATE else []),
                (game.volleys[-1], (space.probability[pose],) * balls),
            )
            child = _Node(pose, game, node.clock_s, (*node.steps, step), events, gates, commit)
            out.append((child, Stage(node.pose, source, pose, balls)))
        return out

    # --- scores and bounds -----------------------------------------------------------------------

    def _complete(self, node: _Node) -> None:
        """Score ``node`` as a routine's end: with the park where it fits and clears the field (and could
        rank), else without."""
        parked = False
        if self._could_rank(self._score(node, True).total, node.clock_s):
            (park,) = self.stages.times([Stage(node.pose, PARK, START, 0)])
            clock = node.clock_s + park.duration_s
            if not park.failure and clock <= self.space.budget_s + _EPS:
                parked = True
                self._offer(Candidate(node.steps, True, clock, self._score(node, park.leaves), node.game))
        if not parked:
            self._offer(Candidate(node.steps, False, node.clock_s, self._score(node, False), node.game))

    def _score(self, node: _Node, leaves: bool) -> ExpectedScore:
        began = time.perf_counter()
        score = expected_points(node.events, self.space.points, self.space.motif, leaves)
        self.stats.scoring_s += time.perf_counter() - began
        return score

    def _offer(self, candidate: Candidate) -> None:
        """Keep ``candidate`` among the best ``keep``, one per order of sources (and park or not)."""
        self.stats.completions += 1
        order = candidate.order()
        rivals = [c for c in self.best if c.order() == order]
        if rivals and rivals[0].rank() <= candidate.rank():
            return
        kept = [c for c in self.best if c.order() != order]
        self.best = sorted([*kept, candidate], key=Candidate.rank)[: self.keep]

    def _could_rank(self, score_ub: float, clock_lb_s: float) -> bool:
        """Whether a routine scoring at most ``score_ub`` and taking at least ``clock_lb_s`` could beat
        the best found (on score, then time)."""
        if not self.best:
            return True
        best = self.best[0]
        top = best.expected.total
        return score_ub > top + _EPS or (score_ub > top - _EPS and clock_lb_s < best.duration_s - _EPS)

    def _promising(self, node: _Node, clock_lb_s: float) -> bool:
        """The upper bound of any routine through ``node`` at ``clock_lb_s`` or later (module doc) could
        beat the best found."""
        space = self.space
        certain = self._score(node, False)
        artifacts = self._future_artifacts(node, space.budget_s - clock_lb_s)
        slots = min(space.ramp_capacity, len(node.game.ramp) + artifacts)
        bound = (
            certain.classified
            + certain.overflow
            + artifacts * self._artifact_ub
            + slots * self._pattern_ub
            + space.points.leave
        )
        return self._could_rank(bound, clock_lb_s)

    def _future_artifacts(self, node: _Node, left_s: float) -> int:
        """The most artifacts the sources left could give in ``left_s`` (module doc)."""
        space, feed = self.space, self.stages.setting.robot.shooter.feed_time_per_artifact_s
        rows = sorted(self._cycle_lb[r] for r in space.rows if r not in node.game.rows_taken)
        gate = self._cycle_lb[GATE]
        gates_left = None if space.max_gate_visits is None else space.max_gate_visits - node.gates
        artifacts, used = 0, 0.0
        while True:
            options = rows[:1] + ([gate] if gates_left is None or gates_left > 0 else [])
            if not options:
                return artifacts
            cost = min(options)
            if used + cost + feed > left_s + _EPS:
                return artifacts
            if rows and cost == rows[0]:
                rows.pop(0)
            elif gates_left is not None:
                gates_left -= 1
            k = min(space.capacity, int((left_s - used - cost + _EPS) // feed))
            artifacts += k
            used += cost + k * feed
