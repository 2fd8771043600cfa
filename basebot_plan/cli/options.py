"""What the commands share: the common options (``--force``, ``--robot``, the routine options, the
``--from`` pose), the routine plan the routine options ask for, and the one-line error.

Each command module registers its parsers with these; :mod:`basebot_plan.cli` ties them together.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable

Handler = Callable[[argparse.Namespace], int]
"""A command's handler: the parsed arguments in, the exit status out."""


def add_force_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--force", action="store_true", help="replace output files that exist")


def add_from_pose_option(p: argparse.ArgumentParser, what: str) -> None:
    """The required ``--from X,Y,HEADING_DEG`` pose; ``what`` says what it is, e.g. "where the robot is"."""
    p.add_argument(
        "--from",
        dest="from_pose",
        type=pose_deg,
        required=True,
        metavar="X,Y,HEADING_DEG",
        help=f"{what} (write --from=-40,-40,0 when x is negative)",
    )


def add_robot_option(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--robot",
        metavar="PATH",
        action="append",
        help="robot file (default: the tuned BaseBot); repeat it to lay fragments over it, later keys win "
        "(--robot basebot.toml --robot tuned.toml)",
    )


def add_routine_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--alliance", choices=["red", "blue"], help="plan for this alliance (mirrors the routine)")
    p.add_argument(
        "--optimize",
        action="store_true",
        help="plan the legs as free paths (casadi: shape, heading and timing together); the timeline "
        "notes each leg's duration beside toppra's",
    )
    p.add_argument("--field", metavar="PATH", help="field file (default: the DECODE field)")
    add_robot_option(p)


def routine_plan(args: argparse.Namespace, routine_path: str | None):
    """The routine at ``routine_path`` (``None``: the shipped default) planned as the routine options
    (:func:`add_routine_options`) ask."""
    from ..field import load_field
    from ..params import load_robot
    from ..routines.planner import plan_routine
    from ..routines.routine_file import load_routine

    field = load_field(args.field)
    robot = load_robot(*args.robot) if args.robot else None
    routine = load_routine(routine_path, field=field)
    return plan_routine(
        routine, field=field, robot=robot, alliance=args.alliance, optimize=True if args.optimize else None
    )


def pose_deg(text: str) -> tuple[float, float, float]:
    """The type of ``--from``: ``"x_in,y_in,heading_deg"`` -> (x_in, y_in, heading_deg)."""
    try:
        numbers = [float(v) for v in text.split(",")]
    except ValueError:
        numbers = []
    if len(numbers) != 3 or not all(abs(v) < 1e5 for v in numbers):
        raise argparse.ArgumentTypeError(
            f"a pose must be x_in,y_in,heading_deg (three numbers), got {text!r}"
        )
    return numbers[0], numbers[1], numbers[2]


def error(message: object) -> int:
    """Print ``basebot-plan: error: MESSAGE`` on one line of stderr; returns the exit status, 1."""
    print(f"basebot-plan: error: {' '.join(str(message).split())}", file=sys.stderr)
    return 1
