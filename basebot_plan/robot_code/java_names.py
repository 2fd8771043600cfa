"""Java names: the class a file must declare, a package name, TeamCode's default package.

This module imports nothing heavy, so the command line can read :data:`DEFAULT_PACKAGE` while it builds
its parser.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from ..errors import ParameterError

DEFAULT_PACKAGE = "org.firstinspires.ftc.teamcode"
"""The package the exports declare by default: TeamCode's, where both quickstarts put their classes."""

JAVA_NAME = re.compile(r"[A-Za-z_$][A-Za-z0-9_$]*")
JAVA_KEYWORDS = frozenset(
    "abstract assert boolean break byte case catch char class const continue default do double else enum "
    "extends final finally float for goto if implements import instanceof int interface long native new "
    "package private protected public return short static strictfp super switch synchronized this throw "
    "throws transient try void volatile while true false null var record yield".split()
)


def java_package(package: object) -> str:
    """``package`` if it is a dotted Java package name (each part a Java identifier, not a keyword),
    else a ParameterError."""
    parts = package.split(".") if isinstance(package, str) else [None]
    if not all(isinstance(p, str) and JAVA_NAME.fullmatch(p) and p not in JAVA_KEYWORDS for p in parts):
        raise ParameterError(
            f"package must be a Java package name (dot-separated identifiers, e.g. {DEFAULT_PACKAGE}), "
            f"got {package!r}"
        )
    return package


def java_class_name(class_name: object) -> str:
    """``class_name`` if it is a Java identifier and not a keyword, else a ParameterError."""
    if not isinstance(class_name, str) or not JAVA_NAME.fullmatch(class_name) or class_name in JAVA_KEYWORDS:
        raise ParameterError(f"class_name must be a Java identifier, got {class_name!r}")
    return class_name


def declared_class_name(path: str | os.PathLike | None, class_name: object) -> str:
    """The class an export declares: ``class_name`` (a Java identifier, not a keyword) when given, else
    the file's (:func:`class_name_for_file`), ``BasebotAuto`` without either.

    Raises:
        ParameterError: a bad ``class_name`` or file name, or a ``class_name`` that is not the file's
            (javac refuses a public class in a file named otherwise).
    """
    from_file = None if path is None else class_name_for_file(path)
    if class_name is None:
        return from_file or "BasebotAuto"
    name = java_class_name(class_name)
    if from_file is not None and name != from_file:
        raise ParameterError(
            f"class_name {name!r} is not the file's name {Path(path).name!r}: Java names a public class "
            f"after its file; write it to {name}.java or leave class_name out"
        )
    return name


def class_name_for_file(path: str | os.PathLike) -> str:
    """The class a ``.java`` file must declare: Java names a public class after its file, so
    ``MyAuto.java`` holds ``MyAuto``.

    Raises:
        ParameterError: the file does not end in ``.java``, or its name is not a Java class name (the
            message names the file and suggests one, ``my-auto.java`` -> ``MyAuto.java``).
    """
    file = Path(path)
    suggestion = _suggest_class_name(file.stem)
    if file.suffix != ".java":
        raise ParameterError(
            f"{str(path)!r} must end in .java: a Java class lives in a file named after it, e.g. "
            f"{suggestion}.java"
        )
    name = file.stem
    if not JAVA_NAME.fullmatch(name) or name in JAVA_KEYWORDS:
        raise ParameterError(
            f"{str(path)!r}: Java names a class after its file, and {name!r} is not a Java class name "
            f"(letters, digits, _ or $, not starting with a digit, not a keyword); name the file e.g. "
            f"{suggestion}.java"
        )
    return name


def _suggest_class_name(text: str) -> str:
    """A Java class name made of the letters and digits of ``text``: ``my-auto`` -> ``MyAuto``."""
    name = "".join(w[:1].upper() + w[1:] for w in re.findall(r"[A-Za-z0-9]+", text)) or "BasebotAuto"
    return "Auto" + name if name[0].isdigit() else name
