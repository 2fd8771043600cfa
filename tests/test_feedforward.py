"""Motor feedforward (reference eq. 26, 28-30), worked by hand with the tuned values of §4.2.1 and §4.6."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from basebot_plan import ParameterError, RobotParams
from basebot_plan.params import DriveModel, FeedforwardParams
from basebot_plan.robot import MotorFeedforward

# The reference's tuned numbers, typed from §4.2.1 and §4.6, and eq. 29-30 worked here.
KS = 0.7277143118850069
IN_PER_TICK = 0.002958762251124946
KV_IN = 0.0005548815688021238 / IN_PER_TICK  # k'_V, about 0.18754 V per in/s
KA_IN = 0.000055 / IN_PER_TICK  # k'_A, about 0.018589 V per in/s^2


@pytest.fixture
def ff():
    return MotorFeedforward.from_params()


def test_tuned_gains_in_inch_units(ff):
    assert ff.ks_volts == KS
    assert ff.kv_volts_per_in_per_s == pytest.approx(KV_IN, rel=1e-15)
    assert ff.ka_volts_per_in_per_s2 == pytest.approx(KA_IN, rel=1e-15)
    assert KV_IN == pytest.approx(0.18754, rel=1e-4)
    assert KA_IN == pytest.approx(0.018589, rel=1e-4)


def test_from_params_follows_the_robot():
    robot = RobotParams(
        feedforward=FeedforwardParams(
            ks_volts=1.0, kv_volts_per_tick_per_s=0.002, ka_volts_per_tick_per_s2=0.0004
        ),
        drive=DriveModel(in_per_tick=0.004),
    )
    ff = MotorFeedforward.from_params(robot)
    assert (ff.ks_volts, ff.kv_volts_per_in_per_s, ff.ka_volts_per_in_per_s2) == pytest.approx(
        (1.0, 0.002 / 0.004, 0.0004 / 0.004)
    )


def test_volts_worked_by_hand(ff):
    assert ff.volts(30.0, 10.0) == pytest.approx(KS + KV_IN * 30.0 + KA_IN * 10.0, rel=1e-14)
    assert ff.volts(-30.0, 0.0) == pytest.approx(-KS - KV_IN * 30.0, rel=1e-14)
    assert ff.volts(-5.0, 40.0) == pytest.approx(-KS - KV_IN * 5.0 + KA_IN * 40.0, rel=1e-14)
    assert isinstance(ff.volts(30.0, 10.0), float)


def test_sign_of_zero_is_zero(ff):
    # no kS at standstill: only the acceleration term remains
    assert ff.volts(0.0, 0.0) == 0.0
    assert ff.volts(0.0, 20.0) == pytest.approx(KA_IN * 20.0, rel=1e-14)
    assert ff.volts(0.0, -20.0) == pytest.approx(-KA_IN * 20.0, rel=1e-14)


def test_volts_vectorised_and_broadcast(ff):
    v = np.array([[-10.0], [0.0]])  # (2, 1)
    a = np.array([0.0, 5.0, -5.0])  # (3,)
    got = ff.volts(v, a)
    assert got.shape == (2, 3)
    expected = np.array([[-KS - 10 * KV_IN + ai * KA_IN for ai in a], [ai * KA_IN for ai in a]])
    np.testing.assert_allclose(got, expected, rtol=1e-14)


def test_powers_divide_by_battery_and_report_clipping(ff):
    vel = np.array([10.0, -10.0, 0.0, 50.0])
    acc = np.array([0.0, 0.0, 0.0, 0.0])
    v50 = KS + KV_IN * 50.0  # about 10.10 V
    at12 = ff.powers(vel, acc, 12.0)
    np.testing.assert_allclose(
        at12.unclipped, np.array([KS + 10 * KV_IN, -KS - 10 * KV_IN, 0.0, v50]) / 12.0, rtol=1e-14
    )
    np.testing.assert_array_equal(at12.powers, at12.unclipped)
    assert not at12.any_clipped
    # at 9 V the fast wheel needs 10.10 / 9 = 1.12 > 1: clipped to 1 and reported
    at9 = ff.powers(vel, acc, 9.0)
    assert at9.unclipped[3] == pytest.approx(v50 / 9.0, rel=1e-14) and v50 / 9.0 > 1.0
    assert at9.powers[3] == 1.0
    np.testing.assert_array_equal(at9.clipped, [False, False, False, True])
    assert at9.any_clipped


def test_negative_clipping(ff):
    out = ff.powers(np.full(4, -60.0), np.full(4, -30.0), 12.0)
    # -(kS + 60 kV' + 30 kA') / 12 = -(0.728 + 11.25 + 0.558) / 12 < -1
    assert -(KS + 60 * KV_IN + 30 * KA_IN) / 12.0 < -1.0
    np.testing.assert_array_equal(out.powers, -np.ones(4))
    assert out.clipped.all()


def test_battery_scaling_is_inverse_proportional(ff):
    vel = np.array([5.0, 15.0, -25.0, 0.0])
    acc = np.array([10.0, -10.0, 0.0, 20.0])
    p12 = ff.powers(vel, acc, 12.0).unclipped
    p6 = ff.powers(vel, acc, 6.0).unclipped
    np.testing.assert_allclose(p6, 2.0 * p12, rtol=1e-14)


def test_powers_vectorised_with_one_voltage_per_sample(ff):
    vel = np.array([[10.0, 10.0, 10.0, 10.0], [20.0, -20.0, 20.0, -20.0], [0.0, 0.0, 0.0, 0.0]])
    acc = np.zeros((3, 4))
    battery = np.array([12.0, 11.0, 13.0])
    out = ff.powers(vel, acc, battery)
    assert out.powers.shape == out.unclipped.shape == out.clipped.shape == (3, 4)
    np.testing.assert_allclose(
        out.unclipped[1], (KS + 20 * KV_IN) * np.array([1, -1, 1, -1]) / 11.0, rtol=1e-14
    )
    np.testing.assert_array_equal(out.unclipped[2], np.zeros(4))


@pytest.mark.parametrize("battery", [0.0, -12.0, math.nan, math.inf])
def test_bad_battery_volts(ff, battery):
    with pytest.raises(ParameterError, match="battery_volts"):
        ff.powers(np.zeros(4), np.zeros(4), battery)


@pytest.mark.parametrize(
    "vel, acc, name",
    [
        (np.zeros(3), np.zeros(4), "wheel_vel_in_per_s"),
        (np.zeros(4), np.zeros((2, 3)), "wheel_accel_in_per_s2"),
        (np.array([0.0, math.nan, 0.0, 0.0]), np.zeros(4), "wheel_vel_in_per_s"),
        (np.zeros(4), np.array([0.0, 0.0, math.inf, 0.0]), "wheel_accel_in_per_s2"),
    ],
)
def test_bad_wheel_arrays(ff, vel, acc, name):
    with pytest.raises(ParameterError, match=name):
        ff.powers(vel, acc, 12.0)


def test_bad_volts_inputs(ff):
    with pytest.raises(ParameterError, match="vel_in_per_s"):
        ff.volts(math.nan, 0.0)
    with pytest.raises(ParameterError, match="accel_in_per_s2"):
        ff.volts(0.0, [1.0, math.inf])


@pytest.mark.parametrize(
    "args, name",
    [
        ((-0.1, 0.2, 0.02), "ks_volts"),
        ((0.7, 0.0, 0.02), "kv_volts_per_in_per_s"),
        ((0.7, math.nan, 0.02), "kv_volts_per_in_per_s"),
        ((0.7, 0.2, -0.02), "ka_volts_per_in_per_s2"),
    ],
)
def test_bad_gains(args, name):
    with pytest.raises(ParameterError, match=name):
        MotorFeedforward(*args)


def test_bad_robot():
    with pytest.raises(ParameterError, match="robot"):
        MotorFeedforward.from_params("basebot")


def test_power_of_exactly_one_is_not_reported_as_clipped():
    # kS = 0, kV' = 1 V per in/s: 12 in/s on a 12 V battery is exactly full power, nothing lost
    ff = MotorFeedforward(0.0, 1.0, 0.0)
    out = ff.powers(np.array([12.0, -12.0, 6.0, 12.000001]), np.zeros(4), 12.0)
    np.testing.assert_array_equal(out.powers[:3], [1.0, -1.0, 0.5])
    np.testing.assert_array_equal(out.clipped, [False, False, False, True])


wheel = st.floats(-80.0, 80.0)
wheels = st.tuples(wheel, wheel, wheel, wheel)


@given(
    st.floats(0.0, 2.0),
    st.floats(0.01, 1.0),
    st.floats(0.0, 0.1),
    st.one_of(wheels, st.just((0.0, -0.0, 1e-300, -1e-300))),
    wheels,
    st.floats(7.0, 15.0),
)
def test_float_step_equals_the_array_powers(ks, kv, ka, vel, acc, battery):
    # The follower runs step() every loop; powers() is the checked array form worked by hand above.
    ff = MotorFeedforward(ks, kv, ka)
    ref = ff.powers(np.array(vel), np.array(acc), battery).unclipped
    assert ff.step(vel, acc, battery) == pytest.approx(ref, rel=1e-12, abs=1e-12)
