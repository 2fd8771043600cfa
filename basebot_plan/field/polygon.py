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
        v = finite_array(self.vertices_in, "ConvexPolygon.vertices_in")
        problem = convexity_problem(v)
        if problem:
            raise ParameterError(f"ConvexPolygon.vertices_in {self.vertices_in!r}: {problem}")
        # Not a field: the outline's derived geometry, computed once (outside eq, hash, repr and asdict).
        object.__setattr__(self, "_geometry", _Geometry.of(v))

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
        """Vertices (N, 2), in (read-only)."""
        return self._geometry.vertices

    @property
    def halfplanes(self) -> tuple[np.ndarray, np.ndarray]:
        """``(normals (N, 2), offsets (N,))``: inside iff ``normals @ p <= offsets`` (unit outward;
        read-only arrays, computed once with the polygon)."""
        return self._geometry.normals, self._geometry.offsets

    @property
    def edges(self) -> np.ndarray:
        """(N, 2) from each vertex to the next (read-only, computed once with the polygon)."""
        return self._geometry.edges

    @property
    def edge_lengths_sq(self) -> np.ndarray:
        """(N,) each edge's squared length, in^2 (read-only)."""
        return self._geometry.edge_lengths_sq

    @property
    def normal_extents(self) -> tuple[np.ndarray, np.ndarray]:
        """``(lo (N, 1), hi (N, 1))``: the polygon's own extent along each of its unit edge normals, the
        least and greatest ``normal . vertex`` (read-only, computed once with the polygon)."""
        return self._geometry.normal_lo, self._geometry.normal_hi

    @property
    def area_in2(self) -> float:
        return _signed_area(self.vertices)

    @property
    def centroid_in(self) -> np.ndarray:
        """Area centroid (2,), in (read-only)."""
        return self._geometry.centroid

    def contains(self, points_in: np.ndarray, tol_in: float = 0.0) -> np.ndarray:
        """True where a point (..., 2) is inside or within ``tol_in`` of the boundary; shape (...)."""
        p = finite_array(points_in, "points_in", last_dim=2, max_abs=MAX_POSITION_IN)
        tol_in = finite_scalar(tol_in, "tol_in", max_abs=MAX_POSITION_IN)
        normals, offsets = self.halfplanes
        return np.all(p @ normals.T - offsets <= tol_in, axis=-1)

    def closest_boundary_point_in(self, points_in: np.ndarray) -> np.ndarray:
        """The nearest point on the boundary (..., 2) to each point (..., 2), by projection on each edge."""
        p = finite_array(points_in, "points_in", last_dim=2, max_abs=MAX_POSITION_IN)
        a, ab = self.vertices, self._geometry.edges
        px, py = p[..., 0, None], p[..., 1, None]  # (..., 1): against every edge at once
        t = (px - a[:, 0]) * ab[:, 0] + (py - a[:, 1]) * ab[:, 1]
        t = np.clip(t / self._geometry.edge_lengths_sq, 0.0, 1.0)
        cx, cy = a[:, 0] + t * ab[:, 0], a[:, 1] + t * ab[:, 1]  # (..., N) the nearest point of each edge
        k = np.argmin((cx - px) ** 2 + (cy - py) ** 2, axis=-1)[..., None]
        return np.stack([np.take_along_axis(cx, k, -1)[..., 0], np.take_along_axis(cy, k, -1)[..., 0]], -1)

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


@dataclass(frozen=True)
class _Geometry:
    """What a :class:`ConvexPolygon`'s methods ask of its outline, computed once (read-only arrays).

    Attributes:
        vertices: (N, 2) in; edges: (N, 2) from each vertex to the next; edge_lengths_sq: (N,) in^2.
        normals: (N, 2) unit outward edge normals; offsets: (N,) ``normals . vertex``.
        centroid: (2,) the area centroid.
        normal_lo, normal_hi: (N, 1) the least and greatest projection of the vertices on each normal.
    """

    vertices: np.ndarray
    edges: np.ndarray
    edge_lengths_sq: np.ndarray
    normals: np.ndarray
    offsets: np.ndarray
    centroid: np.ndarray
    normal_lo: np.ndarray
    normal_hi: np.ndarray

    @classmethod
    def of(cls, v: np.ndarray) -> _Geometry:
        """The geometry of the CCW convex outline ``v`` (N, 2)."""
        v = np.array(v, dtype=float)
        edge = np.roll(v, -1, axis=0) - v
        normals = np.stack([edge[:, 1], -edge[:, 0]], axis=1)
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        w = np.roll(v, -1, axis=0)
        cross = v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1]
        centroid = ((v + w) * cross[:, None]).sum(axis=0) / (3.0 * cross.sum())
        projections = normals @ v.T  # (N normals, N vertices)
        arrays = (
            v,
            edge,
            np.einsum("ij,ij->i", edge, edge),
            normals,
            np.einsum("ij,ij->i", normals, v),
            centroid,
            projections.min(axis=1, keepdims=True),
            projections.max(axis=1, keepdims=True),
        )
        for array in arrays:
            array.flags.writeable = False
        return cls(*arrays)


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
