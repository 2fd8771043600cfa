"""Reading Pedro Pathing 2.x path chains (basebot_plan.robot_code.team_code, Pedro side): named poses in
Pedro's frame read back to the field poses worked out here, Bezier curves of any degree against de
Casteljau, the heading interpolations, the footprint check, the round trip from ``export_pedro``, and the
Pedro model's broken limits."""

import math
from pathlib import Path

import numpy as np
import pytest

from basebot_plan.errors import ProblemFileError
from basebot_plan.motion.validation import validate
from basebot_plan.robot_code.bezier_fit import FIT_TOL_IN
from basebot_plan.robot_code.team_code import check_team_auto, read_team_code
from basebot_plan.robot_code.team_code.model import TeamAction, TurnInPlace
from basebot_plan.routines.planner import plan_routine
from basebot_plan.routines.routine_file import load_routine

DATA = Path(__file__).parent / "data" / "team_autos"
R = math.radians


def field(x_p: float, y_p: float, heading_p: float | None = None):
    """Pedro's frame to the field's, worked here from the frame facts (Pedro's origin at the audience/red
    corner, its x along the field's +y, its y along the field's -x)."""
    xy = (72.0 - y_p, x_p - 72.0)
    return xy if heading_p is None else (*xy, heading_p + math.pi / 2)


def de_casteljau(points: np.ndarray, t: float) -> np.ndarray:
    p = np.array(points, dtype=float)
    while len(p) > 1:
        p = (1 - t) * p[:-1] + t * p[1:]
    return p[0]


@pytest.fixture(scope="module")
def blue():
    return read_team_code(DATA / "BlueGoalPedro.java")


def test_poses_read_back_in_the_field_frame(blue):
    start = field(21.7, 124.5, R(145))
    assert np.allclose(blue.start_pose[:2], start[:2], atol=1e-12)
    assert math.remainder(blue.start_pose[2] - start[2], 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
    ends = [d.path.eval(np.array([d.path.length_in]))[0] for d in blue.drives]
    score = field(52, 96, R(138.06))
    assert np.allclose(ends[0][:2], score[:2], atol=1e-9)
    assert math.remainder(ends[0][2] - score[2], 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    assert np.allclose(ends[1][:2], field(22, 84), atol=1e-9)  # row1End, after the curve and the line
    assert np.allclose(ends[3][:2], field(17, 67), atol=1e-9)  # gatePose
    assert np.allclose(ends[-1][:2], score[:2], atol=1e-9)  # back to score


def test_bezier_curves_of_any_degree(blue):
    gate = blue.drives[3]  # BezierCurve(scorePose, gateControl1, gateControl2, gatePose): 4 points
    points = np.array([field(52, 96), field(40, 80), field(25, 60), field(17, 67)])
    assert np.allclose(gate.path.pieces[0].points, points, atol=1e-12)
    t = np.linspace(0.0, 1.0, 4001)
    xy = np.array([de_casteljau(points, v) for v in t])
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])
    assert gate.path.length_in == pytest.approx(s[-1], abs=1e-4)
    picks = slice(0, None, 400)
    got = gate.path.eval(s[picks] * gate.path.length_in / s[-1])[:, :2]
    assert np.max(np.hypot(*(got - xy[picks]).T)) < 1e-4


def test_heading_interpolations(blue):
    # linear in t with an end time: 138.06 deg -> 180 deg (Pedro) reached at t = 0.8, held after
    gate = blue.drives[3]
    points = np.array([field(52, 96), field(40, 80), field(25, 60), field(17, 67)])

    def arc_length(t_end: float) -> float:
        xy = np.array([de_casteljau(points, v) for v in np.linspace(0.0, t_end, 20001)])
        return float(np.sum(np.hypot(*np.diff(xy, axis=0).T)))

    h = gate.path.eval(np.array([arc_length(0.4), arc_length(0.9)]))[:, 2]
    start = R(138.06) + math.pi / 2
    assert math.remainder(h[0] - (start + 0.5 * (R(180) - R(138.06))), 2 * math.pi) == pytest.approx(
        0, abs=1e-6
    )
    assert math.remainder(h[1] - (R(180) + math.pi / 2), 2 * math.pi) == pytest.approx(0, abs=1e-9)
    # constant along the row
    row = blue.drives[1]
    s = np.linspace(row.path.knots_s[1], row.path.length_in, 5)
    assert np.allclose(row.path.eval(s)[:, 2], row.path.eval(s[:1])[0, 2], atol=1e-12)
    # tangent, reversed: the back leads
    back = blue.drives[-1]
    d = back.path.deriv(np.array([1.0]), 1)[0]
    assert math.remainder(
        back.path.eval(np.array([1.0]))[0, 2] - (math.atan2(d[1], d[0]) + math.pi), 2 * math.pi
    ) == (pytest.approx(0.0, abs=1e-9))


def test_a_heading_away_from_the_robots_is_a_turn_first(blue):
    turns = [s for s in blue.steps if isinstance(s, TurnInPlace)]
    assert len(turns) == 1  # before scoreGate: the tangent (reversed) is not the collect pose's heading
    assert any("turn in place" in n for n in blue.notes)
    callbacks = [s for s in blue.steps if isinstance(s, TeamAction)]
    assert [c.text for c in callbacks] == ["addParametricCallback: () -> intake.on()"]


def test_our_time_and_the_limits_pedro_would_break(blue):
    checked = check_team_auto(blue, free_paths=False)
    assert validate(checked.trajectory, robot=checked.robot).ok()
    assert checked.fits_in_time
    names = {b.name for b in checked.breaks}
    assert {"angular_accel", "wheel_speed", "tangential_accel"} <= names  # full power, no profile
    # the model caps Pedro's acceleration at what the tyres hold: on the straight first path traction holds
    assert "traction_accel" not in {b.name for b in checked.legs[0].breaks}
    print(
        f"\nBlueGoalPedro.java: ours {checked.ours_s:.2f} s, Pedro's {checked.library_s:.2f} s; breaks",
        sorted(names),
    )


def test_footprint_into_the_goal_base():
    checked = check_team_auto(read_team_code(DATA / "ClipsTheGoal.java"), free_paths=False)
    assert [c.obstacle for c in checked.collisions] == ["red_goal"]
    assert checked.collisions[0].depth_in > 5.0


def test_round_trip_from_export_pedro(tmp_path):
    from basebot_plan.robot_code.pedro import export_pedro

    plan = plan_routine(load_routine())
    java = tmp_path / "PedroRoundTrip.java"
    export_pedro(plan, java)
    auto = read_team_code(java)
    assert np.allclose(auto.start_pose[:2], plan.trajectory.start_pose_field[:2], atol=1e-9)
    # every chain ends where the plan stops; the curves stay on the plan's path (the fit's tolerance)
    stops = []
    t = 0.0
    for seg in plan.trajectory.segments:
        t += seg.duration
        v = plan.trajectory.sample(np.array([t])).vel_field[0]
        if np.hypot(v[0], v[1]) < 1e-9 and hasattr(seg, "path"):
            stops.append(plan.trajectory.sample(np.array([t])).pose_field[0])
    for drive, stop in zip(auto.drives, stops, strict=True):
        end = drive.path.eval(np.array([drive.path.length_in]))[0]
        assert np.allclose(end[:2], stop[:2], atol=1e-9)
    dense = plan.trajectory.sample(np.linspace(0.0, plan.trajectory.duration, 100_000)).pose_field[:, :2]
    for drive in auto.drives:
        q = drive.path.eval(np.linspace(0.0, drive.path.length_in, 50))[:, :2]
        gaps = np.min(np.hypot(q[:, None, 0] - dense[None, :, 0], q[:, None, 1] - dense[None, :, 1]), axis=1)
        assert gaps.max() < FIT_TOL_IN + 0.01  # the export's fit, and the samples 0.01 in apart


def test_a_path_that_does_not_continue_the_last(tmp_path):
    path = tmp_path / "Gap.java"
    path.write_text(
        "class A { void b() {\n a = follower.pathBuilder()"
        ".addPath(new BezierLine(new Pose(10, 10), new Pose(20, 10))).build();\n b = follower.pathBuilder()\n"
        ".addPath(new BezierLine(new Pose(30, 10), new Pose(40, 10))).build(); } }"
    )
    with pytest.raises(ProblemFileError) as info:
        read_team_code(path)
    assert info.value.line == 4 and "10.000 in away" in str(info.value)


def test_a_single_path_then_chains(tmp_path):
    """The quickstart's example style: the preload as one ``new Path`` with its heading set on it, the rest
    as chains."""
    path = tmp_path / "ExampleStyle.java"
    path.write_text(
        """public class ExampleStyle extends OpMode {
    private final Pose startPose = new Pose(56, 8, Math.toRadians(90));
    private final Pose scorePose = new Pose(60, 85, Math.toRadians(135));
    private final Pose pickup1Pose = new Pose(37, 121, Math.toRadians(0));
    private Path scorePreload;
    private PathChain grabPickup1;

    public void buildPaths() {
        scorePreload = new Path(new BezierLine(startPose, scorePose));
        scorePreload.setLinearHeadingInterpolation(startPose.getHeading(), scorePose.getHeading());
        grabPickup1 = follower.pathBuilder()
                .addPath(new BezierLine(scorePose, pickup1Pose))
                .setLinearHeadingInterpolation(scorePose.getHeading(), pickup1Pose.getHeading())
                .build();
    }
}
"""
    )
    auto = read_team_code(path)
    assert np.allclose(auto.start_pose[:2], field(56, 8), atol=1e-12)
    first, second = auto.drives
    assert first.line == 9 and second.line == 11
    end = first.path.eval(np.array([first.path.length_in]))[0]
    assert np.allclose(end[:2], field(60, 85), atol=1e-9)
    assert math.remainder(end[2] - field(60, 85, R(135))[2], 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    assert np.allclose(second.path.eval(np.array([second.path.length_in]))[0, :2], field(37, 121), atol=1e-9)


def test_fifteen_artifact_chains_read_back(tmp_path):
    """The 15-artifact kind in Pedro: five returns to one score pose, two gate visits, two rows; every chain
    ends at the pose written for it; the routine it writes keeps Pedro's stops at the chain ends."""
    from basebot_plan.robot_code.team_code import write_routine

    auto = read_team_code(DATA / "BlueGoalFifteenPedro.java")
    ends = [d.path.eval(np.array([d.path.length_in]))[0] for d in auto.drives]
    score = field(52, 96, R(138.06))
    at_score = [i for i, e in enumerate(ends) if np.allclose(e[:2], score[:2], atol=1e-9)]
    assert at_score == [0, 2, 5, 7, 10]
    assert all(
        math.remainder(ends[i][2] - score[2], 2 * math.pi) == pytest.approx(0, abs=1e-9) for i in at_score
    )
    gate, collect = field(17, 67, R(180)), field(17, 47, R(135))
    assert [i for i, e in enumerate(ends) if np.allclose(e[:2], gate[:2], atol=1e-9)] == [3, 8]
    assert [i for i, e in enumerate(ends) if np.allclose(e[:2], collect[:2], atol=1e-9)] == [4, 9]
    assert np.allclose(ends[1][:2], field(22, 84), atol=1e-9) and np.allclose(
        ends[6][:2], field(22, 60), atol=1e-9
    )
    assert np.allclose(ends[-1][:2], field(70, 96), atol=1e-9)
    assert np.allclose(auto.drives[6].path.pieces[0].points[1], field(55, 62), atol=1e-12)  # a control point
    checked = check_team_auto(auto, free_paths=False)
    assert checked.fits_in_time and not checked.collisions
    assert validate(checked.trajectory, robot=checked.robot).ok()
    routine = write_routine(auto, tmp_path / "b15.toml", checked=checked)
    assert routine.alliance == "blue"
    stops = [a for a in routine.actions if type(a).__name__ == "Wait" and a.duration_s == 0.0]
    assert len(stops) == len(auto.drives) - 1  # Pedro stops at the end of every chain
    plan = plan_routine(routine)
    assert plan.feasible
    print(
        f"\nBlueGoalFifteenPedro.java: ours {checked.ours_s:.2f} s, Pedro's {checked.library_s:.2f} s, "
        f"planned {plan.trajectory.duration:.2f} s; breaks {sorted({b.name for b in checked.breaks})}"
    )
