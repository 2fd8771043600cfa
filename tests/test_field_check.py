"""The footprint against the field's walls and keep-outs, checked against a brute-force oracle."""

import math

import numpy as np
import pytest

from basebot_plan import InfeasiblePathError, ParameterError, RobotParams, Trajectory, load_field, plan_path
from basebot_plan.footprint import footprint_corners
from basebot_plan.motion.field_check import field_collisions
from basebot_plan.motion.validation import validate
from basebot_plan.params import Footprint

FIELD = load_field()
HALF = 9.0  # the robot file's 18 x 18 in footprint


def rectangle_points(pose, n=41):
    """Points filling the rotated 18 x 18 in footprint (an independent sampling of it)."""
    u, v = np.meshgrid(np.linspace(-HALF, HALF, n), np.linspace(-HALF, HALF, n))
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return np.stack([pose[0] + c * u - s * v, pose[1] + s * u + c * v], axis=-1).reshape(-1, 2)


def test_corners_of_a_rotated_footprint_by_hand():
    corners = footprint_corners(np.array([[10.0, 20.0, math.pi / 2]]), RobotParams())[0]
    # heading +90 deg: the front (+9 in robot x) is field +y, the left (+9 in robot y) is field -x
    expected = {(1.0, 29.0), (19.0, 29.0), (1.0, 11.0), (19.0, 11.0)}
    assert {tuple(np.round(c, 9)) for c in corners} == expected


@pytest.mark.parametrize(
    ("waypoints", "tangents", "obstacle"),
    [
        ([[-40.0, 40.0, 0.0], [-70.0, 70.0, 0.0]], None, "red_goal"),  # into the red goal's base
        ([[-72.0, -72.0, 0.0], [0.0, 0.0, 0.0]], None, "walls"),  # the robot's centre in the corner
        ([[-60.0, -36.0, 0.0], [36.0, 36.0, math.pi / 2]], [0.0, math.pi], "walls"),  # swings toward x = 72
    ],
)
def test_the_paths_that_hit_the_field_are_found_with_time_and_depth(waypoints, tangents, obstacle):
    traj = plan_path(np.array(waypoints), tangents_rad=tangents)
    hits = {h.obstacle: h for h in field_collisions(traj, FIELD)}
    assert obstacle in hits
    hit = hits[obstacle]
    assert 0.0 <= hit.time_s <= traj.duration and hit.depth_in > 0.5
    np.testing.assert_allclose(hit.pose_field, traj.sample(hit.time_s).pose_field, atol=1e-9)
    # the oracle: at that pose, points of the footprint really are past the wall / inside the base
    points = rectangle_points(hit.pose_field)
    if obstacle == "walls":
        past = np.maximum(np.abs(points) - 72.0, 0.0).max()
        assert past == pytest.approx(hit.depth_in, abs=0.1)
    else:
        inside = FIELD.goal("red").footprint.contains(points)
        assert inside.any()
    with pytest.raises(InfeasiblePathError, match=obstacle):
        plan_path(np.array(waypoints), tangents_rad=tangents, field=FIELD)
    report = validate(traj, field=FIELD)
    assert not report.ok() and obstacle in str(report)


def test_sat_depth_is_the_depth_the_footprint_was_pushed_in():
    # push a footprint into the red goal's base by known amounts along the base's face normal
    base = FIELD.goal("red").footprint
    normals, _ = base.halfplanes
    k = int(np.argmax(normals @ np.array([1.0, -1.0])))  # the face toward the field centre
    n = normals[k]
    mid = base.vertices[k] + 0.5 * (np.roll(base.vertices, -1, axis=0)[k] - base.vertices[k])
    heading = math.atan2(n[1], n[0])  # front (+x robot) faces away from the base: back against the face
    for depth in (0.5, 2.0, 5.0):
        centre = mid + n * (HALF - depth)
        traj = Trajectory.hold(np.array([centre[0], centre[1], heading]), 0.1)
        hits = [h for h in field_collisions(traj, FIELD) if h.obstacle == "red_goal"]
        assert hits and hits[0].depth_in == pytest.approx(depth, abs=1e-6)


def test_clear_paths_and_touching_are_not_collisions():
    traj = plan_path(np.array([[-30.0, -30.0, 0.0], [20.0, 10.0, 1.0]]))
    assert field_collisions(traj, FIELD) == ()
    assert validate(traj, field=FIELD).ok()
    touching = Trajectory.hold(np.array([63.0, 0.0, 0.0]), 0.1)  # back face exactly on x = 72
    assert field_collisions(touching, FIELD) == ()


def test_wall_clearance_from_the_robot_file_plans_for_the_measured_field():
    pose = np.array([61.0, 0.0, 0.0])  # 2 in from the nominal wall
    robot = RobotParams(footprint=Footprint(wall_clearance_in=1.5))
    assert field_collisions(Trajectory.hold(pose, 0.1, robot), FIELD) == ()
    tight = RobotParams(footprint=Footprint(wall_clearance_in=2.5))
    (hit,) = field_collisions(Trajectory.hold(pose, 0.1, tight), FIELD)
    assert hit.obstacle == "walls" and hit.depth_in == pytest.approx(0.5)


@pytest.mark.parametrize(
    ("kwargs", "name"), [({"field": "x"}, "field"), ({"dt_s": 1e-9}, "dt_s"), ({"robot": 3}, "robot")]
)
def test_bad_arguments(kwargs, name):
    traj = Trajectory.hold(np.zeros(3), 0.1)
    args = {"field": FIELD, **kwargs}
    with pytest.raises(ParameterError, match=name):
        field_collisions(traj, **args)


def test_touching_within_the_contact_tolerance_is_not_a_collision():
    from basebot_plan.footprint import CONTACT_TOL_IN

    robot, field = RobotParams(), load_field()
    half = robot.footprint.length_in / 2
    for past, hit in ((0.0, False), (0.5 * CONTACT_TOL_IN, False), (2 * CONTACT_TOL_IN, True), (0.01, True)):
        pose = np.array([0.0, field.y_min_in + half - past, math.pi / 2])
        hits = field_collisions(Trajectory.hold(pose, 0.1, robot), field, robot)
        assert bool(hits) == hit, past
        if hit:
            assert hits[0].obstacle == "walls" and hits[0].depth_in == pytest.approx(past, abs=1e-9)
    # a heading written to four decimals against the wall (the bench path's start) is touching
    pose = np.array([-12.0, -63.0, 1.5708])
    assert not field_collisions(Trajectory.hold(pose, 0.1, robot), field, robot)
