"""Fuzz: every public function, constructor and CLI command, called with arguments of every kind.

Each call must return or raise a ``BasebotError`` subclass (``ParameterError`` and the rest), never
another exception, and must finish within ``TIME_BOUND_S``. The arguments mix junk (NaN, inf, None,
strings, bytes, wrong shapes and types, huge and tiny numbers, ragged lists, hostile files) with
valid objects, so that calls also get past the first check. ``HYPOTHESIS_PROFILE=thorough`` runs
thousands of calls; the summary test prints how many were made and how they ended.
"""

from __future__ import annotations

import collections
import inspect
import math
import os
import shutil
import signal
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import basebot_plan as bp
from basebot_plan import BasebotError, cli

# The fuzz calls writers too (export_table): give them copies of the sample logs in a scratch folder,
# never the repository's files.
SCRATCH = Path(tempfile.mkdtemp(prefix="basebot-fuzz-"))
for _name in ("sim_follow.csv", "sim_follow_rev0.log", "sim-forward-ramp.json", "sim-angular-ramp.json"):
    shutil.copy(Path(__file__).parent / "data" / _name, SCRATCH / _name)
TIME_BOUND_S = 30.0
THOROUGH = os.environ.get("HYPOTHESIS_PROFILE") == "thorough"
PER_TARGET = 100 if THOROUGH else 4
DATA = SCRATCH

# Documented as unchecked per-loop arithmetic: the caller checks their inputs (docs/design.md §6).
UNCHECKED = {"HolonomicController.step", "MotorFeedforward.step", "MecanumKinematics.inverse_float"}
NOT_CALLABLE = {
    "Drive",
    "Feeder",  # a Protocol, like Drive
    "PathConstraint",
    "HeadingMode",
    "Action",
    "IN_PER_FT",
    "LegKind",
}  # LegKind: an enum

OUTCOMES: collections.Counter[str] = collections.Counter()


def _public_callables():
    seen, out = set(), []
    for namespace in (bp, bp.robot, bp.shots, bp.motion, bp.routines, bp.drive, bp.tune):
        for name in namespace.__all__:
            value = getattr(namespace, name)
            if (
                name in NOT_CALLABLE
                or not callable(value)  # constants (IN_PER_FT, VELOCITY_WRAP_TICKS_PER_S, ...)
                or value in seen
                or (isinstance(value, type) and issubclass(value, Exception))
            ):
                continue
            seen.add(value)
            out.append((f"{namespace.__name__}.{name}", value))
    return out


class _Pool:
    """Valid objects to mix into the arguments (built once: some are slow to build)."""

    def __init__(self):
        self.robot = bp.RobotParams()
        self.field = bp.load_field()
        self.goal = self.field.goal("red")
        wp = np.array([[-12.0, -63.0, math.pi / 2], [-12.0, 12.0, 2.356]])
        self.traj = bp.plan_path(wp)
        self.sim = bp.SimDrive(initial_pose_field=self.traj.start_pose_field)
        self.planner = bp.shots.ShotPlanner()
        self.log = bp.drive.read_drive_csv(DATA / "sim_follow.csv")
        self.ramps = [bp.tune.read_ramp_log(DATA / f"sim-{k}-ramp.json") for k in ("forward", "angular")]
        self.values = [
            self.robot,
            self.field,
            self.goal,
            self.traj,
            self.sim,
            self.planner,
            self.log,
            wp,
            np.array([-40.0, -40.0, 0.0]),
            np.array([0.0, 0.0]),
            [1.0, 2.0, 3.0],
            bp.Face((0.0, 0.0)),
            bp.Tangent(),
            bp.motion.SpeedCap(0.0, 10.0, 20.0),
            self.robot.limits,
            self.robot.shooter,
            bp.drive.SimLimelight(self.goal.aim_xy_in),
            str(DATA / "sim_follow.csv"),
            str(DATA / "sim_follow_rev0.log"),
            str(DATA / "sim-forward-ramp.json"),
            *self.ramps,
            bp.tune.fit_forward(self.ramps[0]),
            self.robot.feedforward,
        ]
        self.methods = [
            ("Trajectory.sample", self.traj.sample),
            ("Trajectory.then", self.traj.then),
            ("Trajectory.hold", bp.Trajectory.hold),
            ("ShotPlanner.plan", self.planner.plan),
            ("SimDrive.wait_until", self.sim.wait_until),
            ("SimDrive.write", self.sim.write),
            ("Field.goal", self.field.goal),
            ("Field.zone", self.field.zone),
            ("HolonomicController.command", bp.robot.HolonomicController().command),
            ("MecanumKinematics.inverse", bp.robot.MecanumKinematics.from_drive().inverse),
            ("MecanumKinematics.forward", bp.robot.MecanumKinematics.from_drive().forward),
            ("MotorFeedforward.powers", bp.robot.MotorFeedforward.from_params().powers),
            ("MotorFeedforward.volts", bp.robot.MotorFeedforward.from_params().volts),
            ("TwoDeadWheelLocalizer.update", bp.robot.TwoDeadWheelLocalizer().update),
            ("PID.update", bp.robot.PID(1.0, 0.1, 0.01).update),
            ("ReadingMonitor.check", bp.drive.ReadingMonitor().check),
        ]


POOL = _Pool()
TARGETS = _public_callables() + POOL.methods

SPECIAL_FLOATS = [math.nan, math.inf, -math.inf, 0.0, -0.0, 5e-324, 1e-300, 1e-9, 1e12, -1e12, 1e300, -1e308]
junk_scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**15), 10**15),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(SPECIAL_FLOATS),
    st.text(max_size=6),
    st.binary(max_size=6),
    st.complex_numbers(max_magnitude=10.0),
    st.just(object()),
    st.just({}),
)
junk_arrays = st.one_of(
    hnp.arrays(
        np.float64,
        st.sampled_from([(0,), (2,), (3,), (4,), (1, 3), (2, 3), (5, 3), (3, 3), (2, 2), (0, 3)]),
        elements=st.one_of(st.floats(-200.0, 200.0), st.sampled_from(SPECIAL_FLOATS)),
    ),
    st.lists(st.one_of(st.floats(-100, 100), st.lists(st.floats(-100, 100), max_size=3)), max_size=4),
    st.lists(st.text(max_size=3), max_size=3),
    st.just(x for x in [1.0, 2.0, 3.0]),
)
values = st.one_of(junk_scalars, junk_arrays, st.sampled_from(POOL.values))


@pytest.fixture(autouse=True, scope="module")
def _in_scratch_folder():
    """Run every fuzz call from the scratch folder: a writer given a relative path writes there."""
    here = os.getcwd()
    os.chdir(SCRATCH)
    yield
    os.chdir(here)


class _TooSlow(Exception):
    pass


def _alarm(signum, frame):
    raise _TooSlow


def _call(name, fn, args, kwargs):
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, TIME_BOUND_S)
    try:
        fn(*args, **kwargs)
        OUTCOMES["returned"] += 1
    except BasebotError as exc:
        OUTCOMES[type(exc).__name__] += 1
    except _TooSlow:
        OUTCOMES["too slow"] += 1
        pytest.fail(f"{name}(*{args!r}, **{kwargs!r}) ran longer than {TIME_BOUND_S} s")
    except Exception as exc:
        OUTCOMES["other exception"] += 1
        raise AssertionError(f"{name}(*{args!r}, **{kwargs!r}) raised {type(exc).__name__}: {exc}") from exc
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)


def _arguments(fn):
    """Strategy for (args, kwargs) that fit ``fn``'s signature: every required parameter, some optional."""
    params = [
        p
        for p in inspect.signature(fn).parameters.values()
        if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
    ]
    required = [p for p in params if p.default is p.empty]
    optional = [p.name for p in params if p.default is not p.empty]
    positional = [p for p in required if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    keyword_only = [p.name for p in required if p.kind is p.KEYWORD_ONLY]
    return st.tuples(
        st.tuples(*[values for _ in positional]),
        st.fixed_dictionaries(
            {name: values for name in keyword_only},
            optional={name: values for name in optional},
        ),
    )


@pytest.mark.parametrize(("name", "fn"), TARGETS, ids=[name for name, _ in TARGETS])
@settings(suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large], max_examples=PER_TARGET)
@given(data=st.data())
def test_public_call_returns_or_raises_a_basebot_error(name, fn, data):
    args, kwargs = data.draw(_arguments(fn))
    _call(name, fn, args, kwargs)


CLI_TOKENS = st.one_of(
    st.sampled_from(
        [
            "shot",
            "feasibility",
            "path",
            "bench",
            "--json",
            "--help",
            "--version",
            "--distance-ft",
            "--height-ft",
        ]
        + ["--robot", "--field", "--alliance", "-o", "-w", "--heading", "--case", "--repeats", "red", "blue"]
        + [
            "10",
            "-3",
            "nan",
            "inf",
            "1e300",
            "0",
            "map.png",
            "map.xyz",
            "0,0,0",
            "30,0,90",
            "1,2",
            "face-red",
        ]
        + [str(DATA / "sim_follow.csv"), "/nonexistent.toml", "-w=0,0,1e300"]
    ),
    st.text(max_size=8),
)


@settings(
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
    max_examples=25 * PER_TARGET,
)
@given(argv=st.lists(CLI_TOKENS, max_size=6))
def test_cli_returns_a_status_for_any_command_line(argv, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    argv = [a for a in argv if a != "bench"]  # the benchmark is timed, not fuzzed (tests/test_bench.py)
    try:
        _call("basebot-plan", cli.main, (argv,), {})
    except SystemExit as exc:  # argparse: --help, --version (0) and malformed command lines (2)
        assert exc.code in (0, 2), exc.code
    capsys.readouterr()


HOSTILE_PREFIXES = [b"", b"RR", b"RR\x00\x00", b"RR\x00\x01", b"\xff\xfe", b"[shooter]\n", b"t,par_ticks\n"]


@settings(
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
    max_examples=10 * PER_TARGET,
)
@given(
    prefix=st.sampled_from(HOSTILE_PREFIXES),
    body=st.binary(max_size=64),
    suffix=st.sampled_from(["", ".toml", ".csv", ".log"]),
)
def test_hostile_files_are_refused_with_a_basebot_error(prefix, body, suffix, tmp_path):
    path = tmp_path / f"hostile{suffix}"
    path.write_bytes(prefix + body)
    for name, reader in (
        ("load_robot", bp.load_robot),
        ("load_field", bp.load_field),
        ("read_flight_recorder_log", bp.drive.read_flight_recorder_log),
        ("read_drive_csv", bp.drive.read_drive_csv),
    ):
        _call(name, reader, (path,), {})
    _call("read_flight_recorder_log", bp.drive.read_flight_recorder_log, (prefix + body,), {})


def test_zz_summary(capsys):
    # Runs last in this module: how the fuzz calls ended (quoted in the issue notes).
    with capsys.disabled():
        total = sum(OUTCOMES.values())
        print(f"\nfuzz: {total} calls: " + ", ".join(f"{k} {v}" for k, v in OUTCOMES.most_common()))
    assert OUTCOMES["other exception"] == 0 and OUTCOMES["too slow"] == 0
