"""Convex polygons in the field frame: the outline of every area a field file gives (launch zones, goal
footprints, bases, loading zones, gate zones), with the geometry the planner asks of them.

Points are ``(..., 2)`` arrays of ``[x_in, y_in]`` in the field frame (docs/design.md §1), each
coordinate within +-:data:`~basebot_plan._checks.MAX_POSITION_IN`; the methods and the constructor raise
:class:`~basebot_plan.errors.ParameterError` naming the argument for anything else.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._checks import MAX_POSITION_IN, finite_array, finite_scalar
from ..errors import ParameterError

_AREA_TOL = 1e-9


@dataclass(frozen=True)
class ConvexPolygon:
    """A convex polygon, vertices counter-clockwise.

    Attributes:
        vertices_in: ``((x_in, y_in), ...)``, at least 3, CCW, strictly convex (no three collinear).
    """

    vertices_in: tuple[tuple[float, float], ...]

    def __post_init__(self) -> None:
        problem = convexity_problem(finite_array(self.vertices_in, "ConvexPolygon.vertices_in"))
        if problem:
            raise ParameterError(f"ConvexPolygon.vertices_in {self.vertices_in!r}: {problem}")

    @classmethod
    def from_points(cls, points: object, name: str = "points") -> ConvexPolygon:
        """A polygon from a ``(N, 2)`` array in either orientation; clockwise input is reversed."""
        arr = finite_array(points, name, last_dim=2, max_abs=MAX_POSITION_IN)
        if arr.ndim != 2:
            raise ParameterError(f"{name} must have shape (N, 2), got {arr.shape}")
        if _signed_area(arr) < 0.0:
            arr = arr[::-1]
        return cls(tuple((float(x), float(y)) for x, y in arr))

    @property
    def vertices(self) -> np.ndarray:
        """Vertices (N, 2), in."""
        return np.asarray(self.vertices_in, dtype=float)

    @property
    def halfplanes(self) -> tuple[np.ndarray, np.ndarray]:
        """``(normals (N, 2), offsets (N,))``: inside iff ``normals @ p <= offsets`` (unit outward)."""
        v = self.vertices
        edge = np.roll(v, -1, axis=0) - v
        normals = np.stack([edge[:, 1], -edge[:, 0]], axis=1)
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        return normals, np.einsum("ij,ij->i", normals, v)

    @property
    def area_in2(self) -> float:
        return _signed_area(self.vertices)

    @property
    def centroid_in(self) -> np.ndarray:
        """Area centroid (2,), in."""
        v = self.vertices
        w = np.roll(v, -1, axis=0)
        cross = v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1]
        return ((v + w) * cross[:, None]).sum(axis=0) / (3.0 * cross.sum())

    def contains(self, points_in: np.ndarray, tol_in: float = 0.0) -> np.ndarray:
        """True where a point (..., 2) is inside or within ``tol_in`` of the boundary; shape (...)."""
        p = finite_array(points_in, "points_in", last_dim=2, max_abs=MAX_POSITION_IN)
        tol_in = finite_scalar(tol_in, "tol_in", max_abs=MAX_POSITION_IN)
        normals, offsets = self.halfplanes
        return np.all(p @ normals.T - offsets <= tol_in, axis=-1)

    def closest_boundary_point_in(self, points_in: np.ndarray) -> np.ndarray:
        """The nearest point on the boundary (..., 2) to each point (..., 2), by projection on each edge."""
        p = finite_array(points_in, "points_in", last_dim=2, max_abs=MAX_POSITION_IN)
        a = self.vertices
        ab = np.roll(a, -1, axis=0) - a
        ap = p[..., None, :] - a
        t = np.clip(np.einsum("...ij,ij->...i", ap, ab) / np.einsum("ij,ij->i", ab, ab), 0.0, 1.0)
        candidates = a + t[..., None] * ab
        k = np.argmin(np.linalg.norm(p[..., None, :] - candidates, axis=-1), axis=-1)
        return np.take_along_axis(candidates, k[..., None, None], axis=-2)[..., 0, :]

    def signed_distance_in(self, points_in: np.ndarray) -> np.ndarray | float:
        """Signed Euclidean distance (in) to the boundary, negative inside; shape (...).

        Inside, a convex polygon's distance is -min over edges of (offset - n.p) = max_i (n_i.p - b_i);
        outside, it is the distance to the nearest edge segment.
        """
        p = finite_array(points_in, "points_in", last_dim=2, max_abs=MAX_POSITION_IN)
        normals, offsets = self.halfplanes
        inside_depth = np.max(p @ normals.T - offsets, axis=-1)
        outside = np.linalg.norm(p - self.closest_boundary_point_in(p), axis=-1)
        sd = np.where(inside_depth <= 0.0, inside_depth, outside)
        return float(sd) if np.ndim(sd) == 0 else sd


def _signed_area(v: np.ndarray) -> float:
    w = np.roll(v, -1, axis=0)
    return 0.5 * float(np.sum(v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1]))


def convexity_problem(v: np.ndarray) -> str:
    """Why ``v`` (N, 2) is not a strictly convex CCW polygon, or ``""``."""
    if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3:
        return f"needs at least 3 points [x, y], got shape {v.shape}"
    if not np.all(np.isfinite(v)):
        return "vertices must be finite"
    if np.any(np.abs(v) > MAX_POSITION_IN):
        return f"vertices must be within +-{MAX_POSITION_IN:g} in"
    edge = np.roll(v, -1, axis=0) - v
    nxt = np.roll(edge, -1, axis=0)
    cross = edge[:, 0] * nxt[:, 1] - edge[:, 1] * nxt[:, 0]
    scale = float(np.max(np.abs(v))) ** 2 or 1.0
    if np.any(np.abs(cross) <= _AREA_TOL * scale):
        k = int(np.argmin(np.abs(cross)))
        return f"vertex {(k + 1) % len(v)} is collinear with its neighbours (orientation ambiguous)"
    if np.all(cross < 0.0):
        return "vertices are clockwise; list them counter-clockwise"
    if not np.all(cross > 0.0):
        k = int(np.argmin(cross))
        return f"not convex: turns the other way at vertex {(k + 1) % len(v)}"
    # Locally convex everywhere but winding more than once (a star) is still not convex.
    turning = np.sum(np.arctan2(cross, np.einsum("ij,ij->i", edge, nxt)))
    if not math.isclose(turning, 2.0 * math.pi, rel_tol=1e-6):
        return "not convex: the outline winds around more than once"
    return ""
