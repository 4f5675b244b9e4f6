"""The safe expression parser: text from a network file -> a SymPy expression.

Network files are untrusted, so their text never reaches ``eval``, ``exec``,
``sympify`` or ``parse_expr``.  Python's ``ast`` parses the text (``mode="eval"``)
and only a whitelist of node types is converted: numbers, names, ``+ - * / **``,
unary signs, calls of the whitelisted functions, and ``x(b)`` / ``f(b)`` branch
references.  Everything else (attributes, subscripts, lambdas, comprehensions,
strings, comparisons outside a law) is a located error.

Numbers are exact: a literal is converted from its source text, so ``0.1`` is
the rational 1/10 and ``1e3`` is 1000 (never a binary float).  Work is bounded:
the text length, the number of AST nodes, the nesting depth, and the size of
numeric powers are all limited, so ``9**9**9**9`` is an error, not a hang.
"""

from __future__ import annotations

import ast
import keyword
import re
from collections.abc import Mapping
from dataclasses import dataclass

from .errors import Diagnostic, NetworkError, SourceLocation, did_you_mean

MAX_EXPRESSION_CHARS = 10_000
MAX_AST_NODES = 5_000
MAX_DEPTH = 100
MAX_SYMBOLIC_EXPONENT = 64  # |n| in base**n when base is not a number
MAX_NUMBER_BITS = 20_000  # about 6000 decimal digits
MAX_DECIMAL_EXPONENT = 400  # 1e400 is allowed, 1e401 is not

FUNCTIONS = {  # name -> number of arguments
    "sin": 1, "cos": 1, "tan": 1, "asin": 1, "acos": 1, "atan": 1, "atan2": 2,
    "sinh": 1, "cosh": 1, "tanh": 1, "exp": 1, "log": 1, "sqrt": 1,
    # beyond the design's list because SymPy itself produces them from real symbols
    # (sqrt(R**2) is Abs(R), its derivative sign(R)), and printed results must parse back
    "abs": 1, "sign": 1,
}
_SYMPY_NAMES = {"abs": "Abs"}
_CHAINED = {ast.Add: "sum", ast.Sub: "sum", ast.Mult: "product", ast.Div: "product"}
_CONSTRUCTS = {  # how to name what the parser met, instead of Python's AST class names
    "List": "a list", "Tuple": "a tuple", "Dict": "a mapping", "Set": "a set",
    "ListComp": "a comprehension", "SetComp": "a comprehension", "DictComp": "a comprehension",
    "GeneratorExp": "a comprehension", "IfExp": "a conditional (`if`/`else`)",
    "BoolOp": "`and`/`or`", "JoinedStr": "an f-string", "NamedExpr": "`:=`",
    "Await": "`await`", "Yield": "`yield`", "YieldFrom": "`yield`", "Starred": "`*`",
    "Slice": "a slice",
}
CONSTANTS = ("pi", "E")
BRANCH_REFERENCES = ("x", "f")
# Python keywords too: an expression could never use them (`lambda`, `None`, `if`)
RESERVED_NAMES = frozenset(FUNCTIONS) | frozenset(CONSTANTS) | frozenset(BRANCH_REFERENCES) \
    | frozenset(keyword.kwlist)
IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_DECIMAL = re.compile(r"(?P<mant>(\d[\d_]*)?(\.[\d_]*)?)(?:[eE](?P<exp>[+-]?[\d_]+))?\Z")


class ExpressionError(NetworkError):
    """A located problem in one expression."""


@dataclass(frozen=True)
class Source:
    """Where an expression's text came from, to locate errors inside it."""

    text: str
    loc: SourceLocation
    verbatim: bool = True  # the text stands in the file character for character
    block: tuple | None = None  # (first line, indentation) of a literal `|` block scalar
    origin: str | None = None  # the text as the file has it, when ``text`` is a part of it
    skip: int = 0  # characters of ``origin`` before ``text``

    def at(self, offset: int) -> SourceLocation:
        if self.block is not None:  # line by line: each line of the text is a line of the file
            original = self.origin if self.origin is not None else self.text
            k = self.skip + offset
            line = original.count("\n", 0, k)
            col = k - (original.rfind("\n", 0, k) + 1)
            first, indent = self.block
            return SourceLocation(self.loc.path, first + line, indent + col + 1)
        return self.loc.shifted(offset) if self.verbatim else self.loc


def source_of(scalar) -> Source:
    """A :class:`Source` for a YAML scalar from the loader."""
    return Source(scalar.text, scalar.column_of(0), scalar.single_line, scalar.block)


def branch_variable(kind: str, branch: str):
    """The SymPy symbol standing for x(branch) (``kind='x'``) or f(branch)."""
    import sympy

    return sympy.Symbol(f"{kind}({branch})", real=True)


def symbol(name: str):
    """The SymPy symbol of a user name; every symbol is real (design: 'Symbols are real')."""
    import sympy

    return sympy.Symbol(name, real=True)


def parse_number(text: str, source: Source | None = None):
    """An exact SymPy rational from a decimal literal such as ``0.012`` or ``-1e3``."""
    import sympy

    stripped = text.strip()
    sign = 1
    if stripped[:1] in "+-":
        sign = -1 if stripped[0] == "-" else 1
        stripped = stripped[1:].strip()
    match = _DECIMAL.match(stripped)
    loc = source.loc if source else None
    if not stripped or not match or not any(ch.isdigit() for ch in match.group("mant")):
        raise ExpressionError(Diagnostic(loc, f"`{text}` is not a number"))
    exponent = int(match.group("exp").replace("_", "")) if match.group("exp") else 0
    mantissa = match.group("mant").replace("_", "")
    if abs(exponent) > MAX_DECIMAL_EXPONENT or len(mantissa) > 1000:
        raise ExpressionError(Diagnostic(loc, f"the number `{text}` is too large to work with"))
    whole, _, frac = mantissa.partition(".")
    digits = int((whole or "0") + frac)
    scale = exponent - len(frac)
    value = sympy.Integer(digits) * sympy.Integer(10) ** scale if scale >= 0 else \
        sympy.Rational(digits, 10 ** (-scale))
    return sign * value


class _Converter:
    def __init__(self, source: Source, names: Mapping, forbidden: Mapping[str, str],
                 branches: Mapping | None, own_branch: str | None, what: str):
        self.source, self.names, self.forbidden = source, names, forbidden
        self.branches, self.own, self.what = branches, own_branch, what
        self.line_offsets = _utf8_column_map(source.text)
        self._encoded_lines = None

    def segment(self, node) -> str:
        """The source text of ``node`` (as ``ast.get_source_segment``, which re-splits the
        whole text on every call: quadratic over a long sum of function calls)."""
        if self._encoded_lines is None:
            self._encoded_lines = [line.encode("utf-8")
                                   for line in self.source.text.splitlines(keepends=True)]
        lines = self._encoded_lines[node.lineno - 1:node.end_lineno]
        if not lines:
            return ""
        if len(lines) == 1:
            return lines[0][node.col_offset:node.end_col_offset].decode("utf-8", "replace")
        parts = [lines[0][node.col_offset:], *lines[1:-1], lines[-1][:node.end_col_offset]]
        return b"".join(parts).decode("utf-8", "replace")

    def fail(self, node, message: str, code: str = "invalid"):
        offset = 0
        if node is not None and getattr(node, "lineno", 1) == 1:
            offset = self.line_offsets(getattr(node, "col_offset", 0))
        loc = self.source.at(offset) if node is not None and getattr(node, "lineno", 1) == 1 \
            else self.source.loc
        raise ExpressionError(Diagnostic(loc, message, code=code))

    def convert(self, node, depth: int = 0):
        import sympy

        if depth > MAX_DEPTH:
            self.fail(node, f"{self.what} is nested more than {MAX_DEPTH} levels deep")
        if isinstance(node, ast.Constant):
            return self.constant(node)
        if isinstance(node, ast.Name):
            return self.name(node)
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.UAdd, ast.USub)):
            value = self.convert(node.operand, depth + 1)
            return -value if isinstance(node.op, ast.USub) else value
        if isinstance(node, ast.BinOp) and type(node.op) in _CHAINED:
            return self.chain(node, depth)
        if isinstance(node, ast.BinOp):
            left = self.convert(node.left, depth + 1)
            right = self.convert(node.right, depth + 1)
            op = type(node.op)
            if op is ast.Add:
                return left + right
            if op is ast.Sub:
                return left - right
            if op is ast.Mult:
                return left * right
            if op is ast.Div:
                if right == 0:
                    self.fail(node, f"division by zero in {self.what}")
                return left / right
            if op is ast.Pow:
                return self.power(node, left, right)
            symbol_of = {ast.FloorDiv: "//", ast.Mod: "%", ast.MatMult: "@", ast.BitXor: "^",
                         ast.BitAnd: "&", ast.BitOr: "|", ast.LShift: "<<", ast.RShift: ">>"}
            self.fail(node, f"the operator `{symbol_of.get(op, op.__name__)}` is not allowed "
                      "(use + - * / ** and parentheses)")
        if isinstance(node, ast.Call):
            return self.call(node, depth)
        if isinstance(node, ast.Attribute):
            self.fail(node, "attribute access (`.`) is not allowed in an expression")
        if isinstance(node, ast.Subscript):
            self.fail(node, "subscripts (`[...]`) are not allowed in an expression")
        if isinstance(node, ast.Lambda):
            self.fail(node, "`lambda` is not allowed in an expression")
        if isinstance(node, ast.Compare):
            self.fail(node, "a comparison is not allowed here (only a `law` is written `lhs == rhs`)")
        construct = _CONSTRUCTS.get(type(node).__name__, "this construct")
        self.fail(node, f"{construct} is not allowed in an expression; use numbers, names, "
                  "+ - * / **, and the functions " + ", ".join(sorted(FUNCTIONS)))
        return sympy.S.Zero  # not reached

    def chain(self, node, depth):
        """``a + b - c + ...`` or ``a * b / c ...``: Python nests these to the left; a flat
        chain is not deep nesting, so its left spine is walked iteratively."""
        family = _CHAINED[type(node.op)]
        steps = []
        while isinstance(node, ast.BinOp) and _CHAINED.get(type(node.op)) == family:
            steps.append((node, node.right))
            node = node.left
        import sympy

        # one Add (or Mul) of all the operands: adding them one by one re-sorts the
        # growing sum at every step, quadratic in its length
        operands = [self.convert(node, depth + 1)]
        for step, operand in reversed(steps):
            right = self.convert(operand, depth + 1)
            op = type(step.op)
            if op is ast.Sub:
                right = -right
            elif op is ast.Div:
                if right == 0:
                    self.fail(step, f"division by zero in {self.what}")
                right = sympy.Pow(right, -1)
            operands.append(right)
        return sympy.Add(*operands) if family == "sum" else sympy.Mul(*operands)

    def constant(self, node):
        import sympy

        value = node.value
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            kind = "a string" if isinstance(value, str) else f"`{value!r}`"
            self.fail(node, f"{kind} is not allowed in an expression")
        if isinstance(value, int):
            if value.bit_length() > MAX_NUMBER_BITS:
                self.fail(node, "the number is too large to work with")
            return sympy.Integer(value)
        text = self.segment(node) or repr(value)
        try:
            return parse_number(text, None)
        except ExpressionError as exc:
            self.fail(node, exc.diagnostics[0].message)

    def name(self, node):
        import sympy

        ident = node.id
        if ident == "pi":
            return sympy.pi
        if ident == "E":
            return sympy.E
        if ident in self.names:
            return self.names[ident]
        if ident in self.forbidden:
            self.fail(node, self.forbidden[ident])
        if ident in FUNCTIONS or ident in BRANCH_REFERENCES:
            self.fail(node, f"`{ident}` is a function: write `{ident}(...)`")
        self.fail(node, f"unknown name `{ident}`{did_you_mean(ident, self.names)}", code="unknown-name")

    def call(self, node, depth):
        import sympy

        func = node.func
        if not isinstance(func, ast.Name):  # `__import__('os').system(...)`: name what is called
            shown = ast.unparse(func)
            shown = shown if len(shown) <= 60 else shown[:57] + "..."
            self.fail(node, f"`{shown}` cannot be called: only the whitelisted functions may be "
                      "called: " + ", ".join(sorted(FUNCTIONS)))
        if node.keywords:
            self.fail(node, f"`{func.id}` takes no keyword arguments")
        if func.id in BRANCH_REFERENCES:
            return self.branch_reference(node, func.id)
        if func.id not in FUNCTIONS:
            hint = did_you_mean(func.id, FUNCTIONS)
            self.fail(node, f"`{func.id}` is not an allowed function{hint}; allowed: "
                      + ", ".join(sorted(FUNCTIONS)))
        arity = FUNCTIONS[func.id]
        if any(isinstance(a, ast.Starred) for a in node.args):
            self.fail(node, "starred arguments (`*`) are not allowed in an expression")
        if len(node.args) != arity:
            self.fail(node, f"`{func.id}` takes {arity} argument{'s' if arity > 1 else ''}, "
                      f"not {len(node.args)}")
        args = [self.convert(a, depth + 1) for a in node.args]
        result = getattr(sympy, _SYMPY_NAMES.get(func.id, func.id))(*args)
        shown = self.segment(node)
        if result.has(sympy.zoo, sympy.nan, sympy.oo, -sympy.oo):
            self.fail(node, f"`{shown}` is undefined or infinite")
        self.check_real(node, result, shown)
        return result

    def check_real(self, node, value, shown):
        """Symbols are real; a value that is certainly not real (sqrt(-1)) is an error."""
        if value.is_real is False and value.is_finite is not False:
            self.fail(node, f"`{shown}` is not a real number")

    def branch_reference(self, node, kind):
        if self.branches is None:
            self.fail(node, f"`{kind}(...)` branch references are not allowed in {self.what}")
        if not node.args:
            if self.own is None:
                self.fail(node, f"`{kind}()` (this branch) needs a branch; write `{kind}(name)`")
            return branch_variable(kind, self.own)
        if len(node.args) != 1 or not isinstance(node.args[0], ast.Name):
            self.fail(node, f"`{kind}(...)` takes one branch name")
        target = node.args[0].id
        if target not in self.branches:
            self.fail(node.args[0], f"unknown branch `{target}`{did_you_mean(target, self.branches)}")
        return branch_variable(kind, target)

    def power(self, node, base, exponent):
        import sympy

        if exponent.is_Number:
            if base.is_Number:
                size = abs(exponent) * max(_bits(base), 1)
                if size > MAX_NUMBER_BITS:
                    self.fail(node, "the power is too large to work with")
                if base == 0 and exponent < 0:
                    self.fail(node, f"division by zero in {self.what}")
            elif exponent.is_Rational and max(abs(exponent.p), exponent.q) > MAX_SYMBOLIC_EXPONENT:
                self.fail(node, f"the exponent {exponent} is too large (at most "
                          f"{MAX_SYMBOLIC_EXPONENT} in magnitude)")
        result = sympy.Pow(base, exponent)
        if result.has(sympy.zoo, sympy.nan):
            self.fail(node, "the power is undefined")
        self.check_real(node, result, self.segment(node))
        return result


def _bits(number) -> int:
    if number.is_Rational:
        return max(abs(number.p).bit_length(), number.q.bit_length())
    return 64


def _utf8_column_map(text: str):
    """ast's col_offset counts UTF-8 bytes; map it back to a character offset."""
    encoded = text.encode("utf-8")
    if len(encoded) == len(text):
        return lambda offset: offset
    return lambda offset: len(encoded[:offset].decode("utf-8", errors="ignore"))


def _parse_tree(source: Source, what: str):
    text = source.text
    if len(text) > MAX_EXPRESSION_CHARS:
        raise ExpressionError(Diagnostic(source.loc, f"{what} is longer than "
                                         f"{MAX_EXPRESSION_CHARS} characters"))
    stripped = text.lstrip()
    lead = len(text) - len(stripped)
    if not stripped.strip():
        raise ExpressionError(Diagnostic(source.loc, f"{what} is empty"))
    body = stripped.replace("\n", " ").replace("\r", " ").replace("\t", " ")
    try:
        tree = ast.parse(body, mode="eval")
    except SyntaxError as exc:
        offset = (exc.offset or 0) - 1
        if offset < 0 or offset > len(body):  # reported at the end of the text
            offset = len(body.rstrip())
        message = f"syntax error in {what}: {exc.msg}"
        if "too many nested" in exc.msg or "too complex" in exc.msg:
            message = f"{what} is nested too deeply"
        elif "Exceeds the limit" in exc.msg:
            message = f"a number in {what} is too large to work with"
        raise ExpressionError(Diagnostic(source.at(lead + offset), message)) from None
    except (RecursionError, MemoryError, ValueError):
        raise ExpressionError(Diagnostic(source.loc, f"{what} is nested too deeply")) from None
    count = 0
    for _ in ast.walk(tree):
        count += 1
        if count > MAX_AST_NODES:
            raise ExpressionError(Diagnostic(source.loc, f"{what} has more than "
                                             f"{MAX_AST_NODES} parts"))
    if source.block is not None:
        shifted = Source(body, source.loc, False, source.block, source.text, lead)
    else:
        shifted = Source(body, source.at(lead), source.verbatim)
    return tree.body, shifted


def parse_expression(source: Source, names: Mapping, *, forbidden: Mapping[str, str] | None = None,
                     branches: Mapping | None = None, own_branch: str | None = None,
                     what: str = "the expression"):
    """Parse ``source.text`` into a SymPy expression.

    ``what`` names the text in messages, with its article ("the value of `K`").
    ``names`` maps the identifiers allowed here to SymPy objects; ``forbidden``
    maps names known elsewhere to the message explaining why they cannot be
    used here; ``branches`` (when not None) enables ``x(b)``/``f(b)`` for the
    branch names it holds, ``x()``/``f()`` meaning ``own_branch``.
    """
    body, shifted = _parse_tree(source, what)
    converter = _Converter(shifted, names, forbidden or {}, branches, own_branch, what)
    return _converted(converter, body)


def parse_equation(source: Source, names: Mapping, *, forbidden=None, branches=None,
                   own_branch=None, what: str = "the law"):
    """Parse ``lhs == rhs`` and return ``lhs - rhs`` (the law is that this is zero)."""
    body, shifted = _parse_tree(source, what)
    converter = _Converter(shifted, names, forbidden or {}, branches, own_branch, what)
    if not (isinstance(body, ast.Compare) and len(body.ops) == 1 and isinstance(body.ops[0], ast.Eq)):
        converter.fail(None, "a law is written `lhs == rhs`, e.g. `f() == K*x()`")
    return _converted(converter, body.left) - _converted(converter, body.comparators[0])


def _converted(converter: _Converter, node):
    try:
        return converter.convert(node)
    except RecursionError:
        converter.fail(None, f"the {converter.what} is nested too deeply")


def is_identifier(text: str) -> bool:
    return bool(IDENTIFIER.match(text))
