"""``basebot-plan compose``: the routine with the highest expected score from a start, written as a
routine file (:mod:`basebot_plan.compose`, README.md, "Composing routines").
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys

from ..compose.defaults import DEFAULT_CHECK_RUNS, DEFAULT_SLACK_S
from ..errors import ParameterError
from .options import add_force_option, add_robot_option, error


def _cmd_compose(args: argparse.Namespace) -> int:
    from ..compose import compose
    from ..field import load_field
    from ..params import load_robot

    output = args.outputs.stage(args.output, "-o/--output")
    field = load_field(args.field)
    robot = load_robot(*args.robot) if args.robot else None
    command = _command_line(args)
    try:
        best = compose(
            field,
            robot,
            args.alliance,
            args.start,
            motif=args.motif,
            slack_s=args.slack,
            rows=None if args.rows is None else tuple(r for r in args.rows.split(",") if r),
            max_gate_visits=args.max_gates,
            keep=args.candidates,
            check_runs=args.runs,
            check_seed=args.seed,
            workers=args.workers,
            progress=not args.json or sys.stderr.isatty(),
            command=command,
        )
    except ParameterError as exc:
        raise _named_option(exc) from None
    if output is not None and best.feasible:
        best.write(output)
    if args.json:
        print(json.dumps(best.to_dict(), indent=2))
    else:
        _print(best, args.output if output is not None else None)
    return 0 if best.feasible else error(f"nothing to compose: {best.reason}")


_OPTIONS = {
    "start": "--start",
    "motif": "--motif",
    "slack_s": "--slack",
    "rows": "--rows",
    "max_gate_visits": "--max-gates",
    "keep": "--candidates",
    "check_runs": "--runs",
    "check_seed": "--seed",
    "workers": "--workers",
}
"""compose's parameters by the option that sets them."""


def _named_option(exc: ParameterError) -> ParameterError:
    """``exc`` with the option that set the bad value named first (compose names its parameter)."""
    message = str(exc)
    for name, option in _OPTIONS.items():
        if message.startswith((f"{name} ", f"{name}[")):
            return ParameterError(f"{option}: {message}")
    return exc


def _command_line(args: argparse.Namespace) -> str:
    """The command as asked, with every choice that changes the answer (for the file's header)."""
    words = ["basebot-plan", "compose", "--alliance", args.alliance, "--start", args.start]
    words += ["--slack", f"{args.slack:g}"]
    for option, value in (
        ("--motif", args.motif),
        ("--rows", args.rows),
        ("--max-gates", args.max_gates),
        ("--field", args.field),
    ):
        if value is not None:
            words += [option, str(value)]
    for robot in args.robot or []:
        words += ["--robot", robot]
    return shlex.join(words)


def _print(best, written: str | None) -> None:
    s = best.stats
    print(
        f"compose for {best.alliance} from {best.start}: {best.time_limit_s:g} s less {best.slack_s:g} s of "
        f"slack, motif {best.motif or 'none (no PATTERN counted)'}"
    )
    print(
        f"  searched {s.nodes} nodes, planned {s.stages_planned} legs between stops (reused "
        f"{s.stages_reused} times) over {s.poses} candidate shot poses in {s.total_s:.1f} s"
    )
    print(
        f"\n  {'#':>2} {'expected':>8} {'class.':>6} {'overfl.':>7} {'pattern':>7} {'leave':>5} "
        f"{'time s':>7} {'slack s':>7} {'art.':>4}  routine"
    )
    for i, c in enumerate(best.candidates, 1):
        e = c.expected
        fits = "" if c.fits else "  (does not fit)"
        print(
            f"  {i:>2} {e.total:>8.2f} {e.classified:>6.2f} {e.overflow:>7.2f} {e.pattern:>7.2f} "
            f"{e.leave:>5.2f} {c.duration_s:>7.2f} {c.slack_s:>7.2f} {c.artifacts:>4}  {c.summary}{fits}"
        )
    if best.check is not None:
        r = best.check
        probabilities = ", ".join(f"{p:.2f}" for p in r.shot_probability)
        print(
            f"\n  checked by simulate ({r.runs} runs, seed {r.seed}): expected score {r.expected_score:.2f}, "
            f"shots score with probability {probabilities}, leave probability {r.leave_probability:.2f}"
        )
    print(
        f"\n  cost: legs {s.leg_planning_s:.1f} s, scoring {s.scoring_s:.2f} s, search {s.search_s:.2f} s, "
        f"re-planning the best {s.replanning_s:.1f} s, simulate {s.check_s:.1f} s"
    )
    if best.feasible and written:
        print(f"\n  the winner's routine file written to {written} (basebot-plan plan {written})")
    elif best.feasible:  # no file asked for: the routine file itself, to read or redirect
        print("\n" + best.text, end="")


def add_compose(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "compose",
        help="compose the routine with the highest expected score from a start, as a routine file",
    )
    p.add_argument("--alliance", choices=["red", "blue"], default="red", help="the alliance (red)")
    p.add_argument("--start", default="goal_side", help="a start pose of the field file (goal_side)")
    p.add_argument("--motif", help="the obelisk's motif PATTERN is scored against (GPP, PGP, PPG)")
    p.add_argument(
        "--slack",
        type=float,
        default=DEFAULT_SLACK_S,
        help=f"seconds of the 30 s limit left unused ({DEFAULT_SLACK_S:g})",
    )
    p.add_argument("--rows", help="the spike rows it may pick up, comma-separated (default: all)")
    p.add_argument("--max-gates", type=int, help="the most gate cycles (default: as many as fit)")
    p.add_argument("--candidates", type=int, default=3, help="how many of the best to list (3)")
    p.add_argument(
        "--runs",
        type=int,
        default=DEFAULT_CHECK_RUNS,
        help=f"simulate runs that check the winner ({DEFAULT_CHECK_RUNS}; 0: no check)",
    )
    p.add_argument("--seed", type=int, default=0, help="simulate's seed (0)")
    p.add_argument("--workers", type=int, default=1, help="processes for the search and the check (1)")
    p.add_argument("-o", "--output", metavar="TOML", help="write the winner's routine file here")
    p.add_argument("--field", metavar="PATH", help="field file (default: the DECODE field)")
    add_robot_option(p)
    add_force_option(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of tables")
    p.set_defaults(handler=_cmd_compose)
