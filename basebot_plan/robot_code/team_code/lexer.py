"""Tokens of a Java or Kotlin source file, with their lines: what the team-code reader parses.

Comments and whitespace are dropped; each token remembers its line (1-based) and whether a line break
came before it (Kotlin ends a statement at a line break). String, character and raw-string literals are
single tokens, so a ``//`` inside a string is not a comment.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ...errors import ProblemFileError

_TOKEN = re.compile(
    r"""
    (?P<space>[ \t\f\r]+)
  | (?P<newline>\n)
  | (?P<line_comment>//[^\n]*)
  | (?P<block_comment>/\*.*?\*/)
  | (?P<raw_string>\"\"\".*?\"\"\")
  | (?P<string>"(?:[^"\\\n]|\\.)*")
  | (?P<char>'(?:[^'\\\n]|\\.)+')
  | (?P<number>(?:\d[\d_]*\.?[\d_]*|\.\d[\d_]*)(?:[eE][+-]?\d+)?[dDfFlL]?)
  | (?P<name>[A-Za-z_$][A-Za-z0-9_$]*)
  | (?P<op>->|::|==|!=|<=|>=|&&|\|\||\+\+|--|\+=|-=|\*=|/=|[-+*/%=<>!?:;,.(){}\[\]@&|^~])
    """,
    re.VERBOSE | re.DOTALL,
)


@dataclass(frozen=True)
class Token:
    """One token: ``kind`` (``"number"``, ``"name"``, ``"string"``, ``"op"``), its ``text``, its ``line``
    (1-based) and whether a line break came before it (``newline_before``)."""

    kind: str
    text: str
    line: int
    newline_before: bool


def tokenize(text: str, source: str) -> list[Token]:
    """The tokens of ``text`` (Java or Kotlin), comments dropped.

    Raises:
        ProblemFileError: a character no Java or Kotlin token starts with, or an unclosed comment or
            string (naming ``source`` and the line).
    """
    tokens: list[Token] = []
    line, pos, newline = 1, 0, True
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if match is None:
            what = "an unclosed comment or string" if text[pos] in "/\"'" else f"the character {text[pos]!r}"
            raise ProblemFileError(source, "", f"cannot read {what}: expected Java or Kotlin source", line)
        kind, value = match.lastgroup, match.group()
        if kind in ("newline", "line_comment", "block_comment", "raw_string", "string", "char"):
            if kind in ("raw_string", "string", "char"):
                tokens.append(Token("string", value, line, newline))
                newline = False
            breaks = value.count("\n")
            line += breaks
            newline = newline or breaks > 0
        elif kind != "space":
            tokens.append(Token(kind, value, line, newline))
            newline = False
        pos = match.end()
    return tokens
