"""A team's source file as the readers see it: its tokens, its constants, its builder chains
(``receiver.first(...).call(...)...``) and the loops a chain must not sit in.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from ..._files import check_path
from ...errors import ProblemFileError
from .expressions import Constants, Expression, fail
from .lexer import Token, tokenize
from .values import Value

MAX_SOURCE_BYTES = 2_000_000
"""The largest source file read (bytes): a TeamCode OpMode is a few tens of kilobytes."""

_LOOP_WORDS = frozenset({"for", "while", "do", "repeat", "forEach"})


@dataclass(frozen=True)
class Call:
    """One call of a chain: ``name(args)`` at ``token``; ``spans``: each argument's token range
    [start, end)."""

    name: str
    token: Token
    spans: tuple[tuple[int, int], ...]

    @property
    def line(self) -> int:
        return self.token.line


@dataclass(frozen=True)
class Chain:
    """``receiver.calls[0](...).calls[1](...)...``: ``first`` is the index of the first call's name;
    ``variable`` the name it is assigned to (``TrajectoryActionBuilder tab1 = ...``) or ``""``;
    ``continues`` the builder variable it starts from (``tab1.endTrajectory().fresh()...``) or ``""``."""

    first: int
    calls: tuple[Call, ...]
    variable: str = ""
    continues: str = ""


class SourceFile:
    """A Java or Kotlin file read into tokens and constants (:class:`~.expressions.Constants`).

    Attributes:
        source: the file's name, for errors.
        kotlin: whether it is Kotlin (``.kt``; line breaks end statements).
        tokens: its tokens.
        constants: its named constants.
    """

    def __init__(self, text: str, source: str, kotlin: bool = False):
        self.source, self.kotlin = source, kotlin
        self.tokens = tokenize(text, source)
        self.constants = Constants(self.tokens, source, kotlin)
        self._loops = _loop_blocks(self.tokens)

    @classmethod
    def read(cls, path: str | os.PathLike) -> SourceFile:
        """Read a ``.java`` or ``.kt`` file (ProblemFileError: missing, too large, not UTF-8)."""
        path = Path(check_path(path, "path"))
        try:
            data = path.read_bytes()
        except OSError as exc:
            raise ProblemFileError(
                str(path), "", f"cannot read the team's source: {exc.strerror or exc}"
            ) from exc
        if len(data) > MAX_SOURCE_BYTES:
            raise ProblemFileError(
                str(path), "", f"is {len(data)} bytes; a team's auto is at most {MAX_SOURCE_BYTES} bytes"
            )
        try:
            text = data.decode("utf-8-sig")
        except UnicodeDecodeError as exc:
            raise ProblemFileError(
                str(path), "", f"is not UTF-8 text ({exc.reason} at byte {exc.start})"
            ) from exc
        return cls(text.replace("\r\n", "\n"), str(path), kotlin=path.suffix == ".kt")

    def error(self, token: Token | None, message: str, what: str = "") -> ProblemFileError:
        return fail(self.source, token, message, what)

    def argument(self, call: Call, index: int) -> Value:
        """The value of argument ``index`` of ``call``; all of it must read as one expression."""
        start, end = call.spans[index]
        value, stop = Expression(self.constants, start).parse()
        if stop != end:
            token = self.tokens[stop]
            raise self.error(
                token,
                f"cannot read argument {index + 1} of {call.name}(...) past {token.text!r}: the reader takes "
                "numbers, constants, arithmetic and the library's values, not the team's own calls",
                call.name,
            )
        return value

    def text(self, start: int, end: int) -> str:
        """The tokens [start, end) joined, for notes (``shooter.fire()``)."""
        out = ""
        for token in self.tokens[start:end]:
            sep = "" if not out or token.text in ".,()[]" or out.endswith(("(", ".", "[")) else " "
            out += ("" if token.text == "," else sep) + token.text + (" " if token.text == "," else "")
        return out.strip()

    def chains(self, first_names: frozenset[str], builder_variables: bool = False) -> list[Chain]:
        """Every chain whose first call is one of ``first_names`` (``actionBuilder``, ``pathBuilder``), in
        source order; with ``builder_variables``, also the chains that start from a variable assigned
        one of those (``tab1.endTrajectory().fresh()...``). A chain inside a loop is a
        ProblemFileError naming the loop's line."""
        out: list[Chain] = []
        variables: set[str] = set()
        tokens = self.tokens
        for i, token in enumerate(tokens):
            start = None
            continues = ""
            if token.kind == "name" and token.text in first_names and _next_text(tokens, i) == "(":
                start = i
            elif builder_variables and token.text in variables and _next_text(tokens, i) == ".":
                if i + 2 < len(tokens) and tokens[i + 2].text in ("endTrajectory", "fresh"):
                    start, continues = i + 2, token.text
            if start is None:
                continue
            calls = self._calls(start)
            loop = self._loop_around(i)
            if loop is not None:
                raise self.error(
                    tokens[i],
                    f"this {token.text} chain is inside a loop ({loop.text!r} at line {loop.line}): the "
                    "reader does not run code, so it cannot know how often the loop runs; write each call "
                    "out (one call per leg)",
                    token.text,
                )
            variable = _assigned_to(tokens, i if not continues else i)
            if variable:
                variables.add(variable)
            out.append(Chain(start, tuple(calls), variable, continues))
        return out

    def path_statements(self, setters: frozenset[str]) -> list[Chain]:
        """Pedro's single paths, ``name = new Path(curve);`` then ``name.setter(...);`` statements, each as
        a chain ``Path(...)``, ``addPath(curve)``, then its setters (``setters``: the method names taken)
        in source order. A path inside a loop is a ProblemFileError as a chain is."""
        out = []
        tokens = self.tokens
        at: dict[str, list[int]] = {}
        for j, token in enumerate(tokens[:-3]):
            if token.kind == "name" and tokens[j + 1].text == "." and tokens[j + 2].text in setters:
                at.setdefault(token.text, []).append(j)
        for i, token in enumerate(tokens[:-2]):
            if token.text != "new" or tokens[i + 1].text != "Path" or _next_text(tokens, i + 1) != "(":
                continue
            spans, _ = _argument_spans(tokens, i + 2, self)
            variable = _assigned_to(tokens, i)
            loop = self._loop_around(i)
            if loop is not None:
                raise self.error(
                    token, f"this new Path is inside a loop ({loop.text!r} at line {loop.line})", "Path"
                )
            calls = [Call("Path", tokens[i + 1], ()), Call("addPath", tokens[i + 1], spans)]
            for j in at.get(variable, []) if variable else []:
                if j > i and _next_text(tokens, j + 2) == "(":
                    setter_spans, _ = _argument_spans(tokens, j + 3, self)
                    calls.append(Call(tokens[j + 2].text, tokens[j + 2], setter_spans))
            out.append(Chain(i, tuple(calls), variable))
        return out

    def _calls(self, i: int) -> list[Call]:
        tokens = self.tokens
        calls = []
        while i < len(tokens) and tokens[i].kind == "name" and _next_text(tokens, i) == "(":
            spans, end = _argument_spans(tokens, i + 1, self)
            calls.append(Call(tokens[i].text, tokens[i], spans))
            if _next_text(tokens, end - 1) == "." and end + 1 < len(tokens):
                i = end + 1
            else:
                break
        return calls

    def _loop_around(self, i: int) -> Token | None:
        for lo, hi, word in self._loops:
            if lo < i < hi:
                return word
        return None

    def calls_named(self, name: str) -> list[Call]:
        """Every call ``name(...)`` in the file (for settings such as Pedro's ``xVelocity(60)``)."""
        out = []
        for i, token in enumerate(self.tokens):
            if token.kind == "name" and token.text == name and _next_text(self.tokens, i) == "(":
                spans, _ = _argument_spans(self.tokens, i + 1, self)
                out.append(Call(name, token, spans))
        return out


def _next_text(tokens: list[Token], i: int) -> str:
    return tokens[i + 1].text if i + 1 < len(tokens) else ""


def _argument_spans(tokens: list[Token], open_index: int, file: SourceFile) -> tuple[tuple, int]:
    """The argument spans of the call whose ``(`` is at ``open_index`` and the index after its ``)``."""
    depth, start, spans = 0, open_index + 1, []
    for i in range(open_index, len(tokens)):
        text = tokens[i].text
        if text in "([{":
            depth += 1
        elif text in ")]}":
            depth -= 1
            if depth == 0:
                if i > start or spans:
                    spans.append((start, i))
                return tuple(spans), i + 1
        elif text == "," and depth == 1:
            spans.append((start, i))
            start = i + 1
    raise file.error(tokens[open_index], "this call's '(' is never closed", tokens[open_index - 1].text)


def _assigned_to(tokens: list[Token], i: int) -> str:
    """The variable a chain starting near ``i`` is assigned to: the name before the ``=`` that begins
    its statement (``tab1 = drive.actionBuilder(...)``), or ``""``."""
    j = i - 1
    while j > 0 and (tokens[j].kind == "name" or tokens[j].text == "."):
        j -= 1
    if j >= 1 and tokens[j].text == "=" and tokens[j - 1].kind == "name":
        return tokens[j - 1].text
    return ""


def _loop_blocks(tokens: list[Token]) -> list[tuple[int, int, Token]]:
    """(open, close, loop word) of every brace block a loop opens (``for (...) {``, ``while (...) {``,
    ``do {``, Kotlin ``repeat(n) {``, ``.forEach {``)."""
    stack: list[tuple[int, Token | None]] = []
    out = []
    for i, token in enumerate(tokens):
        if token.text == "{":
            stack.append((i, _loop_word(tokens, i)))
        elif token.text == "}" and stack:
            lo, word = stack.pop()
            if word is not None:
                out.append((lo, i, word))
    return out


def _loop_word(tokens: list[Token], brace: int) -> Token | None:
    j = brace - 1
    if j >= 0 and tokens[j].text in _LOOP_WORDS:
        return tokens[j]
    if j >= 0 and tokens[j].text == ")":
        depth = 0
        while j >= 0:
            if tokens[j].text == ")":
                depth += 1
            elif tokens[j].text == "(":
                depth -= 1
                if depth == 0:
                    break
            j -= 1
        if j >= 1 and tokens[j - 1].text in _LOOP_WORDS:
            return tokens[j - 1]
    return None
