"""The planned routine as records: its legs and their parts, its shots, its checks (docs/design.md §10).

:func:`~basebot_plan.routines.planner.plan_routine` answers with a :class:`RoutinePlan`: one :class:`Leg`
per action (of a :class:`LegKind`, its time spent in :class:`LegPart` s, each with the trajectory piece it
drives), every :class:`ShotRecord`, every :class:`RoutineCheck` failed and passed, the whole trajectory,
the score and the game's state at the end. The score, the exports, the viewer and ``simulate`` read these.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np

from ..errors import RoutineInfeasibleError
from ..field import Field
from ..geometry import heading_deg as heading_deg_of
from ..motion.trajectory import Trajectory
from .game import GameState, ScoreParts, Volley
from .routine import Routine

_MOVING_IN_PER_S = 1e-6  # a part's end at a speed above this runs on (in/s)


class LegKind(enum.Enum):
    """What kind of action a :class:`Leg` plans."""

    SHOOT = "shoot"
    INTAKE = "intake"
    GATE = "gate"
    DRIVE = "drive"
    TURN = "turn"
    WAIT = "wait"
    PARK = "park"


@dataclass(frozen=True)
class LegPart:
    """One stretch of a leg: what it is spent on, when, and the trajectory piece that drives it.

    Attributes:
        what: ``"drive"``, ``"turn"``, ``"intake"``, ``"push"`` (against the gate's lever), ``"collect"``
            (a gate's released artifacts), ``"flywheel"`` (waiting for it to reach speed), ``"feed"``,
            ``"shoot"`` (a volley fired while driving on) or ``"wait"``.
        start_s: on the routine's clock (s); duration_s: how long (s).
        trajectory: the piece of the routine's trajectory it covers (a hold while standing). A moving
            part may start and end at speed where the plan runs on from the part before or into the one
            after (docs/design.md §10): the pieces meet at one velocity.
        speed_cap_in_per_s: the speed cap over it, or ``None``; a gate approach caps its last inches only.
    """

    what: str
    start_s: float
    duration_s: float
    trajectory: Trajectory = field(repr=False)
    speed_cap_in_per_s: float | None = None

    @property
    def end_s(self) -> float:
        return self.start_s + self.duration_s

    @property
    def start_speed_in_per_s(self) -> float:
        """Its translational speed at its start (in/s): 0 from rest, above 0 where it runs on."""
        return self._speeds()[0]

    @property
    def end_speed_in_per_s(self) -> float:
        """Its translational speed at its end (in/s): 0 where the robot stops, above 0 where it runs on."""
        return self._speeds()[1]

    def _speeds(self) -> tuple[float, float]:
        vel = self.trajectory.sample(np.array([0.0, self.trajectory.duration])).vel_field
        return float(np.hypot(*vel[0, :2])), float(np.hypot(*vel[1, :2]))


@dataclass(frozen=True)
class Leg:
    """One action as planned: the typed record the score, the exports, the viewer and ``simulate`` read.

    Attributes:
        index: the action's position in the routine; kind: what it is (:class:`LegKind`); label: a
            short description.
        start_s, end_s: on the routine's clock (s).
        parts: how the time is spent, in order (:class:`LegPart`).
        picked_up: the colours it picked up (an intake or a gate), in order.
        volley: what it scored (a shot), or ``None``.
        notes: what the planner did on its own (a via point it added to clear an obstacle).
    """

    index: int
    kind: LegKind
    label: str
    start_s: float
    end_s: float
    parts: tuple[LegPart, ...]
    picked_up: str = ""
    volley: Volley | None = None
    notes: tuple[str, ...] = ()


@dataclass(frozen=True)
class ShotRecord:
    """A planned shot: the action it belongs to, the pose, its distance, flywheel speed and margins, and
    what it scored (:class:`~basebot_plan.routines.game.Volley`: colours, classified, overflow, ramp
    after).

    Attributes:
        pose_field: where the volley is fired from (stopped), or where its pass starts (on the move).
        ticks_per_s, margin_ft, distance_ft: the stopped shot's from ``pose_field``.
        release_s: each artifact's release time on the routine's clock (s): the middle of its feed slot
            when stopped, the release planner's time on the move (docs/design.md §5).
        release_ticks_per_s: the flywheel speed each artifact leaves at (ticks/s).
        on_the_move: fired while driving.
    """

    index: int
    pose_field: np.ndarray
    distance_ft: float
    ticks_per_s: float
    margin_ft: float
    flywheel_headroom_ticks_per_s: float
    balls: int
    volley: Volley
    release_s: tuple[float, ...] = ()
    release_ticks_per_s: tuple[float, ...] = ()
    on_the_move: bool = False


@dataclass(frozen=True)
class RoutineCheck:
    """A check: the action (``-1`` for the whole routine), a machine-readable reason and the message a
    person reads (a failing one in :attr:`RoutinePlan.checks`, a passed one in :attr:`RoutinePlan.passed`)."""

    index: int
    reason: str
    message: str


@dataclass(frozen=True)
class RoutinePlan:
    """The planned routine.

    Attributes:
        routine: what was planned (for its alliance).
        timeline: one :class:`Leg` per action.
        trajectory: every leg, one after another (holds while shooting and waiting).
        shots: every shot (:class:`ShotRecord`).
        checks: every failure (empty when feasible).
        passed: every check that passed, a line each (what was checked).
        total_time_s: when the last action ends; slack_s: the time limit less that (negative = over).
        score_parts: the points by the field file's rules, every artifact launched taken as scored
            (:class:`~basebot_plan.routines.game.ScoreParts`: classified, overflow, pattern, leave).
        game: the game's state at the end (held, rows taken, the ramp, every volley).
    """

    routine: Routine
    timeline: tuple[Leg, ...]
    trajectory: Trajectory
    shots: tuple[ShotRecord, ...]
    checks: tuple[RoutineCheck, ...]
    passed: tuple[RoutineCheck, ...]
    total_time_s: float
    slack_s: float
    score_parts: ScoreParts
    game: GameState
    field: Field = field(repr=False)

    @property
    def estimated_score(self) -> int:
        """The sum of :attr:`score_parts`."""
        return self.score_parts.total

    @property
    def feasible(self) -> bool:
        """True when no check failed (within the drive limits, clear of the field, in time)."""
        return not self.checks

    def assert_feasible(self) -> None:
        """Raise :class:`RoutineInfeasibleError` listing every failing check (for a team's pytest)."""
        if self.checks:
            raise RoutineInfeasibleError(self)

    def follow(self, drive=None, **kwargs):
        """The reference's control loop over the whole routine on ``drive`` (a SimDrive at the routine's
        start by default), firing ``feeder`` (a keyword argument, e.g. the robot's feeder servo) at
        every artifact's planned release time (:attr:`release_times_s`, unless ``releases_s`` is given);
        keyword arguments go to :func:`~basebot_plan.drive.follower.follow`."""
        from ..drive.follower import follow
        from ..drive.sim import SimDrive

        if drive is None:
            drive = SimDrive(self.trajectory.robot, initial_pose_field=self.trajectory.start_pose_field)
        kwargs.setdefault("releases_s", self.release_times_s)
        return follow(self.trajectory, drive, **kwargs)

    @property
    def release_times_s(self) -> tuple[float, ...]:
        """Every artifact's planned release time on the routine's clock (s), in order, volley by volley."""
        return tuple(t for shot in self.shots for t in shot.release_s)

    def to_dict(self) -> dict:
        """The plan as JSON-able data (headings in degrees wrapped to (-180, 180], as the CLI prints them)."""

        def pose(p):
            heading_deg = heading_deg_of(float(p[2]))
            return {"x_in": float(p[0]), "y_in": float(p[1]), "heading_deg": heading_deg}

        return {
            "name": self.routine.name,
            "alliance": self.routine.alliance,
            "feasible": self.feasible,
            "total_time_s": self.total_time_s,
            "time_limit_s": self.routine.time_limit_s,
            "slack_s": self.slack_s,
            "estimated_score": self.estimated_score,
            "score_parts": self.score_parts.to_dict(),
            "motif": self.routine.motif,
            "timeline": [
                {
                    "index": e.index,
                    "kind": e.kind.value,
                    "action": e.label,
                    "start_s": e.start_s,
                    "end_s": e.end_s,
                    "parts": [_part_dict(p) for p in e.parts],
                    "picked_up": e.picked_up,
                    "notes": list(e.notes),
                }
                | ({} if e.volley is None else {"scored": _volley_dict(e.volley)})
                for e in self.timeline
            ],
            "shots": [
                {
                    "index": s.index,
                    "pose": pose(s.pose_field),
                    "distance_ft": s.distance_ft,
                    "ticks_per_s": s.ticks_per_s,
                    "margin_ft": s.margin_ft,
                    "flywheel_headroom_ticks_per_s": s.flywheel_headroom_ticks_per_s,
                    "balls": s.balls,
                    "ramp_count": len(s.volley.ramp_after),
                }
                for s in self.shots
            ],
            "checks": [{"index": c.index, "reason": c.reason, "message": c.message} for c in self.checks],
            "passed": [{"index": c.index, "reason": c.reason, "message": c.message} for c in self.passed],
            "start_pose": pose(self.trajectory.start_pose_field),
            "end_pose": pose(self.trajectory.end_pose_field),
        }


def _part_dict(part: LegPart) -> dict:
    """A part as JSON-able data: its cap where it has one, its end speeds where it runs on at speed."""
    out = {"what": part.what, "start_s": part.start_s, "duration_s": part.duration_s}
    if part.speed_cap_in_per_s is not None:
        out["speed_cap_in_per_s"] = part.speed_cap_in_per_s
    for key, speed in (
        ("start_speed_in_per_s", part.start_speed_in_per_s),
        ("end_speed_in_per_s", part.end_speed_in_per_s),
    ):
        if speed > _MOVING_IN_PER_S:
            out[key] = speed
    return out


def _volley_dict(volley: Volley) -> dict:
    return {
        "colours": volley.colours,
        "classified": volley.classified,
        "overflow": volley.overflow,
        "ramp_after": volley.ramp_after,
        "ramp_count": len(volley.ramp_after),
    }
