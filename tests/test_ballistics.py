"""Tests of the ballistic solver (reference §1): hand-worked values, a numerical-flight oracle, finite
differences, validity properties and bad input."""

import math

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from basebot_plan import InfeasibleShotError, ParameterError
from basebot_plan.params import IN_PER_FT
from basebot_plan.robot import ShooterParams
from basebot_plan.robot.ballistics import (
    MAX_LENGTH_FT,
    MAX_SPEED_FT_S,
    MIN_DISTANCE_FT,
    LaunchSolution,
    apex_height_ft,
    descent_angle_rad,
    drop_coefficient_ft_per_s2,
    flywheel_ticks_per_s,
    launch_solution,
    launch_speed_expr,
    launch_speed_ft_s,
    launch_speed_sensitivity,
    launch_speed_squared_expr,
    min_speed_distance_ft,
    motor_rpm,
    rpm_per_ft_s,
    target_slope_expr,
    ticks_expr,
    ticks_per_ft_s,
    ticks_per_s_for_distance,
    time_of_flight_s,
    validity_margin_expr,
    validity_margin_ft,
)

# The reference's tuned numbers (§1.4), typed here on purpose: the expected values are independent of
# ShooterParams' defaults.
G, THETA, Y = 32.2, math.radians(48.0), 3.875
D_WHEEL, K_EMP, K_MAGIC, T_REV = 0.315, 1.2, 120.0, 28 * 1.25


def hand_v0(d, y=Y, theta=THETA, g=G):
    """Eq. 9 worked out: sqrt(g d^2 / (2 cos^2(theta) (d tan(theta) - y)))."""
    return math.sqrt(g * d * d / (2.0 * math.cos(theta) ** 2 * (d * math.tan(theta) - y)))


def hand_ticks(v0):
    """Eq. 13 then eq. 14: n = 120 v0 / (pi 0.315) * 1.2; ticks/s = n * 35 / 60."""
    return K_MAGIC * v0 / (math.pi * D_WHEEL) * K_EMP * T_REV / 60.0


# --- hand-worked values --------------------------------------------------------------------------


def test_launch_speed_at_8_ft_worked_by_hand():
    # tan 48 = 1.110613, cos^2 48 = 0.447736; d tan - y = 8.884905 - 3.875 = 5.009905;
    # v0^2 = 32.2 * 64 / (2 * 0.447736 * 5.009905) = 2060.8 / 4.486235 = 459.36; v0 = 21.4327 ft/s.
    assert launch_speed_ft_s(8.0) == pytest.approx(21.4327, abs=1e-4)
    # n = 120 * 21.4327 / (pi * 0.315) * 1.2 = 2599.09 / 0.989602 * 1.2 = 3118.7 rpm; * 35/60 = 1819.3
    assert motor_rpm(launch_speed_ft_s(8.0)) == pytest.approx(3118.74, abs=0.05)
    assert ticks_per_s_for_distance(8.0) == pytest.approx(1819.27, abs=0.05)


@pytest.mark.parametrize("d", [4.0, 6.0, 6.978, 10.0, 14.0])
def test_launch_chain_matches_reference_formulas(d):
    v0 = hand_v0(d)
    n = K_MAGIC * v0 / (math.pi * D_WHEEL) * K_EMP
    assert launch_speed_ft_s(d) == pytest.approx(v0, rel=1e-12)
    assert motor_rpm(v0) == pytest.approx(n, rel=1e-12)
    assert flywheel_ticks_per_s(v0) == pytest.approx(n * T_REV / 60.0, rel=1e-12)
    assert ticks_per_s_for_distance(d) == pytest.approx(hand_ticks(v0), rel=1e-12)
    assert validity_margin_ft(d) == pytest.approx(d * math.tan(THETA) - Y, rel=1e-12)


def test_vectorised_matches_scalar_and_keeps_shape():
    d = np.array([[4.0, 6.0, 8.0], [10.0, 12.0, 14.0]])
    out = launch_speed_ft_s(d)
    assert isinstance(out, np.ndarray) and out.shape == (2, 3)
    np.testing.assert_allclose(out, [[hand_v0(x) for x in row] for row in d], rtol=1e-12)
    assert isinstance(launch_speed_ft_s(8.0), float)
    assert isinstance(ticks_per_s_for_distance(8.0), float)


def test_height_broadcasts_against_distance():
    d = np.array([6.0, 9.0])
    h = np.array([[1.0], [3.0], [-2.0]])
    out = launch_speed_ft_s(d, h)
    assert out.shape == (3, 2)
    assert out[2, 1] == pytest.approx(hand_v0(9.0, y=-2.0), rel=1e-12)


def test_custom_shooter_is_used():
    shooter = ShooterParams(launch_angle_deg=60.0, target_height_ft=2.0, gravity_ft_per_s2=9.81 / 0.3048)
    expected = hand_v0(5.0, y=2.0, theta=math.radians(60.0), g=9.81 / 0.3048)
    assert launch_speed_ft_s(5.0, shooter=shooter) == pytest.approx(expected, rel=1e-12)
    assert min_speed_distance_ft(shooter=shooter) == pytest.approx(2 * 2.0 / math.tan(math.radians(60)))


def test_min_speed_distance_value():
    # docs/design.md §5: 2 * 3.875 / tan 48 = 7.75 / 1.110613 = 6.978 ft
    assert min_speed_distance_ft() == pytest.approx(6.978, abs=1e-3)
    assert min_speed_distance_ft() == pytest.approx(2 * Y / math.tan(THETA), rel=1e-12)


def test_expression_constants_worked_by_hand():
    # cos^2 48 = 0.447736: a = 32.2 / 0.895472 = 35.9587 ft/s^2
    assert drop_coefficient_ft_per_s2(ShooterParams()) == pytest.approx(35.9587, abs=1e-4)
    assert drop_coefficient_ft_per_s2(ShooterParams()) == pytest.approx(
        G / (2.0 * math.cos(THETA) ** 2), rel=1e-15
    )
    # 120 * 1.2 / (pi * 0.315) = 145.51 rpm per ft/s; * 35 / 60 = 84.88 ticks/s per ft/s
    assert rpm_per_ft_s(ShooterParams()) == pytest.approx(145.513, abs=1e-3)
    assert ticks_per_ft_s(ShooterParams()) == pytest.approx(
        K_MAGIC * K_EMP * T_REV / (60.0 * math.pi * D_WHEEL), rel=1e-15
    )
    assert IN_PER_FT == 12.0


# --- one formula for numpy and casadi -------------------------------------------------------------


_EXPRESSIONS = (validity_margin_expr, launch_speed_expr, ticks_expr, target_slope_expr)


@settings(deadline=None, max_examples=60)
@given(
    targets=st.lists(st.tuples(st.floats(0.1, 100.0), st.floats(1e-3, 50.0)), min_size=1, max_size=8),
    angle=st.floats(5.0, 85.0),
    symbol=st.sampled_from([ca.SX, ca.MX]),
)
def test_casadi_symbols_and_numpy_evaluate_the_same_expressions(targets, angle, symbol):
    """The NLP (casadi) and the checked numpy functions run the same code: they must give the same numbers."""
    shooter = ShooterParams(launch_angle_deg=angle)
    theta = math.radians(angle)
    d = np.array([t[0] for t in targets])
    m = np.array([t[1] for t in targets])
    y = d * math.tan(theta) - m  # every target below the launch line by m
    ds, ys, ms = symbol.sym("d"), symbol.sym("y"), symbol.sym("m")
    outs = [e(ds, ys, shooter) for e in _EXPRESSIONS]
    fn = ca.Function("f", [ds, ys, ms], [*outs, launch_speed_squared_expr(ds, ms, shooter)])
    got = [np.asarray(v).ravel() for v in fn.map(len(d))(d[None, :], y[None, :], m[None, :])]
    want = [e(d, y, shooter) for e in _EXPRESSIONS] + [launch_speed_squared_expr(d, m, shooter)]
    for g, w in zip(got, want, strict=True):
        np.testing.assert_allclose(g, w, rtol=1e-13, atol=1e-13)
    # ... and those numbers are eq. 9 and eq. 10 worked out independently
    np.testing.assert_allclose(want[0], m, rtol=1e-9, atol=1e-12)
    v0 = [hand_v0(di, yi, theta=theta) for di, yi in zip(d, y, strict=True)]
    np.testing.assert_allclose(want[1], v0, rtol=1e-9)
    # casadi's derivative of v0, which the NLP's gradients use, is the derivative of eq. 9
    dv = ca.Function("dv", [ds, ys], [ca.jacobian(launch_speed_expr(ds, ys, shooter), ds)])
    dt, v0 = d * math.tan(theta), np.array(v0)
    slope = np.asarray(dv.map(len(d))(d[None, :], y[None, :])).ravel()
    scale = v0 * (dt + 2.0 * np.abs(y)) / (2.0 * d * m)  # size of the terms that cancel near d*
    assert np.all(np.abs(slope - v0 * (dt - 2.0 * y) / (2.0 * d * (dt - y))) <= 1e-10 * scale)


# --- oracle: integrate the point-mass flight -----------------------------------------------------


def _fly(v0, theta, g, d):
    """Integrate x'' = 0, y'' = -g from the origin until x = d; return (t, y, vx, vy) there."""

    def rhs(_t, s):
        return [s[2], s[3], 0.0, -g]

    def reach(_t, s):
        return s[0] - d

    reach.terminal = True
    sol = solve_ivp(
        rhs,
        (0.0, 100.0),
        [0.0, 0.0, v0 * math.cos(theta), v0 * math.sin(theta)],
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
        events=reach,
    )
    _, y, vx, vy = sol.y_events[0][0]
    return sol.t_events[0][0], y, vx, vy


@pytest.mark.parametrize(("d", "y"), [(4.0, Y), (6.978, Y), (9.0, Y), (14.0, Y), (5.0, 0.5), (7.0, -1.0)])
def test_numerical_flight_passes_through_target(d, y):
    v0 = launch_speed_ft_s(d, y)
    t_hit, y_hit, vx, vy = _fly(v0, THETA, G, d)
    assert y_hit == pytest.approx(y, rel=1e-6, abs=1e-9)
    assert time_of_flight_s(d, y) == pytest.approx(t_hit, rel=1e-6)
    assert descent_angle_rad(d, y) == pytest.approx(math.atan2(-vy, vx), rel=1e-6, abs=1e-9)


def test_apex_against_dense_flight():
    v0 = launch_speed_ft_s(10.0)
    sol = solve_ivp(
        lambda _t, s: [s[2], s[3], 0.0, -G],
        (0.0, 2.0),
        [0.0, 0.0, v0 * math.cos(THETA), v0 * math.sin(THETA)],
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
        dense_output=True,
    )
    y_dense = sol.sol(np.linspace(0.0, 2.0, 200001))[1]
    assert apex_height_ft(10.0) == pytest.approx(float(np.max(y_dense)), rel=1e-8)


def test_descent_angle_sign():
    assert descent_angle_rad(12.0) > 0.0  # past the apex: descending
    assert descent_angle_rad(5.0) < 0.0  # before the apex: still rising
    assert descent_angle_rad(min_speed_distance_ft()) == pytest.approx(0.0, abs=1e-12)


# --- finite differences --------------------------------------------------------------------------


@pytest.mark.parametrize("d", [4.0, 6.0, 8.0, 12.0])
def test_sensitivity_matches_central_difference(d):
    h = 1e-5
    fd = (hand_v0(d + h) - hand_v0(d - h)) / (2 * h)
    assert launch_speed_sensitivity(d) == pytest.approx(fd, rel=1e-6, abs=1e-7)


@pytest.mark.parametrize("y", [1.0, Y, 6.0])
def test_min_speed_distance_is_the_minimum(y):
    d_star = min_speed_distance_ft(y)
    h = 1e-5
    assert (hand_v0(d_star + h, y) - hand_v0(d_star - h, y)) / (2 * h) == pytest.approx(0.0, abs=1e-6)
    grid = np.linspace(y / math.tan(THETA) + 1e-3, 30.0, 200001)
    v = np.sqrt(G * grid**2 / (2 * math.cos(THETA) ** 2 * (grid * math.tan(THETA) - y)))
    assert d_star == pytest.approx(grid[np.argmin(v)], abs=2 * (grid[1] - grid[0]))
    assert launch_speed_sensitivity(d_star, y) == pytest.approx(0.0, abs=1e-9)


# --- validity (eq. 10) ---------------------------------------------------------------------------


@given(d=st.floats(0.01, 100.0), y=st.floats(-20.0, 20.0), angle=st.floats(1.0, 89.0))
def test_feasible_iff_below_launch_line(d, y, angle):
    shooter = ShooterParams(launch_angle_deg=angle)
    below = d * math.tan(math.radians(angle)) > y
    sol = launch_solution(d, y, shooter=shooter)
    assert isinstance(sol, LaunchSolution)
    assert bool(sol.feasible) == below
    if below:
        assert math.isfinite(sol.speed_ft_s) and sol.speed_ft_s > 0.0
        v0 = launch_speed_ft_s(d, y, shooter=shooter)
        assert math.isfinite(v0) and v0 > 0.0
        assert math.isfinite(ticks_per_s_for_distance(d, y, shooter=shooter))
    else:
        assert math.isnan(sol.speed_ft_s)
        with pytest.raises(InfeasibleShotError):
            launch_speed_ft_s(d, y, shooter=shooter)


@given(d=st.lists(st.floats(0.1, 30.0), min_size=1, max_size=20))
def test_launch_solution_masks_only_infeasible(d):
    d = np.array(d)
    sol = launch_solution(d)
    np.testing.assert_array_equal(sol.feasible, d * math.tan(THETA) > Y)
    np.testing.assert_allclose(sol.margin_ft, d * math.tan(THETA) - Y, rtol=1e-12)
    assert np.all(np.isnan(sol.speed_ft_s[~sol.feasible]))
    np.testing.assert_allclose(
        sol.speed_ft_s[sol.feasible], [hand_v0(x) for x in d[sol.feasible]], rtol=1e-12
    )


def test_infeasible_error_says_by_how_much_and_where():
    # at 3 ft: 3 tan 48 - 3.875 = 3.33184 - 3.875 = -0.54316 ft
    with pytest.raises(InfeasibleShotError) as info:
        launch_speed_ft_s(np.array([8.0, 3.0, 10.0]))
    err = info.value
    assert err.reason == "not_below_launch_line"
    assert err.amount == pytest.approx(Y - 3.0 * math.tan(THETA), rel=1e-12)
    assert "distance_ft=3" in str(err) and "0.5432 ft" in str(err)
    with pytest.raises(InfeasibleShotError):
        ticks_per_s_for_distance(Y / math.tan(THETA))  # exactly on the line
    for fn in (time_of_flight_s, apex_height_ft, descent_angle_rad, launch_speed_sensitivity):
        with pytest.raises(InfeasibleShotError):
            fn(2.0)


# --- bad input -----------------------------------------------------------------------------------


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, 0.0, -3.0, np.array([8.0, math.nan])])
@pytest.mark.parametrize(
    "fn",
    [
        launch_speed_ft_s,
        ticks_per_s_for_distance,
        validity_margin_ft,
        launch_solution,
        time_of_flight_s,
        apex_height_ft,
        descent_angle_rad,
        launch_speed_sensitivity,
    ],
)
def test_bad_distance_names_distance(fn, bad):
    with pytest.raises(ParameterError, match="distance_ft"):
        fn(bad)


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_bad_height_names_height(bad):
    with pytest.raises(ParameterError, match="height_ft"):
        launch_speed_ft_s(8.0, bad)
    with pytest.raises(ParameterError, match="height_ft"):
        min_speed_distance_ft(bad)
    with pytest.raises(ParameterError, match="height_ft"):
        launch_speed_ft_s(np.ones(3) * 8.0, np.ones(2))  # does not broadcast


def test_min_speed_distance_needs_positive_height():
    with pytest.raises(ParameterError, match="height_ft"):
        min_speed_distance_ft(0.0)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -1.0])
@pytest.mark.parametrize("fn", [motor_rpm, flywheel_ticks_per_s])
def test_bad_launch_speed(fn, bad):
    with pytest.raises(ParameterError, match="launch_speed_ft_s"):
        fn(bad)


@pytest.mark.parametrize("angle", [0.0, 90.0, -10.0, 120.0, math.nan])
def test_launch_angle_outside_open_interval_is_rejected(angle):
    with pytest.raises(ParameterError, match="launch_angle_deg"):
        ShooterParams(launch_angle_deg=angle)


DISTANCE_FUNCTIONS = [
    launch_speed_ft_s,
    ticks_per_s_for_distance,
    validity_margin_ft,
    launch_solution,
    time_of_flight_s,
    apex_height_ft,
    descent_angle_rad,
    launch_speed_sensitivity,
]

# Issue 11: before, "10" gave 22.30 ft/s, [1, [2, 3]] crashed in the error formatter, 1e200 gave inf (and
# launch_solution an infinite speed with feasible=True), True was read as 1 ft.
NOT_A_DISTANCE = [
    ("numeric string", "10", "numeric"),
    ("bytes", b"10", "numeric"),
    ("bool", True, "bool"),
    ("bool array", np.array([True, True]), "bool"),
    ("complex", 10 + 0j, "complex"),
    ("ragged", [1, [2, 3]], "rectangular"),
    ("object", object(), "numeric"),
    ("above MAX_LENGTH_FT", 1e200, "<= 1e+06"),
    ("just above MAX_LENGTH_FT", MAX_LENGTH_FT * (1 + 1e-12), "<= 1e+06"),
    ("below MIN_DISTANCE_FT", 1e-7, ">= 1e-06"),
    ("subnormal", 5e-324, ">= 1e-06"),
]


@pytest.mark.parametrize(("case", "bad", "word"), NOT_A_DISTANCE, ids=[c[0] for c in NOT_A_DISTANCE])
@pytest.mark.parametrize("fn", DISTANCE_FUNCTIONS)
def test_what_is_not_a_distance_is_a_parameter_error(fn, case, bad, word):
    with pytest.raises(ParameterError, match="^distance_ft must be ") as info:
        fn(bad)
    assert word in str(info.value)


@pytest.mark.parametrize("bad", ["3", True, 1j, 2e6, -2e6])
def test_what_is_not_a_height_is_a_parameter_error(bad):
    with pytest.raises(ParameterError, match="^height_ft must be "):
        launch_speed_ft_s(10.0, bad)
    with pytest.raises(ParameterError, match="^height_ft must be "):
        launch_solution(10.0, bad)


@pytest.mark.parametrize("bad", ["10", True, [1, [2]], 1e300, 2e6])
@pytest.mark.parametrize("fn", [motor_rpm, flywheel_ticks_per_s])
def test_what_is_not_a_launch_speed_is_a_parameter_error(fn, bad):
    with pytest.raises(ParameterError, match="^launch_speed_ft_s must be "):
        fn(bad)


def test_min_speed_distance_height_is_bounded():
    with pytest.raises(ParameterError, match="^height_ft must be <= 1e\\+06"):
        min_speed_distance_ft(1e300)


@pytest.mark.parametrize("fn", DISTANCE_FUNCTIONS)
def test_integers_of_every_kind_are_distances(fn):
    def values(x):
        return x.speed_ft_s if isinstance(x, LaunchSolution) else x

    want = values(fn(np.array([8.0, 12.0])))
    for d in ([8, 12], np.array([8, 12], dtype=np.int64), np.array([8, 12], dtype=np.uint16)):
        np.testing.assert_array_equal(values(fn(d)), want)
    assert values(fn(8)) == values(fn(8.0)) == values(fn(np.int32(8)))


def test_the_valid_range_ends_are_accepted_and_finite():
    far = launch_solution(MAX_LENGTH_FT)
    assert bool(far.feasible) and math.isfinite(float(far.speed_ft_s))
    assert math.isfinite(launch_speed_ft_s(MIN_DISTANCE_FT, -1.0))
    assert math.isfinite(time_of_flight_s(MIN_DISTANCE_FT, -1.0))
    assert math.isfinite(motor_rpm(MAX_SPEED_FT_S))


# A shooter's derived constants out of [1e-100, 1e100]: before, inf, 0 or ZeroDivisionError downstream.
BAD_SHOOTERS = [
    ({"gravity_ft_per_s2": 1e308}, "a = g / (2 cos^2(theta))", "gravity_ft_per_s2=1e+308"),
    ({"launch_angle_deg": 1e-300}, "tan(theta)", "launch_angle_deg=1e-300"),
    ({"wheel_diameter_ft": 1e308}, "K = k_magic", "wheel_diameter_ft=1e+308"),
    ({"gearing_constant": 1e308}, "K = k_magic", "gearing_constant=1e+308"),
    ({"max_flywheel_ticks_per_s": 1e308}, "the usable maximum", "max_flywheel_ticks_per_s=1e+308"),
    ({"min_flywheel_ticks_per_s": 1e-300}, "the minimum", "min_flywheel_ticks_per_s=1e-300"),
]


@pytest.mark.parametrize(("fields", "what", "given"), BAD_SHOOTERS)
@pytest.mark.parametrize("fn", [launch_speed_ft_s, motor_rpm, launch_solution, min_speed_distance_ft])
def test_a_shooter_the_model_cannot_evaluate_is_named(fn, fields, what, given):
    with pytest.raises(ParameterError) as info:
        fn(8.0, shooter=ShooterParams(**fields))
    assert str(info.value).startswith(f"shooter gives {what}") and given in str(info.value)


def test_a_result_that_overflows_is_an_error_naming_the_input():
    # K = k_magic k_emp T_rev / (60 pi d_wheel) = 2.5 is in range, but rpm per ft/s = 60 K / T_rev = 1.2e303
    shooter = ShooterParams(gearing_constant=1e303, counts_per_motor_rev=1e-301)
    assert math.isfinite(motor_rpm(1.0, shooter=shooter))
    with pytest.raises(ParameterError, match="^the motor rpm is not finite at launch_speed_ft_s=1e\\+06"):
        motor_rpm(np.array([1.0, 1e6]), shooter=shooter)


def test_shooter_must_be_shooter_params():
    with pytest.raises(ParameterError, match="shooter"):
        launch_speed_ft_s(8.0, shooter={"launch_angle_deg": 48.0})


def test_target_exactly_on_the_launch_line_is_infeasible():
    # eq. 10 is strict: d tan(theta) - y = 0 has no finite v0 (eq. 9 divides by the margin)
    d = 5.0
    y = d * math.tan(math.radians(48.0))
    sol = launch_solution(d, y)
    assert float(sol.margin_ft) == 0.0
    assert not bool(sol.feasible)
    assert math.isnan(float(sol.speed_ft_s))
    with pytest.raises(InfeasibleShotError):
        launch_speed_ft_s(d, y)


def test_casadi_expressions_equal_the_ballistics_functions():
    d, y = ca.SX.sym("d"), ca.SX.sym("y")
    v0 = ca.Function("v0", [d, y], [launch_speed_expr(d, y, ShooterParams())])
    ticks = ca.Function("t", [d, y], [ticks_expr(d, y, ShooterParams())])
    dv = ca.Function("dv", [d, y], [ca.gradient(launch_speed_expr(d, y, ShooterParams()), d)])
    dist = np.linspace(3.6, 16.0, 50)
    for height in (3.875, 2.0):  # the tuned target height (§1.4) and another
        np.testing.assert_allclose(
            np.asarray(v0(dist, height)).ravel(), launch_speed_ft_s(dist, height), rtol=1e-13
        )
        np.testing.assert_allclose(
            np.asarray(ticks(dist, height)).ravel(), ticks_per_s_for_distance(dist, height), rtol=1e-13
        )
        np.testing.assert_allclose(
            np.asarray(dv(dist, height)).ravel(), launch_speed_sensitivity(dist, height), rtol=1e-10
        )


def test_a_list_of_targets_is_solved_elementwise_nan_exactly_where_infeasible():
    # a Python list works like an array: each target as if alone; NaN only where `feasible` is False
    distances = [2.0, 8.0, 3.0, 12.0]
    sol = launch_solution(distances)
    np.testing.assert_array_equal(sol.feasible, [False, True, False, True])
    np.testing.assert_array_equal(np.isnan(sol.speed_ft_s), ~sol.feasible)
    for d, speed, margin in zip(distances, sol.speed_ft_s, sol.margin_ft, strict=True):
        assert margin == pytest.approx(validity_margin_ft(d), rel=1e-15)
        if d > 3.5:
            assert speed == pytest.approx(launch_speed_ft_s(d), rel=1e-15)
    with pytest.raises(InfeasibleShotError, match=r"distance_ft=2, .*\(2 of 4 targets\)"):
        launch_speed_ft_s(distances)  # the raising form names the worst target
    with pytest.raises(ParameterError, match="^distance_ft must be > 0 everywhere, got -1"):
        launch_solution([8.0, -1.0])  # a distance outside the domain is an error, never a NaN
