"""Reading RoadRunner 1.0 builder chains (basebot_plan.robot_code.team_code, RoadRunner side): the poses and
tangents written in team-style Java and Kotlin read back exactly, RoadRunner's geometry against its own
formulas worked here, the stops RoadRunner makes, the team's limits, the limits its own timing breaks, the
round trip from ``export_roadrunner``, and the errors."""

import math
import re
from pathlib import Path

import numpy as np
import pytest

from basebot_plan.errors import ProblemFileError
from basebot_plan.motion.validation import validate
from basebot_plan.robot_code.team_code import check_team_auto, read_team_code
from basebot_plan.robot_code.team_code.model import Drive, TeamAction, TurnInPlace, WaitStill
from basebot_plan.routines.planner import plan_routine
from basebot_plan.routines.routine_file import load_routine

DATA = Path(__file__).parent / "data" / "team_autos"
ROUTINES = Path(__file__).parents[1] / "problems" / "routines"
R = math.radians


@pytest.fixture(scope="module")
def fifteen():
    return read_team_code(DATA / "RedGoalFifteen.java")


@pytest.fixture(scope="module")
def fifteen_checked(fifteen):
    return check_team_auto(fifteen, free_paths=False)


def _ends(drive: Drive) -> list[np.ndarray]:
    """The pose at the end of each call of a drive."""
    return list(drive.path.eval(drive.path.knots_s[1:]))


def _tangent_at(drive: Drive, s: float) -> float:
    d = drive.path.deriv(np.array([s]), 1)[0]
    return math.atan2(d[1], d[0])


def _same_angle(a: float, b: float, tol: float = 1e-9) -> bool:
    return abs(math.remainder(a - b, 2 * math.pi)) <= tol


def test_fifteen_artifact_auto_reads_back_its_poses(fifteen):
    shoot = (-24.0, 20.0, R(131.94))
    assert np.allclose(fifteen.start_pose, [-52.5, 50.3, R(125)], atol=1e-12)
    drives = fifteen.drives
    ends = [_ends(d)[-1] for d in drives]
    # every volley from the one shot pose: after the preload, both rows and both gate visits
    at_shoot = [i for i, e in enumerate(ends) if np.allclose(e[:2], shoot[:2], atol=1e-9)]
    assert len(at_shoot) == 5
    for i in at_shoot:
        assert _same_angle(ends[i][2], shoot[2])
    # the rows: ROW_START_Y = 30, ROW_END_Y = 50 at GOAL_ROW_X = -12 and MIDDLE_ROW_X = -12 + 24
    row_ends = [e for e in ends if abs(e[1] - 50.0) < 1e-9]
    assert [round(e[0], 9) for e in row_ends] == [-12.0, 12.0]
    # the gate: GATE = (5, 55), approached from GATE.y - 8, then COLLECT = (25, 55, 135 deg)
    gate = [e for e in ends if np.allclose(e[:2], [5.0, 55.0], atol=1e-9)]
    collect = [e for e in ends if np.allclose(e[:2], [25.0, 55.0], atol=1e-9)]
    assert len(gate) == len(collect) == 2
    assert all(_same_angle(e[2], R(90)) for e in gate) and all(_same_angle(e[2], R(135)) for e in collect)
    approach = [e for e in ends if np.allclose(e[:2], [5.0, 47.0], atol=1e-9)]
    assert len(approach) == 2 and all(_same_angle(e[2], shoot[2]) for e in approach)  # constant heading
    waits = [s.duration_s for s in fifteen.steps if isinstance(s, WaitStill)]
    assert waits == [1.0, 0.5, 1.0, 0.5]
    marker = next(i for i, s in enumerate(fifteen.steps) if isinstance(s, TeamAction) and not s.stops)
    assert fifteen.steps[marker].text == "afterDisp: intake.on()"  # along the lineToY after it, listed after
    assert fifteen.steps[marker - 1].line == 45 and fifteen.steps[marker - 2].line == 43
    fires = [s for s in fifteen.steps if isinstance(s, TeamAction) and s.stops]
    assert [s.text for s in fires] == ["stopAndAdd: shooter.fire(3)"] * 5
    turns = [s for s in fifteen.steps if isinstance(s, TurnInPlace)]
    assert len(turns) == 1 and _same_angle(turns[0].heading_rad + turns[0].angle_rad, R(90))
    assert np.allclose(_ends(drives[-1])[-1], [-24.0, 2.0, R(90)], atol=1e-9)


def test_fifteen_artifact_auto_reads_back_its_tangents(fifteen):
    by_line = {d.line: d for d in fifteen.drives}
    row = by_line[43]  # setTangent(0), splineToLinearHeading(..., toRadians(90))
    assert _same_angle(_tangent_at(row, 0.0), 0.0) and _same_angle(
        _tangent_at(row, row.path.length_in), R(90)
    )
    back = by_line[58]  # setTangent(-150 deg), splineToSplineHeading(SHOOT, -150 deg)
    assert _same_angle(_tangent_at(back, 0.0), R(-150)) and _same_angle(
        _tangent_at(back, back.path.length_in), R(-150)
    )
    gate = by_line[51]  # setTangent(30 deg), splineToConstantHeading(..., 90 deg)
    assert _same_angle(_tangent_at(gate, 0.0), R(30)) and _same_angle(
        _tangent_at(gate, gate.path.length_in), R(90)
    )


def test_velocity_and_acceleration_overrides(fifteen):
    capped = {d.line: d.vel_limits[0] for d in fifteen.drives if d.vel_limits[0] is not None}
    assert capped[45].translational_in_per_s == 20.0 and not capped[45].default  # INTAKE_SPEED
    assert capped[52].translational_in_per_s == 10.0  # PUSH_SPEED
    collect = next(d for d in fifteen.drives if d.line == 54)
    assert (collect.accel_limits[0].min_in_per_s2, collect.accel_limits[0].max_in_per_s2) == (-20.0, 30.0)


def _quintic(p0, d0, p1, d1):
    """RoadRunner's QuinticSpline1d(begin = (p0, d0, 0), end = (p1, d1, 0)) per axis, worked from the
    Hermite conditions here: p(t) = sum c_k t^k with p(0) = p0, p'(0) = d0, p''(0) = 0 and the same at 1."""
    m = np.array(
        [
            [1, 0, 0, 0, 0, 0],
            [0, 1, 0, 0, 0, 0],
            [0, 0, 2, 0, 0, 0],
            [1, 1, 1, 1, 1, 1],
            [0, 1, 2, 3, 4, 5],
            [0, 0, 2, 6, 12, 20],
        ],
        dtype=float,
    )
    rhs = np.array([p0, d0, np.zeros(2), p1, d1, np.zeros(2)])
    return np.linalg.solve(m, rhs)  # (6, 2): coefficients of t^0..t^5


def test_spline_is_roadrunners_quintic_with_chord_tangent_magnitudes(fifteen):
    drive = next(d for d in fifteen.drives if d.line == 43)
    p0, p1 = np.array([-24.0, 20.0]), np.array([-12.0, 30.0])
    chord = float(np.hypot(*(p1 - p0)))
    coeffs = _quintic(p0, chord * np.array([1.0, 0.0]), p1, chord * np.array([0.0, 1.0]))
    t = np.linspace(0.0, 1.0, 2001)
    powers = t[:, None] ** np.arange(6)
    xy = powers @ coeffs
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])
    assert drive.path.length_in == pytest.approx(s[-1], abs=1e-4)
    picks = slice(0, None, 100)
    got = drive.path.eval(s[picks] * drive.path.length_in / s[-1])[:, :2]
    assert np.max(np.hypot(*(got - xy[picks]).T)) < 1e-4


def test_linear_heading_is_linear_in_arc_length_the_short_way(fifteen):
    drive = next(d for d in fifteen.drives if d.line == 43)  # 131.94 deg -> 90 deg
    s = np.linspace(0.0, drive.path.length_in, 9)
    expected = R(131.94) + (R(90) - R(131.94)) * s / drive.path.length_in
    assert np.allclose(drive.path.eval(s)[:, 2], expected, atol=1e-9)


def test_spline_heading_meets_its_neighbours_c2():
    """splineToSplineHeading after a stop: heading rate and acceleration at the start are the path tangent's
    (zero rate at a knot of RoadRunner's spline), and at the end those of the path's end."""
    auto = read_team_code(DATA / "RedGoalRows.kt")
    drive = next(d for d in auto.drives if len(d.path.pieces) == 2)  # splineToSplineHeading, then lineToY
    spline_end = drive.path.knots_s[1]
    q, dq, ddq = drive.path.derivatives(np.array([0.0, spline_end - 1e-7, spline_end + 1e-7]))
    assert _same_angle(q[0, 2], R(131.94)) and _same_angle(q[1, 2], R(90), 1e-6)
    assert abs(dq[0, 2]) < 1e-9  # the tangent's rate at a knot
    assert dq[1, 2] == pytest.approx(dq[2, 2], abs=1e-6) and ddq[1, 2] == pytest.approx(ddq[2, 2], abs=1e-5)
    assert abs(dq[2, 2]) < 1e-9  # the line holds the heading: rate 0 and 0 acceleration
    reversed_drive = next(d for d in auto.drives if d.path.pieces[0].call == "splineTo")
    end = reversed_drive.path.eval(np.array([reversed_drive.path.length_in]))[0]
    assert np.allclose(end[:2], [-24.0, 22.0], atol=1e-9)  # rowX - 12, 20.0 + 4 / 2
    # setReversed(true): the back leads, so the heading is the tangent + 180 deg all the way
    s = np.linspace(0.0, reversed_drive.path.length_in, 7)
    tangents = [_tangent_at(reversed_drive, v) for v in s]
    assert all(
        _same_angle(h, t + math.pi) for h, t in zip(reversed_drive.path.eval(s)[:, 2], tangents, strict=True)
    )


def test_roadrunner_stops_where_the_heading_rate_jumps(fifteen):
    """splineToLinearHeading then lineToY: the heading's rate jumps from linear to 0, so RoadRunner starts a
    new trajectory (and stops) there, as its PosePathSeqBuilder does."""
    lines = [d.line for d in fifteen.drives]
    assert 43 in lines and 45 in lines
    assert "heading's rate jumps" in next(d for d in fifteen.drives if d.line == 43).why_stop


def test_team_limits_from_the_file_and_our_time_within_them():
    auto = read_team_code(DATA / "RedGoalRows.kt")
    checked = check_team_auto(auto, free_paths=False)
    limits = checked.robot.limits
    assert limits.max_wheel_speed_in_per_s == 40.0 and limits.min_accel_in_per_s2 == -25.0
    assert limits.max_accel_in_per_s2 == 40.0 and limits.max_angular_speed_rad_per_s == pytest.approx(
        0.75 * math.pi
    )
    report = validate(checked.trajectory, robot=checked.robot)
    assert report.ok()
    # RoadRunner's own profile keeps its wheel and acceleration limits but not the angular acceleration:
    # the spline heading onto the row asks for about 4x maxAngAccel
    spline_leg = next(
        leg for leg in checked.legs if leg.kind == "drive" and "splineToSplineHeading" in leg.what
    )
    broken = {b.name: b.ratio for b in spline_leg.breaks}
    assert broken["angular_accel"] > 2.0
    library = validate(checked.library_trajectory, robot=checked.robot)
    assert library.worst_ratio("wheel_speed") <= 1.01
    assert library.worst_ratio("tangential_accel") <= 1.005
    print(
        f"\nRedGoalRows.kt: ours {checked.ours_s:.2f} s, RoadRunner's {checked.library_s:.2f} s; breaks",
        broken,
    )


def test_fifteen_artifact_time_and_breaks(fifteen_checked):
    checked = fifteen_checked
    assert validate(checked.trajectory, robot=checked.robot).ok()
    assert not checked.collisions
    assert checked.ours_s > 30.0 and not checked.fits_in_time  # the BaseBot cannot drive it in 30 s
    push = [leg for leg in checked.legs if leg.line == 52]
    assert all({b.name for b in leg.breaks} == {"angular_accel"} for leg in push)
    print(
        f"\nRedGoalFifteen.java: ours {checked.ours_s:.2f} s, RoadRunner's {checked.library_s:.2f} s; "
        f"breaks {sorted({(b.name, round(b.ratio, 2)) for b in checked.breaks})}"
    )


def test_round_trip_from_export_roadrunner(tmp_path):
    from basebot_plan.robot_code.roadrunner import export_roadrunner

    plan = plan_routine(load_routine())
    java = tmp_path / "RoundTrip.java"
    export_roadrunner(plan, java)
    auto = read_team_code(java)
    assert np.array_equal(auto.start_pose, plan.trajectory.start_pose_field)
    moving = [s for s in plan.trajectory.segments if hasattr(s, "path")]
    on_path = np.concatenate(
        [s.path.eval(np.linspace(s.s_grid_in[0], s.s_grid_in[-1], 20001)) for s in moving]
    )
    for drive in auto.drives:
        for end in _ends(drive):
            assert (
                np.min(np.hypot(*(on_path[:, :2] - end[:2]).T)) < 0.01
            )  # every call ends on the plan's path
    assert np.allclose(_ends(auto.drives[-1])[-1][:2], plan.trajectory.end_pose_field[:2], atol=1e-9)
    waits = [s.duration_s for s in auto.steps if isinstance(s, WaitStill)]
    holds = [
        seg.duration for seg in plan.trajectory.segments if not hasattr(seg, "path") and seg.duration > 1.0
    ]
    assert waits == pytest.approx(holds)
    # every spline call's pose and end tangent, as the export wrote them (read here with a regex)
    number = r"(-?[0-9.e-]+)"
    call = rf"\.splineTo\w*\(new Pose2d\({number}, {number}, {number}\), {number}"
    written = re.findall(call, java.read_text())
    pieces = [
        (d, k) for d in auto.drives for k, p in enumerate(d.path.pieces) if p.call.startswith("splineTo")
    ]
    assert len(written) == len(pieces) >= 6
    for (drive, k), (x, y, heading, tangent) in zip(pieces, written, strict=True):
        end = drive.path.knots_s[k + 1]
        assert np.allclose(drive.path.eval(np.array([end]))[0, :2], [float(x), float(y)], atol=1e-9)
        assert _same_angle(drive.path.eval(np.array([end]))[0, 2], float(heading))
        assert _same_angle(_tangent_at(drive, end), float(tangent))


@pytest.mark.parametrize(
    ("name", "text", "line", "expect"),
    [
        ("Loop.java", None, 6, "inside a loop ('for' at line 5)"),
        ("OwnCall.java", None, 9, "shootPose(...) is a call of the team's own code"),
        (
            "Unknown.java",
            "class A { void r() { drive.actionBuilder(new Pose2d(0, 0, 0))\n"
            ".lineToX(10)\n.followMyPath(p)\n.build(); } }",
            3,
            ".followMyPath(...) is not a builder call the reader takes",
        ),
        (
            "Twice.java",
            "class A { double X = 1; void r() { double X = 2;\n"
            " drive.actionBuilder(new Pose2d(X, 0, 0)).lineToX(10).build(); } }",
            2,
            "'X' is declared more than once (lines 1, 1)",
        ),
        (
            "Runtime.java",
            "class A { void r() {\n drive.actionBuilder(drive.pose).lineToX(10).build(); } }",
            2,
            "'drive' is not a constant declared in this file",
        ),
        (
            "Nowhere.java",
            "class A { void r() {\n drive.actionBuilder(new Pose2d(0, 0, 0))\n"
            ".strafeTo(new Vector2d(0, 0)).build(); } }",
            3,
            "strafeTo goes nowhere",
        ),
    ],
)
def test_what_the_reader_refuses(tmp_path, name, text, line, expect):
    path = DATA / name if text is None else tmp_path / name
    if text is not None:
        path.write_text(text)
    with pytest.raises(ProblemFileError) as info:
        read_team_code(path)
    assert info.value.line == line and info.value.path == str(path)
    assert expect in str(info.value)


def test_named_constraints_and_their_timing(tmp_path):
    """A team names its constraints; RoadRunner's profile keeps them, ours keeps the cap too."""
    path = tmp_path / "Named.java"
    path.write_text(
        """class Named {
    static final VelConstraint SLOW = new MinVelConstraint(Arrays.asList(
            new TranslationalVelConstraint(15), new AngularVelConstraint(Math.PI / 2)));
    static final AccelConstraint GENTLE = new ProfileAccelConstraint(-20, 25);
    void r() {
        Action a = drive.actionBuilder(new Pose2d(0, 0, 0)).lineToX(48, SLOW, GENTLE).build();
    }
}
"""
    )
    auto = read_team_code(path)
    (drive,) = auto.drives
    vel, accel = drive.vel_limits[0], drive.accel_limits[0]
    assert (vel.default, vel.translational_in_per_s, vel.angular_rad_per_s) == (False, 15.0, math.pi / 2)
    assert (accel.min_in_per_s2, accel.max_in_per_s2) == (-20.0, 25.0)
    checked = check_team_auto(auto, free_paths=False)
    # RoadRunner: a trapezoid at 15 in/s, +25 and -20 in/s^2 over 48 in (worked by hand)
    expected = 48.0 / 15.0 + 0.5 * 15.0 / 25.0 + 0.5 * 15.0 / 20.0
    assert checked.library_s == pytest.approx(expected, rel=2e-3)
    sample = checked.trajectory.sample(np.linspace(0.0, checked.ours_s, 2001))
    assert np.hypot(*sample.vel_field[:, :2].T).max() <= 15.0 * 1.002


def test_arithmetic_as_java_computes_it(tmp_path):
    """Integer division truncates toward zero in Java and Kotlin: 3 / 2 is 1, 7 / -2 is -3, 3.0 / 2 is 1.5."""
    path = tmp_path / "Ints.java"
    path.write_text(
        "class A { static final double HALF = 3 / 2; void r() {\n"
        "drive.actionBuilder(new Pose2d(HALF, 7 / -2, Math.toRadians(180 / 4)))\n"
        ".strafeTo(new Vector2d(3.0 / 2 + 10, -(2 - 5) * 2)).build(); } }"
    )
    auto = read_team_code(path)
    assert np.array_equal(auto.start_pose, [1.0, -3.0, math.radians(45)])
    assert np.allclose(auto.drives[0].end_pose[:2], [11.5, 6.0], atol=1e-12)


def _gap_to(trajectory, java) -> float:
    """How far RoadRunner's curves (read back from ``java``) pass from the planned path at most (in)."""
    auto = read_team_code(java)
    theirs = np.concatenate(
        [
            d.path.eval(np.linspace(0.0, d.path.length_in, int(20 * d.path.length_in) + 2))[:, :2]
            for d in auto.drives
        ]
    )
    ours = trajectory.sample(np.linspace(0.0, trajectory.duration, 2000)).pose_field[:, :2]
    return float(max(np.min(np.hypot(*(theirs - p).T)) for p in ours))


def test_roadrunner_drives_the_plans_shape_on_a_constant_heading_curve(tmp_path, monkeypatch):
    # RoadRunner's own spline between far waypoints takes a curve of its own: at constant heading the
    # builder adds calls until its splines follow the plan; at spline heading it adds none (design note
    # in robot_code/roadrunner.py: RoadRunner's heading rule makes them worse there)
    from basebot_plan.motion.paths import Constant, Spline
    from basebot_plan.motion.timing import plan_path
    from basebot_plan.robot_code import roadrunner

    waypoints = np.array([[-50.0, -30.0, 0.0], [0.0, 30.0, 0.0], [50.0, -30.0, 0.0]])
    curve = plan_path(waypoints, heading=Constant())
    java = tmp_path / "Curve.java"
    roadrunner.export_roadrunner(curve, java)
    assert _gap_to(curve, java) <= roadrunner.SPLINE_FIT_TOL_IN + 0.05
    assert java.read_text().count(".splineToConstantHeading(") > 2
    monkeypatch.setattr(roadrunner, "MAX_SPLINE_SPLITS", 0)
    roadrunner.export_roadrunner(curve, java)  # one call per waypoint: RoadRunner's own shape
    assert _gap_to(curve, java) > 2 * roadrunner.SPLINE_FIT_TOL_IN
    monkeypatch.undo()
    spline = plan_path(waypoints, heading=Spline())
    roadrunner.export_roadrunner(spline, java)
    assert java.read_text().count(".splineToSplineHeading(") == 2
