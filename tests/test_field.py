"""Field file and polygon helpers: values from decode-field.md, brute-force geometry, precise errors."""

import dataclasses
import tomllib

import numpy as np
import pytest

from basebot_plan.errors import ParameterError, ProblemFileError
from basebot_plan.field import (
    DEFAULT_FIELD_PATH,
    ConvexPolygon,
    LaunchZone,
    field_from_mapping,
    load_field,
)
from basebot_plan.params import ShooterParams


def test_default_field_has_the_reference_values():
    field = load_field()
    assert (field.x_min_in, field.x_max_in, field.y_min_in, field.y_max_in) == (-72, 72, -72, 72)
    red, blue = field.goal("red"), field.goal("blue")
    assert red.tag_id == 24 and blue.tag_id == 20
    assert red.tag_position_in == (-58.3727, 55.6425, 29.5)
    assert blue.tag_position_in == (-58.3727, -55.6425, 29.5)
    assert red.aim_xy_in == (-62.9, 63.3) and blue.aim_xy_in == (-62.9, -63.3)
    assert red.lip_height_in == 38.75
    # The tuned launcher-relative height is the shooter's default, a different number from the lip.
    assert red.target_height_above_launcher_ft == ShooterParams().target_height_ft
    assert red.status["aim"] == "estimated" and red.status["tag"] == "confirmed"
    assert red.status["lip"] == "corroborated" and red.status["opening"] == "estimated"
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


def test_rectangle_overlap_matches_sampling():
    zone = load_field().zone("far").polygon
    rng = np.random.default_rng(2)
    centres = rng.uniform([20, -50], [90, 50], size=(300, 2))
    headings = rng.uniform(-np.pi, np.pi, size=300)
    got = zone.intersects_rectangles(centres, headings, 9.0, 6.0)
    u, w = np.meshgrid(np.linspace(-9, 9, 61), np.linspace(-6, 6, 41))
    local = np.stack([u.ravel(), w.ravel()], axis=1)
    for c, h, g in zip(centres, headings, got, strict=True):
        rot = np.array([[np.cos(h), -np.sin(h)], [np.sin(h), np.cos(h)]])
        sd = zone.signed_distance_in(c + local @ rot.T)
        if np.min(sd) < -0.2:
            assert g
        elif np.min(sd) > 0.2:
            assert not g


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
    (lambda: NEAR.intersects_rectangles([0.0, 0.0], 0.0, "9", 9.0), "half_length_in"),
    (lambda: NEAR.intersects_rectangles([0.0, 0.0], 0.0, 9.0, -1.0), "half_width_in"),
    (lambda: NEAR.intersects_rectangles([[0.0, 0.0], [1.0, 1.0]], [0.0, 1.0, 2.0], 9.0, 9.0), "heading_rad"),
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
