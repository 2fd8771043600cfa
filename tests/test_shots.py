"""Shot feasibility, distance interval, scoring window and maps (basebot_plan.shots.feasibility).

Oracles: the ballistics module for the casadi expressions, dense scans for the exact interval and the
scoring windows (eq. 5 evaluated directly), the reference's numbers worked by hand.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from basebot_plan import cli
from basebot_plan.errors import InfeasibleShotError, ParameterError
from basebot_plan.field import load_field
from basebot_plan.footprint import KeepOutCircle
from basebot_plan.params import RobotParams, ShooterParams
from basebot_plan.robot.ballistics import ticks_per_s_for_distance
from basebot_plan.shots.feasibility import (
    MAX_GRID_CELLS,
    feasibility_map,
    feasible_distance_interval,
    shot_feasibility,
)
from basebot_plan.shots.scoring import range_tolerance, scoring_window

FIELD = load_field()
RED = FIELD.goal("red")
ROBOT = RobotParams()
S = ROBOT.shooter
T = math.tan(math.radians(48.0))
Y = 3.875


def _height_at(x_ft, ticks, shooter=S):
    """Eq. 5 written out: y = x tan(theta) - g x^2 / (2 v^2 cos^2(theta)), v from ticks (eq. 13-15)."""
    k = 120.0 * 1.2 * 35.0 / (60.0 * math.pi * 0.315)
    v = ticks / k
    return x_ft * T - 32.2 * x_ft**2 / (2.0 * v * v * math.cos(math.radians(48.0)) ** 2)


@pytest.mark.parametrize(
    ("shooter", "margin"),
    [
        (ShooterParams(), 0.25),
        (ShooterParams(), 1.0),
        (ShooterParams(max_flywheel_ticks_per_s=2000.0), 0.0),
        (ShooterParams(min_flywheel_ticks_per_s=1900.0), 0.25),
    ],
)
def test_exact_interval_matches_a_dense_scan(shooter, margin):
    iv = feasible_distance_interval(shooter=shooter, margin_ft=margin)
    d = np.linspace(3.0, 40.0, 740_001)  # 50 micro-ft steps
    m = d * T - Y
    ok = m >= margin
    ticks = np.full_like(d, np.inf)
    ticks[m > 0] = ticks_per_s_for_distance(d[m > 0], shooter=shooter)
    ok &= (ticks <= shooter.usable_max_flywheel_ticks_per_s) & (ticks >= shooter.min_flywheel_ticks_per_s)
    step = d[1] - d[0]
    assert iv.d_lo_ft == pytest.approx(d[ok][0], abs=step)
    assert iv.d_hi_ft == pytest.approx(d[ok][-1], abs=step)
    assert iv.min_speed_distance_ft == pytest.approx(2 * Y / T)  # about 6.98 ft
    assert np.array_equal(iv.contains(d[::50]), ok[::50]) or np.sum(iv.contains(d) != ok) <= 4
    if shooter.min_flywheel_ticks_per_s > 0:
        gap = d[(~ok) & (d > iv.d_lo_ft) & (d < iv.d_hi_ft)]
        assert iv.excluded_ft == pytest.approx((gap[0], gap[-1]), abs=2 * step)


@settings(deadline=None)
@given(height=st.floats(0.5, 8.0), max_ticks=st.floats(1500.0, 6000.0))
def test_interval_ends_are_where_the_fastest_ball_passes_the_target(height, max_ticks):
    """The closed-form inverse of eq. 9 (distance from speed): at d_lo and d_hi, a ball launched at the
    usable maximum passes exactly through the target (eq. 5 written out)."""
    shooter = ShooterParams(max_flywheel_ticks_per_s=max_ticks)
    usable = 0.95 * max_ticks
    try:
        iv = feasible_distance_interval(height, shooter=shooter, margin_ft=0.0)
    except InfeasibleShotError:
        # even the apex of the fastest ball, tan^2(theta) V^2 / (4 a) (eq. 5), is below the target
        v = usable / (120.0 * 1.2 * 35.0 / (60.0 * math.pi * 0.315))
        a = 32.2 / (2.0 * math.cos(math.radians(48.0)) ** 2)
        assert T * T * v * v / (4.0 * a) < height * (1.0 + 1e-12)
        return
    assert iv.lo_limit == "flywheel_max"  # with no margin, the launch line y / tan(theta) is never binding
    for d in (iv.d_lo_ft, iv.d_hi_ft):
        assert _height_at(d, usable) == pytest.approx(height, abs=1e-9)
    assert iv.d_lo_ft <= 2.0 * height / T <= iv.d_hi_ft


def test_interval_infeasible_when_the_flywheel_is_too_slow():
    with pytest.raises(InfeasibleShotError) as info:
        feasible_distance_interval(shooter=ShooterParams(max_flywheel_ticks_per_s=1800.0))
    assert info.value.reason == "flywheel_above_max"


def test_scoring_window_edges_pass_the_tolerance_heights():
    d = np.array([4.5, 7.0, 10.0, 14.0])
    win = scoring_window(d, goal=RED)
    tol = 4.0 / 12.0  # the field file's height_tolerance_in
    np.testing.assert_allclose(_height_at(d, win.ticks_lo_per_s), Y - tol, atol=1e-9)
    np.testing.assert_allclose(_height_at(d, win.ticks_hi_per_s), Y + tol, atol=1e-9)
    np.testing.assert_allclose(_height_at(d, win.ticks_per_s), Y, atol=1e-9)


def test_range_tolerance_edges_and_branch():
    d = np.array([4.5, 7.0, 10.0, 14.0])
    rt = range_tolerance(d, goal=RED)
    tol = 4.0 / 12.0
    for lo, hi, dist, tk in zip(rt.d_lo_ft, rt.d_hi_ft, d, rt.ticks_per_s, strict=True):
        x = np.linspace(0.01, 30.0, 300_001)
        band = np.abs(_height_at(x, tk) - Y) <= tol
        # The connected piece of the band that holds the planned distance.
        i = np.searchsorted(x, dist)
        j0, j1 = i, i
        while j0 > 0 and band[j0 - 1]:
            j0 -= 1
        while j1 < len(x) - 1 and band[j1 + 1]:
            j1 += 1
        assert lo == pytest.approx(x[j0], abs=2e-4) and hi == pytest.approx(x[j1], abs=2e-4)


def test_shot_feasibility_reports_every_failure_with_amounts():
    # 3.85 ft from the aim point, along the diagonal: above the margin (d > (3.875 + 0.25) / tan 48
    # = 3.71 ft) but closer than the flywheel's 4.02 ft; just outside the near zone (y > -x).
    r_in = 3.85 * 12.0
    x, y = -62.9 + r_in / math.sqrt(2), 63.3 - r_in / math.sqrt(2)
    assert y > -x
    res = shot_feasibility(np.array([x, y, 0.0]), keep_out=[(x + 5.0, y - 6.0, 2.0)], zone_rule="center")
    reasons = {f.reason for f in res.failures}
    ticks = ticks_per_s_for_distance(3.85)
    assert {"flywheel_above_max", "outside_launch_zone", "heading_off_goal", "in_keep_out"} == reasons
    amounts = {f.reason: f.amount for f in res.failures}
    assert amounts["flywheel_above_max"] == pytest.approx(ticks - 2800.0 * 0.95)
    bearing = math.atan2(63.3 - y, -62.9 - x)  # 135 deg
    # the opening's tolerance at 3.85 ft: the artifact's centre may pass (2/3 * 26.5 - 5) / 2 = 6.33 in
    # to either side of the aim point (the triangle's width at its centre, less the 5 in artifact)
    tolerance = math.atan(((2.0 / 3.0) * 26.5 - 5.0) / 2.0 / r_in)
    assert amounts["heading_off_goal"] == pytest.approx(abs(bearing) - tolerance)
    # The circle's centre is 5 in ahead and 6 in to the right of the centre, inside the 18 in square:
    # it reaches its radius plus the distance to the nearest side, 2 + (9 - 6) = 5 in.
    assert amounts["in_keep_out"] == pytest.approx(2.0 + (9.0 - 6.0))
    assert amounts["outside_launch_zone"] == pytest.approx((y + x) / math.sqrt(2))
    # Too close: below the launch line with the margin.
    close = np.array([-62.9 + 40.0, 63.3 - 0.0, math.pi])
    res = shot_feasibility(close, margin_ft=0.5)
    low = {f.reason: f.amount for f in res.failures}
    assert low["not_below_launch_line"] == pytest.approx(0.5 - (40.0 / 12.0 * T - Y))
    with pytest.raises(InfeasibleShotError):
        res.raise_if_infeasible()
    good = shot_feasibility(np.array([-20.0, 0.0, math.atan2(63.3, -42.9)]))
    assert good.feasible and good.zones == ("near",)


def test_footprint_rule_accepts_a_centre_just_outside_the_zone():
    pose = np.array([5.0, 0.0, math.atan2(63.3, -67.9)])
    assert not shot_feasibility(pose, zone_rule="center").feasible
    assert shot_feasibility(pose, zone_rule="footprint").feasible
    assert shot_feasibility(pose).feasible  # the field file's launch rule: footprint


def test_feasibility_map_agrees_with_shot_feasibility():
    fmap = feasibility_map(FIELD, RED, ROBOT, nx=60, ny=50)
    rng = np.random.default_rng(3)
    for _ in range(150):
        i, j = rng.integers(60), rng.integers(50)
        x, y = fmap.x_in[i], fmap.y_in[j]
        pose = np.array([x, y, math.atan2(63.3 - y, -62.9 - x)])
        assert fmap.feasible[j, i] == shot_feasibility(pose).feasible


def test_cli_writes_the_map(tmp_path, capsys):
    out = tmp_path / "map.png"
    assert cli.main(["feasibility", "--alliance", "blue", "-o", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "blue goal" in capsys.readouterr().out
    assert not list(tmp_path.glob(".map.png.*"))  # no temp file left behind


def _k_ticks_per_ft_s(shooter=S):
    """K of eq. 13-15 by hand: k_magic k_emp C_motor G_r / (60 pi d_wheel)."""
    return shooter.gearing_constant * shooter.empirical_factor * 28 * 1.25 / (60.0 * math.pi * 0.315)


def _hand_ticks(d_ft, shooter=S):
    c = math.cos(math.radians(48.0))
    return _k_ticks_per_ft_s(shooter) * math.sqrt(32.2 * d_ft**2 / (2 * c * c * (d_ft * T - Y)))


def _facing_pose(d_ft, extra_heading=0.0):
    """A pose d_ft from the red aim point (-62.9, 63.3) along the diagonal, facing it (+ extra_heading)."""
    r = d_ft * 12.0 / math.sqrt(2)
    return np.array([-62.9 + r, 63.3 - r, math.radians(135.0) + extra_heading])


def test_margin_between_zero_and_the_required_margin_fails():
    # 3.6 ft: d tan(48) - y = 0.123 ft > 0 but below the default 0.25 ft
    res = shot_feasibility(_facing_pose(3.6))
    amounts = {f.reason: f.amount for f in res.failures}
    assert amounts["not_below_launch_line"] == pytest.approx(0.25 - (3.6 * T - Y))


def test_flywheel_headroom_counts_against_the_usable_maximum():
    # 4.0 ft needs about 2703 ticks/s: below the 2800 maximum but above 95 % of it (2660)
    ticks = _hand_ticks(4.0)
    assert 2660.0 < ticks < 2800.0
    amounts = {f.reason: f.amount for f in shot_feasibility(_facing_pose(4.0)).failures}
    assert amounts["flywheel_above_max"] == pytest.approx(ticks - 0.95 * 2800.0, rel=1e-9)


def test_flywheel_below_min_and_the_map_honours_it():
    robot = RobotParams(shooter=ShooterParams(min_flywheel_ticks_per_s=2000.0))
    res = shot_feasibility(_facing_pose(7.0), robot=robot)
    amounts = {f.reason: f.amount for f in res.failures}
    assert set(amounts) >= {"flywheel_below_min"} and "flywheel_above_max" not in amounts
    assert amounts["flywheel_below_min"] == pytest.approx(2000.0 - _hand_ticks(7.0), rel=1e-9)
    fmap = feasibility_map(robot=robot, nx=60, ny=60)
    slow = fmap.ticks_per_s < 2000.0
    assert np.any(slow & fmap.in_zone & fmap.clear & (fmap.margin_ft >= 0.25))  # not vacuous
    assert not np.any(fmap.feasible & slow)


def test_map_honours_the_required_margin():
    robot = RobotParams(shooter=ShooterParams(max_flywheel_ticks_per_s=20000.0))
    fmap = feasibility_map(robot=robot, nx=80, ny=80, margin_ft=1.0)
    low = (fmap.margin_ft > 0.0) & (fmap.margin_ft < 1.0)
    assert np.any(low & fmap.in_zone & fmap.clear)  # not vacuous
    assert not np.any(fmap.feasible & low)


def test_heading_error_is_heading_minus_bearing():
    res = shot_feasibility(_facing_pose(7.0, extra_heading=0.1))
    assert res.heading_error_rad == pytest.approx(0.1, abs=1e-12)


def test_excluded_distances_are_clipped_to_the_interval():
    shooter = ShooterParams(min_flywheel_ticks_per_s=2300.0)
    interval = feasible_distance_interval(shooter=shooter, margin_ft=1.0)
    d_lo = (Y + 1.0) / T  # the margin sets d_lo (4.39 ft)
    assert interval.d_lo_ft == pytest.approx(d_lo)
    # ticks(d) = 2300 at the roots of a d^2 - T d + y = 0, a = g / (2 c^2 V^2), V = 2300 / K
    v = 2300.0 / _k_ticks_per_ft_s(shooter)
    a = 32.2 / (2 * math.cos(math.radians(48.0)) ** 2 * v * v)
    root = math.sqrt(T * T - 4 * a * Y)
    small, big = (T - root) / (2 * a), (T + root) / (2 * a)
    assert small < d_lo < big < interval.d_hi_ft
    assert interval.excluded_ft == pytest.approx((d_lo, big))


def test_scoring_window_is_open_above_when_every_faster_shot_passes_below():
    # 3.5 ft: y + tol = 4.375 ft is above the launch line (3.5 tan 48 = 3.887), y - tol = 3.375 below it
    window = scoring_window(3.5, height_tolerance_ft=0.5)
    assert 3.5 * T < Y + 0.5 and 3.5 * T > Y - 0.5
    assert float(window.ticks_hi_per_s) == math.inf
    assert math.isfinite(float(window.ticks_lo_per_s))


# --- bad arguments (issue 11): each a ParameterError naming the argument, never an AttributeError ---------

WRONG_OBJECTS = [
    # (call, argument named); before: AttributeError or TypeError from inside the function
    (lambda: shot_feasibility(_facing_pose(6.0), robot="x"), "robot"),
    (lambda: shot_feasibility(_facing_pose(6.0), goal="blue"), "goal"),
    (lambda: shot_feasibility(_facing_pose(6.0), field="x"), "field"),
    (lambda: shot_feasibility(_facing_pose(6.0), zones=["near"]), "zones[0]"),
    (lambda: shot_feasibility(_facing_pose(6.0), zones=5), "zones"),
    (lambda: shot_feasibility(_facing_pose(6.0), zones="near"), "zones"),
    (lambda: shot_feasibility(_facing_pose(6.0), keep_out=None), "keep_out"),
    (lambda: shot_feasibility(_facing_pose(6.0), keep_out=2.5), "keep_out"),
    (lambda: shot_feasibility(_facing_pose(6.0), zone_rule=np.array([])), "zone_rule"),
    (lambda: shot_feasibility([1e308, 0.0, 0.0]), "pose_field x_in, y_in"),
    (lambda: shot_feasibility([0.0, 0.0, 1e300]), "pose_field heading_rad"),
    (lambda: shot_feasibility(_facing_pose(6.0), height_ft=1e300), "height_ft"),
    (lambda: shot_feasibility(_facing_pose(6.0), margin_ft=1e300), "margin_ft"),
    (lambda: feasibility_map(robot="x"), "robot"),
    (lambda: feasibility_map(goal="blue"), "goal"),
    (lambda: feasibility_map("decode.toml"), "field"),
    (lambda: feasibility_map(nx=2.5), "nx"),
    (lambda: feasibility_map(ny=True), "ny"),
    (lambda: feasible_distance_interval(shooter="x"), "shooter"),
    (lambda: feasible_distance_interval(1e300), "height_ft"),
    (lambda: feasible_distance_interval(margin_ft="0.1"), "margin_ft"),
    (lambda: scoring_window(8.0, goal="blue"), "goal"),
    (lambda: scoring_window(8.0, shooter="x"), "shooter"),
    (lambda: scoring_window("8"), "distance_ft"),
    (lambda: range_tolerance(8.0, goal="blue"), "goal"),
    (lambda: range_tolerance(8.0, shooter=ROBOT), "shooter"),
    (lambda: range_tolerance(8.0, "1800"), "ticks_per_s"),
    # before: NaN fields for a zero or negative distance or speed
    (lambda: range_tolerance(0.0, 1800.0), "distance_ft"),
    (lambda: range_tolerance(-8.0, 1800.0), "distance_ft"),
    (lambda: range_tolerance(8.0, 0.0), "ticks_per_s"),
    (lambda: range_tolerance(8.0, -5.0), "ticks_per_s"),
    (lambda: range_tolerance(8.0, 1e300), "ticks_per_s"),
    (lambda: range_tolerance(np.ones(3) * 8.0, np.ones(2) * 1800.0), "ticks_per_s"),
    (lambda: FIELD_INTERVAL.contains("8"), "distance_ft"),
]
FIELD_INTERVAL = feasible_distance_interval()


@pytest.mark.parametrize(("call", "name"), WRONG_OBJECTS)
def test_bad_arguments_are_parameter_errors_naming_the_argument(call, name):
    with pytest.raises(ParameterError) as info:
        call()
    assert str(info.value).startswith(f"{name} must ")


def test_a_goal_name_instead_of_a_goal_says_how_to_get_one():
    with pytest.raises(
        ParameterError, match=r"got str 'blue'; pass field.goal\('red'\) or field.goal\('blue'\)"
    ):
        shot_feasibility(_facing_pose(6.0), goal="blue")
    with pytest.raises(ParameterError, match=r"field.zone\('near'\)"):
        shot_feasibility(_facing_pose(6.0), zones=["near"])


def test_map_size_is_checked_before_anything_is_allocated():
    # 10**5 x 10**5 cells would need about 74 GiB; the check must come first
    for nx, ny in ((10**5, 10**5), (1, 200), (200, MAX_GRID_CELLS + 1)):
        with pytest.raises(ParameterError, match=r"must be an integer in \[2, 2000\]"):
            feasibility_map(nx=nx, ny=ny)
    assert feasibility_map(nx=np.int64(2), ny=2).feasible.shape == (2, 2)


def test_keep_outs_and_zones_take_any_iterable_read_once():
    pose = _facing_pose(6.0)
    circles = [(pose[0] + 10.0, pose[1], 5.0)]
    by_list = shot_feasibility(pose, keep_out=circles, zones=list(FIELD.launch_zones))
    by_generator = shot_feasibility(
        pose, keep_out=(c for c in circles), zones=(z for z in FIELD.launch_zones)
    )
    by_array = shot_feasibility(pose, keep_out=np.array(circles), zones=tuple(FIELD.launch_zones))
    assert by_list == by_generator == by_array
    assert "in_keep_out" in [f.reason for f in by_list.failures]


def test_keep_out_circles_are_bounded():
    with pytest.raises(ParameterError, match="^KeepOutCircle.x_in must be within"):
        KeepOutCircle(1e300, 0.0, 1.0)
    with pytest.raises(ParameterError, match="^KeepOutCircle.radius_in must be <="):
        shot_feasibility(_facing_pose(6.0), keep_out=[(0.0, 0.0, 1e300)])


def test_a_field_or_goal_beyond_the_bounds_is_refused():
    import dataclasses

    huge = dataclasses.replace(FIELD, x_min_in=-1e308)
    with pytest.raises(ParameterError, match="walls must be within"):
        feasibility_map(huge, nx=10, ny=10)
    far_goal = dataclasses.replace(RED, aim_xy_in=(1e308, 0.0))
    with pytest.raises(ParameterError, match="^goal aim_xy_in must be within"):
        shot_feasibility(_facing_pose(6.0), goal=far_goal)


def test_range_tolerance_takes_integers_as_numbers():
    tol = range_tolerance(np.array([5.0, 8.0, 12.0]), 1800.0)
    by_int = range_tolerance(np.array([5, 8, 12]), 1800)
    np.testing.assert_array_equal(by_int.d_lo_ft, tol.d_lo_ft)
    np.testing.assert_array_equal(by_int.d_hi_ft, tol.d_hi_ft)
