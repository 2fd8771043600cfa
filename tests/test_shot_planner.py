"""The shot-pose NLP (basebot_plan.shots.planner).

Oracles: a brute-force 0.5 in grid on an independently written objective, the closed-form minimum-speed
distance, and :func:`~basebot_plan.shots.feasibility.shot_feasibility` for every returned pose.
"""

import dataclasses
import math

import numpy as np
import pytest

from basebot_plan.errors import InfeasibleShotError, ParameterError, SolverError
from basebot_plan.field import LaunchZone, load_field
from basebot_plan.motion.spinup import flywheel_spinup
from basebot_plan.params import RobotParams, ShooterParams
from basebot_plan.robot.ballistics import min_speed_distance_ft
from basebot_plan.shots.feasibility import shot_feasibility
from basebot_plan.shots.planner import ShotPlanner, plan_shot, plan_shot_sequence
from basebot_plan.shots.shot_nlp import ShotWeights, travel_time_s

FIELD = load_field()
RED = FIELD.goal("red")
ROBOT = RobotParams()
T = math.tan(math.radians(48.0))
Y = 3.875


# --- optimiser against a brute-force grid -------------------------------------------------------


def _grid_objective(xy, start, goal, weights, current_ticks, zone, zone_rule, circles, margin, slack=0.0):
    """The documented objective and constraints, written out again in numpy, on points (N, 2)."""
    lim = ROBOT.limits
    v, k = 50.0, 0.5 * (1 / 50.0 + 1 / 30.0)

    def profile(dd):
        return np.where(dd <= k * v * v, 2 * np.sqrt(k * dd), dd / v + k * v)

    travel = profile(np.sqrt(np.sum((xy - start) ** 2, axis=1) + 0.25**2)) - profile(0.25)
    assert lim.max_wheel_speed_in_per_s == v
    off = goal.aim - xy
    d = np.hypot(off[:, 0], off[:, 1]) / 12.0
    m = d * T - Y
    with np.errstate(invalid="ignore", divide="ignore"):
        ticks = (
            120.0
            * 1.2
            * 35.0
            / (60 * math.pi * 0.315)
            * np.sqrt(32.2 * d * d / (2 * math.cos(math.radians(48)) ** 2 * m))
        )
    miss2 = (weights.range_error_in * (2 * Y / d - T)) ** 2 + (2 * weights.speed_error_fraction * m * 12) ** 2
    spin = (np.sqrt((ticks - current_ticks) ** 2 + 1.0) - 1.0) / 3000.0
    j = weights.travel_time_per_s * travel + weights.miss_per_in2 * miss2 + weights.spin_up_per_s * spin
    h = np.arctan2(off[:, 1], off[:, 0])
    ex = 9 * np.abs(np.cos(h)) + 9 * np.abs(np.sin(h))
    ok = (m >= margin - slack) & (ticks <= 2660.0 + slack)
    ok &= (np.abs(xy[:, 0]) + ex <= 72 + slack) & (np.abs(xy[:, 1]) + ex <= 72 + slack)
    if zone is not None:
        sd = zone.polygon.signed_distance_in(xy)
        ok &= sd <= (0.0 if zone_rule == "center" else 9.0) + slack
    for cx, cy, r in circles:
        ok &= np.hypot(xy[:, 0] - cx, xy[:, 1] - cy) >= r + math.hypot(9, 9) - slack
    for g in FIELD.goals.values():
        ok &= g.footprint.signed_distance_in(xy) >= math.hypot(9, 9) - slack
    return np.where(ok, j, np.inf)


CASES = [
    # start pose, zone name (None = anywhere), zone rule, keep-out circles, current ticks, weights
    ([0.0, 0.0, 0.0], "near", "center", [], 0.0, ShotWeights()),
    ([60.0, 30.0, math.pi], "far", "center", [], 1500.0, ShotWeights()),
    ([-30.0, -50.0, 1.0], "near", "center", [(-38.0, -30.0, 9.0)], 1800.0, ShotWeights()),
    ([10.0, 40.0, 0.0], "near", "footprint", [], 0.0, ShotWeights(miss_per_in2=0.2)),
    (
        [20.0, -20.0, 0.0],
        "near",
        "center",
        [(-8.0, -8.0, 6.0), (-30.0, 0.0, 5.0)],
        0.0,
        ShotWeights(spin_up_per_s=2.0),
    ),
    ([-10.0, 60.0, 0.0], None, "center", [], 0.0, ShotWeights()),
]


@pytest.mark.parametrize(("start", "zone_name", "rule", "circles", "ticks0", "weights"), CASES)
def test_optimiser_agrees_with_brute_force_grid(start, zone_name, rule, circles, ticks0, weights):
    zones = () if zone_name is None else (FIELD.zone(zone_name),)
    planner = ShotPlanner(FIELD, ROBOT, RED, zone_rule=rule, zones=zones)
    plan = planner.plan(np.array(start), current_ticks_per_s=ticks0, weights=weights, keep_out=circles)
    g = np.arange(-72.0, 72.0 + 1e-9, 0.5)
    gx, gy = np.meshgrid(g, g)
    xy = np.stack([gx.ravel(), gy.ravel()], axis=1)
    zone = None if zone_name is None else FIELD.zone(zone_name)
    j = _grid_objective(xy, np.array(start[:2]), RED, weights, ticks0, zone, rule, circles, 0.25)
    best = int(np.argmin(j))
    j_opt = _grid_objective(
        plan.pose_field[None, :2],
        np.array(start[:2]),
        RED,
        weights,
        ticks0,
        zone,
        rule,
        circles,
        0.25,
        slack=1e-5,
    )[0]
    assert plan.objective == pytest.approx(j_opt, abs=1e-9)  # the NLP's objective is the documented one
    assert j_opt <= j[best] + 1e-9  # at least as good as every grid point
    assert j[best] - j_opt <= 0.02  # and the grid, 0.5 in away, is close
    # within the grid's resolution: the best grid point is at most two 0.5 in steps away (one step plus
    # the feasible grid points' gap from a boundary the optimum lies on; measured 0.01 .. 0.75 in)
    assert np.linalg.norm(plan.pose_field[:2] - xy[best]) <= 2 * 0.5
    check = shot_feasibility(plan.pose_field, zone_rule=rule, zones=zones, keep_out=circles)
    assert check.feasible, check.failures


def test_sqp_and_ipopt_agree():
    a = ShotPlanner(solver="sqpmethod").plan(np.array([-50.0, 10.0, 0.0]), keep_out=[(-30, 0, 8)])
    b = ShotPlanner(solver="ipopt").plan(np.array([-50.0, 10.0, 0.0]), keep_out=[(-30, 0, 8)])
    np.testing.assert_allclose(a.pose_field, b.pose_field, atol=1e-4)


def test_sensitivity_only_without_zone_gives_the_min_speed_distance():
    w = ShotWeights(travel_time_per_s=0.0, spin_up_per_s=0.0, miss_per_in2=1.0, speed_error_fraction=0.0)
    plan = plan_shot(np.array([0.0, 0.0, 0.0]), weights=w, zones=())
    assert plan.distance_ft == pytest.approx(min_speed_distance_ft(), abs=1e-4)
    assert plan.distance_ft == pytest.approx(2 * Y / T, abs=1e-4)


def test_plan_reports_the_ticks_margin_and_miss_of_its_distance():
    # the NLP's casadi terms at the solution against eq. 9, 10, 13-15 and the miss formula by hand
    plan = plan_shot(np.array([0.0, 0.0, 0.0]))
    d = plan.distance_ft
    k = 120.0 * 1.2 * 35.0 / (60.0 * math.pi * 0.315)
    ticks = k * math.sqrt(32.2 * d * d / (2.0 * math.cos(math.radians(48.0)) ** 2 * (d * T - Y)))
    assert plan.ticks_per_s == pytest.approx(ticks, rel=1e-12)
    assert plan.margin_ft == pytest.approx(d * T - Y, rel=1e-12)
    miss = math.hypot(2.0 * (2.0 * Y / d - T), 2.0 * 0.02 * (d * T - Y) * 12.0)
    assert plan.miss_in == pytest.approx(miss, rel=1e-12)


def test_infeasible_raises_with_reason():
    blocked = [(-36.0, 0.0, 60.0), (60.0, 0.0, 40.0)]
    with pytest.raises(InfeasibleShotError) as info:
        plan_shot(np.array([0.0, -60.0, 0.0]), keep_out=blocked)
    assert info.value.reason == "outside_launch_zone"
    far_only = (FIELD.zone("far"),)
    weak = RobotParams(shooter=ShooterParams(max_flywheel_ticks_per_s=1950.0))
    with pytest.raises(InfeasibleShotError) as info:
        plan_shot(np.array([60.0, 0.0, 0.0]), robot=weak, zones=far_only)
    assert info.value.reason == "flywheel_above_max"


def test_plan_shot_rejects_conflicting_arguments():
    planner = ShotPlanner()
    with pytest.raises(ParameterError):
        plan_shot(np.zeros(3), planner=planner, goal=RED)
    with pytest.raises(ParameterError):
        planner.plan(np.zeros(3), keep_out=[(0, 0, 1)] * 5)


def test_sequence_chains_cycles():
    planner = ShotPlanner()
    intakes = [np.array([-12.0, -48.0, -1.57]), np.array([12.0, -48.0, -1.57])]
    seq = plan_shot_sequence(np.array([-52.9, 50.8, math.radians(235)]), intakes, planner=planner)
    assert len(seq.plans) == 3
    for plan, start in zip(seq.plans[1:], intakes, strict=True):
        np.testing.assert_array_equal(plan.start_pose_field, start)
    for prev, plan in zip(seq.plans, seq.plans[1:], strict=False):
        assert plan.current_ticks_per_s == prev.ticks_per_s
        assert shot_feasibility(plan.pose_field).feasible
    assert seq.total_objective == pytest.approx(sum(p.objective for p in seq.plans))
    repeat = plan_shot_sequence(np.array([0.0, 0.0, 0.0]), 2, planner=planner)
    np.testing.assert_array_equal(repeat.plans[1].start_pose_field, repeat.plans[0].pose_field)


def test_launch_zone_objects_are_usable_as_pieces():
    tri = LaunchZone("custom", FIELD.zone("near").polygon, "estimated")
    plan = plan_shot(np.array([-20.0, -10.0, 0.0]), zones=(tri,))
    assert plan.zone == "custom"


# --- bad arguments (issue 11): each a ParameterError naming the argument ------------------------------

PLANNER = ShotPlanner()
START = np.array([0.0, 0.0, 0.0])

WRONG_ARGUMENTS = [
    # (call, argument named); before: AttributeError, TypeError, MemoryError or a raw casadi failure
    (lambda: ShotPlanner(robot="x"), "robot"),
    (lambda: ShotPlanner(goal="blue"), "goal"),
    (lambda: ShotPlanner(field="decode.toml"), "field"),
    (lambda: ShotPlanner(zones=["near"]), "zones[0]"),
    (lambda: ShotPlanner(zones=None, zone_rule=["center"]), "zone_rule"),
    (lambda: ShotPlanner(seeds_per_zone="x"), "seeds_per_zone"),
    (lambda: ShotPlanner(seeds_per_zone=0), "seeds_per_zone"),
    (lambda: ShotPlanner(seeds_per_zone=10**9), "seeds_per_zone"),
    (lambda: ShotPlanner(max_keep_out=10**6), "max_keep_out"),
    (lambda: ShotPlanner(height_ft=1e300), "height_ft"),
    (lambda: ShotPlanner(solver=np.array(["ipopt"])), "solver"),
    (lambda: PLANNER.plan(START, warm_start="x"), "warm_start"),
    (
        lambda: PLANNER.plan(START, warm_start=dataclasses.replace(PLANNER.plan(START), pose_field="x")),
        "warm_start.pose_field",
    ),
    (lambda: PLANNER.plan(START, keep_out=None), "keep_out"),
    (lambda: PLANNER.plan(START, weights={"miss_per_in2": 1.0}), "weights"),
    (lambda: PLANNER.plan(START, current_ticks_per_s=1e308), "current_ticks_per_s"),
    (lambda: PLANNER.plan([1e308, 0.0, 0.0]), "start_pose_field x_in, y_in"),
    (lambda: PLANNER.plan([0.0, 0.0, 1e300]), "start_pose_field heading_rad"),
    (lambda: PLANNER.plan(START, margin_ft=1e300), "margin_ft"),
    (lambda: ShotWeights(travel_time_per_s=1e308), "ShotWeights.travel_time_per_s"),
    (lambda: plan_shot(START, planner="x"), "planner"),
    (lambda: plan_shot(START, keep_out=None), "keep_out"),
    (lambda: plan_shot(START, planner=PLANNER, zone_rule=np.array([])), "with planner="),
    (lambda: plan_shot_sequence(START, 2.5, planner=PLANNER), "cycles"),
    (lambda: plan_shot_sequence(START, None, planner=PLANNER), "cycles"),
    (lambda: plan_shot_sequence(START, True, planner=PLANNER), "cycles"),
    (lambda: plan_shot_sequence(START, 0, planner=PLANNER), "cycles"),
    (lambda: plan_shot_sequence(START, 10**9, planner=PLANNER), "cycles"),
    (lambda: plan_shot_sequence(START, [[0.0, 0.0]], planner=PLANNER), "cycles[0]"),
    (lambda: plan_shot_sequence(START, 1, planner="x"), "planner"),
    (lambda: plan_shot_sequence(START, 1, planner=PLANNER, keep_out=3), "keep_out"),
    (lambda: travel_time_s(10.0, robot="x"), "robot"),
    (lambda: travel_time_s("10"), "distance_in"),
]


@pytest.mark.parametrize(("call", "name"), WRONG_ARGUMENTS)
def test_bad_arguments_are_parameter_errors_naming_the_argument(call, name):
    with pytest.raises(ParameterError) as info:
        call()
    assert str(info.value).startswith(f"{name} ") or str(info.value).startswith(name)


def _robot(**sections):
    robot = RobotParams()
    return dataclasses.replace(
        robot, **{k: dataclasses.replace(getattr(robot, k), **v) for k, v in sections.items()}
    )


# Robot values the NLP cannot evaluate: before, OverflowError (1e308 ** 2 in the build), ZeroDivisionError
# or a SolverError naming an internal status.
BAD_ROBOTS = [
    ({"shooter": {"max_flywheel_ticks_per_s": 1e308}}, "shooter gives the usable maximum"),
    ({"shooter": {"wheel_diameter_ft": 1e-300}}, "shooter gives K"),
    ({"shooter": {"min_flywheel_ticks_per_s": 1e-300}}, "shooter gives the minimum"),
    ({"shooter": {"flywheel_max_accel_ticks_per_s2": 1e-300}}, "robot.shooter.flywheel_max_accel"),
    ({"limits": {"max_wheel_speed_in_per_s": 1e-300}}, "robot.limits.max_wheel_speed_in_per_s"),
    # (a 1e300 acceleration limit is refused by MotionLimits itself now: tests/test_params.py)
    ({"footprint": {"length_in": 1e308}}, "robot.footprint"),
]


@pytest.mark.parametrize(("sections", "start"), BAD_ROBOTS)
def test_robot_values_the_planner_cannot_evaluate_are_named(sections, start):
    with pytest.raises(ParameterError) as info:
        plan_shot(START, robot=_robot(**sections))
    assert str(info.value).startswith(start)


def test_iterables_are_read_once_and_give_the_same_plans():
    circles = [(-38.0, -30.0, 9.0)]
    intakes = [np.array([-12.0, -48.0, -1.57])]
    by_list = plan_shot_sequence(START, intakes, planner=PLANNER, keep_out=circles)
    by_generator = plan_shot_sequence(
        START, (p for p in intakes), planner=PLANNER, keep_out=(c for c in circles)
    )
    assert len(by_generator.plans) == 2
    for a, b in zip(by_list.plans, by_generator.plans, strict=True):
        np.testing.assert_array_equal(a.pose_field, b.pose_field)
    planned = plan_shot(START, keep_out=(c for c in circles), zones=(z for z in FIELD.launch_zones))
    np.testing.assert_array_equal(planned.pose_field, plan_shot(START, keep_out=circles).pose_field)


def test_a_casadi_exception_in_a_solve_is_a_solver_error(monkeypatch):
    planner = ShotPlanner()

    def broken(*args, **kwargs):
        raise RuntimeError("Error in Function::call for 'shot' [IpoptInterface] at .../casadi/core/...")

    prob = planner._problems[0]
    monkeypatch.setitem(prob, "solvers", [broken])
    with pytest.raises(SolverError) as info:
        planner.plan(START)
    assert info.value.status == "exception"
    assert "RuntimeError" in str(info.value) and "zone piece 'near'" in str(info.value)


def test_a_casadi_exception_while_building_is_a_parameter_error(monkeypatch):
    import casadi as ca

    def broken(*args, **kwargs):
        raise RuntimeError(".../casadi/core/nlpsol.cpp: something went wrong")

    monkeypatch.setattr(ca, "nlpsol", broken)
    with pytest.raises(ParameterError, match="^the shot NLP cannot be built for field 'DECODE"):
        ShotPlanner()


def test_spin_up_time_is_the_jerk_limited_spin_up_of_the_moves_module():
    # one spin-up time in the project: the ruckig profile, jerk included (not speed change / accel)
    for current in (0.0, 1500.0):
        plan = plan_shot([-40.0, -40.0, 0.0], current_ticks_per_s=current)
        expected = flywheel_spinup(current, plan.ticks_per_s).duration_s
        assert plan.spin_up_s == pytest.approx(expected, rel=1e-12)
    shooter = ShooterParams()
    dv = plan_shot([-40.0, -40.0, 0.0]).ticks_per_s
    a, j = shooter.flywheel_max_accel_ticks_per_s2, shooter.flywheel_max_jerk_ticks_per_s3
    # closed form from rest acceleration to rest acceleration (dv >= a^2 / j here): dv / a + a / j
    assert plan_shot([-40.0, -40.0, 0.0]).spin_up_s == pytest.approx(dv / a + a / j, rel=1e-6)


def test_plan_shot_with_default_arguments_reuses_one_built_planner():
    from basebot_plan.shots import planner as shot_planner

    first = shot_planner._default_planner()
    plan_shot([-40.0, -40.0, 0.0])
    plan_shot([10.0, -30.0, 1.0])
    assert shot_planner._default_planner() is first
    # the one a routine on the default field gets too
    field = load_field()
    assert (
        shot_planner.shot_planner_for(field, RobotParams(), field.goal("red"), field.rules.zone_rule) is first
    )
    # and gives what a freshly built planner gives
    fresh = ShotPlanner().plan(np.array([10.0, -30.0, 1.0]))
    np.testing.assert_allclose(plan_shot([10.0, -30.0, 1.0]).pose_field, fresh.pose_field, atol=1e-9)


# Shot poses before issue 24's speed-ups (commit 9b36daa), default planner: the seeds' decision vectors are
# now built once with the problem and the field's geometry once per polygon, the same numbers.
POSES_BEFORE = {
    (-40.0, -40.0, 0.0): ((-40.00230387977396, -39.98960738949127, 1.788952715050987), 0.7213947383660566),
    (0.0, 0.0, 1.0): ((-0.00532468, 0.00535854, 2.35302493), 0.523442152996712),
    (30.0, -50.0, 2.0): ((-1.59061607, -14.31853813, 2.23933642), 2.7223950285474636),
    (-60.0, 60.0, 0.0): ((-29.54097473, 25.33972982, 2.29176765), 2.5678747660457777),
    (50.0, 50.0, -1.0): ((60.76175334, 25.4896754, 2.84486352), 2.6328685363025492),
}


def test_the_planner_keeps_its_poses():
    planner = ShotPlanner()
    for start, (pose, objective) in POSES_BEFORE.items():
        plan = planner.plan(np.array(start))
        np.testing.assert_allclose(plan.pose_field, pose, atol=1e-6)
        assert plan.objective == pytest.approx(objective, rel=1e-9)


def test_the_seed_decision_vectors_built_once_are_those_of_the_seeds_and_so_are_their_values():
    import casadi as ca

    planner = ShotPlanner()
    start = np.array([-40.0, 10.0])
    params = ca.DM(planner._params(start, 300.0, ShotWeights(), 0.25, ()))
    for prob in planner._problems:
        seeds, guesses = prob["seeds"], prob["seed_guesses"]
        assert len(guesses) == len(seeds) - 1
        polygon = prob["zone"].polygon
        for centre, z in zip(seeds[:-1], guesses, strict=True):
            np.testing.assert_array_equal(z[:2], centre)
            q, normals = z[2:4], z[4:].reshape(-1, 2)  # the footprint rule: q, then one n per goal base
            # q: inside the zone piece, on the segment from its centroid to the centre
            assert polygon.contains(q, tol_in=1e-9)
            d, e = q - polygon.centroid_in, centre - polygon.centroid_in
            assert abs(d[0] * e[1] - d[1] * e[0]) < 1e-9
            # n: unit, from the nearest boundary point (the centre's distance back along it lands on the
            # boundary; the distance from ConvexPolygon itself) and, from outside, the base behind it by
            # that distance (a separating direction)
            assert len(normals) == len(planner._polygons)
            for n, base in zip(normals, planner._polygons, strict=True):
                assert np.linalg.norm(n) == pytest.approx(1.0, abs=1e-12)
                gap = float(base.signed_distance_in(centre))
                assert float(base.signed_distance_in(centre - abs(gap) * n)) == pytest.approx(0.0, abs=1e-9)
                if gap > 0.0:
                    assert np.max((base.vertices - centre) @ n) == pytest.approx(-gap, abs=1e-9)
        # from outside the piece, q is pulled in along the segment to the centroid, onto its edge
        for centre in ([100.0, 100.0], [-90.0, 40.0], [0.0, -80.0]):
            q = prob["guess"](centre).full().ravel()[2:4]
            assert float(polygon.signed_distance_in(q)) == pytest.approx(0.0, abs=1e-9)
            d, e = q - polygon.centroid_in, np.array(centre) - polygon.centroid_in
            assert abs(d[0] * e[1] - d[1] * e[0]) < 1e-6 and np.dot(d, e) > 0.0
        # the seed function evaluates them, and the start's own guess, in the problem's own terms
        f, viol, last = (v.full().ravel() for v in prob["seed_values"](start, params))
        np.testing.assert_array_equal(last, prob["guess"](start).full().ravel())
        for k, guess in enumerate([*guesses, last]):
            out = prob["terms"](guess, params)
            assert f[k] == pytest.approx(float(out[0]), rel=1e-12)
            assert viol[k] == pytest.approx(max(0.0, -float(np.min(out[1].full()))), abs=1e-12)


def test_the_turn_time_is_the_turn_in_place_and_a_start_off_the_field_is_refused():
    from basebot_plan.errors import InfeasiblePathError
    from basebot_plan.motion.moves import turn

    plan = plan_shot([30.0, -50.0, -2.5])
    expected = turn(np.array([30.0, -50.0, -2.5]), float(plan.pose_field[2])).duration
    assert plan.turn_time_s == pytest.approx(expected, rel=1e-12) and expected > 0.5
    assert plan.time_away_s == max(plan.travel_time_s, expected)
    with pytest.raises(InfeasiblePathError, match=r"^start_pose_field = \[-200.0, 0.0\] is outside"):
        plan_shot([-200.0, 0.0, 0.0])


def test_equal_arguments_share_one_built_shot_planner_and_it_plans_as_a_fresh_one():
    from basebot_plan.shots.planner import SHOT_PLANNERS_KEPT, shot_planner_for

    field, robot = load_field(), RobotParams()
    first = shot_planner_for(field, robot, field.goal("red"), "footprint")
    again = load_field()  # the field file read again: equal, not the same object
    assert (
        again is not field and shot_planner_for(again, RobotParams(), again.goal("red"), "footprint") is first
    )
    assert shot_planner_for(field, robot, field.goal("blue"), "footprint") is not first
    assert shot_planner_for(field, robot, field.goal("red"), "center") is not first
    start = np.array([20.0, -30.0, 1.0])
    for _ in range(2):  # a solve leaves nothing behind that changes the next
        np.testing.assert_array_equal(
            first.plan(start).pose_field, ShotPlanner(field, robot, field.goal("red")).plan(start).pose_field
        )
    for k in range(SHOT_PLANNERS_KEPT):  # the least recently used goes first
        limits = dataclasses.replace(robot.limits, max_wheel_speed_in_per_s=40.0 + k)
        shot_planner_for(field, dataclasses.replace(robot, limits=limits), field.goal("red"), "footprint")
    assert shot_planner_for(field, robot, field.goal("red"), "footprint") is not first
