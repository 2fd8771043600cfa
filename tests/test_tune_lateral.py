"""The lateral fit on known answers: lateral-ramp logs synthesised here from the closed-form response of a
first-order wheel (independent of the code under test and of the simulator), hand-worked small cases,
the simulator's logs, and the data it must refuse.

The synthesiser (:class:`RampTruth`) is shared with ``test_tune_angular.py``.
"""

import dataclasses
import math

import numpy as np
import pytest
from test_tune_data import wrap16

from basebot_plan.errors import ParameterError
from basebot_plan.params import FeedforwardParams
from basebot_plan.tune.data import EncoderTrack, RampLog, corrected_velocity, read_ramp_log
from basebot_plan.tune.lateral import LateralFit, fit_lateral

# the robot file's values (problems/robots/basebot.toml)
ROBOT_KS, ROBOT_KV, ROBOT_KA = 0.7277143118850069, 0.0005548815688021238, 0.000055
ROBOT_IN_PER_TICK, ROBOT_LATERAL_IN_PER_TICK = 0.002958762251124946, 0.00237698919596079
LATERAL_NAMES = ("frontLeftPower", "backLeftPower", "frontRightPower", "backRightPower")
LATERAL_SIGNS = np.array([-1.0, 1.0, 1.0, -1.0])


class RampTruth:
    """One wheel (all four alike) on RoadRunner's ramp, as the robot runs it.

    Loop k (at ``rate_hz`` with +-20 % jitter) writes p_k = min(0.1 t, cap) at t_p[k] and holds it to the
    next write; the battery then reads ``12.6 - 1.2 p_k`` (sag), recorded to 0.01 V at t_v[k] = t_p[k] +
    1 ms; the encoders are read at t_e[k] = t_v[k] + 2 ms and the IMU at t_i[k] = t_e[k] + 2 ms. The wheel
    obeys k_A dw/dt = u - k_S - k_V w (w in ticks/s) from rest, held while u <= k_S; with u constant between
    writes, w(s) = w_inf + (w_0 - w_inf) e^(-s/tau) and X(s) = w_inf s + (w_0 - w_inf) tau (1 - e^(-s/tau))
    exactly (tau = k_A / k_V, w_inf = (u - k_S) / k_V).
    """

    def __init__(self, ks, kv, ka, *, duration_s=10.0, cap=0.9, seed=0, rate_hz=100.0):
        rng = np.random.default_rng(seed)
        self.rng = rng
        self.ks, self.kv, self.ka = ks, kv, ka
        t_p = np.cumsum(rng.uniform(0.8, 1.2, int(duration_s * rate_hz)) / rate_hz)
        self.t_p = t_p[t_p <= duration_s]
        self.power = np.minimum(0.1 * self.t_p, cap)
        battery = 12.6 - 1.2 * self.power
        self.u = self.power * battery
        self.volts = np.round(battery, 2)
        self.t_v = self.t_p + 0.001
        self.t_e = self.t_v + 0.002
        self.t_i = self.t_e + 0.002
        tau = ka / kv
        # the state at each write: integrate segment by segment
        self._x0 = np.zeros(self.t_p.size)
        self._w0 = np.zeros(self.t_p.size)
        x = w = 0.0
        for k in range(self.t_p.size):
            self._x0[k], self._w0[k] = x, w
            if k + 1 < self.t_p.size:
                x, w = self._advance(x, w, self.u[k], self.t_p[k + 1] - self.t_p[k], tau)

    def _advance(self, x, w, u, s, tau):
        if w <= 0.0 and u <= self.ks:
            return x, w
        w_inf = (u - self.ks) / self.kv
        decay = math.exp(-s / tau)
        return x + w_inf * s + (w - w_inf) * tau * (1.0 - decay), w_inf + (w - w_inf) * decay

    def at(self, times):
        """The wheel's position (ticks) and speed (ticks/s) at ``times`` (each after the first write)."""
        k = np.searchsorted(self.t_p, times, side="right") - 1
        out = [
            self._advance(self._x0[m], self._w0[m], self.u[m], t - self.t_p[m], self.ka / self.kv)
            for m, t in zip(k, times, strict=True)
        ]
        return np.array([o[0] for o in out]), np.array([o[1] for o in out])


def hub_track(name, t, pos_true, vel_true, rng, noise_ticks=0.5, hub=True):
    """An encoder as the log holds it: positions with noise floored to whole ticks; hub velocities with
    noise rounded to 20 ticks/s and wrapped to 16 bits, then corrected as read_ramp_log does."""
    pos = np.floor(pos_true + rng.normal(0.0, noise_ticks, pos_true.size))
    if not hub:
        return EncoderTrack(name, t, pos, np.empty(0), False, np.gradient(pos, t))
    raw = wrap16(20.0 * np.round((vel_true + rng.normal(0.0, noise_ticks, vel_true.size)) / 20.0))
    return EncoderTrack(name, t, pos, raw, True, corrected_velocity(pos, raw, t))


def lateral_log(truth, lateral_in_per_tick, in_per_tick, *, noise_ticks=0.5, hub=True):
    """A lateral-ramp RampLog: the robot strafes at v_y = lateralInPerTick * w, the perp wheel reads
    v_y / inPerTick (``hub=False``: positions only, as from a Pinpoint)."""
    x_w, w = truth.at(truth.t_e)
    scale = lateral_in_per_tick / in_per_tick
    perp = hub_track("perp0", truth.t_e, scale * x_w, scale * w, truth.rng, noise_ticks, hub)
    power = truth.power[:, None] * LATERAL_SIGNS
    return RampLog(
        "lateral-ramp", "MECANUM", truth.t_v, power, LATERAL_NAMES, truth.volts, (perp,), None, "synth"
    )


# (k_S, k_V, k_A, lateralInPerTick, inPerTick): the robot file's feedforward x 1.1 and its lateralInPerTick
# x 0.9; a heavy robot (k_A x 3); a dead wheel four times finer, whose lateral speed wraps the hub's 16 bits
CASES = {
    "robot": (
        1.1 * ROBOT_KS,
        1.1 * ROBOT_KV,
        1.1 * ROBOT_KA,
        0.9 * ROBOT_LATERAL_IN_PER_TICK,
        ROBOT_IN_PER_TICK,
    ),
    "heavy": (ROBOT_KS, ROBOT_KV, 3.0 * ROBOT_KA, 1.1 * ROBOT_LATERAL_IN_PER_TICK, ROBOT_IN_PER_TICK),
    "fine": (ROBOT_KS, ROBOT_KV, ROBOT_KA, ROBOT_LATERAL_IN_PER_TICK, ROBOT_IN_PER_TICK / 4),
}


def _ff(ks, kv, ka):
    return FeedforwardParams(ks_volts=ks, kv_volts_per_tick_per_s=kv, ka_volts_per_tick_per_s2=ka)


@pytest.mark.parametrize("name", [*sorted(CASES), "pinpoint"])
@pytest.mark.parametrize("seed", [0, 1])
def test_known_answer_within_1_percent(name, seed):
    ks, kv, ka, lateral, ipt = CASES.get(name, CASES["robot"])
    truth = RampTruth(ks, kv, ka, seed=seed)
    log = lateral_log(truth, lateral, ipt, hub=name != "pinpoint")
    if name == "fine":
        perp = log.encoders[0]
        assert np.any(perp.raw_vel_ticks_per_s != perp.vel_ticks_per_s)  # the wrap happened
    fit = fit_lateral(log, _ff(ks, kv, ka), in_per_tick=ipt)
    assert isinstance(fit, LateralFit)
    assert fit.lateral_in_per_tick == pytest.approx(lateral, rel=0.01)
    assert fit.lateral_multiplier == pytest.approx(ipt / lateral, rel=0.01)
    assert fit.fit.r_squared > 0.999
    rows = fit.fit
    assert rows.x.shape == rows.y.shape == rows.fitted.shape == rows.residuals.shape == rows.t_s.shape
    np.testing.assert_allclose(rows.y - rows.fitted, rows.residuals)
    assert fit.kept.shape == fit.t_s.shape == fit.vel_in_per_s.shape == (log.t_s.size,)


def test_the_acceleration_term_matters():
    """Leaving k_A dw/dt out (the page's regression) biases lateralInPerTick on the heavy robot; the fit
    with k_A is several times closer."""
    ks, kv, ka, lateral, ipt = CASES["heavy"]
    log = lateral_log(RampTruth(ks, kv, ka, seed=3), lateral, ipt)
    with_ka = fit_lateral(log, _ff(ks, kv, ka), in_per_tick=ipt).lateral_in_per_tick / lateral - 1.0
    without = fit_lateral(log, _ff(ks, kv, 0.0), in_per_tick=ipt).lateral_in_per_tick / lateral - 1.0
    assert abs(with_ka) < 0.002
    assert abs(without) > 0.004 and abs(without) > 4 * abs(with_ka)


def _hand_log(t, power, volts, pos_ticks, vel_ticks_per_s):
    perp = EncoderTrack("perp0", t, pos_ticks, vel_ticks_per_s, False, vel_ticks_per_s)
    return RampLog(
        "lateral-ramp",
        "MECANUM",
        t,
        power[:, None] * LATERAL_SIGNS,
        LATERAL_NAMES,
        volts,
        (perp,),
        None,
        "hand",
    )


def test_hand_worked_steady_strafe():
    """k_S = 0.5 V, k_V = 0.001 V per tick/s, 10 V at power 0.25: u = 2.5 V holds w = (2.5 - 0.5) / 0.001 =
    2000 ticks/s; lateralInPerTick 0.002 makes v_y = 4 in/s, which a 0.004 in/tick perp wheel reads as
    1000 ticks/s."""
    t = 0.01 * np.arange(60)
    fit = fit_lateral(
        _hand_log(t, 0.25 + 0 * t, 10.0 + 0 * t, 1000.0 * t, 1000.0 + 0 * t),
        _ff(0.5, 0.001, 0.0),
        in_per_tick=0.004,
        window_s=0.1,
    )
    assert fit.lateral_in_per_tick == pytest.approx(0.002, rel=1e-12)
    assert fit.lateral_multiplier == pytest.approx(2.0, rel=1e-12)
    np.testing.assert_allclose(fit.fit.x, 2000.0, rtol=1e-12)
    np.testing.assert_allclose(fit.fit.y, 4.0, rtol=1e-12)
    np.testing.assert_allclose(fit.applied_volts, 2.5)


def test_hand_worked_accelerating_strafe():
    """w = 1000 + 1000 t ticks/s (a = 1000 ticks/s^2) needs u = k_S + k_V w + k_A a = 0.5 + (1 + t) + 0.1 V
    with k_A = 1e-4. lateralInPerTick 0.002 makes v_y = 2 + 2 t in/s, which a 0.004 in/tick perp wheel reads
    as 500 + 500 t ticks/s, at 500 t + 250 t^2 ticks. The fit is exact with k_A; without it, it reads
    the 0.1 V of k_A a as speed."""
    t = 0.01 * np.arange(80)
    volts = 10.0 + 0 * t
    power = (1.6 + t) / 10.0
    log = _hand_log(t, power, volts, 500.0 * t + 250.0 * t**2, 500.0 + 500.0 * t)
    fit = fit_lateral(log, _ff(0.5, 0.001, 1e-4), in_per_tick=0.004, window_s=0.1)
    assert fit.lateral_in_per_tick == pytest.approx(0.002, rel=1e-9)
    assert fit.fit.r_squared == pytest.approx(1.0, abs=1e-9)
    without = fit_lateral(log, _ff(0.5, 0.001, 0.0), in_per_tick=0.004, window_s=0.1)
    # y = 2 + 2 t in/s against x = 1100 + 1000 t ticks/s: the slope is below 0.002
    assert without.lateral_in_per_tick < 0.002 * 0.97


def test_forward_fit_as_feedforward():
    """A ForwardFit serves as the feedforward: its best fit's k_S, k_V and k_A."""
    from basebot_plan.tune.forward import FeedforwardFit, ForwardFit

    ks, kv, ka, lateral, ipt = CASES["robot"]
    three = FeedforwardFit(ks, kv, ka, 1.0, np.zeros(1))
    two = FeedforwardFit(ks, kv, None, 1.0, np.zeros(1))
    empty = np.zeros(1)
    forward = ForwardFit(
        two_term=two,
        three_term=three,
        three_term_reason="",
        kept=empty > 0,
        t_s=empty,
        vel_ticks_per_s=empty,
        applied_volts=empty,
        window_s=0.25,
    )
    log = lateral_log(RampTruth(ks, kv, ka, seed=4), lateral, ipt)
    by_fit = fit_lateral(log, forward, in_per_tick=ipt)
    by_params = fit_lateral(log, _ff(ks, kv, ka), in_per_tick=ipt)
    assert by_fit.lateral_in_per_tick == by_params.lateral_in_per_tick
    two_only = dataclasses.replace(forward, three_term=None, three_term_reason="no k_A")
    assert fit_lateral(log, two_only, in_per_tick=ipt).lateral_in_per_tick == (
        fit_lateral(log, _ff(ks, kv, 0.0), in_per_tick=ipt).lateral_in_per_tick
    )


def test_simulated_logs_recover_lateral_in_per_tick(tmp_path):
    """The simulator's RoadRunner-format lateral ramps, written and read back, over 3 seeds and 3 true
    robots drawn away from the tuned one."""
    from basebot_plan.tune.ramp_sim import draw_true_robot, simulate_ramp, write_ramp_json

    for seed in range(3):
        robot = draw_true_robot(seed)
        root = simulate_ramp("lateral-ramp", robot, seed=seed)
        log = read_ramp_log(write_ramp_json(tmp_path / f"lateral-{seed}.json", root))
        fit = fit_lateral(log, robot.feedforward, in_per_tick=robot.drive.in_per_tick)
        assert fit.lateral_in_per_tick == pytest.approx(robot.drive.lateral_in_per_tick, rel=0.01)


def test_sample_file_read_and_fitted():
    """tests/data/sim-lateral-ramp.json (made by the simulator from draw_true_robot(12), its README says)."""
    from pathlib import Path

    from basebot_plan.tune.ramp_sim import draw_true_robot

    robot = draw_true_robot(12)
    log = read_ramp_log(Path(__file__).parent / "data" / "sim-lateral-ramp.json")
    fit = fit_lateral(log, robot.feedforward, in_per_tick=robot.drive.in_per_tick)
    assert fit.lateral_in_per_tick == pytest.approx(robot.drive.lateral_in_per_tick, rel=0.01)


# --- refusals and bad arguments ---------------------------------------------------------------------


@pytest.fixture(scope="module")
def good():
    ks, kv, ka, lateral, ipt = CASES["robot"]
    return lateral_log(RampTruth(ks, kv, ka, seed=5), lateral, ipt), _ff(ks, kv, ka), ipt


def _with_perp(log, pos, vel):
    perp = dataclasses.replace(log.encoders[0], pos_ticks=pos, raw_vel_ticks_per_s=vel, vel_ticks_per_s=vel)
    return dataclasses.replace(log, encoders=(perp,))


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (
            lambda log: dataclasses.replace(log, kind="forward-ramp"),
            "must be a lateral-ramp log, got a forward",
        ),
        (lambda log: _with_perp(log, 0 * log.t_s, 0 * log.t_s), "no motion"),
        (lambda log: dataclasses.replace(log, power=np.sign(log.power)), "saturated throughout"),
        (lambda log: dataclasses.replace(log, encoders=()), "no perp encoder"),
        (
            lambda log: dataclasses.replace(log, power_names=("a", *log.power_names[1:])),
            "power 'a' is not a lateral-ramp power",
        ),
        (
            lambda log: _with_perp(log, -log.encoders[0].pos_ticks, -log.encoders[0].vel_ticks_per_s),
            "not positive: is the perp encoder reversed",
        ),
    ],
)
def test_refuses_data_that_cannot_tell(good, change, match):
    log, ff, ipt = good
    with pytest.raises(ParameterError, match=match):
        fit_lateral(change(log), ff, in_per_tick=ipt)


def test_refuses_too_little_motion(good):
    log, ff, ipt = good
    # moving only in the last 10 samples: too few to fit
    vel = np.where(np.arange(log.t_s.size) >= log.t_s.size - 10, 1000.0, 0.0)
    with pytest.raises(ParameterError, match="too little motion"):
        fit_lateral(_with_perp(log, np.cumsum(vel) * 0.01, vel), ff, in_per_tick=ipt)
    # moving, but never in a whole window
    with pytest.raises(ParameterError, match="windows of 20 s"):
        fit_lateral(log, ff, in_per_tick=ipt, window_s=20.0)


def test_refuses_volts_below_ks(good):
    log, ff, ipt = good
    with pytest.raises(ParameterError, match="never exceed k_S"):
        fit_lateral(log, dataclasses.replace(ff, ks_volts=20.0), in_per_tick=ipt)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"in_per_tick": 0.0}, "in_per_tick must be > 0"),
        ({"in_per_tick": math.nan}, "in_per_tick must be finite"),
        ({"in_per_tick": "0.003"}, "in_per_tick must be a number"),
        ({"min_speed_fraction": 1.0}, r"min_speed_fraction must be in \[0, 1\)"),
        ({"max_power": 0.0}, r"max_power must be in \(0, 1\]"),
        ({"max_power": True}, "max_power must be"),
        ({"window_s": 0.0}, "window_s must be finite and > 0"),
        ({"window_s": math.inf}, "window_s must be finite and > 0"),
    ],
)
def test_bad_arguments(good, kwargs, match):
    log, ff, ipt = good
    with pytest.raises(ParameterError, match=match):
        fit_lateral(log, ff, **{"in_per_tick": ipt, **kwargs})


def test_bad_log_and_feedforward(good):
    log, ff, ipt = good
    with pytest.raises(ParameterError, match="log must be a RampLog, got dict"):
        fit_lateral({}, ff, in_per_tick=ipt)
    with pytest.raises(ParameterError, match="feedforward must be a FeedforwardParams .* got tuple"):
        fit_lateral(log, (0.7, 0.0005, 0.00005), in_per_tick=ipt)
