"""The automated feedback search (reference Appendix B.2): the oscillation detector on signals whose answer
is known by hand, the search's found gain checked by re-running the follower independently (it oscillates
when raised by 1 / (1 - backoff) and not at the found value), the back-off, the report, bad arguments."""

import dataclasses
import math

import numpy as np
import pytest

from basebot_plan.drive.follower import follow
from basebot_plan.drive.sim import SimDrive
from basebot_plan.errors import ParameterError
from basebot_plan.motion.standard_paths import STANDARD_PATHS, StandardPath
from basebot_plan.motion.trajectory import Trajectory
from basebot_plan.params import ControllerGains, RobotParams
from basebot_plan.tune.feedback import (
    AXES,
    FeedbackTuning,
    TuningSim,
    detect_oscillation,
    path_tracking,
    tune_feedback,
)

GAIN_FIELDS = ("axial_gain_per_s", "lateral_gain_per_s", "heading_gain_per_s")
STEP = (2.0, 2.0, math.radians(5.0))  # the documented test manoeuvre
THRESHOLD = 0.1  # the documented decay-ratio threshold


# --- synthetic signals ------------------------------------------------------------------------------


def step_response(decay_per_cycle, cycles=4.0, samples_per_half_cycle=20):
    """e(t) = exp(-s t) (cos(w t) + (s / w) sin(w t)) with w = pi (a half cycle per second): the response of
    a second-order system released from rest at e = 1. e' = -exp(-s t) (s^2 / w + w) sin(w t), so its
    extrema are exactly at t = k, worth (-1)^k exp(-s k), with exp(-2 s) = the decay per full cycle.
    A ratio above 1 gives a growing oscillation (s < 0)."""
    s = -math.log(decay_per_cycle) / 2.0
    t = np.arange(int(2 * cycles * samples_per_half_cycle) + 1) / samples_per_half_cycle
    return t, np.exp(-s * t) * (np.cos(math.pi * t) + s / math.pi * np.sin(math.pi * t))


@pytest.mark.parametrize("decay", [0.6, 0.3, 0.15])
def test_a_decaying_oscillation_is_measured_at_its_known_ratio(decay):
    _, e = step_response(decay)
    check = detect_oscillation(e)
    assert check.decay_ratio == pytest.approx(decay, rel=1e-9)
    # the peaks sit at whole seconds (every 20th sample) with values (-1)^k decay^(k/2): every one of the
    # 8 half cycles beyond the 5 % band
    k = np.arange(9)
    k = k[decay ** (k / 2.0) > 0.05]
    np.testing.assert_array_equal(check.peak_indices, 20 * k)
    np.testing.assert_allclose(check.peaks, (-1.0) ** k * decay ** (k / 2.0), rtol=1e-9)
    assert check.crossings == k.size - 1
    assert check.oscillates  # above 0.1
    assert not detect_oscillation(e, max_decay_ratio=decay + 0.01, band_fraction=0.05).oscillates


def test_a_growing_oscillation_oscillates():
    _, e = step_response(1.5, cycles=3.0)
    check = detect_oscillation(e)
    # max |e| = 1.5^3 = 3.375 at the end: the band is 0.169, every peak beyond it
    assert check.band == pytest.approx(0.05 * 1.5**3, rel=1e-9)
    assert check.crossings == 6
    assert check.decay_ratio == pytest.approx(1.5, rel=1e-9)
    assert check.oscillates


def test_a_cycle_that_decays_more_than_the_threshold_does_not_oscillate():
    # d = 0.08: the overshoot (0.283) and the swing back (0.08) both leave the 5 % band, but 0.08 < 0.1
    _, e = step_response(0.08)
    check = detect_oscillation(e)
    assert check.crossings == 2
    assert check.decay_ratio == pytest.approx(0.08, rel=1e-9)
    assert not check.oscillates


def test_a_clean_first_order_settle_does_not_oscillate():
    t = np.linspace(0.0, 2.0, 101)
    check = detect_oscillation(np.exp(-t / 0.2))
    assert check.crossings == 0 and check.decay_ratio is None and not check.oscillates
    np.testing.assert_array_equal(check.peaks, [1.0])
    # ... nor with noise inside the band (1 % std: the 5 % band is 5 sigma away on either side)
    noisy = np.exp(-t / 0.2) + np.random.default_rng(0).normal(0.0, 0.01, t.size)
    check = detect_oscillation(noisy)
    assert check.crossings == 0 and not check.oscillates


def test_an_overshoot_that_does_not_swing_back_is_not_an_oscillation():
    # zeta = 0.5: 16.3 % overshoot, then exp(-2 pi 0.5 / sqrt(0.75)) = 2.7 % one cycle on, inside the band
    zeta, wn = 0.5, 10.0
    wd = wn * math.sqrt(1 - zeta**2)
    t = np.linspace(0.0, 2.0, 2001)
    e = np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t))
    check = detect_oscillation(e)
    assert check.crossings == 1 and check.decay_ratio is None and not check.oscillates
    assert check.peaks[1] == pytest.approx(-math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)), rel=1e-4)


def test_peaks_and_crossings_by_hand():
    e = [1.0, 0.5, -0.02, -0.4, -0.1, 0.03, 0.3, 0.2, 0.0, -0.1]
    # band 0.05: excursions [1.0, 0.5] +, [-0.4, -0.1] -, [0.3, 0.2] +, [-0.1] -; d = 0.3 / 1.0
    check = detect_oscillation(e)
    np.testing.assert_array_equal(check.peaks, [1.0, -0.4, 0.3, -0.1])
    np.testing.assert_array_equal(check.peak_indices, [0, 3, 6, 9])
    assert check.crossings == 3
    assert check.decay_ratio == pytest.approx(0.3)
    assert check.oscillates


def test_dithering_inside_the_band_never_counts():
    e = np.concatenate([[1.0, 0.6, 0.2], 0.04 * (-1.0) ** np.arange(50)])
    check = detect_oscillation(e)
    assert check.crossings == 0 and not check.oscillates


def test_an_all_zero_error_does_not_oscillate():
    check = detect_oscillation(np.zeros(5))
    assert check.crossings == 0 and check.peaks.size == 0 and not check.oscillates


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(error=np.zeros((4, 2))), "1-D"),
        (dict(error=[1.0, 0.0]), "at least 3"),
        (dict(error=[1.0, math.nan, 0.0]), "finite"),
        (dict(error="1, 2, 3"), "error"),
        (dict(error=np.ones(5), max_decay_ratio=0.0), "max_decay_ratio"),
        (dict(error=np.ones(5), max_decay_ratio=1.5), "max_decay_ratio"),
        (dict(error=np.ones(5), band_fraction=0.0), "band_fraction"),
        (dict(error=np.ones(5), band_fraction=0.3, max_decay_ratio=0.2), "band_fraction"),
        (dict(error=np.ones(5), band_fraction=math.inf), "band_fraction"),
    ],
)
def test_detector_refuses_bad_arguments(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        detect_oscillation(**kwargs)


# --- the search -------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def tuning() -> FeedbackTuning:
    return tune_feedback(paths=[STANDARD_PATHS[0]])


def swing_back(axis, gain, *, delay_loops=1):
    """Re-run the test manoeuvre with the follower directly: hold the origin for 2 s from a start STEP away
    along ``axis`` (the other gains 1.0) on a SimDrive with the documented noise (1 tick, 0.1 deg, 0.1 V per
    unit power, seed 0); the error is the target in the robot's frame, by hand. Returns d: the largest error
    (over the step) the same way as the step after the error first went beyond -5 % of it, 0 if it never
    did -- one full cycle's swing back."""
    gains = dict.fromkeys(GAIN_FIELDS, 1.0)
    gains[GAIN_FIELDS[axis]] = gain
    robot = RobotParams(gains=ControllerGains(**gains))
    start = np.zeros(3)
    start[axis] = STEP[axis]
    drive = SimDrive(
        robot,
        initial_pose_field=start,
        encoder_noise_ticks=1.0,
        imu_noise_rad=math.radians(0.1),
        battery_sag_volts_per_power=0.1,
        seed=0,
    )
    log = follow(
        Trajectory.hold(np.zeros(3), 2.0, robot),
        drive,
        initial_pose_field=start,
        timeout_after_end_s=0.0,
        delay_loops=delay_loops,
    )
    x, y, h = log.true_pose_field.T
    error = np.stack([np.cos(h) * -x + np.sin(h) * -y, -np.sin(h) * -x + np.cos(h) * -y, -h], axis=1)[:, axis]
    u = error / error[0]
    below = np.flatnonzero(u < -0.05)
    return 0.0 if below.size == 0 else max(0.0, float(u[below[0] :].max()))


@pytest.mark.parametrize("axis", range(3))
def test_the_found_gain_oscillates_when_raised_back_and_not_at_its_value(tuning, axis):
    search = tuning.axes[axis]
    assert search.axis == AXES[axis]
    raised = search.found_gain_per_s / (1.0 - tuning.backoff_fraction)
    assert swing_back(axis, raised) >= THRESHOLD
    assert swing_back(axis, search.found_gain_per_s) < THRESHOLD
    # the schedule: 1.0 * 1.25^n, every gain before the last one not oscillating
    n = search.gains_per_s.size
    np.testing.assert_allclose(search.gains_per_s, 1.25 ** np.arange(n), rtol=1e-12)
    assert raised == pytest.approx(search.gains_per_s[-1], rel=1e-12)
    assert [c.oscillates for c in search.checks] == [False] * (n - 1) + [True]
    assert not search.found_check.oscillates


def test_backing_off_25_percent_is_applied_and_the_fraction_is_a_parameter(tuning):
    for search in tuning.axes:
        assert search.found_gain_per_s == pytest.approx(0.75 * search.oscillating_gain_per_s, rel=1e-12)
    found = tuning.found_gains
    assert (found.axial_gain_per_s, found.lateral_gain_per_s, found.heading_gain_per_s) == tuple(
        s.found_gain_per_s for s in tuning.axes
    )
    assert (found.axial_vel_gain, found.lateral_vel_gain, found.heading_vel_gain) == (0.0, 0.0, 0.0)
    softer = tune_feedback(paths=(), backoff_fraction=0.2)
    for a, b in zip(softer.axes, tuning.axes, strict=True):
        assert a.oscillating_gain_per_s == b.oscillating_gain_per_s  # the back-off does not move K_osc
        assert a.found_gain_per_s == pytest.approx(0.8 * b.oscillating_gain_per_s, rel=1e-12)


def test_more_latency_finds_lower_gains(tuning):
    # the loop K / (s (tau s + 1)) e^(-s d) loses phase with d: three loops' delay oscillates sooner
    slow = tune_feedback(paths=(), sim=TuningSim(delay_loops=3))
    for a, b in zip(slow.axes, tuning.axes, strict=True):
        assert a.found_gain_per_s < b.found_gain_per_s
    assert swing_back(0, slow.axes[0].oscillating_gain_per_s, delay_loops=3) >= THRESHOLD


def test_the_report_is_the_tracking_of_each_set_of_gains_on_the_path(tuning):
    assert tuning.tuned_gains == ControllerGains()  # the reference's 5 / 7 / 6
    line = STANDARD_PATHS[0].plan()
    for gains, tracking in (
        (tuning.found_gains, tuning.found_tracking),
        (ControllerGains(), tuning.tuned_tracking),
    ):
        robot = RobotParams(gains=gains)
        drive = SimDrive(
            robot, encoder_noise_ticks=1.0, imu_noise_rad=math.radians(0.1), battery_sag_volts_per_power=0.1
        )
        log = follow(line, drive, robot=robot)
        (row,) = tracking
        assert row.name == "straight 48 in"
        position_error = np.hypot(*(log.target_pose_field[:, :2] - log.true_pose_field[:, :2]).T)
        heading_error = np.angle(np.exp(1j * (log.target_pose_field[:, 2] - log.true_pose_field[:, 2])))
        assert row.max_position_error_in == pytest.approx(position_error.max(), rel=1e-12)
        assert row.rms_position_error_in == pytest.approx(np.sqrt(np.mean(position_error**2)), rel=1e-12)
        assert row.max_heading_error_rad == pytest.approx(np.abs(heading_error).max(), rel=1e-9, abs=1e-15)
        assert row.rms_heading_error_rad == pytest.approx(np.sqrt(np.mean(heading_error**2)), rel=1e-9)
        end = log.true_pose_field[-1]
        assert row.final_position_error_in == pytest.approx(np.hypot(end[0] - 48.0, end[1]), rel=1e-12)
        assert row.settled
    text = tuning.table()
    assert "straight 48 in" in text and "5.00" in text and "7.00" in text and "6.00" in text
    assert f"{tuning.found_gains.axial_gain_per_s:.2f}" in text


def test_a_trajectory_can_be_given_as_a_path():
    line = STANDARD_PATHS[0].plan()
    result = tune_feedback(paths=[line], max_gain_per_s=40.0)
    assert [t.name for t in result.found_tracking] == ["path 0"]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(max_gain_per_s=5.0), "did not oscillate up to max_gain_per_s=5"),
        (dict(start_gain_per_s=30.0), "oscillates already at start_gain_per_s=30"),
    ],
)
def test_a_search_that_cannot_determine_the_gain_is_refused(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        tune_feedback(paths=(), **kwargs)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(robot="basebot.toml"), "robot"),
        (dict(sim=RobotParams()), "sim"),
        (dict(paths="straight"), "paths"),
        (dict(paths=[42]), r"paths\[0\]"),
        (dict(start_gain_per_s=0.0), "start_gain_per_s"),
        (dict(growth_factor=1.0), "growth_factor"),
        (dict(growth_factor=5.0), "growth_factor"),
        (dict(growth_factor=1.0001), "at most 200"),
        (dict(max_gain_per_s=1.0), "max_gain_per_s"),
        (dict(max_gain_per_s=math.nan), "max_gain_per_s"),
        (dict(backoff_fraction=0.0), "backoff_fraction"),
        (dict(backoff_fraction=1.0), "backoff_fraction"),
        (dict(backoff_fraction="0.25"), "backoff_fraction"),
        (dict(backoff_fraction=True), "backoff_fraction"),
        (dict(step_robot=(2.0, 2.0)), "step_robot"),
        (dict(step_robot=(2.0, -2.0, 0.1)), "step_robot"),
        (dict(step_robot=(2.0, 2.0, 4.0)), "step_robot"),
        (dict(test_duration_s=0.1), "test_duration_s"),
        (dict(test_duration_s=0.5, sim=TuningSim(loop_hz=10.0)), "at least 10 loops"),
        (dict(band_fraction=0.2), "band_fraction"),
        (dict(max_decay_ratio=2.0), "max_decay_ratio"),
    ],
)
def test_tune_feedback_refuses_bad_arguments(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        tune_feedback(**kwargs)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(loop_hz=0.0), "loop_hz"),
        (dict(delay_loops=-1), "delay_loops"),
        (dict(delay_loops=1.0), "delay_loops"),
        (dict(encoder_noise_ticks=-1.0), "encoder_noise_ticks"),
        (dict(imu_noise_rad=math.nan), "imu_noise_rad"),
        (dict(battery_volts=0.0), "battery_volts"),
        (dict(true_robot="robot"), "true_robot"),
        (dict(seed=-1), "seed"),
    ],
)
def test_tuning_sim_refuses_bad_values(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        TuningSim(**kwargs)


def test_path_tracking_needs_a_simulated_follow_log(tuning):
    with pytest.raises(ParameterError, match="log"):
        path_tracking("x", "log")
    log = follow(Trajectory.hold(np.zeros(3), 0.1), SimDrive())
    with pytest.raises(ParameterError, match="true_pose_field"):
        path_tracking("x", dataclasses.replace(log, true_pose_field=None))


def test_a_standard_path_plans_for_the_robot_it_is_given():
    slow = RobotParams()
    slow = dataclasses.replace(slow, limits=dataclasses.replace(slow.limits, max_wheel_speed_in_per_s=25.0))
    path = StandardPath("line", ((0.0, 0.0, 0.0), (48.0, 0.0, 0.0)))
    assert path.plan(slow).duration > path.plan().duration
