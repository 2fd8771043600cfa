"""The forward-ramp fit: k_S, k_V (and k_A where the data has acceleration) from a ramp log.

The model is the reference's feedforward (Appendix B.1, §4.2.1, voltage-compensated): the applied volts

    V = p * V_batt = k_S sign(v) + k_V v + k_A a                                      (1)

with p the commanded power (-1..1), V_batt the battery voltage (V), v the wheel velocity (ticks/s) and a
its acceleration (ticks/s^2), so k_S is in V, k_V in V per tick/s and k_A in V per tick/s^2, the tick units
of the robot file's ``[feedforward]`` and of RoadRunner's tuning page (its forward-ramp fit). Both fits
are exact least squares (``numpy.linalg.lstsq``), without the page's rounding.

- Two-term (the page's fit): (1) without k_A, one row per kept sample. On a ramp it reads k_S + k_A a as
  k_S: its k_S is high by about k_A times the ramp's acceleration.
- Three-term: (1) integrated over windows [t_i, t_j] of ``window_s``, divided by their length T:

      (1/T) int V dt = k_S (1/T) int sign(v) dt + k_V (x_j - x_i) / T + k_A (v_j - v_i) / T      (2)

  exact for any window (no differentiation of noisy data: the positions integrate v, the velocities a),
  one row per kept sample i whose window ends inside the data and holds only kept samples.

Timing: the robot stamps every call it makes (writes of the powers, then reads of the battery and the
encoders, one call apart: about 3 ms each at 50 Hz). The fit takes each signal at its own stamps: the
rows are the (first) forward encoder's samples, the other encoders interpolated to them; the power p_k
written at w_k, times the battery V_k read under it, acts until the next write (a zero-order hold), so the
applied volts at a row are those of the last write before it and their integral in (2) is exact
(:func:`applied_volts`). Pairing the signals by index instead would read those milliseconds as a lag of
the wheel behind the volts, about 2 % of k_A at 50 Hz.

Kept samples (the exclusion rule): |v| >= ``min_speed_fraction`` * max |v| (drops the start of the ramp,
below k_S, where the robot has not broken away, and the stop) and |p| < ``max_power`` (drops
saturation). Nothing else is filtered.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .._checks import finite_array, nonnegative_scalar, positive_scalar
from ..errors import LogFormatError, ParameterError
from .data import RampLog

#: Fewest kept samples (and windows) a fit accepts.
MIN_FIT_SAMPLES = 20

#: The three-term fit needs acceleration that k_S and k_V's columns do not explain: at least this
#: fraction of its variance (1 / variance inflation factor). A steady ramp has constant acceleration,
#: which reads as k_S; the ramp's start and its cap at 0.9 give the contrast.
MIN_INDEPENDENT_ACCEL = 0.01

#: ... and k_A's standard error (overlap of the windows allowed for) within this fraction of k_A, > 0.
MAX_KA_REL_STD_ERROR = 0.05


@dataclass(frozen=True)
class FeedforwardFit:
    """One least-squares fit of (1).

    Attributes:
        ks_volts: k_S (V).
        kv_volts_per_tick_per_s: k_V (V per tick/s).
        ka_volts_per_tick_per_s2: k_A (V per tick/s^2), ``None`` for the two-term fit.
        r_squared: 1 - sum(residual^2) / sum((V - mean V)^2) over the rows.
        residuals_volts: V - model per row (rows,) (V): kept samples (two-term) or windows (three-term).
        row_t_s: each row's time (rows,) (s): the sample's, or the middle of the window; ``None`` where
            the fit was made from rows without times.
    """

    ks_volts: float
    kv_volts_per_tick_per_s: float
    ka_volts_per_tick_per_s2: float | None
    r_squared: float
    residuals_volts: np.ndarray
    row_t_s: np.ndarray | None = None

    def steady_volts(self, vel_ticks_per_s: np.ndarray) -> np.ndarray:
        """k_S sign(v) + k_V v: the volts (1) asks for at a steady velocity (V), for a plot's fit line."""
        return self.ks_volts * np.sign(vel_ticks_per_s) + self.kv_volts_per_tick_per_s * vel_ticks_per_s


class BestOfTwoFits:
    """What a result holding a ``two_term`` and a ``three_term`` (or ``None``) fit reports: the
    three-term fit where there is one (:attr:`best`) and its values."""

    two_term: FeedforwardFit
    three_term: FeedforwardFit | None

    @property
    def best(self) -> FeedforwardFit:
        """The three-term fit where there is one, else the two-term fit."""
        return self.three_term if self.three_term is not None else self.two_term

    @property
    def ks_volts(self) -> float:
        """k_S (V) of :attr:`best`."""
        return self.best.ks_volts

    @property
    def kv_volts_per_tick_per_s(self) -> float:
        """k_V (V per tick/s) of :attr:`best`."""
        return self.best.kv_volts_per_tick_per_s

    @property
    def ka_volts_per_tick_per_s2(self) -> float | None:
        """k_A (V per tick/s^2) of the three-term fit, ``None`` without one."""
        return self.best.ka_volts_per_tick_per_s2


@dataclass(frozen=True)
class ForwardFit(BestOfTwoFits):
    """:func:`fit_forward`'s result.

    Attributes:
        two_term: the fit of V = k_S sign(v) + k_V v, per kept sample (RoadRunner's page's fit).
        three_term: the windowed fit (2) of k_S, k_V, k_A, or ``None`` (see ``three_term_reason``).
        three_term_reason: why there is no three-term fit, ``""`` where there is.
        kept: which samples the fits use (n,).
        t_s: sample times (n,) (s), the voltage's; velocities are the mean of the forward encoders',
            interpolated linearly from their own stamps to these.
        vel_ticks_per_s: velocity (n,) (ticks/s).
        applied_volts: p * V_batt (n,) (V).
        window_s: the three-term fit's window (s).
        source: the log's file.
        ka_given: ``three_term``'s k_A was given (``known_ka``), not fitted.
    """

    two_term: FeedforwardFit
    three_term: FeedforwardFit | None
    three_term_reason: str
    kept: np.ndarray
    t_s: np.ndarray
    vel_ticks_per_s: np.ndarray
    applied_volts: np.ndarray
    window_s: float
    source: str = ""
    ka_given: bool = False


def fit_forward(
    log: RampLog,
    *,
    min_speed_fraction: float = 0.05,
    max_power: float = 0.99,
    window_s: float = 0.25,
    require_ka: bool = False,
    known_ka: float | None = None,
) -> ForwardFit:
    """k_S, k_V and, where the data can tell it, k_A from a forward-ramp log (module docstring, (1), (2)).

    Args:
        log: a forward ramp (:func:`~basebot_plan.tune.data.read_ramp_log`); velocities and positions are
            the means of its encoders', the power the mean of its motors' (all equal on a ramp).
        min_speed_fraction: samples slower than this fraction of the fastest are dropped, in [0, 1).
        max_power: samples with |p| at or above this are dropped as saturated (0..1].
        window_s: the three-term fit's integration window (s), > 0; long enough that a tick of position
            and 20 ticks/s of velocity are small against the window's motion.
        require_ka: raise instead of returning ``three_term = None``.
        known_ka: k_A (V per tick/s^2, >= 0) measured another way (a step test, a FlightRecorder log,
            the robot file): the windowed fit (2) then fits k_S and k_V with k_A a moved to the measured
            side (``three_term`` holds it, with this k_A). For the steady ramp that cannot tell k_A, this
            removes the bias the two-term fit puts into k_S.

    Raises:
        ParameterError: bad arguments; not a forward ramp; too few kept samples; no motion; velocity
            that hardly varies (k_V cannot be told from k_S); k_V <= 0 (an encoder reversed, or power and
            velocity in opposite directions); with ``require_ka``, acceleration k_A cannot be told from.
    """
    if not isinstance(log, RampLog):
        raise ParameterError(f"log must be a RampLog, got {type(log).__name__}")
    if log.kind != "forward-ramp":
        raise ParameterError(f"log must be a forward-ramp log, got a {log.kind} log ({log.source})")
    for name, value, ok, expected in (
        ("min_speed_fraction", min_speed_fraction, lambda x: 0.0 <= x < 1.0, "in [0, 1)"),
        ("max_power", max_power, lambda x: 0.0 < x <= 1.0, "in (0, 1]"),
        ("window_s", window_s, lambda x: 0.0 < x < math.inf, "finite and > 0"),
    ):
        if isinstance(value, bool) or not isinstance(value, int | float) or not ok(value):
            raise ParameterError(f"{name} must be {expected}, got {value!r}")
    if known_ka is not None:
        known_ka = nonnegative_scalar(known_ka, "known_ka")
    encoders = log.group("forward") or log.encoders
    if not encoders:
        raise LogFormatError(f"{log.source}: no forward encoder")
    # every signal at its own stamps (module docstring, "Timing"): pairing by index would read the few
    # milliseconds between the robot's calls into k_A
    t = encoders[0].t_s
    x = np.mean([np.interp(t, e.t_s, e.pos_ticks) for e in encoders], axis=0)
    v = np.mean([np.interp(t, e.t_s, e.vel_ticks_per_s) for e in encoders], axis=0)
    p, volts, volts_integral = applied_volts(log, t)

    speed_max = float(np.max(np.abs(v)))
    if speed_max == 0.0:
        raise ParameterError(f"{log.source}: no motion: every velocity is 0 (encoders not connected?)")
    kept = (np.abs(v) >= min_speed_fraction * speed_max) & (np.abs(v) > 0.0) & (np.abs(p) < max_power)
    if kept.sum() < MIN_FIT_SAMPLES:
        raise ParameterError(
            f"{log.source}: {int(kept.sum())} samples moving faster than {min_speed_fraction:g} of the top "
            f"speed {speed_max:.0f} ticks/s below power {max_power:g}; need {MIN_FIT_SAMPLES}"
        )
    if np.std(v[kept]) < 0.01 * speed_max:
        raise ParameterError(
            f"{log.source}: too little change of speed (std {np.std(v[kept]):.1f} ticks/s of a top speed "
            f"{speed_max:.0f}): k_V cannot be told from k_S; ramp the power"
        )
    sign = np.sign(v)
    two = feedforward_lstsq(np.column_stack([sign[kept], v[kept]]), volts[kept], log.source)
    two = dataclasses.replace(two, row_t_s=t[kept])

    three, reason = three_term_fit(t, x, v, sign, volts, kept, window_s, log.source, volts_integral, known_ka)
    if three is None and require_ka:
        raise ParameterError(f"{log.source}: k_A cannot be fitted: {reason}")
    return ForwardFit(
        two, three, reason, kept, t, v, volts, float(window_s), log.source, known_ka is not None
    )


def applied_volts(log: RampLog, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The commanded power, the applied volts p V_batt and their integral from t_s[0], at times t_s (n,)
    (s), increasing (module docstring, "Timing").

    Each loop k writes the powers p_k at w_k (:attr:`RampLog.power_times`) and reads the battery V_k
    under them; p_k V_k acts from w_k to the next write (a zero-order hold, :func:`held_volts`), so its
    integral is exact and piecewise linear. Before the first write the power is that write's.

    Returns:
        ``(power, volts, volts_integral)``, each (n,): p and p V_batt of the last write at or before
        each time (V), and int_{t_0}^t p V_batt (V s).
    """
    w = log.power_times
    p = log.power.mean(axis=1)
    u = p * log.voltage_volts
    k = np.clip(np.searchsorted(w, t_s, side="right") - 1, 0, w.size - 1)
    longest = float(np.max(np.diff(t_s))) + 1.0  # every interval is a loop: a ramp logs every write
    means = held_volts(t_s, w, u, longest)[:, 0]
    return p[k], u[k], np.concatenate([[0.0], np.cumsum(means * np.diff(t_s))])


def held_volts(
    t_s: np.ndarray, write_t_s: np.ndarray, write_volts: np.ndarray, max_hold_s: float
) -> np.ndarray:
    """Mean applied volts over each interval [t_k, t_{k+1}] of the sample times, from held writes.

    A write of volts c_i at w_i acts until the next write. Interval k is known when a write lies in
    [t_k, t_{k+1}) and t_{k+1} - t_k <= ``max_hold_s`` (a loop); before its first write the volts are
    the previous write's where that one lies in the previous interval and that is a loop too (for
    k = 0: within t_1 - t_0 before t_0), else the first write's (module doc). Exact for a log of every
    write.

    Args:
        t_s: sample times (n,) (s), strictly increasing, n >= 2.
        write_t_s: write times (m,) (s), never decreasing.
        write_volts: the volts of each write (m,) or (m, q) (V).
        max_hold_s: the longest interval counted as one loop (s), > 0.

    Returns:
        (n - 1, q) mean volts per interval (V), NaN where unknown.

    Raises:
        ParameterError: values that are not finite, shapes that do not match, times out of order.
    """
    t = finite_array(t_s, "t_s")
    w = finite_array(write_t_s, "write_t_s")
    c = finite_array(write_volts, "write_volts")
    max_hold_s = positive_scalar(max_hold_s, "max_hold_s")
    if t.ndim != 1 or t.size < 2 or not np.all(np.diff(t) > 0.0):
        raise ParameterError(f"t_s must be 1-D, strictly increasing, of length >= 2, got shape {t.shape}")
    if w.ndim != 1 or c.shape[:1] != w.shape or c.ndim > 2 or np.any(np.diff(w) < 0.0):
        raise ParameterError(
            f"write_t_s must be 1-D and never decrease, write_volts (m,) or (m, q) with m = its length; "
            f"got shapes {w.shape} and {c.shape}"
        )
    c = c.reshape(w.size, -1)
    dt = np.diff(t)
    n, q = t.size, c.shape[1]
    integral = np.zeros((n - 1, q))
    k = np.searchsorted(t, w, side="right") - 1  # t_k <= w_i < t_{k+1}
    inside = (k >= 0) & (k <= n - 2)
    ends = np.minimum(np.append(w[1:], np.inf), t[np.clip(k + 1, 0, n - 1)])
    np.add.at(integral, k[inside], c[inside] * (ends - w)[inside, None])
    first = np.searchsorted(w, t[:-1], side="left")
    known = (np.searchsorted(w, t[1:], side="left") > first) & (dt <= max_hold_s)
    rows = np.flatnonzero(known)
    f = first[rows]
    # the loop before interval k: [t_{k-1}, t_k), or one as long as the first before t_0
    loop_start = np.concatenate([[t[0] - dt[0]], t[:-2]])[rows]
    loop_before = np.concatenate([[True], dt[:-1] <= max_hold_s])[rows]
    previous = (f >= 1) & (w[np.maximum(f - 1, 0)] >= loop_start) & loop_before
    before = np.where(previous[:, None], c[np.maximum(f - 1, 0)], c[f])
    integral[rows] += before * (w[f] - t[rows])[:, None]
    out = np.full((n - 1, q), np.nan)
    out[rows] = integral[rows] / dt[rows, None]
    return out


def window_indices(t_s: np.ndarray, kept: np.ndarray, window_s: float) -> tuple[np.ndarray, np.ndarray]:
    """The windows [t_i, t_j] of the windowed fits, t_j the first time >= t_i + ``window_s``, that end
    inside the data and hold only kept samples: their start and end indices (rows,), (rows,). A window
    too short to tell from its start in float arithmetic (t_i + window_s == t_i) is none."""
    i = np.arange(t_s.size)
    j = np.searchsorted(t_s, t_s + window_s)
    ok = (j < t_s.size) & (j > i)
    i, j = i[ok], j[ok]
    dropped = np.concatenate([[0], np.cumsum(~kept)])
    ok = (dropped[j + 1] - dropped[i]) == 0
    return i[ok], j[ok]


def three_term_fit(
    t, x, v, sign, volts, kept, window_s, source, volts_integral=None, known_ka=None
) -> tuple[FeedforwardFit | None, str]:
    """Fit (2) over windows [t_i, t_j], t_j the first time >= t_i + window_s; the volts' integral from
    ``volts_integral`` (n,) where given (:func:`applied_volts`), else the trapezoid rule on ``volts``.
    With ``known_ka``, k_A a is moved to the measured side and only k_S, k_V are fitted."""
    i, j = window_indices(t, kept, window_s)
    if i.size < MIN_FIT_SAMPLES:
        return None, f"{i.size} windows of {window_s:g} s hold only kept samples; need {MIN_FIT_SAMPLES}"
    span = t[j] - t[i]
    rows = np.column_stack(
        [trapezoid_integrals(t, sign, i, j) / span, (x[j] - x[i]) / span, (v[j] - v[i]) / span]
    )
    if volts_integral is None:
        y = trapezoid_integrals(t, volts, i, j) / span
    else:
        y = (volts_integral[j] - volts_integral[i]) / span
    if known_ka is not None:
        two = feedforward_lstsq(rows[:, :2], y - known_ka * rows[:, 2], source)
        fit = dataclasses.replace(
            two,
            ka_volts_per_tick_per_s2=float(known_ka),
            r_squared=r_squared(y, two.residuals_volts),
            row_t_s=0.5 * (t[i] + t[j]),
        )
        return fit, ""
    accel = rows[:, 2]
    basis = rows[:, :2]
    left = accel - basis @ np.linalg.lstsq(basis, accel, rcond=None)[0]
    independent = float(left @ left / max(((accel - accel.mean()) ** 2).sum(), np.finfo(float).tiny))
    if not np.any(accel) or independent < MIN_INDEPENDENT_ACCEL:
        return None, (
            f"the acceleration is {independent:.2%} independent of velocity and direction (need "
            f"{MIN_INDEPENDENT_ACCEL:.0%}): a steady ramp reads k_A a as k_S; include the ramp's start or "
            "its cap, or use ManualFeedforwardTuner"
        )
    fit = dataclasses.replace(feedforward_lstsq(rows, y, source, with_ka=True), row_t_s=0.5 * (t[i] + t[j]))
    ka = fit.ka_volts_per_tick_per_s2
    # sliding windows overlap: about (samples per window) rows share each sample, so the rows carry that
    # many times fewer independent errors than their count
    per_window = float(np.mean(j - i))
    sigma2 = float(fit.residuals_volts @ fit.residuals_volts) / max(rows.shape[0] - 3, 1)
    std_error = math.sqrt(sigma2 * per_window * np.linalg.pinv(rows.T @ rows)[2, 2])
    if not ka > 0.0 or std_error > MAX_KA_REL_STD_ERROR * ka:
        return None, (
            f"k_A came out {ka:.3g} +- {std_error:.2g} V per tick/s^2 (need > 0 within "
            f"{MAX_KA_REL_STD_ERROR:.0%}): the acceleration varies too little against the noise; include "
            "the ramp's start or its cap, or use ManualFeedforwardTuner"
        )
    return fit, ""


def trapezoid_integrals(t: np.ndarray, f: np.ndarray, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """Trapezoid integrals of f (n,) over [t_i, t_j] (k,)."""
    cumulative = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(t))])
    return cumulative[j] - cumulative[i]


def r_squared(y: np.ndarray, residuals: np.ndarray) -> float:
    """1 - sum(residuals^2) / sum((y - mean y)^2), ``nan`` where y is constant."""
    total = float(((y - y.mean()) ** 2).sum())
    return 1.0 - float(residuals @ residuals) / total if total > 0.0 else math.nan


def feedforward_lstsq(a: np.ndarray, y: np.ndarray, source: str, *, with_ka: bool = False) -> FeedforwardFit:
    """The least-squares fit of y = a @ (k_S, k_V[, k_A]): rows ``a`` (rows, 2) or, ``with_ka``, (rows, 3)
    against volts ``y`` (rows,) (V), refused where k_V <= 0 (naming ``source``)."""
    coef = np.linalg.lstsq(a, y, rcond=None)[0]
    residuals = y - a @ coef
    if coef[1] <= 0.0:
        raise ParameterError(
            f"{source}: k_V came out {coef[1]:.3g} V per tick/s, not positive: is an encoder reversed, "
            "or the power and the velocity of opposite signs?"
        )
    return FeedforwardFit(
        ks_volts=float(coef[0]),
        kv_volts_per_tick_per_s=float(coef[1]),
        ka_volts_per_tick_per_s2=float(coef[2]) if with_ka else None,
        r_squared=r_squared(y, residuals),
        residuals_volts=residuals,
    )
