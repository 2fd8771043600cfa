"""The bad-input audit of problem files, robot values, turns, paths and launch solutions.

Each case here ended, before its fix, in a RecursionError, MemoryError, a misleading "Invalid statement",
"toppra cannot time the path" without the key, a 9-minute turn, a turn to the wrong heading, a path timed
from complex or NaN input, or a silent NaN. Now each is a typed error (ParameterError or ProblemFileError)
naming the input, its value and what was expected.
"""

import dataclasses
import math
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from basebot_plan import ParameterError, ProblemFileError, RobotParams, load_robot
from basebot_plan.field import DEFAULT_FIELD_PATH, load_field
from basebot_plan.motion.moves import move_to, turn
from basebot_plan.motion.paths import Tangent
from basebot_plan.motion.timing import plan_path
from basebot_plan.params import FeedforwardParams, ShooterParams
from basebot_plan.robot.ballistics import launch_solution, launch_speed_ft_s
from basebot_plan.routines.routine_file import load_routine

ROUTINE_PATH = Path(__file__).resolve().parents[1] / "problems" / "routines" / "preload_and_leave.toml"
LINE = np.array([[0.0, 0.0, 0.0], [30.0, 0.0, 0.0]])
DEEP = 2000  # nesting levels: tomllib's recursion gave out long before


def _write(tmp_path, name, content):
    path = tmp_path / name
    (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
    return path


LOADERS = {
    "robot file": load_robot,
    "field file": load_field,
    "routine file": load_routine,
}


# --- 1. problem files --------------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", LOADERS)
@pytest.mark.parametrize(
    "nested", ["[" * DEEP + "]" * DEEP, "{a = " * DEEP + "1" + "}" * DEEP], ids=["arrays", "inline-tables"]
)
def test_deeply_nested_toml_is_refused_naming_the_file_and_line(tmp_path, kind, nested):
    path = _write(tmp_path, "deep.toml", f"# a comment\nvalue = {nested}\n")
    with pytest.raises(ProblemFileError) as info:  # before: RecursionError
        LOADERS[kind](path)
    err = info.value
    assert err.path == str(path) and err.line == 2
    assert f"{kind} nests arrays and inline tables more than 32 deep" in str(err)


def test_a_byte_order_mark_is_skipped(tmp_path):
    # before: "Invalid statement (at line 1, column 1)"
    bom = b"\xef\xbb\xbf"
    robot = _write(tmp_path, "robot.toml", bom + b"[shooter]\nlaunch_angle_deg = 50\n")
    assert load_robot(robot).shooter.launch_angle_deg == 50.0
    field = _write(tmp_path, "field.toml", bom + DEFAULT_FIELD_PATH.read_bytes())
    assert dataclasses.replace(load_field(field), source=str(DEFAULT_FIELD_PATH)) == load_field()
    routine = _write(tmp_path, "routine.toml", bom + ROUTINE_PATH.read_bytes())
    ours, shipped = load_routine(routine), load_routine(ROUTINE_PATH)
    assert (ours.name, ours.actions) == (shipped.name, shipped.actions)


@pytest.mark.parametrize("kind", LOADERS)
def test_a_file_over_one_mebibyte_is_refused_naming_the_bound(tmp_path, kind):
    path = _write(tmp_path, "big.toml", "#" * 1023 + "\n" + ("#" * 1023 + "\n") * 1024)  # 1 MiB + 1 kiB
    with pytest.raises(ProblemFileError) as info:  # before: read whole (valid TOML: all comments)
        LOADERS[kind](path)
    assert info.value.path == str(path)
    assert f"{kind} is larger than 1048576 bytes (MAX_PROBLEM_FILE_BYTES, 1 MiB)" in str(info.value)


@pytest.mark.skipif(not Path("/dev/zero").exists(), reason="needs /dev/zero")
@pytest.mark.parametrize("kind", LOADERS)
def test_an_endless_stream_is_refused_not_read_until_memory_runs_out(kind):
    # before: MemoryError (or the machine's memory gone); run in a child limited to 2 GB of address space
    loader = LOADERS[kind].__name__
    module = {"load_robot": "basebot_plan", "load_field": "basebot_plan.field"}.get(
        loader, "basebot_plan.routines.routine_file"
    )
    script = textwrap.dedent(
        f"""
        import resource
        resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))
        from {module} import {loader}
        from basebot_plan import ProblemFileError
        try:
            {loader}("/dev/zero")
        except ProblemFileError as exc:
            print(exc)
        """
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip() == (
        f"/dev/zero: {kind} is larger than 1048576 bytes (MAX_PROBLEM_FILE_BYTES, 1 MiB); expected a small "
        "text file"
    )


def test_an_integer_longer_than_python_converts_is_a_problem_file_error(tmp_path):
    path = _write(tmp_path, "robot.toml", "[shooter]\n\ngear_ratio = " + "1" * 5000 + "\n")
    with pytest.raises(ProblemFileError) as info:  # before: a bare ValueError
        load_robot(path)
    assert info.value.line == 3 and "holds an integer of more than 4300 digits" in str(info.value)


# --- 2. robot-file values a real robot cannot have ---------------------------------------------------------

# (section, key, value, what the message must say); before, each loaded and planning then ended in
# "toppra cannot time the path" (or a plan of no use) without naming the key
ABSURD = [
    ("feedforward", "ks_volts", 12.0, "leaves the drive no voltage: expected below the planning voltage"),
    ("feedforward", "ks_volts", 1e300, "plausible range [0, 20] V"),
    ("feedforward", "kv_volts_per_tick_per_s", 1e300, "plausible range [1e-07, 10] V per tick/s"),
    ("feedforward", "kv_volts_per_tick_per_s", 0.05, "top speed"),
    ("feedforward", "ka_volts_per_tick_per_s2", 1e300, "plausible range [0, 10] V per tick/s^2"),
    ("feedforward", "ka_volts_per_tick_per_s2", 0.01, "acceleration from rest"),
    ("feedforward", "nominal_battery_volts", 1e-9, "plausible range [6, 16] V"),
    ("drive", "in_per_tick", 1e-300, "plausible range [0.0001, 1] in"),
    ("drive", "in_per_tick", 1e300, "plausible range [0.0001, 1] in"),
    ("drive", "lateral_in_per_tick", 1e-300, "plausible range [0.0001, 1] in"),
    ("drive", "track_width_ticks", 1e-300, "plausible range [1, 1e+07] ticks"),
    ("drive", "track_width_ticks", 1e6, "track width in_per_tick * track_width_ticks of 2959 in"),
    ("limits", "traction_coefficient", 1e-9, "plausible range [0.05, 2]"),
    ("limits", "max_wheel_speed_in_per_s", 1e-9, "plausible range [1, 500] in/s"),
    ("limits", "max_accel_in_per_s2", 1e-9, "plausible range [1, 2000] in/s^2"),
    ("limits", "min_accel_in_per_s2", -1e-9, "plausible range [-2000, -1] in/s^2"),
    ("limits", "max_angular_speed_rad_per_s", 1e-9, "plausible range [0.1, 100] rad/s"),
    ("limits", "max_angular_accel_rad_per_s2", 1e-9, "plausible range [0.1, 1000] rad/s^2"),
    ("limits", "feedforward_power_margin", 0.999999, "plausible range [0, 0.5]"),
    ("shooter", "gravity_ft_per_s2", 1e-300, "plausible range [16, 64] ft/s^2"),
    ("odometry", "par_y_ticks", 1e6, "puts the dead wheel 2959 in from the centre"),
    ("footprint", "length_in", 1e-9, "plausible range [1, 72] in"),
]


@pytest.mark.parametrize(
    ("section", "key", "value", "words"), ABSURD, ids=[f"{s}.{k}={v!r}" for s, k, v, _ in ABSURD]
)
def test_a_robot_file_value_no_robot_can_have_names_the_key_value_and_range(
    tmp_path, section, key, value, words
):
    path = _write(tmp_path, "robot.toml", f"[{section}]\n{key} = {value!r}\n")
    with pytest.raises(ProblemFileError) as info:
        load_robot(path)
    err = info.value
    assert (err.path, err.key_path, err.line) == (str(path), f"{section}.{key}", 2)
    assert f"{key}={value!r}" in str(err) and words in str(err)


def test_a_robot_that_cannot_move_is_named_by_the_planner_not_toppra():
    stuck = RobotParams(feedforward=FeedforwardParams(ks_volts=12.0))  # 12 V of the planning 11.4 V
    with pytest.raises(ParameterError, match=r"^robot\.feedforward\.ks_volts: ks_volts=12\.0 leaves"):
        plan_path(LINE, robot=stuck)  # before: InfeasiblePathError "toppra cannot time the path"


def test_check_plausible_names_the_field_of_a_robot_made_in_code():
    from basebot_plan.params import DriveModel, check_plausible

    with pytest.raises(ParameterError, match=r"^robot\.drive\.in_per_tick: in_per_tick=1e-300 is outside"):
        check_plausible(RobotParams(drive=DriveModel(in_per_tick=1e-300)))


# --- 3. RobotParams' sections and the target height ---------------------------------------------------------


@pytest.mark.parametrize(
    ("section", "value", "expected"),
    [
        ("shooter", "fast", "ShooterParams, got str 'fast'"),
        ("limits", {"max_accel_in_per_s2": 50}, "MotionLimits, got dict"),
    ],
)
def test_every_section_must_be_of_its_dataclass(section, value, expected):
    with pytest.raises(ParameterError, match=f"^RobotParams.{section} must be a {expected}"):
        RobotParams(**{section: value})  # before: accepted


def test_the_target_height_is_bounded(tmp_path):
    # before: a 10 ft shot at 6e-149 ft/s (1e300 below the launcher), or every target infeasible (above)
    for height in (-1e300, 1e300):
        with pytest.raises(ParameterError, match=r"ShooterParams\.target_height_ft must be [<>]= [-]?12"):
            launch_speed_ft_s(10.0, shooter=ShooterParams(target_height_ft=height))
    path = _write(tmp_path, "robot.toml", "[shooter]\ntarget_height_ft = -1e300\n")
    with pytest.raises(ProblemFileError) as info:
        load_robot(path)
    assert info.value.key_path == "shooter.target_height_ft" and "-1e+300" in str(info.value)


# --- 4. turns ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        (
            {"current_omega_rad_per_s": 31 * math.pi},
            "current_omega_rad_per_s must be within +-6.283",
        ),  # 543 s
        (
            {"current_alpha_rad_per_s2": 10 * math.pi},
            "current_alpha_rad_per_s2 must be within +-6.283",
        ),  # OOM
    ],
)
def test_a_turn_from_a_state_far_beyond_the_limits_is_refused(kwargs, words):
    with pytest.raises(ParameterError) as info:
        turn([0.0, 0.0, 0.0], 1.0, **kwargs)
    assert words in str(info.value) and "2 times the limit 3.142" in str(info.value)


def test_headings_beyond_a_thousand_radians_are_refused():
    # before: a turn "to 1e300" turned to -3.7 deg, a move to heading 1e300 came out at some heading
    with pytest.raises(
        ParameterError, match=r"^target_heading_rad must be within \[-1000, 1000\], got 1e\+300"
    ):
        turn([0.0, 0.0, 0.0], 1e300)
    with pytest.raises(ParameterError, match=r"^pose_field heading_rad must be within \[-1000, 1000\]"):
        turn([0.0, 0.0, 1e300], 1.0)
    with pytest.raises(ParameterError, match=r"^target_pose_field heading_rad must be within"):
        move_to([0.0, 0.0, 0.0], [10.0, 0.0, 1e300])
    end = turn([0.0, 0.0, 0.0], 999.0).end_pose_field[2]  # within the bound: the heading 999 rad means
    assert math.remainder(end - 999.0, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)


# --- 5. paths ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"waypoints": LINE + 1j}, "waypoints must be numeric (int or float), got complex values"),
        ({"tangents_rad": [math.nan, None]}, "tangents_rad[0] must be finite, got nan"),
        ({"start_tangent_rad": 1e300}, "start_tangent_rad must be within [-1000, 1000], got 1e+300"),
        ({"waypoints": LINE + [0.0, 0.0, 1e300]}, "waypoints[0] heading_rad must be within [-1000, 1000]"),
        ({"heading": Tangent(1e300)}, "heading.offset_rad must be within [-1000, 1000]"),
    ],
    ids=["complex", "nan-tangent", "huge-tangent", "huge-heading", "huge-offset"],
)
def test_plan_path_refuses_complex_nan_and_absurd_angles(kwargs, words):
    kwargs = {"waypoints": LINE, **kwargs}
    with pytest.raises(ParameterError) as info:  # before: each one timed (the imaginary part dropped)
        plan_path(kwargs.pop("waypoints"), **kwargs)
    assert words in str(info.value)


# --- 6. launch solutions over many targets -----------------------------------------------------------------


def test_a_launch_solution_over_a_list_never_hides_a_bad_shooter_behind_nan():
    # before: every target's speed NaN (aim point 1e300 ft up), or 6e-149 ft/s (1e300 ft down)
    with pytest.raises(ParameterError, match="target_height_ft"):
        launch_solution([8.0, 9.0], shooter=ShooterParams(target_height_ft=1e300))
