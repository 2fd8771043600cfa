"""The ramp-logger simulator: RoadRunner's files (keys, order, timestamps, text) read back, the physics
against an independent closed-form wheel model, the hub's velocity wrap undone by the reader, seeds,
bad arguments, and the sample files of tests/data against the documented call that makes them."""

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

from basebot_plan.errors import ParameterError
from basebot_plan.params import RobotParams
from basebot_plan.tune import read_ramp_log
from basebot_plan.tune.ramp_sim import (
    MOTOR_TICKS_PER_IN,
    RAMP_KINDS,
    SAMPLE_ROBOT_SEED,
    SAMPLE_SETTINGS,
    draw_true_robot,
    hub_velocity_reading,
    make_sample_files,
    simulate_ramp,
    with_finer_encoders,
    write_ramp_csv,
    write_ramp_json,
)

DATA = Path(__file__).resolve().parent / "data"
BATTERY_VOLTS, SAG = 12.8, 0.3  # simulate_ramp's defaults, restated: the oracle rebuilds the battery

# the keys of each op mode's saved object, in its declaration order (road-runner-ftc Tuning.kt)
KEYS = {
    "forward-ramp": [
        "type",
        "powers",
        "voltages",
        "forwardEncPositions",
        "forwardEncVels",
        "forwardEncFixVels",
    ],
    "lateral-ramp": [
        "type",
        "frontLeftPower",
        "backLeftPower",
        "frontRightPower",
        "backRightPower",
        "voltages",
        "perpEncPositions",
        "perpEncVels",
        "perpEncFixVels",
    ],
    "angular-ramp": ["type", "leftPowers", "rightPowers", "voltages"]
    + [f"{g}Enc{s}" for s in ("Positions", "Vels", "FixVels") for g in ("left", "right", "par", "perp")]
    + ["angVels"],
}
# per kind, the write order of the op mode as (power key, index, sign, wheel FL=0 BL=1 BR=2 FR=3)
WRITES = {
    "forward-ramp": [("powers", 0, 1, 0), ("powers", 1, 1, 1), ("powers", 2, 1, 3), ("powers", 3, 1, 2)],
    "lateral-ramp": [
        ("frontLeftPower", None, -1, 0),
        ("frontRightPower", None, 1, 3),
        ("backLeftPower", None, 1, 1),
        ("backRightPower", None, -1, 2),
    ],
    "angular-ramp": [
        ("leftPowers", 0, -1, 0),
        ("leftPowers", 1, -1, 1),
        ("rightPowers", 0, 1, 3),
        ("rightPowers", 1, 1, 2),
    ],
}


def _power_signal(root, key, index):
    return root[key] if index is None else root[key][index]


@pytest.fixture(scope="module")
def robot():
    return draw_true_robot(7)


@pytest.fixture(scope="module")
def runs(robot):
    """One 6 s run of each kind on a drawn robot (seed 4); the angular ramp with the drive encoders too."""
    return {
        kind: simulate_ramp(kind, robot, duration_s=6.0, seed=4, drive_encoders=kind == "angular-ramp")
        for kind in RAMP_KINDS
    }


@pytest.fixture(scope="module")
def logs(runs, tmp_path_factory):
    folder = tmp_path_factory.mktemp("ramps")
    return {
        kind: read_ramp_log(write_ramp_json(folder / f"{kind}.json", root)) for kind, root in runs.items()
    }


# --- the file -----------------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", RAMP_KINDS)
def test_file_reads_back_with_every_key(runs, logs, kind):
    root, log = runs[kind], logs[kind]
    assert list(root) == KEYS[kind]
    assert root["type"] == "MECANUM" and log.drive_type == "MECANUM" and log.kind == kind
    n = len(root["voltages"]["times"])
    assert 6.0 * 50 * 0.95 < n < 6.0 * 50 * 1.05  # 50 Hz on average, for 6 s
    signals = [v for k, v in root.items() if isinstance(v, dict)]
    signals += [
        s for k, v in root.items() if k != "type" and isinstance(v, list) for s in v if isinstance(s, dict)
    ]
    assert len(signals) == {"forward-ramp": 7, "lateral-ramp": 7, "angular-ramp": 20}[kind]
    assert all(len(s["times"]) == len(s["values"]) == n for s in signals)
    for key in (k for k in root if k.endswith("FixVels")):
        assert root[key] == [True] * len(root[key.replace("FixVels", "Positions")])
    # what the reader makes of it
    assert log.t_s.shape == log.voltage_volts.shape == (n,)
    assert log.power.shape == (n, 4)
    expected = {"forward-ramp": ["forward0"], "lateral-ramp": ["perp0"]}.get(
        kind, ["left0", "left1", "right0", "right1", "par0", "perp0"]
    )
    assert [e.name for e in log.encoders] == expected
    assert all(e.pos_ticks.shape == e.vel_ticks_per_s.shape == (n,) and e.fix_vel for e in log.encoders)
    assert (log.ang_vel_rad_per_s is None) == (kind != "angular-ramp")
    if kind == "angular-ramp":
        assert log.ang_vel_rad_per_s.shape == (n, 3)
    # positions are whole ticks, hub velocities multiples of 20 ticks/s (no wrap at these speeds)
    for e in log.encoders:
        assert np.all(e.pos_ticks == np.round(e.pos_ticks))
        assert np.all(e.raw_vel_ticks_per_s % 20 == 0)
        np.testing.assert_array_equal(e.raw_vel_ticks_per_s, e.vel_ticks_per_s)
    assert np.all(np.abs(log.voltage_volts * 1000 - np.round(log.voltage_volts * 1000)) < 1e-6)


@pytest.mark.parametrize("kind", RAMP_KINDS)
def test_timestamps_and_powers_follow_the_op_modes_loop(runs, kind):
    """Each stamp is the midpoint of its hardware call and each power min(0.1 t, 0.9) at its call's start;
    the calls run in the op mode's order: the four writes, the voltage, the bulk read (, the IMU)."""
    root = runs[kind]
    writes = [_power_signal(root, key, i) for key, i, _, _ in WRITES[kind]]
    encoder = {"forward-ramp": "forward", "lateral-ramp": "perp"}.get(kind, "par")
    reads = [root["voltages"], root[f"{encoder}EncPositions"][0]]
    if kind == "angular-ramp":
        reads.append(root["angVels"][2])
    stamps = np.column_stack([s["times"] for s in writes + reads]).ravel()
    assert np.all(np.diff(stamps) > 0.0)
    sign = np.array([s for _, _, s, _ in WRITES[kind]])
    power = np.column_stack([s["values"] for s in writes]) * sign  # (n, 4), the ramp's p
    assert power.max() < 0.9  # 6 s: below the cap, so p / 0.1 is the time p was computed at
    start = power / 0.1
    # the first call starts with the op mode (t = 0); a write's stamp lies halfway from its start (where
    # its power was computed) to the next call's start
    assert power[0, 0] == 0.0
    mid = np.column_stack([s["times"] for s in writes])
    np.testing.assert_allclose(2 * mid[:, :3] - start[:, :3], start[:, 1:], atol=1e-12)
    # the calls take 1 / (50 Hz * calls) on average, each within +-20 %
    calls = len(writes) + len(reads)
    span = start[:, 1] - start[:, 0]
    assert np.all(span > 0.8 / (50 * calls) - 1e-12) and np.all(span < 1.2 / (50 * calls) + 1e-12)
    assert span.std() > 0.05 / (50 * calls)  # jitter
    # at the cap: 0.9 from 9 s on
    capped = simulate_ramp(kind, duration_s=9.5)
    values = np.abs(_power_signal(capped, *WRITES[kind][0][:2])["values"])
    times = np.array(_power_signal(capped, *WRITES[kind][0][:2])["times"])
    assert np.all(values[times > 9.01] == 0.9) and np.all(values[times < 8.99] < 0.9)


def test_json_text_is_jacksons_pretty_print(tmp_path):
    path = write_ramp_json(
        tmp_path / "x.json",
        {"type": "MECANUM", "a": [1e-4, 0.5, 1234.0, 1.5e7, -0.0, 3], "b": [], "c": [{"t": [True]}]},
    )
    expected = (
        '{\n  "type" : "MECANUM",\n  "a" : [ 1.0E-4, 0.5, 1234.0, 1.5E7, -0.0, 3.0 ],\n  "b" : [ ],\n'
        '  "c" : [ {\n    "t" : [ true ]\n  } ]\n}'
    )
    assert path.read_text() == expected
    assert json.loads(expected)["a"][0] == 1e-4


def test_angular_ramp_as_a_dead_wheel_robot_saves_it(tmp_path):
    """RoadRunner's DriveView holds drive encoders or dead wheels, never both: by default (a two-dead-wheel
    robot) the left and right groups are empty lists, and the reader takes the file."""
    root = simulate_ramp("angular-ramp", duration_s=0.5)
    assert list(root) == KEYS["angular-ramp"]
    for group in ("left", "right"):
        assert root[f"{group}EncPositions"] == root[f"{group}EncVels"] == root[f"{group}EncFixVels"] == []
    assert len(root["parEncPositions"]) == len(root["perpEncPositions"]) == 1
    log = read_ramp_log(write_ramp_json(tmp_path / "dead-wheels.json", root))
    assert [e.name for e in log.encoders] == ["par0", "perp0"]


def test_pinpoint_records_no_velocities_and_the_reader_differentiates(tmp_path, robot):
    root = simulate_ramp("forward-ramp", robot, duration_s=4.0, seed=4, hub_velocity=False)
    assert root["forwardEncVels"] == [{"times": [], "values": []}] and root["forwardEncFixVels"] == [False]
    log = read_ramp_log(write_ramp_json(tmp_path / "p.json", root))
    enc = log.encoders[0]
    assert enc.raw_vel_ticks_per_s.size == 0 and not enc.fix_vel
    with_vel = simulate_ramp("forward-ramp", robot, duration_s=4.0, seed=4)["forwardEncVels"][0]["values"]
    # central differences of positions agree with the hub's velocity within noise (ticks/s)
    assert np.sqrt(np.mean((enc.vel_ticks_per_s - with_vel) ** 2)) < 60.0


# --- the physics, against an independent model ---------------------------------------------------------


def integrate_wheels(root, kind, robot, times):
    """Each wheel integrated on its own from the file's powers, an independent plant: in dead-wheel ticks
    (reference §4.2.1 eq. 28), k_A dv/dt = u - k_S sign(v) - k_V v with u = p * V_batt and
    V_batt = 12.8 - 0.3 sum |p|, constant between writes (each landing at its stamp); a stopped wheel is
    held while |u| <= k_S; the closed-form first-order response over each piece.

    Returns the wheels' speeds (n, 4) (ticks/s) and distances (n, 4) (ticks) at ``times`` (n,), FL, BL,
    BR, FR, and the battery (n,) (V)."""
    ks = robot.feedforward.ks_volts
    kv = robot.feedforward.kv_volts_per_tick_per_s
    tau = robot.feedforward.ka_volts_per_tick_per_s2 / kv
    events = [
        (t, wheel, p)
        for key, i, _, wheel in WRITES[kind]
        for t, p in zip(*_power_signal(root, key, i).values(), strict=True)
    ]
    v, x, p, now = [0.0] * 4, [0.0] * 4, [0.0] * 4, 0.0
    out_v, out_x, out_volts = [], [], []
    for t, wheel, power in sorted(events + [(t, -1, 0.0) for t in times]):
        dt, battery = t - now, BATTERY_VOLTS - SAG * sum(abs(q) for q in p)
        for i in range(4):
            u = p[i] * battery
            if v[i] == 0.0 and abs(u) <= ks:
                continue
            v_inf = (u - math.copysign(ks, u if v[i] == 0.0 else v[i])) / kv
            decay = math.exp(-dt / tau)
            x[i] += v_inf * dt + (v[i] - v_inf) * tau * (1.0 - decay)
            v[i] = v_inf + (v[i] - v_inf) * decay
        now = t
        if wheel >= 0:
            p[wheel] = power
        else:
            out_v.append(list(v))
            out_x.append(list(x))
            out_volts.append(BATTERY_VOLTS - SAG * sum(abs(q) for q in p))
    return np.array(out_v), np.array(out_x), np.array(out_volts)


def dead_wheels(wheel_ticks, robot):
    """Parallel and perpendicular dead-wheel readings (n,) of wheel motion (n, 4) in dead-wheel ticks,
    through the robot's twist (eq. 38's least-squares inverse, docs/design.md §3), and the heading."""
    ipt = robot.drive.in_per_tick
    m, w = robot.drive.lateral_multiplier, robot.drive.track_width_in
    fl, bl, br, fr = (wheel_ticks * ipt).T
    vx, vy, omega = (fl + bl + br + fr) / 4, (-fl + bl - br + fr) / (4 * m), (-fl - bl + br + fr) / (4 * w)
    return (
        vx / ipt + robot.odometry.par_y_ticks * omega,
        vy / ipt + robot.odometry.perp_x_ticks * omega,
        omega,
    )


def test_forward_ramp_matches_one_wheels_closed_form(runs, logs, robot):
    root, log = runs["forward-ramp"], logs["forward-ramp"]
    enc = log.encoders[0]
    v, x, _ = integrate_wheels(root, "forward-ramp", robot, enc.t_s)
    # hub velocity: 20 ticks/s steps (+-10) and 0.5 ticks/s noise; position: whole ticks and noise
    assert np.abs(enc.vel_ticks_per_s - dead_wheels(v, robot)[0]).max() < 12.0
    assert np.abs(enc.pos_ticks - dead_wheels(x, robot)[0]).max() < 3.0
    assert enc.vel_ticks_per_s.max() > 9000.0  # a real ramp: the test would see a 0.2 % error in k_V
    _, _, volts = integrate_wheels(root, "forward-ramp", robot, log.t_s)
    assert np.abs(log.voltage_volts - volts).max() <= 0.0005 + 1e-9
    assert volts.min() < BATTERY_VOLTS - 0.5  # the battery sagged


def test_lateral_ramp_perp_velocity_is_wheel_speed_over_the_multiplier(runs, logs, robot):
    enc = logs["lateral-ramp"].encoders[0]
    v, x, _ = integrate_wheels(runs["lateral-ramp"], "lateral-ramp", robot, enc.t_s)
    assert np.abs(enc.vel_ticks_per_s - dead_wheels(v, robot)[1]).max() < 12.0
    assert np.abs(enc.pos_ticks - dead_wheels(x, robot)[1]).max() < 3.0
    # every wheel at the same |speed| s (in/s): perp velocity * inPerTick = s / m
    ipt, m = robot.drive.in_per_tick, robot.drive.lateral_multiplier
    s = np.abs(v).mean(axis=1) * ipt
    assert np.all(np.ptp(np.abs(v), axis=1) < 2e-3 * np.abs(v).max())
    np.testing.assert_allclose(enc.vel_ticks_per_s * ipt, s / m, atol=12.0 * ipt)
    assert s.max() > 20.0
    assert np.all(np.sign(v[s > 1.0]) == [-1, 1, -1, 1])  # FL -, BL +, BR -, FR +: strafing left


def test_angular_ramp_rates_and_dead_wheels(runs, logs, robot):
    root, log = runs["angular-ramp"], logs["angular-ramp"]
    w = robot.drive.track_width_in
    # the IMU: yaw rate = wheel speed / w (every wheel at about the same |speed|), x and y noise
    rates = log.ang_vel_rad_per_s
    v_imu, _, _ = integrate_wheels(root, "angular-ramp", robot, root["angVels"][2]["times"])
    speed = np.abs(v_imu).mean(axis=1) * robot.drive.in_per_tick
    assert np.abs(rates[:, 2] - speed / w).max() < 5 * 0.002
    assert speed.max() / w > 2.0
    assert np.abs(rates[:, :2]).max() < 5 * 0.002 and rates[:, :2].std() > 0.001
    # the dead wheels: par = parYTicks * omega, perp = perpXTicks * omega (ticks/s)
    par, perp = log.group("par")[0], log.group("perp")[0]
    v, x, _ = integrate_wheels(root, "angular-ramp", robot, par.t_s)
    omega = dead_wheels(v, robot)[2]
    assert np.abs(par.vel_ticks_per_s - robot.odometry.par_y_ticks * omega).max() < 12.0
    assert np.abs(perp.vel_ticks_per_s - robot.odometry.perp_x_ticks * omega).max() < 12.0
    # the drive encoders: leftFront, leftBack backwards, rightFront, rightBack forwards (motor ticks)
    motors = {e.name: e for e in log.encoders}
    for name, wheel in (("left0", 0), ("left1", 1), ("right0", 3), ("right1", 2)):
        expected = v[:, wheel] * robot.drive.in_per_tick * MOTOR_TICKS_PER_IN
        assert np.abs(motors[name].vel_ticks_per_s - expected).max() < 12.0
        assert np.sign(expected[-1]) == (-1 if name.startswith("left") else 1)
        travelled = x[:, wheel] * robot.drive.in_per_tick * MOTOR_TICKS_PER_IN
        assert np.abs(motors[name].pos_ticks - travelled).max() < 3.0


# --- the hub's wrap -----------------------------------------------------------------------------------


def test_hub_velocity_reading_by_hand():
    np.testing.assert_array_equal(
        hub_velocity_reading([12345.0, -12355.0, 40000.0, -33000.0, 32780.0, 9.9]),
        [12340.0, -12360.0, 40000.0 - 65536, -33000.0 + 65536, 32780.0 - 65536, 0.0],
    )


def test_fine_encoder_wraps_and_the_reader_corrects_it(tmp_path, robot):
    fine = with_finer_encoders(robot, 2.5)
    root = simulate_ramp("forward-ramp", fine, duration_s=10.0, seed=4)
    log = read_ramp_log(write_ramp_json(tmp_path / "fine.json", root))
    enc = log.encoders[0]
    truth = dead_wheels(integrate_wheels(root, "forward-ramp", fine, enc.t_s)[0], fine)[0]
    assert truth.max() > 35000.0  # beyond the signed 16-bit range (32767)
    wrapped = enc.raw_vel_ticks_per_s != enc.vel_ticks_per_s
    assert wrapped.sum() > 50 and np.all(np.abs(enc.raw_vel_ticks_per_s) <= 32768)
    assert np.abs(enc.vel_ticks_per_s - truth).max() < 12.0
    # the same physical robot: the same inches travelled
    coarse = simulate_ramp("forward-ramp", robot, duration_s=10.0, seed=4)["forwardEncPositions"][0]["values"]
    inches = enc.pos_ticks * fine.drive.in_per_tick
    np.testing.assert_allclose(inches, np.array(coarse) * robot.drive.in_per_tick, atol=0.02)
    # ... and the CSV carries the raw hub velocity, which its reader corrects the same way
    csv_log = read_ramp_log(write_ramp_csv(tmp_path / "fine.csv", root))
    csv_enc = csv_log.encoders[0]
    assert csv_enc.name == "forward0" and csv_enc.fix_vel
    np.testing.assert_array_equal(csv_enc.raw_vel_ticks_per_s, enc.raw_vel_ticks_per_s)
    np.testing.assert_array_equal(csv_enc.vel_ticks_per_s, enc.vel_ticks_per_s)
    np.testing.assert_array_equal(csv_enc.pos_ticks, enc.pos_ticks)
    np.testing.assert_array_equal(csv_enc.t_s, enc.t_s)
    np.testing.assert_array_equal(csv_log.voltage_volts, log.voltage_volts)
    np.testing.assert_allclose(csv_log.power[:, 0], log.power.mean(axis=1), rtol=1e-12)


def test_csv_without_velocities(tmp_path, robot):
    root = simulate_ramp("forward-ramp", robot, duration_s=2.0, hub_velocity=False)
    path = write_ramp_csv(tmp_path / "p.csv", root)
    assert path.read_text().splitlines()[0] == "t_s,power,power_t_s,voltage,forward0_pos_ticks"
    assert read_ramp_log(path).encoders[0].raw_vel_ticks_per_s.size == 0


# --- seeds and the drawn robot ------------------------------------------------------------------------


def test_seeds_reproduce():
    a = simulate_ramp("angular-ramp", duration_s=1.0, seed=9)
    assert a == simulate_ramp("angular-ramp", duration_s=1.0, seed=9)
    b = simulate_ramp("angular-ramp", duration_s=1.0, seed=10)
    assert a["voltages"]["times"] != b["voltages"]["times"]
    assert a["angVels"][0]["values"] != b["angVels"][0]["values"]


def test_draw_true_robot():
    base = RobotParams()
    values = [
        ("feedforward", "ks_volts"),
        ("feedforward", "kv_volts_per_tick_per_s"),
        ("feedforward", "ka_volts_per_tick_per_s2"),
        ("drive", "lateral_in_per_tick"),
        ("drive", "track_width_ticks"),
        ("odometry", "par_y_ticks"),
        ("odometry", "perp_x_ticks"),
    ]
    ratios = []
    for seed in range(20):
        drawn = draw_true_robot(seed)
        assert drawn == draw_true_robot(seed)
        assert drawn.drive.in_per_tick == base.drive.in_per_tick
        assert drawn.feedforward.nominal_battery_volts == base.feedforward.nominal_battery_volts
        ratios.append([getattr(getattr(drawn, s), f) / getattr(getattr(base, s), f) for s, f in values])
    ratios = np.array(ratios)
    assert np.all(np.abs(ratios - 1.0) <= 0.15) and np.abs(ratios - 1.0).max() > 0.12
    assert np.all(np.ptp(ratios, axis=0) > 0.1)  # each value drawn, independently of the others
    assert draw_true_robot(3, spread=0.0) == base
    narrow = draw_true_robot(3, spread=0.01, base=draw_true_robot(1))
    assert narrow.feedforward.ks_volts == pytest.approx(draw_true_robot(1).feedforward.ks_volts, rel=0.01)


def test_finer_encoders_keep_the_physics():
    base = RobotParams()
    fine = with_finer_encoders(base, 4.0)
    assert fine.drive.track_width_in == pytest.approx(base.drive.track_width_in, rel=1e-15)
    assert fine.drive.lateral_multiplier == pytest.approx(base.drive.lateral_multiplier, rel=1e-15)
    assert fine.kv_volts_per_in_per_s == pytest.approx(base.kv_volts_per_in_per_s, rel=1e-15)
    assert fine.ka_volts_per_in_per_s2 == pytest.approx(base.ka_volts_per_in_per_s2, rel=1e-15)
    assert fine.odometry.par_y_ticks * fine.drive.in_per_tick == pytest.approx(
        base.odometry.par_y_ticks * base.drive.in_per_tick, rel=1e-15
    )
    assert fine.drive.in_per_tick == base.drive.in_per_tick / 4


# --- bad arguments ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"kind": "forward"}, "kind"),
        ({"kind": 3}, "kind"),
        ({"true_robot": "basebot"}, "true_robot"),
        ({"duration_s": 0.0}, "duration_s"),
        ({"duration_s": 1e3}, "duration_s"),
        ({"duration_s": math.nan}, "duration_s"),
        ({"loop_hz": 1.0}, "loop_hz"),
        ({"loop_jitter_fraction": 1.0}, "loop_jitter_fraction"),
        ({"power_per_s": 0.0}, "power_per_s"),
        ({"max_power": 1.5}, "max_power"),
        ({"seed": -1}, "seed"),
        ({"seed": 1.5}, "seed"),
        ({"battery_volts": 0.0}, "battery_volts"),
        ({"battery_sag_volts_per_power": -0.1}, "battery_sag_volts_per_power"),
        ({"voltage_resolution_volts": -0.01}, "voltage_resolution_volts"),
        ({"encoder_noise_ticks": math.inf}, "encoder_noise_ticks"),
        ({"imu_noise_rad_per_s": -1.0}, "imu_noise_rad_per_s"),
        ({"hub_velocity": "yes"}, "hub_velocity"),
        ({"drive_encoders": 1}, "drive_encoders"),
        ({"motor_ticks_per_in": 0.0}, "motor_ticks_per_in"),
    ],
)
def test_simulate_ramp_bad_arguments(kwargs, name):
    kwargs = {"kind": "forward-ramp", "duration_s": 0.2, **kwargs}
    with pytest.raises(ParameterError, match=name):
        simulate_ramp(kwargs.pop("kind"), **kwargs)


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: draw_true_robot(-1), "seed"),
        (lambda: draw_true_robot(1, spread=0.6), "spread"),
        (lambda: draw_true_robot(1, base=3), "base"),
        (lambda: with_finer_encoders(RobotParams(), 0.0), "factor"),
        (lambda: with_finer_encoders("robot", 2.0), "robot"),
    ],
)
def test_robot_helpers_bad_arguments(call, name):
    with pytest.raises(ParameterError, match=name):
        call()


def test_writers_bad_arguments(tmp_path):
    lateral = simulate_ramp("lateral-ramp", duration_s=0.2)
    with pytest.raises(ParameterError, match="root"):
        write_ramp_json(tmp_path / "a.json", [1, 2])
    with pytest.raises(ParameterError, match="JSON cannot hold"):
        write_ramp_json(tmp_path / "a.json", {"voltages": {"times": [0.0], "values": [math.nan]}})
    with pytest.raises(ParameterError, match="folder"):
        write_ramp_json(tmp_path / "missing" / "a.json", lateral)
    with pytest.raises(ParameterError, match="path"):
        write_ramp_json(3, lateral)
    with pytest.raises(ParameterError, match="forward ramp"):
        write_ramp_csv(tmp_path / "a.csv", lateral)
    forward = simulate_ramp("forward-ramp", duration_s=0.2)
    broken = {**forward, "voltages": {"times": [0.0], "values": [12.0]}}
    with pytest.raises(ParameterError, match="voltage"):
        write_ramp_csv(tmp_path / "a.csv", broken)
    with pytest.raises(ParameterError, match="folder"):
        make_sample_files(tmp_path / "missing")
    assert not list(tmp_path.iterdir())  # nothing half-written


# --- the sample files of tests/data -------------------------------------------------------------------


def _leaves(value, path=""):
    """Every number, boolean and string of a JSON value, with its path."""
    if isinstance(value, dict):
        return [leaf for k, v in value.items() for leaf in _leaves(v, f"{path}.{k}")]
    if isinstance(value, list):
        return [leaf for i, v in enumerate(value) for leaf in _leaves(v, f"{path}[{i}]")]
    return [(path, value)]


@pytest.mark.parametrize("kind", RAMP_KINDS)
def test_sample_files_are_what_the_documented_call_makes(tmp_path_factory, kind):
    made = tmp_path_factory.getbasetemp() / "samples"
    if not made.is_dir():
        made.mkdir()
        make_sample_files(made)
    ours, theirs = DATA / f"sim-{kind}.json", made / f"sim-{kind}.json"
    assert ours.stat().st_size < 300_000
    a, b = _leaves(json.loads(ours.read_text())), _leaves(json.loads(theirs.read_text()))
    assert [p for p, _ in a] == [p for p, _ in b]
    for (path, x), (_, y) in zip(a, b, strict=True):
        assert type(x) is type(y) and (
            x == y or (isinstance(x, float) and math.isclose(x, y, rel_tol=1e-12))
        ), path
    log = read_ramp_log(ours)
    assert log.kind == kind and log.t_s.size == pytest.approx(
        SAMPLE_SETTINGS[kind]["duration_s"] * 50, rel=0.05
    )
    readme = (DATA / "README-tuning.md").read_text()
    assert f"sim-{kind}.json" in readme and "not a real robot" in readme
    assert f"draw_true_robot({SAMPLE_ROBOT_SEED})" in readme and "make_sample_files" in readme


def test_sample_robot_is_drawn_away_from_the_tuned_one():
    drawn, base = draw_true_robot(SAMPLE_ROBOT_SEED), RobotParams()
    changed = [
        f.name
        for section in ("feedforward", "drive", "odometry")
        for f in dataclasses.fields(getattr(base, section))
        if getattr(getattr(drawn, section), f.name) != getattr(getattr(base, section), f.name)
    ]
    assert len(changed) == 7


def test_sample_readme_states_the_true_robot():
    readme = (DATA / "README-tuning.md").read_text()
    drawn = draw_true_robot(SAMPLE_ROBOT_SEED)
    for section in ("feedforward", "drive", "odometry"):
        for f in dataclasses.fields(getattr(drawn, section)):
            if f.name != "nominal_battery_volts":
                assert f"| `{section}.{f.name}` | {getattr(getattr(drawn, section), f.name)!r} |" in readme
    for kind, settings in SAMPLE_SETTINGS.items():
        assert settings == {"duration_s": 5.0, "loop_hz": 50.0, "seed": RAMP_KINDS.index(kind) + 1}
