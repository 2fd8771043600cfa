"""Reading a field file (TOML) into a :class:`~basebot_plan.field.model.Field`: :func:`load_field` and
:func:`field_from_mapping`.

A field file (``problems/fields/decode.toml`` is the default) gives the walls, one goal per alliance
(aim point, heights, AprilTag, keep-out footprint), the launch zones, per alliance the spike rows of
artifacts, the base, the loading zone and named start poses, and the match points, every table with the
``status`` of its values (:data:`~basebot_plan.field.model.STATUSES`). Unknown keys, missing keys, wrong
types, bad statuses, polygons that are not convex and positions outside the walls are refused with a
:class:`~basebot_plan.errors.ProblemFileError` naming the key path. Headings are degrees (``_deg`` keys)
in the file and radians in the objects.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from .._checks import MAX_POSITION_IN, finite_scalar
from .._files import check_path, default_problem_file, read_toml
from ..errors import ParameterError, ProblemFileError
from .model import (
    ALLIANCES,
    BALLS_PER_ROW,
    GOAL_TABLES,
    MAX_HEADING_DEG,
    MAX_TAG_ID,
    STATUSES,
    ZONE_RULES,
    AllianceZone,
    Field,
    GameRules,
    Gate,
    Goal,
    LaunchZone,
    ScoringPoints,
    SpikeRow,
    StartPose,
    colour_string,
)
from .polygon import ConvexPolygon, convexity_problem

T = TypeVar("T")

# The default field is problems/fields/decode.toml, shipped inside the package (editable install or wheel).
DEFAULT_FIELD_PATH = default_problem_file("fields/decode.toml")


class _Reader:
    """Typed access to one TOML table, raising ProblemFileError with the key path."""

    def __init__(self, source: str, table: object, key_path: str):
        self.source, self.key_path = source, key_path
        if not isinstance(table, dict):
            raise ProblemFileError(source, key_path, f"must be a table, got {table!r}")
        self.table = table

    def path(self, key: str) -> str:
        return f"{self.key_path}.{key}" if self.key_path and key else self.key_path or key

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

    def subs(self) -> dict[str, _Reader]:
        """Every sub-table, at least one (a table of named tables: zones, rows, poses)."""
        if not self.table:
            raise ProblemFileError(self.source, self.key_path, "needs at least one entry")
        return {name: self.sub(name) for name in self.table}

    def alliances(self, key: str) -> dict[str, _Reader]:
        """The sub-table ``key`` with one table per alliance, every alliance given."""
        table = self.sub(key)
        table.allow(set(ALLIANCES))
        return {alliance: table.sub(alliance) for alliance in ALLIANCES}

    def number(
        self, key: str, *, positive: bool = False, nonnegative: bool = False, max_abs: float | None = None
    ) -> float:
        value = self.get(key)
        kind = " positive" if positive else " non-negative" if nonnegative else ""
        within = "" if max_abs is None else f" <= {max_abs:g}" if kind else f" within +-{max_abs:g}"
        message = f"must be a finite{kind} number{within}, got {value!r}"
        try:
            number = finite_scalar(value, key, max_abs=max_abs)
        except ParameterError as exc:
            raise self.fail(key, message) from exc
        if (positive and number <= 0.0) or (nonnegative and number < 0.0):
            raise self.fail(key, message)
        return number

    def numbers(self, key: str, count: int) -> list[float]:
        value = self.get(key)
        ok = (
            isinstance(value, list)
            and len(value) == count
            and all(
                isinstance(c, (int, float)) and not isinstance(c, bool) and math.isfinite(c) for c in value
            )
        )
        if not ok:
            raise self.fail(key, f"must be a list of {count} finite numbers, got {value!r}")
        return [float(c) for c in value]

    def integer(self, key: str, *, nonnegative: bool = False) -> int:
        value = self.get(key)
        if isinstance(value, bool) or not isinstance(value, int) or (nonnegative and value < 0):
            raise self.fail(key, f"must be an integer{' >= 0' if nonnegative else ''}, got {value!r}")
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
        problem = convexity_problem(np.asarray(value, dtype=float).reshape(-1, 2))
        if problem:
            raise self.fail(key, problem)
        return ConvexPolygon(tuple((float(x), float(y)) for x, y in value))

    def build(self, key: str, make: Callable[[], T]) -> T:
        """``make()``, its ParameterError (a value the constructor refuses) reported at ``key``."""
        try:
            return make()
        except ParameterError as exc:
            raise self.fail(key, str(exc)) from exc


class _Walls:
    """The walls read from ``[bounds]``: every position a field file gives must lie within them."""

    def __init__(self, bounds: _Reader):
        self.x_min_in, self.x_max_in, self.y_min_in, self.y_max_in = (
            bounds.number(k) for k in ("x_min_in", "x_max_in", "y_min_in", "y_max_in")
        )
        for lo, hi in (("x_min_in", "x_max_in"), ("y_min_in", "y_max_in")):
            if getattr(self, lo) >= getattr(self, hi):
                raise bounds.fail(hi, f"must be above {lo} ({getattr(self, lo)}), got {getattr(self, hi)}")

    def check(self, reader: _Reader, key: str, points_in: object) -> None:
        p = np.asarray(points_in, dtype=float).reshape(-1, 2)
        outside = (
            (p[:, 0] < self.x_min_in)
            | (p[:, 0] > self.x_max_in)
            | (p[:, 1] < self.y_min_in)
            | (p[:, 1] > self.y_max_in)
        )
        if np.any(outside):
            x, y = p[int(np.argmax(outside))]
            raise reader.fail(
                key,
                f"({x:g}, {y:g}) is outside the walls (x in [{self.x_min_in:g}, {self.x_max_in:g}], "
                f"y in [{self.y_min_in:g}, {self.y_max_in:g}])",
            )

    def coordinate(self, reader: _Reader, key: str, axis: str) -> float:
        """The number at ``key``, an ``axis`` (``"x"`` or ``"y"``) coordinate within the walls."""
        value = reader.number(key)
        lo, hi = getattr(self, f"{axis}_min_in"), getattr(self, f"{axis}_max_in")
        if not lo <= value <= hi:
            raise reader.fail(key, f"{value:g} is outside the walls ({axis} in [{lo:g}, {hi:g}])")
        return value

    def polygon(self, reader: _Reader, key: str) -> ConvexPolygon:
        polygon = reader.polygon(key)
        self.check(reader, key, polygon.vertices)
        return polygon

    def as_dict(self) -> dict[str, float]:
        return {k: getattr(self, k) for k in ("x_min_in", "x_max_in", "y_min_in", "y_max_in")}


def _read_goal(g: _Reader, alliance: str, walls: _Walls) -> Goal:
    g.allow(set(GOAL_TABLES))
    spec = {
        "aim": {"x_in", "y_in"},
        "target": {"height_above_launcher_ft"},
        "lip": {"height_in"},
        "opening": {"width_in", "depth_in", "height_tolerance_in"},
        "tag": {"id", "x_in", "y_in", "z_in", "size_in", "facing_deg"},
        "footprint": {"vertices_in"},
    }
    t = {name: g.sub(name) for name in sorted(GOAL_TABLES)}
    for name, keys in spec.items():
        t[name].allow(keys | {"status"})
    return Goal(
        alliance=alliance,
        aim_xy_in=(walls.coordinate(t["aim"], "x_in", "x"), walls.coordinate(t["aim"], "y_in", "y")),
        target_height_above_launcher_ft=t["target"].number("height_above_launcher_ft"),
        lip_height_in=t["lip"].number("height_in", positive=True),
        opening_width_in=t["opening"].number("width_in", positive=True),
        opening_depth_in=t["opening"].number("depth_in", positive=True),
        opening_height_tolerance_in=t["opening"].number("height_tolerance_in", positive=True),
        tag_id=_tag_id(t["tag"]),
        tag_position_in=(t["tag"].number("x_in"), t["tag"].number("y_in"), t["tag"].number("z_in")),
        tag_size_in=t["tag"].number("size_in", positive=True),
        tag_facing_deg=t["tag"].number("facing_deg", max_abs=MAX_HEADING_DEG),
        footprint=walls.polygon(t["footprint"], "vertices_in"),
        status={name: t[name].status() for name in sorted(GOAL_TABLES)},
    )


def _tag_id(r: _Reader) -> int:
    tag = r.integer("id", nonnegative=True)
    if tag > MAX_TAG_ID:
        raise r.fail("id", f"must be an AprilTag 36h11 id in [0, {MAX_TAG_ID}], got {tag}")
    return tag


def _read_spike_row(r: _Reader, name: str, alliance: str, diameter_in: float, walls: _Walls) -> SpikeRow:
    r.allow({"status", "x_in", "ball_y_in", "colours"})
    status = r.status()
    x_in = walls.coordinate(r, "x_in", "x")
    balls = tuple((x_in, y_in) for y_in in r.numbers("ball_y_in", BALLS_PER_ROW))
    walls.check(r, "ball_y_in", balls)
    colours = r.build("colours", lambda: colour_string(r.string("colours"), "colours", BALLS_PER_ROW))
    return r.build("ball_y_in", lambda: SpikeRow(name, alliance, balls, diameter_in, status, colours))


def _read_gate(r: _Reader, alliance: str, walls: _Walls) -> Gate:
    speeds = ("approach_speed_in_per_s", "collect_speed_in_per_s")
    times = ("approach_slow_in", "push_time_s", "collect_wait_s")
    r.allow({"status", "zone_vertices_in", "push_pose", "collect_pose", *speeds, *times})
    poses = {}
    for key in ("push_pose", "collect_pose"):
        x_in, y_in, heading_deg = r.numbers(key, 3)
        walls.check(r, key, (x_in, y_in))
        if abs(heading_deg) > MAX_HEADING_DEG:
            raise r.fail(key, f"heading_deg must be within +-{MAX_HEADING_DEG:g}, got {heading_deg:g}")
        poses[key] = (x_in, y_in, math.radians(heading_deg))
    zone = walls.polygon(r, "zone_vertices_in")
    values = {k: r.number(k, positive=True) for k in speeds} | {
        k: r.number(k, nonnegative=True) for k in times
    }
    return r.build(
        "",
        lambda: Gate(alliance, zone, poses["push_pose"], poses["collect_pose"], **values, status=r.status()),
    )


def _read_rules(top: _Reader) -> GameRules:
    tables = ("ramp", "launch_rule", "motifs", "leave")
    ramp, launch, motifs, leave = (top.sub(k) for k in tables)
    ramp.allow({"status", "capacity"})
    launch.allow({"status", "zone_rule"})
    leave.allow({"status", "margin_in"})
    capacity = ramp.integer("capacity", nonnegative=True)
    if not 1 <= capacity <= 100:
        raise ramp.fail("capacity", f"must be an integer in [1, 100] artifacts, got {capacity}")
    zone_rule = launch.string("zone_rule")
    if zone_rule not in ZONE_RULES:
        raise launch.fail("zone_rule", f"must be one of {list(ZONE_RULES)}, got {zone_rule!r}")
    tags = {k: motifs.integer(k, nonnegative=True) for k in motifs.table if k != "status"}
    margin_in = leave.number("margin_in", nonnegative=True)
    status = {name: t.status() for name, t in zip(tables, (ramp, launch, motifs, leave), strict=True)}
    return motifs.build("", lambda: GameRules(capacity, zone_rule, tags, margin_in, status))


def _read_start_pose(r: _Reader, name: str, alliance: str, walls: _Walls) -> StartPose:
    r.allow({"status", "x_in", "y_in", "heading_deg"})
    x_in, y_in = walls.coordinate(r, "x_in", "x"), walls.coordinate(r, "y_in", "y")
    heading_rad = math.radians(r.number("heading_deg", max_abs=MAX_HEADING_DEG))
    return StartPose(name, alliance, (x_in, y_in, heading_rad), r.status())


def _read_alliance_zone(r: _Reader, alliance: str, walls: _Walls) -> AllianceZone:
    r.allow({"status", "vertices_in"})
    return AllianceZone(alliance, walls.polygon(r, "vertices_in"), r.status())


def _read_points(r: _Reader) -> ScoringPoints:
    keys = ("leave", "classified", "overflow", "pattern", "base_partial", "base_full")
    r.allow(set(keys) | {"status"})
    return ScoringPoints(**{k: r.integer(k, nonnegative=True) for k in keys}, status=r.status())


def field_from_mapping(data: dict[str, Any], source: str = "<mapping>") -> Field:
    """Build a :class:`Field` from a mapping shaped like a field file (see ``problems/fields/decode.toml``).

    Raises:
        ProblemFileError: naming ``source`` and the key path of an unknown or missing key, a wrong type,
            a bad status, a polygon that is not convex and counter-clockwise, walls out of order, or a
            position (polygon vertex, artifact, start pose) outside the walls.
    """
    top = _Reader(source, data, "")
    top.allow(
        {
            "name",
            "bounds",
            "artifact",
            "points",
            "goals",
            "launch_zones",
            "spike_rows",
            "bases",
            "loading_zones",
            "start_poses",
            "gates",
            "ramp",
            "launch_rule",
            "motifs",
            "leave",
        }
    )
    bounds = top.sub("bounds")
    bounds.allow({"status", "x_min_in", "x_max_in", "y_min_in", "y_max_in"})
    walls = _Walls(bounds)
    artifact = top.sub("artifact")
    artifact.allow({"status", "diameter_in"})
    diameter_in = artifact.number("diameter_in", positive=True, max_abs=MAX_POSITION_IN)
    zones = []
    for name, z in top.sub("launch_zones").subs().items():
        z.allow({"status", "vertices_in"})
        zones.append(LaunchZone(name, walls.polygon(z, "vertices_in"), z.status()))
    rows = [
        _read_spike_row(r, name, alliance, diameter_in, walls)
        for alliance, rows_table in top.alliances("spike_rows").items()
        for name, r in rows_table.subs().items()
    ]
    poses = [
        _read_start_pose(r, name, alliance, walls)
        for alliance, poses_table in top.alliances("start_poses").items()
        for name, r in poses_table.subs().items()
    ]
    return Field(
        name=top.string("name"),
        **walls.as_dict(),
        goals={alliance: _read_goal(g, alliance, walls) for alliance, g in top.alliances("goals").items()},
        launch_zones=tuple(zones),
        spike_rows=tuple(rows),
        bases={a: _read_alliance_zone(r, a, walls) for a, r in top.alliances("bases").items()},
        loading_zones={
            a: _read_alliance_zone(r, a, walls) for a, r in top.alliances("loading_zones").items()
        },
        start_poses=tuple(poses),
        points=_read_points(top.sub("points")),
        gates={a: _read_gate(r, a, walls) for a, r in top.alliances("gates").items()},
        rules=_read_rules(top),
        artifact_diameter_in=diameter_in,
        status={"bounds": bounds.status(), "artifact": artifact.status()},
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
