"""Reading problem files: one place that turns I/O and TOML syntax errors into ProblemFileError,
and one that finds the problem files shipped with the package."""

from __future__ import annotations

import re
import tomllib
from importlib.resources import files
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import Any

from .errors import ProblemFileError

# The repository's problems/ folder, mapped onto this package name by pyproject.toml
# ([tool.setuptools] package-dir): an editable install reads the folder itself, a wheel holds a copy.
_PROBLEMS_PACKAGE = "basebot_plan._problems"


def default_problem_file(relative: str) -> Traversable:
    """A file of the problems/ folder that ships with the package, e.g. ``"fields/decode.toml"``.

    Found with :mod:`importlib.resources`, so it works from an editable install and a wheel alike
    (a :class:`pathlib.Path` in both: ``str()`` of it is the file's path), and from an uninstalled
    source checkout. Not checked for existence: reading a missing one raises
    :class:`~basebot_plan.errors.ProblemFileError` in :func:`read_toml`.
    """
    try:
        resource: Traversable = files(_PROBLEMS_PACKAGE)
    except ModuleNotFoundError:
        # Not installed (a source checkout put on sys.path by hand): the mapping does not exist, but
        # the folder is right next to the package.
        resource = Path(__file__).resolve().parent.parent / "problems"
    for part in relative.split("/"):
        resource = resource / part
    return resource


def read_toml(path: str | Path | Traversable, kind: str) -> dict[str, Any]:
    """The parsed TOML of ``path``; ``kind`` ("robot file", "field file") names it in errors.

    Raises:
        ProblemFileError: the file cannot be read, or is not valid TOML (with its line).
    """
    if isinstance(path, str):
        path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ProblemFileError(str(path), "", f"cannot read {kind}: {exc.strerror}") from exc
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        # Python 3.11's tomllib puts the position only in the message: "... (at line 3, column 6)".
        match = re.search(r"at line (\d+)", str(exc))
        line = int(match.group(1)) if match else None
        raise ProblemFileError(str(path), "", f"not valid TOML: {exc}", line=line) from exc
