"""ReplayDrive and replay_localization: hand-built logs, the simulator's sample log, follow() on a replay."""

import math
from pathlib import Path

import numpy as np
import pytest
from rrlog_writer import TWO_DEAD_WHEEL_INPUTS, RRLogWriter

from basebot_plan import follow
from basebot_plan.drive import Drive
from basebot_plan.drive.drive_log import drive_log_from_flight_log
from basebot_plan.drive.flight_recorder import read_flight_recorder_log
from basebot_plan.drive.replay import ReplayDrive, replay_localization
from basebot_plan.errors import LogFormatError
from basebot_plan.motion.timing import plan_path

DATA = Path(__file__).parent / "data"
IN_PER_TICK = 0.002958762251124946


def test_replay_localization_straight_line_by_hand():
    # 100 ticks per loop on the parallel wheel, no turn: x grows by 100 inPerTick per sample (§4.7)
    w = RRLogWriter(1)
    for k in range(4):
        w.write(
            "TWO_DEAD_WHEEL_INPUTS",
            TWO_DEAD_WHEEL_INPUTS,
            {
                "timestamp": k * 20_000_000,
                "par": {"position": 100 * k, "velocity": 0},
                "perp": {"position": 0, "velocity": 0},
                "yaw": 0.3,
                "pitch": 0.0,
                "roll": 0.0,
                "xRotationRate": 0.0,
                "yRotationRate": 0.0,
                "zRotationRate": 0.0,
            },
        )
    d = drive_log_from_flight_log(read_flight_recorder_log(w.bytes()), battery_volts=12.0)
    c = replay_localization(d, initial_pose_field=np.array([1.0, 2.0, 0.3]))
    step = 100 * IN_PER_TICK
    expected_x = 1.0 + step * math.cos(0.3) * np.arange(4)
    assert c.replayed_pose_field[:, 0] == pytest.approx(expected_x)
    assert math.isnan(c.max_position_difference_in)  # no ESTIMATED_POSE in this log
    with pytest.raises(LogFormatError, match="MECANUM_COMMAND"):
        drive_log_from_flight_log(read_flight_recorder_log(w.bytes()))


def test_sample_log_made_by_the_sim_replays_to_its_own_estimate():
    log = read_flight_recorder_log(DATA / "sim_follow_rev0.log")
    assert "not a real robot" in log.messages["SOURCE"][0]
    d = drive_log_from_flight_log(log)
    c = replay_localization(d)
    # the same inputs through the same localizer reproduce the estimate the run logged
    assert c.max_position_difference_in < 1e-9 and c.max_heading_difference_rad < 1e-12
    true = np.array([[m["x"], m["y"]] for m in log.messages["SIM_TRUE_POSE"]])
    assert np.hypot(*(c.replayed_pose_field[:, :2] - true).T).max() < 0.05
    assert c.max_position_error_to_target_in < 0.5  # the nominal follower's tracking (issue 5)


def test_following_a_replayed_log_reproduces_its_logged_commands(tmp_path, monkeypatch):
    # a log recorded from follow() on the sim (made afresh, so it matches today's planner); replaying its
    # sensors through follow() must write the same powers the log recorded, loop by loop
    monkeypatch.syspath_prepend(str(DATA))
    import make_samples

    make_samples.write_samples(tmp_path)
    d = drive_log_from_flight_log(read_flight_recorder_log(tmp_path / "sim_follow_rev0.log"))
    trajectory = plan_path(make_samples.FACE_GOAL)
    drive = ReplayDrive(d)
    assert isinstance(drive, Drive)
    follow(trajectory, drive)
    _, written = drive.written_powers
    n = len(d.time_s)
    assert written[:n] == pytest.approx(d.command_powers, abs=1e-9)
