"""The playing field: walls, goals and launch zones as typed, frozen objects (decode-field.md).

A field file (TOML, ``problems/fields/decode.toml`` is the default) gives the walls, one goal per
alliance (aim point, heights, AprilTag, keep-out footprint) and the launch zones as convex polygons,
every table with the ``status`` of its values (:data:`STATUSES`). :func:`load_field` reads one,
rejecting unknown keys, missing keys, wrong types, bad statuses and polygons that are not convex
with a :class:`~basebot_plan.errors.ProblemFileError` naming the key path.

Points are ``(..., 2)`` arrays of ``[x_in, y_in]`` in the field frame (docs/design.md §1), each
coordinate within +-:data:`~basebot_plan._checks.MAX_POSITION_IN`; the geometry methods and the
constructors raise :class:`~basebot_plan.errors.ParameterError` naming the argument for anything else.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ._checks import (
    MAX_POSITION_IN,
    finite_array,
    finite_scalar,
    instance_of,
    items,
    nonnegative_scalar,
    positive_scalar,
)
from ._files import check_path, default_problem_file, read_toml
from .errors import ParameterError, ProblemFileError
from .geometry import rotate

STATUSES = ("confirmed", "corroborated", "estimated", "tuned")
"""How sure a value is: an official source; several team sources agree; one source or a derivation;
a tuned value of the technical reference."""

ALLIANCES = ("red", "blue")

# The default field is problems/fields/decode.toml, shipped inside the package (editable install or wheel).
DEFAULT_FIELD_PATH = default_problem_file("fields/decode.toml")

_AREA_TOL = 1e-9


@dataclass(frozen=True)
class ConvexPolygon:
    """A convex polygon, vertices counter-clockwise.

    Attributes:
        vertices_in: ``((x_in, y_in), ...)``, at least 3, CCW, strictly convex (no three collinear).
    """

    vertices_in: tuple[tuple[float, float], ...]

    def __post_init__(self) -> None:
        problem = _convexity_problem(finite_array(self.vertices_in, "ConvexPolygon.vertices_in"))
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

    def intersects_rectangles(
        self,
        center_in: np.ndarray,
        heading_rad: np.ndarray | float,
        half_length_in: float,
        half_width_in: float,
    ) -> np.ndarray:
        """True where a rectangle (robot footprint) overlaps the polygon (separating-axis test).

        Args:
            center_in: rectangle centres (..., 2), in.
            heading_rad: rectangle headings (...), rad; the length runs along the heading.
            half_length_in, half_width_in: half sizes (in), >= 0.

        Returns:
            bool array (...). Touching counts as overlapping.
        """
        c = finite_array(center_in, "center_in", last_dim=2, max_abs=MAX_POSITION_IN)
        half_length_in = nonnegative_scalar(half_length_in, "half_length_in", max_abs=MAX_POSITION_IN)
        half_width_in = nonnegative_scalar(half_width_in, "half_width_in", max_abs=MAX_POSITION_IN)
        heading = finite_array(heading_rad, "heading_rad")
        try:
            h = np.broadcast_to(heading, c.shape[:-1])
        except ValueError as exc:
            raise ParameterError(
                f"heading_rad must broadcast against center_in's {c.shape[:-1]}, got shape {heading.shape}"
            ) from exc
        u, w = rotate(np.array([1.0, 0.0]), h), rotate(np.array([0.0, 1.0]), h)  # the rectangle's axes
        normals, offsets = self.halfplanes
        # Polygon edge normals: the rectangle's lowest point along n must not be beyond the edge.
        support = half_length_in * np.abs(u @ normals.T) + half_width_in * np.abs(w @ normals.T)
        overlap = np.all(c @ normals.T - support <= offsets, axis=-1)
        # Rectangle axes: the polygon's projection must meet the rectangle's.
        v = self.vertices
        for axis, half in ((u, half_length_in), (w, half_width_in)):
            proj = np.einsum("...j,kj->...k", axis, v)
            mid = np.einsum("...j,...j->...", axis, c)
            overlap &= (proj.min(axis=-1) <= mid + half) & (proj.max(axis=-1) >= mid - half)
        return overlap


@dataclass(frozen=True)
class LaunchZone:
    """A launch zone: artifacts score only when launched from one.

    Attributes:
        name: the zone's key in the field file (``"near"``, ``"far"``).
        polygon: its outline (tape included).
        status: how sure its vertices are (:data:`STATUSES`).
    """

    name: str
    polygon: ConvexPolygon
    status: str

    def __post_init__(self) -> None:
        instance_of(self.name, str, "LaunchZone.name")
        instance_of(
            self.polygon, ConvexPolygon, "LaunchZone.polygon", "build one with ConvexPolygon.from_points"
        )
        _status(self.status, "LaunchZone.status")


def _status(value: object, name: str) -> str:
    if not isinstance(value, str) or value not in STATUSES:
        raise ParameterError(f"{name} must be one of {list(STATUSES)}, got {value!r}")
    return value


@dataclass(frozen=True)
class Goal:
    """One alliance's goal (decode-field.md, "Goals").

    Attributes:
        alliance: ``"red"`` or ``"blue"``.
        aim_xy_in: the point the shot aims at, ``(x_in, y_in)``.
        target_height_above_launcher_ft: the aim point's height above the launcher (ft), the
            quantity the reference's tuned 3.875 ft is (docs/design.md §3).
        lip_height_in: the opening's lip above the field floor (in), a different quantity.
        opening_width_in, opening_depth_in: the roughly triangular opening's size (in).
        opening_height_tolerance_in: how far above or below the aim point a ball may pass and still
            score (in), the scoring window of :func:`basebot_plan.plan.shots.scoring_window`.
        tag_id: the AprilTag on the goal.
        tag_position_in: the tag's centre ``(x_in, y_in, z_in)``.
        footprint: the goal's base on the floor, a keep-out.
        status: ``{table: status}`` for the goal's tables (aim, target, lip, opening, tag, footprint).
    """

    alliance: str
    aim_xy_in: tuple[float, float]
    target_height_above_launcher_ft: float
    lip_height_in: float
    opening_width_in: float
    opening_depth_in: float
    opening_height_tolerance_in: float
    tag_id: int
    tag_position_in: tuple[float, float, float]
    footprint: ConvexPolygon
    status: dict[str, str]

    def __post_init__(self) -> None:
        if not isinstance(self.alliance, str) or self.alliance not in ALLIANCES:
            raise ParameterError(f"Goal.alliance must be one of {list(ALLIANCES)}, got {self.alliance!r}")
        if finite_array(self.aim_xy_in, "Goal.aim_xy_in").shape != (2,):
            raise ParameterError(f"Goal.aim_xy_in must be (x_in, y_in), got {self.aim_xy_in!r}")
        finite_scalar(self.target_height_above_launcher_ft, "Goal.target_height_above_launcher_ft")
        for name in ("lip_height_in", "opening_width_in", "opening_depth_in", "opening_height_tolerance_in"):
            positive_scalar(getattr(self, name), f"Goal.{name}")
        if isinstance(self.tag_id, bool) or not isinstance(self.tag_id, int):
            raise ParameterError(f"Goal.tag_id must be an integer, got {self.tag_id!r}")
        if finite_array(self.tag_position_in, "Goal.tag_position_in").shape != (3,):
            raise ParameterError(
                f"Goal.tag_position_in must be (x_in, y_in, z_in), got {self.tag_position_in!r}"
            )
        instance_of(self.footprint, ConvexPolygon, "Goal.footprint")
        instance_of(self.status, dict, "Goal.status")

    @property
    def aim(self) -> np.ndarray:
        """The aim point (2,), in."""
        return np.asarray(self.aim_xy_in, dtype=float)


@dataclass(frozen=True)
class Field:
    """The field: walls, goals and launch zones.

    Attributes:
        name: the field's name.
        x_min_in, x_max_in, y_min_in, y_max_in: the walls (in).
        goals: ``{"red": Goal, "blue": Goal}``.
        launch_zones: every launch zone (a union of convex pieces).
        status: ``{table: status}`` for the field-level tables (``bounds``).
        source: the file it was read from (``""`` if built in code).
    """

    name: str
    x_min_in: float
    x_max_in: float
    y_min_in: float
    y_max_in: float
    goals: dict[str, Goal]
    launch_zones: tuple[LaunchZone, ...]
    status: dict[str, str]
    source: str = ""

    def __post_init__(self) -> None:
        instance_of(self.name, str, "Field.name")
        walls = [
            finite_scalar(getattr(self, k), f"Field.{k}")
            for k in ("x_min_in", "x_max_in", "y_min_in", "y_max_in")
        ]
        if not (walls[0] < walls[1] and walls[2] < walls[3]):
            raise ParameterError(
                f"Field walls must have x_min_in < x_max_in and y_min_in < y_max_in, got {walls}"
            )
        instance_of(self.goals, dict, "Field.goals")
        for key, goal in self.goals.items():
            instance_of(goal, Goal, f"Field.goals[{key!r}]")
        zones = items(self.launch_zones, "Field.launch_zones", "LaunchZone objects")
        for i, zone in enumerate(zones):
            instance_of(zone, LaunchZone, f"Field.launch_zones[{i}]")
        object.__setattr__(self, "launch_zones", zones)  # any iterable in, a tuple kept

    def goal(self, alliance: str = "red") -> Goal:
        """The goal of ``alliance`` (``"red"`` or ``"blue"``)."""
        if not isinstance(alliance, str) or alliance not in self.goals:
            raise ParameterError(f"alliance must be one of {sorted(self.goals)}, got {alliance!r}")
        return self.goals[alliance]

    def zone(self, name: str) -> LaunchZone:
        """The launch zone called ``name``."""
        for zone in self.launch_zones if isinstance(name, str) else ():
            if zone.name == name:
                return zone
        raise ParameterError(f"zone must be one of {[z.name for z in self.launch_zones]}, got {name!r}")


def _signed_area(v: np.ndarray) -> float:
    w = np.roll(v, -1, axis=0)
    return 0.5 * float(np.sum(v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1]))


def _convexity_problem(v: np.ndarray) -> str:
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


# --- loading ----------------------------------------------------------------------------------------


class _Reader:
    """Typed access to one TOML table, raising ProblemFileError with the key path."""

    def __init__(self, source: str, table: object, key_path: str):
        self.source, self.key_path = source, key_path
        if not isinstance(table, dict):
            raise ProblemFileError(source, key_path, f"must be a table, got {table!r}")
        self.table = table

    def path(self, key: str) -> str:
        return f"{self.key_path}.{key}" if self.key_path else key

    def fail(self, key: str, message: str) -> ProblemFileError:
        return ProblemFileError(self.source, self.path(key), message)

    def allow(self, keys: set[str]) -> None:
        for key in self.table:
            if key not in keys:
                raise self.fail(key, f"unknown key; expected one of {sorted(keys)}")

    def get(self, key: str) -> Any:
        if key not in self.table:
            raise ProblemFileError(self.source, self.path(key), "missing key")
        return self.table[key]

    def sub(self, key: str) -> _Reader:
        return _Reader(self.source, self.get(key), self.path(key))

    def number(self, key: str, *, positive: bool = False, nonnegative: bool = False) -> float:
        value = self.get(key)
        try:
            number = finite_scalar(value, key)
            if positive:
                positive_scalar(number, key)
            if nonnegative and number < 0.0:
                raise ParameterError(f"must be >= 0, got {number}")
        except ParameterError as exc:
            raise self.fail(
                key, f"must be a finite{' positive' if positive else ''} number, got {value!r}"
            ) from exc
        return number

    def integer(self, key: str) -> int:
        value = self.get(key)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(key, f"must be an integer, got {value!r}")
        return value

    def string(self, key: str) -> str:
        value = self.get(key)
        if not isinstance(value, str):
            raise self.fail(key, f"must be a string, got {value!r}")
        return value

    def status(self) -> str:
        value = self.string("status")
        if value not in STATUSES:
            raise self.fail("status", f"must be one of {list(STATUSES)}, got {value!r}")
        return value

    def polygon(self, key: str) -> ConvexPolygon:
        value = self.get(key)
        ok = isinstance(value, list) and all(
            isinstance(p, list)
            and len(p) == 2
            and all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in p)
            for p in value
        )
        if not ok:
            raise self.fail(key, f"must be a list of [x_in, y_in] pairs, got {value!r}")
        problem = _convexity_problem(np.asarray(value, dtype=float).reshape(-1, 2))
        if problem:
            raise self.fail(key, problem)
        return ConvexPolygon(tuple((float(x), float(y)) for x, y in value))


def _read_goal(goals: _Reader, alliance: str) -> Goal:
    g = goals.sub(alliance)
    tables = {"aim", "target", "lip", "opening", "tag", "footprint"}
    g.allow(tables)
    spec = {
        "aim": {"x_in", "y_in"},
        "target": {"height_above_launcher_ft"},
        "lip": {"height_in"},
        "opening": {"width_in", "depth_in", "height_tolerance_in"},
        "tag": {"id", "x_in", "y_in", "z_in"},
        "footprint": {"vertices_in"},
    }
    t = {name: g.sub(name) for name in sorted(tables)}
    for name, keys in spec.items():
        t[name].allow(keys | {"status"})
    return Goal(
        alliance=alliance,
        aim_xy_in=(t["aim"].number("x_in"), t["aim"].number("y_in")),
        target_height_above_launcher_ft=t["target"].number("height_above_launcher_ft"),
        lip_height_in=t["lip"].number("height_in", positive=True),
        opening_width_in=t["opening"].number("width_in", positive=True),
        opening_depth_in=t["opening"].number("depth_in", positive=True),
        opening_height_tolerance_in=t["opening"].number("height_tolerance_in", positive=True),
        tag_id=t["tag"].integer("id"),
        tag_position_in=(t["tag"].number("x_in"), t["tag"].number("y_in"), t["tag"].number("z_in")),
        footprint=t["footprint"].polygon("vertices_in"),
        status={name: t[name].status() for name in sorted(tables)},
    )


def field_from_mapping(data: dict[str, Any], source: str = "<mapping>") -> Field:
    """Build a :class:`Field` from a mapping shaped like a field file (see ``problems/fields/decode.toml``).

    Raises:
        ProblemFileError: naming ``source`` and the key path of an unknown or missing key, a wrong type,
            a bad status, a polygon that is not convex and counter-clockwise, or walls out of order.
    """
    top = _Reader(source, data, "")
    top.allow({"name", "bounds", "goals", "launch_zones"})
    bounds = top.sub("bounds")
    bounds.allow({"status", "x_min_in", "x_max_in", "y_min_in", "y_max_in"})
    walls = {k: bounds.number(k) for k in ("x_min_in", "x_max_in", "y_min_in", "y_max_in")}
    for lo, hi in (("x_min_in", "x_max_in"), ("y_min_in", "y_max_in")):
        if walls[lo] >= walls[hi]:
            raise bounds.fail(hi, f"must be above {lo} ({walls[lo]}), got {walls[hi]}")
    goals = top.sub("goals")
    goals.allow(set(ALLIANCES))
    zones_table = top.sub("launch_zones")
    if not zones_table.table:
        raise ProblemFileError(source, "launch_zones", "needs at least one zone")
    zones = []
    for name in zones_table.table:
        z = zones_table.sub(name)
        z.allow({"status", "vertices_in"})
        zones.append(LaunchZone(name, z.polygon("vertices_in"), z.status()))
    return Field(
        name=top.string("name"),
        **walls,
        goals={alliance: _read_goal(goals, alliance) for alliance in ALLIANCES},
        launch_zones=tuple(zones),
        status={"bounds": bounds.status()},
        source=source,
    )


def load_field(path: str | Path | None = None) -> Field:
    """Read a field file (TOML) into a :class:`Field`; ``None`` reads the default DECODE field.

    Raises:
        ProblemFileError: the file is missing or not TOML (with its line), or its content is wrong
            (with the key path; see :func:`field_from_mapping`).
    """
    path = DEFAULT_FIELD_PATH if path is None else check_path(path, "path")
    data = read_toml(path, "field file")
    return field_from_mapping(data, source=str(path))
