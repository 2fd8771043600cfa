"""The motion commands: ``path`` (a path through waypoints timed within the drive's limits, and
checked) and ``turn`` (a turn in place).
"""

from __future__ import annotations

import argparse
import json

from ..errors import ParameterError
from .options import add_force_option, add_from_pose_option, add_robot_option
from .output_rule import check_output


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

    from .._checks import MAX_HEADING_RAD, MAX_POSITION_IN, finite_scalar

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
    from ..field import load_field
    from ..motion.validation import validate
    from ..outputs.plots import plot_trajectory
    from ..params import load_robot

    check_output(args.output)
    for i, w in enumerate(args.waypoint):
        _check_waypoint(i, w)
    image = args.outputs.stage(args.output, "-o/--output")
    field = load_field(args.field)
    robot = load_robot(*args.robot) if args.robot else None
    trajectory, toppra_s, optimal = _timed_path(args, field, robot)
    report = validate(trajectory, field=None if args.no_field else field)
    if args.output:
        plot_trajectory(trajectory, field, image)
    if args.json:
        print(json.dumps(_path_json(args, trajectory, toppra_s, optimal, report), indent=2))
    else:
        _print_path(args, toppra_s, optimal, report)
    return 0 if report.ok() else 1


def _timed_path(args: argparse.Namespace, field, robot):
    """``(trajectory, toppra's duration in s, the free path or None)``: the waypoints timed by toppra
    and, with ``--optimize``, the free path (casadi), whose trajectory is then the one returned."""
    import math

    import numpy as np

    from ..motion.paths import Constant, Face, Linear, Spline, Tangent
    from ..motion.timing import plan_path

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
        from ..motion.optimal import optimize_path

        optimal = optimize_path(
            waypoints, heading=heading, robot=robot, field=None if args.no_field else field
        )
        trajectory = optimal.trajectory
    return trajectory, toppra_s, optimal


def _path_json(args: argparse.Namespace, trajectory, toppra_s: float, optimal, report) -> dict:
    """What ``path --json`` prints."""
    return {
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
            {"obstacle": c.obstacle, "t_s": c.time_s, "depth_in": c.depth_in} for c in report.collisions
        ],
    }


def _print_path(args: argparse.Namespace, toppra_s: float, optimal, report) -> None:
    """What ``path`` prints without ``--json``."""
    print(f"{len(args.waypoint)} waypoints, heading {args.heading}: {toppra_s:.3f} s (toppra)")
    if optimal is not None:
        verdict = (
            f"{optimal.duration_s:.3f} s, {optimal.saved_s:.3f} s saved ({optimal.iterations} IPOPT "
            f"iterations, {1000 * optimal.solve_time_s:.0f} ms)"
            if optimal.optimized
            else f"not faster ({optimal.reason}); toppra's path kept"
        )
        print(f"free path (casadi): {verdict}")
    print(report)
    if args.output:
        print(f"plot written to {args.output}")


def add_path(sub: argparse._SubParsersAction) -> None:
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
    add_force_option(p)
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
    add_robot_option(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(handler=_cmd_path)


def _cmd_turn(args: argparse.Namespace) -> int:
    import math

    from ..geometry import heading_deg as wrapped_deg  # degrees, wrapped to (-180, 180]
    from ..motion.moves import turn
    from ..params import load_robot

    robot = load_robot(*args.robot) if args.robot else None
    x, y, heading_deg = args.from_pose
    traj = turn([x, y, math.radians(heading_deg)], math.radians(args.to_deg), robot=robot)
    end = wrapped_deg(traj.end_pose_field[2])
    if args.json:
        print(json.dumps({"duration_s": traj.duration, "end_heading_deg": end}, indent=2))
    else:
        print(f"turn from {heading_deg:g} deg to {end:.1f} deg: {traj.duration:.3f} s (jerk-limited, ruckig)")
    return 0


def add_turn(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("turn", help="time a turn in place (ruckig) within the angular limits")
    add_from_pose_option(p, "where the robot turns")
    p.add_argument("--to-deg", type=float, required=True, help="the heading to turn to (deg)")
    add_robot_option(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(handler=_cmd_turn)
