"""SE(2) helpers: identities (exp/log, compose/inverse), worked examples, a numerical-integration oracle."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from basebot_plan import ParameterError
from basebot_plan.geometry import (
    compose,
    compose_exp_chain,
    compose_exp_float,
    exp,
    exp_coefficients,
    exp_coefficients_float,
    inverse,
    log,
    relative,
    rotate,
    rotate_float,
    turn_offset,
    wrap_angle,
    wrap_angle_float,
)

coord = st.floats(-200.0, 200.0)
heading = st.floats(-math.pi, math.pi, exclude_max=True)
pose = st.tuples(coord, coord, heading).map(np.array)
twist = st.tuples(coord, coord, st.floats(-3.1, 3.1)).map(np.array)
batch = arrays(float, (6, 3), elements=st.floats(-3.0, 3.0))


def angle_close(a, b, tol=1e-9):
    return np.all(np.abs(((np.asarray(a) - b + math.pi) % (2 * math.pi)) - math.pi) < tol)


def test_wrap_angle_values():
    assert wrap_angle(math.pi) == -math.pi
    assert wrap_angle(-math.pi) == -math.pi
    assert wrap_angle(3 * math.pi) == pytest.approx(-math.pi)
    assert wrap_angle(0.5 + 2 * math.pi) == pytest.approx(0.5)
    assert wrap_angle(-0.5 - 4 * math.pi) == pytest.approx(-0.5)
    assert isinstance(wrap_angle(1.0), float)
    out = wrap_angle(np.array([[7.0, -7.0]]))
    assert out.shape == (1, 2)
    np.testing.assert_allclose(out, [[7.0 - 2 * math.pi, -7.0 + 2 * math.pi]])


@given(st.floats(-1e3, 1e3))
def test_wrap_angle_range_and_equivalence(a):
    w = wrap_angle(a)
    assert -math.pi <= w < math.pi
    assert math.isclose(math.cos(w), math.cos(a), abs_tol=1e-9)
    assert math.isclose(math.sin(w), math.sin(a), abs_tol=1e-9)


def test_rotate_by_hand():
    np.testing.assert_allclose(rotate(np.array([1.0, 0.0, 5.0]), math.pi / 2), [0.0, 1.0, 5.0], atol=1e-15)
    np.testing.assert_allclose(rotate(np.array([1.0, 2.0]), math.pi), [-1.0, -2.0], atol=1e-15)


def test_compose_by_hand():
    # robot at (1, 2) facing +y; a point 3 in ahead of it is at field (1, 5)
    np.testing.assert_allclose(
        compose(np.array([[1.0, 2.0, math.pi / 2]]), np.array([[3.0, 0.0, 0.0]])),
        [[1.0, 5.0, math.pi / 2]],
        atol=1e-12,
    )
    # headings add and wrap: 3 + 1 = 4 rad -> 4 - 2 pi
    assert compose(np.array([[0.0, 0.0, 3.0]]), np.array([[0.0, 0.0, 1.0]]))[0, 2] == pytest.approx(
        4 - 2 * math.pi
    )


def test_inverse_by_hand():
    # (2, 0, pi/2)^-1: the origin seen from a robot at (2, 0) facing +y is 2 in to its right
    np.testing.assert_allclose(
        inverse(np.array([[2.0, 0.0, math.pi / 2]])), [[0.0, 2.0, -math.pi / 2]], atol=1e-12
    )


@given(pose)
def test_compose_with_inverse_is_identity(p):
    p = p[None]
    np.testing.assert_allclose(compose(inverse(p), p), np.zeros((1, 3)), atol=1e-9)
    np.testing.assert_allclose(compose(p, inverse(p)), np.zeros((1, 3)), atol=1e-9)


@given(pose, pose, pose)
def test_compose_is_associative(a, b, c):
    a, b, c = a[None], b[None], c[None]
    left, right = compose(compose(a, b), c)[0], compose(a, compose(b, c))[0]
    np.testing.assert_allclose(left[:2], right[:2], atol=1e-8)
    assert angle_close(left[2], right[2])


@given(pose, pose)
def test_relative_undoes_compose(a, b):
    got = relative(a[None], compose(a[None], b[None]))[0]
    np.testing.assert_allclose(got[:2], b[:2], atol=1e-8)
    assert angle_close(got[2], b[2])


@given(pose)
def test_exp_of_log_is_identity(p):
    got = exp(log(p))
    np.testing.assert_allclose(got[:2], p[:2], atol=1e-8)
    assert angle_close(got[2], p[2])


@given(twist)
def test_log_of_exp_is_identity(t):
    np.testing.assert_allclose(log(exp(t)), t, atol=1e-8)


def test_exp_quarter_circle_by_hand():
    # drive forward along a quarter circle of radius r, turning left: end at (r, r) facing +y
    r = 10.0
    np.testing.assert_allclose(
        exp(np.array([r * math.pi / 2, 0.0, math.pi / 2])), [r, r, math.pi / 2], atol=1e-12
    )


@pytest.mark.parametrize("theta", [0.0, 1e-9, 5e-7, 2e-6, 1e-3, 0.7, -2.5])
def test_exp_matches_numerical_integration(theta):
    # integrate d(pose)/dt = R(heading) (vx, vy), d(heading)/dt = theta over unit time (midpoint rule)
    vx, vy, n = 3.0, -2.0, 20000
    x = y = h = 0.0
    for _ in range(n):
        hm = h + 0.5 * theta / n
        x += (math.cos(hm) * vx - math.sin(hm) * vy) / n
        y += (math.sin(hm) * vx + math.cos(hm) * vy) / n
        h += theta / n
    np.testing.assert_allclose(exp(np.array([vx, vy, theta])), [x, y, h], atol=1e-8)


def test_vectorised_shapes():
    p = np.random.default_rng(1).uniform(-2, 2, (4, 5, 3))
    assert compose(p, p).shape == inverse(p).shape == exp(p).shape == log(p).shape == (4, 5, 3)


@given(batch)
def test_batched_identities(b):
    np.testing.assert_allclose(compose(inverse(b), b), np.zeros((6, 3)), atol=1e-9)


def test_single_poses_work():
    p = np.array([1.0, 2.0, 0.5])
    np.testing.assert_allclose(compose(inverse(p), p), np.zeros(3), atol=1e-12)


def test_one_pose_composed_with_a_batch():
    a = np.array([1.0, 2.0, 0.5])
    b = np.random.default_rng(2).uniform(-2, 2, (5, 3))
    expected = np.array([compose(a[None], row[None])[0] for row in b])
    np.testing.assert_allclose(compose(b, a), np.array([compose(row[None], a[None])[0] for row in b]))
    np.testing.assert_allclose(compose(a, b), expected)


@pytest.mark.parametrize("fn, name", [(exp, "twist"), (log, "pose"), (inverse, "pose")])
@pytest.mark.parametrize("bad", [[0.0, math.nan, 0.0], [math.inf, 0.0, 0.0], [0.0, 0.0]])
def test_bad_input_names_the_argument(fn, name, bad):
    with pytest.raises(ParameterError, match=name):
        fn(np.array(bad))


def test_bad_compose_input():
    with pytest.raises(ParameterError, match="b"):
        compose(np.zeros((1, 3)), np.array([[0.0, math.nan, 0.0]]))
    with pytest.raises(ParameterError, match="a"):
        compose(np.zeros((1, 4)), np.zeros((1, 3)))


# --- the float twins used in per-loop code equal the array forms ---------------------------------


@given(st.floats(-1e3, 1e3))
def test_wrap_angle_float_equals_wrap_angle(a):
    assert wrap_angle_float(a) == wrap_angle(a)


@given(coord, coord, st.floats(-10.0, 10.0))
def test_rotate_float_equals_rotate(x, y, a):
    assert rotate_float(x, y, a) == pytest.approx(tuple(rotate(np.array([x, y]), a)), abs=1e-12)


@given(st.one_of(st.floats(-4.0, 4.0), st.floats(-0.02, 0.02)))
def test_exp_coefficients_float_equals_array(t):
    a, b = exp_coefficients(np.array([t]))
    assert exp_coefficients_float(t) == pytest.approx((a[0], b[0]), rel=1e-15, abs=1e-300)


@given(pose, st.tuples(coord, coord, st.one_of(st.floats(-3.1, 3.1), st.floats(-0.02, 0.02))).map(np.array))
def test_compose_exp_float_equals_compose_of_exp(p, t):
    expected = compose(p, exp(t))
    out = compose_exp_float(tuple(p), tuple(t))
    assert out[:2] == pytest.approx(tuple(expected[:2]), abs=1e-9)
    assert angle_close(out[2], expected[2])


@given(st.floats(-0.02, 0.02))
def test_exp_coefficients_series_agree_with_closed_form_near_the_switch(t):
    # Either side of SERIES_ANGLE_RAD the series and sin/t, (1 - cos t)/t give the same numbers.
    if abs(t) < 1e-4:
        return
    a, b = exp_coefficients(np.array([t]))
    assert a[0] == pytest.approx(math.sin(t) / t, rel=1e-14)
    assert b[0] == pytest.approx((1.0 - math.cos(t)) / t, rel=1e-11)


def test_turn_offset_by_hand():
    assert turn_offset(0.1, 2 * math.pi) == pytest.approx(2 * math.pi)
    assert turn_offset(0.1, -4 * math.pi + 0.3) == pytest.approx(-4 * math.pi)
    assert turn_offset(3.0, -3.0) == pytest.approx(-2 * math.pi)  # 3 rad is nearest -3 rad one turn down
    np.testing.assert_allclose(turn_offset(np.array([0.0, 7.0]), 0.0), [0.0, -2 * math.pi])


@given(pose, arrays(float, (7, 3), elements=st.floats(-0.5, 0.5)))
def test_compose_exp_chain_equals_composing_one_step_at_a_time(p, twists):
    expected = p
    for t in twists:
        expected = compose(expected, exp(t))
    out = compose_exp_chain(p, twists)
    np.testing.assert_allclose(out[:2], expected[:2], atol=1e-9)
    assert angle_close(out[2], expected[2])


def test_uniform_disc_is_uniform_by_area_and_a_single_draw_is_the_scalar_draws():
    import math

    from basebot_plan.geometry import uniform_disc

    points = uniform_disc(np.random.default_rng(1), 200_000, 2.0)
    r = np.hypot(points[:, 0], points[:, 1])
    assert r.max() <= 2.0
    for inner in (0.5, 1.0, 1.5):  # the share inside a radius is its share of the area
        assert np.mean(r < inner) == pytest.approx((inner / 2.0) ** 2, abs=0.005)
    assert abs(np.mean(points[:, 0])) < 0.01 and abs(np.mean(points[:, 1])) < 0.01
    # one point draws what the Monte Carlo runs drew before it was shared: radius, then angle
    rng = np.random.default_rng(9)
    radius, angle = 0.7 * math.sqrt(rng.uniform()), rng.uniform(-math.pi, math.pi)
    np.testing.assert_array_equal(
        uniform_disc(np.random.default_rng(9), 1, 0.7)[0],
        [radius * math.cos(angle), radius * math.sin(angle)],
    )
