"""ReadingMonitor: the follower's plausibility checks of every drive reading, bounds worked by hand."""

import math

import pytest

from basebot_plan import DriveFaultError, ParameterError, RobotParams
from basebot_plan.drive.interface import DriveReading
from basebot_plan.drive.monitor import ReadingMonitor
from basebot_plan.params import SafetyParams

IN_PER_TICK = 0.002958762251124946  # reference §4.6
# robot file safety defaults: 150 in/s dead wheels, 15 rad/s heading, 7-15 V; slack 20 ticks, 0.05 rad
TICKS_IN_20_MS = 150.0 * 0.02 / IN_PER_TICK + 20.0  # about 1034 ticks
RAD_IN_20_MS = 15.0 * 0.02 + 0.05  # 0.35 rad


def reading(t=0.0, par=0, perp=0, heading=0.0, rate=0.0, volts=12.0, par_vel=None, perp_vel=None):
    return DriveReading(t, par, perp, heading, rate, volts, par_vel, perp_vel)


def checked(*readings):
    monitor = ReadingMonitor()
    for k, r in enumerate(readings):
        monitor.check(r, k)


@pytest.mark.parametrize("volts", [7.0, 12.0, 15.0])
def test_plausible_battery_voltages_pass(volts):
    checked(reading(volts=volts))


@pytest.mark.parametrize("volts", [6.99, 15.01, 0.0, -12.0, math.nan, math.inf])
def test_implausible_battery_voltages_are_faults(volts):
    with pytest.raises(DriveFaultError) as info:
        checked(reading(), reading(t=0.02, volts=volts))
    assert info.value.reading == "battery_volts" and info.value.loop == 1


def test_the_battery_range_comes_from_the_robot_file():
    monitor = ReadingMonitor(RobotParams(safety=SafetyParams(min_battery_volts=10.0, max_battery_volts=13.0)))
    with pytest.raises(DriveFaultError, match=r"\[10.0, 13.0\]"):
        monitor.check(reading(volts=9.5), 3)


def test_encoder_jumps_up_to_the_speed_bound_pass_and_beyond_are_faults():
    below, above = int(TICKS_IN_20_MS) - 1, int(TICKS_IN_20_MS) + 2
    checked(reading(), reading(t=0.02, par=below, perp=-below))
    for name in ("par", "perp"):
        with pytest.raises(DriveFaultError) as info:
            checked(reading(), reading(t=0.02, **{name: above}))
        assert info.value.reading == f"{name}_ticks" and info.value.value == above


def test_heading_jumps_are_bounded_by_the_rate_and_wrap_around():
    checked(reading(), reading(t=0.02, heading=RAD_IN_20_MS - 0.01))
    checked(reading(heading=3.1), reading(t=0.02, heading=-3.1))  # 0.08 rad across the wrap
    with pytest.raises(DriveFaultError) as info:
        checked(reading(), reading(t=0.02, heading=RAD_IN_20_MS + 0.01))
    assert info.value.reading == "heading_rad"


def test_velocity_readings_and_rates_are_bounded():
    fast = 150.0 / IN_PER_TICK + 1.0
    with pytest.raises(DriveFaultError, match="par_vel_ticks_per_s"):
        checked(reading(par_vel=fast, perp_vel=0.0))
    with pytest.raises(DriveFaultError, match="heading_rate_rad_per_s"):
        checked(reading(rate=15.5))


def test_time_running_backwards_is_a_fault_and_equal_times_are_not():
    checked(reading(t=1.0), reading(t=1.0))
    with pytest.raises(DriveFaultError) as info:
        checked(reading(t=1.0), reading(t=0.9))
    assert info.value.reading == "time_s"


@pytest.mark.parametrize("bad", [None, "12", (0.0, 0, 0, 0.0, 0.0, 12.0)])
def test_a_drive_must_return_a_reading(bad):
    with pytest.raises(DriveFaultError) as info:
        ReadingMonitor().check(bad, 4)
    assert info.value.reading == "reading" and "loop 4" in str(info.value)


@pytest.mark.parametrize("field", ["par_ticks", "heading_rad", "time_s"])
def test_non_numbers_in_a_reading_are_faults(field):
    bad = reading()
    object.__setattr__(bad, field, "x")
    with pytest.raises(DriveFaultError) as info:
        ReadingMonitor().check(bad, 0)
    assert info.value.reading == field


def test_the_clock_may_advance_at_most_five_loop_periods_between_readings():
    checked(reading(t=1.0), reading(t=1.099))  # within 5 periods of 20 ms
    with pytest.raises(DriveFaultError, match=r"at most 0.1 s \(5 loop periods of 0.02 s\)") as info:
        checked(reading(t=1.0), reading(t=1.1001))
    assert info.value.reading == "time_s" and info.value.value == 1.1001
    monitor = ReadingMonitor(loop_period_s=0.01, max_clock_gap_loops=2.0)
    monitor.check(reading(t=0.0), 0)
    with pytest.raises(DriveFaultError, match=r"at most 0.02 s"):
        monitor.check(reading(t=0.03), 1)


def test_motion_is_judged_against_the_loop_period_not_the_reported_clock():
    # 80 ms on the drive's clock would allow 4076 ticks; one 20 ms loop period allows 1034
    with pytest.raises(DriveFaultError) as info:
        checked(reading(), reading(t=0.08, par=2000))
    assert info.value.reading == "par_ticks"
    with pytest.raises(DriveFaultError) as info:
        checked(reading(), reading(t=0.08, heading=0.5))
    assert info.value.reading == "heading_rad"
    slow = ReadingMonitor(loop_period_s=0.1)  # a 10 Hz loop: 5090 ticks
    slow.check(reading(), 0)
    slow.check(reading(t=0.1, par=5000), 1)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"loop_period_s": 0.0}, "loop_period_s"),
        ({"loop_period_s": math.nan}, "loop_period_s"),
        ({"max_clock_gap_loops": 0.5}, "max_clock_gap_loops"),
    ],
)
def test_bad_monitor_arguments(kwargs, name):
    with pytest.raises(ParameterError, match=name):
        ReadingMonitor(**kwargs)
