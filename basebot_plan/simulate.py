"""Monte Carlo simulation of a planned routine: how often each shot scores on a robot that is not the model.

:func:`simulate` follows the whole :class:`~basebot_plan.routines.records.RoutinePlan` ``runs`` times,
each on a :class:`~basebot_plan.drive.sim.SimDrive` whose true robot and conditions are drawn around the
tuned ones, and flies every artifact from where the robot truly is when it is released.

**One run** (all draws from the run's own generator, ``SeedSequence(seed).spawn(runs)[i]``, so the numbers
depend on ``seed`` and ``runs`` only, not on ``workers``):

- the true robot: k_V and k_A (``feedforward.kv_volts_per_tick_per_s``, ``ka_volts_per_tick_per_s2``) each
  scaled by U(1 - mismatch, 1 + mismatch); the follower keeps the tuned values;
- the battery: resting voltage U(``battery_volts_range``) (11.5-12.5 V), sagging
  :data:`BATTERY_SAG_VOLTS_PER_POWER` per unit of summed wheel power;
- sensors: encoder noise :data:`ENCODER_NOISE_TICKS`, IMU noise :data:`IMU_NOISE_RAD` (fixed std, white;
  no gyro drift), with the SimDrive seeded from the run's generator;
- the start: the true robot starts at the planned start plus a position error uniform in a disc of radius
  ``start_error_in`` and a heading error U(-start_error_deg, start_error_deg); the localizer starts at the
  planned start (the robot does not know its error). ``follow`` refuses more than 1 in / 2 deg.

``noise=False`` turns off the sensor noise, the battery sag and the flywheel speed error (the kV/kA,
battery-voltage and start draws stay, set by ``mismatch``, ``battery_volts_range`` and the start errors).

**Release.** The follower fires each artifact at the plan's release time (``ShotRecord.release_s``:
for a stopped volley the middle of its slice of the ``"feed"`` part, ``t = start + before + (k + 1/2)
t_feed``; on the move the release planner's time on the pass, docs/design.md §5), in the control loop
nearest it (:class:`~basebot_plan.drive.follower.Release`, at most half a loop period off), and the
artifact leaves from the simulated robot's true pose and true field velocity (vx, vy, omega) at that
moment: the release state is drawn from the tracking error of that run, and from the loop's timing.

**Flywheel.** The timeline waits for the spin-up (``flywheel_spinup`` overlaps the leg, a ``"flywheel"``
part holds for the rest), so the wheel is at its set point at release, up to a speed error: the release
speed is ``ticks = ticks_planned (1 + f e)``, e ~ N(0, 1) per artifact, with each artifact's planned
speed (``ShotRecord.release_ticks_per_s``), f = the 2 % default of ``flywheel_speed_error_fraction``
(the shot planner's relative speed error, docs/design.md §5). ASSUMPTION: no speed droop from the
previous artifact, no spin or drag.

**Flight and scored**: :mod:`~basebot_plan.shots.flight` (:func:`~basebot_plan.shots.flight.ball_pass`,
:func:`~basebot_plan.shots.flight.scored`), the one home of the artifact's flight.

**Score** of a run: the game's (:mod:`~basebot_plan.routines.game`), replayed over the plan's legs with what
really went in: each volley's artifacts that scored take ramp slots (CLASSIFIED, OVERFLOW once the ramp
is full), a missed one takes none, each gate visit empties the ramp, PATTERN is counted against the
routine's motif on the ramp at the end, and LEAVE when the robot's true end pose has its footprint off
every launch zone (the planner's LEAVE rule). ASSUMPTION: a gate visit collects what the plan says it
collects, whatever went in before it.

**Workers.** ``workers > 1`` runs the runs in a process pool. On Linux the workers are forked: they start
at once with everything imported and never run the caller's ``__main__`` again, so a plain script needs
no ``if __name__ == "__main__":`` guard (the "spawn" method re-runs the script in every worker, which
then starts a pool of its own and breaks). The parent has only idle BLAS threads when it forks (numpy's
and casadi's OpenBLAS pools, which re-create themselves in a forked child); 200 simulations of 2 forked
workers in a row never hung. Elsewhere (macOS, Windows) fork is unsafe and "spawn" is used: there the
call must be under the guard, and a pool broken by a missing guard is a ParameterError that says so.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import sys
import warnings
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, replace

import numpy as np
from tqdm import tqdm

from ._checks import instance_of, integer_in, nonnegative_scalar
from ._files import check_path
from .drive.follow_options import MAX_START_OFFSET_IN, MAX_START_OFFSET_RAD
from .drive.follower import follow
from .drive.sim import SimDrive
from .errors import ParameterError
from .field import Field, Goal
from .footprint import over_zone
from .geometry import uniform_disc, wrap_angle_float
from .motion.trajectory import Trajectory
from .params import IN_PER_FT, RobotParams
from .routines.game import GameState
from .routines.records import Leg, LegKind, RoutinePlan
from .shots.flight import FLYWHEEL_SPEED_ERROR_FRACTION, ball_pass, scored
from .shots.moving import release_state_unchecked

ENCODER_NOISE_TICKS = 1.0
"""ASSUMPTION: std of the dead-wheel reading noise (ticks, and ticks/s on the velocity readings)."""
IMU_NOISE_RAD = math.radians(0.1)
"""ASSUMPTION: std of the IMU heading noise (rad, and rad/s on the rate)."""
BATTERY_SAG_VOLTS_PER_POWER = 0.1
"""ASSUMPTION: battery sag per unit of summed wheel power (V); 0.4 V at full power on all four wheels."""
MAX_RUNS = 100_000
MAX_WORKERS = 256
MAX_CHUNK_RUNS = 8
"""Most runs a worker takes at a time, so that the progress bar and its estimate move every second or so."""
_MAX_MISMATCH = 0.9  # kV and kA must stay positive


@dataclass(frozen=True)
class Spread:
    """p50, p95 and the maximum of a per-run quantity (its unit is the report field's)."""

    p50: float
    p95: float
    max: float

    @classmethod
    def of(cls, values: list[float]) -> Spread:
        v = np.asarray(values, dtype=float)
        return cls(float(np.percentile(v, 50)), float(np.percentile(v, 95)), float(v.max()))


@dataclass(frozen=True)
class RunResult:
    """One run.

    Attributes:
        kv_scale, ka_scale: the true robot's k_V and k_A over the tuned ones; battery_volts: resting (V).
        start_error_field: (dx_in, dy_in, dheading_rad) of the true start from the planned one.
        max_tracking_error_in: the follow's max |target - true| position (in).
        end_position_error_in, end_heading_error_rad: the true end pose against the plan's end.
        duration_s: the follow's duration, to the settle test passing or the timeout (s).
        settled: the follow settled.
        scored: per shot, per artifact, whether it scored.
        leaves: the true end footprint is off every launch zone.
        score: the game's points for what went in (module doc).
    """

    kv_scale: float
    ka_scale: float
    battery_volts: float
    start_error_field: tuple[float, float, float]
    max_tracking_error_in: float
    end_position_error_in: float
    end_heading_error_rad: float
    duration_s: float
    settled: bool
    scored: tuple[tuple[bool, ...], ...]
    leaves: bool
    score: float


@dataclass(frozen=True)
class MonteCarloReport:
    """What :func:`simulate` found over ``runs`` runs (module doc for the model).

    Attributes:
        runs, seed, mismatch: as given.
        max_tracking_error_in, end_position_error_in: per-run spreads (in).
        end_heading_error_rad: per-run spread of |end heading error| (rad).
        total_time_s: spread of the follows' durations (s).
        shot_probability: per shot of the plan, the fraction of its artifacts scored over all runs.
        expected_score: mean points per run; leave_probability: fraction of runs that end off the zones.
        settled_fraction: fraction of runs whose follow settled.
        results: every :class:`RunResult`, in run order.
    """

    runs: int
    seed: int
    mismatch: float
    max_tracking_error_in: Spread
    end_position_error_in: Spread
    end_heading_error_rad: Spread
    total_time_s: Spread
    shot_probability: tuple[float, ...]
    expected_score: float
    leave_probability: float
    settled_fraction: float
    results: tuple[RunResult, ...]

    @property
    def worst_run(self) -> int:
        """The index of the run with the largest tracking error."""
        return int(np.argmax([r.max_tracking_error_in for r in self.results]))


@dataclass(frozen=True)
class _Setup:
    """Everything a run needs, picklable (sent to worker processes)."""

    trajectory: Trajectory
    field: Field
    goal: Goal
    release_s: tuple[tuple[float, ...], ...]
    planned_ticks_per_s: tuple[tuple[float, ...], ...]
    mismatch: float
    noise: bool
    battery_volts_range: tuple[float, float]
    start_error_in: float
    start_error_rad: float
    flywheel_speed_error_fraction: float
    legs: tuple[Leg, ...]
    motif: str | None


def _true_robot(robot: RobotParams, kv_scale: float, ka_scale: float) -> RobotParams:
    ff = robot.feedforward
    return replace(
        robot,
        feedforward=replace(
            ff,
            kv_volts_per_tick_per_s=ff.kv_volts_per_tick_per_s * kv_scale,
            ka_volts_per_tick_per_s2=ff.ka_volts_per_tick_per_s2 * ka_scale,
        ),
    )


def _run(setup: _Setup, seed_seq: np.random.SeedSequence, keep_log: bool = False):
    """One run (module doc); a top-level function so that a spawned worker can call it. Returns its
    :class:`RunResult`, and with ``keep_log`` also the run's FollowLog."""
    rng = np.random.default_rng(seed_seq)
    traj = setup.trajectory
    robot = traj.robot
    m = setup.mismatch
    kv_scale, ka_scale = (float(x) for x in rng.uniform(1.0 - m, 1.0 + m, size=2))
    battery = float(rng.uniform(*setup.battery_volts_range))
    start_xy = uniform_disc(rng, 1, setup.start_error_in)[0]
    start_error = (*start_xy, float(rng.uniform(-setup.start_error_rad, setup.start_error_rad)))
    sim_seed = int(rng.integers(2**63))
    planned_start = traj.start_pose_field
    drive = SimDrive(
        _true_robot(robot, kv_scale, ka_scale),
        initial_pose_field=planned_start + np.array(start_error),
        battery_volts=battery,
        battery_sag_volts_per_power=BATTERY_SAG_VOLTS_PER_POWER if setup.noise else 0.0,
        encoder_noise_ticks=ENCODER_NOISE_TICKS if setup.noise else 0.0,
        imu_noise_rad=IMU_NOISE_RAD if setup.noise else 0.0,
        seed=sim_seed,
    )
    releases_s = [t for times in setup.release_s for t in times]
    log = follow(traj, drive, initial_pose_field=planned_start, releases_s=releases_s)

    t = log.time_s
    pose = log.true_pose_field
    shooter = robot.shooter
    aim_ft = np.asarray(setup.goal.aim_xy_in) / IN_PER_FT
    fired = iter(log.releases)
    scored_shots = []
    for times, ticks in zip(setup.release_s, setup.planned_ticks_per_s, strict=True):
        volley = [next(fired) for _ in times]
        at = np.array([r.true_pose_field for r in volley]).reshape(-1, 3)
        v = np.array([r.true_vel_field for r in volley]).reshape(-1, 3)
        spread = setup.flywheel_speed_error_fraction if setup.noise else 0.0
        error = rng.standard_normal(len(times)) * spread
        released = release_state_unchecked(at, v, np.asarray(ticks) * (1.0 + error), shooter)
        passed = ball_pass(
            released.launcher_xy_ft,
            at[:, 2],
            np.asarray(released.speed_ft_s),
            aim_ft,
            vel_field_ft_s=released.launcher_vel_in_per_s / IN_PER_FT,
            shooter=shooter,
        )
        scored_shots.append(tuple(bool(s) for s in np.atleast_1d(scored(passed, setup.goal, shooter))))

    end = pose[-1]
    planned_end = traj.end_pose_field
    heading_error = wrap_angle_float(float(end[2] - planned_end[2]))
    leaves = not any(
        bool(over_zone(end, zone.polygon, robot, "footprint")[0]) for zone in setup.field.launch_zones
    )
    score = _game_points(setup, scored_shots, leaves)
    result = RunResult(
        kv_scale,
        ka_scale,
        battery,
        start_error,
        float(log.metrics.max_position_error_in),
        float(np.hypot(*(end[:2] - planned_end[:2]))),
        heading_error,
        float(t[-1]),
        bool(log.settled),
        tuple(scored_shots),
        leaves,
        float(score),
    )
    return (result, log) if keep_log else result


def _game_points(setup: _Setup, scored_shots: list[tuple[bool, ...]], leaves: bool) -> int:
    """The run's points: the plan's volleys and gate visits replayed with what went in (module doc)."""
    state, shots = GameState(), iter(scored_shots)
    capacity = setup.field.rules.ramp_capacity
    for leg in setup.legs:
        if leg.kind is LegKind.GATE:
            state = state.released()
        elif leg.volley is not None:
            colours = leg.volley.colours
            state = replace(state, held=colours).launch(
                len(colours), capacity, leg.index, leg.label, next(shots)
            )
    return state.score(setup.field.points, setup.motif, leaves).total


def _run_star(args: tuple[_Setup, np.random.SeedSequence]) -> RunResult:
    return _run(*args)


def simulate(
    plan: RoutinePlan,
    *,
    runs: int = 100,
    seed: int = 0,
    mismatch: float = 0.10,
    workers: int = 1,
    start_error_in: float = 1.0,
    start_error_deg: float = 2.0,
    noise: bool = True,
    battery_volts_range: tuple[float, float] = (11.5, 12.5),
    flywheel_speed_error_fraction: float = FLYWHEEL_SPEED_ERROR_FRACTION,
    progress: bool = False,
    worst_run_wpilog: str | os.PathLike | None = None,
) -> MonteCarloReport:
    """Follow ``plan`` ``runs`` times on drawn robots and fly every artifact (module doc for the model).

    Args:
        plan: a planned routine (:func:`~basebot_plan.routines.planner.plan_routine`).
        runs: how many runs, in [1, :data:`MAX_RUNS`].
        seed: the root of ``SeedSequence(seed).spawn(runs)``; the same seed gives the same report exactly.
        mismatch: k_V and k_A of the true robot are each scaled by U(1 - mismatch, 1 + mismatch), in [0, 0.9].
        workers: processes (1 = in this process); > 1 uses a process pool, forked on Linux (no
            ``__main__`` guard needed), spawned elsewhere (module doc, "Workers"); the report does not depend
            on it. In [1, :data:`MAX_WORKERS`].
        start_error_in: radius of the uniform start position error (in), in [0, 1] (``follow``'s limit).
        start_error_deg: half-width of the uniform start heading error (deg), in [0, 2].
        noise: False turns off sensor noise, battery sag and the flywheel speed error.
        battery_volts_range: (low, high) of the uniform resting battery voltage (V), 7 < low <= high < 15.
        flywheel_speed_error_fraction: relative std of the flywheel speed at release, in [0, 0.5].
        progress: show a progress bar of the runs on stderr, with the time left (tqdm).
        worst_run_wpilog: write the worst run (largest tracking error, :attr:`MonteCarloReport.worst_run`)
            as a WPILOG here: the plan and that run's simulated true and estimated poses
            (:func:`~basebot_plan.outputs.wpilog.export_wpilog`; the run is replayed from its seed).

    Returns:
        A :class:`MonteCarloReport`.

    Raises:
        ParameterError: a bad argument, a plan whose shot has no ``"feed"`` part, or (where workers are
            spawned) a process pool broken because the calling script has no ``__main__`` guard.
    """
    plan = instance_of(plan, RoutinePlan, "plan")
    runs = integer_in(runs, "runs", 1, MAX_RUNS)
    seed = integer_in(seed, "seed", 0, 2**63 - 1)
    workers = integer_in(workers, "workers", 1, MAX_WORKERS)
    mismatch = _bounded(mismatch, "mismatch", _MAX_MISMATCH)
    start_error_in = _bounded(start_error_in, "start_error_in", MAX_START_OFFSET_IN)
    start_error_rad = math.radians(
        _bounded(start_error_deg, "start_error_deg", math.degrees(MAX_START_OFFSET_RAD))
    )
    speed_error = _bounded(flywheel_speed_error_fraction, "flywheel_speed_error_fraction", 0.5)
    if not isinstance(noise, bool):
        raise ParameterError(f"noise must be True or False, got {noise!r}")
    lo, hi = (float(v) for v in battery_volts_range)
    if not 7.0 < lo <= hi < 15.0:
        raise ParameterError(
            f"battery_volts_range must be (low, high) with 7 < low <= high < 15, got {battery_volts_range!r}"
        )

    setup = _Setup(
        plan.trajectory,
        plan.field,
        plan.field.goal(plan.routine.alliance),
        tuple(shot.release_s for shot in plan.shots),
        tuple(shot.release_ticks_per_s for shot in plan.shots),
        mismatch,
        noise,
        (lo, hi),
        start_error_in,
        start_error_rad * (1.0 - 1e-9),  # stay inside follow's start check after rounding
        speed_error,
        plan.timeline,
        plan.routine.motif,
    )
    if worst_run_wpilog is not None:
        worst_run_wpilog = check_path(worst_run_wpilog, "worst_run_wpilog")  # checked before the runs
    seeds = np.random.SeedSequence(seed).spawn(runs)
    if workers == 1:
        with _bar(runs, progress) as bar:
            results = []
            for s in seeds:
                results.append(_run(setup, s))
                bar.update()
    else:
        results = _pool_runs(setup, seeds, workers, progress)
    report = _report(results, runs, seed, mismatch, len(plan.shots))
    if worst_run_wpilog is not None:
        from .outputs.wpilog import export_wpilog

        _, log = _run(setup, seeds[report.worst_run], keep_log=True)
        export_wpilog(plan, worst_run_wpilog, follow_log=log)
    return report


class _Bar(tqdm):
    monitor_interval = 0  # no monitor thread: the pool's workers are forked from this process


def _bar(runs: int, progress: bool) -> tqdm:
    return _Bar(total=runs, desc="simulated runs", unit="run", disable=not progress, file=sys.stderr)


def _pool_runs(
    setup: _Setup, seeds: list[np.random.SeedSequence], workers: int, progress: bool
) -> list[RunResult]:
    """The runs on ``workers`` processes, in run order (module doc, "Workers")."""
    method = "fork" if sys.platform == "linux" else "spawn"
    chunk = max(1, min(len(seeds) // (4 * workers), MAX_CHUNK_RUNS))
    sys.stdout.flush()  # a forked worker flushes its copy of what is buffered when it ends
    sys.stderr.flush()
    results = []
    try:
        with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context(method)) as pool:
            with warnings.catch_warnings():
                # Python >= 3.12 warns on any fork of a process with threads; ours are idle BLAS pools
                warnings.filterwarnings("ignore", "This process .* is multi-threaded", DeprecationWarning)
                runs = pool.map(_run_star, [(setup, s) for s in seeds], chunksize=chunk)  # forks here
            with _bar(len(seeds), progress) as bar:
                for result in runs:
                    results.append(result)
                    bar.update()
    except BrokenProcessPool as exc:
        if method == "fork":
            raise
        raise ParameterError(
            f"simulate(workers={workers}) lost its worker processes: with the {method!r} start method each "
            'worker runs the calling script again; call simulate under `if __name__ == "__main__":` or '
            "pass workers=1"
        ) from exc
    return results


def _bounded(value: object, name: str, upper: float) -> float:
    v = nonnegative_scalar(value, name)
    if v > upper:
        raise ParameterError(f"{name} must be in [0, {upper:g}], got {v:g}")
    return v


def _report(results: list[RunResult], runs: int, seed: int, mismatch: float, shots: int) -> MonteCarloReport:
    # a shot of 0 artifacts (the robot held none) has no probability
    probability = tuple(
        float(np.mean([b for r in results for b in r.scored[i]])) if results[0].scored[i] else float("nan")
        for i in range(shots)
    )
    return MonteCarloReport(
        runs,
        seed,
        mismatch,
        Spread.of([r.max_tracking_error_in for r in results]),
        Spread.of([r.end_position_error_in for r in results]),
        Spread.of([abs(r.end_heading_error_rad) for r in results]),
        Spread.of([r.duration_s for r in results]),
        probability,
        float(np.mean([r.score for r in results])),
        float(np.mean([r.leaves for r in results])),
        float(np.mean([r.settled for r in results])),
        tuple(results),
    )
