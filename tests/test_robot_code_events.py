"""The routine's mechanism events (robot_code.events) against the plan's own timeline and shots."""

import numpy as np
import pytest
from robot_code_plans import ALLIANCES, ROUTINES, plan_segments, shipped_plan

from basebot_plan.robot_code.events import HOOKS, robot_events


@pytest.mark.parametrize("alliance", ALLIANCES)
@pytest.mark.parametrize("routine", ROUTINES, ids=lambda p: p.stem)
def test_events_are_the_plans(routine, alliance):
    plan = shipped_plan(routine, alliance)
    events = robot_events(plan)
    segments = plan_segments(plan)
    feed_s = plan.trajectory.robot.shooter.feed_time_per_artifact_s
    assert [e.t_s for e in events] == sorted(e.t_s for e in events)
    assert {e.hook for e in events} <= set(HOOKS)
    for e in events:
        # each event is where its time is on the trajectory: its segment starts into_s before it
        start = segments[e.segment].start_s if e.segment < len(segments) else plan.total_time_s
        assert e.t_s == pytest.approx(start + e.into_s, abs=1e-9)
        assert e.into_s == 0.0 or (
            0.0 < e.into_s < segments[e.segment].duration_s and segments[e.segment].moves
        )
    for shot in plan.shots:
        leg = next(leg for leg in plan.timeline if leg.index == shot.index)
        mine = [e for e in events if e.action_index == shot.index]
        spin = [e for e in mine if e.hook == "spinUpFlywheel"]
        (feed,) = [e for e in mine if e.hook == "feed"]
        # the flywheel spins up at the start of the shot's action to the first artifact's speed...
        assert spin[0].t_s == leg.start_s and spin[0].ticks_per_s == shot.release_ticks_per_s[0]
        # ...and the feed starts half a slot before the first release (a stopped shot's "feed" part)
        assert feed.artifacts == shot.balls
        assert feed.t_s == pytest.approx(shot.release_s[0] - 0.5 * feed_s, abs=1e-9)
        if not shot.on_the_move:
            assert [p.start_s for p in leg.parts if p.what == "feed"] == [feed.t_s]
            assert len(spin) == 1
        else:
            # on the move each artifact leaves at its own speed: set as the one before it leaves
            changes = [(e.t_s, e.ticks_per_s) for e in spin[1:]]
            want = [
                (shot.release_s[k - 1], shot.release_ticks_per_s[k])
                for k in range(1, shot.balls)
                if shot.release_ticks_per_s[k] != shot.release_ticks_per_s[k - 1]
            ]
            assert len(changes) == len(want) and np.allclose(changes, want, rtol=0, atol=1e-9)
    # the intake is on exactly over the intake and collect parts
    windows = [
        (p.start_s, p.start_s + p.duration_s)
        for leg in plan.timeline
        for p in leg.parts
        if p.what in ("intake", "collect")
    ]
    on = [e.t_s for e in events if e.hook == "intakeOn"]
    off = [e.t_s for e in events if e.hook == "intakeOff"]
    assert len(on) == len(off) and all(a < b for a, b in zip(on, off, strict=True))
    inside = [
        any(a <= t < b for a, b in zip(on, off, strict=True)) for t in np.linspace(0, plan.total_time_s, 3001)
    ]
    planned = [any(a <= t < b for a, b in windows) for t in np.linspace(0, plan.total_time_s, 3001)]
    assert inside == planned
    pushes = [p.start_s for leg in plan.timeline for p in leg.parts if p.what == "push"]
    assert [e.t_s for e in events if e.hook == "pushGate"] == pushes


def test_a_bare_trajectory_has_no_events():
    assert robot_events(None) == ()


def test_the_java_calls():
    plan = shipped_plan(ROUTINES[0], "red")
    calls = {e.call() for e in robot_events(plan)}
    assert "feed(3)" in calls and "intakeOn()" in calls
    assert any(c.startswith("spinUpFlywheel(") and c.endswith(")") for c in calls)
