"""k_A from a step test and from FlightRecorder logs, on known answers.

Step tests are synthesised as ForwardRampLogger would log them (power written, voltage read, encoders
read, each stamped; the wheel integrated exactly with the power held between writes). Flight logs come
from ordinary runs: the routine's moves followed by the tuned robot's code (``follow``) on a ``SimDrive``
whose k_S, k_V, k_A differ from the tuned ones by 10-15 %, with the project's Monte Carlo noise and battery
sag, written in the quickstart's schemas at its rates (localizer inputs every 20 ms loop, MECANUM_COMMAND
through its 50 ms ``DownsampledWriter``) with tests/rrlog_writer.py.
"""

import dataclasses
import json
import math

import numpy as np
import pytest
from rrlog_writer import (
    MECANUM_COMMAND,
    MECANUM_LOCALIZER_INPUTS,
    TWO_DEAD_WHEEL_INPUTS,
    RRLogWriter,
    downsampled,
)

from basebot_plan.drive.drive_log import two_dead_wheel_message
from basebot_plan.drive.flight_recorder import read_flight_recorder_log
from basebot_plan.drive.follower import follow
from basebot_plan.drive.interface import DriveReading
from basebot_plan.drive.sim import SimDrive, wheel_response
from basebot_plan.errors import LogFormatError, ParameterError
from basebot_plan.motion.timing import plan_path
from basebot_plan.params import RobotParams
from basebot_plan.simulate import BATTERY_SAG_VOLTS_PER_POWER, ENCODER_NOISE_TICKS, IMU_NOISE_RAD
from basebot_plan.tune import read_ramp_log
from basebot_plan.tune.forward import held_volts
from basebot_plan.tune.forward import three_term_fit as _three_term
from basebot_plan.tune.ka import FlightLogFit, fit_feedforward_flight_log, fit_ka_step
from basebot_plan.tune.ramp_sim import MOTOR_TICKS_PER_IN

TUNED = RobotParams()
FF = TUNED.feedforward


def truth_of(ks, kv, ka):
    """The robot file's k_S, k_V, k_A times these factors, in tick units."""
    return FF.ks_volts * ks, FF.kv_volts_per_tick_per_s * kv, FF.ka_volts_per_tick_per_s2 * ka


def assert_recovers(fit, truth, rel=0.02):
    ks, kv, ka = truth
    assert fit.ks_volts == pytest.approx(ks, rel=rel)
    assert fit.kv_volts_per_tick_per_s == pytest.approx(kv, rel=rel)
    assert fit.ka_volts_per_tick_per_s2 == pytest.approx(ka, rel=rel)


def test_held_volts_hand_worked():
    t = np.array([0.0, 1.0, 2.0, 3.0, 10.0, 11.0])
    writes = np.array([0.25, 1.5, 2.0, 2.5, 10.5])
    volts = np.array([4.0, 8.0, 2.0, 6.0, 1.0])[:, None]
    # [0, 1): 4 (nothing before it in the log: taken as 4); [1, 2): 4 until 1.5, then 8; [2, 3): 2 then 6;
    # [3, 10): 7 s is no loop; [10, 11): the write before (2.5) is not the previous loop's, so 1 throughout
    np.testing.assert_allclose(held_volts(t, writes, volts, 1.5)[:, 0], [4.0, 6.0, 4.0, np.nan, 1.0])
    # every loop written just after its sample: each interval holds its own write
    t = np.arange(6.0)
    np.testing.assert_allclose(
        held_volts(t, t[:-1] + 1e-9, np.arange(5.0)[:, None], 2.0)[:, 0], np.arange(5.0)
    )


# --- step tests -------------------------------------------------------------------------------------

STEPS = ((0.5, 0.35), (2.0, 0.75), (3.5, 0.5), (5.0, 0.9), (6.5, 0.25), (8.0, 0.6), (9.5, 0.0))


def step_power(t_s):
    """0 until 0.5 s, then the powers of STEPS, each held 1.5 s."""
    power = 0.0
    for start, value in STEPS:
        power = value if t_s >= start else power
    return power


def battery_volts(power):
    return 12.6 - 1.2 * power


def synth_step_test(
    truth,
    *,
    power_of=step_power,
    seed=0,
    rate_hz=100.0,
    duration_s=10.5,
    volt_after_s=0.0004,
    enc_after_s=0.0012,
):
    """ForwardRampLogger's loop with the power ``power_of(t)`` (stepped by default): at a_k (jittered
    +-20 %) the power is written, its voltage stamped ``volt_after_s`` later and the encoders
    ``enc_after_s`` later; the wheel obeys k_A dv/dt = p V_batt - k_S - k_V v (stuck while
    p V_batt <= k_S), the power held from one write to the next, integrated exactly
    (sim.wheel_response). Positions floored to ticks, hub velocities rounded to 20 ticks/s, voltages read
    to 0.01 V. Returns the signals' times and values."""
    ks, kv, ka = truth
    rng = np.random.default_rng(seed)
    a = np.cumsum(rng.uniform(0.8, 1.2, int(duration_s * rate_hz)) / rate_hz)
    power = np.array([power_of(t) for t in a])
    applied = power * battery_volts(power)
    v, x = np.zeros(1), 0.0
    pos, vel = [], []
    for k in range(a.size):
        pieces = [(applied[k], enc_after_s)]
        if k:
            pieces.insert(0, (applied[k - 1], a[k] - a[k - 1] - enc_after_s))
        for u, duration in pieces:
            v, dx = wheel_response(v, np.array([u]), np.array([0.0, duration]), ks, kv, ka / kv)
            x += dx[-1, 0]
        pos.append(x)
        vel.append(v[0])
    return {
        "power_t": a,
        "power": power,
        "volt_t": a + volt_after_s,
        "volts": np.round(battery_volts(power), 2),
        "enc_t": a + enc_after_s,
        "pos": np.floor(pos),
        "vel": 20.0 * np.round(np.array(vel) / 20.0),
    }


def _signal(t, values):
    return {"times": [float(x) for x in t], "values": [float(x) for x in values]}


def step_json(path, s):
    """RoadRunner's forward-ramp JSON (two forward encoders, four motors), signals with their own times."""
    enc = [_signal(s["enc_t"], s["pos"])] * 2
    root = {
        "type": "MECANUM",
        "powers": [_signal(s["power_t"], s["power"]) for _ in range(4)],
        "voltages": _signal(s["volt_t"], s["volts"]),
        "forwardEncPositions": enc,
        "forwardEncVels": [_signal(s["enc_t"], s["vel"])] * 2,
        "forwardEncFixVels": [True, True],
    }
    path.write_text(json.dumps(root, indent=2))
    return path


STEP_CASES = {"slow_heavy": (1.12, 0.88, 1.15), "fast_light": (0.87, 1.12, 0.86)}


@pytest.mark.parametrize("name", sorted(STEP_CASES))
def test_step_test_recovers_ks_kv_ka(name, tmp_path):
    truth = truth_of(*STEP_CASES[name])
    log = read_ramp_log(step_json(tmp_path / "1734000000000.json", synth_step_test(truth, seed=len(name))))
    fit = fit_ka_step(log)
    assert_recovers(fit, truth, rel=0.01)
    assert fit.three_term.r_squared > 0.9999 and fit.three_term_reason == ""
    # beside it the two-term fit, one row per kept sample; k_A a goes into its k_S and k_V
    assert fit.two_term.ka_volts_per_tick_per_s2 is None
    assert fit.two_term.residuals_volts.shape == (fit.kept.sum(),)
    assert fit.two_term.r_squared < fit.three_term.r_squared
    # the same fit with the held power read by the trapezoid rule on the samples: half a loop early,
    # k_V dt / 2 more k_A (+5 % at 100 Hz), so the exact hold is what recovers k_A
    ks, kv, ka = truth
    t, x, v, volts = fit.t_s, log.encoders[0].pos_ticks, fit.vel_ticks_per_s, fit.applied_volts
    trapezoid, _ = _three_term(t, x, v, np.sign(v), volts, fit.kept, fit.window_s, "trapezoid")
    assert trapezoid.ka_volts_per_tick_per_s2 > 1.03 * ka


def test_step_test_from_csv_and_a_path(tmp_path):
    truth = truth_of(1.1, 0.9, 1.12)
    s = synth_step_test(truth, volt_after_s=0.0, enc_after_s=0.0, seed=3)  # one stamp per loop
    lines = ["t_s,power,voltage,par_pos_ticks,par_vel_ticks_per_s"]
    lines += [
        ",".join(repr(float(value)) for value in row)
        for row in zip(*(s[k] for k in ("power_t", "power", "volts", "pos", "vel")), strict=True)
    ]
    path = tmp_path / "step.csv"
    path.write_text("\n".join(lines) + "\n")
    assert_recovers(fit_ka_step(path), truth, rel=0.01)


def test_step_test_refuses_what_cannot_tell_ka(tmp_path):
    truth = truth_of(1.0, 1.0, 1.0)
    # a steady ramp below its cap has one acceleration throughout: k_A a reads as k_S
    ramp = synth_step_test(truth, power_of=lambda t: min(0.1 * t, 0.85), duration_s=8.4)
    with pytest.raises(ParameterError, match="k_A cannot be fitted: .*ManualFeedforwardTuner"):
        fit_ka_step(step_json(tmp_path / "ramp.json", ramp))
    s = synth_step_test(truth)
    with pytest.raises(ParameterError, match="window_s"):
        fit_ka_step(step_json(tmp_path / "a.json", s), window_s=0.0)
    with pytest.raises(ParameterError, match="no motion"):
        fit_ka_step(step_json(tmp_path / "b.json", dict(s, pos=0 * s["pos"], vel=0 * s["vel"])))
    with pytest.raises(LogFormatError, match="voltages"):
        fit_ka_step(step_json(tmp_path / "c.json", dict(s, volts=s["volts"][:-1], volt_t=s["volt_t"][:-1])))


# --- flight logs ------------------------------------------------------------------------------------


class RecordingDrive:
    """A SimDrive that records each read with the wheels' true positions (in) and speeds (in/s): the
    drive encoders the quickstart's MecanumDrive reads (SimDrive has only the dead wheels). The wheels'
    travel over each wait is sim.wheel_response's, the plant's own; the end speeds are checked against
    the SimDrive's."""

    def __init__(self, sim: SimDrive):
        self.sim = sim
        robot = sim.true_robot
        self._ks, self._kv = robot.feedforward.ks_volts, robot.kv_volts_per_in_per_s
        self._tau = robot.ka_volts_per_in_per_s2 / self._kv
        self.wheel_pos_in = np.zeros(4)
        self.reads = []

    def read(self):
        reading = self.sim.read()
        self.reads.append((reading, self.wheel_pos_in.copy(), self.sim.wheel_vel_in_per_s))
        return reading

    def write(self, powers):
        self.sim.write(powers)

    def wait_until(self, time_s):
        duration = time_s - self.sim.time_s
        v0, volts = self.sim.wheel_vel_in_per_s, self.sim.battery_volts * self.sim.powers
        self.sim.wait_until(time_s)
        if duration > 0.0:
            v_end, x = wheel_response(v0, volts, np.array([0.0, duration]), self._ks, self._kv, self._tau)
            np.testing.assert_allclose(v_end, self.sim.wheel_vel_in_per_s, rtol=1e-12, atol=1e-9)
            self.wheel_pos_in = self.wheel_pos_in + x[-1]

    def __getattr__(self, name):
        return getattr(self.sim, name)


# An autonomous-like run of 12 moves (about 29 s): long and short, forward, strafing, turning on the way,
# so that accelerations and decelerations happen at many speeds (k_A's contrast), each wheel forward
# and backward.
ROUTINE = (
    (60, 0, 0),
    (60, 36, math.pi / 2),
    (12, 12, 0.0),
    (30, -24, -1.0),
    (36, -24, -1.0),
    (0, 0, 0),
    (-30, 20, 1.0),
    (-30, -30, -0.5),
    (-20, -30, -0.5),
    (0, 0, 0),
    (40, 10, 0.8),
    (0, 0, 0),
)


def simulate_run(truth, *, seed, loop_hz=50.0, pause_s=0.4, noise=True):
    """The routine on a SimDrive under ``truth``, each move planned from where the robot is and followed
    with the tuned robot's code, a pause (zero power, no logging) between moves; the project's Monte
    Carlo noise and sag (basebot_plan.simulate), or none with ``noise=False``. Returns the reads
    ``(reading, wheel_pos_in (4,), wheel_vel_in_per_s (4,))`` one per time, and the commands
    ``(time_s, battery_volts, powers (4,))`` as the quickstart logs them: the powers computed, unclipped."""
    sim = SimDrive(
        truth,
        battery_sag_volts_per_power=BATTERY_SAG_VOLTS_PER_POWER if noise else 0.0,
        encoder_noise_ticks=ENCODER_NOISE_TICKS if noise else 0.0,
        imu_noise_rad=IMU_NOISE_RAD if noise else 0.0,
        seed=seed,
    )
    drive = RecordingDrive(sim)
    commands = []
    start = np.zeros(3)
    for target in ROUTINE:
        trajectory = plan_path(np.array([start, target], dtype=float))
        t0 = sim.time_s
        log = follow(trajectory, drive, robot=TUNED, loop_hz=loop_hz)
        sent = np.vstack([np.zeros((1, 4)), log.unclipped_powers[:-1]])  # delay_loops = 1
        np.testing.assert_allclose(np.clip(sent, -1.0, 1.0), log.powers)
        commands += list(zip(t0 + log.time_s, log.battery_volts, sent, strict=True))
        drive.wait_until(sim.time_s + pause_s)
        start = sim.true_pose_field
    reads = {}
    for read in drive.reads:  # the follower reads once before its first loop, at the same time
        reads[read[0].time_s] = read
    return list(reads.values()), commands


T0_NS = 5_000_000_000


def in_drive_ticks(truth):
    """k_S, k_V, k_A from the robot file's (dead-wheel) ticks to drive-encoder ticks: k_V' = k_V / inPerTick
    per in/s, / MOTOR_TICKS_PER_IN per drive tick/s (likewise k_A)."""
    ks, kv, ka = truth
    scale = 1.0 / (TUNED.drive.in_per_tick * MOTOR_TICKS_PER_IN)
    return ks, kv * scale, ka * scale


def stamp_ns(t_s):
    return T0_NS + round(t_s * 1e9)


def flight_log(
    reads, commands, *, localizer, revision=1, every_loop=False, seed=0, noise=ENCODER_NOISE_TICKS
):
    """The run as the quickstart's FlightRecorder writes it: per loop its localizer inputs (stamped at
    the read), then MECANUM_COMMAND 2 us later through DownsampledWriter(50 ms) (every loop with
    ``every_loop``). Drive encoders: the wheels' travel at MOTOR_TICKS_PER_IN (a goBILDA 5203 motor on
    a 104 mm wheel, 41.8 ticks/in) with ``noise`` (ticks, ticks/s), rounded to ints as the hub reports."""
    rng = np.random.default_rng(seed)
    in_per_tick = 1.0 / MOTOR_TICKS_PER_IN
    w = RRLogWriter(revision)
    cmd_stamps = [stamp_ns(t) + 2000 for t, _, _ in commands]
    passed = [True] * len(commands) if every_loop else downsampled(cmd_stamps)
    by_time = {stamp_ns(t): i for i, (t, _, _) in enumerate(commands)}
    for reading, pos_in, vel_in in reads:
        stamp = stamp_ns(reading.time_s)
        if localizer == "MECANUM_LOCALIZER_INPUTS":
            ticks = np.round(pos_in / in_per_tick + rng.normal(0.0, noise, 4))
            vel = np.round(vel_in / in_per_tick + rng.normal(0.0, noise, 4))
            message = {"timestamp": stamp, "yaw": reading.heading_rad, "pitch": 0.0, "roll": 0.0}
            for k, wheel in enumerate(("leftFront", "leftBack", "rightBack", "rightFront")):
                message[wheel] = {"position": int(ticks[k]), "velocity": int(vel[k])}
            w.write(localizer, MECANUM_LOCALIZER_INPUTS, message)
        else:
            message = two_dead_wheel_message(stamp, reading)
            w.write(localizer, TWO_DEAD_WHEEL_INPUTS, message)
        i = by_time.get(stamp)
        if i is not None and passed[i]:
            _, volts, powers = commands[i]
            fields = ("leftFrontPower", "leftBackPower", "rightBackPower", "rightFrontPower")
            message = {"timestamp": cmd_stamps[i], "voltage": float(volts)}
            message.update({k: float(p) for k, p in zip(fields, powers, strict=True)})
            w.write("MECANUM_COMMAND", MECANUM_COMMAND, message)
    return w.bytes()


# truth factors (k_S, k_V, k_A) against the tuned robot, 10-15 % off in both directions
RUNS = {0: (1.12, 0.88, 1.15), 1: (0.88, 1.1, 0.87), 2: (1.1, 1.12, 1.13)}


def true_robot(seed):
    ks, kv, ka = truth_of(*RUNS[seed])
    feedforward = dataclasses.replace(
        FF, ks_volts=ks, kv_volts_per_tick_per_s=kv, ka_volts_per_tick_per_s2=ka
    )
    return dataclasses.replace(TUNED, feedforward=feedforward)


@pytest.fixture(scope="module", params=sorted(RUNS))
def run(request):
    seed = request.param
    reads, commands = simulate_run(true_robot(seed), seed=seed)
    return seed, truth_of(*RUNS[seed]), reads, commands


@pytest.mark.parametrize("seed", [0, 1])
def test_noise_free_run_is_exact_but_for_the_travels_trapezoid(seed):
    # Without noise or sag the fit is exact but for the trapezoid of the velocities over each loop,
    # whose error with the volts held (the speed exponential, time constant tau = k_A / k_V) is
    # a dt^2 / (12 tau): k_A comes out high by dt^2 / (12 tau^2), 0.2 % (tau 0.13 s) and 0.55 % (0.078 s).
    # The dead wheels' projection and the all-four-wheels rule are what make k_S exact there (without
    # either it is 1 % off).
    reads, commands = simulate_run(true_robot(seed), seed=seed, noise=False)
    ks, kv, ka = truth_of(*RUNS[seed])
    bias = 0.02**2 / (12.0 * (ka / kv) ** 2)
    for localizer in ("MECANUM_LOCALIZER_INPUTS", "TWO_DEAD_WHEEL_INPUTS"):
        fit = fit_feedforward_flight_log(flight_log(reads, commands, localizer=localizer, noise=0.0))
        truth = in_drive_ticks((ks, kv, ka)) if localizer == "MECANUM_LOCALIZER_INPUTS" else (ks, kv, ka)
        assert fit.ks_volts == pytest.approx(truth[0], rel=0.002)
        assert fit.kv_volts_per_tick_per_s == pytest.approx(truth[1], rel=0.0005)
        assert fit.ka_volts_per_tick_per_s2 / truth[2] - 1.0 == pytest.approx(bias, abs=0.0005)


@pytest.mark.parametrize("localizer", ["MECANUM_LOCALIZER_INPUTS", "TWO_DEAD_WHEEL_INPUTS"])
def test_flight_log_recovers_ks_kv_ka(run, localizer, tmp_path):
    seed, truth, reads, commands = run
    path = tmp_path / "2026_12_15__09_00_00.log"
    path.write_bytes(flight_log(reads, commands, localizer=localizer, revision=seed % 2, seed=seed))
    fit = fit_feedforward_flight_log(path)
    assert isinstance(fit, FlightLogFit) and fit.localizer == localizer
    if localizer == "MECANUM_LOCALIZER_INPUTS":
        truth = in_drive_ticks(truth)
    # the downsampler kept about one command in 2.5 loops
    assert 0.35 < fit.commands / len(commands) < 0.45
    assert fit.three_term is not None, fit.three_term_reason
    assert_recovers(fit, truth)
    assert fit.three_term.r_squared > 0.999
    two = fit.two_term
    assert two.ka_volts_per_tick_per_s2 is None and two.r_squared < fit.three_term.r_squared
    assert fit.wheel_vel_ticks_per_s.shape == (len(reads), 4) and fit.loop_volts.shape == (len(reads) - 1, 4)


def test_every_loop_logged_allows_longer_windows(run):
    _, truth, reads, commands = run
    truth = in_drive_ticks(truth)
    data = flight_log(reads, commands, localizer="MECANUM_LOCALIZER_INPUTS", every_loop=True)
    one_loop = fit_feedforward_flight_log(data)
    windowed = fit_feedforward_flight_log(read_flight_recorder_log(data), window_s=0.1)
    assert one_loop.commands == len(commands) - 1  # the last one is written after the last sample
    assert_recovers(one_loop, truth)
    assert_recovers(windowed, truth)
    assert windowed.window_s == 0.1 and one_loop.window_s < 0.011


@pytest.fixture(scope="module")
def small_run():
    truth = dataclasses.replace(TUNED, feedforward=dataclasses.replace(FF, ks_volts=0.8))
    sim = SimDrive(truth)
    drive = RecordingDrive(sim)
    log = follow(plan_path(np.array([[0.0, 0.0, 0.0], [40.0, 0.0, 0.0]])), drive)
    reads = list({r[0].time_s: r for r in drive.reads}.values())
    return reads, list(zip(log.time_s, log.battery_volts, log.powers, strict=True))


def test_flight_log_refusals(small_run):
    reads, commands = small_run
    # a steady acceleration (a ramp, not a run): k_A a cannot be told from k_S
    t = 0.02 * np.arange(200)
    vel_in = (10.0 + 5.0 * t)[:, None] * np.ones(4)
    pos_in = (10.0 * t + 2.5 * t**2)[:, None] * np.ones(4)
    volts = FF.ks_volts + TUNED.kv_volts_per_in_per_s * vel_in + TUNED.ka_volts_per_in_per_s2 * 5.0
    steady = [
        (DriveReading(float(ti), 0, 0, 0.0, 0.0, 12.0), p, v)
        for ti, p, v in zip(t, pos_in, vel_in, strict=True)
    ]
    mecanum = flight_log(
        steady,
        list(zip(t, 12.0 + 0 * t, volts / 12.0, strict=True)),
        localizer="MECANUM_LOCALIZER_INPUTS",
        noise=0.0,
    )
    fit = fit_feedforward_flight_log(mecanum)
    assert fit.three_term is None and "ManualFeedforwardTuner" in fit.three_term_reason
    assert fit.best is fit.two_term and fit.ka_volts_per_tick_per_s2 is None
    with pytest.raises(ParameterError, match="k_A cannot be fitted"):
        fit_feedforward_flight_log(mecanum, require_ka=True)
    still = [(r, 0 * p, 0 * v) for r, p, v in reads]
    with pytest.raises(ParameterError, match="no motion"):
        fit_feedforward_flight_log(
            flight_log(still, commands, localizer="MECANUM_LOCALIZER_INPUTS", noise=0.0)
        )
    with pytest.raises(ParameterError, match="no MECANUM_COMMAND inside"):
        late = [(t + 100.0, v, p) for t, v, p in commands]
        w = RRLogWriter(1)
        log = read_flight_recorder_log(flight_log(reads, [], localizer="MECANUM_LOCALIZER_INPUTS"))
        for t, v, p in late[:3]:
            w.write(
                "MECANUM_COMMAND",
                MECANUM_COMMAND,
                dict(
                    timestamp=stamp_ns(t),
                    voltage=float(v),
                    leftFrontPower=p[0],
                    leftBackPower=p[1],
                    rightBackPower=p[2],
                    rightFrontPower=p[3],
                ),
            )
        late_log = read_flight_recorder_log(w.bytes())
        fit_feedforward_flight_log(dataclasses.replace(log, messages={**log.messages, **late_log.messages}))
    with pytest.raises(LogFormatError, match="no MECANUM_COMMAND messages"):
        fit_feedforward_flight_log(flight_log(reads, [], localizer="MECANUM_LOCALIZER_INPUTS"))
    with pytest.raises(LogFormatError, match="no MECANUM_LOCALIZER_INPUTS or TWO_DEAD_WHEEL_INPUTS"):
        w = RRLogWriter(1)
        w.write(
            "MECANUM_COMMAND",
            MECANUM_COMMAND,
            dict(
                timestamp=1,
                voltage=12.0,
                leftFrontPower=0.0,
                leftBackPower=0.0,
                rightBackPower=0.0,
                rightFrontPower=0.0,
            ),
        )
        fit_feedforward_flight_log(w.bytes())


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"min_speed_fraction": 1.0}, "min_speed_fraction"),
        ({"max_power": 0.0}, "max_power"),
        ({"window_s": -0.1}, "window_s"),
        ({"max_hold_s": math.inf}, "max_hold_s"),
        ({"robot": "basebot"}, "robot"),
    ],
)
def test_flight_log_bad_arguments(small_run, kwargs, match):
    reads, commands = small_run
    data = flight_log(reads, commands, localizer="TWO_DEAD_WHEEL_INPUTS")
    with pytest.raises(ParameterError, match=match):
        fit_feedforward_flight_log(data, **kwargs)
    with pytest.raises(ParameterError, match="path_or_log"):
        fit_feedforward_flight_log(12)
