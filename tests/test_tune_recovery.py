"""The recovery table: RoadRunner-format ramp files written by the simulator from true robots drawn away
from the tuned one (encoder noise, whole ticks, hub velocities wrapped at 16 bits, battery sag, jittered
loops), read back and fitted; every fitted value against the truth.

Run ``python tests/test_tune_recovery.py`` to print the table.
"""

import pytest

from basebot_plan.tune import (
    draw_true_robot,
    fit_angular,
    fit_forward,
    fit_lateral,
    read_ramp_log,
    simulate_ramp,
    with_finer_encoders,
    write_ramp_json,
)

# (seed, encoder factor): three drawn robots, and the same robots with encoders 2.5 x finer, whose
# top speed (> 32768 ticks/s) wraps the hub's 16-bit velocity
CASES = [(seed, factor) for seed in (0, 1, 2) for factor in (1.0, 2.5)]
BOUND = {"ks": 0.02, "kv": 0.02, "ka": 0.02}  # the bounds; geometry: 1 %


def recover(seed: int, factor: float, folder) -> list[tuple[str, float, float]]:
    """(value, truth, fit) for every fitted value of one true robot."""
    truth = draw_true_robot(seed)
    if factor != 1.0:
        truth = with_finer_encoders(truth, factor)
    logs = {}
    for kind, duration in (("forward-ramp", 12.0), ("lateral-ramp", 6.0), ("angular-ramp", 6.0)):
        root = simulate_ramp(kind, truth, duration_s=duration, seed=10 * seed + 1)
        logs[kind] = read_ramp_log(write_ramp_json(folder / f"{kind}-{seed}-{factor}.json", root))
    forward = fit_forward(logs["forward-ramp"], require_ka=True)
    ipt = truth.drive.in_per_tick
    lateral = fit_lateral(logs["lateral-ramp"], forward, in_per_tick=ipt)
    angular = fit_angular(logs["angular-ramp"], forward, in_per_tick=ipt)
    ff = truth.feedforward
    return [
        ("ks", ff.ks_volts, forward.ks_volts),
        ("kv", ff.kv_volts_per_tick_per_s, forward.kv_volts_per_tick_per_s),
        ("ka", ff.ka_volts_per_tick_per_s2, forward.ka_volts_per_tick_per_s2),
        ("lateral_in_per_tick", truth.drive.lateral_in_per_tick, lateral.lateral_in_per_tick),
        ("track_width_ticks", truth.drive.track_width_ticks, angular.track_width_ticks),
        ("par_y_ticks", truth.odometry.par_y_ticks, angular.par_y_ticks),
        ("perp_x_ticks", truth.odometry.perp_x_ticks, angular.perp_x_ticks),
    ]


@pytest.mark.parametrize(("seed", "factor"), CASES)
def test_every_value_recovered(seed, factor, tmp_path):
    rows = recover(seed, factor, tmp_path)
    for name, truth, fit in rows:
        assert fit == pytest.approx(truth, rel=BOUND.get(name, 0.01)), name
    if factor != 1.0:  # the wrap happened and was undone
        log = read_ramp_log(tmp_path / f"forward-ramp-{seed}-{factor}.json")
        raw, used = log.encoders[0].raw_vel_ticks_per_s, log.encoders[0].vel_ticks_per_s
        assert used.max() > 32768 and (raw != used).any()


def test_the_drawn_robots_differ_from_the_tuned_one():
    from basebot_plan.params import RobotParams

    tuned = RobotParams()
    for seed, _ in CASES:
        drawn = draw_true_robot(seed)
        assert (
            abs(drawn.feedforward.kv_volts_per_tick_per_s / tuned.feedforward.kv_volts_per_tick_per_s - 1)
            > 1e-3
        )
        assert abs(drawn.drive.track_width_ticks / tuned.drive.track_width_ticks - 1) > 1e-3


if __name__ == "__main__":
    import tempfile
    from pathlib import Path

    print("| draw_true_robot | encoders | value | truth | fit | error |\n|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as folder:
        for seed, factor in CASES:
            for name, truth, fit in recover(seed, factor, Path(folder)):
                error = f"{100 * (fit / truth - 1):+.3f} %"
                row = f"| seed {seed} | x{factor:g} | {name} | {truth:.6g} | {fit:.6g} | {error} |"
                print(row)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_csv_recovers_the_feedforward_too(seed, tmp_path):
    """The documented CSV with each power's write time (power_t_s) holds what the fit needs: k_A within
    2 % as from the JSON. Without that column the power is taken as written at t_s, after the row's
    reads; RoadRunner's loop writes before it reads, so k_A then reads the calls between as lag."""
    from basebot_plan.tune import write_ramp_csv

    truth = draw_true_robot(seed)
    root = simulate_ramp("forward-ramp", truth, duration_s=12.0, seed=10 * seed + 1)
    csv = write_ramp_csv(tmp_path / "ramp.csv", root)
    fit = fit_forward(read_ramp_log(csv), require_ka=True)
    ff = truth.feedforward
    assert fit.ks_volts == pytest.approx(ff.ks_volts, rel=0.02)
    assert fit.kv_volts_per_tick_per_s == pytest.approx(ff.kv_volts_per_tick_per_s, rel=0.02)
    assert fit.ka_volts_per_tick_per_s2 == pytest.approx(ff.ka_volts_per_tick_per_s2, rel=0.02)
    lines = csv.read_text().splitlines()
    column = lines[0].split(",").index("power_t_s")
    without = tmp_path / "no-write-times.csv"
    without.write_text(
        "\n".join(",".join(c for k, c in enumerate(line.split(",")) if k != column) for line in lines) + "\n"
    )
    late = fit_forward(read_ramp_log(without), require_ka=True)
    assert late.ka_volts_per_tick_per_s2 < 0.97 * ff.ka_volts_per_tick_per_s2
