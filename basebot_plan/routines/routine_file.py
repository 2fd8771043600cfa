"""Routine files: a TOML format for :class:`~basebot_plan.routines.routine.Routine` (docs/design.md §10).

A routine file (``problems/routines/*.toml``; ``example_annotated.toml`` shows every key) gives the
routine's header at the top level and one ``[[actions]]`` table per action, in order::

    name = "Red goal side: preload and two spike rows"   # required
    alliance = "red"            # required: the alliance its coordinates are written for
    start = "goal_side"         # required: a start pose of the field file, or [x_in, y_in, heading_deg]
    time_limit_s = 30.0         # optional (30 s, the autonomous period)
    preloaded = 3               # optional (3)
    preload_colours = "GPP"     # optional ("GPP" cut to preloaded): their colours, in launch order
    motif = "GPP"               # optional (none): the obelisk's motif PATTERN is scored against
    optimize = false            # optional (false): plan every leg as a free path (optimize_path)
    on_the_move = false         # optional (false): fire every volley on the move where it can
    on_the_move_max_loss = 0.05 # optional (0.05): ... only where it scores at most this much less often

    [[actions]]
    type = "shoot"
    balls = 3                   # optional (3)
    pose = "auto"               # optional ("auto": the shot planner's pose), or [x_in, y_in, heading_deg]
    on_the_move = true          # optional (the routine's): fire while driving on through the pose
    speed_in_per_s = 20.0       # optional (the robot file's moving_shot_speed_in_per_s): cap while firing

    [[actions]]
    type = "intake"
    row = "goal_side"           # required: a spike row of the field file (goal_side, middle, audience_side)
    speed_in_per_s = 20.0       # optional (20 in/s)

    [[actions]]
    type = "gate"               # push the gate's lever (the ramp empties) and collect what it released
    speed_in_per_s = 20.0       # optional (the field file's gate): the collecting pass's speed cap

    [[actions]]
    type = "drive"
    waypoints = [[-24.0, 30.0, 135.0], [-24.0, 20.0, 135.0]]   # [x_in, y_in, heading_deg] after the
    # robot's pose; or instead: to = "audience_side" (a start pose of the field file)
    heading = "spline"          # optional (spline): spline, tangent, reversed, constant, linear, face-goal
    speed_in_per_s = 30.0       # optional (no cap)
    optimize = true             # optional (the routine's): this drive as a free path, or not

    [[actions]]
    type = "turn"
    heading_deg = 90.0          # required

    [[actions]]
    type = "wait"
    duration_s = 0.5            # required

    [[actions]]
    type = "park"
    where = "leave"             # optional (leave): leave, base, or a launch zone's name (near, far)
    margin_in = 2.0             # optional (the field file's leave margin): footprint to every zone

Units are in the key names; angles are degrees in files (``heading_deg``, a pose's third number) and
radians in the model (:func:`~basebot_plan.routines.routine.degrees_to_heading`). The heading modes are
those of :mod:`basebot_plan.motion.paths`: ``spline`` :class:`Spline`, ``tangent`` :class:`Tangent`,
``reversed`` ``Tangent(pi)`` (driving backwards), ``constant`` :class:`Constant`, ``linear``
:class:`Linear`, and ``face-goal`` ``Face`` at the aim point of the routine's alliance's goal, looked
up in the field when the file is read. A routine serves both alliances:
:meth:`~basebot_plan.routines.routine.Routine.for_alliance` mirrors the given coordinates (y -> -y,
heading -> -heading), and with them the face-goal point, which maps one goal's aim point onto the
other's because the field file's goals are mirrored in y.

Loading is strict: an unknown or missing key, a wrong type or unit, a name the field does not have
(start pose, spike row, parking place), a position outside the field's walls, or a value the routine
model refuses raises :class:`~basebot_plan.errors.ProblemFileError` with the file, the key path
(``actions[2].row``, actions counted from 0), the line where the file's text shows it, and what was
expected.
"""

from __future__ import annotations

import difflib
import math
import os
import re
from collections.abc import Callable
from importlib.resources.abc import Traversable
from typing import Any, TypeVar

from .._checks import instance_of
from .._files import check_path, default_problem_file, read_toml
from ..errors import ParameterError, ProblemFileError
from ..field import ALLIANCES, Field, load_field
from ..motion.paths import Constant, Face, HeadingMode, Linear, Spline, Tangent
from .routine import Action, DriveTo, GateVisit, Intake, Park, Routine, Shoot, Turn, Wait, degrees_to_heading

T = TypeVar("T")

DEFAULT_ROUTINE_PATH = default_problem_file("routines/red_goal_two_rows.toml")
"""``problems/routines/red_goal_two_rows.toml``, shipped inside the package: the default routine."""

PARK_PLACES = ("leave", "base")
"""Where :class:`~basebot_plan.routines.routine.Park` may end besides a launch zone."""

HEADING_MODES = ("spline", "tangent", "reversed", "constant", "linear", "face-goal")
"""The heading mode names a ``drive`` action's ``heading`` takes."""

# The top-level keys: what a missing one should be (None: optional).
_TOP_KEYS = {
    "name": 'what the team calls the routine, e.g. name = "Preload and leave"',
    "alliance": f"the alliance the file's coordinates are written for, one of {list(ALLIANCES)}",
    "start": "a start pose of the field file (goal_side, audience_side) or [x_in, y_in, heading_deg]",
    "time_limit_s": None,
    "preloaded": None,
    "preload_colours": None,
    "motif": None,
    "optimize": None,
    "on_the_move": None,
    "on_the_move_max_loss": None,
}
_ACTION_KEYS: dict[str, set[str]] = {
    "shoot": {"balls", "pose", "on_the_move", "speed_in_per_s"},
    "intake": {"row", "speed_in_per_s"},
    "gate": {"speed_in_per_s"},
    "drive": {"waypoints", "to", "heading", "speed_in_per_s", "optimize"},
    "turn": {"heading_deg"},
    "wait": {"duration_s"},
    "park": {"where", "margin_in"},
}
_UNITS = {"_in_per_s": "inches per second", "_deg": "degrees", "_s": "seconds", "_in": "inches"}
# Other unit endings a user may write: a key with one of these is the same quantity as ours in another unit.
_OTHER_UNITS = ("_ft_per_s", "_m_per_s", "_per_s", "_rad", "_ms", "_sec", "_ft", "_m", "_mm", "_cm")
_HEADING_ADVICE = (
    "to end at a heading, give it as the last waypoint's third number (degrees), or add an action "
    'with type = "turn" and heading_deg'
)
_EXAMPLES = {
    "speed_in_per_s": "30.0",
    "time_limit_s": "30.0",
    "duration_s": "0.5",
    "heading_deg": "90.0",
    "margin_in": "2.0",
}
_HEADER = re.compile(r"^\s*\[\[?\s*([A-Za-z0-9_.\"' -]+?)\s*\]\]?\s*(#.*)?$")


def routine_from_mapping(
    data: dict[str, Any], source: str = "<mapping>", field: Field | None = None
) -> Routine:
    """Build a :class:`Routine` from a mapping shaped like a routine file (module docstring).

    Args:
        data: the parsed file (``tomllib.loads`` of it).
        source: what to call it in errors (the file's path).
        field: the field whose names (start poses, spike rows, launch zones), walls and goals the routine
            is checked against and resolved with; the default DECODE field if ``None``.

    Raises:
        ProblemFileError: naming ``source`` and the key path of an unknown or missing key, a wrong type
            or unit, an unknown name, or a value the routine model refuses.
    """
    return _Reader(source, None, _field(field)).routine(data)


def load_routine(path: str | os.PathLike | None = None, field: Field | None = None) -> Routine:
    """Read a routine file (TOML) into a :class:`Routine`; ``None`` reads the default routine
    (:data:`DEFAULT_ROUTINE_PATH`).

    Args:
        path: the routine file.
        field: as for :func:`routine_from_mapping` (the default DECODE field if ``None``).

    Raises:
        ParameterError: ``path`` is not a str or an os.PathLike, or ``field`` is not a Field.
        ProblemFileError: the file is missing, unreadable, not UTF-8 or not TOML (with its line), or its
            content is wrong (with the key path and, where the text shows it, the line; see
            :func:`routine_from_mapping`).
    """
    path = DEFAULT_ROUTINE_PATH if path is None else check_path(path, "path")
    field = _field(field)
    data = read_toml(path, "routine file")
    return _Reader(str(path), path, field).routine(data)


def _field(field: object) -> Field:
    return load_field() if field is None else instance_of(field, Field, "field", "load one with load_field()")


class _Reader:
    """Typed access to one routine file's mapping, raising ProblemFileError with key path and line."""

    def __init__(self, source: str, path: Traversable | os.PathLike | None, field: Field):
        self.source, self.path, self.field = source, path, field
        self.alliance = ""  # set from the file before any name is looked up

    def fail(self, key_path: str, message: str) -> ProblemFileError:
        return ProblemFileError(self.source, key_path, message, line=self.line(key_path))

    def line(self, key_path: str) -> int | None:
        """The line of ``key_path`` in the file's text, read again only now that an error needs it."""
        if self.path is None:
            return None
        try:
            text = self.path.read_bytes().decode("utf-8")
        except (OSError, ValueError):
            return None
        return _line_of(text.replace("\r\n", "\n").replace("\r", "\n"), key_path)

    # --- values ---------------------------------------------------------------------------------

    def keys(self, table: dict[str, Any], key_path: str, known: set[str], what: str) -> None:
        for key, value in table.items():
            if key not in known:
                raise self.fail(
                    _join(key_path, key),
                    f"unknown key; {what} takes {sorted(known)}{_key_hint(key, value, known)}",
                )

    def number(self, value: object, key_path: str) -> float:
        if not _is_number(value):
            key = key_path.rsplit(".", 1)[-1]
            unit = next((u for suffix, u in _UNITS.items() if key.endswith(suffix)), "")
            example = f" (e.g. {key} = {_EXAMPLES[key]})" if key in _EXAMPLES else ""
            raise self.fail(
                key_path,
                f"must be a finite number{f' of {unit}' if unit else ''}{example}, got {_describe(value)}",
            )
        return float(value)

    def integer(self, value: object, key_path: str) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(key_path, f"must be an integer (a count of artifacts), got {_describe(value)}")
        return value

    def boolean(self, value: object, key_path: str) -> bool:
        if not isinstance(value, bool):
            raise self.fail(key_path, f"must be true or false, got {_describe(value)}")
        return value

    def string(self, value: object, key_path: str, expected: str = "a string") -> str:
        if not isinstance(value, str):
            raise self.fail(key_path, f"must be {expected}, got {_describe(value)}")
        return value

    def pose(self, value: object, key_path: str) -> tuple[float, float, float]:
        """``[x_in, y_in, heading_deg]`` inside the field's walls as ``(x_in, y_in, heading_rad)``."""
        if not isinstance(value, list) or len(value) != 3 or not all(_is_number(v) for v in value):
            raise self.fail(
                key_path,
                f"must be a pose [x_in, y_in, heading_deg] of finite numbers, got {_describe(value)}",
            )
        x, y, heading_deg = (float(v) for v in value)
        f = self.field
        for name, v, low, high in (("x", x, f.x_min_in, f.x_max_in), ("y", y, f.y_min_in, f.y_max_in)):
            if not low <= v <= high:
                raise self.fail(
                    key_path,
                    f"{name}_in = {v:g} is outside the field (walls at {name} = {low:g} .. {high:g} in); "
                    f"a pose is [x_in, y_in, heading_deg]",
                )
        try:
            heading_rad = degrees_to_heading(heading_deg, "heading_deg")
        except ParameterError as exc:
            raise self.fail(f"{key_path}[2]", str(exc)) from exc
        return (x, y, heading_rad)

    def name(self, value: object, key_path: str, lookup: Callable[[str, str], object], what: str) -> str:
        """``value``, a name the field's ``lookup`` (``Field.spike_row``, ``Field.start_pose``) knows for
        the routine's alliance."""
        name = self.string(value, key_path, f"the name of a {what}")
        try:
            lookup(name, self.alliance)
        except ParameterError as exc:
            raise self.fail(key_path, f"unknown {what} {name!r}: {exc}") from exc
        return name

    def names(self, attr: str) -> list[str]:
        """The names of the field's ``attr`` (``"spike_rows"``, ``"start_poses"``) for the alliance."""
        return [v.name for v in getattr(self.field, attr) if v.alliance == self.alliance]

    def build(self, make: Callable[[], T], key_path: str, file_keys: dict[str, str]) -> T:
        """``make()``, its ParameterError (the routine model's check) as a ProblemFileError at the key
        ``file_keys`` maps the message's model attribute to (``"Turn.heading_rad"`` -> ``heading_deg``)."""
        try:
            return make()
        except ParameterError as exc:
            message = str(exc)
            key = next((k for attr, k in file_keys.items() if re.search(rf"\.{attr}\b", message)), "")
            if key.endswith("_deg"):
                message += f" ({key} is read in degrees and converted to radians)"
            raise self.fail(_join(key_path, key), message) from exc

    # --- the file -------------------------------------------------------------------------------

    def routine(self, data: object) -> Routine:
        if not isinstance(data, dict):
            raise self.fail("", f"must be a table of routine keys, got {_describe(data)}")
        self.keys(data, "", {*_TOP_KEYS, "actions"}, "a routine's top level")
        for key, expected in _TOP_KEYS.items():
            if expected and key not in data:
                raise self.fail(key, f"missing key; {expected}")
        name = self.string(data["name"], "name")
        alliance = self.string(data["alliance"], "alliance", f"one of {list(ALLIANCES)}")
        if alliance not in ALLIANCES:
            raise self.fail("alliance", f"must be one of {list(ALLIANCES)}, got {alliance!r}")
        self.alliance = alliance
        start = data["start"]
        if isinstance(start, str):
            start = self.name(start, "start", self.field.start_pose, "start pose")
        else:
            start = self.pose(start, "start")
        options: dict[str, Any] = {}
        if "time_limit_s" in data:
            options["time_limit_s"] = self.number(data["time_limit_s"], "time_limit_s")
        if "preloaded" in data:
            options["preloaded"] = self.integer(data["preloaded"], "preloaded")
        for flag in ("optimize", "on_the_move"):
            if flag in data:
                options[flag] = self.boolean(data[flag], flag)
        if "on_the_move_max_loss" in data:
            loss = "on_the_move_max_loss"
            options[loss] = self.number(data[loss], loss)
        if "preload_colours" in data:
            options["preload_colours"] = self.string(
                data["preload_colours"], "preload_colours", 'a string of colours G and P, e.g. "GPP"'
            )
        if "motif" in data:
            motifs = sorted(self.field.rules.motifs)
            motif = self.string(data["motif"], "motif", f"one of {motifs}")
            if motif not in motifs:
                raise self.fail("motif", f"must be one of {motifs} (the obelisk's motifs), got {motif!r}")
            options["motif"] = motif
        actions = self.actions(data.get("actions"))
        model_keys = {
            k: k
            for k in (
                "start",
                "actions",
                "time_limit_s",
                "preloaded",
                "optimize",
                "on_the_move",
                "on_the_move_max_loss",
                "preload_colours",
                "motif",
            )
        }
        return self.build(
            lambda: Routine(name, alliance, start, actions, source=self.source, **options), "", model_keys
        )

    def actions(self, tables: object) -> tuple[Action, ...]:
        if tables is None:
            raise self.fail("actions", 'missing: give one [[actions]] table per action, with type = "..."')
        if not isinstance(tables, list) or not tables:
            raise self.fail(
                "actions",
                f"must be a non-empty array of tables (one [[actions]] per action), got {_describe(tables)}",
            )
        return tuple(self.action(table, f"actions[{i}]") for i, table in enumerate(tables))

    def action(self, table: object, key_path: str) -> Action:
        if not isinstance(table, dict):
            raise self.fail(key_path, f"must be a table with a type, got {_describe(table)}")
        kinds = sorted(_ACTION_KEYS)
        if "type" not in table:
            raise self.fail(_join(key_path, "type"), f"missing key; the action's type is one of {kinds}")
        kind = self.string(table["type"], _join(key_path, "type"), f"one of {kinds}")
        if kind not in _ACTION_KEYS:
            close = difflib.get_close_matches(kind.lower(), kinds, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise self.fail(
                _join(key_path, "type"), f"unknown action type {kind!r}; expected one of {kinds}{hint}"
            )
        self.keys(table, key_path, _ACTION_KEYS[kind] | {"type"}, f"a {kind!r} action")
        return getattr(self, kind)({k: v for k, v in table.items() if k != "type"}, key_path)

    def required(self, table: dict[str, Any], key_path: str, key: str, what: str) -> Any:
        if key not in table:
            raise self.fail(_join(key_path, key), f"missing key; {what}")
        return table[key]

    def speed(self, table: dict[str, Any], key_path: str) -> dict[str, float]:
        if "speed_in_per_s" not in table:
            return {}
        return {"speed_in_per_s": self.number(table["speed_in_per_s"], _join(key_path, "speed_in_per_s"))}

    def shoot(self, table: dict[str, Any], key_path: str) -> Shoot:
        balls = {"balls": self.integer(table["balls"], _join(key_path, "balls"))} if "balls" in table else {}
        pose = table.get("pose", "auto")
        if isinstance(pose, str):
            if pose != "auto":
                raise self.fail(
                    _join(key_path, "pose"), f'must be "auto" or [x_in, y_in, heading_deg], got {pose!r}'
                )
            pose_field = None
        else:
            pose_field = self.pose(pose, _join(key_path, "pose"))
        options = self.speed(table, key_path)
        if "on_the_move" in table:
            options["on_the_move"] = self.boolean(table["on_the_move"], _join(key_path, "on_the_move"))
        return self.build(
            lambda: Shoot(pose_field=pose_field, **balls, **options),
            key_path,
            {
                "balls": "balls",
                "pose_field": "pose",
                "on_the_move": "on_the_move",
                "speed_in_per_s": "speed_in_per_s",
            },
        )

    def intake(self, table: dict[str, Any], key_path: str) -> Intake:
        row = self.required(
            table, key_path, "row", f"an intake names a spike row, one of {self.names('spike_rows')}"
        )
        row = self.name(row, _join(key_path, "row"), self.field.spike_row, "spike row")
        speed = self.speed(table, key_path)
        return self.build(lambda: Intake(row, **speed), key_path, {"speed_in_per_s": "speed_in_per_s"})

    def gate(self, table: dict[str, Any], key_path: str) -> GateVisit:
        speed = self.speed(table, key_path)
        return self.build(lambda: GateVisit(**speed), key_path, {"speed_in_per_s": "speed_in_per_s"})

    def drive(self, table: dict[str, Any], key_path: str) -> DriveTo:
        if ("waypoints" in table) == ("to" in table):
            raise self.fail(
                key_path,
                "a drive needs either waypoints = [[x_in, y_in, heading_deg], ...] or to = "
                f"a start pose's name {self.names('start_poses')}, not both or neither",
            )
        waypoints: tuple[tuple[float, float, float], ...] = ()
        to = None
        if "to" in table:
            to = self.name(table["to"], _join(key_path, "to"), self.field.start_pose, "start pose")
        else:
            listed = table["waypoints"]
            path = _join(key_path, "waypoints")
            if not isinstance(listed, list) or not listed:
                raise self.fail(
                    path, f"must be a non-empty array of [x_in, y_in, heading_deg], got {_describe(listed)}"
                )
            waypoints = tuple(self.pose(w, f"{path}[{i}]") for i, w in enumerate(listed))
        heading = self.heading(table["heading"], _join(key_path, "heading")) if "heading" in table else None
        speed = self.speed(table, key_path)
        optimize = (
            self.boolean(table["optimize"], _join(key_path, "optimize")) if "optimize" in table else None
        )
        return self.build(
            lambda: DriveTo(waypoints, to, heading, **speed, optimize=optimize),
            key_path,
            {
                "waypoints_field": "waypoints",
                "to": "to",
                "speed_in_per_s": "speed_in_per_s",
                "optimize": "optimize",
            },
        )

    def heading(self, value: object, key_path: str) -> HeadingMode:
        if isinstance(value, int | float) and not isinstance(value, bool):
            raise self.fail(
                key_path,
                f"is the heading mode, one of {list(HEADING_MODES)}, got the number {value!r}; "
                + _HEADING_ADVICE,
            )
        mode = self.string(value, key_path, f"a heading mode, one of {list(HEADING_MODES)}")
        modes: dict[str, Callable[[], HeadingMode]] = {
            "spline": Spline,
            "tangent": Tangent,
            "reversed": lambda: Tangent(math.pi),
            "constant": Constant,
            "linear": Linear,
            "face-goal": lambda: Face(self.aim_xy_in()),
        }
        if mode not in modes:
            raise self.fail(key_path, f"unknown heading mode {mode!r}; expected one of {list(HEADING_MODES)}")
        return modes[mode]()

    def aim_xy_in(self) -> tuple[float, float]:
        x, y = self.field.goal(self.alliance).aim_xy_in
        return (float(x), float(y))

    def turn(self, table: dict[str, Any], key_path: str) -> Turn:
        value = self.required(table, key_path, "heading_deg", "a turn ends at heading_deg (degrees)")
        heading_deg = self.number(value, _join(key_path, "heading_deg"))
        try:
            heading_rad = degrees_to_heading(heading_deg, "heading_deg")
        except ParameterError as exc:
            raise self.fail(_join(key_path, "heading_deg"), str(exc)) from exc
        return self.build(lambda: Turn(heading_rad), key_path, {"heading_rad": "heading_deg"})

    def wait(self, table: dict[str, Any], key_path: str) -> Wait:
        value = self.required(table, key_path, "duration_s", "a wait stands still for duration_s (seconds)")
        duration_s = self.number(value, _join(key_path, "duration_s"))
        return self.build(lambda: Wait(duration_s), key_path, {"duration_s": "duration_s"})

    def park(self, table: dict[str, Any], key_path: str) -> Park:
        places = [*PARK_PLACES, *(zone.name for zone in self.field.launch_zones)]
        where = self.string(table.get("where", "leave"), _join(key_path, "where"), f"one of {places}")
        if where not in places:
            raise self.fail(
                _join(key_path, "where"), f"unknown parking place {where!r}; expected one of {places}"
            )
        margin = {}
        if "margin_in" in table:
            margin["margin_in"] = self.number(table["margin_in"], _join(key_path, "margin_in"))
        return self.build(lambda: Park(where, **margin), key_path, {"margin_in": "margin_in"})


def _join(key_path: str, key: str) -> str:
    return f"{key_path}.{key}" if key_path and key else key_path or key


def _is_number(value: object) -> bool:
    return not isinstance(value, bool) and isinstance(value, int | float) and math.isfinite(value)


def _describe(value: object) -> str:
    if isinstance(value, str):
        return f"the string {value!r}"
    if isinstance(value, dict):
        return f"a table {value!r}"
    if isinstance(value, list):
        return f"the array {value!r}"
    return repr(value)


def _stem(key: str) -> str:
    """``key`` without its unit ending: ``"heading_deg"`` -> ``"heading"``, ``"speed_ft_per_s"`` ->
    ``"speed"``."""
    for suffix in sorted((*_UNITS, *_OTHER_UNITS), key=len, reverse=True):
        if key.endswith(suffix) and len(key) > len(suffix):
            return key[: -len(suffix)]
    return key


def _key_hint(key: str, value: object, known: set[str]) -> str:
    """What the user probably meant by the unknown ``key``: the known key of the same quantity in
    another unit (``heading`` or ``heading_rad`` for ``heading_deg``), else a close spelling."""
    same = sorted(k for k in known if _stem(k) == _stem(key))
    unit = next((u for suffix, u in _UNITS.items() if same and same[0].endswith(suffix)), None)
    if unit is not None:
        k = same[0]
        if not _is_number(value):
            meaning = f"{k} is in {unit}"
        elif key.endswith("_rad") and k.endswith("_deg"):
            meaning = f"{key} = {value!r} is {k} = {math.degrees(value):.6g}"
        else:
            meaning = f"{k} = {value!r} means {value!r} {unit}"
        return f"; did you mean {k!r}? The unit is part of the key's name: {meaning}"
    if same == ["heading"]:
        return f"; a drive's heading is a mode, one of {list(HEADING_MODES)}: {_HEADING_ADVICE}"
    close = same or difflib.get_close_matches(key, sorted(known), n=1)
    return f"; did you mean {close[0]!r}?" if close else ""


def _line_of(text: str, key_path: str) -> int | None:
    """The line (1-based) of ``key_path`` (``"start"``, ``"actions[2]"``, ``"actions[2].row"``,
    ``"actions[2].waypoints[1]"``) in a routine file's ``text``, or ``None`` where the text does not
    show it plainly.

    A top-level key is found before the first table header; an action at its ``[[actions]]`` header (the
    index-th, from 0), and its key inside that block, else at the header.
    """
    match = re.match(r"^([A-Za-z_][\w-]*)(?:\[(\d+)\])?(?:\.([\w-]+))?", key_path)
    if match is None:
        return None
    top, index, key = match.group(1), match.group(2), match.group(3)
    lines = text.split("\n")
    headers = [(i, m.group(1)) for i, line in enumerate(lines) if (m := _HEADER.match(line))]
    first_header = headers[0][0] if headers else len(lines)

    def key_line(name: str, low: int, high: int) -> int | None:
        pattern = re.compile(rf"^\s*[\"']?{re.escape(name)}[\"']?\s*=")
        return next((i + 1 for i in range(low, high) if pattern.match(lines[i])), None)

    blocks = [i for i, name in headers if name == top]
    at_top = key_line(top, 0, first_header)
    if index is None or at_top is not None or int(index) >= len(blocks):
        return at_top or (blocks[0] + 1 if blocks else None)
    start = blocks[int(index)]
    end = next((i for i, _ in headers if i > start), len(lines))
    return (key_line(key, start + 1, end) if key else None) or start + 1
