"""Plan a whole autonomous routine on the field: shots, legs, timeline and checks (docs/design.md §10).

:func:`plan_routine` folds the routine's actions left to right from the start pose, carrying the robot's
state (pose, flywheel speed, clock) and the game's (:class:`~basebot_plan.routines.game.GameState`: what the
robot holds, the rows taken, the ramp). Each action adds a typed :class:`~.records.Leg`: its trajectory
parts, its speed caps, what it picked up or scored. What the game forbids (a second intake of a row, a gate
opened on an empty ramp, more artifacts than the robot can hold or holds) raises
:class:`~basebot_plan.errors.GameRuleError` naming the action; what the drive or the field cannot do is
a failing check, so a routine that does not work is an answer:

- ``Shoot``: the shot pose from the casadi planner (from where the robot is, in the field's launch
  zones, built once per call) or the given pose; a leg there (heading turned linearly on the way, or a
  turn in place); the flywheel spins up during the leg (ruckig profile), so the robot waits only for
  the rest; then ``feed_time_per_artifact_s`` per artifact. A fixed pose that fails ``shot_feasibility``
  still takes all that time, and the routine fails with the reason.
- ``Intake``: a leg to the spike row's entry, on the field-centre side, facing the wall (ASSUMPTION: the
  intake is at the robot's front); then through the row at the speed cap until the front has passed the
  last artifact; the robot then holds the row's artifacts.
- ``GateVisit``: a leg to the gate's push pose (slow over its last inches), the lever push, then the
  collecting pass to the collect pose at its cap and the wait there (the field file's gate).
- ``DriveTo``, ``Turn``, ``Wait`` as named; ``Park``: ``"leave"`` drives to the nearest pose (3 in grid,
  same heading) whose footprint, grown by the leave margin, is off every launch zone and clear of the
  walls and keep-outs, ``"base"`` to the alliance's base, a zone name to the nearest pose inside it.

Every leg is checked with :func:`~basebot_plan.motion.validation.validate` (the drive limits) and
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
from ..footprint import footprint_depths_in, over_zone
from ..geometry import heading_deg, wrap_angle_float
from ..motion.constraints import SpeedCap
from ..motion.field_check import field_collisions
from ..motion.moves import turn
from ..motion.optimal import optimize_path
from ..motion.paths import Constant, HeadingMode, Linear, Spline
from ..motion.spinup import flywheel_spinup
from ..motion.timing import plan_path
from ..motion.trajectory import Trajectory
from ..motion.validation import validate
from ..params import IN_PER_FT, RobotParams
from ..shots.feasibility import shot_feasibility
from ..shots.planner import ShotPlanner
from .game import GameState
from .records import Leg, LegKind, LegPart, RoutineCheck, RoutinePlan, ShotRecord
from .routine import DriveTo, GateVisit, Intake, Park, Routine, Shoot, Turn, Wait

ARTIFACT_RADIUS_IN = 2.5
"""Half the 5 in artifact (decode-field facts, corroborated)."""

INTAKE_CLEARANCE_IN = 1.0
"""ASSUMPTION: how far before the first artifact the intake pass starts, and past the last it ends (in)."""

_SAME_POSITION_IN = 0.25
_SAME_HEADING_RAD = 1e-3
_PARK_GRID_IN = 3.0
_WHOLE_PATH_IN = 1e4  # a speed cap's end beyond any path on the field: the cap covers the whole leg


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
    time_s: float = 0.0


class _Planner:
    """The fold over one routine's actions (module docstring)."""

    def __init__(self, routine: Routine, field: Field, robot: RobotParams):
        self.routine, self.field, self.robot = routine, field, robot
        self.alliance = routine.alliance
        self.pieces: list[Trajectory] = []
        self.timeline: list[Leg] = []
        self.shots: list[ShotRecord] = []
        self.checks: list[RoutineCheck] = []
        self.passed: list[RoutineCheck] = []
        self.notes: list[str] = []
        self.worst_limit = (0.0, "")  # the worst ratio to a drive limit over every leg, and its name
        self._shot_planner: ShotPlanner | None = None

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
    ) -> list[LegPart]:
        """Drive (or turn in place) from ``state.pose`` to ``target``; check it; advance the state.
        ``speed``: a cap over the whole leg; ``slow_end``: ``(length_in, speed_in_per_s)``, a cap over
        its last inches only; ``optimize``: plan it as a free path (``None``: as the routine says)."""
        start = state.pose
        length = float(np.hypot(*(target[:2] - start[:2])))
        if length < _SAME_POSITION_IN:
            if abs(wrap_angle_float(target[2] - start[2])) < _SAME_HEADING_RAD:
                return []
            traj, what = turn(start, float(target[2]), robot=self.robot), "turn"
        else:
            waypoints = np.array([start, target])
            caps = [SpeedCap(0.0, _WHOLE_PATH_IN, speed)] if speed is not None else []
            if slow_end is not None:
                caps.append(SpeedCap(max(0.0, length - slow_end[0]), _WHOLE_PATH_IN, slow_end[1]))
            traj = (None if caps else self.optimized(waypoints, heading, optimize)) or plan_path(
                waypoints, heading=heading, robot=self.robot, speed_caps=caps
            )
            if field_collisions(traj, self.field, self.robot):
                traj = self.via(start, target, heading, caps) or traj
        return [self.add(index, state, traj, what, speed)]

    def optimized(
        self, waypoints: np.ndarray, heading: HeadingMode, optimize: bool | None
    ) -> Trajectory | None:
        """The free path through ``waypoints`` (:func:`~.optimal.optimize_path`, with the field's walls and
        keep-outs) when the leg is to be optimized, with a note of both durations (where the optimum is
        not faster, the optimizer's answer is toppra's own, and the note says so); ``None`` (time it
        with toppra) otherwise, or when the optimizer failed. Legs with a speed cap are never asked."""
        if not (self.routine.optimize if optimize is None else optimize):
            return None
        try:
            result = optimize_path(waypoints, heading=heading, robot=self.robot, field=self.field)
        except BasebotError as exc:
            self.notes.append(f"no free path ({exc}); timed by toppra")
            return None
        if not result.optimized:
            self.notes.append(
                f"free path not faster than toppra's {result.guess_duration_s:.3f} s; kept toppra's"
            )
            return result.trajectory
        self.notes.append(
            f"free path {result.duration_s:.3f} s instead of toppra's {result.guess_duration_s:.3f} s "
            f"({result.saved_s:.3f} s saved)"
        )
        return result.trajectory

    def via(
        self, start: np.ndarray, target: np.ndarray, heading: HeadingMode, caps: list
    ) -> Trajectory | None:
        """The quickest leg through one via point that clears the field, or None (the leg then fails
        its check, naming the obstacle). Candidates: points beside the straight line's midpoint, on
        either side, 6 to 36 in off it."""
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
                    traj = plan_path(
                        np.array([start, via, target]), heading=heading, robot=self.robot, speed_caps=caps
                    )
                except BasebotError:
                    continue
                if not field_collisions(traj, self.field, self.robot) and validate(traj).ok():
                    if best is None or traj.duration < best[0].duration:
                        best = (traj, point)
            if best is not None:
                break
        if best is None:
            return None
        self.notes.append(f"added a via point ({best[1][0]:.1f}, {best[1][1]:.1f}) in to clear the field")
        return best[0]

    def add(
        self, index: int, state: _State, traj: Trajectory, what: str, speed_cap: float | None = None
    ) -> LegPart:
        """Check ``traj`` (drive limits, field), append it, advance the state; the part it makes."""
        report = validate(traj)
        if not report.ok():
            self.fail(index, "drive_limits", f"a leg breaks the drive limits: {report.violations}")
        for check in report.checks:
            if check.worst_ratio > self.worst_limit[0]:
                self.worst_limit = (check.worst_ratio, check.name)
        for hit in field_collisions(traj, self.field, self.robot):
            self.fail(index, "field_collision", str(hit))
        self.pieces.append(traj)
        part = LegPart(what, state.time_s, traj.duration, traj, speed_cap)
        state.pose = traj.end_pose_field
        state.time_s += traj.duration
        return part

    def hold(self, index: int, state: _State, duration_s: float, what: str) -> list[LegPart]:
        if duration_s <= 0.0:
            return []
        return [self.add(index, state, Trajectory.hold(state.pose, duration_s, self.robot), what)]

    def fail(self, index: int, reason: str, message: str) -> None:
        self.checks.append(RoutineCheck(index, reason, message))

    def ok(self, index: int, reason: str, message: str) -> None:
        self.passed.append(RoutineCheck(index, reason, message))

    # --- actions ------------------------------------------------------------------------------------

    def shoot(self, index: int, action: Shoot, state: _State) -> list[LegPart]:
        goal, zone_rule = self.field.goal(self.alliance), self.field.rules.zone_rule
        label = _label(action)
        if action.pose_field is None:
            if self._shot_planner is None:
                self._shot_planner = ShotPlanner(self.field, self.robot, goal, zone_rule=zone_rule)
            try:
                plan = self._shot_planner.plan(state.pose, current_ticks_per_s=state.flywheel_ticks_per_s)
            except InfeasibleShotError as exc:
                self.fail(index, exc.reason, f"no shot pose from {_xy(state.pose)}: {exc}")
                self.notes.append("not planned: no shot pose, so this shot's time is not counted")
                state.game = state.game.launch(action.balls, self.field.rules.ramp_capacity, index, label)
                return []
            pose = plan.pose_field
        else:
            pose = np.array(action.pose_field)
        check = shot_feasibility(pose, goal=goal, field=self.field, robot=self.robot, zone_rule=zone_rule)
        parts = self.leg(index, state, pose, Linear(), None, "drive")
        driving = sum(p.duration_s for p in parts)
        ticks = check.ticks_per_s if np.isfinite(check.ticks_per_s) else state.flywheel_ticks_per_s
        ticks = min(ticks, self.robot.shooter.max_flywheel_ticks_per_s)
        spin = flywheel_spinup(state.flywheel_ticks_per_s, ticks, shooter=self.robot.shooter).duration_s
        parts += self.hold(index, state, max(0.0, spin - driving), "flywheel")
        state.flywheel_ticks_per_s = ticks
        state.game = state.game.launch(action.balls, self.field.rules.ramp_capacity, index, label)
        parts += self.hold(index, state, action.balls * self.robot.shooter.feed_time_per_artifact_s, "feed")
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
        usable = self.robot.shooter.usable_max_flywheel_ticks_per_s
        distance_ft = float(np.hypot(*(goal.aim_xy_in - pose[:2]))) / IN_PER_FT
        volley = state.game.volleys[-1]
        self.shots.append(
            ShotRecord(index, pose, distance_ft, ticks, check.margin_ft, usable - ticks, action.balls, volley)
        )
        return parts

    def intake(self, index: int, action: Intake, state: _State) -> list[LegPart]:
        row = self.field.spike_row(action.row, self.alliance)
        state.game = state.game.intake_row(row, self.robot.intake.capacity, index, _label(action))
        balls = np.asarray(row.ball_positions_in)
        toward_wall = 1.0 if balls[:, 1].mean() > 0.0 else -1.0
        heading = math.pi / 2 * toward_wall
        half_length = self.robot.footprint.length_in / 2.0
        near = balls[:, 1].min() if toward_wall > 0 else balls[:, 1].max()  # the artifact nearest the centre
        far = balls[:, 1].max() if toward_wall > 0 else balls[:, 1].min()
        gap = half_length + ARTIFACT_RADIUS_IN + INTAKE_CLEARANCE_IN
        entry = np.array([row.x_in, near - toward_wall * gap, heading])
        exit_ = np.array(
            [row.x_in, far - toward_wall * (half_length - ARTIFACT_RADIUS_IN - INTAKE_CLEARANCE_IN), heading]
        )
        parts = self.leg(index, state, entry, Linear(), None, "drive")
        parts += self.leg(index, state, exit_, Constant(), action.speed_in_per_s, "intake")
        return parts

    def gate(self, index: int, action: GateVisit, state: _State) -> list[LegPart]:
        gate = self.field.gate(self.alliance)
        slow = (gate.approach_slow_in, gate.approach_speed_in_per_s)
        parts = self.leg(index, state, np.array(gate.push_pose_field), Linear(), None, "drive", slow_end=slow)
        parts += self.hold(index, state, gate.push_time_s, "push")
        state.game = state.game.open_gate(self.robot.intake.capacity, index, _label(action))
        cap = action.speed_in_per_s or gate.collect_speed_in_per_s
        parts += self.leg(index, state, np.array(gate.collect_pose_field), Linear(), cap, "collect")
        parts += self.hold(index, state, gate.collect_wait_s, "collect")
        return parts

    def drive(self, index: int, action: DriveTo, state: _State) -> list[LegPart]:
        heading = action.heading or Spline()
        if action.to is not None:
            targets = [self.field.start_pose(action.to, self.alliance)]
        else:
            targets = [np.array(w) for w in action.waypoints_field]
        speed = action.speed_in_per_s
        if len(targets) == 1:
            return self.leg(index, state, targets[0], heading, speed, "drive", action.optimize)
        caps = [SpeedCap(0.0, _WHOLE_PATH_IN, speed)] if speed is not None else []
        waypoints = np.array([state.pose, *targets])
        traj = None if caps else self.optimized(waypoints, heading, action.optimize)
        if traj is None:
            traj = plan_path(waypoints, heading=heading, robot=self.robot, speed_caps=caps)
        return [self.add(index, state, traj, "drive", speed)]

    def park(self, index: int, action: Park, state: _State) -> list[LegPart]:
        if action.where == "base":
            centre = self.field.base(self.alliance).centroid_in
            target = np.array([centre[0], centre[1], state.pose[2]])
        else:
            margin = self.field.rules.leave_margin_in if action.margin_in is None else action.margin_in
            target = self.park_pose(index, action.where, state, margin if action.where == "leave" else 0.0)
            if target is None:
                return []
        return self.leg(index, state, target, Constant(), None, "drive")

    def park_pose(self, index: int, where: str, state: _State, margin_in: float) -> np.ndarray | None:
        """The nearest grid pose (current heading) for ``where``: its footprint grown by ``margin_in`` off
        every launch zone ("leave"), or its centre in the named zone; the footprint inside the walls and
        clear of keep-outs."""
        f, heading = self.field, float(state.pose[2])
        xs = np.arange(f.x_min_in, f.x_max_in + 1e-9, _PARK_GRID_IN)
        ys = np.arange(f.y_min_in, f.y_max_in + 1e-9, _PARK_GRID_IN)
        grid = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
        poses = np.column_stack([grid, np.full(len(grid), heading)])
        if where == "leave":
            ok = np.ones(len(grid), dtype=bool)
            for zone in f.launch_zones:
                ok &= ~over_zone(poses, zone.polygon, self.robot, "footprint", grow_in=margin_in)
        else:
            ok = over_zone(poses, f.zone(where).polygon, self.robot, "center")
        ok &= footprint_depths_in(poses, f, self.robot).clear
        if not ok.any():
            self.fail(
                index,
                "no_park_pose",
                f"no pose parks the robot at {where!r} at heading {math.degrees(heading):.0f} deg",
            )
            return None
        candidates = grid[ok]
        best = candidates[np.argmin(np.hypot(*(candidates - state.pose[:2]).T))]
        return np.array([best[0], best[1], heading])

    # --- the fold -----------------------------------------------------------------------------------

    def run(self) -> RoutinePlan:
        """Fold every action from the start state, then check the whole routine; the plan."""
        state = self.start_state()
        for index, action in enumerate(self.routine.actions):
            self.timeline.append(self.action_leg(index, action, state))
            self.notes.clear()
        if not self.pieces:
            self.pieces.append(Trajectory.hold(state.pose, 0.0, self.robot))
        trajectory = self.pieces[0].then(*self.pieces[1:])
        total = state.time_s
        slack = self.routine.time_limit_s - total
        self.routine_checks(total, slack)
        end = trajectory.sample(np.array([min(self.routine.time_limit_s, trajectory.duration)])).pose_field[0]
        leaves = self.leave_check(end)
        return RoutinePlan(
            self.routine,
            tuple(self.timeline),
            trajectory,
            tuple(self.shots),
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

    def action_leg(self, index: int, action: object, state: _State) -> Leg:
        """Plan action ``index`` from ``state`` (advancing it); its :class:`~.records.Leg`, with what it
        picked up or scored and the planner's notes."""
        began, before = state.time_s, state.game
        if isinstance(action, Turn):
            target = np.array([state.pose[0], state.pose[1], action.heading_rad])
            parts = self.leg(index, state, target, Constant(), None, "turn")
        elif isinstance(action, Wait):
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
        return Leg(
            index,
            _KINDS[type(action)],
            _label(action),
            began,
            state.time_s,
            tuple(parts),
            picked,
            volley,
            tuple(self.notes),
        )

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


def _label(action: object) -> str:
    if isinstance(action, Shoot):
        return f"shoot {action.balls}" + ("" if action.pose_field is None else " (fixed pose)")
    if isinstance(action, Intake):
        return f"intake {action.row}"
    if isinstance(action, GateVisit):
        return "gate"
    if isinstance(action, DriveTo):
        return f"drive to {action.to}" if action.to else f"drive ({len(action.waypoints_field)} waypoints)"
    if isinstance(action, Turn):
        return f"turn to {math.degrees(action.heading_rad):.0f} deg"
    if isinstance(action, Wait):
        return f"wait {action.duration_s:g} s"
    return f"park {action.where}"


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
