"""The routine's mechanism events, as the Java exports call them: which hook, when, with what.

Each event is a call of one of the hooks every generated class declares in its marked block
(:data:`HOOKS`), at a planned time on the routine's clock, read off the plan's typed timeline
(:class:`~basebot_plan.routines.records.Leg` and its parts) and its shots
(:class:`~basebot_plan.routines.records.ShotRecord`):

- ``spinUpFlywheel(ticksPerS)`` at the start of every shot's action, at the speed its first artifact
  leaves at (``release_ticks_per_s[0]``; a stopped shot's ``ticks_per_s``): the planned lead is the time
  from there to the first feed (the table's flywheel column turns on at the same time,
  :mod:`basebot_plan.outputs.table`). A volley on the move releases each artifact at its own speed, so
  it also sets the next artifact's speed the moment one leaves (at ``release_s[k - 1]``), where it
  differs;
- ``feed(artifacts)`` where the feeding starts: at the start of a stopped shot's ``"feed"`` part (the
  plan holds still for it), and on the move half a feed slot (``feed_time_per_artifact_s`` / 2) before
  the first release, inside the ``"shoot"`` pass (each release is the middle of its slot, as stopped);
- ``intakeOn()`` at the start and ``intakeOff()`` at the end of each intake window: a run of
  ``"intake"`` parts, or of a gate's ``"collect"`` parts (its collecting pass and the wait after it);
- ``pushGate()`` at the start of each ``"push"`` part (the robot stands against the gate's lever).

Where each falls on the plan's trajectory: :attr:`RobotEvent.segment` is the index of the segment it
happens in (``len(segments)``: the routine's end) and :attr:`RobotEvent.into_s` the time from that
segment's start. Every event but the on-the-move volley's falls on a boundary between two segments (a
part is made of whole segments, ``into_s`` = 0), which is where a builder call or a step goes; the
volley's fall inside its ``"shoot"`` pass, a segment that moves, where the exports place them by the
distance along it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..routines.records import RoutinePlan

HOOKS = ("spinUpFlywheel", "feed", "intakeOn", "intakeOff", "pushGate")
"""The hook methods of the generated classes, in the order the marked block declares them."""

_INTAKE_PARTS = ("intake", "collect")


@dataclass(frozen=True)
class RobotEvent:
    """One hook call at a planned time.

    Attributes:
        t_s: when, on the routine's clock (s).
        hook: one of :data:`HOOKS`.
        segment: the trajectory segment it happens in (``len(segments)``: the end of the routine).
        into_s: the time from that segment's start (s); 0 on a boundary between segments.
        action_index, label: the routine action it belongs to.
        ticks_per_s: ``spinUpFlywheel``'s flywheel speed (ticks/s), else ``None``.
        artifacts: ``feed``'s artifact count, else ``None``.
    """

    t_s: float
    hook: str
    segment: int
    into_s: float
    action_index: int
    label: str
    ticks_per_s: float | None = None
    artifacts: int | None = None

    def call(self) -> str:
        """The Java call, e.g. ``spinUpFlywheel(2486.33)``, ``feed(3)``, ``intakeOn()``."""
        if self.ticks_per_s is not None:
            return f"{self.hook}({self.ticks_per_s!r})"
        if self.artifacts is not None:
            return f"{self.hook}({self.artifacts})"
        return f"{self.hook}()"

    def comment(self) -> str:
        """``at 4.330 s: action 1, intake goal_side``, for the generated code."""
        return f"at {self.t_s:.3f} s: action {self.action_index}, {self.label}".replace("*/", "* /")


def robot_events(plan: RoutinePlan | None) -> tuple[RobotEvent, ...]:
    """Every hook call of ``plan``, in time order (module docstring); none without a plan."""
    if plan is None:
        return ()
    segments = plan.trajectory.segments
    first_segment = {id(s): k for k, s in enumerate(segments)}
    segment_start_s = np.concatenate([[0.0], np.cumsum([s.duration for s in segments])])
    half_slot_s = 0.5 * plan.trajectory.robot.shooter.feed_time_per_artifact_s
    shots = {shot.index: shot for shot in plan.shots}
    events: list[RobotEvent] = []
    for leg in plan.timeline:
        starts = [first_segment[id(p.trajectory.segments[0])] for p in leg.parts]
        ends = [k + len(p.trajectory.segments) for k, p in zip(starts, leg.parts, strict=True)]

        def at_boundary(t_s: float, hook: str, segment: int, leg=leg, **values) -> RobotEvent:
            return RobotEvent(float(t_s), hook, segment, 0.0, leg.index, leg.label, **values)

        def inside(t_s: float, hook: str, first: int, last: int, leg=leg, **values) -> RobotEvent:
            """An event at ``t_s`` in one of the segments ``first`` .. ``last - 1``."""
            k = first + int(np.searchsorted(segment_start_s[first + 1 : last], t_s, side="right"))
            return RobotEvent(
                float(t_s), hook, k, float(t_s - segment_start_s[k]), leg.index, leg.label, **values
            )

        shot = shots.get(leg.index)
        if shot is not None:
            ticks = shot.release_ticks_per_s[0]
            events.append(at_boundary(leg.start_s, "spinUpFlywheel", starts[0], ticks_per_s=float(ticks)))
        in_window = False
        for i, part in enumerate(leg.parts):
            intake = part.what in _INTAKE_PARTS
            if intake and not in_window:
                events.append(at_boundary(part.start_s, "intakeOn", starts[i]))
            if in_window and not intake:
                events.append(at_boundary(part.start_s, "intakeOff", starts[i]))
            in_window = intake
            if part.what == "feed":
                events.append(at_boundary(part.start_s, "feed", starts[i], artifacts=shot.balls))
            elif part.what == "shoot":
                span = (starts[i], ends[i])
                events.append(inside(shot.release_s[0] - half_slot_s, "feed", *span, artifacts=shot.balls))
                speeds = shot.release_ticks_per_s
                for k in range(1, len(speeds)):
                    if speeds[k] != speeds[k - 1]:
                        t_s = shot.release_s[k - 1]
                        events.append(inside(t_s, "spinUpFlywheel", *span, ticks_per_s=float(speeds[k])))
            elif part.what == "push":
                events.append(at_boundary(part.start_s, "pushGate", starts[i]))
        if in_window:
            events.append(at_boundary(leg.parts[-1].end_s, "intakeOff", ends[-1]))
    return tuple(sorted(events, key=lambda e: (e.segment, e.into_s, e.t_s)))
