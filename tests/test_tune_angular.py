"""The angular fit on known answers: angular-ramp logs synthesised from the closed-form response of a
first-order wheel (``test_tune_lateral.RampTruth``, independent of the code under test and of the
simulator), hand-worked small cases, the simulator's logs, and the data it must refuse."""

import dataclasses
import math

import numpy as np
import pytest
from test_tune_lateral import ROBOT_KA, ROBOT_KS, ROBOT_KV, RampTruth, hub_track

from basebot_plan.errors import ParameterError
from basebot_plan.params import FeedforwardParams
from basebot_plan.tune.angular import AngularFit, fit_angular
from basebot_plan.tune.data import EncoderTrack, RampLog, read_ramp_log

ROBOT_IN_PER_TICK, ROBOT_TRACK_WIDTH_TICKS = 0.002958762251124946, 3651.249759136032
ROBOT_PAR_Y_TICKS, ROBOT_PERP_X_TICKS = -953.3323765076996, -580.0203235462603
POWER_NAMES = ("leftPowers0", "leftPowers1", "rightPowers0", "rightPowers1")
POWER_SIGNS = np.array([-1.0, -1.0, 1.0, 1.0])


@dataclasses.dataclass(frozen=True)
class Robot:
    """A true robot for an angular ramp: feedforward (tick units), trackWidthTicks, the dead wheels' slopes
    (one entry per par / perp wheel), the drive type, and motor-encoder ticks per localizer tick."""

    ks: float = ROBOT_KS
    kv: float = ROBOT_KV
    ka: float = ROBOT_KA
    track_width_ticks: float = ROBOT_TRACK_WIDTH_TICKS
    par_y_ticks: tuple = (ROBOT_PAR_Y_TICKS,)
    perp_x_ticks: tuple = (ROBOT_PERP_X_TICKS,)
    drive_type: str = "MECANUM"
    motor_ticks_per_tick: float | None = None

    @property
    def feedforward(self):
        return FeedforwardParams(
            ks_volts=self.ks, kv_volts_per_tick_per_s=self.kv, ka_volts_per_tick_per_s2=self.ka
        )


def angular_log(robot, *, seed=0, imu_noise_rad_per_s=0.01, duration_s=10.0):
    """An angular-ramp RampLog: the wheels turn at c T omega ticks/s (c = 1 mecanum, 1/2 tank), so the
    heading is X_w / (c T); dead wheel k reads slope_k * heading; the drive encoders (if any) read
    -+ r X_w; the IMU's z rate is omega plus noise, its x and y rates noise."""
    truth = RampTruth(robot.ks, robot.kv, robot.ka, seed=seed, duration_s=duration_s)
    per_rad = (1.0 if robot.drive_type == "MECANUM" else 0.5) * robot.track_width_ticks
    x_w, w = truth.at(truth.t_e)
    heading, omega_e = x_w / per_rad, w / per_rad
    rng = truth.rng
    tracks = []
    if robot.motor_ticks_per_tick is not None:
        r = robot.motor_ticks_per_tick
        for name, sign in (("left0", -1), ("left1", -1), ("right0", 1), ("right1", 1)):
            tracks.append(hub_track(name, truth.t_e, sign * r * x_w, sign * r * w, rng))
    for group, slopes in (("par", robot.par_y_ticks), ("perp", robot.perp_x_ticks)):
        for k, slope in enumerate(slopes):
            tracks.append(hub_track(f"{group}{k}", truth.t_e, slope * heading, slope * omega_e, rng))
    _, w_imu = truth.at(truth.t_i)
    rates = rng.normal(0.0, imu_noise_rad_per_s, (truth.t_i.size, 3))
    rates[:, 2] += w_imu / per_rad
    power = truth.power[:, None] * POWER_SIGNS
    return RampLog(
        "angular-ramp",
        robot.drive_type,
        truth.t_v,
        power,
        POWER_NAMES,
        truth.volts,
        tuple(tracks),
        rates,
        "synth",
    )


CASES = {
    # the robot file's values moved by 10 %, the drive encoders recorded too (5 motor ticks per tick)
    "robot": Robot(
        1.1 * ROBOT_KS,
        0.9 * ROBOT_KV,
        1.2 * ROBOT_KA,
        1.1 * ROBOT_TRACK_WIDTH_TICKS,
        (0.9 * ROBOT_PAR_Y_TICKS,),
        (1.1 * ROBOT_PERP_X_TICKS,),
        motor_ticks_per_tick=5.0,
    ),
    # three dead wheels: two parallel, one each side
    "three": Robot(par_y_ticks=(-1800.0, 1700.0), perp_x_ticks=(-650.0,)),
    # dead wheels ten times finer (every tick-unit value with them): their velocities wrap the hub's 16 bits
    "fine": Robot(
        ROBOT_KS,
        ROBOT_KV / 10,
        ROBOT_KA / 10,
        10 * ROBOT_TRACK_WIDTH_TICKS,
        (10 * ROBOT_PAR_Y_TICKS,),
        (10 * ROBOT_PERP_X_TICKS,),
    ),
    "tank": Robot(drive_type="TANK", perp_x_ticks=(500.0,)),
}


@pytest.mark.parametrize("name", sorted(CASES))
@pytest.mark.parametrize("seed", [0, 1])
def test_known_answer_within_1_percent(name, seed):
    robot = CASES[name]
    log = angular_log(robot, seed=seed)
    if name == "fine":
        par = log.group("par")[0]
        assert np.any(par.raw_vel_ticks_per_s != par.vel_ticks_per_s)  # the wrap happened
    fit = fit_angular(log, robot.feedforward, in_per_tick=ROBOT_IN_PER_TICK)
    assert isinstance(fit, AngularFit)
    assert fit.track_width_ticks == pytest.approx(robot.track_width_ticks, rel=0.01)
    assert fit.track_width_in == pytest.approx(ROBOT_IN_PER_TICK * robot.track_width_ticks, rel=0.01)
    assert [f.slope for f in fit.par] == pytest.approx(list(robot.par_y_ticks), rel=0.01)
    assert [f.slope for f in fit.perp] == pytest.approx(list(robot.perp_x_ticks), rel=0.01)
    assert fit.perp_x_ticks == pytest.approx(robot.perp_x_ticks[0], rel=0.01)
    if len(robot.par_y_ticks) == 1:
        assert fit.par_y_ticks == pytest.approx(robot.par_y_ticks[0], rel=0.01)
        with pytest.raises(ParameterError, match="1 par dead wheels, not 2"):
            _ = fit.par0_y_ticks
    else:
        assert (fit.par0_y_ticks, fit.par1_y_ticks) == pytest.approx(robot.par_y_ticks, rel=0.01)
        with pytest.raises(ParameterError, match="2 par dead wheels, not 1: use par0_y_ticks"):
            _ = fit.par_y_ticks
    assert fit.track_width.r_squared > 0.999 and min(f.r_squared for f in fit.par + fit.perp) > 0.999
    if robot.motor_ticks_per_tick is None:
        assert fit.drive_track_width is None and fit.drive_feedforward is None


def test_drive_encoders():
    """The drive encoders give the kinematic track width in their ticks (r T) and the motors' k_V in their
    ticks (k_V / r); with feedforward=None the track width is fitted with that feedforward, so it is r T
    as well."""
    robot = CASES["robot"]
    r = robot.motor_ticks_per_tick
    log = angular_log(robot, seed=2)
    fit = fit_angular(log, robot.feedforward, in_per_tick=ROBOT_IN_PER_TICK)
    assert fit.drive_track_width_ticks == pytest.approx(r * robot.track_width_ticks, rel=0.01)
    two = fit.drive_feedforward.two_term
    assert two.kv_volts_per_tick_per_s == pytest.approx(robot.kv / r, rel=0.02)
    alone = fit_angular(log, None, in_per_tick=ROBOT_IN_PER_TICK)
    assert alone.track_width_ticks == pytest.approx(r * robot.track_width_ticks, rel=0.01)
    assert alone.par_y_ticks == fit.par_y_ticks


def test_the_acceleration_term_matters():
    """Without k_A's lag term (the page's regression) trackWidthTicks is off on a robot with 3 x the inertia;
    with it, several times closer."""
    robot = dataclasses.replace(CASES["three"], ka=3 * ROBOT_KA)
    log = angular_log(robot, seed=3)
    with_ka = fit_angular(log, robot.feedforward, in_per_tick=ROBOT_IN_PER_TICK).track_width_ticks
    no_ka = dataclasses.replace(robot.feedforward, ka_volts_per_tick_per_s2=0.0)
    without = fit_angular(log, no_ka, in_per_tick=ROBOT_IN_PER_TICK).track_width_ticks
    error, error_without = with_ka / robot.track_width_ticks - 1, without / robot.track_width_ticks - 1
    assert abs(error) < 0.003
    assert abs(error_without) > 0.01 and abs(error_without) > 4 * abs(error)


def _hand_log(t, omega, power, tracks, drive_type="MECANUM"):
    rates = np.column_stack([0 * t, 0 * t, omega])
    power = power[:, None] * POWER_SIGNS
    return RampLog("angular-ramp", drive_type, t, power, POWER_NAMES, 10.0 + 0 * t, tracks, rates, "hand")


def _track(name, t, pos, vel):
    return EncoderTrack(name, t, pos, vel, False, vel)


def _hand_ff(ka):
    return FeedforwardParams(ks_volts=0.5, kv_volts_per_tick_per_s=0.001, ka_volts_per_tick_per_s2=ka)


def test_hand_worked_steady_turn():
    """omega = 2 rad/s, trackWidthTicks 1000: the wheels turn at 2000 ticks/s, which k_S = 0.5 V and
    k_V = 0.001 V per tick/s hold with u = 2.5 V (power 0.25 at 10 V); parYTicks -900 reads -1800 ticks/s,
    perpXTicks -500 reads -1000 ticks/s."""
    t = 0.01 * np.arange(60)
    tracks = (
        _track("par0", t, -1800.0 * t, -1800.0 + 0 * t),
        _track("perp0", t, -1000.0 * t, -1000.0 + 0 * t),
    )
    fit = fit_angular(
        _hand_log(t, 2.0 + 0 * t, 0.25 + 0 * t, tracks), _hand_ff(0.0), in_per_tick=0.004, window_s=0.1
    )
    assert fit.track_width_ticks == pytest.approx(1000.0, rel=1e-12)
    assert fit.track_width_in == pytest.approx(4.0, rel=1e-12)
    assert fit.par_y_ticks == pytest.approx(-900.0, rel=1e-12)
    assert fit.perp_x_ticks == pytest.approx(-500.0, rel=1e-12)
    np.testing.assert_allclose(fit.applied_volts, 2.5)


def test_hand_worked_accelerating_turn_and_tank():
    """omega = 0.5 + 2 t rad/s (alpha = 2 rad/s^2), trackWidthTicks 1000, k_A = 1e-4: the wheels need
    u = k_S + k_V T omega + k_A T alpha = 0.5 + (0.5 + 2 t) + 0.2 V. A tank drive's wheels turn at half
    T omega (RoadRunner's TankKinematics), so the same volts turn a tank of trackWidthTicks 2000 as fast."""
    t = 0.01 * np.arange(80)
    omega = 0.5 + 2.0 * t
    heading = 0.5 * t + t**2
    power = (1.2 + 2.0 * t) / 10.0
    tracks = (
        _track("par0", t, 300.0 * heading, 300.0 * omega),
        _track("perp0", t, 100.0 * heading, 100.0 * omega),
    )
    fit = fit_angular(_hand_log(t, omega, power, tracks), _hand_ff(1e-4), in_per_tick=0.004, window_s=0.1)
    assert fit.track_width_ticks == pytest.approx(1000.0, rel=1e-9)
    assert (fit.par_y_ticks, fit.perp_x_ticks) == pytest.approx((300.0, 100.0), rel=1e-9)
    tank = fit_angular(
        _hand_log(t, omega, power, tracks, "TANK"), _hand_ff(1e-4), in_per_tick=0.004, window_s=0.1
    )
    assert tank.track_width_ticks == pytest.approx(2000.0, rel=1e-9)
    # drive encoders on that tank: left -X, right +X with X the wheel's 1000 * heading ticks
    drive = (
        _track("left0", t, -1000.0 * heading, -1000.0 * omega),
        _track("right0", t, 1000.0 * heading, 1000.0 * omega),
    )
    with_drive = fit_angular(
        _hand_log(t, omega, power, drive, "TANK"), _hand_ff(1e-4), in_per_tick=0.004, window_s=0.1
    )
    assert with_drive.drive_track_width_ticks == pytest.approx(2000.0, rel=1e-9)


def test_simulated_logs_recover_track_width_and_offsets(tmp_path):
    """The simulator's RoadRunner-format angular ramps, written and read back, over 3 seeds and 3 true robots
    drawn away from the tuned one: trackWidthTicks, parYTicks, perpXTicks within 1 %."""
    from basebot_plan.tune.ramp_sim import draw_true_robot, simulate_ramp, write_ramp_json

    for seed in range(3):
        robot = draw_true_robot(seed)
        root = simulate_ramp("angular-ramp", robot, seed=seed)
        log = read_ramp_log(write_ramp_json(tmp_path / f"angular-{seed}.json", root))
        fit = fit_angular(log, robot.feedforward, in_per_tick=robot.drive.in_per_tick)
        assert fit.track_width_ticks == pytest.approx(robot.drive.track_width_ticks, rel=0.01)
        assert fit.par_y_ticks == pytest.approx(robot.odometry.par_y_ticks, rel=0.01)
        assert fit.perp_x_ticks == pytest.approx(robot.odometry.perp_x_ticks, rel=0.01)


def test_sample_file_read_and_fitted():
    """tests/data/sim-angular-ramp.json (made by the simulator from draw_true_robot(12), its README says)."""
    from pathlib import Path

    from basebot_plan.tune.ramp_sim import draw_true_robot

    robot = draw_true_robot(12)
    log = read_ramp_log(Path(__file__).parent / "data" / "sim-angular-ramp.json")
    fit = fit_angular(log, robot.feedforward, in_per_tick=robot.drive.in_per_tick)
    assert fit.track_width_ticks == pytest.approx(robot.drive.track_width_ticks, rel=0.01)
    assert fit.par_y_ticks == pytest.approx(robot.odometry.par_y_ticks, rel=0.01)
    assert fit.perp_x_ticks == pytest.approx(robot.odometry.perp_x_ticks, rel=0.01)


# --- refusals and bad arguments ---------------------------------------------------------------------


@pytest.fixture(scope="module")
def good():
    robot = CASES["three"]
    return angular_log(robot, seed=5, duration_s=6.0), robot.feedforward


def _rates(log, rates):
    return dataclasses.replace(log, ang_vel_rad_per_s=rates)


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (
            lambda log: dataclasses.replace(log, kind="lateral-ramp"),
            "must be a angular-ramp log, got a lateral",
        ),
        (lambda log: _rates(log, None), "no IMU rates"),
        (lambda log: _rates(log, log.ang_vel_rad_per_s[:, [2, 1, 0]]), "x rate peaks at .* above the z rate"),
        (lambda log: _rates(log, log.ang_vel_rad_per_s[:, [0, 2, 1]]), "y rate peaks at"),
        (lambda log: _rates(log, log.ang_vel_rad_per_s * [1, 1, -1]), "turned clockwise"),
        (lambda log: _rates(log, 0 * log.ang_vel_rad_per_s), "no rotation"),
        (lambda log: dataclasses.replace(log, power=np.sign(log.power)), "saturated throughout"),
        (lambda log: dataclasses.replace(log, drive_type=""), "drive type ''"),
        (lambda log: dataclasses.replace(log, power_names=("x", *log.power_names[1:])), "power 'x' is not"),
    ],
)
def test_refuses_data_that_cannot_tell(good, change, match):
    log, ff = good
    with pytest.raises(ParameterError, match=match):
        fit_angular(change(log), ff, in_per_tick=ROBOT_IN_PER_TICK)


def test_refuses_too_little_rotation(good):
    log, ff = good
    rates = log.ang_vel_rad_per_s.copy()
    rates[:-10, 2] = 0.0  # turning in the last 10 samples only
    with pytest.raises(ParameterError, match="too little motion"):
        fit_angular(_rates(log, rates), ff, in_per_tick=ROBOT_IN_PER_TICK)


def test_refuses_what_the_feedforward_cannot_explain(good):
    log, ff = good
    with pytest.raises(ParameterError, match="never exceed k_S"):
        fit_angular(log, dataclasses.replace(ff, ks_volts=20.0), in_per_tick=ROBOT_IN_PER_TICK)
    with pytest.raises(ParameterError, match="feedforward=None needs the drive encoders"):
        fit_angular(log, None, in_per_tick=ROBOT_IN_PER_TICK)
    with pytest.raises(ParameterError, match="feedforward must be a FeedforwardParams"):
        fit_angular(log, "0.7, 0.0005", in_per_tick=ROBOT_IN_PER_TICK)
    with pytest.raises(ParameterError, match="log must be a RampLog, got NoneType"):
        fit_angular(None, ff, in_per_tick=ROBOT_IN_PER_TICK)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"in_per_tick": -1.0}, "in_per_tick must be > 0"),
        ({"in_per_tick": math.inf}, "in_per_tick must be finite"),
        ({"min_rate_fraction": -0.1}, "min_rate_fraction must be in"),
        ({"max_power": 1.5}, "max_power must be in"),
        ({"window_s": -0.25}, "window_s must be finite and > 0"),
        ({"window_s": "0.25"}, "window_s must be finite and > 0"),
    ],
)
def test_bad_arguments(good, kwargs, match):
    log, ff = good
    with pytest.raises(ParameterError, match=match):
        fit_angular(log, ff, **{"in_per_tick": ROBOT_IN_PER_TICK, **kwargs})
