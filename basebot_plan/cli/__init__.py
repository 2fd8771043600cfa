"""The ``basebot-plan`` command.

Subcommands print plain text by default and JSON with ``--json``. Exit status: 0 on success, 1 when
the answer is "infeasible" or an input is bad (a one-line ``basebot-plan: error: ...`` on stderr),
2 for a malformed command line (argparse's convention). Bad input is every
:class:`~basebot_plan.errors.BasebotError`, an output file that cannot be written (``-o`` with a
format matplotlib does not write, a missing folder, no permission) and a numerical overflow from the
values of a robot or field file; none of them prints a traceback. When stdout is closed early
(``basebot-plan path ... | head``) the command stops quietly, as Python's documentation of SIGPIPE
recommends, with status 1.

Every command that writes files follows one rule (:class:`~basebot_plan.cli.output_rule.Outputs`;
README, "Command line"): an output that is one of the command's inputs is refused, an existing file is
replaced only with ``--force``, and the outputs are written only when the whole command has succeeded,
each atomically.

This module holds the parser and :func:`main`; each group of commands is a module of its own
(:mod:`.routine`, :mod:`.exports`, :mod:`.simulate`, :mod:`.compose`, :mod:`.shots`, :mod:`.motion`,
:mod:`.replay`, :mod:`.tune`, :mod:`.bench`), and what they share is in :mod:`.options` and
:mod:`.output_rule`.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
from collections.abc import Callable, Sequence

from .._version import __version__
from ..errors import BasebotError
from .bench import add_bench
from .compose import add_compose
from .exports import add_export, add_plot, add_view
from .import_code import add_import
from .motion import add_path, add_turn
from .options import Handler, error
from .output_rule import Outputs
from .replay import add_replay
from .routine import add_check, add_plan
from .shots import add_feasibility, add_shoot, add_shot
from .simulate import add_simulate
from .tune import add_tune

# Each subcommand registers itself: a function that adds its parser and sets `handler`. In --help order.
_SUBCOMMANDS: list[Callable[[argparse._SubParsersAction], None]] = [
    add_plan,
    add_view,
    add_simulate,
    add_compose,
    add_export,
    add_import,
    add_check,
    add_plot,
    add_shoot,
    add_turn,
    add_shot,
    add_feasibility,
    add_path,
    add_replay,
    add_tune,
    add_bench,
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
    args.outputs = Outputs(args)
    try:
        status = handler(args)
        args.outputs.commit()  # only now: a command that fails writes nothing
        sys.stdout.flush()  # a closed pipe shows up here, not at interpreter exit
        return status
    except BrokenPipeError:
        return _stdout_closed()
    except BasebotError as exc:
        return error(exc)
    except OSError as exc:  # writing an output file: no permission, disk full, a folder in the way
        where = exc.filename2 or exc.filename  # os.replace(temp, output): the output is filename2
        return error(f"cannot write {where}: {exc.strerror}" if where and exc.strerror else exc)
    except ArithmeticError as exc:  # an overflow from huge values in a robot or field file
        return error(
            f"numerical {type(exc).__name__} ({exc}): a value of --robot, --field or an argument is too "
            "large or too small for the computation"
        )
    finally:
        args.outputs.discard()
