"""``basebot-plan simulate``: Monte Carlo runs of a routine on drawn robots, with every shot flown
(:mod:`basebot_plan.simulate`).
"""

from __future__ import annotations

import argparse
import json
import sys

from .options import add_force_option, add_routine_options, routine_plan
from .output_rule import check_output


def _cmd_simulate(args: argparse.Namespace) -> int:
    import dataclasses

    from ..simulate import simulate

    check_output(args.output)
    image = args.outputs.stage(args.output, "-o/--output")
    wpilog = args.outputs.stage(args.wpilog, "--wpilog")
    plan = routine_plan(args, args.routine)
    report = simulate(
        plan,
        runs=args.runs,
        seed=args.seed,
        mismatch=args.mismatch,
        workers=args.workers,
        progress=not args.json or sys.stderr.isatty(),
        worst_run_wpilog=wpilog,
    )
    if image:
        from ..outputs.plots import plot_monte_carlo

        plot_monte_carlo(report, image)
    if args.json:
        data = dataclasses.asdict(report)
        data.pop("results")
        print(json.dumps(data, indent=2))
        return 0
    print(
        f"{plan.routine.name} ({plan.routine.alliance}): {report.runs} simulated runs, seed {report.seed}, "
        f"kV/kA mismatch +-{100 * report.mismatch:g} %"
    )
    for i, (shot, p) in enumerate(zip(plan.shots, report.shot_probability, strict=True)):
        print(
            f"  shot {i + 1} (action {shot.index}, {shot.balls} artifacts): scores with probability {p:.2f}"
        )
    print(f"  expected score {report.expected_score:.2f}, leave probability {report.leave_probability:.2f}")
    for name, unit in (
        ("max_tracking_error_in", "in"),
        ("end_position_error_in", "in"),
        ("total_time_s", "s"),
    ):
        spread = getattr(report, name)
        print(f"  {name:<24} p50 {spread.p50:.3f}  p95 {spread.p95:.3f}  max {spread.max:.3f} {unit}")
    return 0


def add_simulate(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("simulate", help="Monte Carlo: follow the routine on drawn robots and fly every shot")
    p.add_argument("routine", nargs="?", help="routine file (default: the shipped default routine)")
    p.add_argument(
        "--runs", type=int, default=100, help="number of runs (default 100); progress and time left on stderr"
    )
    p.add_argument("--seed", type=int, default=0, help="random seed (the same seed gives the same numbers)")
    p.add_argument("--workers", type=int, default=1, help="processes (default 1)")
    p.add_argument(
        "--mismatch", type=float, default=0.10, help="kV, kA of the true robot within +-this (0.10)"
    )
    p.add_argument("-o", "--output", metavar="PNG", help="plot the report to this image file")
    p.add_argument("--wpilog", metavar="FILE", help="write the worst run as a WPILOG (for AdvantageScope)")
    add_force_option(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    add_routine_options(p)
    p.set_defaults(handler=_cmd_simulate)
