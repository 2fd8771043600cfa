"""The standard routes are the documented ones, and the straight line takes its closed-form time."""

import math

import numpy as np
import pytest

from basebot_plan.motion.standard_paths import STANDARD_PATHS


def test_the_standard_paths_are_the_documented_ones():
    assert [p.name for p in STANDARD_PATHS][:4] == [
        "straight 48 in",
        "48 in turning 90 deg",
        "wall to shooting spot",
        "quarter turn, radius 36 in",
    ]
    trajectories = [p.plan() for p in STANDARD_PATHS]
    # the straight 48 in: +50 in/s^2 to a peak of sqrt(1800) in/s, then -30 in/s^2 (triangular)
    v_peak = math.sqrt(48.0 / (1 / 100 + 1 / 60))
    assert trajectories[0].duration == pytest.approx(v_peak / 50 + v_peak / 30, rel=1e-3)
    ends = [
        ((0, 0, 0), (48, 0, 0)),
        ((0, 0, 0), (48, 0, math.pi / 2)),
        ((-12, -63, math.pi / 2), (-12, 12, 3 * math.pi / 4)),
        ((0, -36, 0), (36, 0, math.pi / 2)),
        ((-12, -63, 1.5708), (-12, 12, 2.3562)),
    ]
    for trajectory, (start, end) in zip(trajectories, ends, strict=True):
        np.testing.assert_allclose(trajectory.start_pose_field, start, atol=1e-9)
        np.testing.assert_allclose(trajectory.end_pose_field, end, atol=1e-9)
    # the quarter turn leaves along +x and arrives along +y
    quarter = trajectories[3].sample(np.array([0.3, trajectories[3].duration - 0.3])).vel_field
    assert quarter[0, 1] == pytest.approx(0.0, abs=0.05 * abs(quarter[0, 0]))
    assert quarter[1, 0] == pytest.approx(0.0, abs=0.05 * abs(quarter[1, 1]))
