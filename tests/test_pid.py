"""PID / PIDF (reference §3.1.4 eq. 24, §3.2 eq. 25): outputs worked by hand, step by step."""

import math

import pytest

from basebot_plan import ParameterError
from basebot_plan.robot import PID, PIDF


def test_eq24_worked_by_hand_over_four_steps():
    kp, ki, kd, dt = 2.0, 0.5, 0.1, 0.02
    pid = PID(kp, ki, kd)
    errors = [1.0, 0.5, -0.25, 0.0]
    # u[k] = Kp e[k] + Ki dt sum_{j<=k} e[j] + Kd (e[k] - e[k-1]) / dt, derivative 0 at k = 0
    expected = [
        2.0 * 1.0 + 0.5 * 0.02 * (1.0) + 0.0,  # 2.01
        2.0 * 0.5 + 0.5 * 0.02 * (1.0 + 0.5) + 0.1 * (0.5 - 1.0) / 0.02,  # -1.485
        2.0 * -0.25 + 0.5 * 0.02 * (1.0 + 0.5 - 0.25) + 0.1 * (-0.25 - 0.5) / 0.02,  # -4.2375
        2.0 * 0.0 + 0.5 * 0.02 * (1.0 + 0.5 - 0.25 + 0.0) + 0.1 * (0.0 + 0.25) / 0.02,  # 1.2625
    ]
    got = [pid.update(e, dt) for e in errors]
    assert got == pytest.approx(expected, rel=1e-12)
    assert got == pytest.approx([2.01, -1.485, -4.2375, 1.2625], rel=1e-12)


def test_integral_uses_each_steps_period():
    pid = PID(0.0, 1.0)
    pid.update(2.0, 0.1)
    # I = 2 * 0.1 + 4 * 0.3 = 1.4
    assert pid.update(4.0, 0.3) == pytest.approx(2.0 * 0.1 + 4.0 * 0.3)


def test_no_derivative_kick_on_first_update_and_after_reset():
    pid = PID(0.0, 0.0, 1.0)
    assert pid.update(5.0, 0.01) == 0.0
    assert pid.update(6.0, 0.01) == pytest.approx((6.0 - 5.0) / 0.01)
    pid.reset()
    assert pid.integral == 0.0
    assert pid.update(-3.0, 0.01) == 0.0


def test_derivative_filter_is_first_order_low_pass():
    # tau = dt = 0.1 -> a = tau / (tau + dt) = 0.5; raw derivatives 0 (first step), 10, 0
    pid = PID(0.0, 0.0, 1.0, derivative_filter_tau_s=0.1)
    assert pid.update(0.0, 0.1) == 0.0
    assert pid.update(1.0, 0.1) == pytest.approx(0.5 * 0.0 + 0.5 * 10.0)
    assert pid.update(1.0, 0.1) == pytest.approx(0.5 * 5.0 + 0.5 * 0.0)


def test_output_limits_clip_both_ways():
    pid = PID(10.0, output_min=-1.0, output_max=1.0)
    assert pid.update(0.5, 0.02) == 1.0
    assert pid.update(-0.5, 0.02) == -1.0
    assert pid.update(0.05, 0.02) == pytest.approx(0.5)


def test_integral_limit_bounds_the_integral():
    pid = PID(1.0, 1.0, integral_limit=0.3)
    outputs = [pid.update(1.0, 0.125) for _ in range(10)]
    # I: 0.125, 0.25, then clamped at 0.3
    assert outputs[:2] == [1.0 + 0.125, 1.0 + 0.25]
    assert outputs[2:] == [1.0 + 0.3] * 8
    assert pid.integral == 0.3
    for _ in range(10):
        pid.update(-1.0, 0.125)
    assert pid.integral == -0.3


def test_conditional_integration_stops_windup_while_saturated():
    # kp = ki = 1, e = 1, dt = 0.125: u = 1 + I; I = 0.5 after 4 steps gives u = 1.5 (not above the
    # limit); the 5th step's candidate I = 0.625 would give 1.625 > 1.5, so it is not accumulated.
    pid = PID(1.0, 1.0, output_max=1.5)
    for _ in range(20):
        assert pid.update(1.0, 0.125) <= 1.5
    assert pid.integral == 0.5
    # error reverses: I = 0.5 - 0.125 = 0.375, u = -1 + 0.375. A wound-up integral (20 * 0.125 = 2.5)
    # would have given -1 + 2.375 = +1.375, still pushing the wrong way.
    assert pid.update(-1.0, 0.125) == pytest.approx(-1.0 + 0.375)


def test_conditional_integration_negative_side():
    pid = PID(1.0, 1.0, output_min=-1.5)
    for _ in range(20):
        pid.update(-1.0, 0.125)
    assert pid.integral == -0.5


def test_pidf_adds_kf_times_reference():
    pidf = PIDF(1.0, 0.0, 0.0, 0.5)
    # e = 10 - 8 = 2: u = 1 * 2 + 0.5 * 10
    assert pidf.update(10.0, 8.0, 0.02) == pytest.approx(2.0 + 5.0)


def test_pidf_worked_by_hand_with_integral():
    pidf = PIDF(1.0, 2.0, 0.0, 0.5)
    # step 1: e = 1, I = 0.25: u = 1 + 2 * 0.25 + 0.5 * 4
    assert pidf.update(4.0, 3.0, 0.25) == pytest.approx(1.0 + 0.5 + 2.0)
    # step 2: e = 0, I = 0.25: u = 0 + 0.5 + 2
    assert pidf.update(4.0, 4.0, 0.25) == pytest.approx(0.5 + 2.0)
    pidf.reset()
    assert pidf.pid.integral == 0.0


def test_pidf_limits_apply_to_the_total_and_stop_windup():
    pidf = PIDF(1.0, 1.0, 0.0, 0.5, output_max=3.0)
    # Kf r = 5 alone saturates; the positive error must not wind the integral up
    for _ in range(10):
        assert pidf.update(10.0, 9.0, 0.1) == 3.0
    assert pidf.pid.integral == 0.0


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"kp": -1.0}, "kp"),
        ({"kp": math.nan}, "kp"),
        ({"kp": 1.0, "ki": math.inf}, "ki"),
        ({"kp": 1.0, "kd": -0.1}, "kd"),
        ({"kp": 1.0, "integral_limit": 0.0}, "integral_limit"),
        ({"kp": 1.0, "derivative_filter_tau_s": -1.0}, "derivative_filter_tau_s"),
        ({"kp": 1.0, "output_min": 1.0, "output_max": 1.0}, "output_min"),
        ({"kp": 1.0, "output_max": math.nan}, "output_max"),
    ],
)
def test_bad_construction_names_the_argument(kwargs, name):
    with pytest.raises(ParameterError, match=name):
        PID(**kwargs)


def test_bad_pidf_gain():
    with pytest.raises(ParameterError, match="kf"):
        PIDF(1.0, 0.0, 0.0, -0.5)


@pytest.mark.parametrize(
    "error, dt, name",
    [
        (math.nan, 0.02, "error"),
        (math.inf, 0.02, "error"),
        (1.0, 0.0, "dt_s"),
        (1.0, -0.02, "dt_s"),
        (1.0, math.nan, "dt_s"),
        ("1", 0.02, "error"),
    ],
)
def test_bad_update_names_the_argument(error, dt, name):
    with pytest.raises(ParameterError, match=name):
        PID(1.0).update(error, dt)


@pytest.mark.parametrize(
    "r, y, dt, name",
    [
        (math.nan, 0.0, 0.02, "reference"),
        (0.0, math.inf, 0.02, "measurement"),
        (0.0, 0.0, 0.0, "dt_s"),
    ],
)
def test_bad_pidf_update_names_the_argument(r, y, dt, name):
    with pytest.raises(ParameterError, match=name):
        PIDF(1.0, 0.0, 0.0, 1.0).update(r, y, dt)


def test_integral_grows_only_up_to_the_output_limit():
    pid = PID(0.0, 1.0, output_max=1.0)
    assert pid.update(1.0, 0.6) == pytest.approx(0.6)  # I = 0.6, below the limit
    # I would become 1.2, u = 1.2 > 1 while e > 0 pushes up: I stops where u = Ki * I = 1 exactly
    assert pid.update(1.0, 0.6) == pytest.approx(1.0)
    assert pid.integral == pytest.approx(1.0)
    assert pid.update(1.0, 0.6) == pytest.approx(1.0)  # held at the limit, no windup past it
    assert pid.integral == pytest.approx(1.0)
    # the error reverses: I = 1.0 - 0.6 = 0.4 at once (a wound-up 1.8 would still give 1.2 -> 1)
    assert pid.update(-1.0, 0.6) == pytest.approx(0.4)


# --- bad arguments and overflow (issue 11) --------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [({"kp": "1"}, "kp"), ({"kp": 1.0, "ki": True}, "ki"), ({"kp": 1.0, "output_max": "1"}, "output_max")],
)
def test_strings_and_bools_are_not_gains_or_limits(kwargs, name):
    with pytest.raises(ParameterError, match=f"^{name} must be"):
        PID(**kwargs)


def test_numpy_numbers_are_limits():
    import numpy as np

    pid = PID(1.0, output_min=np.float32(-2.0), output_max=np.int64(2))
    assert pid.update(5.0, 0.1) == 2.0


@pytest.mark.parametrize(
    ("pid", "error", "dt"),
    [
        (PID(1e308), 1e308, 0.02),  # kp * e overflows (before: returned inf)
        (PID(1.0, 1.0), 1e308, 1e10),  # the integral overflows
        (PID(1.0, 0.0, 1.0), 1.0, 1e-320),  # the derivative overflows (before: returned inf)
    ],
)
def test_an_update_that_overflows_raises_and_leaves_the_state(pid, error, dt):
    pid.update(0.5, 0.02)
    integral = pid.integral
    with pytest.raises(ParameterError, match="overflows the controller"):
        pid.update(error, dt)
    assert pid.integral == integral
    assert math.isfinite(pid.update(0.5, 0.02))


def test_pidf_overflow_raises():
    with pytest.raises(ParameterError, match="overflows the controller"):
        PIDF(1.0, 0.0, 0.0, 1e308).update(1e308, 0.0, 0.02)
