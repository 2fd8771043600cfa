"""The routine commands that read a routine and answer on the terminal: ``plan`` (its timeline, shots
and checks) and ``check`` (many routines, one line each).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

from ..errors import BasebotError
from .options import add_routine_options, error, routine_plan
from .watch import watch


def _print_plan(plan, followed=None) -> None:
    d = plan.to_dict()
    verdict = "feasible" if plan.feasible else "NOT feasible"
    print(f"{d['name']} ({d['alliance']}): {verdict}")
    parts = d["score_parts"]
    motif = f", motif {d['motif']}" if d["motif"] else ", no motif given: no PATTERN counted"
    print(
        f"  {d['total_time_s']:.2f} s of {d['time_limit_s']:g} s (slack {d['slack_s']:+.2f} s), "
        f"estimated score {d['estimated_score']:g}: "
        + " + ".join(f"{name} {points}" for name, points in parts.items())
        + motif
    )
    print("\n  timeline")
    print(f"  {'#':>2}  {'action':<28} {'start s':>8} {'end s':>8}  what fills the time")
    for e in d["timeline"]:
        parts = ", ".join(f"{p['what']} {p['duration_s']:.2f}" for p in e["parts"]) or "not planned"
        print(f"  {e['index']:>2}  {e['action']:<28} {e['start_s']:>8.2f} {e['end_s']:>8.2f}  {parts}")
        if e["picked_up"]:
            print(f"      picked up {e['picked_up']}")
        if "scored" in e:
            v = e["scored"]
            overflow = f", {v['overflow']} overflow" if v["overflow"] else ""
            print(
                f"      scored {v['colours']}: {v['classified']} classified{overflow}; "
                f"ramp {v['ramp_count']}/{plan.field.rules.ramp_capacity} {v['ramp_after']}"
            )
        for note in e["notes"]:
            print(f"      note: {note}")
    if d["shots"]:
        print("\n  shots")
        print(
            f"  {'#':>2}  {'x in':>7} {'y in':>7} {'heading':>8} {'dist ft':>8} {'ticks/s':>8} "
            f"{'margin ft':>9}"
        )
        for shot in d["shots"]:
            pose = shot["pose"]
            print(
                f"  {shot['index']:>2}  {pose['x_in']:>7.1f} {pose['y_in']:>7.1f} "
                f"{pose['heading_deg']:>7.1f}d "
                f"{shot['distance_ft']:>8.2f} {shot['ticks_per_s']:>8.0f} {shot['margin_ft']:>9.2f}"
            )
    print("\n  checks")
    for c in d["passed"]:
        where = f"action {c['index']}: " if c["index"] >= 0 else ""
        print(f"  ok    {where}{c['message']}")
    for c in d["checks"]:
        where = f"action {c['index']}: " if c["index"] >= 0 else ""
        print(f"  FAIL  {where}{c['message']}")
    if followed is not None:
        m = followed.metrics
        print(
            f"\n  simulated follow: max error {m.max_position_error_in:.2f} in, final "
            f"{m.final_position_error_in:.2f} in, settled {followed.settled}"
        )


def _cmd_plan(args: argparse.Namespace) -> int:
    if args.watch:
        return _watch_plan(args)
    return _plan_once(args)[0]


def _plan_once(args: argparse.Namespace, indent: int | None = 2):
    """Plan the routine once and print it (JSON with ``indent`` under ``--json``); the exit status and
    the plan."""
    plan = routine_plan(args, args.routine)
    followed = plan.follow() if args.follow else None
    if args.json:
        out = plan.to_dict()
        if followed is not None:
            out["follow"] = {
                "max_position_error_in": followed.metrics.max_position_error_in,
                "final_position_error_in": followed.metrics.final_position_error_in,
                "settled": followed.settled,
            }
        print(json.dumps(out, indent=indent))
    else:
        _print_plan(plan, followed)
    if followed is not None and not followed.settled:
        m = followed.metrics
        return error(
            f"the simulated follow did not settle: {m.final_position_error_in:.2f} in from the end pose "
            f"when it timed out (max error {m.max_position_error_in:.2f} in), so the plan is not followed "
            "as planned"
        ), plan
    return (0 if plan.feasible else 1), plan


def _against(last, plan) -> str:
    """One line comparing ``plan`` with the ``last`` one planned: time, score, feasible or not."""
    dt, ds = plan.total_time_s - last.total_time_s, plan.estimated_score - last.estimated_score
    verdict = (
        ""
        if plan.feasible == last.feasible
        else (", now feasible" if plan.feasible else ", now NOT feasible")
    )
    return (
        f"-- against the last plan: {last.total_time_s:.2f} -> {plan.total_time_s:.2f} s ({dt:+.2f} s), "
        f"score {last.estimated_score:g} -> {plan.estimated_score:g} ({ds:+g}){verdict}"
    )


def _watched_files(args: argparse.Namespace) -> list[str]:
    """The files a plan reads: the routine, the field and the robot files, by their paths."""
    from ..field.file import DEFAULT_FIELD_PATH
    from ..routines.routine_file import DEFAULT_ROUTINE_PATH

    routine = args.routine if args.routine is not None else str(DEFAULT_ROUTINE_PATH)
    field = args.field if args.field is not None else str(DEFAULT_FIELD_PATH)
    return [routine, field, *(args.robot or ())]


def _watch_plan(args: argparse.Namespace) -> int:
    """``plan --watch``: plan, then plan again after every change of a file it reads, each compared with
    the last one planned (time, score), until Ctrl-C (exit 0); a file that cannot be planned prints its
    one-line error and the watch goes on. With ``--json`` each plan is one line of JSON."""
    files = _watched_files(args)
    missing = [f for f in files if not os.path.isfile(f)]
    if missing:  # a typo in a path would otherwise be watched for ever
        return error(f"--watch: no such file {', '.join(missing)}; expected the files the plan reads")
    last = None  # the last plan, to compare the next with

    def run(changed) -> None:
        nonlocal last
        if changed and not args.json:
            print(f"\n== {time.strftime('%H:%M:%S')}: {', '.join(changed)} changed, planning again")
        start = time.perf_counter()
        try:
            _, plan = _plan_once(args, indent=None)
        except BasebotError as exc:
            error(exc)
            plan = None
        if plan is not None:
            if last is not None and not args.json:
                print(_against(last, plan))
            last = plan
        if not args.json:
            print(
                f"-- planned in {time.perf_counter() - start:.2f} s; watching {', '.join(files)} "
                "(Ctrl-C to stop)"
            )
        sys.stdout.flush()  # a pipe (an editor's terminal, a test) sees each plan when it is done

    try:
        watch(files, run)
    except KeyboardInterrupt:
        print("stopped watching", file=sys.stderr)
    return 0


def add_plan(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("plan", help="plan a routine: timeline, shots, checks (exit 1 if it is not feasible)")
    p.add_argument("routine", nargs="?", help="routine file (default: the shipped default routine)")
    p.add_argument("--follow", action="store_true", help="also follow it on the simulated drive")
    p.add_argument("--json", action="store_true", help="print JSON instead of tables")
    p.add_argument(
        "--watch",
        action="store_true",
        help="plan again each time the routine, field or robot file changes, until Ctrl-C (each plan "
        "after the first takes only the planning time, no start-up)",
    )
    add_routine_options(p)
    p.set_defaults(handler=_cmd_plan)


def _cmd_check(args: argparse.Namespace) -> int:
    failed = 0
    for path in args.routines:
        try:
            plan = routine_plan(args, path)
        except BasebotError as exc:  # a file that cannot be read or asks what the game forbids
            failed += 1
            print(f"FAIL  {path}: {exc}")
            continue
        parts = " + ".join(f"{name} {points}" for name, points in plan.score_parts.to_dict().items())
        summary = (
            f"{plan.total_time_s:.2f} s (slack {plan.slack_s:+.2f} s), score {plan.estimated_score} ({parts})"
        )
        if plan.feasible:
            print(f"ok    {path}: {summary}")
        else:
            failed += 1
            print(f"FAIL  {path}: {summary}")
            for c in plan.checks:
                print(f"      {'action ' + str(c.index) if c.index >= 0 else 'routine'}: {c.message}")
    return 1 if failed else 0


def add_check(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "check", help="check routines: exit 0 only when every one is feasible in its time limit"
    )
    p.add_argument("routines", nargs="+", metavar="ROUTINE", help="routine files")
    add_routine_options(p)
    p.set_defaults(handler=_cmd_check)
