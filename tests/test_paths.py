"""Geometric paths: arc length, interpolation, heading modes, derivatives, bad input."""

import math

import numpy as np
import pytest

from basebot_plan.errors import InfeasiblePathError, ParameterError
from basebot_plan.motion.paths import Constant, Face, Linear, Spline, Tangent, make_path

WAYPOINTS = np.array(
    [[-12.0, -63.0, math.pi / 2], [-30.0, -20.0, 2.0], [10.0, 0.0, -2.5], [-12.0, 12.0, 3 * math.pi / 4]]
)
GOAL = (-58.3727, 55.6425)
MODES = [
    Spline(),
    Tangent(),
    Tangent(math.pi),
    Tangent(0.3),
    Constant(),
    Linear(),
    Face(GOAL),
    [Linear(), Tangent(), Spline()],
    [Spline(), Face(GOAL), Spline()],
    [Constant(), Spline(), Tangent()],
]


def _wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def _smoothstep_down(u):
    """The blend's b(u) = 1 - (10 u^3 - 15 u^4 + 6 u^5), written out here (paths.py module docstring)."""
    return 1.0 - u**3 * (10.0 - 15.0 * u + 6.0 * u**2)


def _mode_heading(path, mode, s):
    """The heading a tangent or face mode asks for at s (M,), from the path's translation alone (M,)."""
    q, dq, _ = path.derivatives(s)
    if isinstance(mode, Face):
        return np.arctan2(mode.point_field[1] - q[:, 1], mode.point_field[0] - q[:, 0]) + mode.offset_rad
    return np.arctan2(dq[:, 1], dq[:, 0]) + mode.offset_rad


@pytest.mark.parametrize("mode", MODES, ids=str)
def test_derivatives_match_finite_differences(mode):
    path = make_path(WAYPOINTS, heading=mode)
    first = mode[0] if isinstance(mode, list) else mode
    # a tangent or face start blends from the waypoint's heading: its derivatives are checked too
    assert (path.blend_in > 0.0) == isinstance(first, (Tangent, Face))
    h = 1e-4
    s = np.linspace(0.5, path.length_in - 0.5, 301)
    s = s[np.min(np.abs(s[:, None] - np.array([*path.breaks_s, *path.knots_s])[None, :]), axis=1) > 1e-2]
    q_plus, q_minus = path.eval(s + h), path.eval(s - h)
    dq, ddq = path.deriv(s, 1), path.deriv(s, 2)
    np.testing.assert_allclose((q_plus - q_minus) / (2 * h), dq, atol=1e-6)
    np.testing.assert_allclose((path.deriv(s + h, 1) - path.deriv(s - h, 1)) / (2 * h), ddq, atol=1e-4)


def test_s_is_arc_length_and_path_interpolates_waypoints():
    path = make_path(WAYPOINTS)
    s = np.linspace(0.0, path.length_in, 20001)
    xy = path.eval(s)[:, :2]
    polyline = np.sum(np.hypot(*np.diff(xy, axis=0).T))
    assert path.length_in == pytest.approx(polyline, rel=1e-6)
    np.testing.assert_allclose(np.hypot(*path.deriv(s, 1)[:, :2].T), 1.0, atol=1e-3)
    q = path.eval(path.knots_s)
    np.testing.assert_allclose(q[:, :2], WAYPOINTS[:, :2], atol=1e-9)
    np.testing.assert_allclose(_wrap(q[:, 2] - WAYPOINTS[:, 2]), 0.0, atol=1e-9)


def test_translation_is_c2_at_waypoints():
    path = make_path(WAYPOINTS, heading=Tangent())
    for s in path.knots_s[1:-1]:
        for order in (1, 2):
            np.testing.assert_allclose(
                path.deriv(np.array([s - 1e-7]), order)[0, :2],
                path.deriv(np.array([s + 1e-7]), order)[0, :2],
                atol=1e-5,
            )


def test_heading_modes_follow_their_definitions():
    s = np.linspace(0.0, 1.0, 401)
    # the first waypoint's heading on the mode's, so that there is no start blend (tested below)
    waypoints = {}
    for mode in (Tangent(), Tangent(math.pi), Face(GOAL)):
        waypoints[mode] = WAYPOINTS.copy()
        waypoints[mode][0, 2] = _mode_heading(make_path(WAYPOINTS), mode, np.array([0.0]))[0]
    tangent = make_path(waypoints[Tangent()], heading=Tangent())
    assert tangent.blend_in == 0.0
    ss = s * tangent.length_in
    d = tangent.deriv(ss, 1)
    heading = tangent.eval(ss)[:, 2]
    np.testing.assert_allclose(_wrap(heading - np.arctan2(d[:, 1], d[:, 0])), 0.0, atol=1e-9)
    backwards = make_path(waypoints[Tangent(math.pi)], heading=Tangent(math.pi)).eval(ss)[:, 2]
    np.testing.assert_allclose(_wrap(backwards - heading - math.pi), 0.0, atol=1e-9)

    face = make_path(waypoints[Face(GOAL)], heading=Face(GOAL))
    assert face.blend_in == 0.0
    q = face.eval(ss)
    toward = np.arctan2(GOAL[1] - q[:, 1], GOAL[0] - q[:, 0])
    np.testing.assert_allclose(_wrap(q[:, 2] - toward), 0.0, atol=1e-9)

    constant = make_path(WAYPOINTS, heading=Constant()).eval(ss)[:, 2]
    np.testing.assert_allclose(constant, WAYPOINTS[0, 2])

    linear = make_path(WAYPOINTS[:2], heading=Linear())
    ss = s * linear.length_in
    expected = WAYPOINTS[0, 2] + s * (WAYPOINTS[1, 2] - WAYPOINTS[0, 2])
    np.testing.assert_allclose(linear.eval(ss)[:, 2], expected, atol=1e-12)

    spline = make_path(WAYPOINTS)
    np.testing.assert_allclose(_wrap(spline.eval(spline.knots_s)[:, 2] - WAYPOINTS[:, 2]), 0.0, atol=1e-9)


@pytest.mark.parametrize("mode", [Tangent(), Tangent(math.pi), Tangent(0.3), Face(GOAL)], ids=str)
def test_a_derived_heading_blends_in_from_the_first_waypoints_heading(mode):
    path = make_path(WAYPOINTS, heading=mode)
    s = np.linspace(0.0, path.length_in, 20001)
    heading = path.eval(s)[:, 2]
    mode_heading = _mode_heading(path, mode, s)
    delta0 = _wrap(WAYPOINTS[0, 2] - mode_heading[0])
    assert path.blend_rad == pytest.approx(delta0, abs=1e-12)
    assert path.blend_in == pytest.approx(min(path.length_in, max(12.0, 72.0 * abs(delta0))))
    assert heading[0] == pytest.approx(WAYPOINTS[0, 2], abs=1e-12)  # starts where the robot is
    # the oracle: the mode's heading (from the translation alone) plus delta0 b(s / s_b), then the mode's
    blend = np.where(s < path.blend_in, delta0 * _smoothstep_down(np.minimum(s / path.blend_in, 1.0)), 0.0)
    np.testing.assert_allclose(_wrap(heading - mode_heading - blend), 0.0, atol=1e-9)
    assert np.max(np.abs(np.diff(heading))) < 0.01  # continuous: no jump anywhere
    assert _wrap(heading[-1] - mode_heading[-1]) == pytest.approx(0.0, abs=1e-9)  # ends on the mode
    # the blend adds no break: heading' starts at the mode's and is continuous where the blend ends
    assert path.breaks_s == ()
    dq = path.deriv(np.array([0.0, path.blend_in - 1e-7, path.blend_in + 1e-7]), 1)[:, 2]
    assert dq[1] == pytest.approx(dq[2], abs=1e-5)


def test_the_blend_derivatives_match_finite_differences_inside_the_blend():
    path = make_path([[0.0, 0.0, math.pi / 2], [48.0, 0.0, 0.0]], heading=Tangent())  # 90 deg off the tangent
    assert path.blend_rad == pytest.approx(math.pi / 2) and path.blend_in == pytest.approx(path.length_in)
    s = np.linspace(1e-3, path.length_in - 1e-3, 401)
    h = 1e-4
    dq, ddq = path.deriv(s, 1), path.deriv(s, 2)
    np.testing.assert_allclose((path.eval(s + h) - path.eval(s - h))[:, 2] / (2 * h), dq[:, 2], atol=1e-7)
    np.testing.assert_allclose(
        (path.deriv(s + h, 1) - path.deriv(s - h, 1))[:, 2] / (2 * h), ddq[:, 2], atol=1e-7
    )
    # and the blend is there: heading' peaks at about 15/8 delta0 / s_b, far from the straight line's 0
    assert np.max(np.abs(dq[:, 2])) == pytest.approx(15 / 8 * (math.pi / 2) / path.blend_in, rel=1e-3)


def test_only_a_derived_first_segment_blends_and_joins_still_must_meet():
    # a tangent start followed by a spline: the blend stays on the first segment
    mixed = make_path(WAYPOINTS, heading=[Tangent(), Spline(), Spline()])
    assert 0.0 < mixed.blend_in <= mixed.knots_s[1]
    assert mixed.eval(np.array([0.0]))[0, 2] == pytest.approx(WAYPOINTS[0, 2], abs=1e-12)
    # a run of derived segments: the blend may run past the first waypoint (it adds the same smooth term)
    long_run = make_path(WAYPOINTS[:3], heading=[Tangent(), Tangent()])
    assert long_run.blend_in == pytest.approx(min(long_run.length_in, 72.0 * abs(long_run.blend_rad)))
    # linear, spline and constant starts do not blend: they start at the waypoint's heading already
    for mode in ([Linear(), Tangent(), Spline()], [Constant(), Spline(), Tangent()], Spline(), Linear()):
        path = make_path(WAYPOINTS, heading=mode)
        assert path.blend_in == 0.0 and path.blend_rad == 0.0
        assert path.eval(np.array([0.0]))[0, 2] == pytest.approx(WAYPOINTS[0, 2], abs=1e-12)
    # a start already on the tangent needs no blend
    assert make_path([[0.0, 0.0, 0.0], [48.0, 0.0, 1.0]], heading=Tangent()).blend_in == 0.0
    # joins between segments are checked as before: a derived segment must start where the last ended
    with pytest.raises(ParameterError, match=r"heading jumps at waypoints\[1\]"):
        make_path(WAYPOINTS[:3], heading=[Tangent(), Face(GOAL)])
    with pytest.raises(ParameterError, match=r"heading jumps at waypoints\[1\]"):
        make_path(WAYPOINTS[:3], heading=[Constant(), Tangent()])


def test_headings_are_unwrapped_and_take_the_short_way():
    waypoints = np.array([[0.0, 0.0, 3.0], [30.0, 0.0, -3.0], [30.0, 30.0, 3.0]])
    for mode in (Linear(), Spline()):
        path = make_path(waypoints, heading=mode)
        heading = path.eval(np.linspace(0.0, path.length_in, 5001))[:, 2]
        assert np.max(np.abs(np.diff(heading))) < 0.01
        # 3.0 -> -3.0 is 2 pi - 6 = 0.283 rad counter-clockwise, not 6 rad clockwise.
        assert path.eval(path.knots_s[1:2])[0, 2] == pytest.approx(3.0 + (2 * math.pi - 6.0))
    tangent = make_path(np.array([[0.0, 0.0, 0.0], [-30.0, 1.0, 0.0], [-60.0, -1.0, 0.0]]), heading=Tangent())
    heading = tangent.eval(np.linspace(0.0, tangent.length_in, 5001))[:, 2]  # crosses +-pi
    assert np.max(np.abs(np.diff(heading))) < 0.01


def test_breaks_where_heading_rate_jumps():
    waypoints = np.array([[0.0, 0.0, 0.0], [30.0, 0.0, 1.0], [60.0, 0.0, 1.2]])
    path = make_path(waypoints, heading=Linear())
    assert path.breaks_s == pytest.approx((path.knots_s[1],))
    assert make_path(waypoints).breaks_s == ()
    assert make_path(waypoints, heading=[Spline(), Tangent()]).breaks_s == ()


def test_bad_input_names_the_waypoint():
    with pytest.raises(InfeasiblePathError, match="at least two"):
        make_path([[0.0, 0.0, 0.0]])
    with pytest.raises(InfeasiblePathError, match=r"waypoints\[1\] and waypoints\[2\] coincide"):
        make_path([[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [10.0, 0.0, 1.0]])
    with pytest.raises(ParameterError, match=r"waypoints\[1\] must be finite"):
        make_path([[0.0, 0.0, 0.0], [np.nan, 0.0, 0.0]])
    with pytest.raises(InfeasiblePathError, match=r"waypoints\[1\].*outside the field"):
        make_path([[0.0, 0.0, 0.0], [80.0, 0.0, 0.0]])
    with pytest.raises(InfeasiblePathError, match=r"cusp between waypoints\[0\] and waypoints\[1\]"):
        make_path([[0.0, 0.0, 0.0], [20.0, 0.0, 0.0]], start_tangent_rad=math.pi)
    with pytest.raises(InfeasiblePathError, match="leaves the field"):
        make_path(
            [[60.0, -60.0, 0.0], [71.0, 0.0, 0.0], [60.0, 60.0, 0.0]],
            start_tangent_rad=0.3,
            end_tangent_rad=math.pi - 0.3,
        )
    with pytest.raises(InfeasiblePathError, match="passes within"):
        make_path([[0.0, 0.0, 0.0], [40.0, 0.0, 0.0]], heading=Face((20.0, 0.0)))
    with pytest.raises(ParameterError, match=r"heading jumps at waypoints\[1\]"):
        make_path(WAYPOINTS[:3], heading=[Tangent(), Face(GOAL)])
    with pytest.raises(ParameterError, match="one mode per segment"):
        make_path(WAYPOINTS, heading=[Spline()])
    with pytest.raises(ParameterError, match="heading"):
        make_path(WAYPOINTS, heading="sideways")
    # one spelling per mode: a name is refused, with the object to write instead
    with pytest.raises(ParameterError, match=r"got 'tangent'; write Tangent\(\)"):
        make_path(WAYPOINTS, heading="tangent")


INTERIOR_TANGENT_WPS = [[-48.0, -48.0, 0.0], [0.0, -30.0, 0.0], [40.0, 10.0, 0.0]]


def _direction_deg(dq):
    return np.degrees(np.arctan2(dq[..., 1], dq[..., 0]))


def test_interior_tangent_is_followed_and_the_path_stays_c2():
    path = make_path(INTERIOR_TANGENT_WPS, tangents_rad=[None, math.radians(60.0), None])
    q, dq, _ = path.derivatives(path.knots_s)
    np.testing.assert_allclose(q[:, :2], np.array(INTERIOR_TANGENT_WPS)[:, :2], atol=1e-9)
    assert _direction_deg(dq[1]) == pytest.approx(60.0, abs=1e-3)
    # the automatic path goes through waypoint 1 at about 32 deg: the tangent really changed the path
    auto = make_path(INTERIOR_TANGENT_WPS)
    assert abs(_direction_deg(auto.derivatives(auto.knots_s[1:2])[1][0]) - 60.0) > 20.0
    # C2 across the waypoint, checked by finite differences of positions on either side (independent of
    # the path's own derivatives), with zero curvature at the given tangent (RoadRunner's convention)
    s1, h = path.knots_s[1], 1e-2
    p = path.eval(np.array([s1 - 2 * h, s1 - h, s1, s1 + h, s1 + 2 * h]))[:, :2]
    left = (p[2] - 2 * p[1] + p[0]) / h**2
    right = (p[4] - 2 * p[3] + p[2]) / h**2
    np.testing.assert_allclose(left, right, atol=2e-3)
    np.testing.assert_allclose(0.5 * (left + right), 0.0, atol=2e-3)


def test_every_tangent_given_and_arc_length_kept():
    tangents = [0.0, math.radians(-20.0), math.pi / 2]
    path = make_path(INTERIOR_TANGENT_WPS, tangents_rad=tangents)
    _, dq, _ = path.derivatives(path.knots_s)
    np.testing.assert_allclose(_direction_deg(dq), np.degrees(tangents), atol=1e-3)
    s = np.linspace(0.0, path.length_in, 2001)
    np.testing.assert_allclose(np.linalg.norm(path.derivatives(s)[1][:, :2], axis=1), 1.0, atol=2e-3)


def test_tangents_rad_bad_input():
    with pytest.raises(ParameterError, match="one entry per waypoint"):
        make_path(INTERIOR_TANGENT_WPS, tangents_rad=[0.0, 1.0])
    with pytest.raises(ParameterError, match="tangents_rad\\[1\\]"):
        make_path(INTERIOR_TANGENT_WPS, tangents_rad=[None, math.inf, None])
    with pytest.raises(ParameterError, match="start_tangent_rad and tangents_rad\\[0\\]"):
        make_path(INTERIOR_TANGENT_WPS, tangents_rad=[0.0, None, None], start_tangent_rad=0.1)
    with pytest.raises(ParameterError, match="tangents_rad\\[0\\] must be finite, got nan"):
        make_path(INTERIOR_TANGENT_WPS, tangents_rad=[math.nan, 1.0, None])  # None, not NaN, is automatic


def test_waypoints_that_are_not_numbers_are_a_parameter_error():
    for junk in (b"", "abc", (row for row in WAYPOINTS), [[0.0, 0.0, 0.0], [1.0, 2.0]], None):
        with pytest.raises(ParameterError, match="waypoints"):
            make_path(junk)


@pytest.mark.parametrize("start_given", [False, True])
@pytest.mark.parametrize("end_given", [False, True])
def test_a_two_point_piece_is_the_quintic_make_interp_spline_gives(start_given, end_given):
    # oracle: the closed-form piece between two anchors against scipy's interpolation with the same ends
    from scipy.interpolate import make_interp_spline

    from basebot_plan.motion.path_spline import _shape

    rng = np.random.default_rng(int(start_given) * 2 + int(end_given))
    for _ in range(5):
        xy = rng.uniform(-60.0, 60.0, (2, 2))
        knots = np.array([3.0, 3.0 + rng.uniform(5.0, 120.0)])
        angles = rng.uniform(-math.pi, math.pi, 2)
        dirs = [
            np.array([math.cos(a), math.sin(a)]) if given else None
            for a, given in zip(angles, (start_given, end_given), strict=True)
        ]
        zero = np.zeros(2)
        bc = [[(1, d), (2, zero)] if d is not None else [(2, zero), (3, zero)] for d in dirs]
        oracle = make_interp_spline(knots, xy, k=5, bc_type=(bc[0], bc[1]))
        shape = _shape(knots, xy, dirs)
        s = np.linspace(knots[0], knots[1], 50)
        for nu in range(4):
            np.testing.assert_allclose(shape(s, nu), oracle(s, nu), rtol=1e-9, atol=1e-9 * 10.0**-nu)


def test_the_heading_spline_ends_are_what_scipy_evaluates():
    from scipy.interpolate import PPoly

    from basebot_plan.motion.paths import _segment_end_values

    rng = np.random.default_rng(1)
    coeffs, knots = rng.normal(size=(4, 30)), np.cumsum(rng.uniform(0.1, 30.0, 31))
    expected = [PPoly(coeffs[:, k : k + 1], knots[k : k + 2])(knots[k + 1]) for k in range(30)]
    np.testing.assert_array_equal(_segment_end_values(coeffs, np.diff(knots)), expected)


def test_the_translation_is_one_piecewise_polynomial_with_unit_speed():
    for tangents in (None, [None, 0.3, None, 2.0]):
        path = make_path(WAYPOINTS, tangents_rad=tangents)
        s = np.linspace(0.0, path.length_in, 2001)
        speed = np.hypot(*path.translation(s, 1).T)
        np.testing.assert_allclose(speed, 1.0, atol=2e-3)
        np.testing.assert_allclose(path.translation(path.knots_s), WAYPOINTS[:, :2], atol=1e-9)
