"""DriveLog from FlightRecorder logs with the quickstart's channels, and from the drive CSV."""

from pathlib import Path

import numpy as np
import pytest
from rrlog_writer import POSITION_VELOCITY_RAW, RRLogWriter, quickstart_log

from basebot_plan.drive.drive_log import drive_log_from_flight_log, read_drive_csv
from basebot_plan.drive.flight_recorder import read_flight_recorder_log
from basebot_plan.drive.replay import ReplayDrive
from basebot_plan.errors import LogFormatError

DATA = Path(__file__).parent / "data"


def test_revision1_fields_in_declaration_order_and_raw_encoder_fields_still_give_drive_signals():
    # revision 1 does not sort struct fields; later PositionVelocityPairs carry rawPosition, rawVelocity
    inputs = {
        "timestamp": "long",
        "par": POSITION_VELOCITY_RAW,
        "perp": POSITION_VELOCITY_RAW,
        "yaw": "double",
        "pitch": "double",
        "roll": "double",
        "xRotationRate": "double",
        "yRotationRate": "double",
        "zRotationRate": "double",
    }
    w = RRLogWriter(1)
    for k in range(3):
        w.write(
            "TWO_DEAD_WHEEL_INPUTS",
            inputs,
            {
                "timestamp": k * 10_000_000,
                "par": {"position": 7 * k, "velocity": 700, "rawPosition": -7 * k, "rawVelocity": -700},
                "perp": {"position": 3, "velocity": 0, "rawPosition": 3, "rawVelocity": 0},
                "yaw": 0.5 * k,
                "pitch": 0.0,
                "roll": 0.0,
                "xRotationRate": 0.0,
                "yRotationRate": 0.0,
                "zRotationRate": 50.0,
            },
        )
    log = read_flight_recorder_log(w.bytes())
    assert [name for name, _ in log.schemas["TWO_DEAD_WHEEL_INPUTS"].fields] == list(inputs)
    d = drive_log_from_flight_log(log, battery_volts=12.0)
    assert d.time_s == pytest.approx([0.0, 0.01, 0.02])
    assert d.par_ticks.tolist() == [0, 7, 14] and d.par_vel_ticks_per_s.tolist() == [700] * 3
    assert d.heading_rad.tolist() == [0.0, 0.5, 1.0] and d.perp_ticks.tolist() == [3] * 3


def test_quickstart_channels_become_drive_signals_and_replay():
    d = drive_log_from_flight_log(read_flight_recorder_log(quickstart_log(revision=0)))
    assert d.time_s == pytest.approx(0.02 * np.arange(5))
    assert d.par_ticks.tolist() == [0, 100, 200, 300, 400]
    assert d.perp_vel_ticks_per_s.tolist() == [-50] * 5
    assert d.heading_rate_rad_per_s.tolist() == [0.5] * 5
    # each sample takes the last command before it: the previous loop's (the first takes the first)
    assert d.battery_volts == pytest.approx([12.5, 12.5, 12.4, 12.3, 12.2])
    assert d.command_powers[0].tolist() == [0.1, 0.2, 0.3, 0.4]
    drive = ReplayDrive(d)
    drive.wait_until(0.05)
    r = drive.read()
    assert r.time_s == pytest.approx(0.04) and r.par_ticks == 200
    drive.write(np.array([2.0, 0.0, 0.0, -0.5]))
    times, powers = drive.written_powers
    assert powers.tolist() == [[1.0, 0.0, 0.0, -0.5]] and times.tolist() == [0.05]


def test_sample_csv_reads_and_matches_the_log():
    d_csv = read_drive_csv(DATA / "sim_follow.csv")
    d_log = drive_log_from_flight_log(read_flight_recorder_log(DATA / "sim_follow_rev0.log"))
    assert d_csv.par_ticks.tolist() == d_log.par_ticks.tolist()
    assert d_csv.heading_rad == pytest.approx(d_log.heading_rad, abs=1e-9)
    assert d_csv.command_powers == pytest.approx(d_log.command_powers, abs=1e-9)
    assert ReplayDrive.from_file(DATA / "sim_follow.csv").read().battery_volts == pytest.approx(12.0)


def test_csv_errors_name_the_line(tmp_path):
    header = "time_s,fl_power,bl_power,br_power,fr_power,battery_volts,par_ticks,perp_ticks,heading_rad"
    bad = tmp_path / "bad.csv"
    bad.write_text(f"# comment\n{header}\n0,0,0,0,0,12,0,0,0\n0.02,0,0,x,0,12,0,0,0\n")
    with pytest.raises(LogFormatError, match="line 4"):
        read_drive_csv(bad)
    bad.write_text("time_s,fl_power\n0,0\n")
    with pytest.raises(LogFormatError, match="missing columns"):
        read_drive_csv(bad)
    bad.write_text(f"{header}\n0,0,0,0,0,12,0,0,0\n0,0,0,0,0,12,0,0,0\n")
    with pytest.raises(LogFormatError, match="increase"):
        read_drive_csv(bad)
    ok = tmp_path / "ok.csv"
    ok.write_text(f"{header}\n0,0,0,0,0,12,0,0,0\n0.5,0,0,0,0,12,0,0,0.25\n1.0,0,0,0,0,12,0,0,0.5\n")
    assert read_drive_csv(ok).heading_rate_rad_per_s == pytest.approx([0.5, 0.5, 0.5])  # gradient


def test_csv_rejects_an_unknown_column(tmp_path):
    # a misspelt optional column would otherwise be dropped without a word
    header = (
        "time_s,fl_power,bl_power,br_power,fr_power,battery_volts,par_ticks,perp_ticks,heading_rad,"
        "par_vel_tick_per_s"
    )
    bad = tmp_path / "typo.csv"
    bad.write_text(f"{header}\n0,0,0,0,0,12,0,0,0,0\n0.02,0,0,0,0,12,0,0,0,0\n")
    with pytest.raises(LogFormatError, match="unknown columns \\['par_vel_tick_per_s'\\]"):
        read_drive_csv(bad)
