"""Runs come back: a simulated run of a routine, logged loop by loop in the sampled RoadRunner form's
FlightRecorder format (the channels and message classes its run() writes, read off the generated Java,
in its order, plus what the quickstart's MecanumDrive writes around them), is read back by the replay
(``ReplayDrive.from_file``, ``replay_localization``) and by ``basebot-plan tune kA``'s reader, and gives
the simulator's own tracking error."""

import json

import javalang
import numpy as np
import pytest
from robot_code_plans import ROUTINES, shipped_plan
from rrlog_writer import (
    MECANUM_COMMAND,
    POSE,
    TWO_DEAD_WHEEL_INPUTS,
    RRLogWriter,
    downsampled,
    pose_message,
)

from basebot_plan.cli import main
from basebot_plan.drive.drive_log import mecanum_command_message, two_dead_wheel_message
from basebot_plan.drive.follower import follow
from basebot_plan.drive.replay import ReplayDrive, replay_localization
from basebot_plan.drive.sim import SimDrive
from basebot_plan.params import RobotParams
from basebot_plan.robot_code.roadrunner import export_roadrunner
from basebot_plan.robot_code.roadrunner_sampled import LOG_CHANNELS
from basebot_plan.tune.ka import fit_feedforward_flight_log

T0_NS = 7_000_000_000_000
# The quickstart's MecanumDrive constructor logs its Params once (FlightRecorder.write("MECANUM_PARAMS",
# PARAMS)): a struct of its public fields; a few of them here, enough for the reader to meet and skip.
MECANUM_PARAMS = {
    "inPerTick": "double",
    "kS": "double",
    "kV": "double",
    "kA": "double",
    "maxWheelVel": "double",
}


class RecordingDrive:
    """Passes everything to a SimDrive and keeps each reading and the powers written after it."""

    def __init__(self, sim: SimDrive):
        self.sim, self.readings, self.writes = sim, [], []

    @property
    def true_pose_field(self):
        return self.sim.true_pose_field

    def read(self):
        self.readings.append(self.sim.read())
        return self.readings[-1]

    def write(self, powers):
        self.writes.append(np.asarray(powers, dtype=float).copy())
        self.sim.write(powers)

    def wait_until(self, time_s):
        self.sim.wait_until(time_s)


def _logged_channels(source: str) -> list[tuple[str, str]]:
    """``(channel, message class)`` of every FlightRecorder.write in the sampled form's run(), in order."""
    tree = javalang.parse.parse(source)
    run = next(m for _, m in tree.filter(javalang.tree.MethodDeclaration) if m.name == "run")
    writes = [n for _, n in run.filter(javalang.tree.MethodInvocation) if n.member == "write"]
    return [(w.arguments[0].value.strip('"'), w.arguments[1].type.name) for w in writes]


def simulated_run_log(plan, revision: int) -> tuple[bytes, object]:
    """A SimDrive following ``plan`` at 50 Hz, logged as the sampled form logs each loop: TARGET_POSE,
    then updatePoseEstimate's TWO_DEAD_WHEEL_INPUTS (the localizer's) and its own ESTIMATED_POSE (through
    a 50 ms DownsampledWriter), ESTIMATED_POSE, MECANUM_COMMAND (the powers before setPower clips them).
    Returns the log's bytes and the follow's log."""
    source = export_roadrunner(plan, form="sampled", class_name="Replay")
    assert _logged_channels(source) == [
        ("TARGET_POSE", "PoseMessage"),
        ("ESTIMATED_POSE", "PoseMessage"),
        ("MECANUM_COMMAND", "MecanumCommandMessage"),
    ]
    assert [c for c, _ in _logged_channels(source)] == list(LOG_CHANNELS)
    drive = RecordingDrive(SimDrive(initial_pose_field=plan.trajectory.start_pose_field))
    followed = follow(plan.trajectory, drive)
    readings = drive.readings[1:]  # follow() reads once for its clock, then once per loop
    stamps = [T0_NS + round(r.time_s * 1e9) for r in readings]
    quickstart_estimate = downsampled([s + 1500 for s in stamps])
    writer = RRLogWriter(revision)
    writer.write("MECANUM_PARAMS", MECANUM_PARAMS, dict.fromkeys(MECANUM_PARAMS, 1.0))
    for k, reading in enumerate(readings):
        stamp = stamps[k]
        writer.write("TARGET_POSE", POSE, pose_message(stamp, followed.target_pose_field[k]))
        writer.write(
            "TWO_DEAD_WHEEL_INPUTS",
            TWO_DEAD_WHEEL_INPUTS,
            two_dead_wheel_message(stamp + 1000, reading),
        )
        if quickstart_estimate[k]:
            writer.write("ESTIMATED_POSE", POSE, pose_message(stamp + 1500, followed.estimated_pose_field[k]))
        writer.write("ESTIMATED_POSE", POSE, pose_message(stamp + 2000, followed.estimated_pose_field[k]))
        powers = followed.unclipped_powers[k]
        writer.write(
            "MECANUM_COMMAND",
            MECANUM_COMMAND,
            mecanum_command_message(stamp + 3000, reading.battery_volts, powers),
        )
    return writer.bytes(), followed


@pytest.fixture(scope="module")
def plan():
    return shipped_plan(next(r for r in ROUTINES if r.stem == "red_goal_two_rows"), "red")


@pytest.mark.parametrize("revision", [0, 1])
def test_a_logged_run_replays_to_the_simulators_tracking_error(tmp_path, plan, revision):
    raw, followed = simulated_run_log(plan, revision)
    path = tmp_path / "run.log"
    path.write_bytes(raw)
    replay = ReplayDrive.from_file(path)
    comparison = replay_localization(replay.log)
    # the replay's own localizer over the logged encoders reproduces the estimate the robot logged
    assert comparison.max_position_difference_in < 1e-9
    # and its tracking error to the logged target is the simulator's own, within 0.01 in
    sim = followed.metrics
    assert sim.max_localization_error_in < 0.01
    assert comparison.max_position_error_to_target_in == pytest.approx(sim.max_position_error_in, abs=0.01)
    estimated = np.hypot(*(followed.estimated_pose_field[:, :2] - followed.target_pose_field[:, :2]).T)
    assert comparison.max_position_error_to_target_in == pytest.approx(estimated.max(), abs=1e-9)
    # every loop's command comes back, in order
    np.testing.assert_allclose(replay.log.command_powers, followed.unclipped_powers, atol=1e-12)


def test_basebot_plan_tune_reads_the_same_log(tmp_path, plan, capsys):
    raw, followed = simulated_run_log(plan, 1)
    path = tmp_path / "run.log"
    path.write_bytes(raw)
    assert main(["tune", "kA", str(path)]) == 0
    assert "kA fit of" in capsys.readouterr().out
    fit = fit_feedforward_flight_log(path)
    # every loop's command is in the log (the last one after the last localizer sample, outside its span)
    assert fit.commands == len(followed.time_s) - 1
    # and the fit finds the simulated robot's feedforward (1.4 % and 1.8 % off today)
    robot = RobotParams().feedforward
    assert fit.three_term.ks_volts == pytest.approx(robot.ks_volts, rel=0.05)
    assert fit.three_term.kv_volts_per_tick_per_s == pytest.approx(robot.kv_volts_per_tick_per_s, rel=0.05)


def test_basebot_plan_replay_prints_the_simulators_tracking_error(tmp_path, plan, capsys):
    raw, followed = simulated_run_log(plan, 1)
    path = tmp_path / "run.log"
    path.write_bytes(raw)
    assert main(["replay", str(path), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["samples"] == len(followed.time_s)
    assert report["max_position_error_to_target_in"] == pytest.approx(
        followed.metrics.max_position_error_in, abs=0.01
    )
    assert report["max_position_difference_in"] < 1e-9
    assert main(["replay", str(path)]) == 0
    assert "tracking error to the logged target: max" in capsys.readouterr().out
    assert main(["replay", str(tmp_path / "missing.log")]) == 1
    assert "missing.log" in capsys.readouterr().err
