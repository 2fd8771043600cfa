"""Reading problem files: one place that turns I/O, encoding and TOML syntax errors into
ProblemFileError, one that finds the problem files shipped with the package, and the checks every file
reader shares (a path argument's type, a UTF-8 error's position)."""

from __future__ import annotations

import os
import re
import reprlib
import tempfile
import tomllib
from collections.abc import Callable
from importlib.resources import files
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import Any, BinaryIO

from .errors import ParameterError, ProblemFileError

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


def check_path(path: object, name: str, *, or_else: str = "") -> Path:
    """``path`` as a :class:`~pathlib.Path`: a ``str`` or an :class:`os.PathLike` (whose
    :func:`os.fspath` is a ``str``).

    Args:
        path: the argument to check.
        name: its name, for the error.
        or_else: what else the caller accepts (checked before), for the error: ``"the log's bytes"``.

    Raises:
        ParameterError: anything else (an int, ``None``, a list, bytes), naming ``name``.
    """
    if isinstance(path, str | os.PathLike):
        fspath = os.fspath(path)
        if isinstance(fspath, str):
            return Path(fspath)
    expected = "a str or an os.PathLike giving a str" + (f", or {or_else}" if or_else else "")
    raise ParameterError(f"{name} must be {expected}, got {reprlib.repr(path)} ({type(path).__name__})")


def utf8_error(data: bytes, exc: UnicodeDecodeError) -> tuple[str, int]:
    """What ``exc``, raised decoding ``data`` as UTF-8, says in this project's words, and the line
    (1-based, as :meth:`str.splitlines` counts them) of the first bad byte."""
    line = len((data[: exc.start].decode("utf-8") + "x").splitlines())
    bad = data[exc.start : exc.end]
    what = ("byte " if len(bad) == 1 else "bytes ") + " ".join(f"0x{b:02x}" for b in bad)
    return f"not UTF-8 text: {what} at byte offset {exc.start} ({exc.reason}); expected UTF-8", line


def read_error(exc: OSError | ValueError) -> str:
    """Why a file could not be opened or read: the OS's reason (``"No such file or directory"``), or a
    path :func:`open` refuses (``"embedded null byte"``)."""
    return (exc.strerror if isinstance(exc, OSError) else None) or str(exc)


def read_toml(path: str | os.PathLike | Traversable, kind: str) -> dict[str, Any]:
    """The parsed TOML of ``path``; ``kind`` ("robot file", "field file") names it in errors.

    The file must be UTF-8 (as TOML requires); line ends are read as :meth:`pathlib.Path.read_text`
    reads them (CR LF and a lone CR become LF).

    Raises:
        ParameterError: ``path`` is not a str, an os.PathLike or a Traversable.
        ProblemFileError: the file is missing, a folder or unreadable, is not UTF-8 (with the byte offset
            and line), or is not valid TOML (with its line).
    """
    if not isinstance(path, Traversable):
        path = check_path(path, "path")
    try:
        data = path.read_bytes()
    except (OSError, ValueError) as exc:
        raise ProblemFileError(str(path), "", f"cannot read {kind}: {read_error(exc)}") from exc
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        message, line = utf8_error(data, exc)
        raise ProblemFileError(str(path), "", f"{kind} is {message}", line=line) from exc
    text = text.replace("\r\n", "\n").replace("\r", "\n")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        # Python 3.11's tomllib puts the position only in the message: "... (at line 3, column 6)".
        match = re.search(r"at line (\d+)", str(exc))
        line = int(match.group(1)) if match else None
        raise ProblemFileError(str(path), "", f"not valid TOML: {exc}", line=line) from exc


def read_log_text(path: str | os.PathLike, kind: str) -> tuple[Path, str]:
    """A log's path and its text, UTF-8 (a byte-order mark allowed). ``kind`` ("ramp log") names the
    file in errors.

    Raises:
        ParameterError: ``path`` is not a str or os.PathLike.
        LogFormatError: the file is missing, a folder or unreadable, or not UTF-8 (with the line).
    """
    from .errors import LogFormatError

    path = check_path(path, "path")
    try:
        data = path.read_bytes()
    except (OSError, ValueError) as exc:
        raise LogFormatError(f"{path}: cannot read {kind}: {read_error(exc)}") from exc
    try:
        return path, data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        message, line = utf8_error(data, exc)
        raise LogFormatError(f"{path}, line {line}: {kind} is {message}", offset=line) from exc


def read_csv_lines(path: str | os.PathLike, kind: str) -> list[tuple[int, str]]:
    """The lines of a CSV file that hold something, numbered from 1: blank lines and lines starting with
    ``#`` (comments) left out (errors as :func:`read_log_text`)."""
    _, text = read_log_text(path, kind)
    lines = text.splitlines()
    return [(n, line) for n, line in enumerate(lines, start=1) if line.strip() and not line.startswith("#")]


def write_atomic(path: Path, write: Callable[[BinaryIO], None]) -> Path:
    """Write ``path`` through ``write(handle)`` (a binary file) atomically: a temp file in the same
    folder, then ``os.replace``, so an interrupted write never leaves half a file (docs/design.md §7).
    The file gets ordinary permissions (0666 less the umask; ``mkstemp`` alone makes it 0600).

    Raises:
        ParameterError: the folder is missing or the file cannot be written (the OS's reason).
    """
    path = Path(path)
    folder = path.resolve().parent
    if not folder.is_dir():
        raise ParameterError(f"path's folder {str(folder)!r} does not exist")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise ParameterError(f"cannot write {str(path)!r}: {read_error(exc)}") from exc
    try:
        with os.fdopen(fd, "wb") as handle:
            write(handle)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise ParameterError(f"cannot write {str(path)!r}: {read_error(exc)}") from exc
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
