"""Boundary checks shared by every public function: types, NaN, infinities, shapes, signs, sizes.

Each raises :class:`~basebot_plan.errors.ParameterError` naming the argument, its value and what was
expected. Internal code calls these once at the public boundary, never in inner loops.

What counts as a number: a Python ``int`` or ``float`` (or any :class:`numbers.Real`, such as a numpy
integer or float scalar), or an array of them (numpy's integer, unsigned or float dtypes). Not a
number: ``bool`` (and bool arrays), strings and bytes (``"10"`` is text, not ten), complex values, and
ragged or object arrays of anything else. ``max_abs`` bounds a magnitude where a function documents one.
"""

from __future__ import annotations

import math
import numbers
import reprlib
from collections.abc import Iterable
from typing import TypeVar

import numpy as np

from .errors import ParameterError

T = TypeVar("T")

_NUMERIC_KINDS = "iuf"  # numpy dtype kinds that are numbers here: signed, unsigned, float
_KIND_NAMES = {"b": "bool", "c": "complex", "U": "str", "S": "bytes", "O": "object", "M": "datetime"}


def _describe(value: object) -> str:
    """A short description of any value for an error message; never raises."""
    if isinstance(value, np.ndarray) and value.size > 6:
        return f"array of shape {value.shape} and dtype {value.dtype}"
    if isinstance(value, (list, tuple)) and len(value) > 6:
        return f"{type(value).__name__} of length {len(value)}"
    try:
        return reprlib.repr(value)
    except Exception:  # a user object whose __repr__ fails still gets a message
        return f"a {type(value).__name__}"


def _is_real(value: object) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def numeric_array(value: object, name: str) -> np.ndarray:
    """``value`` as a float array, refusing what is not numbers (module docstring); NaN and infinities
    pass (:func:`finite_array` refuses them)."""
    if isinstance(value, (str, bytes)):
        raise ParameterError(f"{name} must be numeric, got the {type(value).__name__} {_describe(value)}")
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError) as exc:  # ragged nesting, or an object numpy cannot read
        raise ParameterError(
            f"{name} must be a number or a rectangular array of numbers, got {_describe(value)}"
        ) from exc
    kind = arr.dtype.kind
    if kind == "O" and all(_is_real(x) for x in arr.flat):
        kind = "f"  # e.g. Fractions, or ints too large for int64
    elif kind not in _NUMERIC_KINDS:
        what = _KIND_NAMES.get(kind, str(arr.dtype))
        raise ParameterError(f"{name} must be numeric (int or float), got {what} values: {_describe(value)}")
    try:
        return arr.astype(float, copy=False)
    except OverflowError as exc:
        raise ParameterError(f"{name} must be finite, got {_describe(value)}") from exc


_SMALL = 16
"""Arrays of at most this many elements are scanned in Python: for a pose or a twist, numpy's cost per
call is most of a check's time."""


def _values(arr: np.ndarray) -> list[float]:
    return arr.ravel().tolist()


def _all_finite(arr: np.ndarray) -> bool:
    if arr.size <= _SMALL:
        return all(map(math.isfinite, _values(arr)))
    return bool(np.all(np.isfinite(arr)))


def _check_max_abs(arr: np.ndarray | float, name: str, max_abs: float | None, *, signed: bool = True) -> None:
    """|arr| <= max_abs (``signed=False``: arr <= max_abs, the caller has checked arr > 0) for a finite
    array or float; min and max rather than abs, so that a large array is scanned without a temporary."""
    if max_abs is None:
        return
    if isinstance(arr, float):
        low = high = arr
    elif arr.size == 0:
        return
    elif arr.size <= _SMALL:
        values = _values(arr)
        low, high = min(values), max(values)
    else:
        low, high = arr.min(), arr.max()
    if high <= max_abs and (not signed or low >= -max_abs):
        return
    values = [arr] if isinstance(arr, float) else _values(arr)
    bad = next(v for v in values if abs(v) > max_abs)
    bound = f"within [-{max_abs:g}, {max_abs:g}]" if signed else f"<= {max_abs:g}"
    raise ParameterError(f"{name} must be {bound}, got {bad:g}")


def finite_array(
    value: object, name: str, last_dim: int | None = None, *, max_abs: float | None = None
) -> np.ndarray:
    """``value`` as a float array, checked numeric, finite, within ``max_abs`` if given and (optionally)
    with trailing size ``last_dim``."""
    arr = numeric_array(value, name)
    if last_dim is not None and (arr.ndim == 0 or arr.shape[-1] != last_dim):
        raise ParameterError(f"{name} must have shape (..., {last_dim}), got shape {arr.shape}")
    if not _all_finite(arr):
        bad = np.argwhere(~np.isfinite(arr))[0]
        index = tuple(int(i) for i in bad)
        raise ParameterError(f"{name} must be finite, got {arr[index] if arr.ndim else arr} at index {index}")
    _check_max_abs(arr, name, max_abs)
    return arr


def finite_scalar(value: object, name: str, *, max_abs: float | None = None) -> float:
    """``value`` as a finite Python float (within ``max_abs`` if given)."""
    if not _is_real(value):
        raise ParameterError(f"{name} must be a number, got {_describe(value)}")
    try:
        number = float(value)
    except OverflowError:  # an int beyond the float range
        number = math.inf
    if not math.isfinite(number):
        raise ParameterError(f"{name} must be finite, got {number}")
    _check_max_abs(number, name, max_abs)
    return number


def positive_scalar(value: object, name: str, *, max_abs: float | None = None) -> float:
    """``value`` as a finite float > 0 (and <= ``max_abs`` if given)."""
    number = finite_scalar(value, name)
    if number <= 0.0:
        raise ParameterError(f"{name} must be > 0, got {number}")
    _check_max_abs(number, name, max_abs, signed=False)
    return number


def nonnegative_scalar(value: object, name: str, *, max_abs: float | None = None) -> float:
    """``value`` as a finite float >= 0 (and <= ``max_abs`` if given)."""
    number = finite_scalar(value, name)
    if number < 0.0:
        raise ParameterError(f"{name} must be >= 0, got {number}")
    _check_max_abs(number, name, max_abs, signed=False)
    return number


def in_range(value: object, name: str, low: float, high: float, unit: str = "") -> float:
    """``value`` as a finite float in [low, high] (a documented range, checked before allocating)."""
    number = finite_scalar(value, name)
    if not low <= number <= high:
        unit = f" {unit}" if unit else ""
        raise ParameterError(f"{name} must be in [{low:g}, {high:g}]{unit}, got {number}")
    return number


def positive_array(value: object, name: str, *, max_abs: float | None = None) -> np.ndarray:
    """``value`` as a finite float array with every element > 0 (and <= ``max_abs`` if given)."""
    arr = finite_array(value, name)
    if arr.size and arr.min() <= 0.0:
        bad = arr[arr <= 0.0].flat[0]
        raise ParameterError(f"{name} must be > 0 everywhere, got {bad}")
    _check_max_abs(arr, name, max_abs, signed=False)
    return arr


def integer_in(value: object, name: str, lo: int, hi: int) -> int:
    """``value`` as an ``int`` with ``lo <= value <= hi`` (a Python or numpy integer, not a bool)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ParameterError(f"{name} must be an integer in [{lo}, {hi}], got {_describe(value)}")
    if not lo <= value <= hi:
        raise ParameterError(f"{name} must be an integer in [{lo}, {hi}], got {value}")
    return int(value)


def scalar_or_array(arr: np.ndarray) -> float | np.ndarray:
    """Scalars in, scalars out: a 0-d array becomes a Python float."""
    return float(arr) if np.ndim(arr) == 0 else arr


def instance_of(value: object, cls: type[T], name: str, hint: str = "") -> T:
    """``value`` if it is a ``cls``; else a ParameterError naming ``name`` (``hint``: what to do instead)."""
    if not isinstance(value, cls):
        raise ParameterError(
            f"{name} must be a {cls.__name__}, got {type(value).__name__} {_describe(value)}"
            + (f"; {hint}" if hint else "")
        )
    return value


def optional_instance(value: object, cls: type[T], name: str, hint: str = "") -> T | None:
    """``value`` if it is ``None`` or a ``cls``; else a ParameterError as :func:`instance_of`."""
    if value is None or isinstance(value, cls):
        return value
    raise ParameterError(
        f"{name} must be a {cls.__name__} or None, got {type(value).__name__} {_describe(value)}"
        + (f"; {hint}" if hint else "")
    )


def params_or_default(value: object, cls: type[T], name: str) -> T:
    """``value`` if it is a ``cls`` (a parameter dataclass), ``cls()`` (the tuned defaults) if ``None``."""
    if value is None:
        return cls()
    return optional_instance(value, cls, name)


def items(value: object, name: str, what: str) -> tuple:
    """Any iterable (list, tuple, array rows, generator) as a tuple, read once; ``what`` names the items.

    ``None``, a scalar, a string or bytes is a ParameterError: they are not a collection of ``what``.
    """
    if value is None or isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
        raise ParameterError(f"{name} must be a sequence of {what}, got {_describe(value)}")
    try:
        return tuple(value)
    except TypeError as exc:  # a 0-d array is Iterable by type but not iterable
        raise ParameterError(f"{name} must be a sequence of {what}, got {_describe(value)}") from exc


def single_vector(value: object, name: str, size: int = 3, *, max_abs: float | None = None) -> np.ndarray:
    """``value`` as one finite vector of shape ``(size,)`` (a single pose, twist or velocity by default)."""
    arr = finite_array(value, name)
    if arr.shape != (size,):
        raise ParameterError(f"{name} must have shape ({size},), got shape {arr.shape}")
    _check_max_abs(arr, name, max_abs)
    return arr


MAX_POSITION_IN = 1e6
"""Largest |x|, |y| of a field position (in) a planning function accepts: a field is 144 in across."""
MAX_MOTION = 1e6
"""Largest |velocity| (in/s, rad/s) or |acceleration| the drive models accept: far beyond any robot,
and far enough from the float range that their arithmetic cannot overflow."""
MAX_HEADING_RAD = 1e3
"""Largest |heading| (rad) a planning function accepts: about 159 turns; beyond it, headings are garbage."""


def pose_vector(value: object, name: str) -> np.ndarray:
    """One pose ``[x_in, y_in, heading_rad]`` (3,): finite, |x|, |y| <= :data:`MAX_POSITION_IN`, |heading|
    <= :data:`MAX_HEADING_RAD`."""
    pose = single_vector(value, name)
    _check_max_abs(pose[:2], f"{name} x_in, y_in", MAX_POSITION_IN)
    _check_max_abs(pose[2:], f"{name} heading_rad", MAX_HEADING_RAD)
    return pose


def broadcast_together(**arrays: np.ndarray) -> tuple[np.ndarray, ...]:
    """The arrays, named by keyword, broadcast against each other (in the order given); a
    ParameterError naming every one and its shape when they do not broadcast."""
    try:
        return tuple(np.broadcast_arrays(*arrays.values()))
    except ValueError as exc:
        shapes = ", ".join(f"{name} {np.shape(a)}" for name, a in arrays.items())
        raise ParameterError(f"{shapes} must broadcast together") from exc
