"""The Bezier fit (robot_code.bezier_fit): exact on what it can represent, within its tolerance and
continuous in tangent and curvature on what it cannot, the fewest pieces."""

import math

import numpy as np
import pytest
from robot_code_plans import de_casteljau

from basebot_plan.errors import ParameterError
from basebot_plan.robot_code.bezier_fit import FIT_TOL_IN, bernstein, fit_curve, fit_pieces


def _polynomial(coeffs: np.ndarray):
    """translation(s, k) of the polynomial sum_j c_j s^j (coeffs (J, 2))."""

    def translation(s, k=0):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        out = np.zeros((s.size, 2))
        for j in range(k, len(coeffs)):
            out += math.perm(j, k) * s[:, None] ** (j - k) * coeffs[j]
        return out

    return translation


def _arc(radius: float):
    """A circle of ``radius`` by arc length: translation(s, k)."""

    def translation(s, k=0):
        a = np.atleast_1d(np.asarray(s, dtype=float)) / radius
        c, n = np.cos(a), np.sin(a)
        value = [(n, 1 - c), (c, n), (-n, c)][k]
        return np.column_stack(value) * radius ** (1 - k)

    return translation


def test_bernstein_is_a_partition_of_unity_and_matches_de_casteljau():
    u = np.linspace(0, 1, 11)
    assert bernstein(7, u).sum(axis=1) == pytest.approx(np.ones(11))
    points = np.random.default_rng(2).normal(size=(8, 2))
    np.testing.assert_allclose(bernstein(7, u) @ points, de_casteljau(points, u), atol=1e-12)


def test_a_quintic_and_a_line_are_fitted_exactly():
    quintic = _polynomial(np.random.default_rng(3).normal(size=(6, 2)))
    points, error = fit_curve(quintic, 0.2, 1.3, 5)
    assert error < 1e-12
    line = _polynomial(np.array([[1.0, 2.0], [0.6, -0.8]]))
    (piece,) = fit_pieces(line, 0.0, 30.0, np.array([]))
    assert piece[2].shape == (2, 2)


def test_a_curve_matches_the_paths_ends_tangent_and_curvature():
    arc = _arc(20.0)
    points, error = fit_curve(arc, 0.0, 25.0, 7)
    n, length = 7, 25.0
    assert error <= FIT_TOL_IN
    np.testing.assert_allclose(points[0], arc(0.0)[0], atol=1e-12)
    np.testing.assert_allclose(n * (points[1] - points[0]), length * arc(0.0, 1)[0], atol=1e-9)
    second = n * (n - 1) * (points[2] - 2 * points[1] + points[0])
    np.testing.assert_allclose(second, length**2 * arc(0.0, 2)[0], atol=1e-9)
    np.testing.assert_allclose(n * (points[-1] - points[-2]), length * arc(25.0, 1)[0], atol=1e-9)


def _line_then_arc(s, k=0):
    """A 20 in line along +x, then a quarter circle of radius 5 to the left: its curvature jumps at
    s = 20, which no single polynomial follows closely."""
    s = np.atleast_1d(np.asarray(s, dtype=float))
    a = np.clip(s - 20.0, 0.0, None) / 5.0
    on_arc = s > 20.0
    value = [
        np.column_stack(
            [np.where(on_arc, 20.0 + 5.0 * np.sin(a), s), np.where(on_arc, 5.0 - 5.0 * np.cos(a), 0.0)]
        ),
        np.column_stack([np.where(on_arc, np.cos(a), 1.0), np.where(on_arc, np.sin(a), 0.0)]),
        np.column_stack([np.where(on_arc, -np.sin(a) / 5.0, 0.0), np.where(on_arc, np.cos(a) / 5.0, 0.0)]),
    ][k]
    return value


@pytest.mark.parametrize("waypoints", [[20.0], []])
def test_the_fewest_pieces_stay_within_the_tolerance(waypoints):
    length = 20.0 + 2.5 * math.pi
    # within 0.05 in one degree-14 curve follows it (FIT_TOL_IN); within 0.001 in it takes more
    assert len(fit_pieces(_line_then_arc, 0.0, length, np.array(waypoints))) == 1
    pieces = fit_pieces(_line_then_arc, 0.0, length, np.array(waypoints), tol_in=1e-3)
    assert 1 < len(pieces) <= 3
    assert pieces[0][0] == 0.0 and pieces[-1][1] == length
    assert all(a[1] == b[0] for a, b in zip(pieces[:-1], pieces[1:], strict=True))
    u = np.linspace(0, 1, 401)
    for lo, hi, points in pieces:
        got = de_casteljau(points, u)
        want = _line_then_arc(lo + u * (hi - lo))
        assert np.hypot(*(got - want).T).max() <= 1e-3


def test_accept_refuses_a_stretch_and_cuts_it():
    line = _polynomial(np.array([[0.0, 0.0], [1.0, 0.0]]))
    pieces = fit_pieces(line, 0.0, 40.0, np.array([10.0]), accept=lambda lo, hi: hi - lo <= 20.0)
    assert [(lo, hi) for lo, hi, _ in pieces] == [(0.0, 20.0), (20.0, 40.0)]


def test_an_empty_stretch_is_refused():
    with pytest.raises(ParameterError, match="non-empty"):
        fit_pieces(_arc(5.0), 3.0, 3.0, np.array([]))
