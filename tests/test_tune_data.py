"""Ramp-log reading: RoadRunner's JSON and the CSV round-tripped, the velocity overflow corrected on
road-runner-ftc's own recordings (tests/data/rr-encoder-overflow, with their provenance), and the errors."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from basebot_plan.errors import LogFormatError, ParameterError
from basebot_plan.tune import RampLog, corrected_velocity, read_ramp_log, velocity_from_positions

ENC_DIR = Path(__file__).resolve().parent / "data" / "rr-encoder-overflow"
WRAP = 65536


def _signal(t, values):
    return {"times": [float(x) for x in t], "values": [float(x) for x in values]}


def forward_ramp_json(t, power, volts, pos, vel, fix=True, drive_type="MECANUM"):
    """RoadRunner 1.0's forward-ramp JSON (a dict) for one loop's samples: four equal motor powers,
    one voltage signal, and one signal per forward encoder in ``pos`` / ``vel`` ((k, n) each; ``vel``
    rows may be empty, as Pinpoint's and OTOS's are)."""
    return {
        "type": drive_type,
        "powers": [_signal(t, power) for _ in range(4)],
        "voltages": _signal(t, volts),
        "forwardEncPositions": [_signal(t, p) for p in pos],
        "forwardEncVels": [_signal(t if len(v) else [], v) for v in vel],
        "forwardEncFixVels": [fix] * len(pos),
    }


def write_json(path, root):
    path.write_text(json.dumps(root, indent=2))
    return path


def wrap16(vel):
    """What a hub reports: the velocity modulo 2^16, as a signed 16-bit number."""
    return (np.asarray(vel) + WRAP // 2) % WRAP - WRAP // 2


def _small_log(n=50):
    t = 0.01 * np.arange(n) + 0.003
    power = np.minimum(0.1 * t, 0.9)
    pos = np.floor(40000.0 * t**2)
    return t, power, 12.0 + 0 * t, pos, 80000.0 * t


@pytest.fixture(scope="module")
def recordings():
    """enc1..enc10 as (pos, vel, t); a recording's final reset row (the position back
    to 0 after the motion) is cut, as it is no motion the wheel made."""
    out = {}
    for i in range(1, 11):
        data = np.loadtxt(ENC_DIR / f"enc{i}.csv", delimiter=",", skiprows=0 if i == 10 else 1)
        pos, vel, t = data.T
        jump = np.flatnonzero(np.abs(np.diff(pos)) > 1e5)
        end = jump[0] + 1 if jump.size else pos.size
        out[i] = pos[:end], vel[:end], t[:end]
    return out


def _page_fix(pos, vel, t):
    """road-runner-ftc's page rule (roadrunner-tuning.md), an independent oracle: low 16 bits, k mod 5
    from the hub's multiple-of-20 velocity, then the multiple of 327680 nearest the estimate."""
    est = velocity_from_positions(pos, t)
    r = (vel.astype(np.int64) & 0xFFFF).astype(float)
    r += ((r.astype(np.int64) % 20) // 4) * WRAP
    return r + np.round((est - r) / (5 * WRAP)) * (5 * WRAP)


@pytest.mark.parametrize("i", range(1, 11))
def test_overflow_corrected_on_every_recording(recordings, i):
    pos, vel, t = recordings[i]
    fixed = corrected_velocity(pos, vel, t)
    est = velocity_from_positions(pos, t)
    # the page's differently-built rule picks the same multiple of 65536 on every sample
    np.testing.assert_array_equal(fixed, _page_fix(pos, vel, t))
    assert np.all(np.abs((fixed - vel) / WRAP - np.round((fixed - vel) / WRAP)) == 0.0)
    # per sample: within 0.45 * 65536 of the positions' central difference (worst of the ten is 26503
    # ticks/s, enc2), so no sample is near the half-wrap where the choice would be ambiguous; rms under
    # 5 % of the top speed (the hub's velocity is a windowed average, the difference a two-step one)
    top = np.abs(est).max()
    assert np.abs(fixed - est).max() < 0.45 * WRAP
    assert np.sqrt(np.mean((fixed - est) ** 2)) < 0.05 * top
    # smoothed over 0.2 s windows the two velocities agree within 2.5 % of the top speed (worst 2.35 %,
    # enc4); one wrong multiple in a window (about 15 samples) would move its mean by 4400 ticks/s
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (fixed[1:] + fixed[:-1]) * np.diff(t))])
    j = np.searchsorted(t, t + 0.2)
    k = np.flatnonzero(j < t.size)
    span = t[j[k]] - t[k]
    from_pos = (pos[j[k]] - pos[k]) / span
    from_vel = (integral[j[k]] - integral[k]) / span
    assert np.abs(from_vel - from_pos).max() < 0.025 * top


def test_overflow_recovers_wrapped_velocities_exactly():
    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.008, 0.012, 400))
    vel_true = np.round(150000.0 * np.sin(t))  # hub velocities are whole ticks/s
    pos = np.concatenate([[0.0], np.cumsum(0.5 * (vel_true[1:] + vel_true[:-1]) * np.diff(t))])
    np.testing.assert_array_equal(corrected_velocity(np.round(pos), wrap16(vel_true), t), vel_true)
    # idempotent: a right velocity stays as it is
    np.testing.assert_array_equal(corrected_velocity(np.round(pos), vel_true, t), vel_true)


def test_velocity_from_positions_central_differences():
    rng = np.random.default_rng(1)
    t = np.cumsum(rng.uniform(0.005, 0.02, 30))
    np.testing.assert_allclose(velocity_from_positions(3.0 + 250.0 * t, t), 250.0)
    even = 0.01 * np.arange(20)
    v = velocity_from_positions(even**2, even)
    np.testing.assert_allclose(v[1:-1], 2.0 * even[1:-1])  # exact on a quadratic, equal steps
    assert v[0] == pytest.approx(even[1]) and v[-1] == pytest.approx(even[-1] + even[-2])
    with pytest.raises(ParameterError, match="increase strictly"):
        velocity_from_positions([0.0, 1.0, 2.0], [0.0, 0.1, 0.1])
    with pytest.raises(ParameterError, match="pos_ticks and t_s"):
        velocity_from_positions([0.0], [0.0])


def test_json_round_trip(tmp_path):
    t, power, volts, pos, vel = _small_log()
    path = write_json(
        tmp_path / "1734.json", forward_ramp_json(t, power, volts, [pos, pos + 5], [wrap16(vel)] * 2)
    )
    log = read_ramp_log(path)
    assert isinstance(log, RampLog)
    assert (log.kind, log.drive_type, log.power_names) == (
        "forward-ramp",
        "MECANUM",
        tuple(f"powers{i}" for i in range(4)),
    )
    np.testing.assert_array_equal(log.t_s, t)
    np.testing.assert_array_equal(log.power, np.column_stack([power] * 4))
    np.testing.assert_array_equal(log.voltage_volts, volts)
    assert [e.name for e in log.encoders] == ["forward0", "forward1"]
    enc = log.encoders[1]
    np.testing.assert_array_equal(enc.pos_ticks, pos + 5)
    np.testing.assert_array_equal(enc.raw_vel_ticks_per_s, wrap16(vel))
    assert enc.fix_vel
    np.testing.assert_array_equal(enc.vel_ticks_per_s, corrected_velocity(pos, wrap16(vel), t))
    assert np.abs(enc.vel_ticks_per_s - vel).max() < 500.0  # unwrapped (the raw one is off by 65536s)
    with pytest.raises(dataclasses_frozen()):
        log.kind = "x"


def dataclasses_frozen():
    import dataclasses

    return dataclasses.FrozenInstanceError


def test_pinpoint_log_has_velocity_from_positions(tmp_path):
    t, power, volts, pos, _ = _small_log()
    root = forward_ramp_json(t, power, volts, [pos], [[]], fix=False)
    log = read_ramp_log(write_json(tmp_path / "p.json", root))
    enc = log.encoders[0]
    assert enc.raw_vel_ticks_per_s.size == 0 and not enc.fix_vel
    np.testing.assert_array_equal(enc.vel_ticks_per_s, velocity_from_positions(pos, t))


def test_type_as_ramp_kind_and_other_kinds(tmp_path):
    t, power, volts, pos, vel = _small_log()
    root = forward_ramp_json(t, power, volts, [pos], [vel], drive_type="FORWARD_RAMP")
    assert read_ramp_log(write_json(tmp_path / "a.json", root)).drive_type == ""
    root["type"] = "LATERAL_RAMP"
    with pytest.raises(LogFormatError, match="key 'type'.*LATERAL_RAMP"):
        read_ramp_log(write_json(tmp_path / "b.json", root))
    lateral = {
        "type": "mecanum",
        "frontLeftPower": _signal(t, -power),
        "backLeftPower": _signal(t, power),
        "frontRightPower": _signal(t, power),
        "backRightPower": _signal(t, -power),
        "voltages": _signal(t, volts),
        "perpEncPositions": [_signal(t, pos)],
        "perpEncVels": [_signal([], [])],
        "perpEncFixVels": [False],
    }
    log = read_ramp_log(write_json(tmp_path / "l.json", lateral))
    assert (log.kind, log.drive_type, log.power.shape) == ("lateral-ramp", "MECANUM", (t.size, 4))
    angular = {
        "type": "TANK",
        "leftPowers": [_signal(t, -power)] * 2,
        "rightPowers": [_signal(t, power)] * 2,
        "voltages": _signal(t, volts),
        "angVels": [_signal(t, 0 * t), _signal(t, 0 * t), _signal(t, 2.0 * t)],
        **{
            f"{g}Enc{k}": v
            for g in ("left", "right", "par", "perp")
            for k, v in (("Positions", [_signal(t, pos)]), ("Vels", [_signal(t, vel)]), ("FixVels", [True]))
        },
    }
    log = read_ramp_log(write_json(tmp_path / "g.json", angular))
    assert log.kind == "angular-ramp" and [e.name for e in log.encoders] == [
        "left0",
        "right0",
        "par0",
        "perp0",
    ]
    np.testing.assert_array_equal(log.ang_vel_rad_per_s[:, 2], 2.0 * t)
    # a dead-wheel robot records no drive encoders (RoadRunner's DriveView holds one or the other)
    for g in ("left", "right"):
        angular.update({f"{g}EncPositions": [], f"{g}EncVels": [], f"{g}EncFixVels": []})
    log = read_ramp_log(write_json(tmp_path / "dead.json", angular))
    assert [e.name for e in log.encoders] == ["par0", "perp0"]
    for g in ("par", "perp"):
        angular.update({f"{g}EncPositions": [], f"{g}EncVels": [], f"{g}EncFixVels": []})
    with pytest.raises(LogFormatError, match="needs the drive encoders .* or the dead wheels"):
        read_ramp_log(write_json(tmp_path / "none.json", angular))


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (lambda r: r.pop("voltages"), "key 'voltages': missing"),
        (lambda r: r.pop("forwardEncFixVels"), "key 'forwardEncFixVels': missing"),
        (lambda r: r.pop("type"), "key 'type': missing"),
        (lambda r: r["voltages"]["values"].pop(), "key 'voltages': has 50 times but 49 values"),
        (
            lambda r: r["powers"][2].update(times=[0.0], values=[0.1]),
            "key 'powers2' has 1 samples but 'voltages' has 50",
        ),
        (
            lambda r: r["forwardEncPositions"][0]["values"].__setitem__(7, math.nan),
            r"forwardEncPositions\[0\].values.*value 7 is nan",
        ),
        (lambda r: r["voltages"]["values"].__setitem__(3, "12"), "voltages.values.*list of numbers"),
        (lambda r: r["voltages"]["times"].__setitem__(3, 0.0), "voltages.times.*sample 3"),
        (lambda r: r.update(forwardEncVels=[]), "forwardEncVels.*list of 1 signals"),
        (lambda r: r.update(type="HOLONOMIC"), "key 'type'.*expected MECANUM or TANK"),
        (lambda r: r.pop("powers"), "not a ramp log"),
    ],
)
def test_json_errors_name_the_key(tmp_path, change, match):
    t, power, volts, pos, vel = _small_log()
    root = forward_ramp_json(t, power, volts, [pos], [vel])
    change(root)
    with pytest.raises(LogFormatError, match=match):
        read_ramp_log(write_json(tmp_path / "bad.json", root))


def test_too_few_samples_and_unreadable(tmp_path):
    t, power, volts, pos, vel = _small_log(2)
    with pytest.raises(LogFormatError, match="2 samples, need at least 3"):
        read_ramp_log(write_json(tmp_path / "short.json", forward_ramp_json(t, power, volts, [pos], [vel])))
    with pytest.raises(LogFormatError, match="cannot read ramp log"):
        read_ramp_log(tmp_path / "missing.json")
    (tmp_path / "bad.json").write_text("{")
    with pytest.raises(LogFormatError, match="not valid JSON"):
        read_ramp_log(tmp_path / "bad.json")
    (tmp_path / "latin.csv").write_bytes(b"t_s\xe9\n")
    with pytest.raises(LogFormatError, match="not UTF-8"):
        read_ramp_log(tmp_path / "latin.csv")
    with pytest.raises(ParameterError, match="path must be"):
        read_ramp_log(3)


def _csv(path, header, rows):
    path.write_text(",".join(header) + "\n" + "\n".join(",".join(str(c) for c in r) for r in rows) + "\n")
    return path


def test_csv_round_trip(tmp_path):
    t, power, volts, pos, vel = _small_log()
    header = ["t_s", "power", "voltage", "par_pos_ticks", "par_vel_ticks_per_s", "perp_pos_ticks", "note"]
    rows = [
        [*(repr(float(x)) for x in (a, b, c, d, e, d)), "x"]
        for a, b, c, d, e in zip(t, power, volts, pos, wrap16(vel), strict=True)
    ]
    log = read_ramp_log(_csv(tmp_path / "ramp.csv", header, rows))
    assert (log.kind, log.drive_type, log.power_names) == ("forward-ramp", "", ("power",))
    np.testing.assert_array_equal(log.t_s, t)
    np.testing.assert_array_equal(log.power[:, 0], power)
    par, perp = log.encoders
    assert (par.name, perp.name, par.fix_vel, perp.fix_vel) == ("par", "perp", True, False)
    np.testing.assert_array_equal(par.vel_ticks_per_s, corrected_velocity(pos, wrap16(vel), t))
    np.testing.assert_array_equal(perp.vel_ticks_per_s, velocity_from_positions(pos, t))


@pytest.mark.parametrize(
    ("header", "cell", "match"),
    [
        (["t_s", "power", "par_pos_ticks"], None, "column 'voltage' missing"),
        (["t_s", "power", "voltage"], None, "no encoder column"),
        (["t_s", "power", "voltage", "par_pos_ticks"], "nan", "column 'par_pos_ticks', line 5: 'nan'"),
        (["t_s", "power", "voltage", "par_pos_ticks"], "", "column 'par_pos_ticks', line 5: ''"),
    ],
)
def test_csv_errors_name_the_column(tmp_path, header, cell, match):
    rows = [[0.01 * i, 0.1, 12.0, float(i)][: len(header)] for i in range(10)]
    if cell is not None:
        rows[3][-1] = cell
    with pytest.raises(LogFormatError, match=match):
        read_ramp_log(_csv(tmp_path / "bad.csv", header, rows))
    with pytest.raises(LogFormatError, match="2 data rows"):
        read_ramp_log(_csv(tmp_path / "short.csv", ["t_s"], [[0.0], [0.1]]))


def test_csv_power_write_times(tmp_path):
    header = ["t_s", "power", "voltage", "par_pos_ticks", "power_t_s"]
    rows = [[0.02 * i, 0.1, 12.0, float(i), 0.02 * i - 0.007] for i in range(10)]
    log = read_ramp_log(_csv(tmp_path / "timed.csv", header, rows))
    np.testing.assert_allclose(log.power_times, [r[4] for r in rows])
    plain = read_ramp_log(_csv(tmp_path / "plain.csv", header[:4], [r[:4] for r in rows]))
    assert plain.power_t_s is None and np.array_equal(plain.power_times, plain.t_s)
    rows[5][4] = rows[4][4]
    with pytest.raises(LogFormatError, match="column 'power_t_s'.*sample 5"):
        read_ramp_log(_csv(tmp_path / "bad.csv", header, rows))
