"""Limelight targeting: steering assist, combined rotation, target area -> motor speed (reference §2).

The Limelight reports t_x (deg, horizontal offset of the target from the crosshair, within the
+-t_x,max = +-27.25 deg field of view) and t_a (target area, percent of the image, 0-100). From them::

    r_mod       = t_x / t_x,max * k_steer            (eq. 16; k_steer 0.8 single, 0.4 dual driver)
    omega_total = -right_stick_x * k_turn + r_mod     (eq. 17-18)
    v_motor     = A exp(B t_a) + C                    (eq. 19, tuned: eq. 21)

The rotation command and v_motor are in the robot code's normalised units (the reference gives none;
the tuned curve spans about 0.49-0.72, a motor power fraction), not rad/s. Tuned values come from
:class:`~basebot_plan.params.VisionParams`. Every function takes scalars or broadcasting arrays
(samples first) and returns a float for scalar input, else an array of the broadcast shape.

t_x beyond the field of view is clipped to +-t_x,max, not treated as "no target": a real Limelight
never reports such a value, so clipping changes nothing on camera data, while a t_x computed from
geometry (a simulated camera, a planned heading) keeps steering toward the target with the assist
saturated at k_steer, and the command stays continuous in t_x. "No target" is said explicitly by
passing ``tx_deg=None`` to :func:`combined_rotation`.

Bad input is a :class:`~basebot_plan.errors.ParameterError` naming the argument: values that are not
numbers (strings, bools, ragged lists), NaN or infinity, a curve whose value overflows, and fits with
speeds beyond +-:data:`MAX_FIT_SPEED` or more than :data:`MAX_FIT_SAMPLES` samples.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._checks import finite_array, finite_scalar, params_or_default, scalar_or_array
from ..errors import ParameterError, SolverError
from ..params import VisionParams

_MODES = ("single", "dual")
_TA_MAX_PERCENT = 100.0
_MIN_FIT_SAMPLES = 3
MAX_FIT_SAMPLES = 100_000
"""Most samples :func:`fit_empirical_curve` takes (its initial grid holds 60 x N values)."""
MAX_FIT_SPEED = 1e6
"""Largest |speed| :func:`fit_empirical_curve` takes (a motor power is within 1, ticks/s within 1e4)."""
# Initial guesses for the decay rate, as B * (span of t_a): a coarse grid wide enough for any curve
# that changes over the sampled range. An even count keeps B = 0 (an unidentifiable constant) out.
_DECAY_GRID = np.linspace(-15.0, 15.0, 60)
_IPOPT_OPTIONS = {"print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes"}


@dataclass(frozen=True)
class CurveFit:
    """A least-squares fit of v_motor = a exp(b t_a) + c (eq. 19) to measured samples.

    Attributes:
        a: amplitude A (speed units).
        b: decay rate B (per percent of target area).
        c: offset C (speed units).
        residual_rms: sqrt(mean((model - speed)^2)) over the samples (speed units).
        n_samples: number of samples fitted.
        solver_status: IPOPT's return status.
    """

    a: float
    b: float
    c: float
    residual_rms: float
    n_samples: int
    solver_status: str


def _vision(vision: VisionParams | None) -> VisionParams:
    return params_or_default(vision, VisionParams, "vision")


def _steer_gain(mode: str, vision: VisionParams) -> float:
    if not isinstance(mode, str) or mode not in _MODES:
        raise ParameterError(f"mode must be one of {_MODES}, got {mode!r}")
    return vision.steer_gain_single if mode == "single" else vision.steer_gain_dual


def _target_area(ta_percent: object) -> np.ndarray:
    ta = finite_array(ta_percent, "ta_percent")
    if np.any((ta < 0.0) | (ta > _TA_MAX_PERCENT)):
        bad = ta[(ta < 0.0) | (ta > _TA_MAX_PERCENT)].flat[0]
        raise ParameterError(f"ta_percent must be within [0, {_TA_MAX_PERCENT:g}] %, got {bad}")
    return ta


def _r_mod(tx_deg: object, mode: str, vision: VisionParams) -> np.ndarray:
    gain = _steer_gain(mode, vision)
    tx = finite_array(tx_deg, "tx_deg")
    tx_max = vision.tx_max_deg
    return np.clip(tx, -tx_max, tx_max) * (gain / tx_max)


def steering_assist(
    tx_deg: float | np.ndarray, *, mode: str = "single", vision: VisionParams | None = None
) -> float | np.ndarray:
    """Rotation modifier r_mod = t_x / t_x,max * k_steer (eq. 16).

    Args:
        tx_deg: horizontal target offset t_x (deg), shape (...); clipped to +-t_x,max (module docstring).
        mode: ``"single"`` (k_steer = steer_gain_single, 0.8) or ``"dual"`` driver (steer_gain_dual, 0.4).
        vision: t_x,max and the gains; the tuned values by default.

    Returns:
        r_mod in [-k_steer, k_steer], shape (...).
    """
    vision = _vision(vision)
    return scalar_or_array(_r_mod(tx_deg, mode, vision))


def combined_rotation(
    right_stick_x: float | np.ndarray,
    tx_deg: float | np.ndarray | None = None,
    *,
    mode: str = "single",
    vision: VisionParams | None = None,
) -> float | np.ndarray:
    """omega_total = -right_stick_x * k_turn + r_mod (eq. 17-18).

    Args:
        right_stick_x: the driver's right stick x in [-1, 1] (right positive), shape (...).
        tx_deg: t_x (deg) broadcasting against the stick, or ``None`` when no target is seen (r_mod = 0).
        mode: ``"single"`` or ``"dual"`` driver, choosing k_steer as in :func:`steering_assist`.
        vision: k_turn, t_x,max and the gains; the tuned values by default.

    Returns:
        The rotation command (normalised units, CCW positive), shape of the broadcast inputs.
    """
    vision = _vision(vision)
    stick = finite_array(right_stick_x, "right_stick_x")
    outside = np.abs(stick) > 1.0
    if np.any(outside):
        raise ParameterError(f"right_stick_x must be within [-1, 1], got {stick[outside].flat[0]}")
    omega_driver = -stick * vision.turn_gain
    if tx_deg is None:
        _steer_gain(mode, vision)  # a bad mode is an error even while no target is seen
        return scalar_or_array(omega_driver)
    r_mod = _r_mod(tx_deg, mode, vision)
    try:
        return scalar_or_array(omega_driver + r_mod)
    except ValueError as exc:
        raise ParameterError(
            f"tx_deg must broadcast against right_stick_x {stick.shape}, got shape {r_mod.shape}"
        ) from exc


def empirical_motor_speed(
    ta_percent: float | np.ndarray,
    *,
    a: float | None = None,
    b: float | None = None,
    c: float | None = None,
    vision: VisionParams | None = None,
) -> float | np.ndarray:
    """v_motor = A exp(B t_a) + C (eq. 19; with the tuned A, B, C this is eq. 21).

    Args:
        ta_percent: target area t_a (percent of the image, 0-100), shape (...).
        a, b, c: A, B, C overriding the ones in ``vision`` (e.g. a :class:`CurveFit`'s).
        vision: the tuned curve by default (A 0.2273, B -0.868, C 0.49).

    Returns:
        v_motor (the robot code's speed units), shape (...).

    Raises:
        ParameterError: t_a outside [0, 100] or not finite, a, b or c not a finite number, or a v_motor
            that overflows.
    """
    vision = _vision(vision)
    ta = _target_area(ta_percent)
    a = vision.curve_a if a is None else finite_scalar(a, "a")
    b = vision.curve_b if b is None else finite_scalar(b, "b")
    c = vision.curve_c if c is None else finite_scalar(c, "c")
    with np.errstate(all="ignore"):
        speed = np.asarray(a * np.exp(b * ta) + c)
    if not np.all(np.isfinite(speed)):
        bad = np.broadcast_to(ta, speed.shape)[~np.isfinite(speed)].flat[0]
        raise ParameterError(
            f"v_motor = a exp(b t_a) + c is not finite for a={a:g}, b={b:g}, c={c:g} at ta_percent={bad:g}: "
            f"a, b or c is too large"
        )
    return scalar_or_array(speed)


def _initial_guess(t: np.ndarray, v: np.ndarray, span: float) -> tuple[float, float, float]:
    """Best (a', b, c) on a grid of b, with a' and c by linear least squares for each b (t shifted)."""
    b = _DECAY_GRID / span
    e = np.exp(b[:, None] * t[None, :])
    e_mean = e.mean(axis=1)
    e_dev = e - e_mean[:, None]
    v_dev = v - v.mean()
    a = (e_dev @ v_dev) / np.einsum("kn,kn->k", e_dev, e_dev)
    c = v.mean() - a * e_mean
    sse = np.sum((a[:, None] * e + c[:, None] - v[None, :]) ** 2, axis=1)
    k = int(np.argmin(sse))
    return float(a[k]), float(b[k]), float(c[k])


def fit_empirical_curve(ta_percent: np.ndarray, speed: np.ndarray) -> CurveFit:
    """Least-squares fit of eq. 19, v = A exp(B t_a) + C, to measured (t_a, speed) samples (§2.4).

    Minimises sum((A exp(B t_a) + C - speed)^2) with IPOPT (casadi ``Opti``), written with t_a shifted by
    its minimum t0 for conditioning (A = A' exp(-B t0)) and started from the best point of a coarse grid
    over B, where A' and C follow by linear least squares.

    Args:
        ta_percent: target areas (percent, 0-100), shape (N,), 3 <= N <= MAX_FIT_SAMPLES, not all equal.
        speed: the motor speed that scored from each, shape (N,), within +-MAX_FIT_SPEED.

    Raises:
        ParameterError: fewer than 3 or more than MAX_FIT_SAMPLES samples, mismatched or non-1-D shapes,
            values that are not numbers, NaN/inf, t_a out of range or constant, a speed beyond
            MAX_FIT_SPEED.
        SolverError: IPOPT did not converge (its return status; last iterate as {"a", "b", "c"}).
    """
    ta = _target_area(ta_percent)
    v = finite_array(speed, "speed", max_abs=MAX_FIT_SPEED)
    if ta.ndim != 1 or v.shape != ta.shape:
        raise ParameterError(
            f"ta_percent and speed must be 1-D of the same length, got shapes {ta.shape} and {v.shape}"
        )
    if ta.size < _MIN_FIT_SAMPLES:
        raise ParameterError(f"ta_percent must have at least {_MIN_FIT_SAMPLES} samples, got {ta.size}")
    if ta.size > MAX_FIT_SAMPLES:
        raise ParameterError(f"ta_percent must have at most {MAX_FIT_SAMPLES} samples, got {ta.size}")
    t0, span = float(ta.min()), float(np.ptp(ta))
    if span == 0.0:
        raise ParameterError(f"ta_percent must not be constant, got every sample = {t0}")
    t = ta - t0
    a0, b0, c0 = _initial_guess(t, v, span)

    import casadi as ca  # here, not at the top: the follower's steering assist needs no solver

    opti = ca.Opti()
    a_shift, b, c = opti.variable(), opti.variable(), opti.variable()
    residual = a_shift * ca.exp(b * ca.DM(t)) + c - ca.DM(v)
    opti.minimize(ca.sumsqr(residual))
    opti.set_initial(a_shift, a0)
    opti.set_initial(b, b0)
    opti.set_initial(c, c0)
    opti.solver("ipopt", dict(_IPOPT_OPTIONS))
    try:
        sol = opti.solve()
    except RuntimeError as exc:
        status = opti.return_status()
        last = {
            "a": float(opti.debug.value(a_shift)) * math.exp(-float(opti.debug.value(b)) * t0),
            "b": float(opti.debug.value(b)),
            "c": float(opti.debug.value(c)),
        }
        raise SolverError(f"fitting eq. 19 to {ta.size} samples failed", status, last) from exc
    b_fit = float(sol.value(b))
    a_fit = float(sol.value(a_shift)) * math.exp(-b_fit * t0)
    c_fit = float(sol.value(c))
    rms = float(np.sqrt(np.mean((a_fit * np.exp(b_fit * ta) + c_fit - v) ** 2)))
    return CurveFit(
        a=a_fit,
        b=b_fit,
        c=c_fit,
        residual_rms=rms,
        n_samples=int(ta.size),
        solver_status=opti.return_status(),
    )
