"""The ``basebot-plan`` command.

Subcommands print plain text by default and JSON with ``--json``. Exit status: 0 on success, 1 when
the answer is "infeasible" or an input is bad (a one-line ``basebot-plan: error: ...`` on stderr),
2 for a malformed command line (argparse's convention). Bad input is every
:class:`~basebot_plan.errors.BasebotError`, an output file that cannot be written (``-o`` with a
format matplotlib does not write, a missing folder, no permission) and a numerical overflow from the
values of a robot or field file; none of them prints a traceback. When stdout is closed early
(``basebot-plan path ... | head``) the command stops quietly, as Python's documentation of SIGPIPE
recommends, with status 1.

Every command that writes files follows one rule (:class:`_Outputs`; README, "Command line"): an output
that is one of the command's inputs is refused, an existing file is replaced only with ``--force``, and
the outputs are written only when the whole command has succeeded, each atomically.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from ._version import __version__
from .errors import BasebotError, ParameterError

Handler = Callable[[argparse.Namespace], int]


def _check_output(path: str | None) -> None:
    """Refuse an ``-o`` path before any work unless its suffix is a format matplotlib writes (its folder
    and the rest are :meth:`_Outputs.stage`'s checks)."""
    if path is None:
        return
    from matplotlib.backend_bases import FigureCanvasBase

    formats = sorted(FigureCanvasBase.get_supported_filetypes())
    suffix = Path(path).suffix.lstrip(".").lower()
    if suffix not in formats:
        raise ParameterError(
            f"-o/--output {path!r} must end in an image format ({', '.join('.' + f for f in formats)}), "
            f"got {('.' + suffix) if suffix else 'no suffix'}"
        )


# The options that name files a command reads, and what the refusal calls them.
_INPUT_OPTIONS = (
    ("routine", "routine file"),
    ("routines", "routine file"),
    ("robot", "robot file"),
    ("field", "field file"),
    ("files", "input file"),
    ("forward", "forward-ramp log"),
)


class _Outputs:
    """The files one command writes, under the same rule for every command.

    - An output that is one of the command's inputs (its routine, robot, field or data files, the shipped
      default routine and field included) is refused, naming both; so is an output named twice.
    - An existing file is replaced only with ``--force``.
    - Nothing is written unless the command succeeds: :meth:`stage` gives the writer a path in a new
      folder beside the output, and :meth:`commit` moves every staged file over its output with
      :func:`os.replace` (atomic, the same folder) once the command has finished; a failure (or a full
      disk) discards them all, so no output is ever half written or left from a failed run.

    :func:`main` makes one per command (``args.outputs``); a handler stages each output before its work.
    """

    def __init__(self, args: argparse.Namespace):
        self._args = args
        self._force = bool(getattr(args, "force", False))
        self._staged: list[tuple[Path, Path]] = []  # (the file the writer writes, the output)
        self._folders: list[Path] = []

    def _inputs(self) -> list[tuple[str, Path]]:
        named = []
        for dest, what in _INPUT_OPTIONS:
            value = getattr(self._args, dest, None)
            for path in [value] if isinstance(value, str) else value or []:
                named.append((what, Path(path)))
        if getattr(self._args, "routine", "") is None:
            from .routines.routine_file import DEFAULT_ROUTINE_PATH

            named.append(("default routine file", Path(str(DEFAULT_ROUTINE_PATH))))
        if getattr(self._args, "field", "") is None:
            from .field import DEFAULT_FIELD_PATH

            named.append(("default field file", Path(str(DEFAULT_FIELD_PATH))))
        return named

    def stage(self, path: str | None, option: str) -> Path | None:
        """Check the output ``path`` of ``option`` (``None``: not asked for) against the rule and return the
        path its writer writes to.

        Raises:
            ParameterError: its folder is missing or cannot be written, it is a folder, one of the inputs
                or another output, or it exists and ``--force`` was not given.
        """
        if path is None:
            return None
        import tempfile

        output = Path(path)
        where = f"{option} {path!r}"
        folder = output.resolve().parent
        if not folder.is_dir():
            raise ParameterError(f"{where}: folder {str(folder)!r} does not exist")
        for what, source in self._inputs():
            if _same_file(output, source):
                raise ParameterError(
                    f"{where} is the {what} {str(source)!r} that this command reads; write to another file"
                )
        for _, other in self._staged:
            if _same_file(output, other):
                raise ParameterError(f"{where} names the same file as another output, {str(other)!r}")
        if output.is_dir():
            raise ParameterError(f"cannot write {where}: it is a folder")
        if output.exists() and not self._force:
            raise ParameterError(f"{where} exists; pass --force to replace it")
        try:
            staging = Path(tempfile.mkdtemp(prefix=f".{output.name}.", suffix=".tmp", dir=folder))
        except OSError as exc:
            raise ParameterError(f"cannot write {where}: {exc.strerror or exc}") from exc
        self._folders.append(staging)
        self._staged.append((staging / output.name, output))
        return staging / output.name

    def commit(self) -> None:
        """Move every staged file that was written over its output."""
        for staged, output in self._staged:
            if staged.exists():
                os.replace(staged, output)
        self.discard()

    def discard(self) -> None:
        """Remove the staging folders and whatever is still in them."""
        import shutil

        for folder in self._folders:
            shutil.rmtree(folder, ignore_errors=True)
        self._folders.clear()
        self._staged.clear()


def _same_file(a: Path, b: Path) -> bool:
    """Whether two paths name one file: the same file on disk (hard or symbolic links), or the same
    resolved path."""
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
        return a.resolve() == b.resolve()
    except (OSError, ValueError):
        return False


def _add_force_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--force", action="store_true", help="replace output files that exist")


def _add_robot_option(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--robot",
        metavar="PATH",
        action="append",
        help="robot file (default: the tuned BaseBot); repeat it to lay fragments over it, later keys win "
        "(--robot basebot.toml --robot tuned.toml)",
    )


def _cmd_bench(args: argparse.Namespace) -> int:
    from .bench import format_table, run_all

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


def _add_bench(sub: argparse._SubParsersAction) -> None:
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


def _cmd_shot(args: argparse.Namespace) -> int:
    import math

    from .params import ShooterParams, load_robot
    from .robot import ballistics as bal

    shooter = load_robot(*args.robot).shooter if args.robot else ShooterParams()
    d, h = args.distance_ft, args.height_ft
    speed = bal.launch_speed_ft_s(d, h, shooter=shooter)
    ticks = bal.flywheel_ticks_per_s(speed, shooter=shooter)
    usable = shooter.usable_max_flywheel_ticks_per_s
    result = {
        "distance_ft": d,
        "height_ft": shooter.target_height_ft if h is None else h,
        "launch_angle_deg": shooter.launch_angle_deg,
        "launch_speed_ft_s": speed,
        "motor_rpm": bal.motor_rpm(speed, shooter=shooter),
        "ticks_per_s": ticks,
        "margin_ft": bal.validity_margin_ft(d, h, shooter=shooter),
        "time_of_flight_s": bal.time_of_flight_s(d, h, shooter=shooter),
        "apex_height_ft": bal.apex_height_ft(d, h, shooter=shooter),
        "descent_angle_deg": math.degrees(bal.descent_angle_rad(d, h, shooter=shooter)),
        "sensitivity_ft_s_per_ft": bal.launch_speed_sensitivity(d, h, shooter=shooter),
        "usable_max_ticks_per_s": usable,
        "within_flywheel_limit": ticks <= usable,
    }
    if args.json:
        print(json.dumps(result, indent=2))
        return 0 if result["within_flywheel_limit"] else 1
    r = result
    print(
        f"shot at {d:g} ft to a target {r['height_ft']:g} ft above the launcher "
        f"({r['launch_angle_deg']:g} deg launch)"
    )
    print(f"  launch speed    {r['launch_speed_ft_s']:.3f} ft/s")
    print(f"  motor speed     {r['motor_rpm']:.1f} rpm")
    print(f"  flywheel        {r['ticks_per_s']:.1f} ticks/s (usable max {usable:g})")
    print(f"  time of flight  {r['time_of_flight_s']:.3f} s")
    print(f"  apex            {r['apex_height_ft']:.3f} ft above the launcher")
    descent = r["descent_angle_deg"]
    print(
        f"  at the target   {abs(descent):.2f} deg {'below' if descent >= 0 else 'above'} horizontal"
        f" ({'descending' if descent >= 0 else 'still rising'})"
    )
    print(f"  margin          {r['margin_ft']:.3f} ft below the launch line")
    print(f"  dv0/dd          {r['sensitivity_ft_s_per_ft']:.4f} (ft/s)/ft")
    if not r["within_flywheel_limit"]:
        print(
            f"  NOT feasible: {ticks:.1f} ticks/s is above the flywheel's usable maximum {usable:g} "
            f"(by {ticks - usable:.1f} ticks/s)"
        )
    return 0 if r["within_flywheel_limit"] else 1


def _add_shot(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("shot", help="launch speed, motor rpm and flywheel ticks/s for a distance (§1)")
    p.add_argument("--distance-ft", type=float, required=True, help="horizontal distance to the target (ft)")
    p.add_argument(
        "--height-ft",
        type=float,
        default=None,
        help="target height above the launcher (ft; default: the robot's target_height_ft)",
    )
    _add_robot_option(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(handler=_cmd_shot)


def _cmd_feasibility(args: argparse.Namespace) -> int:
    from .field import load_field
    from .outputs.plots import plot_feasibility_map
    from .params import load_robot
    from .shots.feasibility import feasibility_map, feasible_distance_interval

    _check_output(args.output)
    image = args.outputs.stage(args.output, "-o/--output")
    field = load_field(args.field)
    robot = load_robot(*args.robot) if args.robot else None
    fmap = feasibility_map(field, field.goal(args.alliance), robot)
    interval = feasible_distance_interval(shooter=robot.shooter if robot else None)
    summary = {
        "alliance": args.alliance,
        "feasible_fraction": float(fmap.feasible.mean()),
        "d_lo_ft": interval.d_lo_ft,
        "d_hi_ft": interval.d_hi_ft,
        "min_speed_distance_ft": interval.min_speed_distance_ft,
        "output": args.output,
    }
    if args.output:
        plot_feasibility_map(fmap, field, image)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(
            f"{args.alliance} goal: feasible on {100 * summary['feasible_fraction']:.1f} % of the field; "
            f"distance interval [{interval.d_lo_ft:.3f}, {interval.d_hi_ft:.3f}] ft, least sensitive at "
            f"{interval.min_speed_distance_ft:.3f} ft"
            + (f"; map written to {args.output}" if args.output else "")
        )
    return 0


def _add_feasibility(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("feasibility", help="map where on the field a shot is feasible")
    p.add_argument("--alliance", choices=["red", "blue"], default="red", help="the goal (default red)")
    p.add_argument("-o", "--output", metavar="PNG", help="write the map to this image file")
    _add_force_option(p)
    p.add_argument("--field", metavar="PATH", help="field file (default: the DECODE field)")
    _add_robot_option(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(handler=_cmd_feasibility)


def _waypoint(text: str) -> tuple[float, float, float, float | None]:
    """``"x_in,y_in,heading_deg[,tangent_deg]"`` -> (x_in, y_in, heading_rad, tangent_rad or None)."""
    import math

    try:
        numbers = [float(p) for p in text.split(",")]
    except ValueError:
        numbers = []
    if len(numbers) not in (3, 4):
        raise argparse.ArgumentTypeError(
            f"waypoint must be x_in,y_in,heading_deg[,tangent_deg] (three or four numbers), got {text!r}"
        )
    tangent = math.radians(numbers[3]) if len(numbers) == 4 else None
    return numbers[0], numbers[1], math.radians(numbers[2]), tangent


def _check_waypoint(index: int, waypoint: tuple[float, float, float, float | None]) -> None:
    """A parsed waypoint's numbers: finite, |x|, |y| <= 1e6 in, |angles| <= MAX_HEADING_RAD (1e3 rad)."""
    import math

    from ._checks import MAX_HEADING_RAD, MAX_POSITION_IN, finite_scalar

    x, y, heading, tangent = waypoint
    where = f"waypoint {index + 1}"
    for name, value in (("x_in", x), ("y_in", y)):
        finite_scalar(value, f"{where} {name}", max_abs=MAX_POSITION_IN)
    for name, value in (("heading_deg", heading), ("tangent_deg", tangent)):
        if value is None:
            continue
        finite_scalar(value, f"{where} {name}")
        if abs(value) > MAX_HEADING_RAD:
            bound = math.degrees(MAX_HEADING_RAD)
            raise ParameterError(
                f"{where} {name} must be within [-{bound:.1f}, {bound:.1f}] ({MAX_HEADING_RAD:g} rad), "
                f"got {math.degrees(value):g}"
            )


_HEADING_CHOICES = ("spline", "tangent", "reversed", "constant", "linear", "face-red", "face-blue")


def _cmd_path(args: argparse.Namespace) -> int:
    import math

    import numpy as np

    from .field import load_field
    from .motion.paths import Constant, Face, Linear, Spline, Tangent
    from .motion.timing import plan_path
    from .motion.validation import validate
    from .outputs.plots import plot_trajectory
    from .params import load_robot

    _check_output(args.output)
    for i, w in enumerate(args.waypoint):
        _check_waypoint(i, w)
    image = args.outputs.stage(args.output, "-o/--output")
    field = load_field(args.field)
    robot = load_robot(*args.robot) if args.robot else None
    modes = {
        "spline": Spline(),
        "tangent": Tangent(),
        "reversed": Tangent(math.pi),
        "constant": Constant(),
        "linear": Linear(),
        "face-red": Face(field.goal("red").aim_xy_in),
        "face-blue": Face(field.goal("blue").aim_xy_in),
    }
    heading = modes[args.heading]
    waypoints = np.array([w[:3] for w in args.waypoint])
    tangents = [w[3] for w in args.waypoint]
    trajectory = plan_path(
        waypoints,
        heading=heading,
        robot=robot,
        tangents_rad=tangents if any(t is not None for t in tangents) else None,
    )
    toppra_s = trajectory.duration
    optimal = None
    if args.optimize:
        from .motion.optimal import optimize_path

        optimal = optimize_path(
            waypoints, heading=heading, robot=robot, field=None if args.no_field else field
        )
        trajectory = optimal.trajectory
    report = validate(trajectory, field=None if args.no_field else field)
    if args.output:
        plot_trajectory(trajectory, field, image)
    if args.json:
        print(
            json.dumps(
                {
                    "duration_s": trajectory.duration,
                    "toppra_duration_s": toppra_s,
                    "optimized": None if optimal is None else optimal.optimized,
                    "ok": report.ok(),
                    "output": args.output,
                    "limits": {
                        c.name: {
                            "worst_ratio": c.worst_ratio,
                            "worst_value": c.worst_value,
                            "unit": c.unit,
                            "t_s": c.t_s,
                        }
                        for c in report.checks
                    },
                    "field_collisions": [
                        {"obstacle": c.obstacle, "t_s": c.time_s, "depth_in": c.depth_in}
                        for c in report.collisions
                    ],
                },
                indent=2,
            )
        )
    else:
        print(f"{len(args.waypoint)} waypoints, heading {args.heading}: {toppra_s:.3f} s (toppra)")
        if optimal is not None:
            verdict = (
                f"{optimal.duration_s:.3f} s, {optimal.saved_s:.3f} s saved ({optimal.iterations} IPOPT "
                f"iterations, {1000 * optimal.solve_time_s:.0f} ms)"
                if optimal.optimized
                else f"not faster ({optimal.refinements[-1] if optimal.refinements else optimal.status}); "
                "toppra's path kept"
            )
            print(f"free path (casadi): {verdict}")
        print(report)
        if args.output:
            print(f"plot written to {args.output}")
    return 0 if report.ok() else 1


def _add_path(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("path", help="time a path through waypoints within the drive's limits and check it")
    p.add_argument(
        "-w",
        "--waypoint",
        type=_waypoint,
        action="append",
        required=True,
        metavar="X,Y,DEG[,TAN]",
        help="a waypoint: x_in,y_in,heading_deg and optionally the direction of travel there, "
        "tangent_deg (two or more, in order; write -w=-12,-63,90 when x is negative; |x|, |y| <= 1e6 in, "
        "|angles| <= 57295.8 deg = 1e3 rad)",
    )
    p.add_argument(
        "--heading",
        choices=_HEADING_CHOICES,
        default="spline",
        help="heading mode for every segment (default: spline through the waypoint headings; "
        "face-red/face-blue keep the shooter on that goal)",
    )
    p.add_argument("-o", "--output", metavar="PNG", help="write a plot of the path and its wheel speeds")
    _add_force_option(p)
    p.add_argument(
        "--optimize",
        action="store_true",
        help="also choose the path's shape, heading and timing together (casadi) and show both durations; "
        "the waypoints between the ends are passed exactly, their headings free",
    )
    p.add_argument("--field", metavar="PATH", help="field file (default: the DECODE field)")
    p.add_argument(
        "--no-field",
        action="store_true",
        help="do not check the robot's footprint against the field's walls and goal bases",
    )
    _add_robot_option(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(handler=_cmd_path)


# Each subcommand registers itself here: a function that adds its parser and sets `handler`.
def _routine_plan(args: argparse.Namespace, routine_path: str | None):
    from .field import load_field
    from .params import load_robot
    from .routines.planner import plan_routine
    from .routines.routine_file import load_routine

    field = load_field(args.field)
    robot = load_robot(*args.robot) if args.robot else None
    routine = load_routine(routine_path, field=field)
    return plan_routine(
        routine, field=field, robot=robot, alliance=args.alliance, optimize=True if args.optimize else None
    )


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
    plan = _routine_plan(args, args.routine)
    followed = plan.follow() if args.follow else None
    if args.json:
        out = plan.to_dict()
        if followed is not None:
            out["follow"] = {
                "max_position_error_in": followed.metrics.max_position_error_in,
                "final_position_error_in": followed.metrics.final_position_error_in,
                "settled": followed.settled,
            }
        print(json.dumps(out, indent=2))
    else:
        _print_plan(plan, followed)
    if followed is not None and not followed.settled:
        m = followed.metrics
        return _error(
            f"the simulated follow did not settle: {m.final_position_error_in:.2f} in from the end pose "
            f"when it timed out (max error {m.max_position_error_in:.2f} in), so the plan is not followed "
            "as planned"
        )
    return 0 if plan.feasible else 1


def _add_routine_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--alliance", choices=["red", "blue"], help="plan for this alliance (mirrors the routine)")
    p.add_argument(
        "--optimize",
        action="store_true",
        help="plan the legs as free paths (casadi: shape, heading and timing together); the timeline "
        "notes each leg's duration beside toppra's",
    )
    p.add_argument("--field", metavar="PATH", help="field file (default: the DECODE field)")
    _add_robot_option(p)


def _add_plan(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("plan", help="plan a routine: timeline, shots, checks (exit 1 if it is not feasible)")
    p.add_argument("routine", nargs="?", help="routine file (default: the shipped default routine)")
    p.add_argument("--follow", action="store_true", help="also follow it on the simulated drive")
    p.add_argument("--json", action="store_true", help="print JSON instead of tables")
    _add_routine_options(p)
    p.set_defaults(handler=_cmd_plan)


def _cmd_check(args: argparse.Namespace) -> int:
    failed = 0
    for path in args.routines:
        try:
            plan = _routine_plan(args, path)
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


def _add_check(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "check", help="check routines: exit 0 only when every one is feasible in its time limit"
    )
    p.add_argument("routines", nargs="+", metavar="ROUTINE", help="routine files")
    _add_routine_options(p)
    p.set_defaults(handler=_cmd_check)


def _cmd_plot(args: argparse.Namespace) -> int:
    from .outputs.plots import plot_routine

    _check_output(args.output)
    image = args.outputs.stage(args.output, "-o/--output")
    plan = _routine_plan(args, args.routine)
    followed = plan.follow() if args.follow else None
    plot_routine(plan, image, followed=followed)
    print(f"{plan.routine.name}: plot written to {args.output}")
    return 0


def _add_plot(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("plot", help="plot a routine on the field, with its timeline and profiles")
    p.add_argument("routine", nargs="?", help="routine file (default: the shipped default routine)")
    p.add_argument("-o", "--output", metavar="PNG", required=True, help="image file to write")
    _add_force_option(p)
    p.add_argument("--follow", action="store_true", help="add the tracking error of a simulated follow")
    _add_routine_options(p)
    p.set_defaults(handler=_cmd_plot)


def _pose_deg(text: str) -> tuple[float, float, float]:
    try:
        numbers = [float(v) for v in text.split(",")]
    except ValueError:
        numbers = []
    if len(numbers) != 3 or not all(abs(v) < 1e5 for v in numbers):
        raise argparse.ArgumentTypeError(
            f"a pose must be x_in,y_in,heading_deg (three numbers), got {text!r}"
        )
    return numbers[0], numbers[1], numbers[2]


def _wrapped_deg(angle_rad: float) -> float:
    """An angle as the tables print it: degrees, wrapped to (-180, 180]."""
    from .geometry import heading_deg

    return heading_deg(angle_rad)


def _cmd_shoot(args: argparse.Namespace) -> int:
    import math

    from .field import load_field
    from .params import load_robot
    from .shots.planner import ShotPlanner

    field = load_field(args.field)
    robot = load_robot(*args.robot) if args.robot else None
    x, y, heading_deg = args.from_pose
    for name, value, low, high in (
        ("x_in", x, field.x_min_in, field.x_max_in),
        ("y_in", y, field.y_min_in, field.y_max_in),
    ):
        if not low <= value <= high:
            raise ParameterError(
                f"--from {name} = {value:g} is off the field: the {field.name} field spans "
                f"[{low:g}, {high:g}] in"
            )
    shot = ShotPlanner(field, robot, field.goal(args.alliance)).plan([x, y, math.radians(heading_deg)])
    turn_deg = abs(_wrapped_deg(shot.pose_field[2] - math.radians(heading_deg)))
    result = {
        "alliance": args.alliance,
        "pose": {
            "x_in": shot.pose_field[0],
            "y_in": shot.pose_field[1],
            "heading_deg": _wrapped_deg(shot.pose_field[2]),
        },
        "distance_ft": shot.distance_ft,
        "ticks_per_s": shot.ticks_per_s,
        "margin_ft": shot.margin_ft,
        "travel_time_s": shot.travel_time_s,
        "turn_deg": turn_deg,
        "turn_time_s": shot.turn_time_s,
        "time_away_s": shot.time_away_s,
        "spin_up_s": shot.spin_up_s,
        "zone": shot.zone,
    }
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        p = result["pose"]
        print(
            f"best shot for the {args.alliance} goal from ({x:g}, {y:g}, {heading_deg:g} deg): "
            f"({p['x_in']:.1f}, {p['y_in']:.1f}) in, facing {p['heading_deg']:.1f} deg, "
            f"in the {shot.zone} zone"
        )
        print(
            f"  {shot.distance_ft:.2f} ft to the goal, {shot.ticks_per_s:.0f} ticks/s, "
            f"margin {shot.margin_ft:.2f} ft, "
            f"spin-up {shot.spin_up_s:.2f} s"
        )
        print(
            f"  about {shot.time_away_s:.2f} s away: drive {shot.travel_time_s:.2f} s and a {turn_deg:.1f} "
            f"deg turn {shot.turn_time_s:.2f} s, at the same time"
        )
    return 0


def _add_shoot(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("shoot", help="the best shot pose (casadi) from a pose")
    p.add_argument(
        "--from",
        dest="from_pose",
        type=_pose_deg,
        required=True,
        metavar="X,Y,HEADING_DEG",
        help="where the robot is, on the field (write --from=-40,-40,0 when x is negative)",
    )
    p.add_argument("--alliance", choices=["red", "blue"], default="red", help="the goal (default red)")
    p.add_argument("--field", metavar="PATH", help="field file (default: the DECODE field)")
    _add_robot_option(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(handler=_cmd_shoot)


def _cmd_turn(args: argparse.Namespace) -> int:
    import math

    from .motion.moves import turn
    from .params import load_robot

    robot = load_robot(*args.robot) if args.robot else None
    x, y, heading_deg = args.from_pose
    traj = turn([x, y, math.radians(heading_deg)], math.radians(args.to_deg), robot=robot)
    end = _wrapped_deg(traj.end_pose_field[2])
    if args.json:
        print(json.dumps({"duration_s": traj.duration, "end_heading_deg": end}, indent=2))
    else:
        print(f"turn from {heading_deg:g} deg to {end:.1f} deg: {traj.duration:.3f} s (jerk-limited, ruckig)")
    return 0


def _add_turn(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("turn", help="time a turn in place (ruckig) within the angular limits")
    p.add_argument(
        "--from",
        dest="from_pose",
        type=_pose_deg,
        required=True,
        metavar="X,Y,HEADING_DEG",
        help="where the robot turns (write --from=-40,-40,0 when x is negative)",
    )
    p.add_argument("--to-deg", type=float, required=True, help="the heading to turn to (deg)")
    _add_robot_option(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(handler=_cmd_turn)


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


def _cmd_export(args: argparse.Namespace) -> int:
    from .outputs.table import export_table
    from .robot_code.java import class_name_for_file
    from .robot_code.pedro import export_pedro
    from .robot_code.roadrunner import export_roadrunner

    fmt = _export_format(args)
    if fmt in _JAVA_FORMATS:
        try:
            class_name = class_name_for_file(args.output)
        except ParameterError as exc:
            raise ParameterError(f"-o/--output {exc}") from None
    target = args.outputs.stage(args.output, "-o/--output")
    plan = _routine_plan(args, args.routine)
    if fmt == "pedro":
        export_pedro(plan, target, class_name=class_name)
    elif fmt == "wpilog":
        from .outputs.wpilog import export_wpilog

        export_wpilog(plan, target, period_s=args.period_s, follow_log=plan.follow() if args.follow else None)
    elif fmt in ("roadrunner", "roadrunner-sampled"):
        form = "sampled" if fmt == "roadrunner-sampled" else "builder"
        export_roadrunner(plan, target, form=form, class_name=class_name, period_s=args.period_s)
    else:
        export_table(plan, target, format=fmt, period_s=args.period_s)
    print(f"{plan.routine.name}: {fmt} written to {args.output}")
    return 0


def _add_export(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "export", help="export a planned routine: the sampled table, Pedro or RoadRunner Java, or a WPILOG"
    )
    p.add_argument("routine", nargs="?", help="routine file (default: the shipped default routine)")
    p.add_argument(
        "--format",
        choices=["csv", "json", "pedro", "roadrunner", "roadrunner-sampled", "wpilog"],
        help="csv / json: the sampled table; pedro: a Pedro Pathing class; roadrunner: a RoadRunner 1.0 "
        "actionBuilder (RoadRunner re-times it); roadrunner-sampled: a class that replays the planned "
        "timing; wpilog: for AdvantageScope (default: from the -o suffix, .csv, .json or .wpilog)",
    )
    p.add_argument(
        "-o",
        "--output",
        metavar="FILE",
        required=True,
        help="file to write; a Java class is named after its file (MyAuto.java holds class MyAuto)",
    )
    _add_force_option(p)
    p.add_argument("--period-s", type=float, default=0.01, help="sampling period (s, default 0.01)")
    p.add_argument("--follow", action="store_true", help="wpilog: add the simulated follow's poses")
    _add_routine_options(p)
    p.set_defaults(handler=_cmd_export)


def _cmd_simulate(args: argparse.Namespace) -> int:
    import dataclasses

    from .simulate import simulate

    _check_output(args.output)
    image = args.outputs.stage(args.output, "-o/--output")
    wpilog = args.outputs.stage(args.wpilog, "--wpilog")
    plan = _routine_plan(args, args.routine)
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
        from .outputs.plots import plot_monte_carlo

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


def _add_simulate(sub: argparse._SubParsersAction) -> None:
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
    _add_force_option(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    _add_routine_options(p)
    p.set_defaults(handler=_cmd_simulate)


def _cmd_view(args: argparse.Namespace) -> int:
    from .outputs.viewer import view_routine

    page = args.outputs.stage(args.output, "-o/--output")
    plan = _routine_plan(args, args.routine)
    view_routine(plan, page, followed=plan.follow() if args.follow else None)
    print(f"{plan.routine.name}: viewer written to {args.output} (open it in a browser; it works offline)")
    return 0


def _add_view(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "view", help="an interactive HTML viewer of a routine: animated footprint, slider, profiles"
    )
    p.add_argument("routine", nargs="?", help="routine file (default: the shipped default routine)")
    p.add_argument("-o", "--output", metavar="HTML", required=True, help="the .html file to write")
    _add_force_option(p)
    p.add_argument("--follow", action="store_true", help="add the simulated follow and its tracking error")
    _add_routine_options(p)
    p.set_defaults(handler=_cmd_view)


def _add_tune(sub: argparse._SubParsersAction) -> None:
    from .tune.cli import add_tune

    add_tune(sub)


_SUBCOMMANDS: list[Callable[[argparse._SubParsersAction], None]] = [
    _add_plan,
    _add_view,
    _add_simulate,
    _add_export,
    _add_check,
    _add_plot,
    _add_shoot,
    _add_turn,
    _add_shot,
    _add_feasibility,
    _add_path,
    _add_tune,
    _add_bench,
]


class _Parser(argparse.ArgumentParser):
    """argparse's parser; where an option got no value, the error says how to pass one that starts with
    '-' (argparse reads ``--from -40,-40,0`` as two options)."""

    def error(self, message: str):
        match = re.fullmatch(r"argument (\S+): expected one argument", message)
        if match:
            option = match.group(1).split("/")[-1]
            example = "-12,-63,90" if option == "--waypoint" else "-40,-40,0" if option == "--from" else "-1"
            message += (
                f"; a value that starts with '-' (a negative number) is read as an option: write it "
                f"after '=', as in {option}={example}"
            )
        super().error(message)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="basebot-plan",
        description="Plan and check autonomous routines for the BaseBot FTC mecanum robot.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for add in _SUBCOMMANDS:
        add(sub)
    return parser


def _error(message: object) -> int:
    print(f"basebot-plan: error: {' '.join(str(message).split())}", file=sys.stderr)
    return 1


def _stdout_closed() -> int:
    """stdout's reader went away (``| head``): point stdout at devnull so that the interpreter's final
    flush does not fail again, and stop quietly (Python's documentation, "Note on SIGPIPE")."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # a stdout without a file descriptor (a test's capture)
        pass
    return 1


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``basebot-plan`` console script; returns the exit status."""
    args = build_parser().parse_args(argv)
    handler: Handler = args.handler
    args.outputs = _Outputs(args)
    try:
        status = handler(args)
        args.outputs.commit()  # only now: a command that fails writes nothing
        sys.stdout.flush()  # a closed pipe shows up here, not at interpreter exit
        return status
    except BrokenPipeError:
        return _stdout_closed()
    except BasebotError as exc:
        return _error(exc)
    except OSError as exc:  # writing an output file: no permission, disk full, a folder in the way
        where = exc.filename2 or exc.filename  # os.replace(temp, output): the output is filename2
        return _error(f"cannot write {where}: {exc.strerror}" if where and exc.strerror else exc)
    except ArithmeticError as exc:  # an overflow from huge values in a robot or field file
        return _error(
            f"numerical {type(exc).__name__} ({exc}): a value of --robot, --field or an argument is too "
            "large or too small for the computation"
        )
    finally:
        args.outputs.discard()


if __name__ == "__main__":
    sys.exit(main())
