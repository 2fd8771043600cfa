"""The feedback gains by the reference's manual procedure (Appendix B.2), automated on SimDrive.

Reference Appendix B.2: start with K_axial = K_lateral = K_heading = 1.0, increase the gains until
oscillation begins, back off by 20-30 %. The gains are the position gains of the holonomic controller
(reference §4.3 eq. 34, 1/s; docs/design.md §3); the velocity gains keep the robot's values (zero, eq. 35-37).

**Schedule.** For each axis (axial, lateral, heading) on its own, with the other two position gains held at
the start gain: K_n = ``start_gain_per_s`` * ``growth_factor``^n (1.0 * 1.25^n by default), n = 0, 1, ...,
while K_n <= ``max_gain_per_s``. K_osc is the first K_n whose test manoeuvre oscillates (below); the found
gain is ``(1 - backoff_fraction) * K_osc`` (25 % by default, within the reference's 20-30 %). A search
that reaches ``max_gain_per_s`` without oscillating, or oscillates already at the start gain, cannot
determine the gain and is refused (ParameterError).

**Test manoeuvre** (one per axis and gain): the robot holds a still target (``Trajectory.hold``) for
``test_duration_s`` (2 s) from a start displaced from it by ``step_robot`` along that axis only (2 in axial,
2 in lateral, 5 deg heading: ASSUMPTION, an error of the size tracking produces; at the first gains that
oscillate with the defaults no power exceeds 0.63, far from saturation), a step in the target seen from the
robot. The localizer starts at the true start, so the controller sees the whole step. The signal is the
error in that axis, e = (actual^-1 * target)[axis] (the controller's error, heading wrapped) of the
simulator's TRUE pose at every loop.

**Oscillation detector** (:func:`detect_oscillation`, on any sampled error e_0 ... e_{n-1}):

1. band h = ``band_fraction`` * max |e| (5 %): a hysteresis band that noise and quantisation cannot cross;
2. excursions: maximal runs of samples outside the band on one side, a run ending where the error leaves
   the band on the other side (a Schmitt trigger, so wandering inside the band never counts);
   crossings = excursions - 1;
3. peaks p_0, p_1, p_2, ...: the extreme (signed) error of each excursion, alternating in sign;
4. decay ratio d = |p_2| / |p_0|, the error one full cycle after its first peak relative to that peak
   (the step itself for the test manoeuvre, which starts at rest); undefined (``None``) with fewer than two
   crossings;
5. the error **oscillates** when d >= ``max_decay_ratio`` (0.1): one full cycle after its first peak the
   error still swings a tenth of that peak the same way, a wobble that a tuner sees on the error graph.
   A second-order response has d = exp(-2 pi zeta / sqrt(1 - zeta^2)), so d = 0.1 is zeta ~ 0.34 (a 32 %
   overshoot that swings back 10 %; Ziegler and Nichols' quarter-amplitude decay, d = 0.25, is
   zeta ~ 0.215); d > 1 is a growing oscillation. ``band_fraction <= max_decay_ratio`` is required: a
   cycle inside the band cannot be measured, and then d < band <= threshold.

**Simulation** (:class:`TuningSim`; ASSUMPTIONs all, and the found gains depend on them): the follower at
50 Hz with its one-loop read-to-write delay (``follow``'s defaults, docs/design.md §6), the motor lag of
SimDrive's plant, tau = k'_A / k'_V ~ 0.099 s for the tuned kA, powers saturated at +-1, the encoder and IMU
noise and battery sag of the Monte Carlo simulation (:mod:`basebot_plan.simulate`: 1 tick, 0.1 deg, 0.1 V
per unit of summed power), one seed, the true robot = the robot's own values. With these the loop is
K / (s (tau s + 1)) behind about 30 ms of delay (one loop from reading to writing, and half a loop more for
the powers held over a loop) for every axis alike: on a robot that is its own model the kinematics undo each
other, so the axes differ only by a nonlinearity (the feedforward's k_S sign(v) against the plant's
friction where the command reverses) at the wheel speeds of each axis' step. Latency matters
most. Measured (``tune_feedback(paths=(), sim=TuningSim(...))``, axial / lateral / heading, 1/s): the
defaults give 10.9 / 10.9 / 13.6 (seeds 0-3 alike); ``delay_loops`` 0, 2, 3 give 17.1 / 17.1 / 26.6,
8.7 / 8.7 / 8.7, 5.6 / 5.6 / 5.6; 25 Hz gives 7.0 / 7.0 / 7.0 and 100 Hz 17.1 / 13.6 / 17.1. The reference's
5 / 7 / 6, tuned on the real robot, are close to what this search finds with 60 ms from reading to writing
or a 25 Hz loop: the real loop has more lag than the default model.

**Report.** The found gains and the robot's own (the reference's 5 / 7 / 6 by default), each followed on
the same simulated drive over :data:`STANDARD_PATHS` (or the given paths): max and RMS position and heading
errors against the target and the final errors (true pose, ``follow``'s metrics plus the RMS heading error).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from functools import partial

import numpy as np

from .._checks import (
    finite_array,
    in_range,
    instance_of,
    integer_in,
    items,
    nonnegative_scalar,
    optional_instance,
    params_or_default,
    positive_scalar,
)
from ..drive.follow_options import MAX_DELAY_LOOPS, MAX_LOOP_HZ, MIN_LOOP_HZ
from ..drive.follower import FollowLog, follow
from ..drive.sim import SimDrive
from ..errors import ParameterError
from ..geometry import relative, wrap_angle
from ..motion.standard_paths import STANDARD_PATHS, StandardPath
from ..motion.trajectory import Trajectory
from ..params import ControllerGains, RobotParams
from ..simulate import BATTERY_SAG_VOLTS_PER_POWER, ENCODER_NOISE_TICKS, IMU_NOISE_RAD

AXES = ("axial", "lateral", "heading")
"""The controller's three axes, in the order of the pose error (x, y, heading) and of the results."""

GAIN_FIELDS = ("axial_gain_per_s", "lateral_gain_per_s", "heading_gain_per_s")
"""The :class:`~basebot_plan.params.ControllerGains` field of each axis, in the order of :data:`AXES`."""

BAND_FRACTION = 0.05
"""The detector's hysteresis band, a fraction of the error's largest magnitude (module doc, step 1)."""

MAX_DECAY_RATIO = 0.1
"""The detector's threshold on d = |p_2| / |p_0|: a tenth of the first peak one cycle on (module doc, 5)."""

STEP_ROBOT = (2.0, 2.0, math.radians(5.0))
"""ASSUMPTION: the test manoeuvre's step per axis (in, in, rad): an error of the size tracking produces."""

BACKOFF_FRACTION = 0.25
"""How far the found gain is backed off from the first gain that oscillates (the reference's 20-30 %)."""

MAX_TEST_DURATION_S = 30.0
"""The longest test manoeuvre :func:`tune_feedback` accepts (s)."""

MIN_TEST_LOOPS = 10
"""The fewest control loops a test manoeuvre may hold (``test_duration_s`` * ``loop_hz``)."""

MAX_SEARCH_STEPS = 200
"""The most gains one axis' search may try (the schedule is checked against it before running)."""


@dataclass(frozen=True)
class TuningSim:
    """The simulated robot and loop the search runs on (module doc). Every default is an ASSUMPTION, and the
    found gains depend on them (latency most).

    Attributes:
        loop_hz: ASSUMPTION: control loop rate (Hz), ``follow``'s 50 Hz, in [5, 1000].
        delay_loops: ASSUMPTION: loops from a reading to the powers computed from it acting (``follow``'s
            1), in [0, 100].
        encoder_noise_ticks: ASSUMPTION: dead-wheel reading noise std (ticks; ticks/s on velocities).
        imu_noise_rad: ASSUMPTION: IMU heading noise std (rad; rad/s on the rate).
        battery_sag_volts_per_power: ASSUMPTION: battery sag per unit of summed wheel power (V).
        battery_volts: resting battery (V); ``None``: the robot's ``nominal_battery_volts``.
        true_robot: the plant (its kA sets the motor lag); ``None``: the robot being tuned.
        seed: the simulator's noise seed (every run of a search uses the same one), >= 0.
    """

    loop_hz: float = 50.0
    delay_loops: int = 1
    encoder_noise_ticks: float = ENCODER_NOISE_TICKS
    imu_noise_rad: float = IMU_NOISE_RAD
    battery_sag_volts_per_power: float = BATTERY_SAG_VOLTS_PER_POWER
    battery_volts: float | None = None
    true_robot: RobotParams | None = None
    seed: int = 0

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "loop_hz", in_range(self.loop_hz, "TuningSim.loop_hz", MIN_LOOP_HZ, MAX_LOOP_HZ, "Hz"))
        set_(self, "delay_loops", integer_in(self.delay_loops, "TuningSim.delay_loops", 0, MAX_DELAY_LOOPS))
        for name in ("encoder_noise_ticks", "imu_noise_rad", "battery_sag_volts_per_power"):
            set_(self, name, nonnegative_scalar(getattr(self, name), f"TuningSim.{name}"))
        if self.battery_volts is not None:
            set_(self, "battery_volts", positive_scalar(self.battery_volts, "TuningSim.battery_volts"))
        optional_instance(self.true_robot, RobotParams, "TuningSim.true_robot")
        set_(self, "seed", integer_in(self.seed, "TuningSim.seed", 0, 2**63 - 1))

    def drive(self, robot: RobotParams, initial_pose_field=None) -> SimDrive:
        """A fresh SimDrive with these conditions.

        Args:
            robot: the plant when ``true_robot`` is ``None``.
            initial_pose_field: (3,) the true start; ``None``: placed where the first trajectory starts.

        Raises:
            ParameterError: as :class:`~basebot_plan.drive.sim.SimDrive`.
        """
        return SimDrive(
            robot if self.true_robot is None else self.true_robot,
            initial_pose_field=initial_pose_field,
            battery_volts=self.battery_volts,
            battery_sag_volts_per_power=self.battery_sag_volts_per_power,
            encoder_noise_ticks=self.encoder_noise_ticks,
            imu_noise_rad=self.imu_noise_rad,
            seed=self.seed,
        )

    def follow(
        self, trajectory: Trajectory, robot: RobotParams, *, initial_pose_field=None, **kwargs
    ) -> FollowLog:
        """``follow`` on a fresh :meth:`drive` at this loop rate and delay, with ``robot``'s controller.

        Args:
            trajectory: what to follow.
            robot: the controller's values (gains, feedforward, kinematics, odometry).
            initial_pose_field: (3,) where the robot and its localizer start (``None``: the trajectory's).
            **kwargs: more :func:`~basebot_plan.drive.follower.follow` arguments (``timeout_after_end_s``).

        Raises:
            ParameterError: as :func:`~basebot_plan.drive.follower.follow`.
        """
        return follow(
            trajectory,
            self.drive(robot, initial_pose_field),
            robot=robot,
            loop_hz=self.loop_hz,
            delay_loops=self.delay_loops,
            initial_pose_field=initial_pose_field,
            **kwargs,
        )


@dataclass(frozen=True)
class OscillationCheck:
    """What :func:`detect_oscillation` found in one error signal (module doc, steps 1-5).

    Attributes:
        peaks: (P,) the signed extreme error of each excursion beyond the band, in time order.
        peak_indices: (P,) their sample indices.
        band: h, the hysteresis half-width (the error's unit).
        crossings: P - 1, how often the error crossed from one side of the band to the other.
        decay_ratio: d = |p_2| / |p_0|, ``None`` with fewer than two crossings.
        oscillates: d >= the threshold.
    """

    peaks: np.ndarray
    peak_indices: np.ndarray
    band: float
    crossings: int
    decay_ratio: float | None
    oscillates: bool


def detect_oscillation(
    error,
    *,
    band_fraction: float = BAND_FRACTION,
    max_decay_ratio: float = MAX_DECAY_RATIO,
) -> OscillationCheck:
    """Whether a sampled error oscillates: its decay ratio over the first cycle (module doc, steps 1-5).

    Args:
        error: (n,) the error at successive samples, n >= 3, finite (any unit).
        band_fraction: the hysteresis band h as a fraction of max |error|, in (0, ``max_decay_ratio``].
        max_decay_ratio: the error oscillates when |p_2| / |p_0| >= this, in (0, 1].

    Returns:
        An :class:`OscillationCheck`.

    Raises:
        ParameterError: ``error`` is not a finite (n,) array with n >= 3, or a fraction is out of range.
    """
    e = finite_array(error, "error")
    if e.ndim != 1 or e.size < 3:
        raise ParameterError(f"error must be a 1-D array of at least 3 samples, got shape {e.shape}")
    band_fraction, ratio = _detector(band_fraction, max_decay_ratio)
    band = band_fraction * float(np.max(np.abs(e)))
    side = np.where(e > band, 1, np.where(e < -band, -1, 0))
    outside = np.flatnonzero(side)
    if outside.size == 0:  # an all-zero error
        return OscillationCheck(np.zeros(0), np.zeros(0, dtype=int), band, 0, None, False)
    flips = np.concatenate([[True], side[outside][1:] != side[outside][:-1]])
    starts = outside[flips]
    ends = np.append(starts[1:], e.size)
    indices = np.array([s + int(np.argmax(side[s] * e[s:end])) for s, end in zip(starts, ends, strict=True)])
    peaks = e[indices]
    decay = float(abs(peaks[2] / peaks[0])) if peaks.size >= 3 else None
    return OscillationCheck(
        peaks, indices, band, int(peaks.size - 1), decay, decay is not None and decay >= ratio
    )


def _detector(band_fraction: object, max_decay_ratio: object) -> tuple[float, float]:
    """The detector's settings, checked: 0 < band_fraction <= max_decay_ratio <= 1."""
    ratio = positive_scalar(max_decay_ratio, "max_decay_ratio")
    band = positive_scalar(band_fraction, "band_fraction")
    if ratio > 1.0:
        raise ParameterError(f"max_decay_ratio must be in (0, 1], got {ratio}")
    if band > ratio:
        raise ParameterError(
            f"band_fraction must be at most max_decay_ratio ({ratio:g}): a cycle inside the band cannot be "
            f"measured, got {band}"
        )
    return band, ratio


@dataclass(frozen=True)
class AxisSearch:
    """One axis' search (module doc, Schedule).

    Attributes:
        axis: ``"axial"``, ``"lateral"`` or ``"heading"``.
        step: the test manoeuvre's step (in, or rad for heading).
        gains_per_s: (S,) the gains tried, in order; the last is the first that oscillated.
        checks: the :class:`OscillationCheck` of each gain tried (S).
        oscillating_gain_per_s: K_osc, the first gain that oscillated (1/s).
        found_gain_per_s: (1 - backoff) * K_osc (1/s).
        found_check: the test manoeuvre's check at the found gain.
        found_error: the test manoeuvre's error at the found gain, one per loop (K,) (in, or rad).
    """

    axis: str
    step: float
    gains_per_s: np.ndarray
    checks: tuple[OscillationCheck, ...]
    oscillating_gain_per_s: float
    found_gain_per_s: float
    found_check: OscillationCheck
    found_error: np.ndarray


@dataclass(frozen=True)
class PathTracking:
    """How one set of gains tracked one path (errors of the simulator's true pose against the target).

    Attributes:
        name: the path's name.
        duration_s: the trajectory's duration (s).
        max_position_error_in, rms_position_error_in: over every loop (in).
        final_position_error_in: at the last loop, against the path's end (in).
        max_heading_error_rad, rms_heading_error_rad: over every loop, wrapped (rad).
        final_heading_error_rad: at the last loop, against the path's end (rad).
        settled: the follow ended by settling (not by its timeout).
        saturated_fraction: fraction of loops with a wheel's power clipped.
    """

    name: str
    duration_s: float
    max_position_error_in: float
    rms_position_error_in: float
    final_position_error_in: float
    max_heading_error_rad: float
    rms_heading_error_rad: float
    final_heading_error_rad: float
    settled: bool
    saturated_fraction: float


def path_tracking(name: str, log: FollowLog) -> PathTracking:
    """The :class:`PathTracking` of one follow: ``log.metrics`` plus the RMS heading error.

    Args:
        name: the path's name.
        log: a :class:`~basebot_plan.drive.follower.FollowLog` (of a SimDrive: with a true pose).

    Raises:
        ParameterError: ``log`` is not a FollowLog, or has no true pose.
    """
    log = instance_of(log, FollowLog, "log")
    if log.true_pose_field is None:
        raise ParameterError("log must come from a simulated drive (true_pose_field is None)")
    m = log.metrics
    heading_error = np.asarray(wrap_angle(log.target_pose_field[:, 2] - log.true_pose_field[:, 2]))
    return PathTracking(
        name=str(name),
        duration_s=float(log.duration_s),
        max_position_error_in=m.max_position_error_in,
        rms_position_error_in=m.rms_position_error_in,
        final_position_error_in=m.final_position_error_in,
        max_heading_error_rad=m.max_heading_error_rad,
        rms_heading_error_rad=float(np.sqrt(np.mean(heading_error**2))),
        final_heading_error_rad=m.final_heading_error_rad,
        settled=bool(log.settled),
        saturated_fraction=m.saturated_fraction,
    )


@dataclass(frozen=True)
class FeedbackTuning:
    """:func:`tune_feedback`'s result.

    Attributes:
        found_gains: the searched position gains with the robot's velocity gains.
        tuned_gains: the robot's own gains (the reference's 5 / 7 / 6 for the default robot).
        axes: the three :class:`AxisSearch`, axial, lateral, heading.
        found_tracking, tuned_tracking: per path, the :class:`PathTracking` of each set of gains.
        sim: the simulation conditions.
        backoff_fraction: the back-off applied.
        max_decay_ratio: the detector's threshold (:func:`detect_oscillation`).
    """

    found_gains: ControllerGains
    tuned_gains: ControllerGains
    axes: tuple[AxisSearch, AxisSearch, AxisSearch]
    found_tracking: tuple[PathTracking, ...]
    tuned_tracking: tuple[PathTracking, ...]
    sim: TuningSim
    backoff_fraction: float
    max_decay_ratio: float

    def table(self) -> str:
        """The gains side by side, then each path's tracking with both, as aligned text."""
        lines = [
            f"{'gains (1/s)':<28}{'axial':>9}{'lateral':>9}{'heading':>9}   first oscillating gains",
            _gain_row("found (search)", self.found_gains)
            + "   "
            + " / ".join(f"{a.oscillating_gain_per_s:.2f}" for a in self.axes),
            _gain_row("robot (reference 5 / 7 / 6)", self.tuned_gains),
            "",
            f"{'path':<30}{'gains':<7}{'max in':>8}{'rms in':>8}{'end in':>8}"
            f"{'max deg':>9}{'rms deg':>9}{'end deg':>9}  settled",
        ]
        for found, tuned in zip(self.found_tracking, self.tuned_tracking, strict=True):
            lines.append(_tracking_row(found.name, "found", found))
            lines.append(_tracking_row("", "robot", tuned))
        return "\n".join(lines)


def _gain_row(label: str, gains: ControllerGains) -> str:
    values = (gains.axial_gain_per_s, gains.lateral_gain_per_s, gains.heading_gain_per_s)
    return f"{label:<28}" + "".join(f"{v:>9.2f}" for v in values)


def _tracking_row(name: str, label: str, t: PathTracking) -> str:
    degrees = (t.max_heading_error_rad, t.rms_heading_error_rad, t.final_heading_error_rad)
    return (
        f"{name:<30}{label:<7}{t.max_position_error_in:>8.3f}{t.rms_position_error_in:>8.3f}"
        f"{t.final_position_error_in:>8.3f}"
        + "".join(f"{math.degrees(d):>9.2f}" for d in degrees)
        + f"  {'yes' if t.settled else 'no'}"
    )


def _step_error(
    robot: RobotParams,
    axis: int,
    gain_per_s: float,
    step: float,
    *,
    sim: TuningSim,
    other_gains_per_s: float,
    duration_s: float,
) -> np.ndarray:
    """The test manoeuvre (module doc): the error in ``axis`` at every loop, (K,) (in, or rad for heading).

    ``robot``'s controller with the position gain of ``axis`` (0 axial, 1 lateral, 2 heading) at
    ``gain_per_s``, the other two at ``other_gains_per_s``, holds the origin for ``duration_s`` from a start
    ``step`` away along ``axis``, on ``sim``. Unchecked (the search's inner loop; :func:`tune_feedback`
    checks its arguments).
    """
    gains = dict.fromkeys(GAIN_FIELDS, other_gains_per_s)
    gains[GAIN_FIELDS[axis]] = gain_per_s
    controller_robot = replace(robot, gains=replace(robot.gains, **gains))
    start = np.zeros(3)
    start[axis] = step
    hold = Trajectory.hold(np.zeros(3), duration_s, controller_robot)
    log = sim.follow(hold, controller_robot, initial_pose_field=start, timeout_after_end_s=0.0)
    return relative(log.true_pose_field, log.target_pose_field)[:, axis]


def _paths(paths: object, robot: RobotParams) -> list[tuple[str, Trajectory]]:
    out = []
    for i, path in enumerate(items(paths, "paths", "StandardPath or Trajectory")):
        if isinstance(path, StandardPath):
            out.append((path.name, path.plan(robot)))
        elif isinstance(path, Trajectory):
            out.append((f"path {i}", path))
        else:
            raise ParameterError(
                f"paths[{i}] must be a StandardPath or a Trajectory, got {type(path).__name__}"
            )
    return out


def _gain_schedule(
    start_gain_per_s: object, growth_factor: object, max_gain_per_s: object
) -> tuple[float, float, float, int]:
    """The schedule's start gain, growth factor and largest gain (1/s), checked, and the number of gains
    it tries per axis (module doc, Schedule)."""
    start = positive_scalar(start_gain_per_s, "start_gain_per_s")
    growth = in_range(growth_factor, "growth_factor", 1.0, 4.0)
    top = positive_scalar(max_gain_per_s, "max_gain_per_s")
    if growth == 1.0:
        raise ParameterError(f"growth_factor must be in (1, 4], got {growth_factor!r}")
    if top <= start:
        raise ParameterError(
            f"max_gain_per_s must be above start_gain_per_s ({start:g}), got {max_gain_per_s!r}"
        )
    steps = int(math.floor((math.log(top) - math.log(start)) / math.log(growth) + 1e-9)) + 1
    if steps > MAX_SEARCH_STEPS:
        raise ParameterError(
            f"start_gain_per_s={start:g}, growth_factor={growth:g} and max_gain_per_s={top:g} give {steps} "
            f"gains per axis; at most {MAX_SEARCH_STEPS}: raise growth_factor or lower max_gain_per_s"
        )
    return start, growth, top, steps


def _test_manoeuvre(step_robot: object, test_duration_s: object, sim: TuningSim) -> tuple[np.ndarray, float]:
    """The test manoeuvre's step per axis (3,) (in, in, rad) and its duration (s), checked (module doc)."""
    step = finite_array(step_robot, "step_robot")
    if step.shape != (3,) or np.any(step <= 0.0) or np.any(step > (24.0, 24.0, math.pi / 2)):
        raise ParameterError(
            f"step_robot must be (axial_in, lateral_in, heading_rad), each > 0, at most 24 in and pi/2 rad, "
            f"got {step_robot!r}"
        )
    duration = in_range(test_duration_s, "test_duration_s", 0.5, MAX_TEST_DURATION_S, "s")
    if duration * sim.loop_hz < MIN_TEST_LOOPS:
        raise ParameterError(
            f"test_duration_s * sim.loop_hz must give at least {MIN_TEST_LOOPS} loops to see a cycle, got "
            f"{duration:g} s at {sim.loop_hz:g} Hz"
        )
    return step, duration


def _search_axis(
    axis: int,
    step: float,
    error: Callable[[float], np.ndarray],
    check: Callable[[np.ndarray], OscillationCheck],
    schedule: tuple[float, float, float, int],
    backoff: float,
) -> AxisSearch:
    """One axis' search (module doc, Schedule): the gains of ``schedule`` (:func:`_gain_schedule`) up to
    the first whose test manoeuvre's ``error`` (by gain) ``check`` finds oscillating, then the found gain.

    Raises:
        ParameterError: no gain oscillates, or the first already does.
    """
    start, growth, top, steps = schedule
    name = AXES[axis]
    gains, checks = [], []
    for n in range(steps):
        gains.append(start * growth**n)
        checks.append(check(error(gains[-1])))
        if checks[-1].oscillates:
            break
    else:
        raise ParameterError(
            f"the {name} error did not oscillate up to max_gain_per_s={top:g} (last decay ratio "
            f"{checks[-1].decay_ratio}): raise max_gain_per_s, or make the simulation slower (sim)"
        )
    if len(gains) == 1:
        raise ParameterError(
            f"the {name} error oscillates already at start_gain_per_s={start:g} (decay ratio "
            f"{checks[0].decay_ratio:.3g}): lower start_gain_per_s"
        )
    found = (1.0 - backoff) * gains[-1]
    e = error(found)
    return AxisSearch(name, step, np.array(gains), tuple(checks), gains[-1], found, check(e), e)


def tune_feedback(
    robot: RobotParams | None = None,
    *,
    paths=None,
    sim: TuningSim | None = None,
    start_gain_per_s: float = 1.0,
    growth_factor: float = 1.25,
    max_gain_per_s: float = 100.0,
    backoff_fraction: float = BACKOFF_FRACTION,
    step_robot=STEP_ROBOT,
    test_duration_s: float = 2.0,
    band_fraction: float = BAND_FRACTION,
    max_decay_ratio: float = MAX_DECAY_RATIO,
) -> FeedbackTuning:
    """Search the three position gains as reference Appendix B.2 does, on a simulated drive (module doc).

    Args:
        robot: the robot whose controller is tuned (feedforward, kinematics, odometry, and its own gains for
            the comparison); the reference's tuned robot by default.
        paths: the paths to report the tracking on, any iterable of :class:`StandardPath` (planned for
            ``robot``) or :class:`~basebot_plan.motion.trajectory.Trajectory`; :data:`STANDARD_PATHS` by
            default; empty for the search alone.
        sim: the simulation (:class:`TuningSim`, its ASSUMPTION defaults by default).
        start_gain_per_s: the first gain of each axis (1/s), the reference's 1.0; also the other two
            axes' gains during an axis' search. > 0.
        growth_factor: each step multiplies the gain by this, in (1, 4].
        max_gain_per_s: the largest gain tried (1/s), above ``start_gain_per_s``.
        backoff_fraction: the found gain is (1 - this) x the first gain that oscillates; the reference
            says 20-30 %; in (0, 1).
        step_robot: (3,) the test manoeuvre's step per axis (in, in, rad), each in (0, 24] (rad: (0, pi/2]).
        test_duration_s: how long each test manoeuvre runs (s), in [0.5, 30].
        band_fraction, max_decay_ratio: the detector's settings (:func:`detect_oscillation`).

    Returns:
        A :class:`FeedbackTuning`.

    Raises:
        ParameterError: a bad argument; an axis that does not oscillate up to ``max_gain_per_s`` or
            oscillates already at ``start_gain_per_s`` (the search cannot determine its gain).
        InfeasiblePathError: a standard path that ``robot`` cannot drive.
    """
    robot = params_or_default(robot, RobotParams, "robot")
    sim = params_or_default(sim, TuningSim, "sim")
    schedule = _gain_schedule(start_gain_per_s, growth_factor, max_gain_per_s)
    backoff = in_range(backoff_fraction, "backoff_fraction", 0.0, 1.0)
    if not 0.0 < backoff < 1.0:
        raise ParameterError(f"backoff_fraction must be in (0, 1) (the reference: 0.2-0.3), got {backoff!r}")
    step, duration = _test_manoeuvre(step_robot, test_duration_s, sim)
    band_fraction, max_decay_ratio = _detector(band_fraction, max_decay_ratio)
    trajectories = _paths(STANDARD_PATHS if paths is None else paths, robot)

    def error(axis: int, gain: float) -> np.ndarray:
        return _step_error(
            robot, axis, gain, float(step[axis]), sim=sim, other_gains_per_s=schedule[0], duration_s=duration
        )

    def check(e: np.ndarray) -> OscillationCheck:
        return detect_oscillation(e, band_fraction=band_fraction, max_decay_ratio=max_decay_ratio)

    searches = [
        _search_axis(axis, float(step[axis]), partial(error, axis), check, schedule, backoff)
        for axis in range(len(AXES))
    ]
    found_gains = replace(
        robot.gains, **{f: s.found_gain_per_s for f, s in zip(GAIN_FIELDS, searches, strict=True)}
    )
    found_robot = replace(robot, gains=found_gains)
    return FeedbackTuning(
        found_gains=found_gains,
        tuned_gains=robot.gains,
        axes=tuple(searches),
        found_tracking=tuple(path_tracking(name, sim.follow(t, found_robot)) for name, t in trajectories),
        tuned_tracking=tuple(path_tracking(name, sim.follow(t, robot)) for name, t in trajectories),
        sim=sim,
        backoff_fraction=backoff,
        max_decay_ratio=max_decay_ratio,
    )
