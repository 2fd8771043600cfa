"""Scoring windows (eq. 5): the flywheel speeds that still score at each distance (:func:`scoring_window`),
and the distances from which one flywheel speed still scores (:func:`range_tolerance`), given the goal
opening's height tolerance.

Ballistic quantities are feet as in the reference (docs/design.md §1); arguments are checked as in
:mod:`basebot_plan.shots.feasibility`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._checks import optional_instance, positive_array, positive_scalar
from ..errors import ParameterError
from ..field import Goal, load_field
from ..params import IN_PER_FT, ShooterParams
from ..robot.ballistics import (
    MAX_LENGTH_FT,
    MAX_SPEED_FT_S,
    checked_distance_ft,
    checked_shooter,
    drop_coefficient_ft_per_s2,
    launch_solution,
    ticks_per_ft_s,
)
from .arguments import height_or_default
from .feasibility import height_crossings_ft


@dataclass(frozen=True)
class ScoringWindow:
    """Flywheel speeds that still score at each distance, given the opening's height tolerance.

    A ball launched at v passes x = d at height y(d; v) = d tan(theta) - g d^2 / (2 v^2 cos^2(theta))
    (eq. 5), rising with v; it scores when |y(d; v) - y| <= tol, so v runs from v0(d, y - tol) to
    v0(d, y + tol) (eq. 9 at the two heights). Arrays have the shape of ``distance_ft``.

    Attributes:
        distance_ft: d (ft).
        ticks_per_s: the nominal ticks(d); NaN where the aim point is not below the launch line.
        ticks_lo_per_s, ticks_hi_per_s: the band; ``inf`` above when every faster shot still passes
            below y + tol, NaN both when no speed scores.
        height_tolerance_ft: tol (ft).
    """

    distance_ft: np.ndarray
    ticks_per_s: np.ndarray
    ticks_lo_per_s: np.ndarray
    ticks_hi_per_s: np.ndarray
    height_tolerance_ft: float


def _tolerance_ft(goal: object, height_tolerance_ft: float | None) -> float:
    goal = optional_instance(goal, Goal, "goal", "pass field.goal('red') or field.goal('blue')")
    if height_tolerance_ft is not None:
        return positive_scalar(height_tolerance_ft, "height_tolerance_ft", max_abs=MAX_LENGTH_FT)
    goal = goal or load_field().goal("red")
    return goal.opening_height_tolerance_in / IN_PER_FT


def scoring_window(
    distance_ft: np.ndarray | float,
    *,
    goal: Goal | None = None,
    height_tolerance_ft: float | None = None,
    height_ft: float | None = None,
    shooter: ShooterParams | None = None,
) -> ScoringWindow:
    """The band of flywheel ticks/s that scores at each distance (eq. 5 and 9).

    Args:
        distance_ft: d (ft), in [1e-6, 1e6]; shape (...).
        goal: supplies ``opening_height_tolerance_in`` (the default field's red goal by default).
        height_tolerance_ft: overrides the goal's tolerance (ft), in (0, 1e6].
        height_ft: y above the launcher (ft), within +-1e6; the shooter's by default.
        shooter: the tuned shooter by default.
    """
    shooter = checked_shooter(shooter)
    tol = _tolerance_ft(goal, height_tolerance_ft)
    y = height_or_default(height_ft, shooter)
    k = ticks_per_ft_s(shooter)
    nominal = launch_solution(distance_ft, y, shooter=shooter)
    low = launch_solution(distance_ft, y - tol, shooter=shooter)
    high = launch_solution(distance_ft, y + tol, shooter=shooter)
    hi = np.where(high.feasible, k * high.speed_ft_s, np.where(low.feasible, np.inf, np.nan))
    return ScoringWindow(
        np.asarray(distance_ft, dtype=float) + 0.0 * nominal.margin_ft,
        k * nominal.speed_ft_s,
        k * low.speed_ft_s,
        hi,
        tol,
    )


@dataclass(frozen=True)
class RangeTolerance:
    """Distances from which a ball at a fixed flywheel speed still scores (eq. 5).

    At speed v the height y(x) = x tan(theta) - a x^2, a = g / (2 v^2 cos^2(theta)), is a parabola with
    its apex at x_a = tan(theta) / (2a). The window is the connected piece of {x : |y(x) - y| <= tol}
    that holds the planned distance: on the rising side (d <= x_a) or the falling side.

    Attributes:
        distance_ft: the planned d (ft).
        ticks_per_s: the flywheel speed (ticks/s).
        d_lo_ft, d_hi_ft: the window (ft); NaN where the ball does not pass d within the tolerance.
        short_ft, long_ft: d - d_lo and d_hi - d (ft): how far short or long the robot may stand.
    """

    distance_ft: np.ndarray
    ticks_per_s: np.ndarray
    d_lo_ft: np.ndarray
    d_hi_ft: np.ndarray
    short_ft: np.ndarray
    long_ft: np.ndarray


def range_tolerance(
    distance_ft: np.ndarray | float,
    ticks_per_s: np.ndarray | float | None = None,
    *,
    goal: Goal | None = None,
    height_tolerance_ft: float | None = None,
    height_ft: float | None = None,
    shooter: ShooterParams | None = None,
) -> RangeTolerance:
    """The range window at a flywheel speed (the planned distance's ticks(d) by default), from eq. 5.

    Args:
        distance_ft: planned d (ft), in [1e-6, 1e6]; shape (...).
        ticks_per_s: flywheel speed (ticks/s), > 0 and at most K * 1e6 (a launch speed of 1e6 ft/s),
            broadcasting against ``distance_ft``; ticks(d) if None.
        goal, height_tolerance_ft, height_ft, shooter: as :func:`scoring_window`.
    """
    shooter = checked_shooter(shooter)
    tol = _tolerance_ft(goal, height_tolerance_ft)
    y = height_or_default(height_ft, shooter)
    d = checked_distance_ft(distance_ft)
    k = ticks_per_ft_s(shooter)
    if ticks_per_s is None:
        ticks = k * launch_solution(d, y, shooter=shooter).speed_ft_s
    else:
        ticks = positive_array(ticks_per_s, "ticks_per_s", max_abs=k * MAX_SPEED_FT_S)
        try:
            ticks = ticks + 0.0 * d
        except ValueError as exc:
            raise ParameterError(
                f"ticks_per_s must broadcast against distance_ft {d.shape}, got shape {ticks.shape}"
            ) from exc
    v = ticks / k
    t = math.tan(shooter.launch_angle_rad)
    with np.errstate(divide="ignore", invalid="ignore"):
        a = drop_coefficient_ft_per_s2(shooter) / (v * v)
        apex_x, apex_y = t / (2.0 * a), t * t / (4.0 * a)
        x1, x2 = height_crossings_ft(a, y - tol, shooter)
        x3, x4 = height_crossings_ft(a, y + tol, shooter)
        whole = apex_y <= y + tol
        lo = np.where(whole | (d > apex_x), np.where(whole, x1, x4), x1)
        hi = np.where(whole | (d > apex_x), x2, x3)
        lo = np.maximum(lo, 0.0)
        ok = np.isfinite(lo) & np.isfinite(hi) & (d >= lo - 1e-12) & (d <= hi + 1e-12)
    lo, hi = np.where(ok, lo, np.nan), np.where(ok, hi, np.nan)
    return RangeTolerance(d + 0.0 * ticks, ticks, lo, hi, d - lo, hi - d)
