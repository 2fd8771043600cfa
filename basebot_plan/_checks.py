"""Boundary checks shared by every public function: NaN, infinities, shapes, signs.

Each raises :class:`~basebot_plan.errors.ParameterError` naming the argument, its value and what was
expected. Internal code calls these once at the public boundary, never in inner loops.
"""

from __future__ import annotations

import math
from typing import TypeVar

import numpy as np

from .errors import ParameterError

T = TypeVar("T")


def _describe(value: object) -> str:
    arr = np.asarray(value) if not isinstance(value, str) else None
    if arr is not None and arr.ndim > 0 and arr.size > 6:
        return f"array of shape {arr.shape}"
    return repr(value)


def finite_array(value: object, name: str, last_dim: int | None = None) -> np.ndarray:
    """``value`` as a float array, checked finite and (optionally) with trailing size ``last_dim``."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"{name} must be numeric, got {_describe(value)}") from exc
    if last_dim is not None and (arr.ndim == 0 or arr.shape[-1] != last_dim):
        raise ParameterError(f"{name} must have shape (..., {last_dim}), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        index = tuple(int(i) for i in bad)
        raise ParameterError(f"{name} must be finite, got {arr[index] if arr.ndim else arr} at index {index}")
    return arr


def finite_scalar(value: object, name: str) -> float:
    """``value`` as a finite Python float."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ParameterError(f"{name} must be a number, got {value!r}")
    number = float(value)
    if not math.isfinite(number):
        raise ParameterError(f"{name} must be finite, got {number}")
    return number


def positive_scalar(value: object, name: str) -> float:
    """``value`` as a finite float > 0."""
    number = finite_scalar(value, name)
    if number <= 0.0:
        raise ParameterError(f"{name} must be > 0, got {number}")
    return number


def nonnegative_scalar(value: object, name: str) -> float:
    """``value`` as a finite float >= 0."""
    number = finite_scalar(value, name)
    if number < 0.0:
        raise ParameterError(f"{name} must be >= 0, got {number}")
    return number


def positive_array(value: object, name: str) -> np.ndarray:
    """``value`` as a finite float array with every element > 0."""
    arr = finite_array(value, name)
    if np.any(arr <= 0.0):
        bad = arr[arr <= 0.0].flat[0]
        raise ParameterError(f"{name} must be > 0 everywhere, got {bad}")
    return arr


def scalar_or_array(arr: np.ndarray) -> float | np.ndarray:
    """Scalars in, scalars out: a 0-d array becomes a Python float."""
    return float(arr) if np.ndim(arr) == 0 else arr


def params_or_default(value: object, cls: type[T], name: str) -> T:
    """``value`` if it is a ``cls`` (a parameter dataclass), ``cls()`` (the tuned defaults) if ``None``."""
    if value is None:
        return cls()
    if not isinstance(value, cls):
        raise ParameterError(f"{name} must be a {cls.__name__} or None, got {type(value).__name__}")
    return value


def single_vector(value: object, name: str, size: int = 3) -> np.ndarray:
    """``value`` as one finite vector of shape ``(size,)`` (a single pose, twist or velocity by default)."""
    arr = finite_array(value, name)
    if arr.shape != (size,):
        raise ParameterError(f"{name} must have shape ({size},), got shape {arr.shape}")
    return arr


def in_range(value: object, name: str, low: float, high: float, unit: str = "") -> float:
    """``value`` as a finite float in [low, high] (a documented range, checked before allocating)."""
    number = finite_scalar(value, name)
    if not low <= number <= high:
        unit = f" {unit}" if unit else ""
        raise ParameterError(f"{name} must be in [{low:g}, {high:g}]{unit}, got {number}")
    return number
