"""The game model (basebot_plan.routines.game, docs/design.md §13): sources consumed once, the gate, the ramp,
and the score by the field file's rules, counted by hand here from the field file's facts."""

import math
from pathlib import Path

import numpy as np
import pytest

from basebot_plan.cli import main
from basebot_plan.errors import GameRuleError, ParameterError, ProblemFileError
from basebot_plan.field import SpikeRow, field_from_mapping, load_field
from basebot_plan.params import IntakeParams, RobotParams
from basebot_plan.routines.game import GameState, pattern_matches, row_pickup_order
from basebot_plan.routines.planner import plan_routine
from basebot_plan.routines.records import LegKind
from basebot_plan.routines.routine import GateVisit, Intake, Park, Routine, Shoot, Wait
from basebot_plan.routines.routine_file import load_routine
from basebot_plan.shots.feasibility import opening_heading_tolerance_rad, shot_feasibility

FIELD = load_field()
ROUTINES = Path(__file__).resolve().parents[1] / "problems" / "routines"
RED_ROW = FIELD.spike_row("goal_side", "red")


# --- the state, one transition at a time --------------------------------------------------------------


def test_a_row_is_picked_up_from_the_centre_toward_the_wall():
    # the field file gives the colours from the wall inward (GPP for the goal-side row); the intake
    # pass runs from the centre to the wall, so it meets P (y 42.9), then P (48.0), then G (53.1)
    assert RED_ROW.colours == "GPP"
    assert row_pickup_order(RED_ROW) == "PPG"
    assert row_pickup_order(FIELD.spike_row("goal_side", "blue")) == "PPG"  # mirrored, the same order


def test_a_row_gives_its_artifacts_once():
    state = GameState().intake_row(RED_ROW, 3, 1, "intake goal_side")
    assert state.held == "PPG" and state.rows_taken == {"goal_side"}
    state = state.launch(3, 9, 2, "shoot 3")
    with pytest.raises(
        GameRuleError, match=r"action 3 \(intake goal_side\): the goal_side spike row"
    ) as info:
        state.intake_row(RED_ROW, 3, 3, "intake goal_side")
    assert info.value.reason == "row_empty" and info.value.index == 3


def test_an_intake_past_the_capacity_is_refused():
    with pytest.raises(
        GameRuleError, match="holds 1 and the goal_side row has 3, more than its capacity of 3"
    ):
        GameState(held="G").intake_row(RED_ROW, 3, 0, "intake goal_side")
    assert GameState(held="G").intake_row(RED_ROW, 4, 0, "intake").held == "GPPG"


def test_the_capacity_is_the_robot_files():
    four = RobotParams(intake=IntakeParams(capacity=4))
    routine = Routine("r", "red", "goal_side", (Shoot(4), Park()), preloaded=4, preload_colours="GPPG")
    with pytest.raises(GameRuleError, match="preloads 4, more than the robot's capacity of 3"):
        plan_routine(routine, field=FIELD)
    assert plan_routine(routine, field=FIELD, robot=four).shots[0].volley.colours == "GPPG"
    with pytest.raises(ParameterError, match="capacity must be an integer"):
        IntakeParams(capacity=3.5)


def test_the_gate_needs_a_ramp_with_artifacts_and_room_in_the_robot():
    with pytest.raises(GameRuleError, match=r"action 4 \(gate\): the ramp is empty") as info:
        GameState().open_gate(3, 4, "gate")
    assert info.value.reason == "ramp_empty"
    with pytest.raises(GameRuleError, match="already holds 3") as info:
        GameState(held="GPP", ramp="P").open_gate(3, 4, "gate")
    assert info.value.reason == "robot_full"


def test_opening_the_gate_empties_the_ramp_and_collects_the_first_released():
    state = GameState(held="P", ramp="GPPPPGPGP").open_gate(3, 5, "gate")
    # room for 2: the two that entered the ramp first (G, P); the other 7 stay on the field
    assert (state.held, state.ramp, state.on_floor) == ("PGP", "", 7)


def test_the_ramp_classifies_until_full_then_overflows():
    state = GameState(held="PGP", ramp="GPPPPGPG")  # 8 of 9
    state = state.launch(3, 9, 6, "shoot 3")
    (volley,) = state.volleys
    assert (volley.colours, volley.classified, volley.overflow) == ("PGP", 1, 2)
    assert state.ramp == volley.ramp_after == "GPPPPGPGP" and state.held == ""


def test_a_missed_artifact_takes_no_ramp_slot():
    state = GameState(held="GPP", ramp="PPPPPPPP").launch(3, 9, 0, "shoot 3", scored=[False, True, True])
    (volley,) = state.volleys
    # G missed; the first P takes the last slot, the second finds the ramp full
    assert (volley.missed, volley.classified, volley.overflow) == (1, 1, 1)
    assert state.ramp == "PPPPPPPPP" and state.held == ""


def test_pattern_counts_the_ramp_slots_matching_the_motif_repeated():
    # motif PGP along nine slots is PGPPGPPGP
    assert pattern_matches("PGPPGPPGP", "PGP") == 9
    assert pattern_matches("GGGGGGGGG", "PGP") == 3  # slots 2, 5, 8
    assert pattern_matches("PP", "PPG") == 2 and pattern_matches("", "GPP") == 0


def test_colours_are_checked_where_they_are_given():
    with pytest.raises(ParameterError, match="SpikeRow.colours must be a string of 3 artifact colours"):
        SpikeRow("m", "red", ((12, 53.1), (12, 48.0), (12, 42.9)), 5.0, "corroborated", "GPX")
    with pytest.raises(ParameterError, match="Routine.preload_colours"):
        Routine("r", "red", "goal_side", (Park(),), preload_colours="GP")
    with pytest.raises(ParameterError, match="Routine.motif"):
        Routine("r", "red", "goal_side", (Park(),), motif="GGGG")


# --- routines, scored by hand -------------------------------------------------------------------------


def _plan(actions, **kwargs):
    return plan_routine(Routine("test", "red", "goal_side", tuple(actions), **kwargs), field=FIELD)


def test_preload_and_leave_scores_three_classified_and_leave():
    plan = plan_routine(load_routine(ROUTINES / "preload_and_leave.toml"), field=FIELD)
    # 3 artifacts into an empty ramp: 3 x 3 classified; LEAVE 3
    assert plan.score_parts.to_dict() == {"classified": 9, "overflow": 0, "pattern": 0, "leave": 3}
    assert plan.estimated_score == 12


def test_three_rows_overflow_the_ramp():
    plan = plan_routine(load_routine(ROUTINES / "red_goal_three_rows.toml"), field=FIELD)
    # 12 artifacts: the first 9 fill the ramp (9 x 3), the last row's 3 find it full (3 x 1); LEAVE 3
    assert plan.score_parts.to_dict() == {"classified": 27, "overflow": 3, "pattern": 0, "leave": 3}
    assert [len(s.volley.ramp_after) for s in plan.shots] == [3, 6, 9, 9]
    assert plan.feasible


def test_a_gate_cycle_empties_the_ramp_so_its_volley_is_classified_again():
    plan = _plan(
        [Shoot(), Intake("goal_side"), Shoot(), Intake("middle"), Shoot(), GateVisit(), Shoot(), Park()]
    )
    # preload GPP, goal row PPG, middle row PGP: the ramp is GPP PPG PGP (full); the gate releases it
    # and the robot collects the first three released, G P P, which score into the empty ramp
    gate = plan.timeline[5]
    assert gate.kind is LegKind.GATE and gate.picked_up == "GPP"
    assert plan.game.on_floor == 6 and plan.game.ramp == "GPP"
    assert plan.score_parts.to_dict() == {"classified": 36, "overflow": 0, "pattern": 0, "leave": 3}


def test_pattern_points_against_the_routines_motif():
    plan = plan_routine(load_routine(ROUTINES / "red_goal_two_rows.toml"), field=FIELD)
    assert plan.game.ramp == "GPPPPGPGP"  # preload GPP, then PPG, then PGP, in the order scored
    assert plan.score_parts.pattern == 0  # no motif given
    # against GPP GPP GPP: G=G, P=P, P=P, P/G, P=P, G/P, P/G, G/P, P=P: 5 slots, 2 points each
    plan = plan_routine(load_routine(ROUTINES / "red_goal_two_rows.toml"), field=FIELD)
    motif = plan_routine(
        Routine(plan.routine.name, "red", "goal_side", plan.routine.actions, motif="GPP"), field=FIELD
    )
    assert motif.score_parts.to_dict() == {"classified": 27, "overflow": 0, "pattern": 10, "leave": 3}
    assert motif.estimated_score == sum(motif.score_parts.to_dict().values()) == 40


def test_no_leave_while_over_a_launch_zone_and_the_preload_colours_count():
    plan = _plan([Shoot(), Wait(0.5)], preload_colours="PPG", motif="PPG")
    # the shot pose is in the near zone: no LEAVE; PPG scored into PPG: 3 slots match, 3 x 2
    assert plan.score_parts.to_dict() == {"classified": 9, "overflow": 0, "pattern": 6, "leave": 0}
    assert any(c.reason == "leave" and "no LEAVE" in c.message for c in plan.passed)


def test_the_json_has_the_score_parts_and_each_volleys_ramp(capsys):
    assert main(["plan", str(ROUTINES / "red_goal_three_rows.toml"), "--json"]) == 0
    import json

    d = json.loads(capsys.readouterr().out)
    assert d["estimated_score"] == sum(d["score_parts"].values()) == 33
    assert [s["ramp_count"] for s in d["shots"]] == [3, 6, 9, 9]
    assert [e["kind"] for e in d["timeline"]][:2] == ["shoot", "intake"]


# --- what the game forbids, from the command line ----------------------------------------------------


@pytest.mark.parametrize(
    "actions, message",
    [
        (
            ['type = "shoot"', 'type = "intake"\nrow = "goal_side"', 'type = "shoot"'] * 1
            + ['type = "intake"\nrow = "goal_side"'],
            "action 3 (intake goal_side): the goal_side spike row was already picked up",
        ),
        (['type = "gate"'], "action 0 (gate): the ramp is empty"),
        (
            ['type = "intake"\nrow = "middle"'],
            "action 0 (intake middle): the robot holds 3 and the middle row",
        ),
    ],
    ids=["emptied row", "empty ramp", "past capacity"],
)
def test_what_the_game_forbids_is_a_one_line_error_naming_the_action(actions, message, tmp_path, capsys):
    body = 'name = "r"\nalliance = "red"\nstart = "goal_side"\n' + "".join(
        f"\n[[actions]]\n{a}\n" for a in actions
    )
    path = tmp_path / "r.toml"
    path.write_text(body)
    assert main(["plan", str(path)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0] and err[0].startswith("basebot-plan: error:")
    assert main(["check", str(path)]) == 1
    assert message in capsys.readouterr().out


# --- every shot takes its time ------------------------------------------------------------------------


def test_a_fixed_shot_the_robot_cannot_make_still_takes_its_time_and_fails():
    pose = (20.0, 40.0, math.radians(150.0))  # outside both launch zones by far
    plan = _plan([Shoot(3, pose), Park()])
    shot = plan.timeline[0]
    assert [p.what for p in shot.parts] == ["drive", "feed"]
    assert shot.end_s - shot.start_s >= 3 * 0.4 + 1.0  # the feed and a drive of about 40 in
    assert {c.reason for c in plan.checks} >= {"outside_launch_zone"} and not plan.feasible


@pytest.mark.parametrize("path", sorted(ROUTINES.rglob("*.toml")), ids=lambda p: p.name)
def test_no_shipped_routine_has_a_shot_of_no_time(path):
    plan = plan_routine(load_routine(path, field=FIELD), field=FIELD)
    for leg in plan.timeline:
        if leg.kind is LegKind.SHOOT:
            feed = 0.4 * (leg.volley.classified + leg.volley.overflow)  # the robot file's feed time
            if any(p.what == "shoot" for p in leg.parts):  # on the move: the feed slots lie in the pass
                assert sum(p.duration_s for p in leg.parts if p.what == "shoot") >= feed > 0.0
            else:
                assert sum(p.duration_s for p in leg.parts if p.what == "feed") == pytest.approx(feed)
            assert leg.end_s - leg.start_s >= feed > 0.0


def test_the_heading_tolerance_is_the_openings_at_that_distance():
    # at 10 ft the artifact's centre may pass (2/3 * 26.5 - 5) / 2 = 6.333 in to either side of the
    # aim point: atan(6.333 / 120) = 3.021 deg
    goal = FIELD.goal("red")
    assert math.degrees(opening_heading_tolerance_rad(goal, 120.0, 5.0)) == pytest.approx(3.021, abs=1e-3)
    aim = goal.aim
    bearing = math.radians(-45.0)  # from the aim point toward the field centre
    xy = aim + 120.0 * np.array([-math.cos(bearing + math.pi), -math.sin(bearing + math.pi)])
    facing = math.atan2(*(aim - xy)[::-1])
    inside = shot_feasibility(np.array([*xy, facing + math.radians(2.9)]))
    outside = shot_feasibility(np.array([*xy, facing + math.radians(3.2)]))
    assert "heading_off_goal" not in {f.reason for f in inside.failures}
    (off,) = [f for f in outside.failures if f.reason == "heading_off_goal"]
    assert "+3.2 deg off the aim point (the opening allows 3.0 deg at 10.00 ft)" in off.message


# --- the gate and the leave margin --------------------------------------------------------------------


def test_a_gate_visit_drives_pushes_and_collects_at_its_caps():
    plan = _plan([Shoot(), GateVisit(), Shoot(), Park()])
    gate, spec = plan.timeline[1], FIELD.gate("red")
    assert [p.what for p in gate.parts] == ["drive", "push", "collect", "collect"]
    drive, push, collect, wait = gate.parts
    assert push.duration_s == spec.push_time_s and wait.duration_s == spec.collect_wait_s
    np.testing.assert_allclose(drive.trajectory.end_pose_field, spec.push_pose_field, atol=1e-9)
    np.testing.assert_allclose(collect.trajectory.end_pose_field, spec.collect_pose_field, atol=1e-9)
    t = np.linspace(0.0, collect.duration_s, 400)
    speed = np.hypot(*collect.trajectory.sample(t).vel_field[:, :2].T)
    assert collect.speed_cap_in_per_s == 20.0 and speed.max() <= 20.0 * 1.005
    # the approach's last 6 in are at most 20 in/s
    t = np.linspace(0.0, drive.duration_s, 2000)
    state = drive.trajectory.sample(t)
    near = np.hypot(*(state.pose_field[:, :2] - spec.push_pose_field[:2]).T) < 6.0 - 0.05
    assert np.hypot(*state.vel_field[near, :2].T).max() <= 20.0 * 1.005
    assert gate.picked_up == "GPP"  # the preload, back from the ramp


def test_leave_keeps_the_margin_from_every_launch_zone():
    plan = plan_routine(load_routine(), field=FIELD)
    end = plan.trajectory.end_pose_field
    # independent of the planner's rectangle test: the footprint's outline, sampled every 0.1 in, is
    # at least the 2 in margin outside both zones (signed distance > 0 outside)
    half = 9.0
    s = np.linspace(-half, half, 181)
    edges = np.concatenate(
        [np.c_[s, np.full_like(s, half)], np.c_[s, np.full_like(s, -half)], np.c_[np.full_like(s, half), s]]
        + [np.c_[np.full_like(s, -half), s]]
    )
    c, si = math.cos(end[2]), math.sin(end[2])
    outline = end[:2] + edges @ np.array([[c, si], [-si, c]])
    for zone in FIELD.launch_zones:
        assert np.min(zone.polygon.signed_distance_in(outline)) >= 2.0 - 1e-6


def test_a_mirrored_plan_is_titled_for_its_alliance():
    plan = plan_routine(load_routine(ROUTINES / "audience_far_zone.toml"), field=FIELD, alliance="blue")
    assert plan.routine.name.startswith("Blue audience side")


# --- the field file's rules ---------------------------------------------------------------------------


def test_the_field_file_states_every_rule_with_its_status():
    rules = FIELD.rules
    assert rules.ramp_capacity == 9 and rules.zone_rule == "footprint"
    assert rules.motifs == {"GPP": 21, "PGP": 22, "PPG": 23} and rules.status["motifs"] == "confirmed"
    assert rules.leave_margin_in == 2.0
    assert [FIELD.spike_row(n, "red").colours for n in ("goal_side", "middle", "audience_side")] == [
        "GPP",
        "PGP",
        "PPG",
    ]
    red, blue = FIELD.gate("red"), FIELD.gate("blue")
    assert blue.push_pose_field == (red.push_pose_field[0], -red.push_pose_field[1], -red.push_pose_field[2])


def _decode():
    import tomllib

    return tomllib.loads(Path(FIELD.source).read_text())


@pytest.mark.parametrize(
    "change, key",
    [
        (lambda d: d["goals"]["red"]["aim"].update(x_in=-500.0), "goals.red.aim.x_in"),
        (lambda d: d["goals"]["red"]["tag"].update(id=-1), "goals.red.tag.id"),
        (lambda d: d["goals"]["red"]["tag"].update(id=10_000), "goals.red.tag.id"),
        (lambda d: d["ramp"].update(capacity=0), "ramp"),
        (lambda d: d["launch_rule"].update(zone_rule="half"), "launch_rule.zone_rule"),
        (lambda d: d["spike_rows"]["red"]["middle"].update(colours="GPPG"), "spike_rows.red.middle.colours"),
        (lambda d: d["gates"]["red"].update(push_pose=[5.0, 90.0, 90.0]), "gates.red.push_pose"),
        (lambda d: d["gates"].pop("blue"), "gates.blue"),
        (lambda d: d["motifs"].update(GPX=24), "motifs"),
    ],
)
def test_a_bad_rule_in_the_field_file_names_its_key(change, key):
    data = _decode()
    change(data)
    with pytest.raises(ProblemFileError) as info:
        field_from_mapping(data, "f.toml")
    assert info.value.key_path.startswith(key), str(info.value)


def test_simulate_scores_each_run_by_the_ramp():
    from basebot_plan.simulate import simulate

    plan = plan_routine(load_routine(ROUTINES / "red_goal_three_rows.toml"), field=FIELD)
    report = simulate(plan, runs=2, workers=1, seed=1, noise=False)
    for run in report.results:
        went_in = [s for shot in run.scored for s in shot]
        assert all(went_in), "the noise-free runs score every artifact"
        # as planned: nine into the ramp (9 x 3), the last three overflow (3 x 1), and LEAVE (3)
        assert run.score == 27 + 3 + (3 if run.leaves else 0)
