"""The field's game objects as typed, frozen dataclasses, each checking its values on construction:
goals, launch zones, keep-outs, alliance zones (bases, loading zones), spike rows, start poses, match
points, gates, the game's rules and the :class:`Field` that holds them all.

Headings are radians in the objects; every table carries the ``status`` of its values (:data:`STATUSES`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple, TypeVar

import numpy as np

from .._checks import (
    MAX_POSITION_IN,
    finite_array,
    finite_scalar,
    in_range,
    instance_of,
    items,
    pose_vector,
    positive_scalar,
)
from ..errors import ParameterError
from .polygon import ConvexPolygon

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

_ROW_TOL_IN = 1e-9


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
            score (in), the scoring window of :func:`basebot_plan.shots.scoring.scoring_window`.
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


class KeepOutPolygon(NamedTuple):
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
    def keep_outs(self) -> tuple[KeepOutPolygon, ...]:
        """The polygons no part of the robot may overlap: the goals' footprints (``"red_goal"``, ...)."""
        return tuple(
            KeepOutPolygon(f"{alliance}_goal", goal.footprint) for alliance, goal in self.goals.items()
        )


def _by_name(values: tuple[_Named, ...], name: str, alliance: str, what: str) -> _Named:
    """The one of ``values`` with this ``name`` and ``alliance``; a ParameterError listing the names."""
    _alliance(alliance, "alliance", sorted({v.alliance for v in values}))
    names = [v.name for v in values if v.alliance == alliance]
    if not isinstance(name, str) or name not in names:
        raise ParameterError(f"name must be one of {names} ({alliance}'s {what}s), got {name!r}")
    return next(v for v in values if (v.name, v.alliance) == (name, alliance))
