"""Routine files (``routines/routine_file.py``): the shipped routines, degrees and heading modes, mirroring by
alliance, and an error naming the file, key path and line for every kind of mistake."""

import math
import tomllib

import pytest

from basebot_plan.errors import ParameterError, ProblemFileError
from basebot_plan.field import load_field
from basebot_plan.motion.paths import Constant, Face, Linear, Spline, Tangent
from basebot_plan.routines.routine import DriveTo, Intake, Park, Shoot, Turn, Wait
from basebot_plan.routines.routine_file import (
    DEFAULT_ROUTINE_PATH,
    HEADING_MODES,
    load_routine,
    routine_from_mapping,
)
from basebot_plan.shots.feasibility import shot_feasibility

FIELD = load_field()
ROUTINES = DEFAULT_ROUTINE_PATH.parent
SHIPPED = sorted(p.name for p in ROUTINES.iterdir() if p.name.endswith(".toml"))
ACTION_TYPES = {Shoot: "shoot", Intake: "intake", DriveTo: "drive", Turn: "turn", Wait: "wait", Park: "park"}

# A valid routine of every action; the line numbers below are this text's.
BASE = """\
name = "Test routine"
alliance = "red"
start = "goal_side"

[[actions]]
type = "shoot"

[[actions]]
type = "intake"
row = "goal_side"

[[actions]]
type = "drive"
waypoints = [[-24.0, 20.0, 135.0]]

[[actions]]
type = "turn"
heading_deg = 90.0

[[actions]]
type = "wait"
duration_s = 0.5

[[actions]]
type = "park"
"""


def _write(tmp_path, text: str, name: str = "routine.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _edited(old: str, new: str) -> str:
    assert BASE.count(old) == 1, old
    return BASE.replace(old, new)


def _routine(tmp_path, text: str):
    return load_routine(_write(tmp_path, text), FIELD)


# --- the shipped routines ---------------------------------------------------------------------------


def test_at_least_five_routines_ship_including_the_issue_s():
    assert {
        "preload_and_leave.toml",
        "red_goal_two_rows.toml",
        "audience_far_zone.toml",
        "example_annotated.toml",
    } <= set(SHIPPED)


@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_routine_loads_and_says_what_it_does(name):
    path = ROUTINES / name
    routine = load_routine(path)
    assert routine.source == str(path)
    assert routine.name and routine.alliance == "red"  # blue comes from for_alliance, not a second file
    assert path.read_text(encoding="utf-8").startswith("# "), "a header comment says what it does"
    assert routine.for_alliance("blue").for_alliance("red") == routine


def test_the_default_routine_is_red_goal_two_rows():
    routine = load_routine()
    assert routine == load_routine(ROUTINES / "red_goal_two_rows.toml")
    assert (routine.alliance, routine.start, routine.time_limit_s, routine.preloaded) == (
        "red",
        "goal_side",
        30.0,
        3,
    )
    assert routine.actions == (
        Shoot(3),
        Intake("goal_side"),
        Shoot(3),
        Intake("middle"),
        Shoot(3),
        Park("leave"),
    )


def test_preload_and_leave():
    routine = load_routine(ROUTINES / "preload_and_leave.toml")
    assert (routine.alliance, routine.start) == ("red", "goal_side")
    assert routine.actions == (Shoot(3), Park("leave"))


def test_audience_far_zone_shoots_from_inside_the_far_zone_facing_the_goal_for_both_alliances():
    routine = load_routine(ROUTINES / "audience_far_zone.toml")
    assert routine.start == "audience_side"
    assert [type(a) for a in routine.actions] == [Shoot, Intake, Shoot, Park]
    assert routine.actions[1] == Intake("audience_side") and routine.actions[2] == Shoot(3)
    for alliance in ("red", "blue"):
        pose = routine.for_alliance(alliance).actions[0].pose_field
        aim = FIELD.goal(alliance).aim
        assert FIELD.zone("far").polygon.contains(pose[:2])
        assert pose[2] == pytest.approx(
            math.atan2(aim[1] - pose[1], aim[0] - pose[0]), abs=math.radians(0.01)
        )
        assert shot_feasibility(pose, goal=FIELD.goal(alliance), field=FIELD).feasible


def test_too_long_cannot_fit_in_30_s():
    routine = load_routine(ROUTINES.parent / "examples" / "infeasible" / "too_long.toml")
    kinds = [type(a) for a in routine.actions]
    assert routine.time_limit_s == 30.0
    assert kinds.count(Shoot) == 4 and {a.row for a in routine.actions if isinstance(a, Intake)} == {
        "goal_side",
        "middle",
        "audience_side",
    }
    assert sum(a.duration_s for a in routine.actions if isinstance(a, Wait)) >= 15.0


def test_the_annotated_example_uses_every_action_key_and_heading_mode():
    path = ROUTINES / "example_annotated.toml"
    text = path.read_text(encoding="utf-8")
    data = tomllib.loads(text)
    assert set(data) == {
        "name",
        "alliance",
        "start",
        "time_limit_s",
        "preloaded",
        "optimize",
        "on_the_move",
        "on_the_move_max_loss",
        "actions",
    }
    used: dict[str, set[str]] = {}
    for action in data["actions"]:
        used.setdefault(action["type"], set()).update(action)
    assert used == {
        "shoot": {"type", "balls", "pose", "on_the_move", "speed_in_per_s"},
        "intake": {"type", "row", "speed_in_per_s"},
        "drive": {"type", "waypoints", "to", "heading", "speed_in_per_s", "optimize"},
        "turn": {"type", "heading_deg"},
        "wait": {"type", "duration_s"},
        "park": {"type", "where"},
    }
    for mode in HEADING_MODES:
        assert f'"{mode}"' in text, f"the example documents heading mode {mode}"
    routine = load_routine(path)
    assert {type(a) for a in routine.actions} == set(ACTION_TYPES)


# --- degrees, heading modes, mirroring --------------------------------------------------------------


def test_degrees_in_the_file_are_radians_in_the_model(tmp_path):
    text = _edited('start = "goal_side"', "start = [-50.0, 40.0, 90.0]")
    text = text.replace('type = "shoot"', 'type = "shoot"\npose = [-24.0, 20.0, -45.0]')
    routine = _routine(tmp_path, text)
    assert routine.start == (-50.0, 40.0, pytest.approx(math.pi / 2))
    assert routine.actions[0].pose_field == (-24.0, 20.0, pytest.approx(-math.pi / 4))
    assert routine.actions[2].waypoints_field == ((-24.0, 20.0, pytest.approx(math.radians(135.0))),)
    assert routine.actions[3].heading_rad == pytest.approx(math.pi / 2)


MODES = {
    "spline": Spline(),
    "tangent": Tangent(),
    "reversed": Tangent(math.pi),
    "constant": Constant(),
    "linear": Linear(),
    "face-goal": Face((-62.9, 63.3)),  # the red goal's aim point in the field file
}


def test_every_heading_mode_name_is_tested():
    assert set(MODES) == set(HEADING_MODES)


@pytest.mark.parametrize(("mode", "expected"), MODES.items(), ids=list(MODES))
def test_heading_mode_names_are_the_paths_objects(tmp_path, mode, expected):
    text = _edited(
        "waypoints = [[-24.0, 20.0, 135.0]]", f'waypoints = [[-24.0, 20.0, 135.0]]\nheading = "{mode}"'
    )
    assert _routine(tmp_path, text).actions[2].heading == expected


def test_a_drive_without_heading_keeps_the_models_default(tmp_path):
    assert _routine(tmp_path, BASE).actions[2].heading is None


def test_face_goal_is_the_alliances_goal_and_mirrors_onto_the_other_goal(tmp_path):
    text = _edited(
        "waypoints = [[-24.0, 20.0, 135.0]]", 'waypoints = [[-24.0, 20.0, 135.0]]\nheading = "face-goal"'
    )
    red = _routine(tmp_path, text)
    blue = _routine(
        tmp_path,
        text.replace('alliance = "red"', 'alliance = "blue"').replace("20.0, 135.0", "-20.0, -135.0"),
    )
    assert red.actions[2].heading.point_field == FIELD.goal("red").aim_xy_in
    assert blue.actions[2].heading.point_field == FIELD.goal("blue").aim_xy_in
    # Mirroring the red file gives the blue one: the field file's goals are mirrored in y.
    assert red.for_alliance("blue").actions[2].heading.point_field == blue.actions[2].heading.point_field
    assert red.for_alliance("blue").actions[2].waypoints_field == blue.actions[2].waypoints_field


def test_for_alliance_blue_maps_given_coordinates_y_to_minus_y():
    red = load_routine(ROUTINES / "example_annotated.toml")
    blue = red.for_alliance("blue")
    assert blue.alliance == "blue" and blue.start == red.start and blue.name == red.name
    for r, b in zip(red.actions, blue.actions, strict=True):
        assert type(r) is type(b)
        if isinstance(r, DriveTo):
            assert b.waypoints_field == tuple((x, -y, -h) for x, y, h in r.waypoints_field)
            assert b.to == r.to
        elif isinstance(r, Shoot) and r.pose_field is not None:
            x, y, h = r.pose_field
            assert b.pose_field == (x, -y, -h)
        elif isinstance(r, Turn):
            assert b.heading_rad == -r.heading_rad
        else:
            assert b == r  # names (rows, parking places) are looked up for the alliance when planned
    default = load_routine()
    assert default.for_alliance("blue").actions == default.actions  # no coordinates to mirror


def test_for_alliance_blue_mirrors_a_given_start_and_turn(tmp_path):
    text = _edited('start = "goal_side"', "start = [-50.0, 40.0, 30.0]")
    blue = _routine(tmp_path, text).for_alliance("blue")
    assert blue.start == (-50.0, -40.0, pytest.approx(math.radians(-30.0)))
    assert blue.actions[3].heading_rad == pytest.approx(-math.pi / 2)
    assert blue.actions[2].waypoints_field == ((-24.0, -20.0, pytest.approx(math.radians(-135.0))),)


# --- errors -----------------------------------------------------------------------------------------

# (old text, new text, key path, line, part of the message)
ERRORS = [
    (
        'type = "turn"',
        'type = "rotate"',
        "actions[3].type",
        17,
        "unknown action type 'rotate'; expected one of "
        "['drive', 'gate', 'intake', 'park', 'shoot', 'turn', 'wait']",
    ),
    ('type = "shoot"', 'type = "Shoot"', "actions[0].type", 6, "did you mean 'shoot'?"),
    ('type = "wait"', "", "actions[4].type", 20, "missing key; the action's type is one of"),
    (
        'row = "goal_side"',
        'row = "goalside"',
        "actions[1].row",
        10,
        "unknown spike row 'goalside': name must be one of ['goal_side', 'middle', 'audience_side']",
    ),
    ('row = "goal_side"', "row = 2", "actions[1].row", 10, "must be the name of a spike row, got 2"),
    ('row = "goal_side"', "", "actions[1].row", 8, "missing key; an intake names a spike row"),
    (
        "heading_deg = 90.0",
        "heading = 90",
        "actions[3].heading",
        18,
        "did you mean 'heading_deg'? The unit is part of the key's name: heading_deg = 90 means 90 degrees",
    ),
    (
        "heading_deg = 90.0",
        "heading_rad = 1.57",
        "actions[3].heading_rad",
        18,
        "did you mean 'heading_deg'? The unit is part of the key's name: heading_rad = 1.57 is "
        "heading_deg = 89.9544",
    ),
    (
        "heading_deg = 90.0",
        'heading_deg = "90"',
        "actions[3].heading_deg",
        18,
        "must be a finite number of degrees (e.g. heading_deg = 90.0), got the string '90'",
    ),
    (
        "heading_deg = 90.0",
        "heading_deg = 60000.0",
        "actions[3].heading_deg",
        18,
        "Turn.heading_rad must be in [-1000, 1000] rad",
    ),
    (
        'row = "goal_side"',
        'row = "goal_side"\nspeed_in_per_s = "fast"',
        "actions[1].speed_in_per_s",
        11,
        "must be a finite number of inches per second (e.g. speed_in_per_s = 30.0), got the string 'fast'",
    ),
    (
        'row = "goal_side"',
        'row = "goal_side"\nspeed = 30',
        "actions[1].speed",
        11,
        "did you mean 'speed_in_per_s'?",
    ),
    (
        'row = "goal_side"',
        'row = "goal_side"\nspeed_in_per_s = 0.5',
        "actions[1].speed_in_per_s",
        11,
        "Intake.speed_in_per_s must be in [1, 1000] in/s",
    ),
    ("duration_s = 0.5", "duration = 0.5", "actions[4].duration", 22, "did you mean 'duration_s'?"),
    (
        "duration_s = 0.5",
        "duration_s = nan",
        "actions[4].duration_s",
        22,
        "must be a finite number of seconds",
    ),
    (
        "duration_s = 0.5",
        "duration_s = 1000.0",
        "actions[4].duration_s",
        22,
        "Wait.duration_s must be in [0, 600] s",
    ),
    ("duration_s = 0.5", "", "actions[4].duration_s", 20, "missing key; a wait stands still for duration_s"),
    (
        'type = "shoot"',
        'type = "shoot"\nballs = 0',
        "actions[0].balls",
        7,
        "Shoot.balls must be an integer in [1, 10]",
    ),
    ('type = "shoot"', 'type = "shoot"\nballs = 3.0', "actions[0].balls", 7, "must be an integer (a count"),
    (
        'type = "shoot"',
        'type = "shoot"\npose = "best"',
        "actions[0].pose",
        7,
        'must be "auto" or [x_in, y_in',
    ),
    (
        'type = "shoot"',
        'type = "shoot"\npose = [0.0, 0.0]',
        "actions[0].pose",
        7,
        "must be a pose [x_in, y_in",
    ),
    (
        "[[-24.0, 20.0, 135.0]]",
        "[[-24.0, 20.0, 135.0], [100.0, 0.0, 0.0]]",
        "actions[2].waypoints[1]",
        14,
        "x_in = 100 is outside the field (walls at x = -72 .. 72 in)",
    ),
    ("[[-24.0, 20.0, 135.0]]", "[]", "actions[2].waypoints", 14, "must be a non-empty array"),
    (
        "waypoints = [[-24.0, 20.0, 135.0]]",
        'to = "nowhere"',
        "actions[2].to",
        14,
        "unknown start pose 'nowhere'",
    ),
    (
        "waypoints = [[-24.0, 20.0, 135.0]]",
        'waypoints = [[-24.0, 20.0, 135.0]]\nto = "audience_side"',
        "actions[2]",
        12,
        "a drive needs either waypoints",
    ),
    (
        "waypoints = [[-24.0, 20.0, 135.0]]",
        "waypoints = [[-24.0, 20.0, 135.0]]\nheading = 90",
        "actions[2].heading",
        15,
        "is the heading mode, one of ['spline', 'tangent', 'reversed', 'constant', 'linear', "
        "'face-goal'], got the number 90",
    ),
    (
        "waypoints = [[-24.0, 20.0, 135.0]]",
        'waypoints = [[-24.0, 20.0, 135.0]]\nheading = "backwards"',
        "actions[2].heading",
        15,
        "unknown heading mode 'backwards'",
    ),
    (
        "waypoints = [[-24.0, 20.0, 135.0]]",
        "waypoints = [[-24.0, 20.0, 135.0]]\nheading_deg = 90",
        "actions[2].heading_deg",
        15,
        "unknown key; a 'drive' action takes ['heading', 'optimize', 'speed_in_per_s', 'to', 'type', "
        "'waypoints']; a "
        "drive's heading is a mode, one of ['spline', 'tangent', 'reversed', 'constant', 'linear', "
        "'face-goal']: to end at a heading, give it as the last waypoint's third number (degrees)",
    ),
    (
        'type = "park"',
        'type = "park"\nwhere = "home"',
        "actions[5].where",
        26,
        "unknown parking place 'home'; expected one of ['leave', 'base', 'near', 'far']",
    ),
    ('alliance = "red"', 'alliance = "green"', "alliance", 2, "must be one of ['red', 'blue'], got 'green'"),
    (
        'name = "Test routine"\n',
        "",
        "name",
        None,
        'missing key; what the team calls the routine, e.g. name = "',
    ),
    ('start = "goal_side"\n', "", "start", None, "missing key; a start pose of the field file"),
    (
        'name = "Test routine"',
        'name = "Test routine"\nauthor = "me"',
        "author",
        2,
        "unknown key; a routine's top level takes ['actions', 'alliance', 'motif', 'name', 'on_the_move', "
        "'on_the_move_max_loss', 'optimize', 'preload_colours', 'preloaded', 'start', 'time_limit_s']",
    ),
    ('start = "goal_side"', 'start = "middle"', "start", 3, "unknown start pose 'middle'"),
    ('start = "goal_side"', "start = [1.0, 2.0]", "start", 3, "must be a pose [x_in, y_in, heading_deg]"),
    (
        'start = "goal_side"',
        "start = [1.0, 2.0, 1e6]",
        "start[2]",
        3,
        "heading_deg must be in [-100000, 100000]",
    ),
    (
        'start = "goal_side"',
        'start = "goal_side"\npreloaded = 11',
        "preloaded",
        4,
        "Routine.preloaded must be an integer in [0, 10], got 11",
    ),
    (
        'start = "goal_side"',
        'start = "goal_side"\ntime_limit = 30',
        "time_limit",
        4,
        "did you mean 'time_limit_s'?",
    ),
    (
        'start = "goal_side"',
        'start = "goal_side"\ntime_limit_s = 0.5',
        "time_limit_s",
        4,
        "Routine.time_limit_s must be in [1, 600] s",
    ),
]


@pytest.mark.parametrize(
    ("old", "new", "key_path", "line", "message"), ERRORS, ids=[e[2] + ":" + e[1] for e in ERRORS]
)
def test_every_mistake_names_the_file_key_path_and_line(tmp_path, old, new, key_path, line, message):
    path = _write(tmp_path, _edited(old, new))
    with pytest.raises(ProblemFileError) as info:
        load_routine(path, FIELD)
    error = info.value
    assert (error.path, error.key_path, error.line) == (str(path), key_path, line)
    assert message in str(error)
    assert str(error).startswith(f"{path}{'' if line is None else f', line {line}'}, key '{key_path}': ")
    # The same mapping without the file: the key path, no line.
    with pytest.raises(ProblemFileError) as info:
        routine_from_mapping(tomllib.loads(_edited(old, new)), "<test>", FIELD)
    assert (info.value.path, info.value.key_path, info.value.line) == ("<test>", key_path, None)


def test_crlf_files_give_the_same_lines(tmp_path):
    path = tmp_path / "crlf.toml"
    path.write_bytes(_edited('row = "goal_side"', 'row = "nowhere"').replace("\n", "\r\n").encode())
    with pytest.raises(ProblemFileError) as info:
        load_routine(path, FIELD)
    assert (info.value.key_path, info.value.line) == ("actions[1].row", 10)


@pytest.mark.parametrize(
    ("actions", "line", "message"),
    [
        ("", None, "missing: give one [[actions]] table per action"),
        ("actions = []\n", 5, "must be a non-empty array of tables"),
        (
            '[actions]\ntype = "shoot"\n',
            5,
            "must be a non-empty array of tables (one [[actions]] per action)",
        ),
        ('actions = ["shoot"]\n', 5, "must be a table with a type"),
    ],
)
def test_actions_must_be_an_array_of_tables(tmp_path, actions, line, message):
    head = BASE[: BASE.index("[[actions]]")]
    key = "actions[0]" if "shoot" in actions and "[actions]" not in actions else "actions"
    with pytest.raises(ProblemFileError) as info:
        _routine(tmp_path, head + actions)
    assert (info.value.key_path, info.value.line) == (key, line)
    assert message in str(info.value)


def test_file_level_problems_are_problem_file_errors(tmp_path):
    with pytest.raises(ProblemFileError, match="cannot read routine file"):
        load_routine(tmp_path / "missing.toml")
    bad = tmp_path / "latin1.toml"
    bad.write_bytes(BASE.replace("Test routine", "Caf\xe9").encode("latin-1"))
    with pytest.raises(ProblemFileError, match="routine file is not UTF-8 text: byte 0xe9") as info:
        load_routine(bad)
    assert (info.value.path, info.value.line) == (str(bad), 1)
    with pytest.raises(ProblemFileError, match="not valid TOML") as info:
        _routine(tmp_path, BASE.replace('row = "goal_side"', "row = goal_side"))
    assert info.value.line == 10


@pytest.mark.parametrize("path", [5, ["routine.toml"], b"routine.toml"], ids=repr)
def test_a_path_that_is_not_a_path_is_a_parameter_error(path):
    with pytest.raises(ParameterError, match="path must be a str or an os.PathLike"):
        load_routine(path)


def test_a_field_that_is_not_a_field_is_a_parameter_error():
    with pytest.raises(ParameterError, match="field must be a Field, got dict"):
        load_routine(field={})
    with pytest.raises(ParameterError, match="field must be a Field, got str"):
        routine_from_mapping(tomllib.loads(BASE), field="decode.toml")
