"""Compose the best routine: what to do in the 30 s, in which order, shot from where (README.md,
"Composing routines").

:func:`compose` answers "what is the most this robot can score in AUTO from this start?": it builds the
candidate shot poses (the shot planner's), searches the orders of the sources by branch and bound
(:mod:`.search`) with every stage planned once by the real planner (:mod:`.stages`), plans the best few
again as the routine files they are (:mod:`.routine_text`, read back by
:func:`~basebot_plan.routines.routine_file.routine_from_mapping`) and ranks them by those plans, then
checks the winner with :func:`~basebot_plan.simulate.simulate`. Infeasible (nothing fits) is an answer
with a reason.
"""

from __future__ import annotations

import math
import time
import tomllib
from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

from .._checks import in_range, integer_in, optional_instance
from ..errors import BasebotError, ParameterError
from ..field import ALLIANCES, Field, load_field
from ..params import RobotParams
from ..routines.routine import DEFAULT_PRELOAD_COLOURS, MAX_TIME_LIMIT_S
from ..routines.routine_file import routine_from_mapping
from ..shots.feasibility import shot_feasibility
from ..shots.planner import shot_planner_for
from ..shots.spread import ShotModel
from ..simulate import MAX_RUNS, MAX_WORKERS, simulate
from .defaults import DEFAULT_CHECK_RUNS, DEFAULT_SLACK_S
from .expected import expected_score
from .results import ComposedCandidate, ComposedRoutine, ComposeStats
from .routine_text import routine_text, summary
from .search import Candidate, Search, Space
from .stages import GATE, PRELOAD, Setting, StagePlanner

SAME_POSE_IN = 0.5
"""Two candidate shot poses closer than this (in) are one."""
_FIT_TOL_S = 1e-6


def compose(
    field: Field | None = None,
    robot: RobotParams | None = None,
    alliance: str = "red",
    start: str = "goal_side",
    *,
    motif: str | None = None,
    slack_s: float = DEFAULT_SLACK_S,
    time_limit_s: float = 30.0,
    preloaded: int = 3,
    rows: tuple[str, ...] | None = None,
    max_gate_visits: int | None = None,
    toward_next: bool = True,
    shot_model: ShotModel | None = None,
    keep: int = 3,
    check_runs: int = DEFAULT_CHECK_RUNS,
    check_seed: int = 0,
    workers: int = 1,
    progress: bool = False,
    command: str | None = None,
) -> ComposedRoutine:
    """The routine with the highest expected score that fits in ``time_limit_s - slack_s`` (module doc).

    Args:
        field: the field (the DECODE field by default); robot: the robot (the tuned BaseBot).
        alliance: ``"red"`` or ``"blue"``; start: a start pose's name in the field file.
        motif: the obelisk's motif PATTERN is scored against (``None``: no PATTERN).
        slack_s: the time left unused (s), in [0, time_limit_s); :data:`DEFAULT_SLACK_S`.
        time_limit_s: the autonomous period (s), in [1, 600].
        preloaded: artifacts held at the start, in [0, the robot's capacity] (colours
            :data:`~basebot_plan.routines.routine.DEFAULT_PRELOAD_COLOURS`).
        rows: the spike rows it may pick up (the alliance's, all by default).
        max_gate_visits: the most gate cycles, in [0, 20] (``None``: as many as fit).
        toward_next: a volley may also be shot from the shot planner's pose toward the next source.
        shot_model: the spread of a shot (:class:`~basebot_plan.shots.spread.ShotModel`'s defaults).
        keep: how many of the best routines found are planned again and listed, in [1, 50].
        check_runs: the winner's :func:`~basebot_plan.simulate.simulate` runs (0: no check),
            :data:`DEFAULT_CHECK_RUNS`.
        check_seed: their seed; workers: processes for the stages and the check, in [1, 256].
        progress: progress bars on stderr (tqdm).
        command: the command line to name in the file's header (``None``: this call).

    Returns:
        A :class:`~.results.ComposedRoutine` (``feasible`` False, with ``reason``, when nothing fits).

    Raises:
        ParameterError: a bad argument, naming it, its value and what was expected.
    """
    began = time.perf_counter()
    request = _request(
        field, robot, alliance, start, motif, slack_s, time_limit_s, preloaded, rows, max_gate_visits,
        toward_next, shot_model, keep, check_runs, workers, command,
    )  # fmt: skip
    field, setting = request.setting.field, request.setting
    candidates, space, scoring_s = _search_space(request)
    poses = tuple(pose for pose, _ in candidates.poses)

    def text(candidate: Candidate, header: list[str]) -> str:
        return _text(request, candidates, candidate, header)

    bar = tqdm(desc="composing: legs planned", unit="leg", disable=not progress, leave=False)
    with bar, StagePlanner(setting, poses, request.workers, on_planned=bar.update) as stages:
        search = Search(space, stages, request.keep)
        found = search.run()
        searched_s = time.perf_counter() - began
        replan_began = time.perf_counter()
        routines = [
            routine_from_mapping(tomllib.loads(text(c, [])), "<composed routine>", field) for c in found
        ]
        plans = stages.plans(routines)
    ranked = _ranked(found, routines, plans, request)
    replanning_s = time.perf_counter() - replan_began
    listed = _listed(ranked, request.time_limit_s)
    stats = _stats(len(poses), stages, search, searched_s, scoring_s, replanning_s)
    base = dict(
        alliance=alliance,
        start=start,
        time_limit_s=request.time_limit_s,
        slack_s=request.slack_s,
        motif=request.motif,
        poses=poses,
        from_pose=candidates.from_pose,
    )
    if not ranked or not ranked[0][4]:
        reason = _why_nothing_fits(ranked, request.budget, request.time_limit_s, request.slack_s, len(poses))
        return ComposedRoutine(**base, candidates=listed, stats=stats, reason=reason)
    winner, routine, plan, expected, _ = ranked[0]
    check_began = time.perf_counter()
    check = None
    if request.check_runs:
        check = simulate(
            plan, runs=request.check_runs, seed=check_seed, workers=request.workers, progress=progress
        )
    header = _header(
        request.command, alliance, start, request.time_limit_s, request.slack_s, plan, expected, winner, check
    )
    stats = stats.finished(time.perf_counter() - check_began, time.perf_counter() - began)
    return ComposedRoutine(
        **base,
        routine=routine,
        text=text(winner, header),
        plan=plan,
        expected=expected,
        candidates=listed,
        check=check,
        stats=stats,
    )


@dataclass(frozen=True)
class _Request:
    """:func:`compose`'s arguments, checked, and what follows from them."""

    setting: Setting
    motif: str | None
    time_limit_s: float
    slack_s: float
    budget: float
    rows: tuple[str, ...]
    max_gate_visits: int | None
    toward_next: bool
    model: ShotModel
    keep: int
    check_runs: int
    workers: int
    command: str


def _request(
    field, robot, alliance, start, motif, slack_s, time_limit_s, preloaded, rows, max_gate_visits,
    toward_next, shot_model, keep, check_runs, workers, command,
) -> _Request:  # fmt: skip
    """:func:`compose`'s arguments checked in order (a ParameterError naming the first bad one)."""
    field = load_field() if field is None else optional_instance(field, Field, "field", "load_field()")
    robot = optional_instance(robot, RobotParams, "robot") or RobotParams()
    if alliance not in ALLIANCES:
        raise ParameterError(f"alliance must be one of {list(ALLIANCES)}, got {alliance!r}")
    starts = [p.name for p in field.start_poses if p.alliance == alliance]
    if start not in starts:
        raise ParameterError(f"start must be one of {starts} ({alliance}'s start poses), got {start!r}")
    motif = None if motif is None else field.rules.motif(motif)
    time_limit_s = in_range(time_limit_s, "time_limit_s", 1.0, MAX_TIME_LIMIT_S, "s")
    slack_s = in_range(slack_s, "slack_s", 0.0, time_limit_s, "s")
    if slack_s >= time_limit_s:
        raise ParameterError(f"slack_s must be less than time_limit_s ({time_limit_s:g} s), got {slack_s:g}")
    preloaded = integer_in(preloaded, "preloaded", 0, robot.intake.capacity)
    spike_rows = [r.name for r in field.spike_rows if r.alliance == alliance]
    rows = tuple(spike_rows) if rows is None else tuple(rows)
    for i, row in enumerate(rows):
        if row not in spike_rows:
            raise ParameterError(f"rows[{i}] must be one of {spike_rows}, got {row!r}")
    if max_gate_visits is not None:
        max_gate_visits = integer_in(max_gate_visits, "max_gate_visits", 0, 20)
    if not isinstance(toward_next, bool):
        raise ParameterError(f"toward_next must be True or False, got {toward_next!r}")
    model = optional_instance(shot_model, ShotModel, "shot_model") or ShotModel()
    keep = integer_in(keep, "keep", 1, 50)
    check_runs = integer_in(check_runs, "check_runs", 0, MAX_RUNS)
    workers = integer_in(workers, "workers", 1, MAX_WORKERS)
    colours = DEFAULT_PRELOAD_COLOURS[:preloaded].ljust(preloaded, "P")
    command = command or (
        f"basebot_plan.compose.compose(alliance={alliance!r}, start={start!r}, motif={motif!r}, "
        f"slack_s={slack_s:g})"
    )
    return _Request(
        Setting(field, robot, alliance, start, preloaded, colours),
        motif,
        time_limit_s,
        slack_s,
        time_limit_s - slack_s,
        rows,
        max_gate_visits,
        toward_next,
        model,
        keep,
        check_runs,
        workers,
        command,
    )


def _search_space(request: _Request) -> tuple:
    """The candidate shot poses, the search's space (each pose's scoring probability from the shot
    model) and the time that scoring took (s)."""
    setting = request.setting
    field, robot, alliance = setting.field, setting.robot, setting.alliance
    candidates = _candidate_poses(setting, request.rows, request.toward_next)
    poses = tuple(pose for pose, _ in candidates.poses)
    began = time.perf_counter()
    goal, start_pose = field.goal(alliance), field.start_pose(setting.start, alliance)
    probability = tuple(
        request.model.probability(np.array(p), _ticks(setting, p), start_pose, goal, robot.shooter)
        for p in poses
    )
    scoring_s = time.perf_counter() - began
    space = Space(
        request.budget,
        request.rows,
        request.max_gate_visits,
        candidates.from_pose,
        candidates.toward_pose,
        probability,
        field.points,
        request.motif,
        robot.intake.capacity,
        field.rules.ramp_capacity,
        setting.preload_colours,
        {r.name: r for r in field.spike_rows if r.alliance == alliance},
    )
    return candidates, space, scoring_s


def _text(request: _Request, candidates, candidate: Candidate, header: list[str]) -> str:
    """``candidate`` as its routine file, with ``header``."""
    setting = request.setting
    return routine_text(
        header=header,
        alliance=setting.alliance,
        start=setting.start,
        time_limit_s=request.time_limit_s,
        preloaded=setting.preloaded,
        preload_colours=setting.preload_colours,
        motif=request.motif,
        steps=candidate.steps,
        park=candidate.park,
        poses=tuple(pose for pose, _ in candidates.poses),
        pose_labels=[label for _, label in candidates.poses],
    )


def _stats(n_poses, stages, search, searched_s, scoring_s, replanning_s) -> ComposeStats:
    """What the search cost, before the simulate check."""
    return ComposeStats(
        n_poses,
        len(stages.times_by_stage),
        stages.reused,
        search.stats.nodes,
        search.stats.pruned_by_time,
        search.stats.pruned_by_bound,
        search.stats.completions,
        stages.planning_s,
        scoring_s + search.stats.scoring_s,
        searched_s - stages.planning_s - scoring_s - search.stats.scoring_s,
        replanning_s,
        0.0,
        0.0,
    )


def _ranked(found: list[Candidate], routines: list, plans: list, request: _Request) -> list[tuple]:
    """The candidates re-planned as their routine files, each as (candidate, routine, plan, expected
    score, fits), best first: those that fit, then by expected score, then by time."""
    ranked = []
    for candidate, routine, plan in zip(found, routines, plans, strict=True):
        expected = expected_score(plan, request.model)
        fits = plan.feasible and plan.total_time_s <= request.budget + _FIT_TOL_S
        ranked.append((candidate, routine, plan, expected, fits))
    ranked.sort(key=lambda r: (not r[4], -round(r[3].total, 9), round(r[2].total_time_s, 9)))
    return ranked


def _listed(ranked: list[tuple], time_limit_s: float) -> tuple[ComposedCandidate, ...]:
    """The ranked candidates as the result lists them."""
    return tuple(
        ComposedCandidate(
            summary(c.steps, c.park),
            c.steps,
            c.park,
            plan.total_time_s,
            c.duration_s,
            time_limit_s - plan.total_time_s,
            expected,
            plan.score_parts,
            c.artifacts,
            fits,
        )
        for c, _, plan, expected, fits in ranked
    )


@dataclass(frozen=True)
class _Poses:
    """The candidate shot poses ``((x_in, y_in, heading_rad), label)`` by index, and per source the index
    of the one shot from after it and of the one toward it."""

    poses: tuple[tuple[tuple[float, float, float], str], ...]
    from_pose: dict[str, int]
    toward_pose: dict[str, int]


def _candidate_poses(setting: Setting, rows: tuple[str, ...], toward_next: bool) -> _Poses:
    """The shot planner's poses (README.md, "Composing routines"): from the start (the
    flywheel at rest), and with the flywheel at that volley's speed from where the robot leaves each
    source (a row's wall end facing the wall, the gate's collect pose) and, with ``toward_next``, from
    where it enters it (a row's centre end, the gate's push pose). Each is rounded to 0.01 in, faces the
    aim point to 0.01 deg and is kept when it passes
    :func:`~basebot_plan.shots.feasibility.shot_feasibility`."""
    field, robot, alliance = setting.field, setting.robot, setting.alliance
    goal, zone_rule = field.goal(alliance), field.rules.zone_rule
    planner = shot_planner_for(field, robot, goal, zone_rule)
    poses: list[tuple[float, float, float]] = []
    labels: list[list[str]] = []

    def add(anchor: np.ndarray, ticks: float, label: str) -> int | None:
        try:
            xy = planner.plan(anchor, current_ticks_per_s=ticks).pose_field[:2]
        except BasebotError:
            return None
        x, y = round(float(xy[0]), 2), round(float(xy[1]), 2)
        heading_deg = round(math.degrees(math.atan2(goal.aim_xy_in[1] - y, goal.aim_xy_in[0] - x)), 2)
        pose = (x, y, math.radians(heading_deg))
        if not shot_feasibility(
            np.array(pose), goal=goal, field=field, robot=robot, zone_rule=zone_rule
        ).feasible:
            return None
        for i, other in enumerate(poses):
            if math.hypot(x - other[0], y - other[1]) < SAME_POSE_IN:
                labels[i].append(label)
                return i
        poses.append(pose)
        labels.append([label])
        return len(poses) - 1

    start = field.start_pose(setting.start, alliance)
    from_pose: dict[str, int] = {}
    toward_pose: dict[str, int] = {}
    first = add(start, 0.0, "from the start")
    ticks = 0.0 if first is None else _ticks(setting, poses[first])
    if first is not None and setting.preloaded:
        from_pose[PRELOAD] = first
    anchors: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for name in rows:
        balls = field.spike_row(name, alliance).ball_positions
        order = np.argsort(np.abs(balls[:, 1]))
        facing = math.copysign(math.pi / 2, balls[:, 1].mean())
        anchors[name] = (np.array([*balls[order[-1]], facing]), np.array([*balls[order[0]], facing]))
    gate = field.gate(alliance)
    anchors[GATE] = (np.array(gate.collect_pose_field), np.array(gate.push_pose_field))
    for source, (leave, enter) in anchors.items():
        where = "the gate" if source == GATE else f"the {source} row"
        index = add(leave, ticks, f"from {where}")
        if index is not None:
            from_pose[source] = index
        if toward_next:
            index = add(enter, ticks, f"toward {where}")
            if index is not None:
                toward_pose[source] = index
    named = tuple(
        (p, "the shot planner's pose " + ", and ".join(n)) for p, n in zip(poses, labels, strict=True)
    )
    return _Poses(named, from_pose, toward_pose)


def _ticks(setting: Setting, pose: tuple[float, float, float]) -> float:
    """The flywheel speed a volley from ``pose`` runs at (as the routine planner sets it)."""
    field, robot = setting.field, setting.robot
    check = shot_feasibility(
        np.array(pose),
        goal=field.goal(setting.alliance),
        field=field,
        robot=robot,
        zone_rule=field.rules.zone_rule,
    )
    return min(check.ticks_per_s, robot.shooter.max_flywheel_ticks_per_s)


def _why_nothing_fits(ranked: list, budget: float, limit: float, slack: float, poses: int) -> str:
    where = f"in {budget:.2f} s ({limit:g} s less {slack:g} s of slack)"
    if not poses:
        return "the shot planner finds no shot pose for any source, so no volley can be planned"
    if not ranked:
        return f"no routine fits {where}: not even the first volley"
    _, _, plan, _, _ = ranked[0]
    problems = [c.message for c in plan.checks] or [f"it takes {plan.total_time_s:.2f} s"]
    return f"no routine fits {where}: the best found, planned as its file, fails: {'; '.join(problems)}"


def _header(command, alliance, start, limit, slack, plan, expected, winner, check) -> list[str]:
    parts = ", ".join(
        f"{k} {v:.2f}" for k, v in expected.to_dict().items() if k not in ("total", "shot_probability")
    )
    lines = [
        f"Composed by basebot-plan compose: the highest expected score it found for {alliance} from {start}",
        f"in the {limit:g} s limit less {slack:g} s of slack (README.md, Composing routines).",
        f"Command: {command}",
        f"Expected score {expected.total:.2f} ({parts}); {winner.artifacts} artifacts; "
        f"planned {plan.total_time_s:.2f} s.",
    ]
    if check is not None:
        lines.append(
            f"Checked by simulate: {check.runs} runs (seed {check.seed}), expected score "
            f"{check.expected_score:.2f}, leave probability {check.leave_probability:.2f}."
        )
    lines += [
        "Each volley is shot from a given pose (the shot planner's, named beside it), so the legs between",
        "two stops depend on nothing before them and `basebot-plan plan` gives this plan exactly.",
    ]
    return lines
