"""The rule of every command that writes files (README, "Command line"): an output that is one of the
command's inputs is refused, an existing file is replaced only with ``--force``, and the outputs are
written only when the whole command has succeeded, each atomically (:class:`Outputs`).
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from ..errors import ParameterError


def check_output(path: str | None) -> None:
    """Refuse an ``-o`` path before any work unless its suffix is a format matplotlib writes (its folder
    and the rest are :meth:`Outputs.stage`'s checks)."""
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


class Outputs:
    """The files one command writes, under the same rule for every command.

    - An output that is one of the command's inputs (its routine, robot, field or data files, the shipped
      default routine and field included) is refused, naming both; so is an output named twice.
    - An existing file is replaced only with ``--force``.
    - Nothing is written unless the command succeeds: :meth:`stage` gives the writer a path in a new
      folder beside the output, and :meth:`commit` moves every staged file over its output with
      :func:`os.replace` (atomic, the same folder) once the command has finished; a failure (or a full
      disk) discards them all, so no output is ever half written or left from a failed run.

    :func:`basebot_plan.cli.main` makes one per command (``args.outputs``); a handler stages each output
    before its work.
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
            from ..routines.routine_file import DEFAULT_ROUTINE_PATH

            named.append(("default routine file", Path(str(DEFAULT_ROUTINE_PATH))))
        if getattr(self._args, "field", "") is None:
            from ..field import DEFAULT_FIELD_PATH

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
