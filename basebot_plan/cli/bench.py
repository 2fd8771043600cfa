"""``basebot-plan bench``: the benchmark table (:mod:`basebot_plan.bench`) as text or JSON."""

from __future__ import annotations

import argparse
import json


def _cmd_bench(args: argparse.Namespace) -> int:
    from ..bench import format_table, run_all

    rows = run_all(args.case or None, repeats=args.repeats, progress=True)
    if args.json:
        print(
            json.dumps(
                [{**r.__dict__, "ratio": r.ratio, "meets_target": r.meets_target} for r in rows], indent=2
            )
        )
    else:
        print(format_table(rows))
    return 0


def add_bench(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "bench",
        help="time the planner's hot operations (medians, ratios, targets); 1-2 min, progress on stderr",
    )
    p.add_argument(
        "--case", action="append", metavar="TEXT", help="run only cases whose name contains TEXT (repeatable)"
    )
    p.add_argument(
        "--repeats",
        type=int,
        default=20,
        help="timed repeats per case, 1 to 10000 (default 20); each case is timed for at most 5 s",
    )
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(handler=_cmd_bench)
