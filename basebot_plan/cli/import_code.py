"""``import``: read a team's RoadRunner or Pedro auto (Java or Kotlin) without running it, re-time and
check it, and write it as a routine file (docs/import.md)."""

from __future__ import annotations

import argparse
import json

from .options import add_force_option, add_robot_option


def _cmd_import(args: argparse.Namespace) -> int:
    from ..field import load_field
    from ..params import load_robot
    from ..robot_code.team_code import check_team_auto, read_team_code, write_routine

    routine_file = args.outputs.stage(args.output, "-o/--output")
    field = load_field(args.field)
    robot = load_robot(*args.robot) if args.robot else None
    auto = read_team_code(args.files, args.library)
    checked = check_team_auto(auto, robot=robot, field=field, free_paths=not args.no_free_paths)
    routine = write_routine(auto, routine_file, alliance=args.alliance, field=field, checked=checked)
    if args.json:
        print(json.dumps({**checked.to_dict(), "routine_file": args.output}, indent=2))
    else:
        print(checked.to_text())
        if args.output:
            print(f"\n  routine {routine.name!r} ({len(routine.actions)} actions) written to {args.output}")
    clear = checked.fits_in_time and not checked.collisions
    return 0 if clear else 1


def add_import(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "import",
        help="read a team's RoadRunner or Pedro auto (Java or Kotlin), re-time and check it, write a routine",
        description="Read the motion of a RoadRunner 1.0 actionBuilder chain or Pedro Pathing 2.x path "
        "chains without running the code; time it on the library's own geometry within the team's limits, "
        "say which limits the library's own timing breaks, check the footprint against the field and the "
        "30 s period, time free paths leg by leg, and write a routine file (-o). Exit 1 when the auto does "
        "not fit in 30 s or hits the field.",
    )
    p.add_argument("files", metavar="TEAM_AUTO", help="the team's .java or .kt file")
    p.add_argument("--library", choices=["roadrunner", "pedro"], help="default: the one the file uses")
    p.add_argument("-o", "--output", metavar="TOML", help="routine file to write (plan and export take it)")
    p.add_argument(
        "--alliance",
        choices=["red", "blue"],
        help="the alliance the routine file's coordinates are for (default: red for a start at y >= 0, else "
        "blue)",
    )
    p.add_argument("--field", metavar="PATH", help="field file (default: the DECODE field)")
    p.add_argument(
        "--no-free-paths", action="store_true", help="skip the free-path times (about 0.5 s a leg)"
    )
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    add_robot_option(p)
    add_force_option(p)
    p.set_defaults(handler=_cmd_import)
