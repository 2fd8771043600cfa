"""Reading problem files: one place that turns I/O, encoding and TOML syntax errors into
ProblemFileError, one that finds the problem files shipped with the package, and the checks every file
reader shares (a path argument's type, a UTF-8 error's position)."""

from __future__ import annotations

import os
import re
import reprlib
import sys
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


MAX_PROBLEM_FILE_BYTES = 1 << 20
"""Largest robot, field or routine file (bytes) :func:`read_toml` reads: 1 MiB. The shipped files are
at most 10 kB; anything near the bound is the wrong file (or an endless stream such as ``/dev/zero``)."""
MAX_TOML_NESTING = 32
"""Deepest nesting of arrays and inline tables :func:`read_toml` parses. The shipped problem files nest at
most 2 deep (a polygon's list of [x, y] vertices); tomllib recurses a few frames per level and ends in a
RecursionError some hundreds of levels deep, so a deeper file is refused before it is parsed."""

# What hides brackets from the nesting count: TOML strings (multi-line first) and comments. Each string
# runs to its closing quotes or, unclosed, to the end of its line (or text): once its opening quote
# matches it always matches, and its alternatives are exclusive, so the scan is linear on any text (an
# unclosed string tried again from every later quote would be quadratic).
_TOML_SKIP = re.compile(
    r'"""(?:[^"\\]|\\[\s\S]?|"(?!""))*(?:"""|\Z)'  # multi-line basic string
    r"|'''[\s\S]*?(?:'''|\Z)"  # multi-line literal string
    r'|"(?:[^"\\\n]|\\[^\n]?)*(?:"|(?=\n)|\Z)'  # basic string
    r"|'[^'\n]*(?:'|(?=\n)|\Z)"  # literal string
    r"|#[^\n]*"  # comment
)


def _toml_too_deep(text: str, max_depth: int) -> int | None:
    """The line (1-based) where ``text``'s arrays and inline tables first nest deeper than ``max_depth``,
    or ``None``; brackets in strings and comments do not count (a table header counts 1 or 2 on its
    line). Linear in the text and vectorised."""
    import numpy as np

    plain = _TOML_SKIP.sub(lambda m: "\n" * m.group().count("\n"), text).encode("utf-8")
    codes = np.frombuffer(plain, dtype=np.uint8)
    step = np.isin(codes, (ord("["), ord("{"))).astype(np.int64) - np.isin(codes, (ord("]"), ord("}")))
    deep = np.flatnonzero(np.cumsum(step) > max_depth)
    return None if deep.size == 0 else int(np.count_nonzero(codes[: deep[0]] == ord("\n"))) + 1


def read_toml(path: str | os.PathLike | Traversable, kind: str) -> dict[str, Any]:
    """The parsed TOML of ``path``; ``kind`` ("robot file", "field file") names it in errors.

    The file must be UTF-8 (as TOML requires); a byte-order mark at its start is skipped (editors on
    Windows write one); line ends are read as :meth:`pathlib.Path.read_text` reads them (CR LF and a
    lone CR become LF). At most :data:`MAX_PROBLEM_FILE_BYTES` are read, and arrays and inline tables
    may nest at most :data:`MAX_TOML_NESTING` deep.

    Raises:
        ParameterError: ``path`` is not a str, an os.PathLike or a Traversable.
        ProblemFileError: the file is missing, a folder or unreadable, larger than
            :data:`MAX_PROBLEM_FILE_BYTES`, is not UTF-8 (with the byte offset and line), nests deeper than
            :data:`MAX_TOML_NESTING` (with the line), or is not valid TOML (with its line; also an integer
            longer than Python converts).
    """
    if not isinstance(path, Traversable):
        path = check_path(path, "path")
    try:
        with path.open("rb") as handle:
            data = handle.read(MAX_PROBLEM_FILE_BYTES + 1)  # one more byte tells a file over the bound
    except (OSError, ValueError) as exc:
        raise ProblemFileError(str(path), "", f"cannot read {kind}: {read_error(exc)}") from exc
    if len(data) > MAX_PROBLEM_FILE_BYTES:
        raise ProblemFileError(
            str(path),
            "",
            f"{kind} is larger than {MAX_PROBLEM_FILE_BYTES} bytes (MAX_PROBLEM_FILE_BYTES, 1 MiB); "
            f"expected a small text file",
        )
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        message, line = utf8_error(data, exc)
        raise ProblemFileError(str(path), "", f"{kind} is {message}", line=line) from exc
    text = text.removeprefix("\ufeff").replace("\r\n", "\n").replace("\r", "\n")
    line = _toml_too_deep(text, MAX_TOML_NESTING)
    if line is not None:
        raise ProblemFileError(
            str(path),
            "",
            f"{kind} nests arrays and inline tables more than {MAX_TOML_NESTING} deep "
            f"(MAX_TOML_NESTING); expected at most {MAX_TOML_NESTING}",
            line=line,
        )
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        # Python 3.11's tomllib puts the position only in the message: "... (at line 3, column 6)".
        match = re.search(r"at line (\d+)", str(exc))
        line = int(match.group(1)) if match else None
        raise ProblemFileError(str(path), "", f"not valid TOML: {exc}", line=line) from exc
    except ValueError as exc:  # the only other one: an integer longer than Python converts
        digits = sys.get_int_max_str_digits()
        number = re.search(rf"\d{{{digits + 1},}}", text)
        line = text.count("\n", 0, number.start()) + 1 if number else None
        raise ProblemFileError(
            str(path),
            "",
            f"{kind} holds an integer of more than {digits} digits; expected a number a {kind} can hold",
            line=line,
        ) from exc


_TOML_HEADER = re.compile(r"^\s*\[\s*([^\[\]#]+?)\s*\]\s*(?:#.*)?$")
_TOML_KEY = re.compile(r"^\s*([A-Za-z0-9_\-.\"' ]+?)\s*=")


def _toml_name(key: str) -> str:
    """A TOML key or table name as a dotted path: ``"a" . b`` -> ``a.b`` (quotes and spaces dropped)."""
    return ".".join(part.strip().strip("\"'") for part in key.split("."))


def toml_key_line(path: str | os.PathLike | Traversable, key_path: str) -> int | None:
    """The line (1-based) of ``key_path`` (``"feedforward.ks_volts"``, or a table ``"feedforward"``) in
    the TOML file ``path``, for an error that names the key; ``None`` where it cannot be found (the file
    is unreadable now, or the key sits in an inline table). Reads the file again: call it only for an
    error."""
    try:
        with (path if isinstance(path, Traversable) else Path(os.fspath(path))).open("rb") as handle:
            data = handle.read(MAX_PROBLEM_FILE_BYTES)
    except (OSError, ValueError):
        return None
    table = ""
    for number, line in enumerate(data.decode("utf-8", "replace").removeprefix("\ufeff").splitlines(), 1):
        if header := _TOML_HEADER.match(line):
            table = _toml_name(header.group(1))
            if table == key_path:
                return number
        elif key := _TOML_KEY.match(line):
            name = _toml_name(key.group(1))
            if (f"{table}.{name}" if table else name) == key_path:
                return number
    return None


def read_log_text(path: str | os.PathLike, kind: str, *, max_bytes: int | None = None) -> tuple[Path, str]:
    """A log's path and its text, UTF-8 (a byte-order mark allowed). ``kind`` ("ramp log") names the
    file in errors; with ``max_bytes``, at most that many bytes (and one more, to tell) are read.

    Raises:
        ParameterError: ``path`` is not a str or os.PathLike.
        LogFormatError: the file is missing, a folder or unreadable, longer than ``max_bytes``, or not
            UTF-8 (with the line).
    """
    from .errors import LogFormatError

    path = check_path(path, "path")
    try:
        with path.open("rb") as handle:
            data = handle.read() if max_bytes is None else handle.read(max_bytes + 1)
    except (OSError, ValueError) as exc:
        raise LogFormatError(f"{path}: cannot read {kind}: {read_error(exc)}") from exc
    if max_bytes is not None and len(data) > max_bytes:
        raise LogFormatError(f"{path}: {kind} is larger than {max_bytes} bytes, the most this reader accepts")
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


# A JSON string (JSON forbids raw newlines in one), so that blanking the strings keeps the lines.
_JSON_STRING = re.compile(r'"(?:[^"\\\n]|\\.)*"')
_JSON_DEPTH_CHUNK = 1 << 20


def json_too_deep(text: str, max_depth: int) -> int | None:
    """The line (1-based) where ``text``'s arrays and objects first nest deeper than ``max_depth``, or
    ``None``; brackets inside strings do not count. Linear in the text and vectorised, so a file of
    nothing but brackets is scanned in a moment, before a parser recurses into it."""
    import numpy as np

    plain = np.frombuffer(_JSON_STRING.sub('""', text).encode("utf-8"), dtype=np.uint8)
    depth = 0
    for start in range(0, plain.size, _JSON_DEPTH_CHUNK):
        chunk = plain[start : start + _JSON_DEPTH_CHUNK]
        opens = (chunk == ord("[")) | (chunk == ord("{"))
        marks = np.flatnonzero(opens | (chunk == ord("]")) | (chunk == ord("}")))  # the brackets only
        if not marks.size:
            continue
        level = depth + np.cumsum(np.where(opens[marks], 1, -1))
        deep = np.flatnonzero(level > max_depth)
        if deep.size:
            return int(np.count_nonzero(plain[: start + marks[deep[0]]] == ord("\n"))) + 1
        depth = int(level[-1])
    return None


def read_json_log(path: str | os.PathLike, kind: str, *, max_bytes: int, max_depth: int) -> tuple[Path, Any]:
    """A JSON log's path and its parsed value: :func:`read_log_text` with ``max_bytes``, refused before
    parsing where it nests deeper than ``max_depth`` (:func:`json_too_deep`).

    Raises:
        ParameterError: ``path`` is not a str or os.PathLike.
        LogFormatError: as :func:`read_log_text`; nested too deep (with the line; a deep nesting never
            reaches the parser, whose recursion limit is far deeper); not valid JSON (with the line), or an
            integer longer than Python converts (``sys.get_int_max_str_digits``).
    """
    import json
    import sys

    from .errors import LogFormatError

    path, text = read_log_text(path, kind, max_bytes=max_bytes)
    line = json_too_deep(text, max_depth)
    if line is not None:
        raise LogFormatError(
            f"{path}, line {line}: {kind} nests arrays and objects more than {max_depth} deep; expected at "
            f"most {max_depth}",
            offset=line,
        )
    try:
        return path, json.loads(text)
    except json.JSONDecodeError as exc:
        raise LogFormatError(f"{path}: not valid JSON: {exc}", offset=exc.lineno) from exc
    except ValueError as exc:  # the only other one: an integer longer than Python converts
        digits = sys.get_int_max_str_digits()
        number = re.search(rf"\d{{{digits + 1},}}", text)
        line = text.count("\n", 0, number.start()) + 1 if number else None
        raise LogFormatError(
            f"{path}" + (f", line {line}" if line else "") + f": {kind} holds an integer of more than "
            f"{digits} digits ({number.group()[:12] if number else ''}...); expected numbers a log can hold",
            offset=line,
        ) from exc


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
