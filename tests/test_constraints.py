"""Constraint rows against independent computations (finite differences along a timed path)."""

import math

import numpy as np
import pytest
from toppra.constraint import LinearConstraint

from basebot_plan.errors import ParameterError
from basebot_plan.motion.constraints import (
    AngularAccel,
    AngularSpeed,
    LateralAccel,
    SpeedCap,
    TangentialAccel,
    TractionAccel,
    WheelAccel,
    WheelSpeed,
    WheelVoltage,
    default_constraints,
    to_toppra,
    worst_ratio,
)
from basebot_plan.motion.paths import Face, make_path
from basebot_plan.params import DriveModel, FeedforwardParams, MotionLimits, RobotParams
from basebot_plan.robot.feedforward import MotorFeedforward
from basebot_plan.robot.kinematics import MecanumKinematics

KIN = MecanumKinematics.from_drive(DriveModel())
PATH = make_path(np.array([[-40.0, -40.0, 0.0], [0.0, 0.0, 1.0], [40.0, -30.0, -0.5]]))


def _state(s0: float, sd0: float, sdd: float, t: np.ndarray):
    """s(t) = s0 + sd0 t + sdd t^2 / 2: the path state, and pose / velocity by the chain rule."""
    s = s0 + sd0 * t + 0.5 * sdd * t**2
    sd = sd0 + sdd * t
    q, dq, _ = PATH.derivatives(s)
    return q, dq * sd[:, None]


def _wheels(q, v):
    c, s = np.cos(q[:, 2]), np.sin(q[:, 2])
    return KIN.inverse(np.column_stack([c * v[:, 0] + s * v[:, 1], -s * v[:, 0] + c * v[:, 1], v[:, 2]]))


@pytest.mark.parametrize("s0", [5.0, 40.0, 70.0])
def test_rows_equal_the_limited_quantity(s0):
    sd0, sdd, h = 30.0, 12.0, 1e-5
    jet = PATH.jet(np.array([s0]))
    u, x = np.array([sdd]), np.array([sd0**2])
    t = np.array([-h, 0.0, h])
    q, v = _state(s0, sd0, sdd, t)

    wheel = WheelSpeed(50.0, KIN).rows(jet)
    np.testing.assert_allclose(wheel.b[0] * x[0], _wheels(q, v)[1] ** 2, rtol=1e-9)

    tangential = TangentialAccel(-30.0, 50.0).rows(jet)
    speed = np.hypot(v[:, 0], v[:, 1])
    value = tangential.a[0, 0] * u[0] + tangential.b[0, 0] * x[0]
    assert value == pytest.approx((speed[2] - speed[0]) / (2 * h), rel=1e-5)
    angular = AngularAccel(math.pi).rows(jet)
    value = angular.a[0, 0] * u[0] + angular.b[0, 0] * x[0]
    assert value == pytest.approx((v[2, 2] - v[0, 2]) / (2 * h), rel=1e-5, abs=1e-7)
    assert AngularSpeed(math.pi).rows(jet).b[0, 0] * x[0] == pytest.approx(v[1, 2] ** 2)

    wheel_accel = WheelAccel(40.0, KIN).rows(jet)
    fd = (_wheels(q, v)[2] - _wheels(q, v)[0]) / (2 * h)
    np.testing.assert_allclose(wheel_accel.a[0] * u[0] + wheel_accel.b[0] * x[0], fd, rtol=1e-5, atol=1e-6)


def test_lateral_accel_is_v_squared_times_menger_curvature():
    for s_mid in (20.0, 50.0, 80.0):
        h = 0.01
        a, b, c = PATH.eval(np.array([s_mid - h, s_mid, s_mid + h]))[:, :2]
        # curvature of the circle through three nearby points: 4 * area / (|ab| |bc| |ca|)
        area = 0.5 * abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
        kappa = 4 * area / (np.linalg.norm(b - a) * np.linalg.norm(c - b) * np.linalg.norm(c - a))
        rows = LateralAccel(20.0).rows(PATH.jet(np.array([s_mid])))
        assert rows.b[0, 0] * 25.0**2 == pytest.approx(kappa * 25.0**2, rel=1e-3)


def test_speed_cap_applies_only_on_its_stretch():
    rows = SpeedCap(10.0, 20.0, 5.0).rows(PATH.jet(np.array([5.0, 15.0, 25.0])))
    np.testing.assert_allclose(rows.b[:, 0], [0.0, 1.0, 0.0], atol=1e-3)
    assert rows.hi[0] == 25.0


def test_worst_ratio_is_one_exactly_at_each_limit():
    s = np.array([40.0])
    jet = PATH.jet(s)
    wheel = WheelSpeed(50.0, KIN)
    x_max = 50.0**2 / np.max(wheel.rows(jet).b)
    assert worst_ratio([wheel], jet, np.zeros(1), np.array([x_max]))[0] == pytest.approx(1.0)
    tangential = TangentialAccel(-30.0, 50.0)
    rows = tangential.rows(jet)
    u_min = -30.0 / rows.a[0, 0]  # at x = 0
    assert worst_ratio([tangential], jet, np.array([u_min]), np.zeros(1))[0] == pytest.approx(1.0)


def test_to_toppra_gives_xbound_or_canonical_rows():
    grid = np.linspace(0.0, PATH.length_in, 11)
    jet = PATH.jet(grid)
    wheel = to_toppra(WheelSpeed(50.0, KIN), jet)
    assert isinstance(wheel, LinearConstraint)
    *_, xbound = wheel.compute_constraint_params(None, grid)
    np.testing.assert_allclose(xbound[:, 1], 2500.0 / np.max(WheelSpeed(50.0, KIN).rows(jet).b, axis=1))
    a, b, c, f, g, _, _ = to_toppra(AngularAccel(math.pi), jet).compute_constraint_params(None, grid)
    assert a.shape == (11, 2) and f.shape == (4, 2) and np.allclose(g, math.pi)
    with pytest.raises(ParameterError):
        wheel.compute_constraint_params(None, grid[:-1])


def test_defaults_come_from_motion_limits_and_bad_values_are_rejected():
    limits = MotionLimits(
        max_wheel_speed_in_per_s=40.0,
        min_accel_in_per_s2=-20.0,
        feedforward_power_margin=0.1,
        traction_coefficient=0.5,
    )
    robot = RobotParams(limits=limits, feedforward=FeedforwardParams(nominal_battery_volts=11.0))
    wheel, tangential, angular, alpha, voltage, traction = default_constraints(robot)
    assert wheel.max_speed_in_per_s == 40.0 and tangential.min_accel_in_per_s2 == -20.0
    assert tangential.max_accel_in_per_s2 == 50.0 and angular.max_speed_rad_per_s == math.pi
    assert alpha.max_accel_rad_per_s2 == math.pi
    assert isinstance(voltage, WheelVoltage) and voltage.max_power == pytest.approx(0.9)
    assert voltage.max_volts == pytest.approx(0.9 * 11.0) and voltage.max_wheel_speed_in_per_s == 40.0
    assert voltage.feedforward == MotorFeedforward.from_params(robot)
    assert isinstance(traction, TractionAccel)
    assert traction.max_accel_in_per_s2 == pytest.approx(0.5 * 32.2 * 12.0)  # mu g in in/s^2
    with pytest.raises(ParameterError, match="robot"):
        default_constraints("x")
    with pytest.raises(ParameterError, match="min_accel_in_per_s2"):
        TangentialAccel(10.0, 50.0)
    with pytest.raises(ParameterError, match="min_accel_in_per_s2"):
        TangentialAccel(None, None)
    with pytest.raises(ParameterError, match="s_end_in"):
        SpeedCap(10.0, 5.0, 20.0)
    with pytest.raises(ParameterError, match="max_speed_in_per_s"):
        WheelSpeed(0.0, KIN)
    assert make_path(np.array([[0.0, 0.0, 0.0], [30.0, 0.0, 0.0]]), heading=Face((0.0, 30.0)))


def test_tangential_row_on_a_path_not_parameterised_by_arc_length():
    # p(s) = (s^2 / 2, 0) at s = 2: |p_dot| = s s_dot, so d|p_dot|/dt = s_dot^2 + s s_ddot = x + 2 u
    from basebot_plan.motion.paths import PathJet

    jet = PathJet(
        s=np.array([2.0]),
        q=np.array([[2.0, 0.0, 0.0]]),
        dq=np.array([[2.0, 0.0, 0.0]]),
        ddq=np.array([[1.0, 0.0, 0.0]]),
    )
    rows = TangentialAccel(-30.0, 50.0).rows(jet)
    assert rows.a[0, 0] == pytest.approx(2.0) and rows.b[0, 0] == pytest.approx(1.0)


def test_speed_ratios_are_linear_in_speed():
    s = np.array([40.0])
    jet = PATH.jet(s)
    wheel, angular = WheelSpeed(50.0, KIN), AngularSpeed(math.pi)
    x_wheel = 50.0**2 / np.max(wheel.rows(jet).b)
    # half the limiting path speed (a quarter of x) is half the wheel-speed limit
    assert worst_ratio([wheel], jet, np.zeros(1), np.array([x_wheel / 4]))[0] == pytest.approx(0.5)
    heading_rate = PATH.jet(s).dq[0, 2]
    assert abs(heading_rate) > 1e-3
    x_omega = (math.pi / heading_rate) ** 2  # |heading' s_dot| = pi
    assert worst_ratio([angular], jet, np.zeros(1), np.array([x_omega]))[0] == pytest.approx(1.0)
    assert worst_ratio([angular], jet, np.zeros(1), np.array([x_omega / 4]))[0] == pytest.approx(0.5)


# --- wheel voltage and traction -----------------------------------------------------------------

ROBOT = RobotParams()
FEEDFORWARD = MotorFeedforward.from_params(ROBOT)


def _finite_difference_state(s0: float, sd0: float, sdd: float, h: float = 1e-5):
    """Wheel speeds and accelerations (4,) and the field acceleration (2,) at s0 moving at (sd0, sdd),
    from positions alone (central differences of the path sampled along s(t))."""
    t = np.array([-h, 0.0, h])
    q, v = _state(s0, sd0, sdd, t)
    wheels = _wheels(q, v)
    xy = PATH.eval(s0 + sd0 * t + 0.5 * sdd * t**2)[:, :2]
    return wheels[1], (wheels[2] - wheels[0]) / (2 * h), (xy[2] - 2 * xy[1] + xy[0]) / h**2


def _true_volts(wheel_v, wheel_a):
    return np.asarray(FEEDFORWARD.volts(wheel_v, wheel_a))


@pytest.mark.parametrize("s0", [5.0, 40.0, 70.0])
def test_wheel_voltage_rows_bound_the_true_voltage_and_are_exact_at_the_reference(s0):
    jet = PATH.jet(np.array([s0]))
    v_max = ROBOT.limits.max_wheel_speed_in_per_s
    x_max = v_max**2 / np.max(WheelSpeed(v_max, KIN).rows(jet).b)  # the wheel-speed bound
    rng = np.random.default_rng(int(s0))
    for x_ref in (0.3 * x_max, 0.8 * x_max, x_max):
        constraint = WheelVoltage.from_robot(ROBOT).linearised_at(
            np.array([0.0, 200.0]), np.array([x_ref, x_ref])
        )
        for x, u in [
            (x_ref, 10.0),
            *zip(rng.uniform(0.0, x_max, 20), rng.uniform(-300.0, 300.0, 20), strict=True),
        ]:
            wheel_v, wheel_a, _ = _finite_difference_state(s0, math.sqrt(x), u)
            sigma = np.sign(wheel_v)
            values = constraint.rows(jet).values(np.array([u]), np.array([x]))[0]
            true = sigma * _true_volts(wheel_v, wheel_a)  # volts along the motion
            # motoring row >= the true voltage along the motion, braking row <= it without kS
            assert np.all(values[:4] >= true - 1e-6)
            assert np.all(values[4:] <= true - sigma**2 * FEEDFORWARD.ks_volts + 1e-6)
            if x == x_ref:  # the tangent touches: exact at the reference speed
                np.testing.assert_allclose(values[:4], true, atol=1e-5)


def test_wheel_voltage_default_reference_is_the_wheel_speed_bound_and_stops_at_rest():
    s = np.array([40.0])
    jet = PATH.jet(s)
    v_max = ROBOT.limits.max_wheel_speed_in_per_s
    x_max = v_max**2 / np.max(WheelSpeed(v_max, KIN).rows(jet).b)
    default, drawn = (
        WheelVoltage.from_robot(ROBOT),
        WheelVoltage.from_robot(ROBOT).linearised_at(np.array([0.0, 200.0]), np.array([x_max, x_max])),
    )
    u, x = np.array([12.0]), np.array([0.4 * x_max])
    np.testing.assert_allclose(default.rows(jet).values(u, x), drawn.rows(jet).values(u, x))
    # at rest only kA' a counts on the braking side (sign(0) = 0), and kS on the motoring side
    rows = default.rows(jet)
    wheel_a = rows.a[0, :4] * 20.0  # sigma kA' c u at x = 0
    np.testing.assert_allclose(rows.values(np.array([20.0]), np.zeros(1))[0, 4:], wheel_a)
    assert np.all(rows.c[0, :4] > FEEDFORWARD.ks_volts)


def test_wheel_voltage_linearisation_error_is_zero_at_the_reference_and_counts_binding_rows_only():
    s = np.linspace(10.0, 70.0, 7)
    jet = PATH.jet(s)
    x_ref = np.full(s.size, 400.0)  # s_dot = 20: every wheel between 0.5 and 50 in/s, so no clipping
    constraint = WheelVoltage.from_robot(ROBOT).linearised_at(s, x_ref)
    u = np.full(s.size, 600.0)  # far more than the motors give: every motoring row binds
    assert np.max(constraint.linearisation_error(jet, u, x_ref)) == pytest.approx(0.0, abs=1e-12)
    below = constraint.linearisation_error(jet, u, 0.25 * x_ref)  # half the reference speed
    kv = FEEDFORWARD.kv_volts_per_in_per_s
    c = np.abs(WheelAccel(1.0, KIN).rows(jet).a)
    expected = kv * (c * 20.0 - c * 10.0) ** 2 / (2 * c * 20.0) / constraint.max_volts
    np.testing.assert_allclose(below, np.max(expected, axis=1), rtol=1e-9)
    assert np.all(constraint.linearisation_error(jet, np.zeros(s.size), 0.25 * x_ref) == 0.0)  # nothing binds


def test_wheel_voltage_rejects_bad_values():
    ff = FEEDFORWARD
    with pytest.raises(ParameterError, match="max_power"):
        WheelVoltage(ff, 12.0, 1.5, 50.0, KIN)
    with pytest.raises(ParameterError, match="feedforward"):
        WheelVoltage("ff", 12.0, 0.9, 50.0, KIN)
    with pytest.raises(ParameterError, match="reference_s_in"):
        WheelVoltage(ff, 12.0, 0.9, 50.0, KIN, reference_s_in=np.array([0.0, 1.0]))
    with pytest.raises(ParameterError, match="increase"):
        WheelVoltage(ff, 12.0, 0.9, 50.0, KIN, np.array([1.0, 0.0]), np.array([1.0, 1.0]))


@pytest.mark.parametrize("sides", [4, 8, 16])
def test_traction_polygon_is_inside_the_circle_and_close_to_it(sides):
    radius = 270.0
    constraint = TractionAccel(radius, sides)
    slack = math.cos(math.pi / (2 * sides))
    rng = np.random.default_rng(sides)
    for s0, u, x in zip(
        rng.uniform(5.0, 80.0, 30), rng.uniform(-200, 200, 30), rng.uniform(0, 900, 30), strict=True
    ):
        _, _, acc = _finite_difference_state(s0, math.sqrt(x), u)
        jet = PATH.jet(np.array([s0]))
        polygon = worst_ratio([constraint], jet, np.array([u]), np.array([x]))[0]
        # inner approximation: never below the true |a| / R, at most 1 / cos(pi / 2N) above it
        assert polygon >= np.hypot(*acc) / radius * (1 - 1e-4)
        assert polygon <= np.hypot(*acc) / radius / slack * (1 + 1e-4)
    # exact for purely tangential acceleration: at rest, u = R / |p'| is |a| = R
    jet = PATH.jet(np.array([40.0]))
    speed = np.hypot(*jet.dq[0, :2])
    assert worst_ratio([constraint], jet, np.array([radius / speed]), np.zeros(1))[0] == pytest.approx(1.0)
    assert worst_ratio([constraint], jet, np.array([-radius / speed]), np.zeros(1))[0] == pytest.approx(1.0)
    with pytest.raises(ParameterError, match="sides"):
        TractionAccel(radius, 1)


def test_canonical_rows_keep_only_finite_bounds_and_carry_the_constant_term():
    grid = np.linspace(0.0, PATH.length_in, 11)
    jet = PATH.jet(grid)
    constraint = WheelVoltage.from_robot(ROBOT)
    rows = constraint.rows(jet)
    a, b, c, f, g, _, _ = to_toppra(constraint, jet).compute_constraint_params(None, grid)
    assert f.shape == (16, 16) and np.all(np.isfinite(g))  # 8 one-sided rows, at both ends of each stage
    np.testing.assert_allclose(c[:, :8], rows.c)
    np.testing.assert_allclose(g[:8], np.concatenate([rows.hi[:4], -rows.lo[4:]]))
    *_, f_t, g_t, _, _ = to_toppra(TractionAccel(270.0), jet).compute_constraint_params(None, grid)
    assert f_t.shape == (16, 16) and np.allclose(g_t, 270.0 * math.cos(math.pi / 16))


def test_row_ratios_are_value_over_the_bound_on_its_side():
    # the definition written out element by element: value / hi where value >= 0, value / lo below,
    # 0 for an infinite or zero bound and for NaN; the square root for speed rows
    from basebot_plan.motion.constraints import LinearRows

    rng = np.random.default_rng(7)
    m = 50
    a, b, c = rng.normal(size=(m, 4)), rng.normal(size=(m, 4)), rng.normal(size=(m, 4))
    a[3, 1] = np.nan
    lo, hi = np.array([-2.0, -np.inf, 0.0, -1.0]), np.array([3.0, 1.5, np.inf, 0.0])
    u, x = rng.normal(size=m), rng.uniform(0.0, 2.0, m)
    for squared in (False, True):
        rows = LinearRows(a, b, lo, hi, False, squared, c=c)
        expected = np.zeros(m)
        for i in range(m):
            for j in range(4):
                value = a[i, j] * u[i] + b[i, j] * x[i] + c[i, j]
                bound = hi[j] if value >= 0.0 else lo[j]
                ratio = value / bound if np.isfinite(bound) and bound != 0.0 and np.isfinite(value) else 0.0
                expected[i] = max(expected[i], math.sqrt(max(ratio, 0.0)) if squared else ratio)
        np.testing.assert_allclose(rows.ratios(u, x), expected, rtol=1e-12, atol=0.0)


def test_merged_toppra_rows_are_the_rows_of_each_constraint():
    from basebot_plan.motion.constraints import to_toppra_merged

    grid = np.linspace(0.0, PATH.length_in, 11)
    jet = PATH.jet(grid)
    constraints = default_constraints()
    rows = [c.rows(jet) for c in constraints]
    merged = to_toppra_merged(constraints, jet, rows)
    assert len(merged) == 3  # the x-bounds, the collocated tangential row, the interpolated rest
    x_bound = merged[0].compute_constraint_params(None, grid)[-1]
    expected = np.min([r.x_upper_bound() for r in rows if r.x_only], axis=0)
    np.testing.assert_array_equal(x_bound[:, 1], expected)
    a, _, _, f, g, _, _ = merged[2].compute_constraint_params(None, grid)
    singles = [
        to_toppra(c, jet).compute_constraint_params(None, grid)
        for c, r in zip(constraints, rows, strict=True)
        if r.interpolate and not r.x_only
    ]
    assert a.shape[1] == sum(s[0].shape[1] for s in singles) and f.shape[0] == sum(
        s[3].shape[0] for s in singles
    )
    assert sorted(g.tolist()) == sorted(np.concatenate([s[4] for s in singles]).tolist())
