"""The playing field as typed, frozen objects (the team's DECODE field facts, with their statuses):
walls, goals, launch zones, spike rows, bases, loading zones, start poses and match points.

- :mod:`.polygon`: :class:`ConvexPolygon`, the outline of every area on the floor, and its geometry.
- :mod:`.model`: the game objects (:class:`Goal`, :class:`LaunchZone`, :class:`SpikeRow`, :class:`Gate`,
  :class:`GameRules`, :class:`StartPose`, ... and the :class:`Field` holding them), each checking itself.
- :mod:`.file`: :func:`load_field` reads a field file (TOML, ``problems/fields/decode.toml`` is the
  default, :data:`DEFAULT_FIELD_PATH`), refusing a bad one with a
  :class:`~basebot_plan.errors.ProblemFileError` naming the key path.

Points are ``(..., 2)`` arrays of ``[x_in, y_in]`` in the field frame (docs/design.md §1), each
coordinate within +-:data:`~basebot_plan._checks.MAX_POSITION_IN`; the geometry methods and the
constructors raise :class:`~basebot_plan.errors.ParameterError` naming the argument for anything else.
Headings are radians in the objects and degrees (``_deg`` keys) in the file.

The field is cheap to import (numpy only), so its names are imported here directly, not lazily::

    from basebot_plan.field import Field, load_field
"""

from .file import DEFAULT_FIELD_PATH, field_from_mapping, load_field
from .model import (
    ALLIANCES,
    BALLS_PER_ROW,
    COLOURS,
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
    KeepOutPolygon,
    LaunchZone,
    ScoringPoints,
    SpikeRow,
    StartPose,
    colour_string,
)
from .polygon import ConvexPolygon

__all__ = [
    "ALLIANCES",
    "BALLS_PER_ROW",
    "COLOURS",
    "DEFAULT_FIELD_PATH",
    "GOAL_TABLES",
    "MAX_HEADING_DEG",
    "MAX_TAG_ID",
    "STATUSES",
    "ZONE_RULES",
    "AllianceZone",
    "ConvexPolygon",
    "Field",
    "GameRules",
    "Gate",
    "Goal",
    "KeepOutPolygon",
    "LaunchZone",
    "ScoringPoints",
    "SpikeRow",
    "StartPose",
    "colour_string",
    "field_from_mapping",
    "load_field",
]
