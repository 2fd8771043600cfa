"""The tuned values of the reference, the derived values, and the robot file."""

import dataclasses
import math
from pathlib import Path

import pytest

from basebot_plan import ParameterError, ProblemFileError, RobotParams, load_robot
from basebot_plan.robot import (
    ControllerGains,
    DriveModel,
    FeedforwardParams,
    MotionLimits,
    OdometryParams,
    ShooterParams,
    VisionParams,
)

ROBOT_FILE = Path(__file__).resolve().parents[1] / "problems" / "robots" / "basebot.toml"


def test_defaults_are_the_references_tuned_values():
    # §1.4
    s = ShooterParams()
    assert (s.launch_angle_deg, s.target_height_ft, s.gravity_ft_per_s2) == (48.0, 3.875, 32.2)
    assert (s.wheel_diameter_ft, s.empirical_factor, s.gearing_constant) == (0.315, 1.2, 120.0)
    assert (s.counts_per_motor_rev, s.gear_ratio) == (28, 30 / 24)
    # §2.3, §2.5
    v = VisionParams()
    assert (v.tx_max_deg, v.steer_gain_single, v.steer_gain_dual, v.turn_gain) == (27.25, 0.8, 0.4, 0.6)
    assert (v.curve_a, v.curve_b, v.curve_c) == (0.2273, -0.8680, 0.49)
    # §4.2.1
    f = FeedforwardParams()
    assert f.ks_volts == 0.7277143118850069
    assert f.kv_volts_per_tick_per_s == 0.0005548815688021238
    assert f.ka_volts_per_tick_per_s2 == 0.000055
    # §4.3.4
    g = ControllerGains()
    assert (g.axial_gain_per_s, g.lateral_gain_per_s, g.heading_gain_per_s) == (5.0, 7.0, 6.0)
    assert (g.axial_vel_gain, g.lateral_vel_gain, g.heading_vel_gain) == (0.0, 0.0, 0.0)
    # §4.5
    m = MotionLimits()
    assert (m.max_wheel_speed_in_per_s, m.min_accel_in_per_s2, m.max_accel_in_per_s2) == (50.0, -30.0, 50.0)
    assert (m.max_angular_speed_rad_per_s, m.max_angular_accel_rad_per_s2) == (math.pi, math.pi)
    # §4.6, §4.7
    d = DriveModel()
    assert (d.in_per_tick, d.lateral_in_per_tick) == (0.002958762251124946, 0.00237698919596079)
    assert d.track_width_ticks == 3651.249759136032
    o = OdometryParams()
    assert (o.par_y_ticks, o.perp_x_ticks) == (-953.3323765076996, -580.0203235462603)


def test_derived_values():
    robot = RobotParams()
    assert robot.shooter.ticks_per_rev == 35.0  # 28 * 30/24
    assert robot.shooter.launch_angle_rad == pytest.approx(48 * math.pi / 180, rel=1e-15)
    assert abs(robot.shooter.launch_angle_rad - 0.838) < 5e-4  # the reference's rounded radians
    # w = inPerTick * trackWidthTicks, about 10.80 in (docs/design.md §3)
    assert robot.drive.track_width_in == pytest.approx(0.002958762251124946 * 3651.249759136032, rel=1e-15)
    assert robot.drive.track_width_in == pytest.approx(10.803, abs=1e-3)
    assert robot.drive.lateral_multiplier == pytest.approx(0.002958762251124946 / 0.00237698919596079)
    assert robot.drive.lateral_multiplier == pytest.approx(1.2448, abs=1e-4)
    # eq. 29-30
    assert robot.kv_volts_per_in_per_s == pytest.approx(0.0005548815688021238 / 0.002958762251124946)
    assert robot.ka_volts_per_in_per_s2 == pytest.approx(0.000055 / 0.002958762251124946)


def test_robot_file_holds_exactly_the_defaults():
    assert load_robot(ROBOT_FILE) == RobotParams()


def test_robot_file_names_every_field():
    # The shipped file is documentation: every parameter appears in it, none is left implicit.
    import tomllib

    data = tomllib.loads(ROBOT_FILE.read_text())
    for section in dataclasses.fields(RobotParams):
        cls = type(getattr(RobotParams(), section.name))
        assert set(data[section.name]) == {f.name for f in dataclasses.fields(cls)}, section.name


def test_robot_file_overrides(tmp_path):
    path = tmp_path / "robot.toml"
    path.write_text("[shooter]\nlaunch_angle_deg = 50\n[limits]\nmax_wheel_speed_in_per_s = 40.0\n")
    robot = load_robot(path)
    assert robot.shooter.launch_angle_deg == 50.0
    assert robot.limits.max_wheel_speed_in_per_s == 40.0
    assert robot.drive == DriveModel()


def test_fragments_laid_over_a_robot_file_key_by_key(tmp_path):
    robot = tmp_path / "robot.toml"
    robot.write_text(
        "[feedforward]\nks_volts = 0.5\nka_volts_per_tick_per_s2 = 0.0001\n[gains]\naxial_gain_per_s = 4\n"
    )
    tuned = tmp_path / "tuned.toml"
    tuned.write_text("[feedforward]\nks_volts = 0.8\nkv_volts_per_tick_per_s = 0.0006\n")
    later = tmp_path / "later.toml"
    later.write_text("[feedforward]\nks_volts = 0.9\n")
    merged = load_robot(robot, tuned, later)
    # the last file's ks wins; kv from the fragment; ka from the robot file; gains untouched by fragments
    assert merged.feedforward.ks_volts == 0.9
    assert merged.feedforward.kv_volts_per_tick_per_s == 0.0006
    assert merged.feedforward.ka_volts_per_tick_per_s2 == 0.0001
    assert merged.gains.axial_gain_per_s == 4.0
    assert merged.drive == DriveModel()
    assert load_robot(robot) == dataclasses.replace(
        merged,
        feedforward=dataclasses.replace(
            merged.feedforward,
            ks_volts=0.5,
            kv_volts_per_tick_per_s=RobotParams().feedforward.kv_volts_per_tick_per_s,
        ),
    )


def test_a_bad_fragment_is_named(tmp_path):
    robot = tmp_path / "robot.toml"
    robot.write_text("[feedforward]\nks_volts = 0.5\n")
    bad = tmp_path / "bad.toml"
    bad.write_text("[feedforward]\nks_volt = 0.8\n")
    with pytest.raises(ProblemFileError) as info:
        load_robot(robot, bad)
    assert info.value.key_path == "feedforward.ks_volt"
    assert str(bad) in str(info.value)
    with pytest.raises(ProblemFileError, match="missing.toml"):
        load_robot(robot, tmp_path / "missing.toml")


@pytest.mark.parametrize(
    ("text", "key_path", "fragment"),
    [
        ("[shooter]\nlaunch_angel_deg = 50\n", "shooter.launch_angel_deg", "unknown key"),
        ("[shoter]\nlaunch_angle_deg = 50\n", "shoter", "unknown section"),
        ('[shooter]\nlaunch_angle_deg = "fifty"\n', "shooter.launch_angle_deg", "must be a number"),
        ("[shooter]\nlaunch_angle_deg = true\n", "shooter.launch_angle_deg", "must be a number"),
        ("[shooter]\nlaunch_angle_deg = 95.0\n", "shooter.launch_angle_deg", "< 90"),
        ("[drive]\nin_per_tick = -1.0\n", "drive.in_per_tick", "> 0"),
        ("[limits]\nmin_accel_in_per_s2 = 30.0\n", "limits.min_accel_in_per_s2", "< 0"),
        ("[limits]\nmax_accel_in_per_s2 = nan\n", "limits.max_accel_in_per_s2", "finite"),
        ("[footprint]\nwall_clearance_in = -1.5\n", "footprint.wall_clearance_in", ">= 0"),
        ("shooter = 3\n", "shooter", "must be a table"),
    ],
)
def test_robot_file_rejects_bad_values_with_the_key_path(tmp_path, text, key_path, fragment):
    path = tmp_path / "robot.toml"
    path.write_text(text)
    with pytest.raises(ProblemFileError) as info:
        load_robot(path)
    assert info.value.key_path == key_path
    assert fragment in str(info.value)
    assert str(path) in str(info.value)


def test_robot_file_syntax_error_names_the_line(tmp_path):
    path = tmp_path / "robot.toml"
    path.write_text("[shooter]\nlaunch_angle_deg = 48\nthis is not toml\n")
    with pytest.raises(ProblemFileError) as info:
        load_robot(path)
    assert info.value.line == 3


def test_missing_robot_file(tmp_path):
    with pytest.raises(ProblemFileError, match="cannot read"):
        load_robot(tmp_path / "nope.toml")


@pytest.mark.parametrize(
    ("cls", "field", "value"),
    [
        (ShooterParams, "launch_angle_deg", 0.0),
        (ShooterParams, "launch_angle_deg", 90.0),
        (ShooterParams, "wheel_diameter_ft", float("inf")),
        (ShooterParams, "gravity_ft_per_s2", float("nan")),
        (DriveModel, "track_width_ticks", 0.0),
        (MotionLimits, "max_angular_speed_rad_per_s", -1.0),
        (FeedforwardParams, "kv_volts_per_tick_per_s", "0.1"),
    ],
)
def test_parameters_reject_nonsense_naming_the_field(cls, field, value):
    with pytest.raises(ParameterError, match=f"{cls.__name__}.{field}"):
        cls(**{field: value})


def test_parameter_error_is_a_value_error():
    with pytest.raises(ValueError):
        ShooterParams(launch_angle_deg=-5.0)


def test_flywheel_range_must_be_ordered():
    with pytest.raises(ParameterError, match="min_flywheel_ticks_per_s"):
        ShooterParams(min_flywheel_ticks_per_s=3000.0, max_flywheel_ticks_per_s=2800.0)


def test_params_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        ShooterParams().launch_angle_deg = 45.0  # type: ignore[misc]


@pytest.mark.parametrize(
    "field",
    [
        "max_wheel_speed_in_per_s",
        "max_accel_in_per_s2",
        "max_angular_speed_rad_per_s",
        "max_angular_accel_rad_per_s2",
        "max_angular_jerk_rad_per_s3",
        "max_jerk_in_per_s3",
    ],
)
def test_motion_limits_beyond_any_robot_are_refused_before_they_overflow(field):
    # a 1e308 wheel-speed limit used to reach the planner and raise a raw OverflowError
    with pytest.raises(ParameterError, match=field):
        MotionLimits(**{field: 1e308})


def test_every_field_has_a_plausible_range_that_holds_its_default():
    from basebot_plan.params import check_plausible

    for section in dataclasses.fields(RobotParams):
        params = getattr(RobotParams(), section.name)
        for f in dataclasses.fields(params):
            low, high = f.metadata["plausible"]
            assert low <= getattr(params, f.name) <= high, f"{section.name}.{f.name}"
    assert check_plausible(load_robot(ROBOT_FILE)) == RobotParams()


def test_a_fragments_implausible_key_names_the_fragment_and_its_line(tmp_path):
    robot = tmp_path / "robot.toml"
    robot.write_text("[feedforward]\nks_volts = 0.5\n")
    fragment = tmp_path / "tuned.toml"
    fragment.write_text("# tuned\n[drive]\nin_per_tick = 2.0\n")
    with pytest.raises(ProblemFileError) as info:
        load_robot(robot, fragment)
    assert (info.value.path, info.value.key_path, info.value.line) == (str(fragment), "drive.in_per_tick", 3)
    assert "in_per_tick=2.0 is outside the plausible range [0.0001, 1] in" in str(info.value)


def test_a_rule_only_the_merge_breaks_names_the_file_that_sets_the_key(tmp_path):
    # each file alone drives (kS 11 V < 11.4 V; 8 V < 9.5 V at a 10 V battery) but not together
    robot = tmp_path / "robot.toml"
    robot.write_text("[feedforward]\n\nks_volts = 11.0\n")
    fragment = tmp_path / "battery.toml"
    fragment.write_text("[feedforward]\nks_volts = 8.0\n")
    weak = tmp_path / "weak.toml"
    weak.write_text("[feedforward]\nnominal_battery_volts = 10.0\n")
    assert load_robot(robot, fragment, weak).feedforward.ks_volts == 8.0
    with pytest.raises(ProblemFileError) as info:
        load_robot(fragment, weak, robot)
    assert (info.value.path, info.value.key_path, info.value.line) == (str(robot), "feedforward.ks_volts", 3)
    assert "ks_volts=11.0 leaves the drive no voltage" in str(info.value) and "= 9.5 V" in str(info.value)


def test_robot_file_key_errors_carry_the_keys_line(tmp_path):
    path = tmp_path / "robot.toml"
    path.write_text("# robot\n[shooter]\nlaunch_angle_deg = 48\n\n[limits]\nmax_accel_in_per_s2 = -5\n")
    with pytest.raises(ProblemFileError) as info:
        load_robot(path)
    assert (info.value.key_path, info.value.line) == ("limits.max_accel_in_per_s2", 6)
    assert str(info.value).startswith(f"{path}, line 6, key 'limits.max_accel_in_per_s2': MotionLimits.")


def test_planning_volts_and_the_drivable_rule():
    from basebot_plan.params import check_drivable

    assert RobotParams().planning_volts == pytest.approx(0.95 * 12.0)
    weak = RobotParams(feedforward=FeedforwardParams(nominal_battery_volts=5.0))  # tests/test_moves.py
    assert check_drivable(weak) is weak
    with pytest.raises(ParameterError, match=r"^robot\.feedforward\.ks_volts: ks_volts=4\.75 leaves"):
        check_drivable(RobotParams(feedforward=FeedforwardParams(nominal_battery_volts=5.0, ks_volts=4.75)))
    with pytest.raises(ParameterError, match="^robot must be a RobotParams"):
        check_drivable("robot")
