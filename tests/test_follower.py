"""The closed loop (reference Algorithm 4.8) on SimDrive: tracking, robustness, convergence, settling."""

import dataclasses
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from basebot_plan import DriveFaultError, ParameterError, RobotParams, Trajectory
from basebot_plan.drive import Drive
from basebot_plan.drive.follow_options import AimAssist
from basebot_plan.drive.follower import follow
from basebot_plan.drive.interface import DriveReading
from basebot_plan.drive.replay import ReplayDrive
from basebot_plan.drive.sim import SimDrive, SimLimelight
from basebot_plan.errors import DriveCallError
from basebot_plan.geometry import wrap_angle
from basebot_plan.motion.timing import plan_path
from basebot_plan.params import ControllerGains, FeedforwardParams
from basebot_plan.robot import HolonomicController, MecanumKinematics, MotorFeedforward
from basebot_plan.robot.odometry import TwoDeadWheelLocalizer

FACE_GOAL = np.array([[-12.0, -63.0, math.pi / 2], [-12.0, 12.0, math.radians(135.0)]])
LINE_48 = np.array([[0.0, 0.0, 0.0], [48.0, 0.0, 0.0]])


@pytest.fixture(scope="module")
def face_goal():
    return plan_path(FACE_GOAL)


@pytest.fixture(scope="module")
def line_48():
    return plan_path(LINE_48)


def test_follower_runs_the_given_controller_on_the_estimated_pose(line_48):
    # Start off the path and with RoadRunner's feedforward rotation: the logged command must be the
    # controller's, on the logged target and estimated pose (velocity gains zero: no velocity term).
    controller = HolonomicController(ControllerGains(axial_gain_per_s=3.0), rotate_feedforward=False)
    start = line_48.start_pose_field + np.array([1.0, 2.0, 0.3])
    log = follow(line_48, SimDrive(initial_pose_field=start), controller=controller, initial_pose_field=start)
    target_vel = line_48.sample(log.time_s).vel_field
    expected = controller.command(log.target_pose_field, target_vel, log.estimated_pose_field).vel_robot
    np.testing.assert_allclose(log.command_vel_robot, expected, atol=1e-9)
    # and the powers are the feedforward of that command's wheel speeds and the trajectory's accelerations
    robot = line_48.robot
    kin = MecanumKinematics.from_drive(robot.drive)
    wheel_acc = kin.inverse(line_48.sample(log.time_s).acc_robot)
    powers = MotorFeedforward.from_params(robot).powers(kin.inverse(expected), wheel_acc, log.battery_volts)
    np.testing.assert_allclose(log.unclipped_powers, powers.unclipped, atol=1e-9)


def test_sim_and_replay_drives_are_drives():
    assert isinstance(SimDrive(), Drive)
    assert isinstance(ReplayDrive.from_file(Path(__file__).parent / "data" / "sim_follow.csv"), Drive)


@pytest.mark.parametrize("name", ["face_goal", "line_48"])
def test_nominal_tracking_within_half_an_inch(name, request):
    trajectory = request.getfixturevalue(name)
    log = follow(trajectory, SimDrive(initial_pose_field=trajectory.start_pose_field))
    m = log.metrics
    assert m.pose_source == "true"
    assert m.max_position_error_in < 0.5
    assert m.final_heading_error_rad < math.radians(1.0)
    assert log.settled and m.settle_time_s >= trajectory.duration
    assert m.saturated_fraction == 0.0
    # the true pose ends at the trajectory's end (independent of the metrics code)
    assert np.hypot(*(log.true_pose_field[-1, :2] - trajectory.end_pose_field[:2])) < 0.5


def test_the_localizers_float_step_follows_exactly_as_its_checked_update(face_goal):
    # the follower runs the two-dead-wheel localizer's float step on the checked reading, and any other
    # localizer (here the same one, subclassed) through update: the two runs are the same to the bit
    class Checked(TwoDeadWheelLocalizer):
        pass

    def run(localizer):
        sim = SimDrive(
            initial_pose_field=face_goal.start_pose_field, encoder_noise_ticks=2.0, imu_noise_rad=2e-4, seed=3
        )
        return follow(face_goal, sim, localizer=localizer)

    fast = run(TwoDeadWheelLocalizer(initial_pose_field=face_goal.start_pose_field))
    checked = run(Checked(initial_pose_field=face_goal.start_pose_field))
    np.testing.assert_array_equal(fast.estimated_pose_field, checked.estimated_pose_field)
    np.testing.assert_array_equal(fast.unclipped_powers, checked.unclipped_powers)
    np.testing.assert_array_equal(fast.true_pose_field, checked.true_pose_field)
    assert fast.settled and len(fast.time_s) > 100


def test_robust_to_ten_percent_mismatch_noise_and_drift(face_goal):
    ff = FeedforwardParams()
    true_robot = RobotParams(
        feedforward=FeedforwardParams(
            ks_volts=ff.ks_volts,
            kv_volts_per_tick_per_s=1.1 * ff.kv_volts_per_tick_per_s,
            ka_volts_per_tick_per_s2=1.1 * ff.ka_volts_per_tick_per_s2,
        )
    )
    sim = SimDrive(
        true_robot,
        initial_pose_field=face_goal.start_pose_field,
        encoder_noise_ticks=2.0,
        imu_noise_rad=2e-4,
        imu_drift_rad_per_s=2e-3,
        seed=11,
    )
    log = follow(face_goal, sim)
    assert log.metrics.max_position_error_in < 2.0
    assert log.settled


def test_starting_three_inches_off_the_path_converges(line_48):
    start = line_48.start_pose_field + np.array([0.0, 3.0, 0.0])
    log = follow(line_48, SimDrive(initial_pose_field=start), initial_pose_field=start)
    error = np.hypot(*(log.true_pose_field[:, :2] - log.target_pose_field[:, :2]).T)
    assert error[0] == pytest.approx(3.0, abs=1e-9)
    assert error[log.time_s >= 1.0].max() < 0.5  # lateral gain 7/s: e^-7 of the offset is left by 1 s
    assert log.settled and log.metrics.final_position_error_in < 0.5


def test_a_drive_that_cannot_move_times_out(line_48):
    stuck = RobotParams(feedforward=FeedforwardParams(ks_volts=13.0))  # 12 V never overcomes 13 V
    dead = SimDrive(stuck)
    # a drive that cannot keep up passes follow's tracking bound (24 in): None logs it to its timeout
    log = follow(line_48, dead, timeout_after_end_s=0.5, max_tracking_error_in=None)
    assert not log.settled and log.metrics.settle_time_s is None
    assert log.time_s[-1] == pytest.approx(line_48.duration + 0.5, abs=0.02)
    assert log.metrics.final_position_error_in == pytest.approx(48.0)
    assert log.metrics.saturated_fraction > 0.5


class StillDrive:
    """A drive that never moves and records what is written."""

    def __init__(self):
        self.time_s, self.writes = 0.0, []

    def read(self):
        return DriveReading(self.time_s, 0, 0, 0.0, 0.0, 12.0, 0.0, 0.0)

    def write(self, powers):
        self.writes.append(np.array(powers))

    def wait_until(self, time_s):
        self.time_s = time_s


@pytest.mark.parametrize("delay", [0, 1])
def test_powers_from_loop_k_are_written_at_loop_k_plus_delay(line_48, delay):
    drive = StillDrive()
    log = follow(line_48, drive, timeout_after_end_s=0.1, delay_loops=delay, max_tracking_error_in=None)
    writes = np.array(drive.writes[:-1])  # the last write stops the motors
    assert np.all(drive.writes[-1] == 0.0)
    assert len(writes) == len(log.time_s)
    if delay:
        assert np.all(writes[0] == 0.0)
    computed = np.clip(log.unclipped_powers, -1.0, 1.0)
    assert writes[delay:] == pytest.approx(computed[: len(computed) - delay], abs=1e-12)
    assert np.any(computed != 0.0)
    np.testing.assert_array_equal(log.powers, writes)  # the log holds what was written


def test_aim_assist_turns_toward_the_goal():
    goal = np.array([60.0, 0.0])
    pose = np.array([0.0, 0.0, math.radians(10.0)])  # the goal is 10 deg to the right
    hold = Trajectory.hold(pose, 1.5)
    camera = SimLimelight(goal)
    aimed = follow(hold, SimDrive(initial_pose_field=pose), aim=AimAssist(camera), timeout_after_end_s=0.5)
    assert aimed.tx_deg[0] == pytest.approx(10.0)
    assert abs(camera.observe(aimed.true_pose_field[-1]).tx_deg) < 0.5
    plain = follow(hold, SimDrive(initial_pose_field=pose), timeout_after_end_s=0.5)
    assert plain.tx_deg is None
    assert camera.observe(plain.true_pose_field[-1]).tx_deg == pytest.approx(10.0, abs=0.1)
    # outside the shooting window the assist does nothing
    later = follow(
        hold,
        SimDrive(initial_pose_field=pose),
        aim=AimAssist(camera, windows_s=((5.0, 6.0),)),
        timeout_after_end_s=0.0,
    )
    assert np.all(np.isnan(later.tx_deg))
    assert camera.observe(later.true_pose_field[-1]).tx_deg == pytest.approx(10.0, abs=0.1)


def test_bad_arguments_raise_parameter_error(line_48):
    with pytest.raises(ParameterError, match="loop_hz"):
        follow(line_48, SimDrive(), loop_hz=0.0)
    with pytest.raises(ParameterError, match="delay_loops"):
        follow(line_48, SimDrive(), delay_loops=-1)
    with pytest.raises(ParameterError, match="drive"):
        follow(line_48, object())
    with pytest.raises(ParameterError, match="trajectory"):
        follow(LINE_48, SimDrive())
    with pytest.raises(ParameterError, match=r"initial_pose_field must have shape \(3,\)"):
        follow(line_48, SimDrive(), initial_pose_field=np.zeros((2, 3)))


def test_at_rest_on_the_target_commands_zero_power():
    # zero error, zero target velocity and acceleration: every wheel speed is 0, and sign(0) = 0
    # (docs/design.md §3)
    drive = StillDrive()
    log = follow(Trajectory.hold(np.zeros(3), 0.1), drive, timeout_after_end_s=0.0)
    np.testing.assert_array_equal(log.unclipped_powers, 0.0)


class FixedLocalizer:
    """Reports one pose and velocity whatever the readings."""

    def __init__(self, pose, vel):
        self.pose, self.vel_robot = np.array(pose, dtype=float), np.array(vel, dtype=float)

    def update(self, *args, **kwargs):
        return self.pose


@pytest.mark.parametrize(
    "offset, vel, settles",
    [
        ((0.3, 0.0, math.radians(0.5)), (0.5, 0.0, 0.0), True),  # inside 0.5 in, 1 deg, 1 in/s
        ((2.0, 0.0, 0.0), (0.0, 0.0, 0.0), False),  # 2 in away
        ((0.0, 0.0, math.radians(3.0)), (0.0, 0.0, 0.0), False),  # 3 deg off
        ((0.0, 0.0, 0.0), (5.0, 0.0, 0.0), False),  # on the pose but still moving at 5 in/s
    ],
)
def test_settle_needs_position_heading_and_speed(offset, vel, settles):
    end = np.array([10.0, -5.0, 0.4])
    hold = Trajectory.hold(end, 0.1)
    log = follow(
        hold, StillDrive(), localizer=FixedLocalizer(end + np.array(offset), vel), timeout_after_end_s=0.2
    )
    assert log.settled is settles
    if settles:
        assert log.metrics.settle_time_s == pytest.approx(0.1)  # the first loop at the end, 5 / 50 Hz
    else:
        assert log.metrics.settle_time_s is None


# --- faults: every way out of follow() leaves the motors at zero power ---------------------------


class RecordingSim(SimDrive):
    """A SimDrive that records every write and can be told to misbehave at one read."""

    def __init__(self, fault_at_read=None, fault=None, **kwargs):
        super().__init__(**kwargs)
        self.writes, self.reads, self.fault_at_read, self.fault = [], 0, fault_at_read, fault

    def read(self):
        reading = super().read()
        self.reads += 1
        if self.reads - 1 == self.fault_at_read:
            return self.fault(reading)
        return reading

    def write(self, powers):
        self.writes.append(np.array(powers, dtype=float))
        super().write(powers)


def _replace(**changes):
    return lambda reading: dataclasses.replace(reading, **changes)


def _raise(exc):
    def fault(reading):
        raise exc

    return fault


# read 0 latches the clock; read k + 1 belongs to loop k
FAULTS = [
    ("battery_volts", _replace(battery_volts=math.nan)),
    ("battery_volts", _replace(battery_volts=-12.0)),
    ("battery_volts", _replace(battery_volts=0.0)),
    ("battery_volts", _replace(battery_volts=40.0)),
    ("par_ticks", _replace(par_ticks=math.nan)),
    ("perp_ticks", _replace(perp_ticks=math.inf)),
    ("heading_rad", _replace(heading_rad=math.nan)),
    ("heading_rate_rad_per_s", _replace(heading_rate_rad_per_s=math.nan)),
    ("par_vel_ticks_per_s", _replace(par_vel_ticks_per_s=math.nan)),
    ("perp_vel_ticks_per_s", _replace(perp_vel_ticks_per_s=None)),  # one dead wheel's velocity alone
    ("time_s", _replace(time_s=math.nan)),
    ("par_ticks", lambda r: dataclasses.replace(r, par_ticks=r.par_ticks + 100_000)),  # 300 in in 20 ms
    ("heading_rad", lambda r: dataclasses.replace(r, heading_rad=wrap_angle(r.heading_rad + 1.0))),
    ("time_s", lambda r: dataclasses.replace(r, time_s=r.time_s - 1.0)),
    ("reading", lambda r: None),
]


@pytest.mark.parametrize(
    ("reading", "fault"), FAULTS, ids=[f"{name}-{i}" for i, (name, _) in enumerate(FAULTS)]
)
def test_a_bad_reading_stops_the_drive_and_raises(line_48, reading, fault):
    drive = RecordingSim(fault_at_read=11, fault=fault, initial_pose_field=line_48.start_pose_field)
    with pytest.raises(DriveFaultError) as info:
        follow(line_48, drive)
    assert info.value.reading == reading and info.value.loop == 10
    assert "loop 10" in str(info.value) and reading in str(info.value)
    assert np.all(drive.writes[-1] == 0.0)  # stopped
    assert len(drive.writes) == 11  # loops 0-9 wrote, then the stop; the bad reading reached no power
    assert all(np.all(np.isfinite(w)) for w in drive.writes)
    assert np.any(np.abs(drive.writes[5]) > 0.05)  # it was driving before the fault


@pytest.mark.parametrize(
    ("exc", "raised"),
    [(RuntimeError("USB disconnected"), DriveCallError), (KeyboardInterrupt(), KeyboardInterrupt)],
)
def test_an_exception_from_the_drive_leaves_it_at_zero_power(line_48, exc, raised):
    drive = RecordingSim(fault_at_read=11, fault=_raise(exc), initial_pose_field=line_48.start_pose_field)
    with pytest.raises(raised) as info:
        follow(line_48, drive)
    assert info.value is exc or info.value.__cause__ is exc  # wrapped and chained, or as it is
    assert np.any(np.abs(drive.writes[-2]) > 0.05) and np.all(drive.writes[-1] == 0.0)
    assert np.all(drive.powers == 0.0)  # the simulated motors are off


def test_an_exception_from_the_localizer_leaves_the_drive_at_zero_power(line_48):
    class BrokenLocalizer:
        vel_robot = np.zeros(3)

        def __init__(self):
            self.calls = 0

        def update(self, *args, **kwargs):
            self.calls += 1
            if self.calls > 5:
                raise ZeroDivisionError("broken")
            return line_48.start_pose_field

    drive = RecordingSim(initial_pose_field=line_48.start_pose_field)
    with pytest.raises(ZeroDivisionError):
        follow(line_48, drive, localizer=BrokenLocalizer())
    assert np.all(drive.writes[-1] == 0.0)


def test_non_finite_powers_from_a_nan_velocity_estimate_are_a_fault(line_48):
    class NanVelocity:
        vel_robot = np.array([math.nan, 0.0, 0.0])

        def update(self, *args, **kwargs):
            return line_48.start_pose_field

    gains = ControllerGains(axial_vel_gain=0.5)
    drive = RecordingSim(initial_pose_field=line_48.start_pose_field)
    with pytest.raises(DriveFaultError) as info:
        follow(line_48, drive, localizer=NanVelocity(), controller=HolonomicController(gains))
    assert info.value.reading == "powers" and info.value.loop == 0
    assert len(drive.writes) == 1 and np.all(drive.writes[0] == 0.0)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"loop_hz": 1e9}, "loop_hz"),
        ({"loop_hz": 0.0}, "loop_hz"),
        ({"timeout_after_end_s": 1e12}, "timeout_after_end_s"),
        ({"delay_loops": 10**12}, "delay_loops"),
        ({"controller": "x"}, "controller"),
        ({"localizer": object()}, "localizer"),
        ({"aim": 5}, "aim"),
        ({"robot": "x"}, "robot"),
    ],
)
def test_bad_follow_arguments_are_refused_before_the_drive_is_touched(line_48, kwargs, name):
    drive = RecordingSim()
    with pytest.raises(ParameterError, match=name):
        follow(line_48, drive, **kwargs)
    assert drive.writes == [] and drive.reads == 0


def test_too_many_loops_are_refused(line_48):
    long = Trajectory.hold(np.zeros(3), 3000.0)
    with pytest.raises(ParameterError, match="loops"):
        follow(long, RecordingSim(), loop_hz=1000.0)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"camera": None}, "camera"),
        ({"windows_s": 5}, "windows_s"),
        ({"windows_s": [(2.0, 1.0)]}, r"windows_s\[0\]"),
        ({"windows_s": [(0.0, math.nan)]}, r"windows_s\[0\]"),
        ({"mode": "triple"}, "mode"),
    ],
)
def test_bad_aim_assist(kwargs, name):
    args = {"camera": SimLimelight((0.0, 0.0)), **kwargs}
    with pytest.raises(ParameterError, match=name):
        AimAssist(**args)


def test_aim_assist_windows_accept_any_iterable_of_pairs():
    aim = AimAssist(SimLimelight((0.0, 0.0)), windows_s=(w for w in [[1, 2], (3.0, 4.0)]))
    assert aim.windows_s == ((1.0, 2.0), (3.0, 4.0))
    assert aim.active(1.5) and not aim.active(2.5)


def test_a_simdrive_made_without_a_pose_starts_on_the_trajectory():
    # the shortest call: follow(trajectory, SimDrive()) for a path that starts far from the origin
    trajectory = plan_path(FACE_GOAL)
    log = follow(trajectory, SimDrive())
    np.testing.assert_allclose(log.true_pose_field[0], trajectory.start_pose_field, atol=1e-9)
    assert log.metrics.max_position_error_in < 0.5 and log.settled


def test_a_simdrive_placed_elsewhere_than_the_localizer_is_refused(line_48):
    away = line_48.start_pose_field + np.array([30.0, 0.0, 0.0])
    with pytest.raises(ParameterError, match=r"30.0 in, 0.0 deg apart"):
        follow(line_48, SimDrive(initial_pose_field=away))
    turned = line_48.start_pose_field + np.array([0.0, 0.0, math.radians(5.0)])
    with pytest.raises(ParameterError, match="5.0 deg apart"):
        follow(line_48, SimDrive(initial_pose_field=turned))
    near = line_48.start_pose_field + np.array([0.5, 0.5, math.radians(1.0)])  # within 1 in and 2 deg
    assert follow(line_48, SimDrive(initial_pose_field=near)).settled


def test_place_is_only_for_an_unplaced_simulator_before_it_moves():
    drive = SimDrive()
    drive.place([1.0, 2.0, 0.5])
    np.testing.assert_allclose(drive.true_pose_field, [1.0, 2.0, 0.5])
    with pytest.raises(ParameterError, match="place"):
        drive.place([0.0, 0.0, 0.0])
    moved = SimDrive()
    moved.wait_until(0.1)
    with pytest.raises(ParameterError, match="place"):
        moved.place([0.0, 0.0, 0.0])


# --- the feeder: each artifact fired at its planned time, and logged --------------------------------


class ClockedFeeder:
    """A feeder that notes the drive's clock and true state at each feed()."""

    def __init__(self, drive, fail_at=None):
        self.drive, self.fail_at, self.fed = drive, fail_at, []

    def feed(self):
        if len(self.fed) == self.fail_at:
            raise RuntimeError("feeder servo jammed")
        self.fed.append((self.drive.read().time_s, self.drive.true_pose_field.copy()))


def test_the_feeder_fires_at_each_planned_time_within_half_a_loop_and_each_release_is_logged(line_48):
    planned = (0.31, 0.3149, 1.0, line_48.duration)  # two due in one 20 ms loop, one at the very end
    drive = SimDrive(initial_pose_field=line_48.start_pose_field)
    feeder = ClockedFeeder(drive)
    log = follow(line_48, drive, releases_s=planned, feeder=feeder)
    assert len(feeder.fed) == len(log.releases) == len(planned)
    t0 = log.time_s[0]
    for release, want, (clock_s, true_pose) in zip(log.releases, planned, feeder.fed, strict=True):
        assert release.planned_s == want
        assert abs(release.time_s - want) <= 0.5 / 50.0 + 1e-12  # the nearest 50 Hz loop
        assert clock_s - t0 == pytest.approx(release.time_s, abs=1e-9)  # fired in that loop
        assert np.allclose(release.true_pose_field, true_pose)
        assert np.allclose(release.true_pose_field, log.true_pose_field[release.loop])
        assert np.allclose(release.estimated_pose_field, log.estimated_pose_field[release.loop])
    # the logged velocity is the drive's own: the true pose's rate of change about the release
    k = log.releases[2].loop
    rate = (log.true_pose_field[k + 1] - log.true_pose_field[k - 1]) / (log.time_s[k + 1] - log.time_s[k - 1])
    assert np.allclose(log.releases[2].true_vel_field, rate, atol=0.3)
    assert log.releases[2].true_vel_field[0] > 10.0  # mid-line, moving in +x


def test_a_feeder_that_raises_leaves_the_drive_at_zero_power(line_48):
    drive = RecordingSim(initial_pose_field=line_48.start_pose_field)
    with pytest.raises(DriveCallError, match="feed"):
        follow(line_48, drive, releases_s=(0.2, 0.6), feeder=ClockedFeeder(drive, fail_at=1))
    assert np.any(np.abs(drive.writes[-2]) > 0.05) and np.all(drive.writes[-1] == 0.0)
    assert np.all(drive.powers == 0.0)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"releases_s": (0.5, 0.2)}, "releases_s must be non-decreasing"),
        ({"releases_s": (-0.1,)}, "releases_s must be non-decreasing times within"),
        ({"releases_s": (1e3,)}, "releases_s must be non-decreasing times within"),
        ({"releases_s": (float("nan"),)}, "releases_s must be finite"),
        ({"releases_s": "0.5"}, "releases_s must be an iterable"),
        ({"feeder": object()}, "feeder must have a feed"),
    ],
)
def test_bad_releases_or_feeder_are_refused_before_the_drive_is_touched(line_48, kwargs, match):
    drive = RecordingSim()
    with pytest.raises(ParameterError, match=match):
        follow(line_48, drive, **kwargs)
    assert drive.writes == [] and drive.reads == 0


def test_following_imports_no_solver():
    # the follower's loop runs on a robot's 50 Hz budget: planning may need casadi, following must not
    code = (
        "import sys, numpy as np\n"
        "from basebot_plan.motion.timing import plan_path\n"
        "from basebot_plan.drive.follower import follow\n"
        "from basebot_plan.drive.sim import SimDrive\n"
        "t = plan_path(np.array([[0.0, 0.0, 0.0], [48.0, 0.0, 0.0]]))\n"
        "follow(t, SimDrive(initial_pose_field=t.start_pose_field))\n"
        "print('casadi' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
