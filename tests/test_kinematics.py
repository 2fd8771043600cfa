"""Mecanum kinematics (reference §4.4 eq. 38; docs/design.md §3): worked by hand and round trips."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from basebot_plan import ParameterError
from basebot_plan.robot import DriveModel, MecanumKinematics

# §4.6 tuned values, and the docs/design.md §3 derived quantities worked here
IN_PER_TICK = 0.002958762251124946
LATERAL_IN_PER_TICK = 0.00237698919596079
TRACK_WIDTH_TICKS = 3651.249759136032
W_TUNED = IN_PER_TICK * TRACK_WIDTH_TICKS  # about 10.803 in
M_TUNED = IN_PER_TICK / LATERAL_IN_PER_TICK  # about 1.2448


def test_tuned_w_and_m():
    kin = MecanumKinematics.from_drive()
    assert W_TUNED == pytest.approx(10.803, abs=1e-3)
    assert M_TUNED == pytest.approx(1.2448, abs=1e-4)
    assert kin.track_width_in == pytest.approx(W_TUNED, rel=1e-15)
    assert kin.lateral_multiplier == pytest.approx(M_TUNED, rel=1e-15)


def test_eq38_by_hand_with_m_1():
    kin = MecanumKinematics(track_width_in=5.0)
    vx, vy, om = 10.0, 2.0, 0.5
    # eq. 38: FL = vx - vy - w om, BL = vx + vy - w om, BR = vx - vy + w om, FR = vx + vy + w om
    expected = [10 - 2 - 2.5, 10 + 2 - 2.5, 10 - 2 + 2.5, 10 + 2 + 2.5]
    np.testing.assert_allclose(kin.inverse(np.array([vx, vy, om])), expected, rtol=1e-15)
    np.testing.assert_allclose(expected, [5.5, 9.5, 10.5, 14.5])


def test_eq38_by_hand_with_tuned_w_and_m():
    kin = MecanumKinematics.from_drive()
    vx, vy, om = 20.0, -8.0, 1.5
    expected = [
        vx - M_TUNED * vy - W_TUNED * om,
        vx + M_TUNED * vy - W_TUNED * om,
        vx - M_TUNED * vy + W_TUNED * om,
        vx + M_TUNED * vy + W_TUNED * om,
    ]
    np.testing.assert_allclose(kin.inverse(np.array([vx, vy, om])), expected, rtol=1e-14)
    # pure strafe left: FL and BR run backward, BL and FR forward, each by m * vy
    np.testing.assert_allclose(
        kin.inverse(np.array([0.0, 10.0, 0.0])), 10.0 * M_TUNED * np.array([-1, 1, -1, 1])
    )


def test_forward_by_hand():
    kin = MecanumKinematics.from_drive()
    # spinning CCW at 1 rad/s: left wheels (FL, BL) at -w, right wheels (BR, FR) at +w
    np.testing.assert_allclose(
        kin.forward(np.array([-W_TUNED, -W_TUNED, W_TUNED, W_TUNED])), [0.0, 0.0, 1.0], atol=1e-14
    )
    np.testing.assert_allclose(kin.forward(np.full(4, 12.0)), [12.0, 0.0, 0.0], atol=1e-14)


def test_forward_is_least_squares_for_inconsistent_wheels():
    kin = MecanumKinematics.from_drive()
    wheels = np.array([10.0, 11.0, 9.5, 12.0])
    best, *_ = np.linalg.lstsq(kin.matrix, wheels, rcond=None)
    np.testing.assert_allclose(kin.forward(wheels), best, atol=1e-12)


vel = st.tuples(st.floats(-60, 60), st.floats(-60, 60), st.floats(-2 * math.pi, 2 * math.pi)).map(np.array)


@given(vel)
def test_forward_inverse_round_trip_tuned(v):
    kin = MecanumKinematics.from_drive()
    np.testing.assert_allclose(kin.forward(kin.inverse(v)), v, atol=1e-9)


@given(vel, st.floats(1.0, 30.0), st.floats(0.5, 2.0))
def test_forward_inverse_round_trip_any_geometry(v, w, m):
    kin = MecanumKinematics(w, m)
    np.testing.assert_allclose(kin.forward(kin.inverse(v)), v, atol=1e-9)


def test_vectorised_shapes():
    kin = MecanumKinematics.from_drive()
    v = np.random.default_rng(3).uniform(-10, 10, (2, 5, 3))
    wheels = kin.inverse(v)
    assert wheels.shape == (2, 5, 4)
    np.testing.assert_allclose(wheels[1, 3], kin.inverse(v[1, 3]))
    assert kin.forward(wheels).shape == (2, 5, 3)


def test_from_drive_follows_the_drive_model():
    kin = MecanumKinematics.from_drive(
        DriveModel(in_per_tick=0.002, lateral_in_per_tick=0.001, track_width_ticks=4000.0)
    )
    assert (kin.track_width_in, kin.lateral_multiplier) == pytest.approx((8.0, 2.0))


@pytest.mark.parametrize(
    "bad", [np.zeros(2), np.zeros((3, 4)), np.array([0.0, math.nan, 0.0]), np.array([math.inf, 0.0, 0.0])]
)
def test_bad_inverse_input(bad):
    with pytest.raises(ParameterError, match="vel_robot"):
        MecanumKinematics.from_drive().inverse(bad)


@pytest.mark.parametrize("bad", [np.zeros(3), np.array([0.0, math.nan, 0.0, 0.0])])
def test_bad_forward_input(bad):
    with pytest.raises(ParameterError, match="wheel_speeds"):
        MecanumKinematics.from_drive().forward(bad)


@pytest.mark.parametrize(
    "args, name",
    [
        ((0.0,), "track_width_in"),
        ((math.nan,), "track_width_in"),
        ((10.0, -1.0), "lateral_multiplier"),
        ((10.0, math.inf), "lateral_multiplier"),
    ],
)
def test_bad_geometry(args, name):
    with pytest.raises(ParameterError, match=name):
        MecanumKinematics(*args)


@given(
    st.tuples(st.floats(-80, 80), st.floats(-80, 80), st.floats(-5, 5)), st.floats(1, 20), st.floats(0.5, 2)
)
def test_float_inverse_equals_the_array_inverse(v, w, m):
    kinematics = MecanumKinematics(w, m)
    expected = kinematics.inverse(np.array(v))
    assert kinematics.inverse_float(*v) == pytest.approx(expected, rel=1e-12, abs=1e-12)
