"""The routine between stops: each stage planned once by the real routine planner, and its time's lower
limit (README.md, "Composing routines").

With shots at rest, a routine stops at every volley: the planner's moving chain ends there
(docs/design.md §10), so what it plans after a volley depends only on the pose it stopped at and the
flywheel speed it left, and both follow from the volley's pose when that pose is given. A :class:`Stage`
(from a stop, through a source, to the next volley; or to the park) is therefore planned once, by
:func:`~basebot_plan.routines.planner.plan_routine` itself, on a routine of its own: from the stop's pose,
a volley there (which leaves the flywheel at that pose's speed, as the routine's volley does), the source
and the next volley; the stage's time is that plan's time after the first volley. The whole routine's
time is the sum of its stages' times (equal up to rounding, tests/test_compose.py).
"""

from __future__ import annotations

import math
import multiprocessing
import sys
import time
import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np

from ..field import Field
from ..params import RobotParams
from ..routines.planner import plan_routine
from ..routines.records import RoutinePlan
from ..routines.routine import MAX_TIME_LIMIT_S, GateVisit, Intake, Park, Routine, Shoot
from .bounds import min_time_s

PRELOAD = "preload"
"""The source of the first volley: what the robot starts with."""
GATE = "gate"
"""The source of a gate cycle (:class:`~basebot_plan.routines.routine.GateVisit`)."""
PARK = "park"
"""The last stage: off the launch zones for LEAVE (``Park("leave")``)."""
START = -1
"""The pose index of the routine's start."""


@dataclass(frozen=True)
class Stage:
    """From one stop to the next.

    Attributes:
        start: the index of the pose it starts at (a volley's), or :data:`START`.
        source: :data:`PRELOAD`, a spike row's name, :data:`GATE` or :data:`PARK`.
        end: the index of the volley's pose (:data:`START` for the park).
        balls: how many the volley launches (0 for the park).
    """

    start: int
    source: str
    end: int
    balls: int


@dataclass(frozen=True)
class StageTime:
    """A stage as planned: its time (s), the first failing check's message (``""``: none) and, for the
    park, whether it earns LEAVE."""

    duration_s: float
    failure: str
    leaves: bool


@dataclass(frozen=True)
class Setting:
    """What every stage shares: the field, the robot, the alliance, the start pose's name and the
    preload (count and colours)."""

    field: Field
    robot: RobotParams
    alliance: str
    start: str
    preloaded: int
    preload_colours: str


class StagePlanner:
    """Plans stages on demand, each once (:meth:`times`), in ``workers`` processes when there are more
    than one (forked on Linux, spawned elsewhere, as :func:`~basebot_plan.simulate.simulate` does); the
    times do not depend on ``workers``. ``poses``: the candidate shot poses ``(x_in, y_in, heading_rad)``,
    by index. Use it as a context manager, so that its processes end."""

    def __init__(
        self,
        setting: Setting,
        poses: Sequence[tuple[float, float, float]],
        workers: int = 1,
        on_planned: Callable[[int], None] | None = None,
    ):
        self.setting, self.poses, self.workers = setting, tuple(poses), workers
        self.on_planned = on_planned
        self.times_by_stage: dict[Stage, StageTime] = {}
        self.reused = 0
        self.planning_s = 0.0
        self._pool: ProcessPoolExecutor | None = None
        s = setting
        self._start = s.field.start_pose(s.start, s.alliance)
        self._rows = {r.name: r for r in s.field.spike_rows if r.alliance == s.alliance}
        self._gate = s.field.gate(s.alliance)

    def __enter__(self) -> StagePlanner:
        return self

    def __exit__(self, *exc: object) -> None:
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None

    def xy(self, index: int) -> np.ndarray:
        """Where pose ``index`` (or :data:`START`) is, (2,) in."""
        return self._start[:2] if index == START else np.array(self.poses[index][:2])

    def routine(self, stage: Stage) -> Routine:
        """The routine whose plan gives ``stage`` (module doc)."""
        s = self.setting
        capacity = s.robot.intake.capacity
        source = {PRELOAD: None, PARK: Park("leave"), GATE: GateVisit()}.get(
            stage.source, Intake(stage.source)
        )
        tail = () if source is None else (source,)
        if stage.source != PARK:
            tail += (Shoot(stage.balls, self.poses[stage.end]),)
        if stage.start == START:
            preloaded = s.preloaded if stage.source == PRELOAD else 0
            colours = s.preload_colours if stage.source == PRELOAD else ""
            return Routine(
                "stage",
                s.alliance,
                s.start,
                tail,
                time_limit_s=MAX_TIME_LIMIT_S,
                preloaded=preloaded,
                preload_colours=colours,
            )
        pose = self.poses[stage.start]
        actions = (Shoot(capacity, pose), *tail)
        return Routine("stage", s.alliance, pose, actions, time_limit_s=MAX_TIME_LIMIT_S, preloaded=capacity)

    def times(self, stages: Sequence[Stage]) -> list[StageTime]:
        """Each stage's :class:`StageTime`, planning those not planned before (all at once, in the pool)."""
        todo = list(dict.fromkeys(s for s in stages if s not in self.times_by_stage))
        self.reused += len(stages) - len(todo)
        if todo:
            began = time.perf_counter()
            tasks = [
                (self.routine(s), self.setting.field, self.setting.robot, s.start != START) for s in todo
            ]
            if self.workers > 1 and len(tasks) > 1:
                results = list(self._executor().map(_plan_stage, tasks))
            else:
                results = [_plan_stage(t) for t in tasks]
            self.times_by_stage.update(zip(todo, results, strict=True))
            self.planning_s += time.perf_counter() - began
            if self.on_planned is not None:
                self.on_planned(len(todo))
        return [self.times_by_stage[s] for s in stages]

    def plans(self, routines: Sequence[Routine]) -> list[RoutinePlan]:
        """Each whole routine's plan (in the pool), as :func:`~basebot_plan.routines.planner.plan_routine`
        gives it."""
        tasks = [(r, self.setting.field, self.setting.robot) for r in routines]
        if self.workers > 1 and len(tasks) > 1:
            return list(self._executor().map(_plan_whole, tasks))
        return [_plan_whole(t) for t in tasks]

    def _executor(self) -> ProcessPoolExecutor:
        if self._pool is None:
            method = "fork" if sys.platform == "linux" else "spawn"
            sys.stdout.flush()
            sys.stderr.flush()
            context = multiprocessing.get_context(method)
            self._pool = ProcessPoolExecutor(max_workers=self.workers, mp_context=context)
            with warnings.catch_warnings():  # idle BLAS threads only (simulate's module doc, "Workers")
                warnings.filterwarnings("ignore", "This process .* is multi-threaded", DeprecationWarning)
                self._pool.submit(int).result()  # fork the workers now, with the warning filtered
        return self._pool

    def lower_bound_s(self, stage: Stage) -> float:
        """A lower limit of ``stage``'s time (s), from :func:`~.bounds.min_time_s` over straight lines:

        - a spike row: to within the footprint's half diagonal R of the row's first artifact from rest,
          arriving at no more than the row's cap; along the row, from its first artifact to its last, at
          the cap (ASSUMPTION: the intake is one point of the robot, passing over every artifact); from
          within R of its last artifact to the volley, leaving at the cap, to rest;
        - the gate: to its push pose from rest to rest, the last ``approach_slow_in`` at the approach cap;
          the push; the collecting pass at its cap to rest; the wait; on to the volley, rest to rest;
        - the preload: from the start to the volley, rest to rest; the park: 0;

        plus ``feed_time_per_artifact_s`` per artifact launched.
        """
        robot = self.setting.robot
        if stage.source == PARK:
            return 0.0
        start, end = self.xy(stage.start), self.xy(stage.end)
        feed = stage.balls * robot.shooter.feed_time_per_artifact_s
        if stage.source == PRELOAD:
            return min_time_s(_dist(start, end), robot) + feed
        if stage.source == GATE:
            g = self._gate
            push, collect = np.array(g.push_pose_field[:2]), np.array(g.collect_pose_field[:2])
            d = _dist(start, push)
            slow = min(d, g.approach_slow_in)
            to_push = min_time_s(d - slow, robot, end_speed_in_per_s=g.approach_speed_in_per_s)
            to_push += slow / g.approach_speed_in_per_s
            collecting = min_time_s(_dist(push, collect), robot, cap_in_per_s=g.collect_speed_in_per_s)
            out = min_time_s(_dist(collect, end), robot)
            return to_push + g.push_time_s + collecting + g.collect_wait_s + out + feed
        balls = self._rows[stage.source].ball_positions
        order = np.argsort(np.abs(balls[:, 1]))  # the pass meets them from the field centre to the wall
        first, last = balls[order[0]], balls[order[-1]]
        cap, reach = Intake(stage.source).speed_in_per_s, robot.footprint.half_diagonal_in
        into = min_time_s(_dist(start, first) - reach, robot, end_speed_in_per_s=cap)
        along = _dist(first, last) / cap
        out = min_time_s(_dist(last, end) - reach, robot, start_speed_in_per_s=cap)
        return into + along + out + feed


def _dist(a: np.ndarray, b: np.ndarray) -> float:
    return float(math.hypot(*(np.asarray(a) - np.asarray(b))))


def _plan_whole(task: tuple[Routine, Field, RobotParams]) -> RoutinePlan:
    routine, field, robot = task
    return plan_routine(routine, field=field, robot=robot)


def _plan_stage(task: tuple[Routine, Field, RobotParams, bool]) -> StageTime:
    """Plan one stage's routine (a top-level function, so that a spawned worker can call it); with
    ``after_first``, its time is the plan's after the first action (the volley that sets the stop up)."""
    routine, field, robot, after_first = task
    plan = plan_routine(routine, field=field, robot=robot)
    duration = plan.total_time_s - (plan.timeline[0].end_s if after_first else 0.0)
    failure = plan.checks[0].message if plan.checks else ""
    return StageTime(duration, failure, plan.score_parts.leave > 0)
