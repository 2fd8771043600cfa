"""Discrete PID and PIDF controllers (reference §3.1.4 eq. 24, §3.2 eq. 25).

Each class wraps one online loop: call ``update`` once per control cycle with that cycle's period.
The state (integral, last error, filtered derivative) lives in the object; ``reset`` clears it.

Discrete law (eq. 24, with a per-step period so that a jittery loop still integrates time)::

    I[k] = I[k-1] + e[k] * dt[k]                   (eq. 24's  dt * sum_j e[j]  for a constant dt)
    D[k] = (e[k] - e[k-1]) / dt[k]                 (0 on the first update: no derivative kick)
    u[k] = Kp e[k] + Ki I[k] + Kd D[k]

Anti-windup, two mechanisms:

- ``integral_limit`` clamps I to [-limit, limit] (units: error * s).
- Conditional integration (clamping): when this step's ``e * dt`` would push the output beyond
  ``output_min`` / ``output_max``, I grows only as far as puts the output exactly on that limit (and
  never shrinks for it). The controller can still reach its limit, but the integral does not wind up
  past it; it unwinds as soon as the error changes sign.

Optional derivative filter: a first-order low-pass with time constant tau (s), discretised by backward
Euler, ``D[k] = a D[k-1] + (1 - a) raw[k]`` with ``a = tau / (tau + dt)``; tau = 0 is no filter.

An update whose output, integral or derivative would overflow (a huge error or gain, a tiny ``dt_s``)
raises :class:`~basebot_plan.errors.ParameterError` and leaves the state as it was.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from .._checks import finite_scalar, nonnegative_scalar, positive_scalar
from ..errors import ParameterError


def _limit(value: object, name: str) -> float:
    """An output limit: a number (any real, numpy's too, not a bool), possibly infinite, never NaN."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ParameterError(f"{name} must be a number, got {value!r}")
    number = float(value)
    if math.isnan(number):
        raise ParameterError(f"{name} must not be NaN, got {number}")
    return number


class PID:
    """Discrete PID controller on an error signal (reference eq. 24).

    Args:
        kp: K_p, proportional gain (output per unit error), finite and >= 0.
        ki: K_i, integral gain (output per unit error per s), finite and >= 0.
        kd: K_d, derivative gain (output per unit error per 1/s), finite and >= 0.
        output_min: lowest output (may be ``-inf``); the output is clipped to it.
        output_max: highest output (may be ``inf``), above ``output_min``.
        integral_limit: bound on abs(I) in error * s, > 0, or ``None`` for no bound.
        derivative_filter_tau_s: time constant of the derivative low-pass in s (0 = unfiltered).
    """

    def __init__(
        self,
        kp: float,
        ki: float = 0.0,
        kd: float = 0.0,
        *,
        output_min: float = -math.inf,
        output_max: float = math.inf,
        integral_limit: float | None = None,
        derivative_filter_tau_s: float = 0.0,
    ) -> None:
        self.kp = nonnegative_scalar(kp, "kp")
        self.ki = nonnegative_scalar(ki, "ki")
        self.kd = nonnegative_scalar(kd, "kd")
        self.output_min = _limit(output_min, "output_min")
        self.output_max = _limit(output_max, "output_max")
        if not self.output_min < self.output_max:
            raise ParameterError(
                f"output_min must be below output_max ({self.output_max}), got {self.output_min}"
            )
        self.integral_limit = (
            None if integral_limit is None else positive_scalar(integral_limit, "integral_limit")
        )
        self.derivative_filter_tau_s = nonnegative_scalar(derivative_filter_tau_s, "derivative_filter_tau_s")
        self.reset()

    def reset(self) -> None:
        """Forget the integral, the last error and the filtered derivative."""
        self._integral = 0.0
        self._last_error: float | None = None
        self._derivative = 0.0

    @property
    def integral(self) -> float:
        """I, the accumulated sum of e * dt (error * s) after anti-windup."""
        return self._integral

    def update(self, error: float, dt_s: float) -> float:
        """One control step: the output u[k] for error e[k] after a period of ``dt_s`` (> 0) seconds."""
        return self._step(finite_scalar(error, "error"), positive_scalar(dt_s, "dt_s"), 0.0)

    def _step(self, error: float, dt_s: float, offset: float) -> float:
        """Advance the state; ``offset`` (a feedforward term) is added before saturation."""
        if self._last_error is None:
            derivative = 0.0
        else:
            raw = (error - self._last_error) / dt_s
            a = self.derivative_filter_tau_s / (self.derivative_filter_tau_s + dt_s)
            derivative = a * self._derivative + (1.0 - a) * raw
        candidate = self._integral + error * dt_s
        if self.integral_limit is not None:
            candidate = min(max(candidate, -self.integral_limit), self.integral_limit)
        base = self.kp * error + self.kd * derivative + offset
        unclipped = base + self.ki * candidate
        pushes = self.ki * (candidate - self._integral)
        saturating = (unclipped > self.output_max and pushes > 0.0) or (
            unclipped < self.output_min and pushes < 0.0
        )
        if saturating:
            # integrate only up to the limit: the integral that puts the output exactly on it, kept
            # between the old integral and the candidate (never past it, never undone)
            limit = self.output_max if pushes > 0.0 else self.output_min
            low, high = sorted((self._integral, candidate))
            integral = min(max((limit - base) / self.ki, low), high)
        else:
            integral = candidate
        output = base + self.ki * integral
        if not (math.isfinite(output) and math.isfinite(integral) and math.isfinite(derivative)):
            # refuse before the state changes, so the controller stays usable
            raise ParameterError(
                f"error={error:g} with dt_s={dt_s:g} overflows the controller (output {output:g}, "
                f"integral {integral:g}, derivative {derivative:g} with kp={self.kp:g}, ki={self.ki:g}, "
                f"kd={self.kd:g}); the error is too large or dt_s too small"
            )
        self._integral = integral
        self._last_error = error
        self._derivative = derivative
        return min(max(output, self.output_min), self.output_max)


class PIDF:
    """PID on e = r - y plus the feedforward K_f * r (reference eq. 22, 25).

    The output limits and anti-windup apply to the total u = PID(e) + K_f r.

    Args:
        kp, ki, kd: the PID gains, as for :class:`PID`.
        kf: K_f, feedforward gain (output per unit reference), finite and >= 0.
        output_min, output_max, integral_limit, derivative_filter_tau_s: as for :class:`PID`.
    """

    def __init__(
        self,
        kp: float,
        ki: float,
        kd: float,
        kf: float,
        *,
        output_min: float = -math.inf,
        output_max: float = math.inf,
        integral_limit: float | None = None,
        derivative_filter_tau_s: float = 0.0,
    ) -> None:
        self.kf = nonnegative_scalar(kf, "kf")
        self._pid = PID(
            kp,
            ki,
            kd,
            output_min=output_min,
            output_max=output_max,
            integral_limit=integral_limit,
            derivative_filter_tau_s=derivative_filter_tau_s,
        )

    @property
    def pid(self) -> PID:
        """The feedback part (gains, limits and state)."""
        return self._pid

    def reset(self) -> None:
        """Forget the feedback state."""
        self._pid.reset()

    def update(self, reference: float, measurement: float, dt_s: float) -> float:
        """One control step: u = PID(r - y) + K_f r for reference r and measurement y, period ``dt_s`` s."""
        r = finite_scalar(reference, "reference")
        y = finite_scalar(measurement, "measurement")
        return self._pid._step(r - y, positive_scalar(dt_s, "dt_s"), self.kf * r)
