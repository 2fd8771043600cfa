"""A volley fired on the move: the pass the robot drives while it fires, and when each artifact leaves
(issue 18, part 2; docs/design.md §5).

**The pass.** A straight stretch from S along a direction d at the pass's speed cap v
(``Shoot.speed_in_per_s``, else the shooter's ``moving_shot_speed_in_per_s``), ``balls`` feed times and
:data:`PASS_EXTRA_S` long: from S to ``E = S + v (balls t_feed + PASS_EXTRA_S) d``. The heading faces a
*lead point* ``V = A - v d tau`` (:class:`~basebot_plan.motion.paths.Face`): the aim point A moved against
the pass's velocity by the flight time tau of the stopped shot half way along the pass, the point a
launcher at the centre must face for the artifact, which also carries the robot's velocity, to fly
through A at a constant velocity and flight time; the release planner solves the rest exactly.

**Where** (:func:`pass_starts`). The launch zone and the flywheel's range leave a thin band in which a
shot can be fired (about 4 to 6 ft from the goal, inside the near zone's diagonal edge), so the planner
tries, nearest the next action's first point N first (by where each pass ends): passes on the way from
the robot's pose to N (late, half way, early), then passes from the shot planner's pose P toward N or
turned from that direction by each of :data:`PASS_TURNS_RAD`, each at each share
:data:`PASS_SPEED_SHARES` of v. The first whose releases plan (below), from rest at the robot's pose,
is taken: the drive to S (heading a spline that ends facing V, arriving along d) runs on into the pass,
and the pass into the next action. Where none plans, the robot stops at P to fire, and the leg's notes
say why.

**The releases** (:func:`plan_pass_releases`). On the pass's timed piece, artifact k leaves at
``t_r + k t_feed``, inside ``[t_feed / 2, duration - t_feed / 2]`` (the middles of the feed slots of a
stopped volley, which the pass replaces) and not before the flywheel has spun up from the speed it had
when the action began (the spin-up overlaps the drive to S, as for a stopped volley);
:func:`~basebot_plan.shots.moving_plan.plan_moving_release` chooses t_r and each artifact's flywheel
speed, with heading offsets from the pass's heading of at most :data:`MAX_HEADING_OFFSET_RAD` (the
robot does not turn for them: :func:`fit_pass` turns the whole pass by their mean first). Every release
pose must be in a launch zone by the field's rule. The routine planner plans the releases again when the
pass's chain is timed for good (it may then run on into the next leg); the routine fails, with the
reason, if they no longer plan.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InfeasibleShotError
from ..field import Field, Goal
from ..footprint import over_zone
from ..motion.paths import Face, Spline
from ..motion.spinup import flywheel_spinup
from ..motion.trajectory import Trajectory
from ..params import RobotParams
from ..shots.feasibility import ShotFeasibility, shot_feasibility
from ..shots.moving_plan import MovingReleasePlan, plan_moving_release
from ..shots.spread import ShotModel
from .chain import Part, Stretch, chain_pieces, time_chain

PASS_EXTRA_S = 0.1
"""ASSUMPTION: how much longer than ``balls`` feed times the pass is at its cap (s), so that the feed
slots fit in it with room to move."""
NEXT_CLEARANCE_IN = 15.0
"""ASSUMPTION: the least distance the pass leaves before the next action's first point (in)."""
TURN_IN_IN = 8.0
"""ASSUMPTION: the least distance a pass on the way starts after the robot's pose, room to turn to face
the lead point (in)."""
PASS_SPEED_SHARES = (1.0, 0.75, 0.5, 0.33)
"""The shares of the pass's speed cap tried, fastest first (a slower pass is shorter, so it fits nearer
the goal or the zone's edge)."""
PASS_TURNS_RAD = tuple(math.radians(a) for a in (0.0, 30.0, -30.0, 60.0, -60.0, 90.0, -90.0))
"""ASSUMPTION: the turns from the direction toward the next point a pass from the shot pose may take."""
MIN_PASS_SPEED_IN_PER_S = 6.0
"""ASSUMPTION: below this pass speed a volley on the move gains nothing: the robot stops for it (in/s)."""
MAX_HEADING_OFFSET_RAD = math.radians(1.0)
"""ASSUMPTION: the largest heading offset from the pass's heading an artifact may need (rad); the robot
does not turn for it, so the artifact leaves up to this far off the solved heading (about 1 in at 5 ft,
inside the opening's half width)."""


@dataclass(frozen=True)
class VolleyPass:
    """The straight pass a volley is fired from (module doc).

    Attributes:
        start_field: (3,) S, facing the lead point; end_field: (3,) E, facing it.
        heading: the pass's heading mode (:class:`~basebot_plan.motion.paths.Face` at the lead point).
        direction_rad: the direction of travel d (rad).
        speed_in_per_s: its speed cap v.
    """

    start_field: np.ndarray
    end_field: np.ndarray
    heading: Face
    direction_rad: float
    speed_in_per_s: float


def pass_starts(
    here: np.ndarray,
    shot_xy: np.ndarray,
    toward: np.ndarray,
    balls: int,
    speed_in_per_s: float,
    robot: RobotParams,
) -> list[tuple[np.ndarray, float, float]]:
    """Where a pass may start, as ``(start_xy, direction_rad, speed)``, nearest the next point first
    (module doc): on the way from ``here`` to ``toward`` (from :data:`TURN_IN_IN` after ``here``), as
    late, half way and as early as it fits; and from the shot pose ``shot_xy``, toward ``toward`` or
    turned from it by each of :data:`PASS_TURNS_RAD`; each at each of :data:`PASS_SPEED_SHARES` of
    ``speed_in_per_s``, ending :data:`NEXT_CLEARANCE_IN` or more before ``toward``, none slower than
    :data:`MIN_PASS_SPEED_IN_PER_S`. Sorted by how far each pass ends from ``toward`` (to 1e-6 in, so
    that passes as far, such as the two turned either way, keep the order above)."""
    span_s = balls * robot.shooter.feed_time_per_artifact_s + PASS_EXTRA_S
    toward = np.asarray(toward[:2], dtype=float)
    speeds = [speed_in_per_s * k for k in PASS_SPEED_SHARES if speed_in_per_s * k >= MIN_PASS_SPEED_IN_PER_S]
    candidates = []  # (start, unit direction, speed)
    along = toward - here[:2]
    length = float(np.hypot(*along))
    on_the_way = along / max(length, 1e-9)
    for speed in speeds:
        spare = length - NEXT_CLEARANCE_IN - TURN_IN_IN - speed * span_s
        if spare >= 0.0:
            candidates += [
                (here[:2] + (TURN_IN_IN + k * spare) * on_the_way, on_the_way, speed) for k in (1, 0.5, 0)
            ]
    base = math.atan2(toward[1] - shot_xy[1], toward[0] - shot_xy[0])
    for turn in PASS_TURNS_RAD:
        e = np.array([math.cos(base + turn), math.sin(base + turn)])
        candidates += [(np.asarray(shot_xy[:2], dtype=float), e, speed) for speed in speeds]
    ranked = []
    for start, e, speed in candidates:
        left = float(np.hypot(*(toward - start - speed * span_s * e)))
        if left >= NEXT_CLEARANCE_IN:
            ranked.append((left, start, math.atan2(e[1], e[0]), speed))
    ranked.sort(key=lambda c: round(c[0], 6))  # ties (mirrored turns) in the order above, whatever rounding
    return [(start, direction, speed) for _, start, direction, speed in ranked]


def volley_pass(
    start_xy: np.ndarray,
    direction_rad: float,
    speed_in_per_s: float,
    balls: int,
    flight_time_s: float,
    goal: Goal,
    robot: RobotParams,
    offset_rad: float = 0.0,
) -> VolleyPass:
    """The pass from ``start_xy`` along ``direction_rad`` for ``balls`` artifacts at ``speed_in_per_s``,
    facing the lead point of a flight of ``flight_time_s`` (module doc), turned by ``offset_rad``."""
    d = np.array([math.cos(direction_rad), math.sin(direction_rad)])
    span_s = balls * robot.shooter.feed_time_per_artifact_s + PASS_EXTRA_S
    lead = np.asarray(goal.aim_xy_in, dtype=float) - speed_in_per_s * d * flight_time_s
    start_xy = np.asarray(start_xy, dtype=float)
    end_xy = start_xy + speed_in_per_s * span_s * d
    start = np.array([start_xy[0], start_xy[1], _facing(start_xy, lead) + offset_rad])
    end = np.array([end_xy[0], end_xy[1], _facing(end_xy, lead) + offset_rad])
    heading = Face((float(lead[0]), float(lead[1])), offset_rad)
    return VolleyPass(start, end, heading, float(direction_rad), float(speed_in_per_s))


def _facing(xy: np.ndarray, point: np.ndarray) -> float:
    return float(math.atan2(point[1] - xy[1], point[0] - xy[0]))


@dataclass(frozen=True)
class PassContext:
    """What planning a pass needs of the routine: the field, the robot, the alliance (whose goal is
    aimed at), the drive's path constraints and the spread a volley's odds are weighed with."""

    field: Field
    robot: RobotParams
    alliance: str
    constraints: tuple
    shot_model: ShotModel = ShotModel()


def volley_odds(
    plan: MovingReleasePlan, pose: np.ndarray, ticks_per_s: float, start: np.ndarray, ctx: PassContext
) -> tuple[float, float]:
    """The volley's mean scoring probability fired on the move as ``plan`` releases it, and stopped at
    ``pose`` (3,) with the flywheel at ``ticks_per_s``, on a robot that started at ``start`` (3,)
    (:class:`~basebot_plan.shots.spread.ShotModel`, on the same draws)."""
    goal, shooter, model = ctx.field.goal(ctx.alliance), ctx.robot.shooter, ctx.shot_model
    moving = np.mean(
        [
            model.probability(r.pose_field, ticks, start, goal, shooter, r.vel_field)
            for r, ticks in zip(plan.releases, plan.ticks_per_s, strict=True)
        ]
    )
    return float(moving), model.probability(pose, ticks_per_s, start, goal, shooter)


def fit_pass(
    here: np.ndarray,
    from_ticks_per_s: float,
    start: tuple[np.ndarray, float, float],
    balls: int,
    ctx: PassContext,
) -> tuple[VolleyPass, MovingReleasePlan, ShotFeasibility]:
    """The pass from ``start`` (``(start_xy, direction_rad, speed)``, :func:`pass_starts`) and its
    releases, planned from rest at ``here`` (3,) after the drive there, and the stopped shot half way
    along it (its flight time sets the lead point). The pass's heading is turned by the mean offset
    the releases first asked for when one is more than :data:`MAX_HEADING_OFFSET_RAD`.

    Raises:
        BasebotError: no such shot, path, timing or release plan (the reason).
    """
    start_xy, direction, speed = start
    field, robot = ctx.field, ctx.robot
    goal = field.goal(ctx.alliance)
    d = np.array([math.cos(direction), math.sin(direction)])
    mid = start_xy + 0.5 * speed * balls * robot.shooter.feed_time_per_artifact_s * d
    middle = np.array([mid[0], mid[1], _facing(mid, np.asarray(goal.aim_xy_in))])
    at_mid = shot_feasibility(middle, goal=goal, field=field, robot=robot)
    if not at_mid.feasible:
        first = at_mid.failures[0]
        raise InfeasibleShotError(first.reason, f"half way along the pass {first.message}")
    flight_s = math.sqrt(2.0 * at_mid.margin_ft / robot.shooter.gravity_ft_per_s2)
    ticks = (from_ticks_per_s, at_mid.ticks_per_s)

    def timed(offset: float) -> tuple[VolleyPass, list[Trajectory]]:
        found = volley_pass(start_xy, direction, speed, balls, flight_s, goal, robot, offset)
        drive = Stretch(Part(-1, "drive"), (found.start_field,), (Spline(),), (direction,))
        fire = Stretch(
            Part(-1, "shoot", speed), (found.end_field,), (found.heading,), (direction,), direction
        )
        return found, chain_pieces(time_chain(here, [drive, fire], ctx.constraints, robot))

    found, pieces = timed(0.0)
    try:
        return found, plan_pass_releases(pieces[1], pieces[0].duration, balls, ticks, ctx), at_mid
    except InfeasibleShotError as exc:
        if exc.reason != "heading_off_goal":
            raise
    loose = plan_pass_releases(pieces[1], pieces[0].duration, balls, ticks, ctx, max_offset_rad=math.pi)
    found, pieces = timed(float(np.mean(loose.heading_offset_rad)))
    return found, plan_pass_releases(pieces[1], pieces[0].duration, balls, ticks, ctx), at_mid


def plan_pass_releases(
    piece: Trajectory,
    before_s: float,
    balls: int,
    ticks: tuple[float, float],
    ctx: PassContext,
    *,
    max_offset_rad: float = MAX_HEADING_OFFSET_RAD,
) -> MovingReleasePlan:
    """The releases of a volley on the pass's timed ``piece`` (module doc). ``before_s``: how long the
    action drove before the pass, while the flywheel spun up from ``ticks[0]``; the window opens when a
    spin-up to ``ticks[1]`` (the stopped shot's speed half way along the pass) is done, and the first
    artifact's own spin-up is checked against its release time. Headings within ``max_offset_rad`` of
    the pass's.

    Raises:
        InfeasibleShotError: no release plan passes every check (its reason), the flywheel is not at the
            first artifact's speed when it leaves (``"flywheel_accel_above_max"``), or a release pose is
            outside every launch zone (``"outside_launch_zone"``).
    """
    field, robot = ctx.field, ctx.robot
    shooter = robot.shooter
    feed = shooter.feed_time_per_artifact_s
    spin = flywheel_spinup(ticks[0], ticks[1], shooter=shooter).duration_s
    lo, hi = max(feed / 2.0, spin - before_s), piece.duration - feed / 2.0
    if hi - lo < (balls - 1) * feed:
        raise InfeasibleShotError(
            "flywheel_accel_above_max",
            f"the flywheel is not at speed in time to fire {balls} on the pass "
            f"({spin:.2f} s to spin up, {before_s + piece.duration:.2f} s to the pass's end)",
        )
    plan = plan_moving_release(
        piece,
        (lo, hi),
        balls=balls,
        current_ticks_per_s=ticks[0],
        goal=field.goal(ctx.alliance),
        field=field,
        robot=robot,
        max_heading_offset_rad=max_offset_rad,
    )
    if plan.spin_up_s > before_s + plan.releases[0].t_s + 1e-9:
        raise InfeasibleShotError(
            "flywheel_accel_above_max",
            f"the flywheel needs {plan.spin_up_s:.2f} s to reach the first artifact's speed, "
            f"{before_s + plan.releases[0].t_s:.2f} s after the action began",
        )
    poses = np.array([r.pose_field for r in plan.releases])
    zone_rule = field.rules.zone_rule
    inside = np.zeros(len(poses), dtype=bool)
    for zone in field.launch_zones:
        inside |= over_zone(poses, zone.polygon, robot, zone_rule)
    if field.launch_zones and not inside.all():
        k = int(np.argmin(inside))
        raise InfeasibleShotError(
            "outside_launch_zone",
            f"artifact {k + 1} would leave at ({poses[k, 0]:.1f}, {poses[k, 1]:.1f}) in, outside every "
            f"launch zone ({zone_rule} rule)",
        )
    return plan
