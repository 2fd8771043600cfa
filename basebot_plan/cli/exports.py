"""The commands that write a planned routine to a file: ``plot`` (an image), ``export`` (the sampled
table, Pedro or RoadRunner Java, a WPILOG) and ``view`` (the interactive HTML viewer).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..errors import ParameterError
from ..robot_code.java_names import DEFAULT_PACKAGE
from .options import add_force_option, add_routine_options, routine_plan
from .output_rule import check_output


def _cmd_plot(args: argparse.Namespace) -> int:
    from ..outputs.plots import plot_routine

    check_output(args.output)
    image = args.outputs.stage(args.output, "-o/--output")
    plan = routine_plan(args, args.routine)
    followed = plan.follow() if args.follow else None
    plot_routine(plan, image, followed=followed)
    print(f"{plan.routine.name}: plot written to {args.output}")
    return 0


def add_plot(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("plot", help="plot a routine on the field, with its timeline and profiles")
    p.add_argument("routine", nargs="?", help="routine file (default: the shipped default routine)")
    p.add_argument("-o", "--output", metavar="PNG", required=True, help="image file to write")
    add_force_option(p)
    p.add_argument("--follow", action="store_true", help="add the tracking error of a simulated follow")
    add_routine_options(p)
    p.set_defaults(handler=_cmd_plot)


_JAVA_FORMATS = ("pedro", "roadrunner", "roadrunner-sampled")


_SUFFIX_FORMATS = {".csv": "csv", ".json": "json", ".wpilog": "wpilog"}


def _export_format(args: argparse.Namespace) -> str:
    """``--format``, or the one the ``-o`` suffix names."""
    if args.format:
        return args.format
    suffix = Path(args.output).suffix.lower()
    if suffix == ".java":
        raise ParameterError(
            f"-o/--output {args.output!r}: a .java file needs --format pedro, roadrunner or "
            "roadrunner-sampled"
        )
    if suffix not in _SUFFIX_FORMATS:
        raise ParameterError(
            f"-o/--output {args.output!r}: without --format the suffix gives the format (.csv, .json or "
            f".wpilog), got {suffix or 'no suffix'}"
        )
    return _SUFFIX_FORMATS[suffix]


def _java_options(args: argparse.Namespace) -> dict:
    """The Java exports' keyword arguments from ``-o`` (the class is named after the file) and
    ``--package``, each checked with the option's name in the message."""
    from ..robot_code.java_names import class_name_for_file, java_package

    try:
        class_name = class_name_for_file(args.output)
    except ParameterError as exc:
        raise ParameterError(f"-o/--output {exc}") from None
    try:
        package = java_package(args.package)
    except ParameterError as exc:
        raise ParameterError(f"--{exc}") from None
    return {"class_name": class_name, "package": package, "allow_infeasible": args.force}


def _cmd_export(args: argparse.Namespace) -> int:
    from ..outputs.table import export_table
    from ..robot_code.java import check_exportable
    from ..robot_code.pedro import export_pedro
    from ..robot_code.roadrunner import export_roadrunner

    fmt = _export_format(args)
    java = _java_options(args) if fmt in _JAVA_FORMATS else {}
    target = args.outputs.stage(args.output, "-o/--output")
    plan = routine_plan(args, args.routine)
    if java:
        check_exportable(plan, args.force, how_to_force="pass --force")
    if fmt == "pedro":
        export_pedro(plan, target, **java)
    elif fmt == "wpilog":
        from ..outputs.wpilog import export_wpilog

        export_wpilog(plan, target, period_s=args.period_s, follow_log=plan.follow() if args.follow else None)
    elif fmt in ("roadrunner", "roadrunner-sampled"):
        form = "sampled" if fmt == "roadrunner-sampled" else "builder"
        export_roadrunner(plan, target, form=form, period_s=args.period_s, **java)
    else:
        export_table(plan, target, format=fmt, period_s=args.period_s)
    infeasible = " (NOT FEASIBLE: exported with --force)" if java and not plan.feasible else ""
    print(f"{plan.routine.name}: {fmt} written to {args.output}{infeasible}")
    return 0


def add_export(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "export", help="export a planned routine: the sampled table, Pedro or RoadRunner Java, or a WPILOG"
    )
    p.add_argument("routine", nargs="?", help="routine file (default: the shipped default routine)")
    p.add_argument(
        "--format",
        choices=["csv", "json", "pedro", "roadrunner", "roadrunner-sampled", "wpilog"],
        help="csv / json: the sampled table; pedro: a Pedro Pathing 2.1 OpMode; roadrunner: a RoadRunner 1.0 "
        "OpMode with an actionBuilder (RoadRunner re-times it); roadrunner-sampled: an OpMode that replays "
        "the planned timing and logs each loop; wpilog: for AdvantageScope (default: from the -o suffix, "
        ".csv, .json or .wpilog)",
    )
    p.add_argument(
        "-o",
        "--output",
        metavar="FILE",
        required=True,
        help="file to write; a Java class is named after its file (MyAuto.java holds class MyAuto)",
    )
    add_force_option(p)
    p.add_argument(
        "--package",
        default=DEFAULT_PACKAGE,
        help=f"the Java package the file declares (default {DEFAULT_PACKAGE}); an infeasible routine's "
        "Java is written only with --force, and its top then says so",
    )
    p.add_argument("--period-s", type=float, default=0.01, help="sampling period (s, default 0.01)")
    p.add_argument("--follow", action="store_true", help="wpilog: add the simulated follow's poses")
    add_routine_options(p)
    p.set_defaults(handler=_cmd_export)


def _cmd_view(args: argparse.Namespace) -> int:
    from ..outputs.viewer import view_routine

    page = args.outputs.stage(args.output, "-o/--output")
    plan = routine_plan(args, args.routine)
    view_routine(plan, page, followed=plan.follow() if args.follow else None)
    print(f"{plan.routine.name}: viewer written to {args.output} (open it in a browser; it works offline)")
    return 0


def add_view(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "view", help="an interactive HTML viewer of a routine: animated footprint, slider, profiles"
    )
    p.add_argument("routine", nargs="?", help="routine file (default: the shipped default routine)")
    p.add_argument("-o", "--output", metavar="HTML", required=True, help="the .html file to write")
    add_force_option(p)
    p.add_argument("--follow", action="store_true", help="add the simulated follow and its tracking error")
    add_routine_options(p)
    p.set_defaults(handler=_cmd_view)
