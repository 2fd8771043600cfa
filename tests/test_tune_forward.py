"""The forward fit on a known answer: a forward-ramp log synthesised from known k_S, k_V, k_A, written
in RoadRunner's JSON, read back and fitted; and the data it must refuse."""

import dataclasses
import math

import numpy as np
import pytest
from test_tune_data import forward_ramp_json, wrap16, write_json

from basebot_plan.errors import ParameterError
from basebot_plan.tune import (
    EncoderTrack,
    ForwardFit,
    RampLog,
    corrected_velocity,
    fit_forward,
    read_ramp_log,
)

# the robot file's [feedforward] (problems/robots/basebot.toml), in tick units
ROBOT_KS, ROBOT_KV, ROBOT_KA = 0.7277143118850069, 0.0005548815688021238, 0.000055


def battery_volts(power):
    """A battery that sags with load (V)."""
    return 12.6 - 1.2 * power


def ramp_power(t, cap=0.9):
    """RoadRunner's ramp, min(0.1 t, cap)."""
    return np.minimum(0.1 * t, cap)


def synth_forward_ramp(ks, kv, ka, *, duration_s=12.0, cap=0.9, seed=0, substeps=20, rate_hz=100.0):
    """A forward ramp as a robot would log it: samples at ``rate_hz`` with +-20 % jitter; the wheel obeying
    k_A dv/dt = p V_batt - k_S - k_V v from rest (stuck while p V_batt <= k_S), integrated exactly over
    ``substeps`` sub-steps per loop with the power written at a sample held until the next, as a robot
    writes it; positions floored to whole ticks, hub velocities rounded to 20 ticks/s and wrapped to
    16 bits; voltage read to 0.01 V.

    Returns ``(t, power, volts, pos, vel_hub, v_true, a_true)``, each (n,).
    """
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(0.8, 1.2, int(duration_s * rate_hz)) / rate_hz)
    t = t[t <= duration_s]
    tau = ka / kv
    x, v, tk = 0.0, 0.0, 0.0
    xs, vs, accs = [], [], []
    for tn in t:
        h = (tn - tk) / substeps
        p = ramp_power(tk, cap)  # written at the last sample, held until this one (a zero-order hold)
        u = p * battery_volts(p)
        for _ in range(substeps):
            if v <= 0.0 and u <= ks:
                continue
            v_inf = (u - ks) / kv
            decay = math.exp(-h / tau)
            x += v_inf * h + (v - v_inf) * tau * (1.0 - decay)
            v = v_inf + (v - v_inf) * decay
        tk = tn
        p = ramp_power(tn, cap)
        xs.append(x)
        vs.append(v)
        accs.append((p * battery_volts(p) - ks - kv * v) / ka if v > 0.0 else 0.0)
    power = ramp_power(t, cap)
    volts = np.round(battery_volts(power), 2)
    v_true = np.array(vs)
    vel_hub = wrap16(20.0 * np.round(v_true / 20.0))
    return t, power, volts, np.floor(xs), vel_hub, v_true, np.array(accs)


# robot: the robot file's values x 1.1; fine: an encoder four times finer (k_V, k_A in its ticks), whose
# top speed (63,000 ticks/s) wraps the hub's 16-bit velocity
CASES = {
    "robot": (1.1 * ROBOT_KS, 1.1 * ROBOT_KV, 1.1 * ROBOT_KA),
    "fine": (1.1 * ROBOT_KS, 1.1 * ROBOT_KV / 4, 1.1 * ROBOT_KA / 4),
}


@pytest.fixture(scope="module", params=sorted(CASES))
def ramp(request, tmp_path_factory):
    truth = CASES[request.param]
    t, power, volts, pos, vel_hub, v_true, a_true = synth_forward_ramp(*truth)
    root = forward_ramp_json(t, power, volts, [pos, pos], [vel_hub, vel_hub])
    path = write_json(tmp_path_factory.mktemp("ramp") / "1734000000000.json", root)
    return request.param, truth, read_ramp_log(path), v_true, a_true


def test_known_answer_within_2_percent(ramp):
    name, (ks, kv, ka), log, v_true, _ = ramp
    if name == "fine":
        assert np.abs(v_true).max() > 32768  # the wrap happened, and was undone
        assert np.any(log.encoders[0].raw_vel_ticks_per_s != log.encoders[0].vel_ticks_per_s)
    fit = fit_forward(log)
    assert isinstance(fit, ForwardFit) and fit.three_term is not None
    three = fit.three_term
    assert three.ks_volts == pytest.approx(ks, rel=0.02)
    assert three.kv_volts_per_tick_per_s == pytest.approx(kv, rel=0.02)
    assert three.ka_volts_per_tick_per_s2 == pytest.approx(ka, rel=0.02)
    best = (fit.ks_volts, fit.kv_volts_per_tick_per_s, fit.ka_volts_per_tick_per_s2)
    assert best == (three.ks_volts, three.kv_volts_per_tick_per_s, three.ka_volts_per_tick_per_s2)
    assert three.r_squared > 0.9999 and fit.two_term.r_squared > 0.999
    assert fit.two_term.residuals_volts.shape == (fit.kept.sum(),)


def _log(t, power, volts, pos, vel, fix=False):
    enc = EncoderTrack("forward0", t, pos, vel, fix, corrected_velocity(pos, vel, t) if fix else vel)
    return RampLog("forward-ramp", "MECANUM", t, power[:, None], ("powers0",), volts, (enc,), None, "synth")


@pytest.mark.parametrize("name", sorted(CASES))
def test_two_term_ks_reads_ka_times_the_ramps_acceleration(name):
    ks, kv, ka = CASES[name]
    # the ramp alone (stopped before the cap at 9 s): V = (k_S + k_A a) + k_V v with a nearly constant
    t, power, volts, pos, vel_hub, _, a_true = synth_forward_ramp(ks, kv, ka, duration_s=8.9)
    fit = fit_forward(_log(t, power, volts, pos, vel_hub, fix=True))
    two = fit.two_term
    assert two.ka_volts_per_tick_per_s2 is None
    bias = ka * np.median(a_true[fit.kept])  # 0.113 V
    assert two.ks_volts - ks == pytest.approx(bias, rel=0.15)
    assert two.kv_volts_per_tick_per_s == pytest.approx(kv, rel=0.01)
    # and that ramp cannot tell k_A: refused, with the two-term fit as the answer
    assert fit.three_term is None and "ManualFeedforwardTuner" in fit.three_term_reason
    assert fit.best is fit.two_term and fit.ks_volts == two.ks_volts
    with pytest.raises(ParameterError, match="k_A cannot be fitted"):
        fit_forward(_log(t, power, volts, pos, vel_hub, fix=True), require_ka=True)
    # k_A measured another way removes the bias: k_S and k_V as they are
    given = fit_forward(_log(t, power, volts, pos, vel_hub, fix=True), known_ka=ka)
    assert given.ka_given and given.ka_volts_per_tick_per_s2 == ka
    assert given.ks_volts == pytest.approx(ks, rel=0.01) and given.kv_volts_per_tick_per_s == pytest.approx(
        kv, rel=0.01
    )
    # and a wrong k_A moves k_S by its error times the acceleration, as (1) says
    off = fit_forward(_log(t, power, volts, pos, vel_hub, fix=True), known_ka=2 * ka)
    assert off.ks_volts - given.ks_volts == pytest.approx(-bias, rel=0.15)


def test_exclusion_rule():
    t, power, volts, pos, vel_hub, _, _ = synth_forward_ramp(*CASES["robot"], duration_s=11.0, cap=1.0)
    log = _log(t, power, volts, pos, vel_hub, fix=True)
    fit = fit_forward(log, min_speed_fraction=0.05, max_power=0.99)
    v = log.encoders[0].vel_ticks_per_s
    np.testing.assert_array_equal(fit.kept, (v >= 0.05 * v.max()) & (v > 0) & (power < 0.99))
    assert fit.kept.any() and not fit.kept[power >= 0.99].any() and not fit.kept[v < 0.05 * v.max()].any()
    assert fit.two_term.residuals_volts.shape == (fit.kept.sum(),)


def test_refuses_what_the_data_cannot_tell():
    t, power, volts, pos, _, v_true, _ = synth_forward_ramp(*CASES["robot"])
    with pytest.raises(ParameterError, match="no motion"):
        fit_forward(_log(t, power, volts, 0 * pos, 0 * v_true))
    with pytest.raises(ParameterError, match="too little change of speed"):
        fit_forward(_log(t, power, volts, pos, 1000.0 + 0 * v_true))
    with pytest.raises(ParameterError, match="k_V came out .* not positive"):
        fit_forward(_log(t, power[::-1].copy(), volts, pos, v_true))
    brief = np.where(np.arange(t.size) < t.size - 10, 0.0, v_true)  # moving for 10 samples only
    with pytest.raises(ParameterError, match="10 samples moving faster"):
        fit_forward(_log(t, power, volts, pos, brief))
    with pytest.raises(ParameterError, match="forward-ramp log"):
        fit_forward(dataclasses.replace(_log(t, power, volts, pos, v_true), kind="lateral-ramp"))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"max_power": 0.0}, "max_power"),
        ({"window_s": -1.0}, "window_s"),
        ({"min_speed_fraction": 1.5}, "min_speed"),
        ({"known_ka": -1e-5}, "known_ka"),
    ],
)
def test_bad_arguments(kwargs, match):
    t, power, volts, pos, _, v_true, _ = synth_forward_ramp(*CASES["robot"], duration_s=4.0)
    with pytest.raises(ParameterError, match=match):
        fit_forward(_log(t, power, volts, pos, v_true), **kwargs)
    with pytest.raises(ParameterError, match="must be a RampLog"):
        fit_forward({"type": "MECANUM"})
