"""The follower's bad-input audit: clock jumps, divergence, absurd gains and loop rates, drive exceptions.

Every case stops the drive (zero power last) and raises a typed BasebotError naming the input, its value
and what was expected; none returns a silent result.
"""

import dataclasses
import math

import numpy as np
import pytest
from test_follower import LINE_48, RecordingSim, StillDrive

from basebot_plan import DriveFaultError, ParameterError, RobotParams, Trajectory
from basebot_plan.drive.follow_options import max_position_gain_per_s
from basebot_plan.drive.follower import FollowLog, follow
from basebot_plan.drive.sim import SimDrive
from basebot_plan.errors import BasebotError, DriveCallError, TrackingDivergedError
from basebot_plan.motion.timing import plan_path
from basebot_plan.params import ControllerGains, FeedforwardParams
from basebot_plan.robot import HolonomicController


@pytest.fixture(scope="module")
def line_48():
    return plan_path(LINE_48)


class JumpingSim(RecordingSim):
    """A SimDrive whose readings from read ``at`` on are offset: its clock by ``dt_s``, its parallel dead
    wheel by ``par_ticks`` (read 0 latches the clock; read k + 1 belongs to loop k)."""

    def __init__(self, at, dt_s, par_ticks=0, **kwargs):
        super().__init__(**kwargs)
        self.at, self.dt_s, self.par_ticks = at, dt_s, par_ticks

    def read(self):
        reading = super().read()
        if self.reads - 1 < self.at:
            return reading
        return dataclasses.replace(
            reading, time_s=reading.time_s + self.dt_s, par_ticks=reading.par_ticks + self.par_ticks
        )


def _assert_stopped_at_loop_10(drive):
    assert np.all(drive.writes[-1] == 0.0)
    assert len(drive.writes) == 11  # loops 0-9 wrote, then the stop
    assert np.any(np.abs(drive.writes[5]) > 0.05)  # it was driving before


# --- 1. clock jumps are judged against the loop period --------------------------------------------


@pytest.mark.parametrize(("dt_s", "par_ticks"), [(1e4, 10**6), (1e6, 0), (0.2, 0)])
def test_a_clock_jump_is_a_drive_fault_and_stops_the_drive(line_48, dt_s, par_ticks):
    # today: 1e4 s with 1e6 ticks drove at full power on 96 % of the loops and ended 285 in off the path
    drive = JumpingSim(11, dt_s, par_ticks, initial_pose_field=line_48.start_pose_field)
    with pytest.raises(DriveFaultError) as info:
        follow(line_48, drive)
    assert info.value.reading == "time_s" and info.value.loop == 10
    assert info.value.value == pytest.approx(drive.time_s + dt_s)
    message = str(info.value)
    assert "loop 10" in message and "time_s" in message and "loop period" in message
    assert "at most 0.1 s" in message  # 5 loop periods of 20 ms
    _assert_stopped_at_loop_10(drive)


def test_encoder_jumps_are_judged_against_the_loop_period_not_the_drives_clock(line_48):
    # the clock jumps 60 ms (4 loop periods in all, within the gap bound) while the dead wheel jumps
    # 3000 ticks (8.9 in): the reported clock would allow 4076 ticks, the 20 ms loop 1034
    drive = JumpingSim(11, 0.06, 3000, initial_pose_field=line_48.start_pose_field)
    with pytest.raises(DriveFaultError) as info:
        follow(line_48, drive)
    assert info.value.reading == "par_ticks" and info.value.loop == 10
    assert "loop period" in str(info.value) and "1034 ticks" in str(info.value)
    _assert_stopped_at_loop_10(drive)


def test_a_clock_gap_within_the_bound_is_accepted(line_48):
    log = follow(line_48, JumpingSim(11, 0.06, initial_pose_field=line_48.start_pose_field))
    assert log.settled and log.metrics.max_position_error_in < 0.5


# --- 2. loop rates and gains outside the stated ranges; divergence ---------------------------------


@pytest.mark.parametrize("loop_hz", [1.0, 4.9, 1001.0])
def test_loop_rates_outside_5_to_1000_hz_are_refused(line_48, loop_hz):
    drive = RecordingSim()
    with pytest.raises(ParameterError, match=rf"loop_hz must be in \[5, 1000\] Hz, got {loop_hz}"):
        follow(line_48, drive, loop_hz=loop_hz)
    assert drive.writes == [] and drive.reads == 0


GAIN_FIELDS = [f.name for f in dataclasses.fields(ControllerGains)]


@pytest.mark.parametrize("name", GAIN_FIELDS)
@pytest.mark.parametrize("value", [1e300, 1e6])
@pytest.mark.parametrize("via", ["controller", "robot"])
def test_absurd_gains_are_refused_before_the_drive_is_touched(line_48, name, value, via):
    gains = ControllerGains(**{name: value})
    kwargs = (
        {"controller": HolonomicController(gains)}
        if via == "controller"
        else {"robot": RobotParams(gains=gains)}
    )
    drive = RecordingSim()
    with pytest.raises(ParameterError) as info:
        follow(line_48, drive, **kwargs)
    message = str(info.value)
    assert f"{name} = {value:g}" in message and "at most" in message
    assert drive.writes == [] and drive.reads == 0


def test_the_position_gain_bound_is_tied_to_the_loop_rate_and_delay():
    # K / f <= 2 sin(pi / (2 (2 d + 1))): 2 with no delay, 1 with the one-loop delay
    assert max_position_gain_per_s(50.0, 0) == pytest.approx(100.0)
    assert max_position_gain_per_s(50.0, 1) == pytest.approx(50.0)
    assert max_position_gain_per_s(100.0, 1) == pytest.approx(100.0)
    assert max_position_gain_per_s(50.0, 3) == pytest.approx(100.0 * math.sin(math.pi / 14))
    hold = Trajectory.hold(np.zeros(3), 0.1)
    fast = HolonomicController(ControllerGains(heading_gain_per_s=60.0))
    with pytest.raises(ParameterError, match=r"heading_gain_per_s = 60 .*at most 50"):
        follow(hold, StillDrive(), controller=fast)
    assert follow(hold, StillDrive(), controller=fast, loop_hz=100.0).settled
    assert follow(hold, StillDrive(), controller=fast, delay_loops=0).settled


class ReversedSim(RecordingSim):
    """A SimDrive with every motor wired backwards: the feedback pushes it away from the path."""

    def write(self, powers):
        self.writes.append(np.array(powers, dtype=float))
        SimDrive.write(self, -np.asarray(powers, dtype=float))


@pytest.mark.parametrize(
    ("make", "kwargs"),
    [
        (lambda t: ReversedSim(initial_pose_field=t.start_pose_field), {}),
        (
            lambda t: RecordingSim(true_robot=RobotParams(feedforward=FeedforwardParams(ks_volts=13.0))),
            {"timeout_after_end_s": 0.5},
        ),
    ],
    ids=["reversed-motors", "cannot-move"],
)
def test_a_diverged_run_is_an_error_not_a_result(line_48, make, kwargs):
    drive = make(line_48)
    with pytest.raises(TrackingDivergedError) as info:
        follow(line_48, drive, **kwargs)
    err = info.value
    assert err.position_error_in > 24.0 or err.heading_error_rad > math.radians(90.0)
    assert "max_tracking_error_in" in str(err) and f"loop {err.loop}" in str(err)
    assert np.all(drive.writes[-1] == 0.0) and np.all(drive.powers == 0.0)
    log = err.partial_log
    assert isinstance(log, FollowLog) and len(log.time_s) == err.loop + 1 and not log.settled
    assert np.all(log.powers[-1] == 0.0) and np.all(np.isnan(log.command_vel_robot[-1]))
    assert np.hypot(*(log.target_pose_field[-1, :2] - log.estimated_pose_field[-1, :2])) == pytest.approx(
        err.position_error_in
    )


def test_the_tracking_bound_can_be_set_or_disabled(line_48):
    stuck = RobotParams(feedforward=FeedforwardParams(ks_volts=13.0))
    log = follow(line_48, SimDrive(stuck), timeout_after_end_s=0.5, max_tracking_error_in=None)
    assert not log.settled and log.metrics.final_position_error_in == pytest.approx(48.0)
    with pytest.raises(TrackingDivergedError) as info:
        follow(line_48, SimDrive(stuck), max_tracking_error_in=2.0)
    assert 2.0 < info.value.position_error_in < 2.5 and info.value.max_tracking_error_in == 2.0
    turned = line_48.start_pose_field + np.array([0.0, 0.0, math.radians(1.5)])
    with pytest.raises(TrackingDivergedError, match="max_tracking_error_rad") as info:
        follow(
            line_48,
            SimDrive(initial_pose_field=turned),
            initial_pose_field=turned,
            max_tracking_error_rad=math.radians(1.0),
        )
    assert info.value.loop == 0
    # With the position bound off, the heading bound alone still ends the run with the typed error.
    with pytest.raises(TrackingDivergedError, match="at most max_tracking_error_rad") as info:
        follow(
            line_48,
            SimDrive(initial_pose_field=turned),
            initial_pose_field=turned,
            max_tracking_error_in=None,
            max_tracking_error_rad=math.radians(1.0),
        )
    assert info.value.max_tracking_error_in is None and "max_tracking_error_in =" not in str(info.value)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"max_tracking_error_in": -1.0},
        {"max_tracking_error_in": math.nan},
        {"max_tracking_error_in": 0.0},
        {"max_tracking_error_rad": math.inf},
        {"max_tracking_error_rad": 4.0},
    ],
)
def test_bad_tracking_bounds_are_refused(line_48, kwargs):
    (name,) = kwargs
    with pytest.raises(ParameterError, match=name):
        follow(line_48, RecordingSim(), **kwargs)


# --- 3. exceptions from the drive come out typed, after zero power --------------------------------


class FailingSim(RecordingSim):
    """A SimDrive whose ``method`` raises ``exc`` on its ``at``-th call (0-based), once."""

    def __init__(self, method, at, exc, **kwargs):
        super().__init__(**kwargs)
        self.method, self.at, self.exc, self.calls = method, at, exc, 0

    def _maybe_fail(self, method):
        if method == self.method:
            self.calls += 1
            if self.calls - 1 == self.at:
                raise self.exc

    def read(self):
        self._maybe_fail("read")
        return super().read()

    def write(self, powers):
        self._maybe_fail("write")
        super().write(powers)

    def wait_until(self, time_s):
        self._maybe_fail("wait_until")
        super().wait_until(time_s)


@pytest.mark.parametrize("method", ["read", "write", "wait_until"])
def test_an_exception_from_the_drive_is_a_typed_error_after_zero_power(line_48, method):
    original = OSError("USB disconnected")
    at = {"read": 11, "write": 10, "wait_until": 10}[method]  # all in loop 10
    drive = FailingSim(method, at, original, initial_pose_field=line_48.start_pose_field)
    with pytest.raises(DriveCallError) as info:
        follow(line_48, drive)
    err = info.value
    assert isinstance(err, BasebotError) and isinstance(err, DriveFaultError)
    assert err.method == method and err.loop == 10 and err.__cause__ is original
    assert f"{method}()" in str(err) and "OSError" in str(err) and "USB disconnected" in str(err)
    assert np.all(drive.writes[-1] == 0.0) and np.all(drive.powers == 0.0)
    assert np.any(np.abs(drive.writes[5]) > 0.05)


def test_a_failing_stop_write_is_reported(line_48):
    class BrokenWrite(RecordingSim):
        def write(self, powers):
            raise OSError("motor controller gone")

    with pytest.raises(DriveCallError, match="may still be powered") as info:
        follow(line_48, BrokenWrite(initial_pose_field=line_48.start_pose_field))
    assert info.value.method == "write" and isinstance(info.value.__cause__, OSError)


@pytest.mark.parametrize("method", ["read", "write", "wait_until"])
def test_keyboard_interrupt_from_the_drive_propagates_after_zero_power(line_48, method):
    drive = FailingSim(method, 5, KeyboardInterrupt(), initial_pose_field=line_48.start_pose_field)
    with pytest.raises(KeyboardInterrupt):
        follow(line_48, drive)
    assert np.all(drive.writes[-1] == 0.0) and np.all(drive.powers == 0.0)


# --- 5. the simulator's starting pose is bounded to field scale -----------------------------------


@pytest.mark.parametrize(
    ("pose", "part"),
    [
        ([1e300, 0.0, 0.0], "x_in, y_in"),
        ([0.0, -1.5e4, 0.0], "x_in, y_in"),
        ([0.0, 0.0, 1e300], "heading_rad"),
    ],
)
def test_a_simulator_pose_beyond_field_scale_is_refused(pose, part):
    with pytest.raises(ParameterError, match=rf"initial_pose_field {part} must be within") as info:
        SimDrive(initial_pose_field=pose)
    assert "got" in str(info.value)
    with pytest.raises(ParameterError, match=rf"pose_field {part} must be within"):
        SimDrive().place(pose)
    SimDrive(initial_pose_field=[1e4, -1e4, 100.0])  # the bounds themselves are accepted
