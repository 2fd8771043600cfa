"""What the Java exporters (Pedro Pathing, RoadRunner) share: the APIs they target, the file header and
the block of hooks and events, the check of an infeasible plan, where a trajectory segment sits on a
routine's timeline, the geometric tests that pick a leg's Java call, and the turns and cuts that keep a
heading turning the plan's way."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._checks import instance_of
from ..errors import ParameterError
from ..geometry import wrap_angle_float
from ..motion.trajectory import Trajectory
from ..routines.records import RoutinePlan

STRAIGHT_TOL_IN = 1e-3
"""A leg is straight when every point of it is within this of its chord (in): 25 micrometres, far below
what a robot drives to, and above the 3e-4 in by which a spike row's pass strays from its line where it
is part of a joined path (one quintic refitted through the whole chain, routines/chain.py)."""

MOVING_TOL_IN_PER_S = 1e-6
"""A segment ends (or starts) moving when its translational speed there is above this (in/s): the plan
runs on into the next segment at speed (docs/design.md §10)."""

STILL_TOL = 1e-9
"""A segment stands still (a hold or a turn in place) when its position moves less than this (in);
a turn in place is one whose heading changes by more than this (rad)."""

SHORT_WAY_LIMIT_RAD = math.pi - 1e-6
"""RoadRunner and Pedro turn the shorter way between two headings (a turn of exactly pi the way the
rounding of sin(+-pi) decides): a heading change at least this large (rad) is written so that it goes
the way the plan turns."""


TARGET_ROADRUNNER = (
    "RoadRunner 1.0.1 (com.acmerobotics.roadrunner:core and :actions), road-runner-ftc 0.1.25 and",
    "the road-runner-quickstart's MecanumDrive as of its SDK 11.0 merge (September 2025:",
    "drive.localizer.getPose(), drive.setDrivePowers(PoseVelocity2d), messages.PoseMessage and",
    "MecanumCommandMessage), FTC Dashboard 0.5, FTC SDK 11.0 (LinearOpMode, @Autonomous).",
)
TARGET_PEDRO = (
    "Pedro Pathing 2.1 (com.pedropathing:ftc 2.1.x: Follower, PathChain, BezierLine, BezierCurve,",
    "Pose, parametric callbacks, Drivetrain.xVelocity() and yVelocity()) with the Pedro quickstart's",
    "pedroPathing.Constants.createFollower(hardwareMap), FTC SDK 11.0 (OpMode, @Autonomous).",
)
"""The APIs each export is written against (the file's header and docs/robot_code.md name them)."""

HOOKS_BEGIN = "// ===== YOUR MECHANISMS: fill these in ====="
HOOKS_END = "// ===== END OF YOUR MECHANISMS ====="

_HOOKS_BLOCK = """\
    {begin}
    // basebot-plan calls these at the planned times; each must return at once (start the motion, do
    // not wait for it): the drive keeps following while they run.

    /** Spin the flywheel up to ticksPerS (encoder ticks/s); called at the start of a shot's action. */
    public void spinUpFlywheel(double ticksPerS) {{
    }}

    /** Start feeding this many artifacts into the flywheel; the plan stands still for the feed. */
    public void feed(int artifacts) {{
    }}

    /** Start the intake: an intake pass, or a gate's collecting pass, begins. */
    public void intakeOn() {{
    }}

    /** Stop the intake: the pass is over. */
    public void intakeOff() {{
    }}

    /** The robot stands against the gate's lever: push it if a mechanism does. */
    public void pushGate() {{
    }}
    {end}
"""


def hooks_block() -> str:
    """The marked block of hook methods every generated class holds (:mod:`.events`), indented for a
    class body."""
    return _HOOKS_BLOCK.format(begin=HOOKS_BEGIN, end=HOOKS_END)


def check_exportable(
    plan: RoutinePlan | None, allow_infeasible: object, how_to_force: str = "pass allow_infeasible=True"
) -> list[str]:
    """The warning lines for the file's top: none for a feasible plan or a bare trajectory; for an
    infeasible plan, its failing checks when ``allow_infeasible`` is true, else a ParameterError naming
    the routine, its failing checks and ``how_to_force`` (the command line says ``pass --force``)."""
    if not isinstance(allow_infeasible, bool):
        raise ParameterError(f"allow_infeasible must be True or False, got {allow_infeasible!r}")
    if plan is None or plan.feasible:
        return []
    failing = [java_comment(c.message) for c in plan.checks]
    if not allow_infeasible:
        raise ParameterError(
            f"routine {plan.routine.name!r} is not feasible ({'; '.join(failing)}): no Java is written for "
            f"it; {how_to_force} to export it anyway (the file's top then says so)"
        )
    return ["WARNING: THIS ROUTINE IS NOT FEASIBLE; it was exported with --force:", *failing]


def file_header(
    generator: str, plan: RoutinePlan | None, target: tuple[str, ...], warnings: list[str]
) -> list[str]:
    """The comment block at the top of a generated file: what made it from what, the APIs it targets,
    and (first of all) any warning."""
    from .._version import __version__

    if plan is None:
        title = "a trajectory"
    else:
        title = f"{java_comment(plan.routine.name)} ({plan.routine.alliance} alliance)"
    lines = [*warnings, *([""] if warnings else [])]
    lines += [f"Generated by basebot-plan {__version__} ({generator}) from {title}.", "Written for:", *target]
    return ["/*", *(f" * {line}".rstrip() for line in lines), " */"]


def plan_and_trajectory(plan_or_trajectory: object) -> tuple[RoutinePlan | None, Trajectory]:
    """``(plan, its trajectory)`` for a RoutinePlan, ``(None, trajectory)`` for a Trajectory."""
    if isinstance(plan_or_trajectory, RoutinePlan):
        return plan_or_trajectory, plan_or_trajectory.trajectory
    return None, instance_of(plan_or_trajectory, Trajectory, "plan_or_trajectory")


def java_comment(text: str) -> str:
    """``text`` safe inside a Java comment: one line, no ``*/``."""
    return text.replace("*/", "* /").replace("\n", " ")


@dataclass(frozen=True)
class PlanPart:
    """Where a segment of the routine's trajectory is: the action's index and label, the leg part
    (``"drive"``, ``"intake"``, ``"feed"``, ...) and its speed cap (in/s, or ``None``)."""

    index: int
    label: str
    part: str
    speed_cap_in_per_s: float | None = None

    def note(self) -> str:
        """`` (action i, label: part)``, for a comment."""
        return f" (action {self.index}, {self.label}: {self.part})"


def parts_of_segments(plan: RoutinePlan | None) -> dict[int, PlanPart]:
    """``{id(segment): PlanPart}`` for every segment of the plan's trajectory, read off its typed legs
    (each :class:`~basebot_plan.routines.records.LegPart` holds the trajectory piece it drives);
    empty without a plan."""
    if plan is None:
        return {}
    return {
        id(segment): PlanPart(leg.index, leg.label, part.what, part.speed_cap_in_per_s)
        for leg in plan.timeline
        for part in leg.parts
        for segment in part.trajectory.segments
    }


def note(where: PlanPart | None) -> str:
    """:meth:`PlanPart.note`, or ``""`` without a plan."""
    return "" if where is None else where.note()


def end_speeds(segment) -> tuple[float, float]:
    """A segment's translational speed (in/s) at its start and at its end."""
    vel = segment.sample_field(np.array([0.0, float(segment.duration)]))[1]
    return float(np.hypot(*vel[0, :2])), float(np.hypot(*vel[1, :2]))


def runs_on(previous, segment) -> bool:
    """True when ``previous`` ends moving and ``segment`` starts at that speed: the plan does not stop
    between them (a join at speed, docs/design.md §10)."""
    if previous is None:
        return False
    speed = end_speeds(previous)[1]
    return speed > MOVING_TOL_IN_PER_S and abs(end_speeds(segment)[0] - speed) <= 1e-6 * max(1.0, speed)


def distance_into(segment, into_s: float) -> float:
    """How far (in) a segment has driven from its start after ``into_s`` (s): the sum of the chords
    between 257 of its planned positions on [0, into_s] (within about 1e-5 in of the arc length on
    the planner's curves)."""
    points = segment.sample_field(np.linspace(0.0, into_s, 257))[0][:, :2]
    return float(np.sum(np.hypot(*np.diff(points, axis=0).T)))


def within_chord(points_xy: np.ndarray, start_xy: np.ndarray, end_xy: np.ndarray) -> bool:
    """Every point (N, 2) within :data:`STRAIGHT_TOL_IN` of the line through ``start_xy`` and ``end_xy``."""
    chord = end_xy - start_xy
    normal = np.array([-chord[1], chord[0]]) / np.hypot(*chord)
    return bool(np.max(np.abs((points_xy - start_xy) @ normal)) <= STRAIGHT_TOL_IN)


def segment_still(segment, pose0: np.ndarray) -> bool:
    """True when the segment's translation stays at ``pose0`` (a hold or a turn in place)."""
    poses = segment.sample_field(np.linspace(0.0, segment.duration, 9))[0]
    return bool(np.max(np.abs(poses[:, :2] - pose0[:2])) <= STILL_TOL)


def segment_straight(segment, pose0: np.ndarray, pose1: np.ndarray) -> bool:
    """True when the segment's translation runs along the chord from ``pose0`` to ``pose1``."""
    poses = segment.sample_field(np.linspace(0.0, segment.duration, 33))[0][:, :2]
    return within_chord(poses, pose0[:2], pose1[:2])


def halved_where_turning(edges: np.ndarray, heading_at) -> np.ndarray:
    """``edges`` (E,) (s, in) with the middle added to every interval whose heading turns by
    :data:`SHORT_WAY_LIMIT_RAD` or more (again until none does): RoadRunner and Pedro interpolate a
    heading between two ends the shorter way, so each stretch must turn by less than pi to turn the way
    the plan does. ``heading_at(s)`` (M,) -> (M,): the plan's heading (rad)."""
    out = [float(edges[0])]
    for hi in edges[1:]:
        pending = [float(hi)]
        while pending:
            lo, top = out[-1], pending[-1]
            h = heading_at(np.array([lo, top]))
            if abs(h[1] - h[0]) >= SHORT_WAY_LIMIT_RAD:
                pending.append(0.5 * (lo + top))
            else:
                out.append(pending.pop())
    return np.array(out)


def free_path_knots(segment, min_step_in: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Knots of an :class:`~basebot_plan.motion.OptimalSegment` for a spline through them: the
    poses (M, 3) about ``min_step_in`` apart (the last always kept) after the first, and the direction
    of travel at each (M,) (rad): the velocity's where the robot moves, else the chord's to the next
    knot. The first entry is the start (its tangent the first direction of travel)."""
    q, v = segment.pose_knots, segment.vel_knots
    keep = [0]
    for k in range(1, len(q)):
        if np.hypot(*(q[k, :2] - q[keep[-1], :2])) >= min_step_in or k == len(q) - 1:
            keep.append(k)
    poses = q[keep]
    tangents = []
    for i, k in enumerate(keep):
        if np.hypot(*v[k, :2]) > 1e-6:
            tangents.append(math.atan2(v[k, 1], v[k, 0]))
        else:
            a, b = (poses[i], poses[i + 1]) if i + 1 < len(keep) else (poses[i - 1], poses[i])
            tangents.append(math.atan2(b[1] - a[1], b[0] - a[0]))
    return poses, np.array(tangents)


def turn_steps(heading0_rad: float, heading1_rad: float) -> list[float]:
    """The headings (rad) to turn to, one after another, to go from ``heading0_rad`` to ``heading1_rad``
    the way the plan turns: the end alone for a turn under :data:`SHORT_WAY_LIMIT_RAD`, else m equal
    steps of at most 120 deg, m = ceil(|delta| / (2 pi / 3)), each of which the shorter way follows."""
    delta = heading1_rad - heading0_rad
    if abs(delta) < SHORT_WAY_LIMIT_RAD:
        return [heading1_rad]
    m = math.ceil(abs(delta) / (2.0 * math.pi / 3.0))
    return [heading0_rad + delta * j / m for j in range(1, m + 1)]


def straight_steps(pose0: np.ndarray, pose1: np.ndarray) -> np.ndarray:
    """The poses (m, 3) to drive to, one after another, to go in a straight line from ``pose0`` to
    ``pose1`` (each (3,)) turning the way the plan does: the headings of :func:`turn_steps`, each at
    the same fraction j / m of the chord (one pose, ``pose1``, for a turn under
    :data:`SHORT_WAY_LIMIT_RAD`)."""
    headings = turn_steps(float(pose0[2]), float(pose1[2]))
    fraction = np.arange(1, len(headings) + 1)[:, None] / len(headings)
    return np.column_stack([pose0[:2] + fraction * (pose1[:2] - pose0[:2]), headings])


def java_double(value: float) -> str:
    """A Java double literal that parses back to the same double (``repr``)."""
    return repr(float(value))


def java_angle(heading_rad: float) -> str:
    """A heading as a Java double wrapped to (-pi, pi] (RoadRunner's ``Rotation2d`` has no turn count)."""
    return java_double(wrap_angle_float(heading_rad))


def event_members(events: tuple) -> list[str]:
    """The class members that hold the routine's events (:func:`~.events.robot_events`), indented for a
    class body: ``EVENT_T_S`` (their planned times, s) and ``runEvent(i)``, which calls event i's hook;
    the exports call ``runEvent(i)`` where event i happens."""
    times = ", ".join(java_double(e.t_s) for e in events)
    cases = []
    for k, event in enumerate(events):
        cases += [
            f"            case {k}: // {event.comment()}",
            f"                {event.call()};",
            "                break;",
        ]
    return [
        "    /** When each event happens in the plan (s from the start), in order; runEvent(i) runs it. */",
        f"    public static final double[] EVENT_T_S = {{{times}}};",
        "",
        "    /** Calls event i's hook (the marked block below). */",
        "    public void runEvent(int i) {",
        "        switch (i) {",
        *cases,
        "            default:",
        "                break;",
        "        }",
        "    }",
    ]


def event_note(event) -> str:
    """``intakeOn() at 4.332 s: action 1, intake goal_side``: a comment beside ``runEvent(i)``."""
    return f"{event.call()} {event.comment()}"
