"""Poses and twists in SE(2), vectorised over leading axes.

A pose is an array ``(..., 3)`` of ``[x_in, y_in, heading_rad]``; a twist is ``(..., 3)`` of
``[dx_in, dy_in, dheading_rad]`` in the frame it is applied in. ``compose(a, b)`` is ``a * b``: with
``a = field_from_robot`` and ``b`` a pose in the robot frame, the result is that pose in the field
frame. Scalars in, scalars out is not meaningful here; a single pose is shape ``(3,)``.
"""

from __future__ import annotations

import math

import numpy as np

from ._checks import finite_array

SERIES_ANGLE_RAD = 1e-2
"""Below this rotation, sin(t)/t and (1 - cos t)/t are taken from their Taylor series (to t^4: the
first term left out is below 3e-16 here, so the series and the closed form agree to rounding)."""

_TWO_PI = 2.0 * math.pi


def wrap_angle(angle_rad: np.ndarray | float) -> np.ndarray | float:
    """Wrap angles to [-pi, pi). Shape preserved; a float in gives a float out."""
    wrapped = (np.asarray(angle_rad, dtype=float) + np.pi) % _TWO_PI - np.pi
    return float(wrapped) if np.ndim(wrapped) == 0 else wrapped


def wrap_angle_float(angle_rad: float) -> float:
    """:func:`wrap_angle` for one Python float, for per-loop code (a property test keeps them equal)."""
    return (angle_rad + math.pi) % _TWO_PI - math.pi


def turn_offset(angle_rad: np.ndarray | float, reference_rad: np.ndarray | float) -> np.ndarray | float:
    """The whole turns 2 pi k that, added to ``angle_rad``, bring it nearest to ``reference_rad``.

    ``angle + turn_offset(angle, ref)`` is the unwrapped twin of :func:`wrap_angle`: the same direction,
    on the reference's branch. Arrays broadcast; exactly half a turn away rounds k to even, as ``round``.
    """
    return _TWO_PI * np.round((reference_rad - angle_rad) / _TWO_PI)


def _wrapped(angle_rad: np.ndarray) -> np.ndarray:
    """Wrapped angles (...,) as an array (..., 1), ready to concatenate onto positions."""
    return np.asarray(wrap_angle(angle_rad))[..., None]


def uniform_disc(rng: np.random.Generator, n: int, radius: float) -> np.ndarray:
    """``n`` points (n, 2) uniform in a disc of ``radius`` about the origin: radius r sqrt(U), angle
    uniform in [-pi, pi), drawn in that order (the start and settle errors of the shot model and of the
    Monte Carlo runs)."""
    r = radius * np.sqrt(rng.uniform(size=n))
    angle = rng.uniform(-math.pi, math.pi, n)
    return np.stack([r * np.cos(angle), r * np.sin(angle)], axis=-1)


def rotate_cos_sin(x, y, cos_a, sin_a):
    """(x, y) rotated CCW by the angle whose cosine and sine are given: (c x - s y, s x + c y).

    The rotation's one formula; :func:`rotate_xy`, :func:`rotate` and :func:`rotate_float` call it, and
    so does code that rotates several vectors by one angle (cos and sin taken once). Floats and arrays
    (broadcasting) alike.
    """
    return cos_a * x - sin_a * y, sin_a * x + cos_a * y


def rotate_xy(
    x: np.ndarray | float, y: np.ndarray | float, angle_rad: np.ndarray | float
) -> tuple[np.ndarray, np.ndarray]:
    """The vectors (x, y) rotated CCW by ``angle_rad``, components kept apart: arrays broadcast.

    ``rotate_xy(vx, vy, -heading)`` is the field-to-robot rotation B(heading) of a velocity.
    """
    return rotate_cos_sin(x, y, np.cos(angle_rad), np.sin(angle_rad))


def rotate(vec: np.ndarray, angle_rad: np.ndarray | float) -> np.ndarray:
    """Rotate the x, y part of ``vec`` (..., 2 or 3) by ``angle_rad`` (...,) CCW; a third entry is kept
    (:func:`rotate_xy` on the first two components)."""
    vec = np.asarray(vec, dtype=float)
    x, y = rotate_xy(vec[..., 0], vec[..., 1], angle_rad)
    out = np.empty(x.shape + vec.shape[-1:])
    out[..., 0], out[..., 1] = x, y
    out[..., 2:] = vec[..., 2:]
    return out


def rotate_float(x: float, y: float, angle_rad: float) -> tuple[float, float]:
    """:func:`rotate_xy` of one vector on Python floats (math.cos and math.sin: faster per call)."""
    return rotate_cos_sin(x, y, math.cos(angle_rad), math.sin(angle_rad))


def compose(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a * b`` for poses (..., 3), broadcasting; heading wrapped to [-pi, pi)."""
    a = finite_array(a, "a", last_dim=3)
    b = finite_array(b, "b", last_dim=3)
    xy = rotate(b[..., :2], a[..., 2]) + a[..., :2]
    return np.concatenate([xy, _wrapped(a[..., 2] + b[..., 2])], axis=-1)


def inverse(pose: np.ndarray) -> np.ndarray:
    """``pose^-1`` for poses (..., 3): ``compose(inverse(p), p)`` is the identity."""
    pose = finite_array(pose, "pose", last_dim=3)
    xy = -rotate(pose[..., :2], -pose[..., 2])
    return np.concatenate([xy, _wrapped(-pose[..., 2])], axis=-1)


def relative(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a^-1 * b``: pose ``b`` seen from pose ``a`` (both (..., 3), in the same frame)."""
    return compose(inverse(a), b)


def exp_coefficients(theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A = sin(t)/t and B = (1 - cos t)/t for rotations ``theta`` (...,), series below
    :data:`SERIES_ANGLE_RAD`."""
    theta = np.asarray(theta, dtype=float)
    t2 = theta * theta
    series_a = 1.0 - t2 / 6.0 + t2 * t2 / 120.0
    series_b = theta * (0.5 - t2 / 24.0 + t2 * t2 / 720.0)
    small = np.abs(theta) < SERIES_ANGLE_RAD
    if small.all():  # the common case in per-step integration: no trigonometry needed
        return series_a, series_b
    safe = np.where(small, 1.0, theta)
    return np.where(small, series_a, np.sin(safe) / safe), np.where(
        small, series_b, (1.0 - np.cos(safe)) / safe
    )


def exp_coefficients_float(theta: float) -> tuple[float, float]:
    """:func:`exp_coefficients` for one Python float (a property test keeps them equal)."""
    if abs(theta) < SERIES_ANGLE_RAD:
        t2 = theta * theta
        return 1.0 - t2 / 6.0 + t2 * t2 / 120.0, theta * (0.5 - t2 / 24.0 + t2 * t2 / 720.0)
    return math.sin(theta) / theta, (1.0 - math.cos(theta)) / theta


def _exp_xy(twist: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The position part (x, y) of :func:`exp`, unchecked."""
    a, b = exp_coefficients(twist[..., 2])
    return a * twist[..., 0] - b * twist[..., 1], b * twist[..., 0] + a * twist[..., 1]


def exp(twist: np.ndarray) -> np.ndarray:
    """SE(2) exponential: the pose reached by moving along ``twist`` (..., 3) for unit time.

    With A = sin(t)/t and B = (1 - cos t)/t: x = A dx - B dy, y = B dx + A dy, heading = t.
    """
    twist = finite_array(twist, "twist", last_dim=3)
    x, y = _exp_xy(twist)
    out = np.empty(twist.shape)
    out[..., 0], out[..., 1] = x, y
    out[..., 2] = wrap_angle(twist[..., 2])
    return out


def compose_exp_chain(pose: np.ndarray, twists: np.ndarray) -> np.ndarray:
    """``pose * exp(twists[0]) * exp(twists[1]) * ...``: the pose (3,) after moving along each twist
    (K, 3) in turn, each in the frame the one before it reached. Unchecked (an inner loop's: the
    simulator's sub-steps). Heading wrapped to [-pi, pi).
    """
    lx, ly = _exp_xy(twists)
    turned = np.cumsum(twists[:, 2])
    start_heading = pose[2] + np.concatenate([[0.0], turned[:-1]])  # each step's starting heading
    dx, dy = rotate_cos_sin(lx, ly, np.cos(start_heading), np.sin(start_heading))
    return np.array([pose[0] + dx.sum(), pose[1] + dy.sum(), wrap_angle_float(pose[2] + turned[-1])])


def log(pose: np.ndarray) -> np.ndarray:
    """SE(2) logarithm, the inverse of :func:`exp` for headings in [-pi, pi): pose (..., 3) -> twist."""
    pose = finite_array(pose, "pose", last_dim=3)
    theta = np.asarray(wrap_angle(pose[..., 2]))
    a, b = exp_coefficients(theta)
    det = a * a + b * b
    dx = (a * pose[..., 0] + b * pose[..., 1]) / det
    dy = (-b * pose[..., 0] + a * pose[..., 1]) / det
    return np.stack([dx, dy, theta], axis=-1)


def compose_exp_float(
    pose: tuple[float, float, float], twist: tuple[float, float, float]
) -> tuple[float, float, float]:
    """``compose(pose, exp(twist))`` on Python floats, for per-loop odometry (a property test keeps
    them equal)."""
    dx, dy, dh = twist
    a, b = exp_coefficients_float(dh)
    lx, ly = rotate_float(a * dx - b * dy, b * dx + a * dy, pose[2])
    return pose[0] + lx, pose[1] + ly, wrap_angle_float(pose[2] + dh)


def heading_deg(heading_rad: float) -> float:
    """A heading in degrees wrapped to (-180, 180], as a person reads it (7.89 rad is 92.1 deg)."""
    deg = math.degrees(wrap_angle_float(float(heading_rad)))
    return 180.0 if deg <= -180.0 else deg
