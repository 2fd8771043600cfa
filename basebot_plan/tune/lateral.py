"""The lateral-ramp fit: lateralInPerTick from a lateral-ramp log.

RoadRunner's LateralRampLogger strafes left on the ramp p = min(0.1 t, 0.9): FL -p, BL +p, FR +p, BR -p.
By the project's kinematics (docs/design.md §3, reference §4.4 eq. 38 with RoadRunner's lateral multiplier
m = inPerTick / lateralInPerTick) each wheel then turns at m v_y / inPerTick = v_y / lateralInPerTick
ticks/s, while the perpendicular dead wheel reads v_y / inPerTick (reference §4.7, no rotation). So

    v_y = lateralInPerTick * w,        v_y = inPerTick * (perp wheel velocity)                      (1)

with v_y the robot's lateral speed (in/s) and w the wheels' speed (ticks/s). The wheels obey the
feedforward model (reference §4.2.1, Appendix B.1; the plant of ``drive/sim.py``) in tick units,

    u = k_S sign(w) + k_V w + k_A dw/dt,       u = V_batt * mean_k(s_k p_k)                          (2)

where u is the strafe component of the applied volts (s = -1, +1, +1, -1 for FL, BL, FR, BR; the model
is linear, so the strafe component of the wheel speeds obeys (2) with it, exactly). RoadRunner's page
regresses v_y on (u - k_S) / k_V, leaving out k_A dw/dt: on the 0.1/s ramp that reads
lateralInPerTick about 1.4 % low on the tuned robot (4 % with three times its k_A). Multiplying (2) by
lateralInPerTick / k_V and using (1) moves the acceleration to the measured side, where it needs no
lateralInPerTick:

    v_y + tau dv_y/dt = lateralInPerTick * (u - k_S sign(v_y)) / k_V,       tau = k_A / k_V (s)       (3)

Integrated over windows [t_i, t_j] of ``window_s`` and divided by their length T (as the forward fit's
three-term fit, no differentiation of noisy data: positions integrate v_y, velocities dv_y/dt):

    y = ((Y_j - Y_i) + tau (v_y,j - v_y,i)) / T   (in/s)
    x = (int u dt - k_S int sign(v_y) dt) / (k_V T)   (ticks/s, the wheel speed the volts hold)      (4)

and lateralInPerTick is the slope of y = lateralInPerTick * x, exact least squares through the origin
(``numpy.linalg.lstsq``; the page's slope, without its rounding). x comes from the commanded powers and
the battery voltage, y from the encoder, so the noise is in y, as least squares assumes.

Kept samples (the forward fit's rule): |v_y| >= ``min_speed_fraction`` * max |v_y| (drops the start of
the ramp, below k_S, and the stop) and every |p_k| < ``max_power`` (drops saturation); a window is used
when it holds only kept samples. One direction suffices: the line passes through the origin.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._checks import positive_scalar
from ..errors import ParameterError
from ..params import FeedforwardParams
from .data import RampLog
from .forward import MIN_FIT_SAMPLES, ForwardFit, r_squared, trapezoid_integrals, window_indices

#: Strafe sign of each lateral-ramp power (LateralRampLogger: FL -p, BL +p, FR +p, BR -p).
LATERAL_POWER_SIGNS = {
    "frontLeftPower": -1.0,
    "backLeftPower": 1.0,
    "frontRightPower": 1.0,
    "backRightPower": -1.0,
}


@dataclass(frozen=True)
class SlopeFit:
    """A least-squares line through the origin, y = slope * x, one row per window.

    The fit that holds it says what x and y are and their units.

    Attributes:
        slope: the fitted slope (y's unit per x's unit).
        r_squared: 1 - sum(residuals^2) / sum((y - mean y)^2) (``nan`` where y is constant).
        t_s: each window's mid time (rows,) (s), for a plot against time.
        x: the regressor (rows,).
        y: the fitted quantity (rows,).
        fitted: slope * x (rows,).
        residuals: y - fitted (rows,).
    """

    slope: float
    r_squared: float
    t_s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    fitted: np.ndarray
    residuals: np.ndarray


@dataclass(frozen=True)
class LateralFit:
    """:func:`fit_lateral`'s result.

    Attributes:
        fit: the fit of (4): x the wheel speed the volts hold (ticks/s), y the robot's lag-corrected lateral
            speed (in/s), slope lateralInPerTick (in per tick).
        kept: which samples the windows use (n,).
        t_s: sample times (n,) (s).
        vel_in_per_s: the robot's lateral speed, inPerTick times the perp wheels' mean velocity (n,) (in/s).
        applied_volts: u of (2), the strafe component of the applied volts (n,) (V).
        in_per_tick: the inPerTick used (in per tick).
        window_s: the windows' length (s).
    """

    fit: SlopeFit
    kept: np.ndarray
    t_s: np.ndarray
    vel_in_per_s: np.ndarray
    applied_volts: np.ndarray
    in_per_tick: float
    window_s: float

    @property
    def lateral_in_per_tick(self) -> float:
        """lateralInPerTick (in per tick), the robot file's ``[drive] lateral_in_per_tick``."""
        return self.fit.slope

    @property
    def lateral_multiplier(self) -> float:
        """RoadRunner's lateral multiplier m = inPerTick / lateralInPerTick (docs/design.md §3)."""
        return self.in_per_tick / self.fit.slope


def fit_lateral(
    log: RampLog,
    feedforward: FeedforwardParams | ForwardFit,
    *,
    in_per_tick: float,
    min_speed_fraction: float = 0.05,
    max_power: float = 0.99,
    window_s: float = 0.25,
) -> LateralFit:
    """lateralInPerTick from a lateral-ramp log (module docstring, (1)-(4)).

    Args:
        log: a lateral ramp (:func:`~basebot_plan.tune.data.read_ramp_log`); the perp encoders' mean is the
            lateral motion.
        feedforward: k_S, k_V, k_A in tick units: the robot file's ``[feedforward]``
            (:class:`~basebot_plan.params.FeedforwardParams`) or a
            :func:`~basebot_plan.tune.forward.fit_forward` result (its best fit; a two-term fit has no k_A,
            taken as 0: its k_S already holds k_A times the acceleration of the same ramp).
        in_per_tick: inPerTick (in per tick, > 0), from the forward push test.
        min_speed_fraction: samples slower than this fraction of the fastest are dropped, in [0, 1).
        max_power: samples where any |p| is at or above this are dropped as saturated, in (0, 1].
        window_s: the windows' length (s), > 0.

    Returns:
        A :class:`LateralFit`.

    Raises:
        ParameterError: bad arguments; not a lateral ramp; no perp encoder; no motion; saturated
            throughout; too few kept samples or windows; volts that never exceed k_S; a slope <= 0 (the
            perp encoder reversed, or the robot strafing right).
    """
    ks, kv, ka = check_ramp_args(log, "lateral-ramp", feedforward, min_speed_fraction, max_power, window_s)
    in_per_tick = positive_scalar(in_per_tick, "in_per_tick")
    perp = log.group("perp")
    if not perp:
        raise ParameterError(
            f"{log.source}: no perp encoder: the lateral ramp needs a perpendicular dead wheel"
        )
    unknown = [name for name in log.power_names if name not in LATERAL_POWER_SIGNS]
    if unknown:
        raise ParameterError(
            f"{log.source}: power '{unknown[0]}' is not a lateral-ramp power "
            f"({', '.join(LATERAL_POWER_SIGNS)})"
        )
    signs = np.array([LATERAL_POWER_SIGNS[name] for name in log.power_names])
    volts = log.voltage_volts * (log.power @ signs) / signs.size
    t = log.t_s
    t_enc = perp[0].t_s
    pos_in = in_per_tick * np.mean([e.pos_ticks for e in perp], axis=0)
    vel = in_per_tick * np.mean([e.vel_ticks_per_s for e in perp], axis=0)

    kept = kept_samples(vel, log.power, min_speed_fraction, max_power, log.source, "lateral speed")
    i, j = kept_windows(t, kept, window_s, log.source)
    sign = np.sign(vel)
    x = (trapezoid_integrals(t, volts, i, j) - ks * trapezoid_integrals(t, sign, i, j)) / (kv * (t[j] - t[i]))
    if not np.any(x > 0.0):
        raise ParameterError(
            f"{log.source}: the strafe volts never exceed k_S = {ks:g} V in the kept windows: the "
            "feedforward says the wheels do not turn; check feedforward"
        )
    span = t_enc[j] - t_enc[i]
    y = ((pos_in[j] - pos_in[i]) + (ka / kv) * (vel[j] - vel[i])) / span
    fit = slope_through_origin(x, y, 0.5 * (t[i] + t[j]))
    if not fit.slope > 0.0:
        raise ParameterError(
            f"{log.source}: lateralInPerTick came out {fit.slope:.3g}, not positive: is the perp encoder "
            "reversed, or did the robot strafe right? (the lateral ramp strafes left)"
        )
    return LateralFit(fit, kept, t, vel, volts, in_per_tick, float(window_s))


def check_ramp_args(
    log: object,
    kind: str,
    feedforward: object,
    min_speed_fraction: object,
    max_power: object,
    window_s: object,
    fraction_name: str = "min_speed_fraction",
) -> tuple[float, float, float]:
    """Check a ramp fit's common arguments; return the feedforward's (k_S, k_V, k_A) in tick units.

    ``feedforward`` is a :class:`~basebot_plan.params.FeedforwardParams` or a ``ForwardFit`` (its
    best fit, k_A = 0 without one); ``fraction_name`` names the speed fraction in messages.

    Raises:
        ParameterError: ``log`` not a :class:`RampLog` of ``kind``; a bad feedforward, fraction, power or
            window.
    """
    if not isinstance(log, RampLog):
        raise ParameterError(f"log must be a RampLog, got {type(log).__name__}")
    if log.kind != kind:
        raise ParameterError(f"log must be a {kind} log, got a {log.kind} log ({log.source})")
    for name, value, ok, expected in (
        (fraction_name, min_speed_fraction, lambda v: 0.0 <= v < 1.0, "in [0, 1)"),
        ("max_power", max_power, lambda v: 0.0 < v <= 1.0, "in (0, 1]"),
        ("window_s", window_s, lambda v: 0.0 < v < math.inf, "finite and > 0"),
    ):
        if isinstance(value, bool) or not isinstance(value, int | float) or not ok(value):
            raise ParameterError(f"{name} must be {expected}, got {value!r}")
    if isinstance(feedforward, FeedforwardParams):
        return (
            feedforward.ks_volts,
            feedforward.kv_volts_per_tick_per_s,
            feedforward.ka_volts_per_tick_per_s2,
        )
    if isinstance(feedforward, ForwardFit):
        ka = feedforward.ka_volts_per_tick_per_s2
        return feedforward.ks_volts, feedforward.kv_volts_per_tick_per_s, 0.0 if ka is None else ka
    raise ParameterError(
        f"feedforward must be a FeedforwardParams (the robot file's [feedforward]) or a ForwardFit "
        f"(fit_forward's result), got {type(feedforward).__name__}"
    )


def kept_samples(
    speed: np.ndarray, power: np.ndarray, min_speed_fraction: float, max_power: float, source: str, what: str
) -> np.ndarray:
    """The exclusion rule (module docstring): moving at ``min_speed_fraction`` of the top ``speed`` (n,), and
    every power of the row of ``power`` (n, m) below ``max_power``; ``what`` names the speed in messages.

    Raises:
        ParameterError: no motion; saturated throughout; fewer than ``MIN_FIT_SAMPLES`` kept.
    """
    top = float(np.max(np.abs(speed)))
    if top == 0.0:
        raise ParameterError(f"{source}: no motion: the {what} is 0 throughout (encoders not connected?)")
    unsaturated = np.max(np.abs(power), axis=1) < max_power
    if not np.any(unsaturated):
        raise ParameterError(
            f"{source}: saturated throughout: every sample has a power at or above {max_power:g}; "
            "ramp the power"
        )
    kept = (np.abs(speed) >= min_speed_fraction * top) & (np.abs(speed) > 0.0) & unsaturated
    if kept.sum() < MIN_FIT_SAMPLES:
        raise ParameterError(
            f"{source}: {int(kept.sum())} samples with the {what} above {min_speed_fraction:g} of its top "
            f"{top:.3g} and power below {max_power:g}; need {MIN_FIT_SAMPLES} (too little motion)"
        )
    return kept


def kept_windows(
    t_s: np.ndarray, kept: np.ndarray, window_s: float, source: str
) -> tuple[np.ndarray, np.ndarray]:
    """Windows [t_i, t_j], t_j the first time >= t_i + ``window_s``, that end inside the data and hold only
    kept samples: their start and end indices (rows,), (rows,).

    Raises:
        ParameterError: fewer than ``MIN_FIT_SAMPLES`` windows.
    """
    i, j = window_indices(t_s, kept, window_s)
    if i.size < MIN_FIT_SAMPLES:
        raise ParameterError(
            f"{source}: {i.size} windows of {window_s:g} s hold only kept samples; need "
            f"{MIN_FIT_SAMPLES} (too little motion, or a shorter window_s)"
        )
    return i, j


def slope_through_origin(x: np.ndarray, y: np.ndarray, t_s: np.ndarray) -> SlopeFit:
    """The least-squares slope of y = slope * x over rows (rows,) (``numpy.linalg.lstsq``, exact), with
    window times ``t_s`` (rows,) for the plot."""
    slope = float(np.linalg.lstsq(x[:, None], y, rcond=None)[0][0])
    fitted = slope * x
    residuals = y - fitted
    return SlopeFit(slope, r_squared(y, residuals), t_s, x, y, fitted, residuals)
