"""The playing field as typed, frozen objects (the team's DECODE field facts, with their statuses):
walls, goals, launch zones, spike rows, bases, loading zones, start poses and match points.

A field file (TOML, ``problems/fields/decode.toml`` is the default) gives the walls, one goal per
alliance (aim point, heights, AprilTag, keep-out footprint), the launch zones, per alliance the spike
rows of artifacts, the base, the loading zone and named start poses, and the match points, every table
with the ``status`` of its values (:data:`STATUSES`). :func:`load_field` reads one, rejecting unknown
keys, missing keys, wrong types, bad statuses, polygons that are not convex and positions outside the
walls with a :class:`~basebot_plan.errors.ProblemFileError` naming the key path.

Points are ``(..., 2)`` arrays of ``[x_in, y_in]`` in the field frame (docs/design.md §1), each
coordinate within +-:data:`~basebot_plan._checks.MAX_POSITION_IN`; the geometry methods and the
constructors raise :class:`~basebot_plan.errors.ParameterError` naming the argument for anything else.
Headings are radians in the objects and degrees (``_deg`` keys) in the file.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple, TypeVar

import numpy as np

from ._checks import (
    MAX_POSITION_IN,
    finite_array,
    finite_scalar,
    in_range,
    instance_of,
    items,
    pose_vector,
    positive_scalar,
)
from ._files import check_path, default_problem_file, read_toml
from .errors import ParameterError, ProblemFileError

STATUSES = ("confirmed", "corroborated", "estimated", "tuned")
"""How sure a value is: an official source; several team sources agree; one source or a derivation;
a tuned value of the technical reference."""

ALLIANCES = ("red", "blue")

GOAL_TABLES = ("aim", "target", "lip", "opening", "tag", "footprint")
"""The tables of one goal in a field file, each with its own status."""

BALLS_PER_ROW = 3
"""Artifacts on one spike row."""

COLOURS = ("G", "P")
"""Artifact colours: green and purple. A row of artifacts is a string of them (``"GPP"``)."""

ZONE_RULES = ("center", "footprint")
"""How much of the robot must be over a launch zone to launch: its centre, or any part of its outline."""

MAX_HEADING_DEG = 360.0
"""Largest |heading_deg| a field file may give: beyond a full turn it is a typo."""

MAX_TAG_ID = 586
"""The largest id of the AprilTag 36h11 family, which FTC uses."""

T = TypeVar("T")

# The default field is problems/fields/decode.toml, shipped inside the package (editable install or wheel).
DEFAULT_FIELD_PATH = default_problem_file("fields/decode.toml")

_AREA_TOL = 1e-9
_ROW_TOL_IN = 1e-9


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


def _alliance(value: object, name: str, available: tuple[str, ...] | list[str] = ALLIANCES) -> str:
    if not isinstance(value, str) or value not in available:
        raise ParameterError(f"{name} must be one of {list(available)}, got {value!r}")
    return value


@dataclass(frozen=True)
class Goal:
    """One alliance's goal (DECODE field facts).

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
        tag_size_in: the tag's printed size (in, the FTC SDK's 6.5 in).
        tag_facing_deg: the direction the tag's face points, into the field (deg, CCW from +x);
            :attr:`tag_facing_rad` in radians.
        footprint: the goal's base on the floor, a keep-out.
        status: ``{table: status}`` for each of the goal's tables (:data:`GOAL_TABLES`).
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
    tag_size_in: float
    tag_facing_deg: float
    footprint: ConvexPolygon
    status: dict[str, str]

    def __post_init__(self) -> None:
        _alliance(self.alliance, "Goal.alliance")
        if finite_array(self.aim_xy_in, "Goal.aim_xy_in").shape != (2,):
            raise ParameterError(f"Goal.aim_xy_in must be (x_in, y_in), got {self.aim_xy_in!r}")
        finite_scalar(self.target_height_above_launcher_ft, "Goal.target_height_above_launcher_ft")
        for name in ("lip_height_in", "opening_width_in", "opening_depth_in", "opening_height_tolerance_in"):
            positive_scalar(getattr(self, name), f"Goal.{name}")
        if (
            isinstance(self.tag_id, bool)
            or not isinstance(self.tag_id, int)
            or not 0 <= self.tag_id <= MAX_TAG_ID
        ):
            raise ParameterError(
                f"Goal.tag_id must be an AprilTag id in [0, {MAX_TAG_ID}], got {self.tag_id!r}"
            )
        if finite_array(self.tag_position_in, "Goal.tag_position_in").shape != (3,):
            raise ParameterError(
                f"Goal.tag_position_in must be (x_in, y_in, z_in), got {self.tag_position_in!r}"
            )
        positive_scalar(self.tag_size_in, "Goal.tag_size_in")
        in_range(self.tag_facing_deg, "Goal.tag_facing_deg", -MAX_HEADING_DEG, MAX_HEADING_DEG, "deg")
        instance_of(self.footprint, ConvexPolygon, "Goal.footprint")
        instance_of(self.status, dict, "Goal.status")
        if set(self.status) != set(GOAL_TABLES):
            raise ParameterError(
                f"Goal.status must have the keys {list(GOAL_TABLES)}, got {sorted(self.status)}"
            )
        for table, status in self.status.items():
            _status(status, f"Goal.status[{table!r}]")

    @property
    def aim(self) -> np.ndarray:
        """The aim point (2,), in."""
        return np.asarray(self.aim_xy_in, dtype=float)

    @property
    def tag_facing_rad(self) -> float:
        """The tag's facing direction (rad, CCW from +x)."""
        return math.radians(self.tag_facing_deg)


class KeepOutZone(NamedTuple):
    """A polygon the robot's footprint may not overlap (a goal's base); unpacks as ``name, polygon``.

    Attributes:
        name: what it is (``"red_goal"``, ``"blue_goal"``).
        polygon: its outline (a :class:`Goal`'s ``footprint``; its status is the goal's
            ``status["footprint"]``).
    """

    name: str
    polygon: ConvexPolygon


@dataclass(frozen=True)
class AllianceZone:
    """One alliance's area on the floor: its base or its loading zone (DECODE field facts, "Artifacts and
    zones"). Neither is a keep-out.

    Attributes:
        alliance: ``"red"`` or ``"blue"``.
        polygon: its outline.
        status: how sure its vertices are (:data:`STATUSES`).
    """

    alliance: str
    polygon: ConvexPolygon
    status: str

    def __post_init__(self) -> None:
        _alliance(self.alliance, "AllianceZone.alliance")
        instance_of(self.polygon, ConvexPolygon, "AllianceZone.polygon")
        _status(self.status, "AllianceZone.status")


@dataclass(frozen=True)
class SpikeRow:
    """A row of artifacts on the floor at one x, ready for an intake pass along y.

    Attributes:
        name: the row's name in the field file (``"goal_side"``, ``"middle"``, ``"audience_side"``).
        alliance: ``"red"`` or ``"blue"``.
        ball_positions_in: the artifacts' centres ``((x_in, y_in), ...)``, :data:`BALLS_PER_ROW` of them
            at one x, in the file's order, no two closer than ``ball_diameter_in`` (they may touch).
        ball_diameter_in: the artifact's diameter (in).
        status: how sure the positions are (:data:`STATUSES`).
        colours: each artifact's colour (:data:`COLOURS`), in the order of ``ball_positions_in``.
    """

    name: str
    alliance: str
    ball_positions_in: tuple[tuple[float, float], ...]
    ball_diameter_in: float
    status: str
    colours: str = "PPP"

    def __post_init__(self) -> None:
        instance_of(self.name, str, "SpikeRow.name")
        _alliance(self.alliance, "SpikeRow.alliance")
        balls = finite_array(self.ball_positions_in, "SpikeRow.ball_positions_in", max_abs=MAX_POSITION_IN)
        if balls.shape != (BALLS_PER_ROW, 2):
            raise ParameterError(
                f"SpikeRow.ball_positions_in must have shape ({BALLS_PER_ROW}, 2), got shape {balls.shape}"
            )
        diameter = positive_scalar(
            self.ball_diameter_in, "SpikeRow.ball_diameter_in", max_abs=MAX_POSITION_IN
        )
        if np.ptp(balls[:, 0]) > _ROW_TOL_IN:
            raise ParameterError(
                f"SpikeRow.ball_positions_in must share one x, got x = {balls[:, 0].tolist()}"
            )
        gaps = np.diff(np.sort(balls[:, 1]))
        if np.any(gaps < diameter - _ROW_TOL_IN):
            raise ParameterError(
                f"SpikeRow.ball_positions_in must be at least ball_diameter_in ({diameter:g} in) apart, "
                f"got y = {balls[:, 1].tolist()}"
            )
        _status(self.status, "SpikeRow.status")
        colour_string(self.colours, "SpikeRow.colours", BALLS_PER_ROW)
        object.__setattr__(self, "ball_positions_in", tuple((float(x), float(y)) for x, y in balls))

    @property
    def ball_positions(self) -> np.ndarray:
        """The artifacts' centres (3, 2), in."""
        return np.asarray(self.ball_positions_in, dtype=float)

    @property
    def x_in(self) -> float:
        """The row's x (in)."""
        return self.ball_positions_in[0][0]

    @property
    def y_range_in(self) -> tuple[float, float]:
        """``(y_min_in, y_max_in)``: the row's extent along y, the balls' edges included (centres -+ r)."""
        y = self.ball_positions[:, 1]
        r = 0.5 * self.ball_diameter_in
        return float(y.min() - r), float(y.max() + r)

    @property
    def centre_in(self) -> np.ndarray:
        """The middle of the row (2,), in: ``(x_in, mean of y_range_in)``."""
        return np.array([self.x_in, 0.5 * sum(self.y_range_in)])


@dataclass(frozen=True)
class StartPose:
    """A named pose the robot may start a routine from.

    Attributes:
        name: its name in the field file (``"goal_side"``, ``"audience_side"``).
        alliance: ``"red"`` or ``"blue"``.
        pose_field: ``(x_in, y_in, heading_rad)`` of the robot's centre; the heading as the file gives it
            (not wrapped).
        status: how sure the pose is (:data:`STATUSES`).
    """

    name: str
    alliance: str
    pose_field: tuple[float, float, float]
    status: str

    def __post_init__(self) -> None:
        instance_of(self.name, str, "StartPose.name")
        _alliance(self.alliance, "StartPose.alliance")
        pose = pose_vector(self.pose_field, "StartPose.pose_field")
        _status(self.status, "StartPose.status")
        object.__setattr__(self, "pose_field", tuple(float(v) for v in pose))

    @property
    def pose(self) -> np.ndarray:
        """``[x_in, y_in, heading_rad]`` (3,)."""
        return np.asarray(self.pose_field, dtype=float)


@dataclass(frozen=True)
class ScoringPoints:
    """Points per scoring achievement (DECODE field facts, "Match"; several team sources, not the manual),
    to estimate what a routine scores. The meanings are as teams describe them.

    Attributes:
        leave: the robot off the launch line at the end of the autonomous period.
        classified: an artifact scored through the goal onto the ramp.
        overflow: an artifact scored through the goal with no room on the ramp.
        pattern: per ramp slot whose colour matches the motif.
        base_partial, base_full: a robot partly or fully in its base at the end of the match.
        status: how sure the values are (:data:`STATUSES`).
    """

    leave: int
    classified: int
    overflow: int
    pattern: int
    base_partial: int
    base_full: int
    status: str

    def __post_init__(self) -> None:
        for name in ("leave", "classified", "overflow", "pattern", "base_partial", "base_full"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise ParameterError(f"ScoringPoints.{name} must be an integer >= 0, got {value!r}")
        _status(self.status, "ScoringPoints.status")


def colour_string(value: object, name: str, length: int | None = None) -> str:
    """``value``, a string of artifact colours (:data:`COLOURS`), of ``length`` if given."""
    ok = isinstance(value, str) and all(c in COLOURS for c in value)
    if not ok or (length is not None and len(value) != length):
        count = f"{length} " if length is not None else ""
        raise ParameterError(
            f"{name} must be a string of {count}artifact colours {'/'.join(COLOURS)} (green, purple), "
            f"e.g. 'GPP', got {value!r}"
        )
    return value


@dataclass(frozen=True)
class Gate:
    """One alliance's gate, where its ramp meets the centre line: pushing its lever empties the ramp onto
    the field beside it, and the robot collects from what it released (DECODE field facts, "Ramp and
    gate", and teams' public autos).

    Attributes:
        alliance: ``"red"`` or ``"blue"``.
        zone: the gate zone on the floor.
        push_pose_field: ``(x_in, y_in, heading_rad)`` where the robot pushes the lever.
        collect_pose_field: where it ends the pass that collects the released artifacts.
        approach_speed_in_per_s: the speed cap over the last ``approach_slow_in`` of the drive to
            ``push_pose_field`` (in/s, in).
        collect_speed_in_per_s: the speed cap of the collecting pass (in/s).
        push_time_s: how long the robot holds against the lever (s).
        collect_wait_s: how long it waits at ``collect_pose_field`` for the artifacts (s).
        status: how sure the values are (:data:`STATUSES`).
    """

    alliance: str
    zone: ConvexPolygon
    push_pose_field: tuple[float, float, float]
    collect_pose_field: tuple[float, float, float]
    approach_speed_in_per_s: float
    approach_slow_in: float
    collect_speed_in_per_s: float
    push_time_s: float
    collect_wait_s: float
    status: str

    def __post_init__(self) -> None:
        _alliance(self.alliance, "Gate.alliance")
        instance_of(self.zone, ConvexPolygon, "Gate.zone")
        for name in ("push_pose_field", "collect_pose_field"):
            pose = pose_vector(getattr(self, name), f"Gate.{name}")
            object.__setattr__(self, name, tuple(float(v) for v in pose))
        for name in ("approach_speed_in_per_s", "collect_speed_in_per_s"):
            in_range(getattr(self, name), f"Gate.{name}", 1.0, 1000.0, "in/s")
        for name, high in (
            ("approach_slow_in", MAX_POSITION_IN),
            ("push_time_s", 30.0),
            ("collect_wait_s", 30.0),
        ):
            in_range(getattr(self, name), f"Gate.{name}", 0.0, high, "in" if name.endswith("_in") else "s")
        _status(self.status, "Gate.status")


@dataclass(frozen=True)
class GameRules:
    """How the game counts, as the field file reads its rules (team sources, not the game manual; each
    table with its status, so a team edits one file when the manual says otherwise).

    Attributes:
        ramp_capacity: artifacts one ramp holds (9): a scored artifact that finds room is CLASSIFIED,
            one that finds the ramp full is OVERFLOW.
        zone_rule: how much of the robot must be over a launch zone to launch (:data:`ZONE_RULES`).
        motifs: ``{motif: obelisk tag id}``, e.g. ``{"GPP": 21, "PGP": 22, "PPG": 23}``.
        leave_margin_in: how far a ``leave`` park keeps the footprint from every launch zone (in).
        status: ``{table: status}`` for ``ramp``, ``launch_rule``, ``motifs`` and ``leave``.
    """

    ramp_capacity: int
    zone_rule: str
    motifs: dict[str, int]
    leave_margin_in: float
    status: dict[str, str]

    def __post_init__(self) -> None:
        if isinstance(self.ramp_capacity, bool) or not isinstance(self.ramp_capacity, int):
            raise ParameterError(f"GameRules.ramp_capacity must be an integer, got {self.ramp_capacity!r}")
        in_range(self.ramp_capacity, "GameRules.ramp_capacity", 1, 100, "artifacts")
        if self.zone_rule not in ZONE_RULES:
            raise ParameterError(
                f"GameRules.zone_rule must be one of {list(ZONE_RULES)}, got {self.zone_rule!r}"
            )
        instance_of(self.motifs, dict, "GameRules.motifs")
        if not self.motifs:
            raise ParameterError("GameRules.motifs must name at least one motif")
        for motif, tag in self.motifs.items():
            colour_string(motif, "GameRules.motifs key", BALLS_PER_ROW)
            if isinstance(tag, bool) or not isinstance(tag, int) or not 0 <= tag <= MAX_TAG_ID:
                raise ParameterError(
                    f"GameRules.motifs[{motif!r}] must be an AprilTag id in [0, {MAX_TAG_ID}], got {tag!r}"
                )
        in_range(self.leave_margin_in, "GameRules.leave_margin_in", 0.0, 36.0, "in")
        instance_of(self.status, dict, "GameRules.status")
        for table, status in self.status.items():
            _status(status, f"GameRules.status[{table!r}]")

    def motif(self, value: object, name: str = "motif") -> str:
        """``value``, one of :attr:`motifs` (``"GPP"``...)."""
        if not isinstance(value, str) or value not in self.motifs:
            raise ParameterError(f"{name} must be one of {sorted(self.motifs)} (or none), got {value!r}")
        return value


_Named = TypeVar("_Named", SpikeRow, StartPose)  # what is looked up by (name, alliance)


@dataclass(frozen=True)
class Field:
    """The field: walls, goals, launch zones, and each alliance's spike rows, base, loading zone and
    start poses.

    Attributes:
        name: the field's name.
        x_min_in, x_max_in, y_min_in, y_max_in: the walls (in), nominal (docs/design.md §1); a robot's
            ``footprint.wall_clearance_in`` keeps it further from them.
        goals: ``{"red": Goal, "blue": Goal}``.
        launch_zones: every launch zone (a union of convex pieces).
        spike_rows: every spike row, of both alliances; unique by ``(name, alliance)``.
        bases: ``{alliance: AllianceZone}``, where a robot parks at the end of the match.
        loading_zones: ``{alliance: AllianceZone}``, where the human player hands in artifacts.
        start_poses: every named start pose, of both alliances; unique by ``(name, alliance)``.
        points: the match points.
        gates: ``{alliance: Gate}``.
        rules: how the game counts (:class:`GameRules`).
        artifact_diameter_in: the game piece's diameter (in); every spike row's ``ball_diameter_in``.
        status: ``{table: status}`` for the field-level tables (``bounds``, ``artifact``).
        source: the file it was read from (``""`` if built in code).
    """

    name: str
    x_min_in: float
    x_max_in: float
    y_min_in: float
    y_max_in: float
    goals: dict[str, Goal]
    launch_zones: tuple[LaunchZone, ...]
    spike_rows: tuple[SpikeRow, ...]
    bases: dict[str, AllianceZone]
    loading_zones: dict[str, AllianceZone]
    start_poses: tuple[StartPose, ...]
    points: ScoringPoints
    gates: dict[str, Gate]
    rules: GameRules
    artifact_diameter_in: float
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
        for attr in ("bases", "loading_zones"):
            instance_of(getattr(self, attr), dict, f"Field.{attr}")
            for key, area in getattr(self, attr).items():
                instance_of(area, AllianceZone, f"Field.{attr}[{key!r}]")
                if area.alliance != key:
                    raise ParameterError(f"Field.{attr}[{key!r}] is {area.alliance!r}'s, not {key!r}'s")
        diameter = positive_scalar(self.artifact_diameter_in, "Field.artifact_diameter_in")
        rows = self._named("spike_rows", SpikeRow)
        for i, row in enumerate(rows):
            if row.ball_diameter_in != diameter:
                raise ParameterError(
                    f"Field.spike_rows[{i}].ball_diameter_in must equal Field.artifact_diameter_in "
                    f"({diameter:g}), got {row.ball_diameter_in:g}"
                )
        self._named("start_poses", StartPose)
        instance_of(self.points, ScoringPoints, "Field.points")
        instance_of(self.gates, dict, "Field.gates")
        for key, gate in self.gates.items():
            instance_of(gate, Gate, f"Field.gates[{key!r}]")
            if gate.alliance != key:
                raise ParameterError(f"Field.gates[{key!r}] is {gate.alliance!r}'s, not {key!r}'s")
        instance_of(self.rules, GameRules, "Field.rules")

    def _named(self, attr: str, cls: type[_Named]) -> tuple[_Named, ...]:
        """Check ``attr`` holds ``cls`` objects, unique by ``(name, alliance)``; keep it as a tuple."""
        values = items(getattr(self, attr), f"Field.{attr}", f"{cls.__name__} objects")
        seen = set()
        for i, value in enumerate(values):
            instance_of(value, cls, f"Field.{attr}[{i}]")
            key = (value.name, value.alliance)
            if key in seen:
                raise ParameterError(f"Field.{attr}[{i}]: {key[1]}'s {key[0]!r} is given twice")
            seen.add(key)
        object.__setattr__(self, attr, values)
        return values

    def goal(self, alliance: str = "red") -> Goal:
        """The goal of ``alliance`` (``"red"`` or ``"blue"``)."""
        return self.goals[_alliance(alliance, "alliance", sorted(self.goals))]

    def zone(self, name: str) -> LaunchZone:
        """The launch zone called ``name``."""
        for zone in self.launch_zones if isinstance(name, str) else ():
            if zone.name == name:
                return zone
        raise ParameterError(f"zone must be one of {[z.name for z in self.launch_zones]}, got {name!r}")

    def spike_row(self, name: str, alliance: str) -> SpikeRow:
        """The spike row called ``name`` of ``alliance``."""
        return _by_name(self.spike_rows, name, alliance, "spike row")

    def start_pose(self, name: str, alliance: str) -> np.ndarray:
        """The start pose called ``name`` of ``alliance``: ``[x_in, y_in, heading_rad]`` (3,)."""
        return _by_name(self.start_poses, name, alliance, "start pose").pose

    def base(self, alliance: str) -> ConvexPolygon:
        """The base of ``alliance``."""
        return self.bases[_alliance(alliance, "alliance", sorted(self.bases))].polygon

    def gate(self, alliance: str) -> Gate:
        """The gate of ``alliance``."""
        return self.gates[_alliance(alliance, "alliance", sorted(self.gates))]

    def loading_zone(self, alliance: str) -> ConvexPolygon:
        """The loading zone of ``alliance``."""
        return self.loading_zones[_alliance(alliance, "alliance", sorted(self.loading_zones))].polygon

    @property
    def keep_outs(self) -> tuple[KeepOutZone, ...]:
        """The polygons no part of the robot may overlap: the goals' footprints (``"red_goal"``, ...)."""
        return tuple(KeepOutZone(f"{alliance}_goal", goal.footprint) for alliance, goal in self.goals.items())


def _by_name(values: tuple[_Named, ...], name: str, alliance: str, what: str) -> _Named:
    """The one of ``values`` with this ``name`` and ``alliance``; a ParameterError listing the names."""
    _alliance(alliance, "alliance", sorted({v.alliance for v in values}))
    names = [v.name for v in values if v.alliance == alliance]
    if not isinstance(name, str) or name not in names:
        raise ParameterError(f"name must be one of {names} ({alliance}'s {what}s), got {name!r}")
    return next(v for v in values if (v.name, v.alliance) == (name, alliance))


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
        problem = _convexity_problem(np.asarray(value, dtype=float).reshape(-1, 2))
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
