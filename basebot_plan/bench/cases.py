"""The benchmark's cases (:data:`CASES`), in the table's order: the ballistics, ruckig moves,
validation, toppra, the shot planner, routines, exports, Monte Carlo, feasibility, following, tuning,
the free-path optimizer and the command's start-up.

Each setup builds its inputs once and returns (run, baseline). Keep imports inside the setups so
`basebot-plan bench --case NAME` pays only for what it runs.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from pathlib import Path

import numpy as np

from .measure import BenchCase


def _launch_speed_1m() -> tuple[Callable[[], object], Callable[[], object]]:
    from ..params import ShooterParams
    from ..robot.ballistics import flywheel_ticks_per_s, launch_speed_ft_s, ticks_expr

    shooter = ShooterParams()
    distance_ft = np.linspace(4.0, 14.0, 1_000_000)

    def run() -> object:
        return flywheel_ticks_per_s(launch_speed_ft_s(distance_ft, shooter=shooter), shooter=shooter)

    def baseline() -> object:  # the same formula on the raw array, without the checks
        return ticks_expr(distance_ft, shooter.target_height_ft, shooter)

    return run, baseline


def _bare_ruckig(inputs: dict[str, list[float]]) -> Callable[[], object]:
    """A bare ruckig calculate call on the same inputs (the baseline of the move rows)."""
    import ruckig

    dofs = len(inputs["target_position"])
    inp = ruckig.InputParameter(dofs)
    for name, value in inputs.items():
        setattr(inp, name, value)
    otg, traj = ruckig.Ruckig(dofs), ruckig.Trajectory(dofs)
    return lambda: otg.calculate(inp, traj)


def _ruckig_turn() -> tuple[Callable[[], object], Callable[[], object]]:
    from ..motion.moves import max_turn_rate_rad_per_s, turn
    from ..params import RobotParams

    robot = RobotParams()
    limits = robot.limits
    pose = np.array([10.0, -20.0, 0.3])

    def run() -> object:
        return turn(pose, 2.5, robot=robot)

    return run, _bare_ruckig(
        {
            "current_position": [0.3],
            "target_position": [2.5],
            "max_velocity": [max_turn_rate_rad_per_s(limits, robot)],
            "max_acceleration": [limits.max_angular_accel_rad_per_s2],
            "max_jerk": [limits.max_angular_jerk_rad_per_s3],
        }
    )


def _ruckig_move() -> tuple[Callable[[], object], Callable[[], object]]:
    from ..motion.moves import move_to
    from ..params import RobotParams

    robot = RobotParams()
    start, target = np.array([-12.0, -63.0, 1.57]), np.array([-12.0, 12.0, 2.36])
    vel = np.array([5.0, 10.0, 0.2])

    def run() -> object:
        return move_to(start, target, current_vel_field=vel, robot=robot)

    return run, _bare_ruckig(
        {
            "current_position": [-12.0, -63.0, 1.57],
            "current_velocity": [5.0, 10.0, 0.2],
            "target_position": [-12.0, 12.0, 2.36],
            "max_velocity": [20.0, 20.0, 1.0],
            "max_acceleration": [21.0, 21.0, 3.1],
            "min_acceleration": [-21.0, -21.0, -3.1],
            "max_jerk": [280.0, 280.0, 12.0],
        }
    )


def _validate_5s() -> tuple[Callable[[], object], None]:
    from ..motion.moves import move_to, turn
    from ..motion.trajectory import Trajectory
    from ..motion.validation import validate
    from ..params import RobotParams

    robot = RobotParams()
    first = move_to([-48.0, -48.0, 0.0], [0.0, -12.0, 1.0], robot=robot)
    second = turn(first.end_pose_field, -1.0, robot=robot)
    third = move_to(second.end_pose_field, [24.0, 24.0, 0.5], robot=robot)
    traj = first.then(second, third)
    traj = traj.then(Trajectory.hold(traj.end_pose_field, max(5.0 - traj.duration, 0.0), robot=robot))

    def run() -> object:
        return validate(traj)

    return run, None


def _shot_solve() -> tuple[Callable[[], object], Callable[[], object]]:
    from ..shots.planner import ShotPlanner

    planner = ShotPlanner()
    ipopt = ShotPlanner(solver="ipopt")
    start = np.array([-40.0, -40.0, 0.0])
    return (lambda: planner.plan(start)), (lambda: ipopt.plan(start))


def _plan_shot_default() -> tuple[Callable[[], object], Callable[[], object]]:
    from ..shots.planner import ShotPlanner, plan_shot

    start = np.array([-40.0, -40.0, 0.0])
    planner = ShotPlanner()
    return (lambda: plan_shot(start)), (lambda: planner.plan(start))


def _routine() -> tuple[Callable[[], object], None]:
    from ..field import load_field
    from ..routines.planner import plan_routine
    from ..routines.routine_file import load_routine

    field = load_field()
    routine = load_routine(field=field)
    return (lambda: plan_routine(routine, field=field)), None


def _routine_followed() -> tuple[Callable[[], object], None]:
    from ..field import load_field
    from ..routines.planner import plan_routine
    from ..routines.routine_file import load_routine

    field = load_field()
    routine = load_routine(field=field)
    return (lambda: plan_routine(routine, field=field).follow()), None


def _export(fmt: str) -> Callable[[], tuple[Callable[[], object], None]]:
    def setup() -> tuple[Callable[[], object], None]:
        from ..outputs.table import export_table
        from ..robot_code.pedro import export_pedro
        from ..robot_code.roadrunner import export_roadrunner
        from ..routines.planner import plan_routine
        from ..routines.routine_file import load_routine

        plan = plan_routine(load_routine())
        folder = _scratch(f"export-{fmt}")
        if fmt == "pedro":
            return (lambda: export_pedro(plan, folder / "BasebotAuto.java")), None
        if fmt == "wpilog":
            from ..outputs.wpilog import export_wpilog

            return (lambda: export_wpilog(plan, folder / "plan.wpilog")), None
        if fmt.startswith("roadrunner"):
            form = "sampled" if fmt.endswith("sampled") else "builder"
            return (lambda: export_roadrunner(plan, folder / "BasebotAuto.java", form=form)), None
        return (lambda: export_table(plan, folder / f"plan.{fmt}")), None

    return setup


def _monte_carlo_100() -> tuple[Callable[[], object], None]:
    from ..routines.planner import plan_routine
    from ..routines.routine_file import load_routine
    from ..simulate import simulate

    plan = plan_routine(load_routine())
    return (lambda: simulate(plan, runs=100, seed=0, workers=2)), None


def _compose_goal_side() -> tuple[Callable[[], object], None]:
    from ..compose import compose
    from ..field import load_field

    field = load_field()
    return (lambda: compose(field, None, "red", "goal_side", motif="GPP", workers=2)), None


def _feasibility_map_200() -> tuple[Callable[[], object], None]:
    from ..field import load_field
    from ..shots.feasibility import feasibility_map

    field = load_field()
    goal = field.goal("red")
    return (lambda: feasibility_map(field, goal, nx=200, ny=200)), None


def _feasible_interval() -> tuple[Callable[[], object], None]:
    from ..params import ShooterParams
    from ..shots.feasibility import feasible_distance_interval

    shooter = ShooterParams()
    return (lambda: feasible_distance_interval(shooter=shooter)), None


def _follow_30s() -> tuple[Callable[[], object], Callable[[], object]]:
    import math

    from ..drive.follower import follow
    from ..drive.sim import SimDrive
    from ..motion.timing import plan_path
    from ..motion.trajectory import Trajectory

    corners = [(0.0, 0.0, 0.0), (48.0, 0.0, math.pi / 2), (48.0, 48.0, math.pi), (0.0, 48.0, -math.pi / 2)]
    legs = [plan_path(np.array([corners[i], corners[(i + 1) % 4]])) for i in range(4)]
    pieces: list[Trajectory] = []
    while sum(p.duration for p in pieces) + legs[len(pieces) % 4].duration < 30.0:
        pieces.append(legs[len(pieces) % 4])
    pieces.append(Trajectory.hold(pieces[-1].end_pose_field, 30.0 - sum(p.duration for p in pieces)))
    routine = pieces[0].then(*pieces[1:])
    loops = round(30.0 * 50.0) + 1

    def run() -> object:
        return follow(routine, SimDrive(), loop_hz=50.0, timeout_after_end_s=0.0)

    def baseline() -> object:
        sim = SimDrive()
        for k in range(loops):
            sim.wait_until(k / 50.0)
            sim.read()
            sim.write(np.zeros(4))
        return sim

    return run, baseline


def _toppra_5_waypoints() -> tuple[Callable[[], object], Callable[[], object]]:
    from ..motion.constraints import default_constraints
    from ..motion.paths import make_path
    from ..motion.standard_paths import STANDARD_PATHS
    from ..motion.timing import time_path, time_piece

    (five,) = [p for p in STANDARD_PATHS if p.name.startswith("5 waypoints")]
    path = make_path(np.array(five.waypoints))
    constraints = default_constraints()
    dense_grid = np.linspace(0.0, path.length_in, 2001)

    def run() -> object:
        return time_path(path, constraints)

    def baseline() -> object:
        return time_piece(path, constraints, 0.0, path.length_in, grid=dense_grid)

    return run, baseline


TUNE_SAMPLES = 10_000
"""The size of the tuning files the bench fits (the issue's 10,000 samples)."""


@functools.cache
def _scratch_root() -> Path:
    """One scratch folder for every case's files, removed when the process exits."""
    import atexit
    import tempfile

    holder = tempfile.TemporaryDirectory(prefix="basebot-bench-")
    atexit.register(holder.cleanup)
    return Path(holder.name)


def _scratch(name: str) -> Path:
    """A subfolder ``name`` of the bench's scratch folder (made if missing)."""
    folder = _scratch_root() / name
    folder.mkdir(exist_ok=True)
    return folder


@functools.cache
def _ramp_file(kind: str) -> Path:
    """A simulated ramp log of about :data:`TUNE_SAMPLES` samples (20 s at 500 Hz: the forward ramp
    reaches its cap at 9 s), written once per run in the bench's scratch folder."""
    from ..tune.ramp_sim import simulate_ramp, write_ramp_json

    return write_ramp_json(
        _scratch("tune") / f"{kind}.json", simulate_ramp(kind, duration_s=20.0, loop_hz=500.0, seed=1)
    )


def _tune_ramp(kind: str) -> Callable[[], tuple[Callable[[], object], Callable[[], object]]]:
    """Read a ramp file and fit it; the baseline is json.loads of the same file."""

    def setup() -> tuple[Callable[[], object], Callable[[], object]]:
        import json

        from ..params import RobotParams
        from ..tune import fit_angular, fit_forward, fit_ka_step, fit_lateral, read_ramp_log

        robot = RobotParams()
        path = _ramp_file("forward-ramp" if kind == "kA" else kind)
        ipt = robot.drive.in_per_tick
        fits = {
            "forward-ramp": fit_forward,
            "kA": fit_ka_step,
            "lateral-ramp": lambda log: fit_lateral(log, robot.feedforward, in_per_tick=ipt),
            "angular-ramp": lambda log: fit_angular(log, robot.feedforward, in_per_tick=ipt),
        }
        fit = fits[kind]
        return (lambda: fit(read_ramp_log(path))), (lambda: json.loads(path.read_text()))

    return setup


def _tune_flight_log() -> tuple[Callable[[], object], None]:
    """kS, kV, kA from a decoded FlightRecorder log of 10,000 loops (TWO_DEAD_WHEEL_INPUTS and
    MECANUM_COMMAND every 20 ms) of SimDrive driving back and forth with stepped powers."""
    from ..drive.drive_log import mecanum_command_message, two_dead_wheel_message
    from ..drive.flight_recorder import FlightRecorderLog
    from ..drive.sim import SimDrive
    from ..tune.ka import fit_feedforward_flight_log

    sim = SimDrive(initial_pose_field=np.zeros(3), encoder_noise_ticks=1.0, seed=2)
    inputs, commands = [], []
    for k in range(TUNE_SAMPLES):
        t_ns = 20_000_000 * k
        reading = sim.read()
        inputs.append(two_dead_wheel_message(t_ns, reading))
        power = 0.5 * (1 if (k // 40) % 2 == 0 else -1) * (0.6 + 0.4 * ((k // 80) % 2))
        commands.append(mecanum_command_message(t_ns + 1_000_000, reading.battery_volts, [power] * 4))
        sim.write(np.full(4, power))
        sim.wait_until(0.02 * (k + 1))
    log = FlightRecorderLog(
        revision=1, schemas={}, messages={"TWO_DEAD_WHEEL_INPUTS": inputs, "MECANUM_COMMAND": commands}
    )
    return (lambda: fit_feedforward_flight_log(log)), None


def _tune_limelight() -> tuple[Callable[[], object], None]:
    """A, B, C from a 10,000-row Limelight CSV (read and fitted)."""
    from ..tune.limelight import fit_limelight

    rng = np.random.default_rng(3)
    ta = rng.uniform(0.2, 3.0, TUNE_SAMPLES)
    speed = 0.25 * np.exp(-0.9 * ta) + 0.48 + rng.normal(0.0, 0.002, ta.size)
    path = _scratch("tune") / "limelight.csv"
    path.write_text(
        "ta_percent,speed\n"
        + "".join(f"{a!r},{v!r}\n" for a, v in zip(ta.tolist(), speed.tolist(), strict=True))
    )
    return (lambda: fit_limelight(path)), None


def _tune_feedback() -> tuple[Callable[[], object], None]:
    from ..tune.feedback import tune_feedback

    return (lambda: tune_feedback(paths=())), None


def _optimal_leg(mode: str) -> Callable[[], tuple[Callable[[], object], Callable[[], object]]]:
    """The 3.1 s leg from the wall to the shooting spot (-12, -63, 90 deg) -> (-12, 12, 135 deg) with the
    field, solved by optimize_path: ``"cold"`` (the problem built and solved: the cache of built problems
    emptied first), ``"shape"`` (a second leg of the same shape, 4 in and 0.1 rad off at the end: the
    built problem reused, solved from its seed) or ``"warm"`` (warm-started from a solution of the leg
    1 in off: a re-plan); the baseline is plan_path on the same leg."""

    def setup() -> tuple[Callable[[], object], Callable[[], object]]:
        import math

        from ..field import load_field
        from ..motion import optimal
        from ..motion.timing import plan_path

        field = load_field()
        leg = np.array([[-12.0, -63.0, math.pi / 2], [-12.0, 12.0, 0.75 * math.pi]])
        baseline = lambda: plan_path(leg, field=field)  # noqa: E731
        if mode == "cold":

            def cold():
                optimal._BUILT.clear()
                return optimal.optimize_path(leg, field=field)

            return cold, baseline
        first = optimal.optimize_path(leg, field=field)
        if mode == "shape":
            other = leg + [[0.0, 0.0, 0.0], [4.0, 0.0, -0.1]]
            return (lambda: optimal.optimize_path(other, field=field, knots=first.knots)), baseline
        moved = leg + [[1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
        return (lambda: optimal.optimize_path(moved, field=field, warm_start=first)), baseline

    return setup


def _command(*argv: str) -> tuple[Callable[[], object], Callable[[], object]]:
    """A fresh interpreter running ``argv`` (``basebot-plan ...`` or ``python ...``), timed as a whole
    process; the baseline is ``python -c pass``, the interpreter's own start-up."""
    import subprocess
    import sys
    from pathlib import Path

    if argv[0] == "basebot-plan":
        script = Path(sys.executable).with_name("basebot-plan")
        entry = [str(script)] if script.exists() else [sys.executable, "-m", "basebot_plan"]
        command = [*entry, *argv[1:]]
    else:
        command = [sys.executable, *argv[1:]]

    def run_quietly(cmd: list[str]) -> Callable[[], object]:
        return lambda: subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    return run_quietly(command), run_quietly([sys.executable, "-c", "pass"])


CASES: list[BenchCase] = [
    BenchCase(
        "launch speed + ticks/s, 1e6 distances",
        _launch_speed_1m,
        target_s=0.050,
        baseline_name="the same formula in bare numpy, no checks",
        target_from="docs/design.md §8",
    ),
    BenchCase(
        "ruckig turn (moves.turn)",
        _ruckig_turn,
        target_s=0.2e-3,
        baseline_name="a bare ruckig calculate call, 1 DOF",
        target_from="docs/design.md §8",
    ),
    BenchCase(
        "ruckig point-to-point move (moves.move_to)",
        _ruckig_move,
        target_s=0.2e-3,
        baseline_name="a bare ruckig calculate call, 3 DOF",
        target_from="docs/design.md §8",
    ),
    BenchCase(
        "validate a 5 s trajectory (1 ms samples)",
        _validate_5s,
        target_s=0.020,
        target_from="docs/design.md §8",
    ),
    BenchCase(
        "toppra timing of a 5-waypoint path (time_path, adaptive grid + slip check)",
        _toppra_5_waypoints,
        target_s=0.003,
        baseline_name="the same path on a uniform 2001-point grid (the dense reference)",
        target_from="issue 24",
    ),
    BenchCase(
        "shot pose solve, both zones, after the build (plan_shot)",
        _shot_solve,
        target_s=0.002,
        baseline_name="the same planner with IPOPT instead of sqpmethod/DAQP",
        target_from="issue 24",
    ),
    BenchCase(
        "plan_shot(pose) with default arguments, after the first call (cached planner)",
        _plan_shot_default,
        target_s=0.005,
        baseline_name="ShotPlanner.plan on a planner the caller built and kept",
        target_from="issue 8",
    ),
    BenchCase(
        "the default routine planned end to end (plan_routine, no follow)",
        _routine,
        target_s=0.5,
        target_from="issue 8",
        max_repeats=10,
    ),
    BenchCase(
        "the default routine planned and followed on SimDrive (plan_routine + .follow())",
        _routine_followed,
        target_s=1.0,
        target_from="issue 8",
        max_repeats=10,
    ),
    *(
        BenchCase(
            f"export the default routine plan: {fmt}", _export(fmt), target_s=0.2, target_from="issue 9"
        )
        for fmt in ("csv", "json", "pedro", "roadrunner", "roadrunner-sampled", "wpilog")
    ),
    BenchCase(
        "100 Monte Carlo runs of the default routine, 2 workers (simulate)",
        _monte_carlo_100,
        target_s=10.0,
        target_from="issue 9",
        max_repeats=1,
        warm_up=False,
    ),
    BenchCase(
        "compose the best routine from red goal_side, every source, 2 workers (compose + its check)",
        _compose_goal_side,
        target_s=60.0,
        target_from="issue 19",
        max_repeats=1,
        warm_up=False,
    ),
    BenchCase(
        "feasibility map 200 x 200", _feasibility_map_200, target_s=0.050, target_from="docs/design.md §8"
    ),
    BenchCase(
        "feasible distance interval (closed form)",
        _feasible_interval,
        target_s=0.002,
        target_from="docs/design.md §8",
    ),
    *(
        BenchCase(
            f"tune: read and fit a 10,000-sample {name}",
            _tune_ramp(kind),
            target_s=0.1,
            baseline_name="json.loads of the same file",
            target_from="issue 12",
        )
        for name, kind in (
            ("forward ramp (fit_forward)", "forward-ramp"),
            ("forward ramp for kA (fit_ka_step)", "kA"),
            ("lateral ramp (fit_lateral)", "lateral-ramp"),
            ("angular ramp (fit_angular)", "angular-ramp"),
        )
    ),
    BenchCase(
        "tune: kS, kV, kA from a decoded 10,000-loop FlightRecorder log (fit_feedforward_flight_log)",
        _tune_flight_log,
        target_s=0.1,
        target_from="issue 12",
    ),
    BenchCase(
        "tune: the Limelight curve from a 10,000-row CSV (fit_limelight)",
        _tune_limelight,
        target_s=0.1,
        target_from="issue 12",
    ),
    BenchCase(
        "tune: the feedback-gain search alone, three axes (tune_feedback, no paths)",
        _tune_feedback,
        target_s=10.0,
        target_from="issue 12",
        max_repeats=3,
    ),
    BenchCase(
        "free path (optimize_path) of a 3.1 s leg with the field, cold: built and solved",
        _optimal_leg("cold"),
        target_s=0.6,
        baseline_name="plan_path on the same leg",
        target_from="issue 24",
        max_repeats=10,
    ),
    BenchCase(
        "free path (optimize_path), a second leg of the same shape: the built problem reused",
        _optimal_leg("shape"),
        target_s=0.1,
        baseline_name="plan_path on the same leg",
        target_from="issue 24",
        max_repeats=10,
    ),
    BenchCase(
        "free path (optimize_path) of a 3.1 s leg, re-planned 1 in off, warm-started",
        _optimal_leg("warm"),
        target_s=0.3,
        baseline_name="plan_path on the same leg",
        target_from="issue 13",
        max_repeats=20,
    ),
    BenchCase(
        "follow a 30 s routine on SimDrive at 50 Hz (>= 300x real time)",
        _follow_30s,
        target_s=0.100,
        baseline_name="SimDrive alone: 1501 steps of wait_until + read + write(zeros)",
        target_from="issue 24",
    ),
    *(
        BenchCase(
            f"process: {name}",
            lambda argv=argv: _command(*argv),
            target_s=target_s,
            baseline_name="python -c pass (interpreter start-up)",
            target_from=issue,
            max_repeats=5,
        )
        for name, argv, target_s, issue in (
            ('python -c "import basebot_plan"', ("python", "-c", "import basebot_plan"), 0.25, "issue 10"),
            ("basebot-plan --help", ("basebot-plan", "--help"), 0.15, "issue 24"),
            (
                "basebot-plan shot --distance-ft 10",
                ("basebot-plan", "shot", "--distance-ft", "10"),
                0.6,
                "issue 10",
            ),
            ("basebot-plan plan (the default routine)", ("basebot-plan", "plan"), 0.6, "issue 24"),
            ("basebot-plan plan --optimize", ("basebot-plan", "plan", "--optimize"), 1.2, "issue 24"),
        )
    ),
]
