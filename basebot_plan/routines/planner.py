"""Plan a whole autonomous routine on the field: shots, legs, timeline and checks (docs/design.md §10).

:func:`plan_routine` folds the routine's actions left to right from the start pose, carrying the robot's
state (pose, flywheel speed) and the game's (:class:`~basebot_plan.routines.game.GameState`: what the
robot holds, the rows taken, the ramp). Each action adds a typed :class:`~.records.Leg`: its trajectory
parts, its speed caps, what it picked up or scored. What the game forbids (a second intake of a row, a gate
opened on an empty ramp, more artifacts than the robot can hold or holds) raises
:class:`~basebot_plan.errors.GameRuleError` naming the action; what the drive or the field cannot do is
a failing check, so a routine that does not work is an answer:

- ``Shoot``: the shot pose from the casadi planner (from where the robot is, in the field's launch
  zones, built once per call) or the given pose; a leg there (heading turned on the way, or a turn in
  place); the flywheel spins up during the leg (ruckig profile), so the robot waits only for the rest;
  then ``feed_time_per_artifact_s`` per artifact. A fixed pose that fails ``shot_feasibility`` still
  takes all that time, and the routine fails with the reason.
- ``Intake``: a leg to the spike row's entry, on the field-centre side, arriving along the row and facing
  the wall (ASSUMPTION: the intake is at the robot's front); then through the row at the speed cap and
  a constant heading until the front has passed the last artifact; the robot then holds the row's
  artifacts.
- ``GateVisit``: a leg to the gate's push pose (slow over its last inches), the lever push, then the
  collecting pass to the collect pose at its cap and the wait there (the field file's gate).
- ``DriveTo``, ``Turn``, ``Wait`` as named; ``Park``: ``"leave"`` drives to the nearest pose (3 in grid,
  same heading) whose footprint, grown by the leave margin, is off every launch zone and clear of the
  walls and keep-outs, ``"base"`` to the alliance's base, a zone name to the nearest pose inside it.

**Legs join at speed** (issue 18). Consecutive moving parts form a *chain*: one path through all their
waypoints (:func:`~basebot_plan.motion.paths.make_path`, a heading mode per segment, the row's
direction of travel fixed at its entry and exit), timed by toppra at once from rest to rest with each
part's cap over its own stretch of s, then cut at the parts' ends into one piece per part, so the
velocity is continuous at every join (the two pieces share the path and its profile there). Only shots,
turns in place, waits, the gate's lever push and free paths (which start and end at rest) end a chain.
Each part is added greedily: run on from the moving chain when that is quicker than stopping at the joint
and the joined chain keeps the drive limits and clears the field, else stop there (the leg's notes say
which). Where the chain arrives along a fixed direction (a row's exit) and the next target lies behind,
the candidates include a *turn-out point* 4 or 6 in on, turned 0.6 or 0.75 of the way toward the target,
with the direction of travel there aimed at it; a linear heading that runs on becomes a spline (which
takes the heading rate at the joint, where a linear one would jump and stop the robot).

Every part is checked with :func:`~basebot_plan.motion.validation.validate` (the drive limits) and
:func:`~basebot_plan.motion.field_check.field_collisions` (walls and keep-outs); the whole routine against
its time limit. The score is the game's (:meth:`~basebot_plan.routines.game.GameState.score`): CLASSIFIED and
OVERFLOW by the ramp, PATTERN against the routine's motif, LEAVE by the footprint at the time limit.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .._checks import instance_of, optional_instance
from ..errors import BasebotError, GameRuleError, InfeasibleShotError
from ..field import Field, load_field
from ..footprint import over_zone
from ..geometry import heading_deg, wrap_angle_float
from ..motion.constraints import default_constraints
from ..motion.field_check import field_collisions
from ..motion.moves import turn
from ..motion.optimal import optimize_path
from ..motion.paths import Constant, HeadingMode, Linear, Spline
from ..motion.spinup import flywheel_spinup
from ..motion.trajectory import Trajectory
from ..motion.validation import validate
from ..params import IN_PER_FT, RobotParams
from ..shots.feasibility import ShotFeasibility, shot_feasibility
from ..shots.planner import ShotPlanner, shot_planner_for
from .chain import Chain, Part, Stretch, chain_pieces, time_chain, turn_outs
from .game import GameState
from .places import action_label, first_point, park_margin_in, park_pose, row_pass
from .records import LegKind, RoutineCheck, RoutinePlan, ShotRecord
from .routine import DriveTo, GateVisit, Intake, Park, Routine, Shoot, Turn, Wait
from .timeline import LegDraft, MovingShot, PlannedShot, put_on_clock, timed_record
from .volley import PassContext, fit_pass, pass_starts, plan_pass_releases, volley_odds

JOIN_GAIN_S = 1e-3
"""Running on must save more than this over stopping at the joint (s)."""

_SAME_POSITION_IN = 0.25
_SAME_HEADING_RAD = 1e-3


_KINDS = {
    Shoot: LegKind.SHOOT,
    Intake: LegKind.INTAKE,
    GateVisit: LegKind.GATE,
    DriveTo: LegKind.DRIVE,
    Turn: LegKind.TURN,
    Wait: LegKind.WAIT,
    Park: LegKind.PARK,
}


@dataclass
class _State:
    pose: np.ndarray
    game: GameState
    flywheel_ticks_per_s: float = 0.0


class _Planner:
    """The fold over one routine's actions (module docstring)."""

    def __init__(self, routine: Routine, field: Field, robot: RobotParams):
        self.routine, self.field, self.robot = routine, field, robot
        self.alliance = routine.alliance
        self.constraints = default_constraints(robot)
        self.chain: Chain | None = None  # the moving chain: its parts' pieces are cut when it ends
        self.shots: list[PlannedShot] = []
        self.checks: list[RoutineCheck] = []
        self.passed: list[RoutineCheck] = []
        self.notes: list[str] = []
        self.worst_limit = (0.0, "")  # the worst ratio to a drive limit over every leg, and its name
        self._shot_planner: ShotPlanner | None = None
        self.context = PassContext(field, robot, routine.alliance, self.constraints)
        self.start_pose = np.zeros(3)  # where the robot starts (run() sets it)

    # --- legs ---------------------------------------------------------------------------------------

    def leg(
        self,
        index: int,
        state: _State,
        target: np.ndarray,
        heading: HeadingMode,
        speed: float | None,
        what: str,
        optimize: bool | None = None,
        slow_end: tuple[float, float] | None = None,
        *,
        tangent: float | None = None,
        start_tangent: float | None = None,
        turn_out: bool = False,
        stop: bool = False,
    ) -> list[Part]:
        """Drive (or turn in place) from ``state.pose`` to ``target``, running on from the moving chain
        where that is quicker (:meth:`run_on`); advance the state. ``speed``: a cap over the whole leg;
        ``slow_end``: ``(length_in, speed_in_per_s)``, a cap over its last inches only; ``optimize``: plan
        it as a free path (``None``: as the routine says); ``tangent``, ``start_tangent``: the direction
        of travel at its end and start (``None``: the spline's); ``turn_out``: it may run on through a
        turn-out point; ``stop``: the robot stops at ``target`` (the chain ends there)."""
        start = state.pose
        if float(np.hypot(*(target[:2] - start[:2]))) < _SAME_POSITION_IN:
            if stop or abs(wrap_angle_float(target[2] - start[2])) >= _SAME_HEADING_RAD:
                self.close()
            if abs(wrap_angle_float(target[2] - start[2])) < _SAME_HEADING_RAD:
                return []
            return [self.closed(index, turn(start, float(target[2]), robot=self.robot), "turn", state)]
        part = Part(index, what, speed)
        target = np.asarray(target, dtype=float)
        self.run_on(
            Stretch(part, (target,), (heading,), (tangent,), start_tangent, slow_end),
            state,
            optimize,
            turn_out,
        )
        if stop:
            self.close()
        return [part]

    def run_on(self, stretch: Stretch, state: _State, optimize: bool | None, turn_out: bool = False) -> None:
        """Add ``stretch`` to the moving chain, joined at speed, where that is quicker than stopping at the
        joint and the joined chain keeps the limits and clears the field; else end the chain there and
        start the next one, from rest, with ``stretch`` (:meth:`alone`). A free path runs into nothing, so
        after one the join is tried on toppra's timing of its leg instead (which then replaces it), and
        stopping for one is weighed with toppra's timing of it: ``--optimize`` never loses a join."""
        alone, alone_notes = self.alone(stretch, state.pose, optimize)
        chain = self.chain
        base = chain.fallback if chain is not None and chain.free else chain
        if base is not None and not base.free:
            joined = self.best_join(base, stretch, turn_out)
            # against stopping with toppra's timing of the leg: a free path runs on into nothing, so
            # taking one where running on is quicker could only cost the joins after it
            toppra_alone = alone.fallback if alone.free else alone
            stopped = chain.trajectory.duration + toppra_alone.trajectory.duration
            if joined is not None and joined.trajectory.duration < stopped - JOIN_GAIN_S:
                speed = joined.speed_at(joined.bounds_s[-2])
                saved = stopped - joined.trajectory.duration
                if chain.free_note is not None:  # the free path gives way to toppra's, which runs on
                    notes, note = chain.free_note
                    notes[notes.index(note)] = "timed by toppra, not as a free path, to run on at speed"
                self.notes.append(
                    f"{stretch.part.what} runs on from the {base.stretches[-1].part.what} before at "
                    f"{speed:.1f} in/s ({saved:.2f} s quicker than stopping there)"
                )
                self.chain = joined
                state.pose = joined.trajectory.end_pose_field
                return
            why = (
                "no joined path keeps the limits and clears the field"
                if joined is None
                else (
                    f"running on is not quicker ({joined.trajectory.duration:.2f} s against "
                    f"{stopped:.2f} s to here)"
                )
            )
            self.notes.append(f"stops before the {stretch.part.what}: {why}")
            self.close()
        self.notes += alone_notes
        if alone.free and alone_notes:
            alone.free_note = (self.notes, alone_notes[0])
        self.chain = alone
        state.pose = alone.trajectory.end_pose_field

    def best_join(self, chain: Chain, stretch: Stretch, turn_out: bool) -> Chain | None:
        """The quickest chain with ``stretch`` run on at its end, plainly or (``turn_out``, where the
        chain arrives in a fixed direction) through a turn-out point, that keeps the drive limits and
        clears the field; None if none does."""
        stretch = stretch.running_on()
        candidates = [stretch]
        tangent = chain.end_tangent
        if turn_out and tangent is not None and len(stretch.targets) == 1:
            candidates += turn_outs(chain.trajectory.end_pose_field, tangent, stretch)
        best = None
        for candidate in candidates:
            try:
                joined = time_chain(chain.start, [*chain.stretches, candidate], self.constraints, self.robot)
            except BasebotError:
                continue
            if best is not None and joined.trajectory.duration >= best.trajectory.duration:
                continue
            if validate(joined.trajectory).ok() and not field_collisions(
                joined.trajectory, self.field, self.robot
            ):
                best = joined
        return best

    def alone(self, stretch: Stretch, start: np.ndarray, optimize: bool | None) -> tuple[Chain, list[str]]:
        """``stretch`` from rest at ``start`` to rest, and its notes: the free path where the leg is to
        be optimized and that is quicker and clear (toppra's kept as its fallback), else toppra's
        (straight where its fixed directions of travel make no path), through a via point where a
        one-target leg hits the field."""
        try:
            chain = time_chain(start, [stretch], self.constraints, self.robot)
        except BasebotError:
            if stretch.start_tangent is None and all(t is None for t in stretch.tangents):
                raise
            chain = time_chain(start, [stretch.straight()], self.constraints, self.robot)
        notes, seed = [], chain.trajectory  # toppra's leg through the same waypoints: the free path's seed
        if len(stretch.targets) == 1 and field_collisions(chain.trajectory, self.field, self.robot):
            via = self.via(start, chain.stretches[0])
            if via is not None:
                chain, note = via
                notes.append(note)
            seed = None
        if stretch.part.cap is None and stretch.slow_end is None:
            modes = stretch.modes[0] if len(set(stretch.modes)) == 1 else list(stretch.modes)
            waypoints = np.array([start, *stretch.targets])
            free, free_notes = self.optimized(waypoints, modes, optimize, seed)
            if free is not None and not field_collisions(free, self.field, self.robot):
                return Chain(
                    np.asarray(start, dtype=float), [stretch], free, free=True, fallback=chain
                ), free_notes
            notes = free_notes + notes
        return chain, notes

    def optimized(
        self, waypoints: np.ndarray, heading: object, optimize: bool | None, seed: Trajectory | None
    ) -> tuple[Trajectory | None, list[str]]:
        """The free path through ``waypoints`` (:func:`~.optimal.optimize_path`, with the field's walls and
        keep-outs, seeded with toppra's leg ``seed`` where there is one, so that it is never slower) when
        the leg is to be optimized and the optimum is faster than toppra's, with a note of both
        durations; ``None`` (time it with toppra) otherwise, or when the optimizer failed. Legs with a
        speed cap are never asked."""
        if not (self.routine.optimize if optimize is None else optimize):
            return None, []
        try:
            result = optimize_path(waypoints, heading=heading, robot=self.robot, field=self.field, seed=seed)
        except BasebotError as exc:
            return None, [f"no free path ({exc}); timed by toppra"]
        if not result.optimized:
            return None, [
                f"free path not faster than toppra's {result.guess_duration_s:.3f} s ({result.reason}); "
                "kept toppra's"
            ]
        return result.trajectory, [
            f"free path {result.duration_s:.3f} s instead of toppra's {result.guess_duration_s:.3f} s "
            f"({result.saved_s:.3f} s saved)"
        ]

    def via(self, start: np.ndarray, stretch: Stretch) -> tuple[Chain, str] | None:
        """The quickest leg through one via point that clears the field and keeps the limits, and its
        note, or None (the leg then fails its check, naming the obstacle). Candidates: points beside the
        straight line's midpoint, on either side, 6 to 36 in off it."""
        target = stretch.targets[0]
        mid, along = (start[:2] + target[:2]) / 2.0, target[:2] - start[:2]
        normal = np.array([-along[1], along[0]]) / np.hypot(*along)
        best = None
        for offset in (6.0, 12.0, 18.0, 24.0, 36.0):
            for side in (1.0, -1.0):
                point = mid + side * offset * normal
                f = self.field
                if not (f.x_min_in < point[0] < f.x_max_in and f.y_min_in < point[1] < f.y_max_in):
                    continue
                via = np.array([point[0], point[1], (start[2] + target[2]) / 2.0])
                try:
                    chain = time_chain(start, [stretch.through(via, None)], self.constraints, self.robot)
                except BasebotError:
                    continue
                traj = chain.trajectory
                if not field_collisions(traj, self.field, self.robot) and validate(traj).ok():
                    if best is None or traj.duration < best[0].trajectory.duration:
                        best = (chain, point)
            if best is not None:
                break
        if best is None:
            return None
        return best[0], f"added a via point ({best[1][0]:.1f}, {best[1][1]:.1f}) in to clear the field"

    def close(self) -> None:
        """End the moving chain at rest: cut it into its parts' pieces, and check each."""
        chain, self.chain = self.chain, None
        if chain is None:
            return
        for stretch, piece in zip(chain.stretches, chain_pieces(chain), strict=True):
            stretch.part.trajectory = piece
            self.check(stretch.part.index, piece)
        parts = {id(stretch.part) for stretch in chain.stretches}
        for shot in self.shots:
            if shot.moving is not None and id(shot.part) in parts:
                self.replan_releases(shot)

    def replan_releases(self, shot: PlannedShot) -> None:
        """A volley on the move planned again on its pass as the chain finally times it (the pass may now
        run on into the next leg); where that fails, the routine fails with the reason and the releases
        stay where the plan from rest put them."""
        moving, index = shot.moving, shot.record.index
        before_s = sum(p.trajectory.duration for p in moving.drive_parts)
        try:
            moving.plan = plan_pass_releases(
                shot.part.trajectory,
                before_s,
                shot.record.balls,
                (moving.from_ticks_per_s, moving.shot_ticks_per_s),
                self.context,
            )
        except InfeasibleShotError as exc:
            self.fail(index, exc.reason, f"the volley on the move: {exc}")

    def check(self, index: int, traj: Trajectory) -> None:
        """Check a part's piece against the drive limits and the field (failures name action ``index``)."""
        report = validate(traj)
        if not report.ok():
            self.fail(index, "drive_limits", f"a leg breaks the drive limits: {report.violations}")
        for check in report.checks:
            if check.worst_ratio > self.worst_limit[0]:
                self.worst_limit = (check.worst_ratio, check.name)
        for hit in field_collisions(traj, self.field, self.robot):
            self.fail(index, "field_collision", str(hit))

    def closed(self, index: int, traj: Trajectory, what: str, state: _State) -> Part:
        """A part from rest to rest (a turn in place, a hold), checked; the state moved to its end."""
        self.check(index, traj)
        state.pose = traj.end_pose_field
        return Part(index, what, None, traj)

    def hold(self, index: int, state: _State, duration_s: float, what: str) -> list[Part]:
        """Stand still for ``duration_s`` (the moving chain ends first)."""
        if duration_s <= 0.0:
            return []
        self.close()
        return [self.closed(index, Trajectory.hold(state.pose, duration_s, self.robot), what, state)]

    def fail(self, index: int, reason: str, message: str) -> None:
        self.checks.append(RoutineCheck(index, reason, message))

    def ok(self, index: int, reason: str, message: str) -> None:
        self.passed.append(RoutineCheck(index, reason, message))

    # --- actions ------------------------------------------------------------------------------------

    def shoot(self, index: int, action: Shoot, state: _State) -> list[Part]:
        goal, zone_rule = self.field.goal(self.alliance), self.field.rules.zone_rule
        label = action_label(action)
        if action.pose_field is None:
            if self._shot_planner is None:
                self._shot_planner = shot_planner_for(self.field, self.robot, goal, zone_rule)
            try:
                plan = self._shot_planner.plan(state.pose, current_ticks_per_s=state.flywheel_ticks_per_s)
            except InfeasibleShotError as exc:
                self.fail(index, exc.reason, f"no shot pose from {_xy(state.pose)}: {exc}")
                self.notes.append("not planned: no shot pose, so this shot's time is not counted")
                state.game = state.game.launch(action.balls, self.field.rules.ramp_capacity, index, label)
                self.close()
                return []
            pose = plan.pose_field
        else:
            pose = np.array(action.pose_field)
        check = shot_feasibility(pose, goal=goal, field=self.field, robot=self.robot, zone_rule=zone_rule)
        where = f"the shot from {_pose_deg(pose)}"
        if check.feasible:
            self.ok(
                index,
                "shot",
                f"{where}: feasible ({check.distance_ft:.2f} ft, {check.ticks_per_s:.0f} ticks/s, "
                f"heading {math.degrees(check.heading_error_rad):+.1f} deg off the aim point)",
            )
        for failure in check.failures:
            self.fail(index, failure.reason, f"{where}: {failure.message}")
        moving = self.routine.on_the_move if action.on_the_move is None else action.on_the_move
        parts = self.shoot_moving(index, action, state, pose, check) if moving and check.feasible else None
        if parts is None:
            parts = self.leg(index, state, pose, Linear(), None, "drive", turn_out=True, stop=True)
            driving = sum(p.trajectory.duration for p in parts)
            ticks = check.ticks_per_s if np.isfinite(check.ticks_per_s) else state.flywheel_ticks_per_s
            ticks = min(ticks, self.robot.shooter.max_flywheel_ticks_per_s)
            spin = flywheel_spinup(state.flywheel_ticks_per_s, ticks, shooter=self.robot.shooter).duration_s
            parts += self.hold(index, state, max(0.0, spin - driving), "flywheel")
            state.flywheel_ticks_per_s = ticks
            parts += self.hold(
                index, state, action.balls * self.robot.shooter.feed_time_per_artifact_s, "feed"
            )
            self.shots.append(
                PlannedShot(self.shot_record(index, pose, ticks, check, action.balls), parts[-1])
            )
        state.game = state.game.launch(action.balls, self.field.rules.ramp_capacity, index, label)
        self.shots[-1].record = dataclasses.replace(self.shots[-1].record, volley=state.game.volleys[-1])
        return parts

    def shot_record(self, index: int, pose: np.ndarray, ticks: float, check: ShotFeasibility, balls: int):
        """The shot's record before the clock (its volley and release times are filled in later)."""
        usable = self.robot.shooter.usable_max_flywheel_ticks_per_s
        distance_ft = float(np.hypot(*(self.field.goal(self.alliance).aim_xy_in - pose[:2]))) / IN_PER_FT
        return ShotRecord(index, pose, distance_ft, ticks, check.margin_ft, usable - ticks, balls, None)

    def shoot_moving(
        self, index: int, action: Shoot, state: _State, pose: np.ndarray, check: ShotFeasibility
    ) -> list[Part] | None:
        """Fire the volley on the move (:mod:`~.volley`): a pass at the pass's cap on the way to the next
        action (or from ``pose`` toward it), facing the lead point; its parts, or ``None`` (with a note
        why) where every pass planned from here at rest fails, so the volley is fired stopped."""
        actions = self.routine.actions
        toward = None
        if index + 1 < len(actions):
            toward = first_point(actions[index + 1], pose, self.field, self.robot, self.alliance)
        if toward is None:
            self.notes.append("fired stopped: no drive follows the volley to fire it on")
            return None
        robot, why = self.robot, "no pass fits before the next point"
        speed = action.speed_in_per_s or robot.shooter.moving_shot_speed_in_per_s
        for start_xy, direction, v in pass_starts(state.pose, pose, toward, action.balls, speed, robot):
            try:
                found, plan, at_mid = fit_pass(
                    state.pose,
                    state.flywheel_ticks_per_s,
                    (start_xy, direction, v),
                    action.balls,
                    self.context,
                )
            except BasebotError as exc:
                why = str(exc)
                continue
            odds = volley_odds(plan, pose, check.ticks_per_s, self.start_pose, self.context)
            if odds[0] < odds[1] - self.routine.on_the_move_max_loss:
                why = f"scores {odds[0]:.2f} of the time against {odds[1]:.2f} stopped"
                continue
            parts = self.leg(
                index, state, found.start_field, Spline(), None, "drive", tangent=direction, turn_out=True
            )
            shoot = Part(index, "shoot", found.speed_in_per_s)
            fire = (found.end_field,), (found.heading,), (found.direction_rad,), found.direction_rad
            self.run_on(Stretch(shoot, *fire), state, None)
            record = self.shot_record(
                index, found.start_field, float(plan.ticks_per_s[0]), check, action.balls
            )
            moving = MovingShot(parts, state.flywheel_ticks_per_s, at_mid.ticks_per_s, plan)
            self.shots.append(PlannedShot(dataclasses.replace(record, on_the_move=True), shoot, moving))
            state.flywheel_ticks_per_s = float(plan.ticks_per_s[-1])
            self.notes.append(
                f"fired on the move at up to {v:.1f} in/s from {_xy(found.start_field)} (scores "
                f"{odds[0]:.2f} of the time, {odds[1]:.2f} stopped)"
            )
            return [*parts, shoot]
        self.notes.append(f"fired stopped: on the move {why}")
        return None

    def intake(self, index: int, action: Intake, state: _State) -> list[Part]:
        row = self.field.spike_row(action.row, self.alliance)
        state.game = state.game.intake_row(row, self.robot.intake.capacity, index, action_label(action))
        entry, exit_ = row_pass(row, self.robot)
        heading = float(entry[2])
        parts = self.leg(index, state, entry, Spline(), None, "drive", tangent=heading, turn_out=True)
        parts += self.leg(
            index,
            state,
            exit_,
            Constant(),
            action.speed_in_per_s,
            "intake",
            tangent=heading,
            start_tangent=heading,
        )
        return parts

    def gate(self, index: int, action: GateVisit, state: _State) -> list[Part]:
        gate = self.field.gate(self.alliance)
        slow = (gate.approach_slow_in, gate.approach_speed_in_per_s)
        push = np.array(gate.push_pose_field)
        parts = self.leg(index, state, push, Linear(), None, "drive", slow_end=slow, turn_out=True, stop=True)
        parts += self.hold(index, state, gate.push_time_s, "push")
        state.game = state.game.open_gate(self.robot.intake.capacity, index, action_label(action))
        cap = action.speed_in_per_s or gate.collect_speed_in_per_s
        parts += self.leg(index, state, np.array(gate.collect_pose_field), Linear(), cap, "collect")
        parts += self.hold(index, state, gate.collect_wait_s, "collect")
        return parts

    def drive(self, index: int, action: DriveTo, state: _State) -> list[Part]:
        heading = action.heading or Spline()
        if action.to is not None:
            targets = [self.field.start_pose(action.to, self.alliance)]
        else:
            targets = [np.array(w, dtype=float) for w in action.waypoints_field]
        speed = action.speed_in_per_s
        if len(targets) == 1:
            return self.leg(index, state, targets[0], heading, speed, "drive", action.optimize)
        part = Part(index, "drive", speed)
        n = len(targets)
        self.run_on(Stretch(part, tuple(targets), (heading,) * n, (None,) * n), state, action.optimize)
        return [part]

    def park(self, index: int, action: Park, state: _State) -> list[Part]:
        if action.where == "base":
            centre = self.field.base(self.alliance).centroid_in
            target = np.array([centre[0], centre[1], state.pose[2]])
        else:
            target = park_pose(
                self.field, self.robot, action.where, state.pose, park_margin_in(action, self.field)
            )
            if target is None:
                heading = math.degrees(float(state.pose[2]))
                self.fail(
                    index,
                    "no_park_pose",
                    f"no pose parks the robot at {action.where!r} at heading {heading:.0f} deg",
                )
                return []
        return self.leg(index, state, target, Constant(), None, "drive", turn_out=True)

    # --- the fold -----------------------------------------------------------------------------------

    def run(self) -> RoutinePlan:
        """Fold every action from the start state, end the last chain, put the parts on the clock, then
        check the whole routine; the plan."""
        state = self.start_state()
        self.start_pose = state.pose.copy()
        drafts = []
        for index, action in enumerate(self.routine.actions):
            drafts.append(self.action_leg(index, action, state))
            self.notes = []
        self.close()
        timeline = put_on_clock(drafts)
        shots = tuple(timed_record(shot, drafts, timeline, self.robot.shooter) for shot in self.shots)
        pieces = [p.trajectory for leg in timeline for p in leg.parts]
        if not pieces:
            pieces.append(Trajectory.hold(state.pose, 0.0, self.robot))
        trajectory = pieces[0].then(*pieces[1:])
        total = timeline[-1].end_s if timeline else 0.0
        slack = self.routine.time_limit_s - total
        self.routine_checks(total, slack)
        end = trajectory.sample(np.array([min(self.routine.time_limit_s, trajectory.duration)])).pose_field[0]
        leaves = self.leave_check(end)
        return RoutinePlan(
            self.routine,
            timeline,
            trajectory,
            shots,
            tuple(self.checks),
            tuple(self.passed),
            total,
            slack,
            state.game.score(self.field.points, self.routine.motif, leaves),
            state.game,
            self.field,
        )

    def start_state(self) -> _State:
        """The robot at the routine's start pose, holding its preload (at most the intake's capacity)."""
        routine = self.routine
        start = (
            routine.start
            if not isinstance(routine.start, str)
            else self.field.start_pose(routine.start, self.alliance)
        )
        capacity = self.robot.intake.capacity
        if routine.preloaded > capacity:
            raise GameRuleError(
                -1,
                "over_capacity",
                f"the routine preloads {routine.preloaded}, more than the robot's capacity of {capacity} "
                "(intake.capacity in the robot file)",
            )
        return _State(np.asarray(start, dtype=float), GameState(held=routine.preload_colours))

    def action_leg(self, index: int, action: object, state: _State) -> LegDraft:
        """Plan action ``index`` from ``state`` (advancing it); its leg before the clock, with what it
        picked up or scored and the planner's notes. A turn in place and a wait stop the robot."""
        before = state.game
        if isinstance(action, Turn):
            self.close()
            target = np.array([state.pose[0], state.pose[1], action.heading_rad])
            parts = self.leg(index, state, target, Constant(), None, "turn")
        elif isinstance(action, Wait):
            self.close()
            parts = self.hold(index, state, action.duration_s, "wait")
        else:
            steps = {
                Shoot: self.shoot,
                Intake: self.intake,
                GateVisit: self.gate,
                DriveTo: self.drive,
                Park: self.park,
            }
            parts = steps[type(action)](index, action, state)
        volley = state.game.volleys[-1] if len(state.game.volleys) > len(before.volleys) else None
        picked = "" if volley is not None else state.game.held[len(before.held) :]
        return LegDraft(index, _KINDS[type(action)], action_label(action), parts, picked, volley, self.notes)

    def routine_checks(self, total_s: float, slack_s: float) -> None:
        """The whole routine's checks: its time limit, and (where no leg failed them) the drive limits and
        the field."""
        limit = self.routine.time_limit_s
        if slack_s < 0.0:
            self.fail(
                -1,
                "over_time_limit",
                f"the routine takes {total_s:.2f} s, {-slack_s:.2f} s over its {limit:g} s limit",
            )
        else:
            self.ok(-1, "time_limit", f"in time: {total_s:.2f} s of {limit:g} s ({slack_s:.2f} s slack)")
        if not any(c.reason == "drive_limits" for c in self.checks):
            ratio, name = self.worst_limit
            self.ok(-1, "drive_limits", f"every leg within the drive limits (closest: {name} at {ratio:.3f})")
        if not any(c.reason == "field_collision" for c in self.checks):
            self.ok(-1, "field", "clear of the walls and the goals' bases")

    def leave_check(self, pose: np.ndarray) -> bool:
        """LEAVE at the time limit: no part of the footprint over a launch zone (a passed check line)."""
        over = [
            z.name for z in self.field.launch_zones if over_zone(pose, z.polygon, self.robot, "footprint")[0]
        ]
        if over:
            self.ok(
                -1,
                "leave",
                f"no LEAVE: at {self.routine.time_limit_s:g} s the robot is over the {', '.join(over)} zone",
            )
        else:
            self.ok(
                -1,
                "leave",
                f"LEAVE: at {self.routine.time_limit_s:g} s no part of the robot is over a launch zone",
            )
        return not over


def _xy(pose: np.ndarray) -> str:
    return f"({pose[0]:.1f}, {pose[1]:.1f}) in"


def _pose_deg(pose: np.ndarray) -> str:
    heading = heading_deg(float(pose[2]))
    return f"({pose[0]:.1f}, {pose[1]:.1f}) in at {heading:.1f} deg"


def plan_routine(
    routine: Routine,
    *,
    field: Field | None = None,
    robot: RobotParams | None = None,
    alliance: str | None = None,
    optimize: bool | None = None,
) -> RoutinePlan:
    """Plan ``routine`` on ``field`` (the default DECODE field) for ``robot`` (the tuned BaseBot).

    Args:
        routine: what to plan (:func:`~basebot_plan.routines.routine_file.load_routine` reads a file).
        field: the field; robot: the robot.
        alliance: plan it for this alliance (mirrored if the routine is written for the other).
        optimize: plan the legs as free paths (:func:`~.optimal.optimize_path`) or not, whatever the
            routine says (``None``: as it says, :attr:`~.routine.Routine.optimize`); each optimized leg's
            timeline entry notes both durations. Drives that say ``optimize`` themselves keep it.

    Returns:
        A :class:`RoutinePlan`; infeasible routines are answers with their checks, not errors.

    Raises:
        ParameterError: a bad argument, or a name (spike row, start pose, zone) the field does not have.
    """
    routine = instance_of(routine, Routine, "routine")
    field = load_field() if field is None else instance_of(field, Field, "field")
    robot = optional_instance(robot, RobotParams, "robot") or RobotParams()
    if alliance is not None:
        routine = routine.for_alliance(alliance)
    if optimize is not None:
        routine = dataclasses.replace(routine, optimize=instance_of(optimize, bool, "optimize"))
    return _Planner(routine, field, robot).run()
