"""The reader of the expressions a team's auto gives its values with (:mod:`.values`).

Read without running anything: number literals, ``Math.toRadians`` / ``Math.toDegrees`` / ``Math.PI``
(and Kotlin's ``PI``, ``toRadians``), ``sqrt``, ``sin``, ``cos``, ``atan2``, ``hypot``, ``abs``, named
constants declared in the file (``double X = ...;``, ``static final Pose2d P = ...;``, Kotlin
``val X = ...``), ``+ - * /`` and parentheses, RoadRunner's ``Pose2d`` / ``Vector2d`` (``.position``,
``.heading``, ``.x``, ``.y``, vector sums and scaling), its velocity and acceleration constraints, and
Pedro's ``Pose``, ``BezierLine``, ``BezierCurve`` and ``HeadingInterpolator``. Anything else (a call of
the team's own, a value read at run time) is a :class:`~basebot_plan.errors.ProblemFileError` naming the
file, the line and what the reader takes there.
"""

from __future__ import annotations

import math

from ...errors import ProblemFileError
from .lexer import Token
from .values import AccelLimit, Bezier, Interpolation, PedroPose, Pose2, Value, Vec, VelLimit, is_number

MAX_DEPTH = 100
"""The deepest nesting of parentheses and calls an expression may have (Python's recursion stays far
from its limit)."""

_MATH = {
    "toRadians": (1, math.radians),
    "toDegrees": (1, math.degrees),
    "sqrt": (1, math.sqrt),
    "sin": (1, math.sin),
    "cos": (1, math.cos),
    "tan": (1, math.tan),
    "abs": (1, abs),
    "atan2": (2, math.atan2),
    "hypot": (2, math.hypot),
}
_DECLARED_TYPES = frozenset(
    "double float int long Double Float Int Integer Long Pose2d Vector2d Pose var val VelConstraint "
    "AccelConstraint TranslationalVelConstraint AngularVelConstraint MinVelConstraint ProfileAccelConstraint "
    "BezierLine BezierCurve HeadingInterpolator".split()
)
_NUMBER_TYPES = frozenset("double float int long Double Float Int Integer Long".split())
_LIST_CALLS = frozenset({"asList", "listOf", "of", "arrayListOf", "mutableListOf"})
READS = (
    "numbers, Math.toRadians/toDegrees/PI/sqrt/sin/cos/atan2/hypot/abs, constants declared in this file, "
    "+ - * / and parentheses, new Pose2d/Vector2d/Pose(...), .position/.heading/.x/.y, RoadRunner's "
    "TranslationalVelConstraint/AngularVelConstraint/MinVelConstraint/ProfileAccelConstraint and Pedro's "
    "BezierLine/BezierCurve/HeadingInterpolator"
)
"""What an expression may hold, for the errors."""


def fail(source: str, token: Token | None, message: str, what: str = "") -> ProblemFileError:
    """The reader's error at ``token``'s line (``source, line N: message``); ``what`` (the call or name
    being read) is kept as the error's ``key_path``, and the message names it too."""
    error = ProblemFileError(source, "", message, None if token is None else token.line)
    error.key_path = what
    return error


class Constants:
    """The named constants a file declares: each name's declarations (token index of the value), read
    when an expression uses the name (so a constant the motion does not use is never read)."""

    def __init__(self, tokens: list[Token], source: str, kotlin: bool):
        self.tokens, self.source, self.kotlin = tokens, source, kotlin
        self.declared: dict[str, list[int]] = {}
        self._values: dict[str, Value] = {}
        self._reading: set[str] = set()
        for i, token in enumerate(tokens[:-2]):
            if token.kind != "name" or token.text not in _DECLARED_TYPES:
                continue
            j = i + 1
            while True:  # `double a = 1, b = 2;` declares both
                name = tokens[j] if j < len(tokens) else None
                if name is None or name.kind != "name":
                    break
                k = j + 1
                if k < len(tokens) and tokens[k].text == ":" and self.kotlin:
                    k += 2  # val X: Double = ...
                if k >= len(tokens) or tokens[k].text != "=":
                    break
                self.declared.setdefault(name.text, []).append(k + 1)
                if token.text not in _NUMBER_TYPES:
                    break
                end = _skip_expression(tokens, k + 1)
                if end >= len(tokens) or tokens[end].text != ",":
                    break
                j = end + 1

    def value(self, name: Token) -> Value:
        """The value of the constant ``name`` (ProblemFileError: not declared, declared twice, a cycle, or
        a value the reader cannot read)."""
        text = name.text
        if text in self._values:
            return self._values[text]
        starts = self.declared.get(text)
        if not starts:
            raise fail(
                self.source,
                name,
                f"{text!r} is not a constant declared in this file; the reader takes {READS}",
                text,
            )
        if len(starts) > 1:
            lines = ", ".join(str(self.tokens[s].line) for s in starts)
            raise fail(
                self.source, name, f"{text!r} is declared more than once (lines {lines}): rename one", text
            )
        if text in self._reading:
            raise fail(self.source, name, f"{text!r} is defined in terms of itself", text)
        if len(self._reading) >= MAX_DEPTH:
            raise fail(
                self.source, name, f"{text!r}: constants defined through more than {MAX_DEPTH} others", text
            )
        self._reading.add(text)
        try:
            value, _ = Expression(self, starts[0]).parse()
        finally:
            self._reading.discard(text)
        self._values[text] = value
        return value


def _skip_expression(tokens: list[Token], i: int) -> int:
    """The index after the expression starting at ``i`` (balanced brackets, up to , ; or a closer)."""
    depth = 0
    while i < len(tokens):
        t = tokens[i].text
        if t in "([{":
            depth += 1
        elif t in ")]}":
            if depth == 0:
                return i
            depth -= 1
        elif depth == 0 and t in (",", ";"):
            return i
        i += 1
    return i


class Expression:
    """Recursive descent over one expression starting at token ``pos`` (:meth:`parse`)."""

    def __init__(self, constants: Constants, pos: int):
        self.c, self.tokens, self.pos = constants, constants.tokens, pos
        self.depth = 0

    # --- tokens --------------------------------------------------------------------------------

    def peek(self, k: int = 0) -> Token | None:
        i = self.pos + k
        return self.tokens[i] if i < len(self.tokens) else None

    def error(self, message: str, token: Token | None = None) -> ProblemFileError:
        token = token or self.peek() or (self.tokens[-1] if self.tokens else None)
        return fail(self.c.source, token, message, token.text if token else "")

    def expect(self, text: str) -> Token:
        token = self.peek()
        if token is None or token.text != text:
            found = "the end of the file" if token is None else repr(token.text)
            raise self.error(f"expected {text!r}, found {found}")
        self.pos += 1
        return token

    def at(self, text: str) -> bool:
        token = self.peek()
        return token is not None and token.text == text

    def binary_here(self) -> bool:
        """A binary operator continues the expression (in Kotlin, not after a line break)."""
        token = self.peek()
        return token is not None and not (self.c.kotlin and token.newline_before)

    # --- grammar -------------------------------------------------------------------------------

    def parse(self) -> tuple[Value, int]:
        """The expression's value and the index of the token after it."""
        value = self.additive()
        return value, self.pos

    def additive(self) -> Value:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise self.error(f"this expression nests more than {MAX_DEPTH} deep: the reader takes team autos")
        value = self.multiplicative()
        while self.binary_here() and self.peek().text in "+-":
            op = self.peek()
            self.pos += 1
            value = _arith(op.text, value, self.multiplicative(), self, op)
        self.depth -= 1
        return value

    def multiplicative(self) -> Value:
        value = self.unary()
        while self.binary_here() and self.peek().text in "*/":
            op = self.peek()
            self.pos += 1
            value = _arith(op.text, value, self.unary(), self, op)
        return value

    def unary(self) -> Value:
        if self.at("-"):
            op = self.peek()
            self.pos += 1
            self.depth += 1
            if self.depth > MAX_DEPTH:
                raise self.error(f"this expression nests more than {MAX_DEPTH} deep")
            value = _arith("*", -1, self.unary(), self, op)
            self.depth -= 1
            return value
        if self.at("+"):
            self.pos += 1
            return self.unary()
        if self.at("(") and self.peek(1) and self.peek(1).text in ("double", "float") and self.peek(2):
            if self.peek(2).text == ")":  # a cast: (double) x
                self.pos += 3
                return self.unary()
        return self.postfix(self.primary())

    def arguments(self) -> list[Value]:
        self.expect("(")
        args: list[Value] = []
        if self.at(")"):
            self.pos += 1
            return args
        while True:
            args.append(self.additive())
            if self.at(","):
                self.pos += 1
                continue
            self.expect(")")
            return args

    def primary(self) -> Value:
        token = self.peek()
        if token is None:
            raise self.error("expected a value, found the end of the file")
        if token.kind == "number":
            self.pos += 1
            return _number(token.text)
        if token.text == "(":
            self.pos += 1
            value = self.additive()
            self.expect(")")
            return value
        if token.text == "new":
            self.pos += 1
            name = self.qualified_name()
            return self.construct(name, self.arguments())
        if token.kind == "name":
            return self.named()
        raise self.error(f"cannot read {token.text!r} as a value; the reader takes {READS}")

    def qualified_name(self) -> Token:
        token = self.peek()
        if token is None or token.kind != "name":
            raise self.error("expected a class name after new")
        self.pos += 1
        while self.at(".") and self.peek(1) and self.peek(1).kind == "name":
            self.pos += 2
            token = self.tokens[self.pos - 1]
        return token

    def named(self) -> Value:
        """A name: ``Math.X``, a constructor without ``new`` (Kotlin), a known static, or a constant."""
        token = self.peek()
        text = token.text
        nxt = self.peek(1)
        if text == "Math" and nxt is not None and nxt.text == ".":
            self.pos += 2
            return self.math(self.peek())
        if text in ("PI",):
            self.pos += 1
            return math.pi
        if text in _MATH and nxt is not None and nxt.text == "(":
            return self.math(token)
        if text in ("Pose2d", "Vector2d", "Pose", "BezierLine", "BezierCurve") and nxt and nxt.text == "(":
            self.pos += 1
            return self.construct(token, self.arguments())
        if text in ("TranslationalVelConstraint", "AngularVelConstraint", "MinVelConstraint"):
            if nxt is not None and nxt.text == "(":
                self.pos += 1
                return self.construct(token, self.arguments())
        if text in ("ProfileAccelConstraint",) and nxt is not None and nxt.text == "(":
            self.pos += 1
            return self.construct(token, self.arguments())
        if text == "HeadingInterpolator" and nxt is not None and nxt.text == ".":
            self.pos += 2
            return self.interpolator(self.peek())
        if text == "Rotation2d" and nxt is not None and nxt.text == ".":
            self.pos += 2
            method = self.peek()
            if method is None or method.text != "exp":
                raise self.error("the reader takes Rotation2d.exp(angle) only", method)
            self.pos += 1
            args = self.arguments()
            return _float(args[0], self, method) if len(args) == 1 else self.arity_error(method, 1)
        if text == "Arrays" or text == "List" or text == "java":
            return self.list_call()
        if text in _LIST_CALLS and nxt is not None and nxt.text == "(":
            self.pos += 1
            return list(self.arguments())
        # drive.defaultVelConstraint / defaultAccelConstraint (any receiver)
        if nxt is not None and nxt.text == "." and self.peek(2) is not None:
            member = self.peek(2).text
            if member == "defaultVelConstraint":
                self.pos += 3
                return VelLimit(default=True)
            if member == "defaultAccelConstraint":
                self.pos += 3
                return AccelLimit(None, None)
            if text in ("this",) or (
                self.peek(2).kind == "name" and self.peek(2).text in self.c.declared and text[:1].isupper()
            ):
                self.pos += 2  # this.X or SomeClass.X: the constant X
                return self.constant()
        return self.constant()

    def constant(self) -> Value:
        token = self.peek()
        nxt = self.peek(1)
        if nxt is not None and nxt.text == "(":
            raise self.error(
                f"{token.text}(...) is a call of the team's own code: the reader does not run code; "
                f"write its value here or as a constant. The reader takes {READS}",
                token,
            )
        self.pos += 1
        return self.c.value(token)

    def list_call(self) -> list:
        while self.peek() is not None and self.peek().kind == "name" and self.at_dot_next():
            self.pos += 2
        token = self.peek()
        if token is None or token.text not in _LIST_CALLS:
            raise self.error("expected Arrays.asList(...) or List.of(...)", token)
        self.pos += 1
        return list(self.arguments())

    def at_dot_next(self) -> bool:
        nxt = self.peek(1)
        return nxt is not None and nxt.text == "."

    def arity_error(self, token: Token, n: int):
        raise self.error(f"{token.text} takes {n} argument(s) here", token)

    def math(self, token: Token | None) -> float:
        if token is None:
            raise self.error("expected a Math function after Math.")
        self.pos += 1
        if token.text == "PI":
            return math.pi
        if token.text not in _MATH:
            raise self.error(f"Math.{token.text} is not one the reader takes ({sorted(_MATH)}, PI)", token)
        n, function = _MATH[token.text]
        args = self.arguments()
        if len(args) != n:
            self.arity_error(token, n)
        return float(function(*(_float(a, self, token) for a in args)))

    def interpolator(self, token: Token | None) -> Interpolation:
        if token is None or token.text not in ("linear", "constant", "tangent", "facingPoint"):
            raise self.error(
                "the reader takes HeadingInterpolator.linear(a, b), .constant(h), .tangent and "
                ".facingPoint(pose)",
                token,
            )
        self.pos += 1
        if token.text == "tangent":
            return Interpolation("tangent")
        args = self.arguments()
        if token.text == "facingPoint":
            point = args[0] if len(args) == 1 else None
            if not isinstance(point, PedroPose):
                raise self.error("HeadingInterpolator.facingPoint takes one Pose", token)
            return Interpolation("facing", point=point)
        return interpolation(token.text, [_float(a, self, token) for a in args], self, token)

    def construct(self, name: Token, args: list[Value]) -> Value:
        kind = name.text
        if kind == "Pose2d":
            if len(args) == 2 and isinstance(args[0], Vec):
                return Pose2(args[0].x, args[0].y, _float(args[1], self, name))
            if len(args) == 3:
                return Pose2(*(_float(a, self, name) for a in args))
            raise self.error("new Pose2d takes (x, y, heading) or (Vector2d, heading)", name)
        if kind == "Vector2d":
            if len(args) != 2:
                self.arity_error(name, 2)
            return Vec(*(_float(a, self, name) for a in args))
        if kind == "Pose":
            if len(args) not in (2, 3):
                raise self.error("new Pose takes (x, y) or (x, y, heading)", name)
            values = [_float(a, self, name) for a in args]
            return PedroPose(values[0], values[1], values[2] if len(values) == 3 else 0.0)
        if kind in ("BezierLine", "BezierCurve"):
            if not all(isinstance(a, PedroPose) for a in args) or len(args) < 2:
                raise self.error(f"new {kind} takes Pose control points (at least 2)", name)
            if kind == "BezierLine" and len(args) != 2:
                self.arity_error(name, 2)
            return Bezier(tuple(args))  # type: ignore[arg-type]
        if kind == "TranslationalVelConstraint":
            return VelLimit(False, translational_in_per_s=_positive(args, self, name))
        if kind == "AngularVelConstraint":
            return VelLimit(False, angular_rad_per_s=_positive(args, self, name))
        if kind == "MinVelConstraint":
            parts = args[0] if len(args) == 1 and isinstance(args[0], list) else args
            if not parts or not all(isinstance(p, VelLimit) for p in parts):
                raise self.error("new MinVelConstraint takes a list of velocity constraints", name)
            return _min_vel(parts)
        if kind == "ProfileAccelConstraint":
            if len(args) != 2:
                self.arity_error(name, 2)
            low, high = (_float(a, self, name) for a in args)
            if not low < 0.0 < high:
                raise self.error(f"ProfileAccelConstraint({low:g}, {high:g}) needs min < 0 < max", name)
            return AccelLimit(low, high)
        raise self.error(f"new {kind}(...) is not a value the reader takes; it takes {READS}", name)

    def postfix(self, value: Value) -> Value:
        while self.at(".") and self.peek(1) is not None:
            member = self.peek(1)
            call = self.peek(2) is not None and self.peek(2).text == "("
            if call and member.text in ("getX", "getY", "getHeading", "toDouble", "log"):
                self.pos += 2
                self.arguments()
            elif not call and member.text in ("position", "heading", "x", "y", "real", "imag"):
                self.pos += 2
            else:
                return value
            value = _member(value, member.text, self, member)
        return value


def interpolation(kind: str, args: list[float], expr: Expression, token: Token) -> Interpolation:
    """Pedro's linear (start, end[, end_t]) or constant (heading) interpolation from its numbers."""
    if kind == "linear" and len(args) in (2, 3):
        end_t = args[2] if len(args) == 3 else 1.0
        if not 0.0 < end_t <= 1.0:
            raise expr.error(f"a linear interpolation's end time must be in (0, 1], got {end_t:g}", token)
        return Interpolation("linear", args[0], args[1], end_t)
    if kind == "constant" and len(args) == 1:
        return Interpolation("constant", args[0])
    raise expr.error(f"{kind} takes {'(start, end[, end_t])' if kind == 'linear' else '(heading)'}", token)


def _number(text: str) -> float | int:
    """A literal's value: an ``int`` where Java reads an integer (no point, exponent or d/f suffix; an
    ``L`` suffix is a long), else a ``float``."""
    digits = text.replace("_", "")
    if not any(c in digits for c in ".eEdDfF"):
        return int(digits.rstrip("lL"))
    return float(digits.rstrip("dDfF"))


def _float(value: Value, expr: Expression, token: Token) -> float:
    if isinstance(value, bool) or not isinstance(value, float | int):
        raise expr.error(f"{token.text} needs a number here, got a {type(value).__name__}", token)
    if not math.isfinite(value):
        raise expr.error(f"{token.text} gives {value!r}, not a finite number", token)
    return float(value)


def _positive(args: list[Value], expr: Expression, token: Token) -> float:
    if len(args) != 1:
        expr.arity_error(token, 1)
    value = _float(args[0], expr, token)
    if value <= 0.0:
        raise expr.error(f"{token.text} needs a positive limit, got {value:g}", token)
    return value


def _min_vel(parts: list) -> VelLimit:
    trans = [p.translational_in_per_s for p in parts if p.translational_in_per_s is not None]
    ang = [p.angular_rad_per_s for p in parts if p.angular_rad_per_s is not None]
    return VelLimit(any(p.default for p in parts), min(trans, default=None), min(ang, default=None))


def _member(value: Value, member: str, expr: Expression, token: Token) -> Value:
    if isinstance(value, Pose2) and member == "position":
        return Vec(value.x, value.y)
    if isinstance(value, Pose2 | PedroPose) and member in ("heading", "getHeading"):
        return value.heading
    if isinstance(value, Vec | Pose2 | PedroPose) and member in ("x", "getX"):
        return value.x
    if isinstance(value, Vec | Pose2 | PedroPose) and member in ("y", "getY"):
        return value.y
    if is_number(value) and member in ("toDouble", "log"):
        return float(value)
    raise expr.error(f".{member} of a {type(value).__name__} is not one the reader takes", token)


def _arith(op: str, a: Value, b: Value, expr: Expression, token: Token) -> Value:
    """``a op b`` as Java and Kotlin compute it: two integers give an integer (``/`` truncates toward
    zero, so ``3 / 2`` is 1), anything with a double a double."""
    if isinstance(a, float | int) and isinstance(b, float | int):
        if op == "/" and b == 0:
            raise expr.error("division by zero", token)
        if isinstance(a, int) and isinstance(b, int):
            if op == "/":
                quotient = abs(a) // abs(b)
                return quotient if (a >= 0) == (b >= 0) else -quotient
            return {"+": a + b, "-": a - b, "*": a * b}[op]
        a, b = float(a), float(b)
        return {"+": a + b, "-": a - b, "*": a * b, "/": a / b}[op]
    if isinstance(a, Vec) and isinstance(b, Vec) and op in "+-":
        sign = 1.0 if op == "+" else -1.0
        return Vec(a.x + sign * b.x, a.y + sign * b.y)
    if isinstance(a, Vec) and isinstance(b, float | int) and op in "*/":
        k = float(b) if op == "*" else 1.0 / float(b)
        return Vec(a.x * k, a.y * k)
    if isinstance(b, Vec) and isinstance(a, float | int) and op == "*":
        return Vec(a * b.x, a * b.y)
    raise expr.error(
        f"cannot apply {op!r} to a {type(a).__name__} and a {type(b).__name__}; the reader does "
        "arithmetic on numbers and on Vector2d (sums, scaling)",
        token,
    )
