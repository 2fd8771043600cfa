"""``basebot-plan tune KIND FILE...``: fit the robot from the files its tuning op modes save.

Each kind prints the fitted values with their fit quality (``--json`` for JSON), and writes on request a
robot-file fragment (``--toml``, the keys of ``problems/robots/basebot.toml``; lay it over the robot file
with ``--robot basebot.toml --robot fragment.toml`` or ``load_robot(robot_file, fragment)``) and a plot
of data, fit and residuals (``-o``). Several files of one kind are fitted one by one and the values
averaged, with each file's value and the spread printed (docs/design.md §13). The outputs follow the
rule of every command that writes: written only once everything has succeeded, never over an input,
over an existing file only with --force.

This module imports only argparse and the command line's own helpers at the top, so
``basebot-plan --help`` stays fast; the fits (:mod:`basebot_plan.tune`) are imported when a kind runs.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable

from .options import add_force_option, add_robot_option
from .output_rule import check_output

# kind -> (help, what the files are ("": none), runner, more options)
_KINDS: dict[str, tuple[str, str, Callable, Callable | None]] = {}


def _kind(name: str, help_text: str, files: str, options: Callable | None = None):
    def register(run: Callable) -> Callable:
        _KINDS[name] = (help_text, files, run, options)
        return run

    return register


def _robot(args: argparse.Namespace):
    from ..params import RobotParams, load_robot

    return load_robot(*args.robot) if args.robot else RobotParams()


def _known_ka_option(k: argparse.ArgumentParser) -> None:
    k.add_argument(
        "--known-ka",
        metavar="KA",
        help="kA measured another way (V per tick/s^2), or 'robot' for the robot file's: kS and kV are then "
        "fitted without kA's bias (a steady ramp cannot tell kA itself)",
    )


@_kind(
    "forward",
    "kS, kV (and kA where the data can tell it) from ForwardRampLogger files (reference B.1)",
    "forward-ramp logs: RoadRunner's JSON or the documented CSV",
    _known_ka_option,
)
def _forward(args: argparse.Namespace):
    from ..errors import ParameterError
    from ..tune.data import read_ramp_log
    from ..tune.forward import fit_forward
    from ..tune.report import report_forward

    known = args.known_ka
    if known == "robot":
        known = _robot(args).feedforward.ka_volts_per_tick_per_s2
    elif known is not None:
        try:
            known = float(known)
        except ValueError:
            raise ParameterError(f"--known-ka must be a number or 'robot', got {known!r}") from None
    return [report_forward(fit_forward(read_ramp_log(path), known_ka=known)) for path in args.files]


def _feedforward(args: argparse.Namespace, robot):
    """The feedforward for the lateral and angular fits: ``--forward FILE`` fitted now, else the robot's."""
    if not args.forward:
        return robot.feedforward
    from ..tune.data import read_ramp_log
    from ..tune.forward import fit_forward

    return fit_forward(read_ramp_log(args.forward))


def _forward_option(k: argparse.ArgumentParser) -> None:
    k.add_argument(
        "--forward",
        metavar="FILE",
        help="a forward-ramp log to take kS, kV, kA from (fitted first); default: the robot file's",
    )


@_kind(
    "lateral",
    "lateralInPerTick from LateralRampLogger files, with the robot's (or --forward's) kS, kV, kA",
    "lateral-ramp logs (RoadRunner's JSON)",
    _forward_option,
)
def _lateral(args: argparse.Namespace):
    from ..tune.lateral import fit_lateral
    from ..tune.report import report_lateral

    return _geometry(args, fit_lateral, report_lateral)


@_kind(
    "angular",
    "trackWidthTicks, parYTicks and perpXTicks from AngularRampLogger files, with the robot's (or "
    "--forward's) kS, kV, kA",
    "angular-ramp logs (RoadRunner's JSON)",
    _forward_option,
)
def _angular(args: argparse.Namespace):
    from ..tune.angular import fit_angular
    from ..tune.report import report_angular

    return _geometry(args, fit_angular, report_angular)


def _geometry(args: argparse.Namespace, fit: Callable, report: Callable) -> list:
    """Fit each file with the robot's inPerTick and the robot's (or ``--forward``'s) feedforward."""
    from ..tune.data import read_ramp_log

    robot = _robot(args)
    feedforward = _feedforward(args, robot)
    ipt = robot.drive.in_per_tick
    return [report(fit(read_ramp_log(path), feedforward, in_per_tick=ipt), path) for path in args.files]


@_kind(
    "kA",
    "kS, kV and kA from a step test (a forward-ramp-format log whose power steps) or a RoadRunner "
    "FlightRecorder .log of an ordinary run",
    "step-test logs (JSON or CSV) or FlightRecorder .log files",
)
def _ka(args: argparse.Namespace):
    from pathlib import Path

    from ..tune.ka import fit_feedforward_flight_log, fit_ka_step
    from ..tune.report import report_ka

    robot = _robot(args)
    return [
        report_ka(
            fit_feedforward_flight_log(path, robot)
            if Path(path).suffix.lower() == ".log"
            else fit_ka_step(path),
            path,
        )
        for path in args.files
    ]


@_kind(
    "limelight",
    "the Limelight curve's A, B, C (reference §2.5, eq. 19) from measured (ta_percent, speed) pairs",
    "CSV files with columns ta_percent and speed",
)
def _limelight(args: argparse.Namespace):
    from ..tune.limelight import fit_limelight, read_limelight_csv
    from ..tune.report import report_limelight

    reports = []
    for path in args.files:
        ta, speed = read_limelight_csv(path)
        reports.append(report_limelight(fit_limelight((ta, speed)), ta, speed, path))
    return reports


def _feedback_options(k: argparse.ArgumentParser) -> None:
    k.add_argument("--loop-hz", type=float, default=50.0, help="ASSUMPTION: the control loop's rate (50 Hz)")
    k.add_argument(
        "--delay-loops",
        type=int,
        default=1,
        help="ASSUMPTION: loops from a reading to its powers acting (1); the found gains depend on it most",
    )
    k.add_argument(
        "--backoff",
        type=float,
        default=0.25,
        help="back off this fraction from oscillation (0.25; B.2: 0.2-0.3)",
    )
    k.add_argument("--seed", type=int, default=0, help="the simulator's noise seed (0)")


@_kind(
    "feedback",
    "the axial, lateral and heading gains by reference B.2's procedure, automated on the simulator",
    "",
    _feedback_options,
)
def _feedback(args: argparse.Namespace):
    from ..tune.feedback import TuningSim, tune_feedback
    from ..tune.report import report_feedback

    sim = TuningSim(loop_hz=args.loop_hz, delay_loops=args.delay_loops, seed=args.seed)
    return [report_feedback(tune_feedback(_robot(args), sim=sim, backoff_fraction=args.backoff))]


def _cmd_tune(args: argparse.Namespace) -> int:
    from ..tune.report import combine

    check_output(args.output)
    fragment = args.outputs.stage(args.toml, "--toml")  # the command's output rule (output_rule.Outputs)
    image = args.outputs.stage(args.output, "-o/--output")
    report = combine(args.run(args))
    if fragment:
        report.write_fragment(fragment)
    if image:
        report.plot(image)
    if args.json:
        print(json.dumps({**report.to_dict(), "fragment": report.fragment()}, indent=2))
        return 0
    print(report.text())
    print()
    print(report.fragment(), end="")
    if args.toml:
        print(f"(fragment written to {args.toml}; use it with --robot ROBOT_FILE --robot {args.toml})")
    return 0


def add_tune(sub: argparse._SubParsersAction) -> None:
    """Register ``tune`` and its kinds on the main parser's subcommands."""
    p = sub.add_parser(
        "tune",
        help="fit kS/kV/kA, lateralInPerTick, trackWidthTicks, dead-wheel offsets, gains from tuning files",
        description=__doc__.split("\n\n")[1],
    )
    kinds = p.add_subparsers(dest="kind", required=True, metavar="KIND")
    for name, (help_text, files, run, options) in _KINDS.items():
        k = kinds.add_parser(name, help=help_text, description=help_text)
        if files:
            k.add_argument("files", nargs="+", metavar="FILE", help=files)
        if options is not None:
            options(k)
        k.add_argument("--toml", metavar="PATH", help="write the robot-file fragment (TOML) to this file")
        k.add_argument(
            "-o", "--output", metavar="PNG", help="plot data, fit and residuals to this image file"
        )
        add_force_option(k)
        k.add_argument("--json", action="store_true", help="print JSON instead of text")
        add_robot_option(k)
        k.set_defaults(handler=_cmd_tune, run=run)
