"""Field file and polygon helpers: values from decode-field.md, brute-force geometry, precise errors."""

import dataclasses
import math
import tomllib

import numpy as np
import pytest

from basebot_plan.errors import ParameterError, ProblemFileError
from basebot_plan.field import (
    DEFAULT_FIELD_PATH,
    AllianceZone,
    ConvexPolygon,
    KeepOutPolygon,
    LaunchZone,
    ScoringPoints,
    SpikeRow,
    StartPose,
    field_from_mapping,
    load_field,
)
from basebot_plan.footprint import polygon_depths_in
from basebot_plan.params import Footprint, RobotParams, ShooterParams


def test_default_field_has_the_reference_values():
    field = load_field()
    assert (field.x_min_in, field.x_max_in, field.y_min_in, field.y_max_in) == (-72, 72, -72, 72)
    red, blue = field.goal("red"), field.goal("blue")
    assert red.tag_id == 24 and blue.tag_id == 20
    assert red.tag_position_in == (-58.3727, 55.6425, 29.5)
    assert blue.tag_position_in == (-58.3727, -55.6425, 29.5)
    assert red.tag_size_in == 6.5 and blue.tag_size_in == 6.5
    assert red.tag_facing_deg == -54.05 and blue.tag_facing_deg == 54.05
    assert red.tag_facing_rad == pytest.approx(-54.05 * math.pi / 180)
    assert red.aim_xy_in == (-62.9, 63.3) and blue.aim_xy_in == (-62.9, -63.3)
    assert red.lip_height_in == 38.75
    # The tuned launcher-relative height is the shooter's default, a different number from the lip.
    assert red.target_height_above_launcher_ft == ShooterParams().target_height_ft
    assert red.status["aim"] == "estimated" and red.status["tag"] == "confirmed"
    assert red.status["lip"] == "corroborated" and red.status["opening"] == "estimated"
    # 144 in is nominal; the official page measures about 141 in between the walls.
    assert field.status == {"bounds": "corroborated", "artifact": "corroborated"}
    assert field.artifact_diameter_in == 5.0
    near, far = field.zone("near"), field.zone("far")
    assert near.polygon.area_in2 == pytest.approx(0.5 * 144 * 72)  # base 144 (x = -72), height 72
    assert far.polygon.area_in2 == pytest.approx(0.5 * 48 * 24)  # base 48 (x = 72), height 24
    # Blue's footprint is red's mirrored in y.
    mirrored = {(x, -y) for x, y in red.footprint.vertices_in}
    assert set(blue.footprint.vertices_in) == mirrored


def test_polygon_contains_and_signed_distance_match_brute_force():
    poly = load_field().goal("red").footprint
    rng = np.random.default_rng(1)
    pts = rng.uniform(-90, -30, size=(400, 2)) + np.array([0.0, 110.0])
    # Dense boundary samples: the nearest boundary point, to 0.01 in.
    v = poly.vertices
    t = np.linspace(0.0, 1.0, 4001)[:, None]
    boundary = np.concatenate([v[i] + t * (v[(i + 1) % len(v)] - v[i]) for i in range(len(v))])
    dist = np.min(np.linalg.norm(pts[:, None, :] - boundary[None], axis=-1), axis=1)
    # Inside test by the cross-product sign along every CCW edge.
    edges = np.roll(v, -1, axis=0) - v
    rel = pts[:, None, :] - v[None]
    inside = np.all(edges[None, :, 0] * rel[..., 1] - edges[None, :, 1] * rel[..., 0] >= 0, axis=1)
    assert np.array_equal(poly.contains(pts), inside)
    np.testing.assert_allclose(poly.signed_distance_in(pts), np.where(inside, -dist, dist), atol=0.01)


def _data():
    return tomllib.loads(DEFAULT_FIELD_PATH.read_text())


@pytest.mark.parametrize(
    ("edit", "key_path"),
    [
        (lambda d: d["bounds"].update(x_max_inch=3.0), "bounds.x_max_inch"),
        (lambda d: d["goals"]["red"]["lip"].update(height_in="tall"), "goals.red.lip.height_in"),
        (lambda d: d["goals"]["blue"]["tag"].update(id=20.5), "goals.blue.tag.id"),
        (lambda d: d["goals"]["red"]["aim"].pop("x_in"), "goals.red.aim.x_in"),
        (lambda d: d["goals"]["red"]["aim"].update(status="guessed"), "goals.red.aim.status"),
        (
            lambda d: d["launch_zones"]["near"].update(vertices_in=[[0, 0], [-72, -72], [-72, 72]]),
            "launch_zones.near.vertices_in",
        ),  # clockwise
        (
            lambda d: d["launch_zones"]["far"].update(vertices_in=[[48, 0], [72, -24], [60, 0], [72, 24]]),
            "launch_zones.far.vertices_in",
        ),  # not convex
        (
            lambda d: d["launch_zones"]["far"].update(vertices_in=[[0, 0], [1, 1], [2, 2]]),
            "launch_zones.far.vertices_in",
        ),  # collinear
        (
            lambda d: d["launch_zones"]["far"].update(vertices_in=[[0, 0], [1, 1]]),
            "launch_zones.far.vertices_in",
        ),
        (lambda d: d["bounds"].update(x_max_in=-80.0), "bounds.x_max_in"),
        (lambda d: d.update(goal={}), "goal"),
        # the tag's new keys
        (lambda d: d["goals"]["red"]["tag"].update(size="6.5"), "goals.red.tag.size"),
        (lambda d: d["goals"]["red"]["tag"].pop("size_in"), "goals.red.tag.size_in"),
        (lambda d: d["goals"]["red"]["tag"].update(size_in=0.0), "goals.red.tag.size_in"),
        (lambda d: d["goals"]["blue"]["tag"].update(facing_deg="in"), "goals.blue.tag.facing_deg"),
        (lambda d: d["goals"]["blue"]["tag"].update(facing_deg=400.0), "goals.blue.tag.facing_deg"),
        # artifact
        (lambda d: d["artifact"].update(mass_kg=0.076), "artifact.mass_kg"),
        (lambda d: d["artifact"].pop("diameter_in"), "artifact.diameter_in"),
        (lambda d: d["artifact"].update(status="sure"), "artifact.status"),
        (lambda d: d["artifact"].update(diameter_in=-5.0), "artifact.diameter_in"),
        (lambda d: d.pop("artifact"), "artifact"),
        # points
        (lambda d: d["points"].update(park=5), "points.park"),
        (lambda d: d["points"].pop("leave"), "points.leave"),
        (lambda d: d["points"].update(status="official"), "points.status"),
        (lambda d: d["points"].update(pattern=2.5), "points.pattern"),
        (lambda d: d["points"].update(base_full=-10), "points.base_full"),
        (lambda d: d["points"].update(overflow=True), "points.overflow"),
        (lambda d: d.pop("points"), "points"),
        # spike rows
        (lambda d: d["spike_rows"].update(green={}), "spike_rows.green"),
        (lambda d: d["spike_rows"].pop("blue"), "spike_rows.blue"),
        (lambda d: d["spike_rows"].update(red={}), "spike_rows.red"),
        (lambda d: d["spike_rows"]["red"]["middle"].update(y_in=48.0), "spike_rows.red.middle.y_in"),
        (lambda d: d["spike_rows"]["red"]["middle"].pop("x_in"), "spike_rows.red.middle.x_in"),
        (lambda d: d["spike_rows"]["red"]["middle"].pop("status"), "spike_rows.red.middle.status"),
        (lambda d: d["spike_rows"]["blue"]["goal_side"].update(status=3), "spike_rows.blue.goal_side.status"),
        (lambda d: d["spike_rows"]["red"]["middle"].update(x_in="12"), "spike_rows.red.middle.x_in"),
        (
            lambda d: d["spike_rows"]["red"]["middle"].update(ball_y_in=[53.1, 48.0]),
            "spike_rows.red.middle.ball_y_in",
        ),
        (
            lambda d: d["spike_rows"]["red"]["middle"].update(ball_y_in=[53.1, "48", 42.9]),
            "spike_rows.red.middle.ball_y_in",
        ),
        (
            lambda d: d["spike_rows"]["red"]["middle"].update(ball_y_in=[53.1, 50.0, 42.9]),
            "spike_rows.red.middle.ball_y_in",
        ),  # two balls 3.1 in apart overlap
        (
            lambda d: d["spike_rows"]["red"]["middle"].update(ball_y_in=[80.0, 48.0, 42.9]),
            "spike_rows.red.middle.ball_y_in",
        ),  # beyond the wall
        (lambda d: d["spike_rows"]["red"]["middle"].update(x_in=-75.0), "spike_rows.red.middle.x_in"),
        (lambda d: d["spike_rows"]["red"].update(middle=3), "spike_rows.red.middle"),
        # bases and loading zones
        (lambda d: d["bases"]["red"].update(centre_in=[38.6, -33.4]), "bases.red.centre_in"),
        (lambda d: d["bases"]["red"].pop("vertices_in"), "bases.red.vertices_in"),
        (lambda d: d["bases"].pop("red"), "bases.red"),
        (lambda d: d["bases"]["blue"].update(status="measured"), "bases.blue.status"),
        (lambda d: d["bases"]["blue"].update(vertices_in="square"), "bases.blue.vertices_in"),
        (
            lambda d: d["bases"]["red"].update(
                vertices_in=[[29.6, -42.4], [47.6, -42.4], [38.6, -33.4], [47.6, -24.4]]
            ),
            "bases.red.vertices_in",
        ),  # not convex
        (
            lambda d: d["bases"]["red"].update(
                vertices_in=[[29.6, -42.4], [29.6, -24.4], [47.6, -24.4], [47.6, -42.4]]
            ),
            "bases.red.vertices_in",
        ),  # clockwise
        (lambda d: d["loading_zones"]["red"].update(name="red"), "loading_zones.red.name"),
        (lambda d: d["loading_zones"]["blue"].pop("status"), "loading_zones.blue.status"),
        (lambda d: d["loading_zones"]["blue"].update(status="Estimated"), "loading_zones.blue.status"),
        (
            lambda d: d["loading_zones"]["blue"].update(vertices_in=[[49, 49], [72, 49], [72, "72"]]),
            "loading_zones.blue.vertices_in",
        ),
        (
            lambda d: d["loading_zones"]["red"].update(
                vertices_in=[[49, -75], [72, -75], [72, -49], [49, -49]]
            ),
            "loading_zones.red.vertices_in",
        ),  # through the wall
        (lambda d: d.pop("loading_zones"), "loading_zones"),
        # start poses
        (
            lambda d: d["start_poses"]["red"]["goal_side"].update(heading_rad=2.18),
            "start_poses.red.goal_side.heading_rad",
        ),
        (
            lambda d: d["start_poses"]["red"]["goal_side"].pop("heading_deg"),
            "start_poses.red.goal_side.heading_deg",
        ),
        (
            lambda d: d["start_poses"]["red"]["goal_side"].update(status=""),
            "start_poses.red.goal_side.status",
        ),
        (
            lambda d: d["start_poses"]["blue"]["audience_side"].update(x_in=[63.0]),
            "start_poses.blue.audience_side.x_in",
        ),
        (
            lambda d: d["start_poses"]["blue"]["audience_side"].update(heading_deg=3600.0),
            "start_poses.blue.audience_side.heading_deg",
        ),
        (
            lambda d: d["start_poses"]["blue"]["audience_side"].update(y_in=-508.0),
            "start_poses.blue.audience_side.y_in",
        ),
        (lambda d: d["start_poses"].update(blue={}), "start_poses.blue"),
        (lambda d: d["start_poses"].update(purple={}), "start_poses.purple"),
    ],
)
def test_bad_field_content_names_the_key(edit, key_path):
    data = _data()
    edit(data)
    with pytest.raises(ProblemFileError) as info:
        field_from_mapping(data, source="f.toml")
    assert info.value.key_path == key_path
    assert "f.toml" in str(info.value)


def test_bad_files(tmp_path):
    with pytest.raises(ProblemFileError, match="cannot read"):
        load_field(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("name = \n")
    with pytest.raises(ProblemFileError) as info:
        load_field(bad)
    assert info.value.line == 1


def test_polygon_from_points_accepts_either_orientation():
    cw = [[0, 0], [0, 1], [1, 0]]
    assert ConvexPolygon.from_points(cw).area_in2 == pytest.approx(0.5)
    with pytest.raises(ParameterError):
        ConvexPolygon(((0.0, 0.0), (0.0, 1.0), (1.0, 0.0)))


# --- bad arguments (issue 11) ---------------------------------------------------------------------------

FIELD = load_field()
NEAR = FIELD.zone("near").polygon

BAD_CALLS = [
    # before: ValueError from numpy, TypeError (unhashable), OverflowError, or a NaN answer
    (lambda: ConvexPolygon("abc"), "ConvexPolygon.vertices_in"),
    (lambda: ConvexPolygon(((0, 0), (1,), (0, 1))), "ConvexPolygon.vertices_in"),
    (lambda: ConvexPolygon.from_points([[0, 0], [1e308, 0], [0, 1e308]]), "points"),
    (lambda: ConvexPolygon(((0, 0), (1e308, 0), (0, 1e308))), "ConvexPolygon.vertices_in"),
    (lambda: FIELD.goal(["red"]), "alliance"),
    (lambda: FIELD.goal(np.array([])), "alliance"),
    (lambda: FIELD.zone(np.array([])), "zone"),
    (lambda: NEAR.contains([0.0, 0.0], tol_in="x"), "tol_in"),
    (lambda: NEAR.contains([1e308, 0.0]), "points_in"),
    (lambda: NEAR.signed_distance_in([1e308, 1e308]), "points_in"),
    (lambda: NEAR.closest_boundary_point_in([1e308, 1e308]), "points_in"),
    (lambda: LaunchZone("x", "poly", "estimated"), "LaunchZone.polygon"),
    (lambda: LaunchZone("x", NEAR, "sure"), "LaunchZone.status"),
    (lambda: LaunchZone(3, NEAR, "estimated"), "LaunchZone.name"),
    (lambda: dataclasses.replace(FIELD.goal("red"), alliance="green"), "Goal.alliance"),
    (lambda: dataclasses.replace(FIELD.goal("red"), aim_xy_in="here"), "Goal.aim_xy_in"),
    (lambda: dataclasses.replace(FIELD.goal("red"), footprint=None), "Goal.footprint"),
    (lambda: dataclasses.replace(FIELD, goals={"red": "goal"}), "Field.goals['red']"),
    (lambda: dataclasses.replace(FIELD, launch_zones=None), "Field.launch_zones"),
    (lambda: dataclasses.replace(FIELD, launch_zones=["near"]), "Field.launch_zones[0]"),
    (lambda: dataclasses.replace(FIELD, x_min_in=100.0), "Field walls"),
]


@pytest.mark.parametrize(("call", "name"), BAD_CALLS)
def test_bad_arguments_name_the_argument(call, name):
    with pytest.raises(ParameterError) as info:
        call()
    assert str(info.value).startswith(f"{name} ")


def test_launch_zones_may_be_any_iterable():
    field = dataclasses.replace(FIELD, launch_zones=[z for z in FIELD.launch_zones])
    assert field.launch_zones == FIELD.launch_zones


def test_a_vertex_beyond_the_bound_in_a_field_file_names_the_key():
    data = _data()
    data["launch_zones"]["near"]["vertices_in"][0] = [1e308, 0.0]
    with pytest.raises(ProblemFileError) as info:  # before: OverflowError
        field_from_mapping(data, source="f.toml")
    assert info.value.key_path == "launch_zones.near.vertices_in"


# --- spike rows, bases, loading zones, start poses, points (issue 8) -----------------------------------
# Every value below is typed from decode-field.md, not copied from the field file.

SPIKE_X_IN = {"goal_side": -12.0, "middle": 12.0, "audience_side": 36.0}
SPIKE_ABS_Y_IN = (53.1, 48.0, 42.9)
START_POSES = {  # (x_in, y_in, heading_deg); goal side moved off the goal's base (see the field file)
    ("goal_side", "red"): (-52.5, 50.3, 125.0),
    ("goal_side", "blue"): (-52.5, -50.3, 235.0),
    ("audience_side", "red"): (63.0, 16.0, 180.0),
    ("audience_side", "blue"): (63.0, -16.0, 180.0),
}
ROBOT = Footprint()  # 18 x 18 in


def test_spike_rows_are_the_facts():
    rows = {(row.name, row.alliance): row for row in FIELD.spike_rows}
    assert set(rows) == {(n, a) for n in SPIKE_X_IN for a in ("red", "blue")}
    for (name, alliance), row in rows.items():
        sign = 1.0 if alliance == "red" else -1.0  # red rows at y > 0, blue at y < 0
        expected = tuple((SPIKE_X_IN[name], sign * y) for y in SPIKE_ABS_Y_IN)
        np.testing.assert_allclose(row.ball_positions_in, expected)
        assert row.ball_positions.shape == (3, 2)
        assert row.ball_diameter_in == 5.0 and row.status == "corroborated"
        assert row.x_in == SPIKE_X_IN[name]
        lo, hi = sorted((sign * (42.9 - 2.5), sign * (53.1 + 2.5)))  # ball edges
        assert row.y_range_in == pytest.approx((lo, hi))
        np.testing.assert_allclose(row.centre_in, [SPIKE_X_IN[name], sign * 48.0])
        assert FIELD.spike_row(name, alliance) is row
    # Three touching balls: neighbours about one diameter apart.
    np.testing.assert_allclose(np.diff(SPIKE_ABS_Y_IN), -5.1)


def test_bases_and_loading_zones_are_the_facts():
    for alliance, centre in (("red", (38.6, -33.4)), ("blue", (38.6, 33.4))):
        base = FIELD.base(alliance)
        np.testing.assert_allclose(base.centroid_in, centre)
        assert base.area_in2 == pytest.approx(18.0 * 18.0)
        np.testing.assert_allclose(np.ptp(base.vertices, axis=0), [18.0, 18.0])
        assert FIELD.bases[alliance].status == "corroborated"
    red_lz = FIELD.loading_zone("red")
    np.testing.assert_allclose(red_lz.vertices.min(axis=0), [49.0, -72.0])
    np.testing.assert_allclose(red_lz.vertices.max(axis=0), [72.0, -49.0])
    assert red_lz.area_in2 == pytest.approx(23.0 * 23.0)
    assert FIELD.loading_zones["red"].status == "estimated"
    assert FIELD.loading_zones["blue"].status == "estimated"
    # Bases are not keep-outs: only the goals are.
    assert [k.name for k in FIELD.keep_outs] == ["red_goal", "blue_goal"]
    for k in FIELD.keep_outs:
        assert isinstance(k, KeepOutPolygon)
        assert k.polygon == FIELD.goal(k.name.removesuffix("_goal")).footprint
    # They unpack as (name, polygon) pairs.
    assert [name for name, _ in FIELD.keep_outs] == ["red_goal", "blue_goal"]


def test_start_poses_are_the_facts():
    assert {(p.name, p.alliance) for p in FIELD.start_poses} == set(START_POSES)
    for (name, alliance), (x, y, heading_deg) in START_POSES.items():
        pose = FIELD.start_pose(name, alliance)
        assert pose.shape == (3,)
        np.testing.assert_allclose(pose, [x, y, heading_deg * math.pi / 180])
    for p in FIELD.start_poses:
        assert p.status == "estimated"
    # The goal-side poses face their own goal's aim point (the aim bears about 129 deg from red's).
    for alliance in ("red", "blue"):
        pose = FIELD.start_pose("goal_side", alliance)
        aim = FIELD.goal(alliance).aim
        bearing = math.atan2(aim[1] - pose[1], aim[0] - pose[0])
        assert abs(math.remainder(bearing - pose[2], 2 * math.pi)) < math.radians(5)
    assert math.degrees(math.atan2(63.3 - 50.3, -62.9 + 52.5)) == pytest.approx(128.7, abs=0.1)
    # The moved pose is less than 1 in from the decode-field.md example (-52.9, 50.8).
    assert math.hypot(-52.5 + 52.9, 50.3 - 50.8) < 1.0


def _rectangle_samples(pose, footprint: Footprint, n: int = 81) -> np.ndarray:
    """Points (n*n, 2) covering the rotated rectangle, its edges included."""
    u, w = np.meshgrid(
        np.linspace(-footprint.length_in / 2, footprint.length_in / 2, n),
        np.linspace(-footprint.width_in / 2, footprint.width_in / 2, n),
    )
    c, s = math.cos(pose[2]), math.sin(pose[2])
    local = np.stack([u.ravel(), w.ravel()], axis=1)
    return pose[:2] + local @ np.array([[c, -s], [s, c]]).T


def _distance_to_polygon(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Brute force: 0 inside (cross products along the CCW edges), else the distance to the edges."""
    a, b = vertices, np.roll(vertices, -1, axis=0)
    ab, ap = b - a, points[:, None, :] - a[None]
    inside = np.all(ab[None, :, 0] * ap[..., 1] - ab[None, :, 1] * ap[..., 0] >= 0.0, axis=1)
    t = np.clip(np.einsum("nij,ij->ni", ap, ab) / np.einsum("ij,ij->i", ab, ab), 0.0, 1.0)
    nearest = a[None] + t[..., None] * ab[None]
    dist = np.min(np.linalg.norm(points[:, None, :] - nearest, axis=-1), axis=1)
    return np.where(inside, 0.0, dist)


@pytest.mark.parametrize(("name", "alliance"), sorted(START_POSES))
def test_start_pose_footprints_are_inside_the_walls_and_off_the_goals(name, alliance):
    pose = FIELD.start_pose(name, alliance)
    samples = _rectangle_samples(pose, ROBOT)
    # Inside the walls (the audience-side poses have their back against the wall: touching is inside).
    assert np.all(np.abs(samples) <= 72.0 + 1e-9)
    for keep_out in FIELD.keep_outs:
        assert polygon_depths_in(pose, keep_out.polygon, RobotParams())[0] < 0.0  # the library
        clearance = _distance_to_polygon(samples, keep_out.polygon.vertices).min()  # independent
        assert clearance >= 0.5 - 1e-6, (keep_out.name, clearance)


def test_the_example_goal_side_pose_touched_the_goal():
    # Why the goal-side poses moved: decode-field.md's (-52.9, 50.8) at 125 deg overlaps the red goal's base.
    pose = np.array([-52.9, 50.8, math.radians(125.0)])
    red_goal = FIELD.goal("red").footprint
    assert polygon_depths_in(pose, red_goal, RobotParams())[0] >= 0.0  # touching
    assert _distance_to_polygon(_rectangle_samples(pose, ROBOT), red_goal.vertices).min() == 0.0


def test_alliances_mirror_in_y():
    for row in FIELD.spike_rows:
        other = FIELD.spike_row(row.name, "blue" if row.alliance == "red" else "red")
        np.testing.assert_allclose(other.ball_positions, row.ball_positions * [1.0, -1.0])
    for zones in (FIELD.bases, FIELD.loading_zones):
        red = {(x, -y) for x, y in zones["red"].polygon.vertices_in}
        assert set(zones["blue"].polygon.vertices_in) == red
    for name in ("goal_side", "audience_side"):
        red, blue = FIELD.start_pose(name, "red"), FIELD.start_pose(name, "blue")
        np.testing.assert_allclose(blue[:2], red[:2] * [1.0, -1.0])
        assert math.remainder(blue[2] + red[2], 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
    red, blue = FIELD.goal("red"), FIELD.goal("blue")
    assert blue.tag_facing_rad == pytest.approx(-red.tag_facing_rad)


def test_tags_face_out_of_their_goals_face():
    # The tags' facing (confirmed) agrees with the footprint's slanted face (estimated) to within 1 deg.
    for alliance in ("red", "blue"):
        goal = FIELD.goal(alliance)
        v = goal.footprint.vertices
        edges = np.roll(v, -1, axis=0) - v
        slanted = edges[np.all(np.abs(edges) > 1.0, axis=1)][0]
        outward = math.atan2(-slanted[0], slanted[1])  # CCW polygon: the outward normal is (dy, -dx)
        assert abs(math.remainder(outward - goal.tag_facing_rad, 2 * math.pi)) < math.radians(1.0)


def test_points_are_the_facts():
    assert FIELD.points == ScoringPoints(
        leave=3, classified=3, overflow=1, pattern=2, base_partial=5, base_full=10, status="corroborated"
    )


@pytest.mark.parametrize(
    ("call", "names"),
    [
        (lambda: FIELD.spike_row("middel", "red"), ["goal_side", "middle", "audience_side"]),
        (lambda: FIELD.spike_row(3, "blue"), ["goal_side", "middle", "audience_side"]),
        (lambda: FIELD.spike_row("middle", "green"), ["blue", "red"]),
        (lambda: FIELD.start_pose("wall", "red"), ["goal_side", "audience_side"]),
        (lambda: FIELD.start_pose("goal_side", None), ["blue", "red"]),
        (lambda: FIELD.base("purple"), ["blue", "red"]),
        (lambda: FIELD.loading_zone(["red"]), ["blue", "red"]),
    ],
)
def test_lookups_by_a_bad_name_list_the_names(call, names):
    with pytest.raises(ParameterError) as info:
        call()
    assert str(names) in str(info.value)


def test_wall_clearance_is_a_robot_parameter():
    assert Footprint().wall_clearance_in == 0.0
    assert Footprint(wall_clearance_in=1.5).wall_clearance_in == 1.5
    with pytest.raises(ParameterError, match="Footprint.wall_clearance_in"):
        Footprint(wall_clearance_in=-0.1)


ROW = FIELD.spike_row("middle", "red")

NEW_BAD_CALLS = [
    (
        lambda: SpikeRow("m", "red", ((12, 53.1), (12, 48.0)), 5.0, "corroborated"),
        "SpikeRow.ball_positions_in",
    ),
    (
        lambda: SpikeRow("m", "red", ((12, 53.1), (13, 48.0), (12, 42.9)), 5.0, "corroborated"),
        "SpikeRow.ball_positions_in",
    ),
    (
        lambda: SpikeRow("m", "red", ((12, 53.1), (12, 50.0), (12, 42.9)), 5.0, "corroborated"),
        "SpikeRow.ball_positions_in",
    ),
    (lambda: dataclasses.replace(ROW, alliance="green"), "SpikeRow.alliance"),
    (lambda: dataclasses.replace(ROW, ball_diameter_in=0.0), "SpikeRow.ball_diameter_in"),
    (lambda: dataclasses.replace(ROW, status="likely"), "SpikeRow.status"),
    (lambda: dataclasses.replace(ROW, name=None), "SpikeRow.name"),
    (lambda: StartPose("p", "red", (0.0, 0.0), "estimated"), "StartPose.pose_field"),
    (lambda: StartPose("p", "red", (0.0, 0.0, float("nan")), "estimated"), "StartPose.pose_field"),
    (lambda: StartPose("p", "blu", (0.0, 0.0, 0.0), "estimated"), "StartPose.alliance"),
    (lambda: AllianceZone("red", "square", "estimated"), "AllianceZone.polygon"),
    (lambda: AllianceZone("red", NEAR, "?"), "AllianceZone.status"),
    (lambda: dataclasses.replace(FIELD.points, leave=-3), "ScoringPoints.leave"),
    (lambda: dataclasses.replace(FIELD.points, pattern=2.0), "ScoringPoints.pattern"),
    (lambda: dataclasses.replace(FIELD.goal("red"), tag_size_in=-6.5), "Goal.tag_size_in"),
    (lambda: dataclasses.replace(FIELD.goal("red"), tag_facing_deg=float("inf")), "Goal.tag_facing_deg"),
    (lambda: dataclasses.replace(FIELD.goal("red"), status={}), "Goal.status"),
    (lambda: dataclasses.replace(FIELD, spike_rows=FIELD.spike_rows + (ROW,)), "Field.spike_rows[6]:"),
    (lambda: dataclasses.replace(FIELD, spike_rows=["middle"]), "Field.spike_rows[0]"),
    (lambda: dataclasses.replace(FIELD, start_poses=None), "Field.start_poses"),
    (lambda: dataclasses.replace(FIELD, bases={"red": FIELD.bases["blue"]}), "Field.bases['red']"),
    (lambda: dataclasses.replace(FIELD, loading_zones={"red": NEAR}), "Field.loading_zones['red']"),
    (lambda: dataclasses.replace(FIELD, points=None), "Field.points"),
    (lambda: dataclasses.replace(FIELD, artifact_diameter_in=4.0), "Field.spike_rows[0].ball_diameter_in"),
]


@pytest.mark.parametrize(("call", "name"), NEW_BAD_CALLS)
def test_new_types_reject_bad_arguments_naming_them(call, name):
    with pytest.raises(ParameterError) as info:
        call()
    assert str(info.value).startswith(f"{name} ")


def test_a_polygon_computes_its_geometry_once_read_only_and_outside_eq_and_hash():
    square = ConvexPolygon(((0.0, 0.0), (4.0, 0.0), (4.0, 3.0), (0.0, 3.0)))
    normals, offsets = square.halfplanes
    assert square.halfplanes[0] is normals and square.vertices is square.vertices  # not recomputed
    np.testing.assert_allclose(normals, [[0.0, -1.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]], atol=1e-15)
    np.testing.assert_allclose(offsets, [0.0, 4.0, 3.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(square.centroid_in, [2.0, 1.5])
    for array in (normals, offsets, square.vertices, square.centroid_in):
        with pytest.raises(ValueError):
            array[0] = 1.0
    same = ConvexPolygon(square.vertices_in)
    assert same == square and hash(same) == hash(square)
    assert [f.name for f in dataclasses.fields(square)] == ["vertices_in"]


def test_closest_boundary_points_match_a_dense_walk_along_the_edges():
    polygon = load_field().goal("red").footprint
    v = polygon.vertices
    t = np.linspace(0.0, 1.0, 20001)[:, None, None]
    boundary = (v + t * (np.roll(v, -1, axis=0) - v)).reshape(-1, 2)  # every edge, finely
    rng = np.random.default_rng(5)
    points = rng.uniform(-80.0, 0.0, (40, 2))
    nearest = polygon.closest_boundary_point_in(points)
    for p, q in zip(points, nearest, strict=True):
        assert np.hypot(*(p - q)) == pytest.approx(np.min(np.hypot(*(boundary - p).T)), abs=2e-3)
    assert polygon.closest_boundary_point_in(points.reshape(4, 10, 2)).shape == (4, 10, 2)
    np.testing.assert_array_equal(polygon.closest_boundary_point_in(points[0]), nearest[0])
