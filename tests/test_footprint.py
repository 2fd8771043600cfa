"""The footprint against the field has one home (basebot_plan.footprint): the shot check, the shot
planner, the free-path optimizer, the routine planner and ``validate`` give the same answer, and that
answer agrees with an independent method (the rectangle sampled densely, each point tested against the
walls and the goals' bases by brute force)."""

import dataclasses
import math

import numpy as np
import pytest

from basebot_plan.errors import InfeasiblePathError, ParameterError
from basebot_plan.field import load_field
from basebot_plan.footprint import (
    CONTACT_TOL_IN,
    KeepOutCircle,
    footprint_depths_in,
    over_zone,
    polygon_depths_in,
)
from basebot_plan.motion.field_check import field_collisions
from basebot_plan.motion.optimal import optimize_path
from basebot_plan.motion.trajectory import Trajectory
from basebot_plan.params import RobotParams
from basebot_plan.shots.feasibility import feasibility_map, shot_feasibility
from basebot_plan.shots.planner import ShotPlanner

FIELD = load_field()
CLEARANCE_IN = 1.5  # the robot file's wall_clearance_in for a team that plans for the measured 141 in field


def _robot(clearance_in: float = CLEARANCE_IN) -> RobotParams:
    base = RobotParams()
    return dataclasses.replace(
        base, footprint=dataclasses.replace(base.footprint, wall_clearance_in=clearance_in)
    )


ROBOT = _robot()


def _samples(pose: np.ndarray, robot: RobotParams, n: int = 41) -> np.ndarray:
    """Points filling the footprint's rectangle (its edges included), field frame."""
    hl, hw = robot.footprint.length_in / 2.0, robot.footprint.width_in / 2.0
    u, w = np.meshgrid(np.linspace(-hl, hl, n), np.linspace(-hw, hw, n))
    c, s = math.cos(pose[2]), math.sin(pose[2])
    local = np.stack([u.ravel(), w.ravel()], axis=1)
    return pose[:2] + local @ np.array([[c, -s], [s, c]]).T


def _inside_polygon_depth(points: np.ndarray, vertices: np.ndarray) -> float:
    """Brute force: the deepest any point is inside the polygon (its distance to the nearest edge), or
    minus the nearest point's distance when none is inside."""
    a, b = vertices, np.roll(vertices, -1, axis=0)
    ab, ap = b - a, points[:, None, :] - a[None]
    cross = ab[None, :, 0] * ap[..., 1] - ab[None, :, 1] * ap[..., 0]
    inside = np.all(cross >= 0.0, axis=1)
    t = np.clip(np.einsum("nij,ij->ni", ap, ab) / np.einsum("ij,ij->i", ab, ab), 0.0, 1.0)
    dist = np.min(np.linalg.norm(points[:, None, :] - (a[None] + t[..., None] * ab[None]), axis=-1), axis=1)
    return float(dist[inside].max()) if inside.any() else -float(dist.min())


def _independent_wall_depth(pose: np.ndarray, robot: RobotParams) -> float:
    pts = _samples(pose, robot)
    c = robot.footprint.wall_clearance_in
    lo_x, hi_x, lo_y, hi_y = FIELD.x_min_in + c, FIELD.x_max_in - c, FIELD.y_min_in + c, FIELD.y_max_in - c
    return float(np.max([lo_x - pts[:, 0], pts[:, 0] - hi_x, lo_y - pts[:, 1], pts[:, 1] - hi_y]))


def _random_poses(n: int, seed: int) -> np.ndarray:
    """Poses all over the field, a third of them within a footprint of a wall or a goal's base."""
    rng = np.random.default_rng(seed)
    xy = rng.uniform(-72.0, 72.0, size=(n, 2))
    near_wall = rng.random(n) < 0.35
    side = rng.integers(0, 4, size=n)
    depth = rng.uniform(4.0, 16.0, size=n)
    xy[near_wall & (side == 0), 0] = 72.0 - depth[near_wall & (side == 0)]
    xy[near_wall & (side == 1), 0] = -72.0 + depth[near_wall & (side == 1)]
    xy[near_wall & (side == 2), 1] = 72.0 - depth[near_wall & (side == 2)]
    xy[near_wall & (side == 3), 1] = -72.0 + depth[near_wall & (side == 3)]
    return np.column_stack([xy, rng.uniform(-math.pi, math.pi, size=n)])


def test_depths_agree_with_dense_sampling_of_the_rectangle():
    poses = _random_poses(400, seed=5)
    depths = footprint_depths_in(poses, FIELD, ROBOT)
    step = ROBOT.footprint.length_in / 40.0  # the sampling's resolution
    for k, pose in enumerate(poses):
        assert depths.walls_in[k] == pytest.approx(_independent_wall_depth(pose, ROBOT), abs=1e-9)
        for name, polygon in FIELD.keep_outs:
            sampled = _inside_polygon_depth(_samples(pose, ROBOT), polygon.vertices)
            got = depths.keep_outs_in[name][k]
            if sampled > step:  # clearly overlapping: the SAT overlap is at least the deepest point
                assert got >= sampled - 1e-9
            elif sampled < -step:
                assert got < 0.0


def test_every_planner_gives_the_footprint_the_same_answer_on_random_poses():
    """Shot feasibility (walls and goals' bases), validate's field check on a hold at the pose, the
    feasibility map's ``clear`` and the routine planner's park search all read footprint_depths_in; a
    wall clearance of 1.5 in is applied by all of them."""
    poses = _random_poses(300, seed=11)
    clear = footprint_depths_in(poses, FIELD, ROBOT).clear
    assert 40 < clear.sum() < 290, "the random poses should test both answers"
    for pose, ok in zip(poses, clear, strict=True):
        check = shot_feasibility(pose, field=FIELD, robot=ROBOT, zones=())
        blocked = {f.reason for f in check.failures} & {"out_of_bounds", "in_keep_out"}
        assert (not blocked) == ok, (pose, check.failures)
        hits = field_collisions(Trajectory.hold(pose, 0.0, ROBOT), FIELD, ROBOT)
        assert (not hits) == ok, (pose, hits)


def test_the_near_wall_pose_of_the_review_fails_the_shot_check_with_the_clearance():
    """(58.9, -10.0) at 2.6 rad: the rotated footprint reaches x = 58.9 + 9 (|cos 2.6| + |sin 2.6|)
    = 71.25 in, 0.75 in past the 70.5 in line that a 1.5 in wall clearance leaves."""
    pose = np.array([58.9, -10.0, 2.6])
    reach = 58.9 + 9.0 * (abs(math.cos(2.6)) + abs(math.sin(2.6)))
    expected = reach - (72.0 - CLEARANCE_IN)
    assert expected == pytest.approx(0.75, abs=0.01)
    check = shot_feasibility(pose, field=FIELD, robot=ROBOT, zones=())
    walls = [f for f in check.failures if f.reason == "out_of_bounds"]
    assert walls and walls[0].amount == pytest.approx(expected, abs=1e-9)
    (hit,) = field_collisions(Trajectory.hold(pose, 0.0, ROBOT), FIELD, ROBOT)
    assert hit.obstacle == "walls" and hit.depth_in == pytest.approx(expected, abs=1e-9)
    # Without the clearance the same pose is inside the walls for both.
    loose = _robot(0.0)
    assert "out_of_bounds" not in {
        f.reason for f in shot_feasibility(pose, field=FIELD, robot=loose).failures
    }
    assert not field_collisions(Trajectory.hold(pose, 0.0, loose), FIELD, loose)


def test_the_feasibility_map_clears_what_the_footprint_clears():
    fmap = feasibility_map(FIELD, FIELD.goal("red"), ROBOT, nx=40, ny=40)
    xy = np.stack(np.meshgrid(fmap.x_in, fmap.y_in), axis=-1)
    offset = FIELD.goal("red").aim - xy
    heading = np.arctan2(offset[..., 1], offset[..., 0])
    poses = np.column_stack([xy.reshape(-1, 2), heading.ravel()])
    expected = np.array([_independent_wall_depth(p, ROBOT) <= CONTACT_TOL_IN for p in poses])
    for _, polygon in FIELD.keep_outs:
        expected &= polygon_depths_in(poses, polygon, ROBOT) <= CONTACT_TOL_IN
    assert np.array_equal(fmap.clear.ravel(), expected)
    assert not fmap.clear.all()


def test_a_planned_shot_near_the_wall_keeps_the_clearance():
    """The shot planner's walls are the clearance's: from a start against the far wall its answer is
    clear for the footprint module and for validate's field check."""
    robot = _robot(6.0)  # a large clearance, so the wall constraint binds near the start
    planner = ShotPlanner(FIELD, robot, FIELD.goal("red"))
    shot = planner.plan([66.0, -30.0, math.pi])
    assert footprint_depths_in(shot.pose_field, FIELD, robot).clear[0]
    assert not field_collisions(Trajectory.hold(shot.pose_field, 0.0, robot), FIELD, robot)


@pytest.mark.parametrize("pose", [[58.9, -10.0, 2.6], [-55.0, 55.0, 0.0], [-70.0, 70.0, 0.0]])
def test_the_free_path_optimizer_refuses_a_blocked_start_as_the_footprint_does(pose):
    pose = np.array(pose)
    assert not footprint_depths_in(pose, FIELD, ROBOT).clear[0]
    with pytest.raises(InfeasiblePathError) as err:
        optimize_path(np.array([pose, [0.0, 0.0, 0.0]]), field=FIELD, robot=ROBOT)
    assert err.value.return_code in ("walls", "keep_out")


def test_zones_by_the_field_file_rule():
    near = FIELD.zone("near").polygon  # (0, 0), (-72, 72), (-72, -72): x <= 0 and |y| <= -x
    # Centre (-5, 8) is outside (|8| > 5), but the square footprint reaches (-14, -1), inside.
    pose = np.array([-5.0, 8.0, 0.0])
    assert over_zone(pose, near, ROBOT, "footprint")[0]
    assert not over_zone(pose, near, ROBOT, "center")[0]
    # 13 in out from the edge y = -x along its normal (1, 1)/sqrt 2, heading along that normal: the
    # footprint's near side is 13 - 9 = 4 in from the edge; grown by 5 in it is over it.
    normal = np.array([1.0, 1.0]) / math.sqrt(2.0)
    beside = np.array([*(np.array([-30.0, 30.0]) + 13.0 * normal), math.pi / 4])
    assert not over_zone(beside, near, ROBOT, "footprint")[0]
    assert polygon_depths_in(beside, near, ROBOT)[0] == pytest.approx(-4.0)
    assert over_zone(beside, near, ROBOT, "footprint", grow_in=5.0)[0]
    with pytest.raises(ParameterError, match="rule"):
        over_zone(pose, near, ROBOT, "corners")


def test_keep_out_circles_are_measured_against_the_rectangle():
    """A circle of radius 2 centred 5 in ahead and 6 in to the right of an 18 in square robot at
    heading 0 is inside the rectangle: it reaches 2 + (9 - 6) = 5 in past the nearest side."""
    pose = np.array([0.0, 0.0, 0.0])
    depths = footprint_depths_in(pose, FIELD, ROBOT, [KeepOutCircle(5.0, -6.0, 2.0)])
    assert depths.circles_in[0, 0] == pytest.approx(5.0)
    # Off the corner: the nearest point is the corner (9, 9); a circle at (12, 13), r = 5 reaches 0.
    depths = footprint_depths_in(pose, FIELD, ROBOT, [KeepOutCircle(12.0, 13.0, 5.0)])
    assert depths.circles_in[0, 0] == pytest.approx(0.0, abs=1e-12)


def test_rectangle_overlap_matches_sampling():
    zone = FIELD.zone("far").polygon
    base = RobotParams()
    robot = dataclasses.replace(
        base, footprint=dataclasses.replace(base.footprint, length_in=18.0, width_in=12.0)
    )
    rng = np.random.default_rng(2)
    centres = rng.uniform([20, -50], [90, 50], size=(300, 2))
    headings = rng.uniform(-np.pi, np.pi, size=300)
    got = over_zone(np.column_stack([centres, headings]), zone, robot, "footprint")
    u, w = np.meshgrid(np.linspace(-9, 9, 61), np.linspace(-6, 6, 41))
    local = np.stack([u.ravel(), w.ravel()], axis=1)
    for c, h, g in zip(centres, headings, got, strict=True):
        rot = np.array([[np.cos(h), -np.sin(h)], [np.sin(h), np.cos(h)]])
        sd = zone.signed_distance_in(c + local @ rot.T)
        if np.min(sd) < -0.2:
            assert g
        elif np.min(sd) > 0.2:
            assert not g
