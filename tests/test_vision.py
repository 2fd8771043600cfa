"""Tests of the Limelight models (reference §2): worked steering values, the eq. 19 curve and its fit."""

import math

import casadi as ca
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from basebot_plan import ParameterError, SolverError
from basebot_plan.robot import VisionParams
from basebot_plan.robot.vision import (
    MAX_FIT_SAMPLES,
    CurveFit,
    combined_rotation,
    empirical_motor_speed,
    fit_empirical_curve,
    steering_assist,
)

# The reference's tuned numbers (§2.3, §2.5), typed here so the expected values are independent.
TX_MAX, K_SINGLE, K_DUAL, K_TURN = 27.25, 0.8, 0.4, 0.6
A, B, C = 0.2273, -0.8680, 0.49


# --- steering assist (eq. 16) --------------------------------------------------------------------


def test_steering_assist_worked_values():
    # half the field of view: 13.625 / 27.25 = 0.5; * 0.8 = 0.4 (single), * 0.4 = 0.2 (dual)
    assert steering_assist(13.625) == pytest.approx(0.4, abs=1e-12)
    assert steering_assist(13.625, mode="dual") == pytest.approx(0.2, abs=1e-12)
    # 5 deg: 5 / 27.25 * 0.8 = 0.146789; dual 0.073394
    assert steering_assist(5.0) == pytest.approx(5.0 / TX_MAX * K_SINGLE, rel=1e-12)
    assert steering_assist(-5.0, mode="dual") == pytest.approx(-5.0 / TX_MAX * K_DUAL, rel=1e-12)
    assert steering_assist(0.0) == 0.0
    assert isinstance(steering_assist(5.0), float)


def test_steering_assist_edge_of_view_and_beyond_is_clipped():
    assert steering_assist(TX_MAX) == pytest.approx(K_SINGLE)
    assert steering_assist(-TX_MAX, mode="dual") == pytest.approx(-K_DUAL)
    out = steering_assist(np.array([27.3, 40.0, -90.0, 1000.0]))
    np.testing.assert_allclose(out, [K_SINGLE, K_SINGLE, -K_SINGLE, K_SINGLE])


def test_steering_assist_custom_vision():
    vision = VisionParams(tx_max_deg=30.0, steer_gain_single=1.0)
    assert steering_assist(15.0, vision=vision) == pytest.approx(0.5)


@given(tx=st.lists(st.floats(-200.0, 200.0), min_size=2, max_size=20), dual=st.booleans())
def test_steering_assist_bounded_odd_monotone(tx, dual):
    mode, gain = ("dual", K_DUAL) if dual else ("single", K_SINGLE)
    tx = np.sort(np.array(tx))
    r = steering_assist(tx, mode=mode)
    assert np.all(np.abs(r) <= gain + 1e-15)
    assert np.all(np.diff(r) >= 0.0)
    np.testing.assert_allclose(steering_assist(-tx, mode=mode), -r, atol=1e-15)


# --- combined rotation (eq. 17-18) ---------------------------------------------------------------


def test_combined_rotation_worked_values():
    # stick 0.5 right, target 10 deg right: -0.5 * 0.6 + 10 / 27.25 * 0.8 = -0.3 + 0.293578 = -0.006422
    assert combined_rotation(0.5, 10.0) == pytest.approx(-0.3 + 10.0 / TX_MAX * K_SINGLE, rel=1e-12)
    assert combined_rotation(0.5, 10.0) == pytest.approx(-0.006422, abs=1e-6)
    # dual: -0.3 + 10 / 27.25 * 0.4 = -0.3 + 0.146789 = -0.153211
    assert combined_rotation(0.5, 10.0, mode="dual") == pytest.approx(-0.153211, abs=1e-6)
    # no target: the driver alone, -(-1) * 0.6 = 0.6
    assert combined_rotation(-1.0) == pytest.approx(K_TURN)
    assert combined_rotation(-1.0, None, mode="dual") == pytest.approx(K_TURN)


def test_combined_rotation_broadcasts():
    stick = np.array([[-1.0], [0.0], [1.0]])
    tx = np.array([-13.625, 0.0, 13.625])
    out = combined_rotation(stick, tx)
    assert out.shape == (3, 3)
    np.testing.assert_allclose(out, -stick * K_TURN + tx / TX_MAX * K_SINGLE, rtol=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"right_stick_x": 1.5}, "right_stick_x"),
        ({"right_stick_x": math.nan}, "right_stick_x"),
        ({"right_stick_x": 0.0, "tx_deg": math.nan}, "tx_deg"),
        ({"right_stick_x": 0.0, "tx_deg": math.inf}, "tx_deg"),
        ({"right_stick_x": 0.0, "tx_deg": 3.0, "mode": "triple"}, "mode"),
        ({"right_stick_x": 0.0, "mode": "solo"}, "mode"),
        ({"right_stick_x": np.zeros(3), "tx_deg": np.zeros(2)}, "tx_deg"),
    ],
)
def test_combined_rotation_bad_input(kwargs, name):
    with pytest.raises(ParameterError, match=name):
        combined_rotation(**kwargs)


@pytest.mark.parametrize(("tx", "mode", "name"), [(math.nan, "single", "tx_deg"), (1.0, "Single", "mode")])
def test_steering_assist_bad_input(tx, mode, name):
    with pytest.raises(ParameterError, match=name):
        steering_assist(tx, mode=mode)


# --- empirical speed curve (eq. 19, 21) ----------------------------------------------------------


def test_empirical_motor_speed_worked_values():
    # eq. 21 at ta = 1 %: 0.2273 * exp(-0.868) + 0.49 = 0.2273 * 0.419790 + 0.49 = 0.585418
    assert empirical_motor_speed(1.0) == pytest.approx(0.585418, abs=1e-6)
    assert empirical_motor_speed(0.0) == pytest.approx(A + C, rel=1e-12)  # 0.7173
    ta = np.array([0.5, 2.0, 4.0])
    np.testing.assert_allclose(empirical_motor_speed(ta), A * np.exp(B * ta) + C, rtol=1e-12)
    assert empirical_motor_speed(2.0, a=1.0, b=-0.5, c=0.1) == pytest.approx(math.exp(-1.0) + 0.1)


@pytest.mark.parametrize("bad", [math.nan, -0.1, 100.5, math.inf])
def test_empirical_motor_speed_bad_area(bad):
    with pytest.raises(ParameterError, match="ta_percent"):
        empirical_motor_speed(bad)


def test_empirical_motor_speed_bad_coefficient():
    with pytest.raises(ParameterError, match="^b must be finite"):
        empirical_motor_speed(1.0, b=math.nan)


# --- fit (casadi) ---------------------------------------------------------------------------------


def _samples(a, b, c, n, noise, seed=1):
    rng = np.random.default_rng(seed)
    ta = rng.uniform(0.2, 6.0, n)
    return ta, a * np.exp(b * ta) + c + rng.normal(0.0, noise, n)


def test_fit_recovers_tuned_curve_from_noisy_samples():
    ta, speed = _samples(A, B, C, 200, 0.002)
    fit = fit_empirical_curve(ta, speed)
    assert isinstance(fit, CurveFit)
    assert fit.n_samples == 200
    assert fit.a == pytest.approx(A, rel=0.03)
    assert fit.b == pytest.approx(B, rel=0.03)
    assert fit.c == pytest.approx(C, abs=0.003)
    assert fit.residual_rms == pytest.approx(0.002, rel=0.2)  # about the noise that was added


@pytest.mark.parametrize(("a", "b", "c"), [(1.5, -0.3, 0.2), (0.1, 0.4, 0.3), (A, B, C)])
def test_fit_is_exact_on_noise_free_samples(a, b, c):
    ta, speed = _samples(a, b, c, 25, 0.0, seed=2)
    fit = fit_empirical_curve(ta, speed)
    assert (fit.a, fit.b, fit.c) == pytest.approx((a, b, c), rel=1e-5, abs=1e-7)
    assert fit.residual_rms < 1e-7


@pytest.mark.parametrize(
    ("ta", "speed", "name"),
    [
        ([1.0, 2.0], [0.6, 0.5], "at least 3"),
        ([1.0, 2.0, 3.0], [0.6, 0.5], "same length"),
        (np.ones((3, 2)), np.ones((3, 2)), "1-D"),
        ([1.0, 2.0, math.nan], [0.6, 0.5, 0.5], "ta_percent"),
        ([1.0, 2.0, 3.0], [0.6, math.inf, 0.5], "speed"),
        ([1.0, 2.0, 300.0], [0.6, 0.5, 0.5], "ta_percent"),
        ([2.0, 2.0, 2.0], [0.6, 0.5, 0.5], "constant"),
    ],
)
def test_fit_bad_input(ta, speed, name):
    with pytest.raises(ParameterError, match=name):
        fit_empirical_curve(ta, speed)


def test_fit_solver_failure_raises_with_status(monkeypatch):
    # Give IPOPT no iterations: the solve fails for real and must surface as SolverError, not a fit.
    original = ca.Opti.solver

    def no_iterations(self, name, options=None, *rest):
        return original(self, name, {**(options or {}), "ipopt.max_iter": 0}, *rest)

    monkeypatch.setattr(ca.Opti, "solver", no_iterations)
    ta, speed = _samples(A, B, C, 30, 0.01)
    with pytest.raises(SolverError) as info:
        fit_empirical_curve(ta, speed)
    assert info.value.status == "Maximum_Iterations_Exceeded"
    assert set(info.value.last_iterate) == {"a", "b", "c"}


# --- bad arguments (issue 11) ---------------------------------------------------------------------------

BAD_CALLS = [
    # before: '10' was read as ten, the ragged list crashed inside the error formatter
    (lambda: steering_assist("10"), "tx_deg"),
    (lambda: steering_assist([1, [2, 3]]), "tx_deg"),
    (lambda: steering_assist(True), "tx_deg"),
    (lambda: steering_assist(1.0, vision="x"), "vision"),
    (lambda: steering_assist(1.0, mode=np.array(["single", "dual"])), "mode"),
    (lambda: combined_rotation("0.5"), "right_stick_x"),
    (lambda: combined_rotation(0.5, 1j), "tx_deg"),
    (lambda: empirical_motor_speed("50"), "ta_percent"),
    (lambda: empirical_motor_speed(50.0, a="1"), "a"),
    # before: inf with a RuntimeWarning
    (lambda: empirical_motor_speed(50.0, a=1e308, b=1.0), "v_motor"),
    (lambda: empirical_motor_speed(np.array([1.0, 100.0]), b=10.0), "v_motor"),
    (lambda: fit_empirical_curve([1, [2, 3]], [1.0, 2.0]), "ta_percent"),
    (lambda: fit_empirical_curve([1.0, 2.0, 3.0], ["1", "2", "3"]), "speed"),
    # before: overflow warnings in the initial grid, then a meaningless fit
    (lambda: fit_empirical_curve([1.0, 2.0, 3.0], [1e308, 0.0, 1.0]), "speed"),
    (
        lambda: fit_empirical_curve(
            np.linspace(0.0, 100.0, MAX_FIT_SAMPLES + 1), np.zeros(MAX_FIT_SAMPLES + 1)
        ),
        "ta_percent",
    ),
]


@pytest.mark.parametrize(("call", "name"), BAD_CALLS)
def test_bad_arguments_name_the_argument(call, name):
    with pytest.raises(ParameterError) as info:
        call()
    assert str(info.value).startswith(f"{name} ")


def test_an_overflowing_curve_names_the_coefficients_and_the_area():
    with pytest.raises(ParameterError) as info:
        empirical_motor_speed(np.array([1.0, 100.0]), b=10.0)
    assert "b=10" in str(info.value) and "ta_percent=100" in str(info.value)


def test_integer_inputs_are_numbers():
    assert steering_assist(10) == steering_assist(10.0)
    np.testing.assert_array_equal(empirical_motor_speed(np.array([1, 5])), empirical_motor_speed([1.0, 5.0]))
