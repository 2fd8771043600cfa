"""Regenerate the sample drive logs in this folder from a simulated run (NOT data from a real robot).

    .venv/bin/python tests/data/make_samples.py

A SimDrive (tuned values, small encoder and IMU noise, seed 5) follows the face-the-goal path
(-12, -63, 90 deg) -> (-12, 12, 135 deg) at 50 Hz. Every read and write is recorded and written as

- ``sim_follow_rev0.log``: a RoadRunner FlightRecorder log, revision 0 as the quickstart writes it, with
  the quickstart's channels in its loop order (TARGET_POSE, TWO_DEAD_WHEEL_INPUTS, ESTIMATED_POSE,
  MECANUM_COMMAND), plus SOURCE (a string saying the simulator made it) and SIM_TRUE_POSE. Unlike the
  quickstart, which downsamples MECANUM_COMMAND, TARGET_POSE and ESTIMATED_POSE to one per 50 ms
  (``DownsampledWriter``), every loop is written, so a replay can be compared loop by loop;
- ``sim_follow.csv``: the documented drive CSV (basebot_plan.drive.drive_log), with a comment header.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from rrlog_writer import (  # noqa: E402
    MECANUM_COMMAND,
    POSE,
    TWO_DEAD_WHEEL_INPUTS,
    RRLogWriter,
    pose_message,
)

from basebot_plan.drive.drive_log import mecanum_command_message, two_dead_wheel_message  # noqa: E402
from basebot_plan.drive.follower import follow  # noqa: E402
from basebot_plan.drive.sim import SimDrive  # noqa: E402
from basebot_plan.motion.timing import plan_path  # noqa: E402

SOURCE = (
    "made by basebot_plan's SimDrive (simulated BaseBot, tuned values, encoder noise 0.5 ticks, "
    "IMU noise 1e-4 rad, seed 5) following (-12,-63,90deg)->(-12,12,135deg) at 50 Hz; not a real robot"
)
T0_NS = 1_000_000_000_000


class RecordingDrive:
    """Passes everything to a SimDrive and keeps each reading, true pose and written powers."""

    def __init__(self, sim: SimDrive):
        self.sim = sim
        self.readings, self.truths, self.writes = [], [], []

    @property
    def true_pose_field(self):
        return self.sim.true_pose_field

    def read(self):
        reading = self.sim.read()
        self.readings.append(reading)
        self.truths.append(self.sim.true_pose_field)
        return reading

    def write(self, powers):
        self.writes.append(np.asarray(powers, dtype=float).copy())
        self.sim.write(powers)

    def wait_until(self, time_s):
        self.sim.wait_until(time_s)


FACE_GOAL = np.array([[-12.0, -63.0, math.pi / 2], [-12.0, 12.0, math.radians(135.0)]])


def write_samples(folder: Path) -> None:
    """Run the simulated follow and write ``sim_follow_rev0.log`` and ``sim_follow.csv`` into ``folder``."""
    trajectory = plan_path(FACE_GOAL)
    drive = RecordingDrive(
        SimDrive(
            initial_pose_field=trajectory.start_pose_field,
            encoder_noise_ticks=0.5,
            imu_noise_rad=1e-4,
            seed=5,
        )
    )
    log = follow(trajectory, drive)
    # follow() reads once for its clock, then once per loop; the last write stops the motors
    readings, truths = drive.readings[1:], drive.truths[1:]
    writer = RRLogWriter(revision=0)
    writer.write("SOURCE", "string", SOURCE)
    rows = []
    for k, reading in enumerate(readings):
        stamp = T0_NS + round(reading.time_s * 1e9)
        target, est, true = log.target_pose_field[k], log.estimated_pose_field[k], truths[k]
        powers = drive.writes[k]
        writer.write("TARGET_POSE", POSE, pose_message(stamp, target))
        writer.write(
            "TWO_DEAD_WHEEL_INPUTS",
            TWO_DEAD_WHEEL_INPUTS,
            two_dead_wheel_message(stamp + 1000, reading),
        )
        writer.write("ESTIMATED_POSE", POSE, pose_message(stamp + 2000, est))
        writer.write(
            "MECANUM_COMMAND",
            MECANUM_COMMAND,
            mecanum_command_message(stamp + 3000, reading.battery_volts, powers),
        )
        writer.write("SIM_TRUE_POSE", POSE, pose_message(stamp + 4000, true))
        rows.append(
            [
                reading.time_s,
                *powers,
                reading.battery_volts,
                reading.par_ticks,
                reading.perp_ticks,
                reading.heading_rad,
                reading.heading_rate_rad_per_s,
            ]
        )
    (folder / "sim_follow_rev0.log").write_bytes(writer.bytes())
    header = (
        "time_s,fl_power,bl_power,br_power,fr_power,battery_volts,par_ticks,perp_ticks,heading_rad,"
        "heading_rate_rad_per_s"
    )
    lines = [f"# {SOURCE}", "# one row per 50 Hz control loop; powers are those written in that loop", header]
    lines += [",".join(f"{v:.10g}" if isinstance(v, float) else str(v) for v in row) for row in rows]
    (folder / "sim_follow.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")


if __name__ == "__main__":
    write_samples(HERE)
