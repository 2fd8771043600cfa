"""Read a team's auto from its Java or Kotlin source (docs/import.md): which library it uses, then that
library's reader."""

from __future__ import annotations

import os

from ...errors import ParameterError
from .model import TeamAuto
from .pedro_reader import read_pedro
from .roadrunner_reader import read_roadrunner
from .source import SourceFile

LIBRARIES = ("roadrunner", "pedro")


def read_team_code(path: str | os.PathLike, library: str | None = None) -> TeamAuto:
    """The motion of the team's auto at ``path`` (``.java`` or ``.kt``), read without running it.

    Args:
        path: the source file.
        library: ``"roadrunner"`` or ``"pedro"``; ``None``: the one the file uses (``actionBuilder`` or
            ``pathBuilder``).

    Raises:
        ParameterError: ``library`` is not one of :data:`LIBRARIES`.
        ProblemFileError: the file cannot be read, uses both or neither library (without ``library``), or
            holds what the reader does not take (the file, the line and what it takes there).
    """
    if library is not None and library not in LIBRARIES:
        raise ParameterError(f"library must be one of {list(LIBRARIES)}, got {library!r}")
    file = SourceFile.read(path)
    if library is None:
        names = {t.text for t in file.tokens if t.kind == "name"}
        found = [
            lib for lib, word in (("roadrunner", "actionBuilder"), ("pedro", "pathBuilder")) if word in names
        ]
        if len(found) != 1:
            what = "both actionBuilder and pathBuilder" if found else "neither actionBuilder nor pathBuilder"
            raise file.error(None, f"uses {what}: say which library with --library roadrunner or pedro")
        library = found[0]
    return read_roadrunner(file) if library == "roadrunner" else read_pedro(file)
