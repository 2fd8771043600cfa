"""The values a team's auto is written with, as the reader computes them (Java and Kotlin numbers,
RoadRunner's poses and constraints, Pedro's poses, curves and heading interpolations)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Vec:
    """A RoadRunner ``Vector2d`` (in, field frame)."""

    x: float
    y: float


@dataclass(frozen=True)
class Pose2:
    """A RoadRunner ``Pose2d``: (in, in, rad), field frame."""

    x: float
    y: float
    heading: float


@dataclass(frozen=True)
class PedroPose:
    """A Pedro ``Pose``: (in, in, rad) in Pedro's frame (docs/import.md, "Frames")."""

    x: float
    y: float
    heading: float


@dataclass(frozen=True)
class VelLimit:
    """A RoadRunner velocity constraint: its own default (``default``: the drive's wheel and angular
    limits), a translational cap (in/s) and an angular cap (rad/s), the smallest of those it holds."""

    default: bool
    translational_in_per_s: float | None = None
    angular_rad_per_s: float | None = None


@dataclass(frozen=True)
class AccelLimit:
    """A RoadRunner ``ProfileAccelConstraint(min, max)`` (in/s^2); ``None``: the drive's default."""

    min_in_per_s2: float | None
    max_in_per_s2: float | None


@dataclass(frozen=True)
class Bezier:
    """A Pedro ``BezierLine`` (2 points) or ``BezierCurve`` (any number), control points in Pedro's
    frame."""

    points: tuple[PedroPose, ...]


@dataclass(frozen=True)
class Interpolation:
    """A Pedro heading interpolation: ``kind`` one of ``"linear"`` (``start``, ``end``, ``end_t``),
    ``"constant"`` (``start``), ``"tangent"``, ``"facing"`` (``point``); Pedro's frame."""

    kind: str
    start: float = 0.0
    end: float = 0.0
    end_t: float = 1.0
    point: PedroPose | None = None


Value = float | Vec | Pose2 | PedroPose | VelLimit | AccelLimit | Bezier | Interpolation | list


def is_number(value: object) -> bool:
    """A number the reader computed (an ``int`` or a ``float``, not a pose or a constraint)."""
    return isinstance(value, int | float) and not isinstance(value, bool)
