"""The safe expression parser: text from a network file -> a SymPy expression.

Network files are untrusted, so their text never reaches ``eval``, ``exec``,
``sympify`` or ``parse_expr``.  Python's ``ast`` parses the text (``mode="eval"``)
and only a whitelist of node types is converted: numbers, names, ``+ - * / **``,
unary signs, calls of the whitelisted functions, and ``x(b)`` / ``f(b)`` branch
references.  Everything else (attributes, subscripts, lambdas, comprehensions,
strings, comparisons outside a law) is a located error.

Numbers are exact: a literal is converted from its source text, so ``0.1`` is
the rational 1/10 and ``1e3`` is 1000 (never a binary float); they are written in
decimal (no ``0x10``, ``0o17``, ``0b101``, ``1_000``).  Names are ASCII: Python
would read the fullwidth ``Ｒ1`` as ``R1`` (NFKC), so a non-ASCII letter is refused.

Work is bounded: the text length, the number of AST nodes, the nesting depth,
the size of numbers (every number, also one that arithmetic on constants makes,
must print in decimal: ``MAX_NUMBER_BITS``), the exponent of a symbolic power
(also of nested powers, which SymPy combines) and the size of what an expression
expands to (:func:`size_problem`: terms of a multinomial expansion, nodes of the
written-out tree) are all limited, so ``9**9**9**9`` and ``(a+b+c+d+e)**64`` are
errors, not hangs.
"""

from __future__ import annotations

import ast
import keyword
import re
from collections.abc import Mapping
from dataclasses import dataclass

from ..errors import Diagnostic, NetworkError, SourceLocation, did_you_mean

MAX_EXPRESSION_CHARS = 10_000
MAX_AST_NODES = 5_000
MAX_DEPTH = 100
MAX_SYMBOLIC_EXPONENT = 64  # |n| in base**n when base is not a number
# about 3900 decimal digits: below Python's 4300-digit limit of int -> str, so every
# number the parser accepts (literal or made by arithmetic on constants) can be printed
MAX_NUMBER_BITS = 13_000
MAX_DECIMAL_EXPONENT = 400  # 1e400 is allowed, 1e401 is not
MAX_EXPANDED_TERMS = 10_000  # terms an expression may expand to (the solver expands powers)
MAX_TREE_NODES = 100_000  # nodes of an expression written out (definitions substituted)
MAX_DENOMINATOR_TERMS = 200  # a negative power of a sum, multiplied out: the solver's fractions
MAX_FUNCTION_DEPTH = 8  # functions of functions: each level multiplies a derivative's size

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
_DECIMAL = re.compile(r"(?P<mant>(\d+)?(\.\d*)?)(?:[eE](?P<exp>[+-]?\d+))?\Z")
_NOT_DECIMAL = re.compile(r"0[xXoObB]|.*_")  # 0x10, 0o17, 0b101, 1_000 (of a number's text)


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
        if isinstance(node, ast.BinOp):  # + - * / are chains, above
            left = self.convert(node.left, depth + 1)
            right = self.convert(node.right, depth + 1)
            op = type(node.op)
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
        whole, steps = node, []
        while isinstance(node, ast.BinOp) and _CHAINED.get(type(node.op)) == family:
            steps.append((node, node.right))
            node = node.left
        import sympy

        first = self.convert(node, depth + 1)
        if family == "product":  # numbers multiply up: each step is checked
            value = first
            for step, operand in reversed(steps):
                value = self.multiply(step, value, self.convert(operand, depth + 1))
            return value
        # a sum is one Add of all its terms: adding them one by one re-sorts the growing
        # sum at every step, quadratic in its length
        terms = [first]
        for step, operand in reversed(steps):
            term = self.convert(operand, depth + 1)
            terms.append(-term if isinstance(step.op, ast.Sub) else term)
        return self.printable_numbers(whole, sympy.Add(*terms))

    def multiply(self, node, left, right):
        """``left * right`` or ``left / right`` (the operator of ``node``)."""
        if isinstance(node.op, ast.Div):
            if right == 0:
                self.fail(node, f"division by zero in {self.what}")
            return self.printable_numbers(node, left / right)
        return self.printable_numbers(node, left * right)

    def printable_numbers(self, node, value):
        """``value``, whose numbers arithmetic may have grown: an error past MAX_NUMBER_BITS."""
        if _coefficient_bits(value) > MAX_NUMBER_BITS:
            self.fail(node, _number_too_large(self.what))
        return value

    def constant(self, node):
        import sympy

        value = node.value
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            kind = "a string" if isinstance(value, str) else f"`{value!r}`"
            self.fail(node, f"{kind} is not allowed in an expression")
        text = self.segment(node) or repr(value)
        if _NOT_DECIMAL.match(text):
            self.fail(node, f"write numbers in decimal: `{text}` is not allowed (no `0x`, `0o`, "
                      "`0b` prefixes or `_` separators)")
        if isinstance(value, int):
            if value.bit_length() > MAX_NUMBER_BITS:
                self.fail(node, "the number is too large to work with")
            return sympy.Integer(value)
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
        shown = self.segment(node)
        try:  # SymPy evaluates constants (mpmath): exp(exp(exp(1e400))) overflows there
            result = getattr(sympy, _SYMPY_NAMES.get(func.id, func.id))(*args)
            if result.has(sympy.zoo, sympy.nan, sympy.oo, -sympy.oo):
                self.fail(node, f"`{_shortened(shown)}` is undefined or infinite")
            _evaluable(result)
            self.check_real(node, result, shown)
        except (OverflowError, MemoryError, ValueError, RecursionError):
            self.fail(node, f"`{_shortened(shown)}` is too large to work with")
        return result

    def check_real(self, node, value, shown):
        """Symbols are real; a value that is certainly not real (sqrt(-1)) is an error."""
        if value.is_real is False and value.is_finite is not False:
            self.fail(node, f"`{_shortened(shown)}` is not a real number")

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
                size = abs(exponent) * max(_bits(base) - 1, 1)  # at most half the real size
                if size > MAX_NUMBER_BITS:
                    self.fail(node, "the power is too large to work with")
                if base == 0 and exponent < 0:
                    self.fail(node, f"division by zero in {self.what}")
            elif exponent.is_Rational and max(abs(exponent.p), exponent.q) > MAX_SYMBOLIC_EXPONENT:
                self.fail(node, f"the exponent {exponent} is too large (at most "
                          f"{MAX_SYMBOLIC_EXPONENT} in magnitude)")
        try:
            result = sympy.Pow(base, exponent)
            if result.has(sympy.zoo, sympy.nan):
                self.fail(node, "the power is undefined")
            _evaluable(result)
            self.check_real(node, result, self.segment(node))
        except (OverflowError, MemoryError, ValueError, RecursionError):
            self.fail(node, "the power is too large to work with")
        if _coefficient_bits(result) > MAX_NUMBER_BITS:
            self.fail(node, "the power is too large to work with")
        exponent_problem = _exponent_problem(result)  # ((a + 1)**64)**64 is (a + 1)**4096
        if exponent_problem:
            self.fail(node, exponent_problem)
        return result


def _bits(number) -> int:
    if number.is_Rational:
        return max(abs(number.p).bit_length(), number.q.bit_length())
    return 64


_DIGITS = int(MAX_NUMBER_BITS * 0.30103)


def _number_too_large(what: str) -> str:
    return (f"a number in {what} is too large to work with (more than {MAX_NUMBER_BITS} "
            f"bits, about {_DIGITS} decimal digits)")


def _evaluable(value) -> None:
    """Evaluate a constant that is not a rational at 15 digits: OverflowError if it cannot be.

    SymPy would evaluate it anyway, at some later point (``is_real``, a sign, printing
    a double); doing it here, once, makes ``exp(exp(1e400))`` an error at its column.
    """
    if not value.is_Rational and not value.free_symbols:
        value.evalf(15)


def _shortened(text, limit: int = 60) -> str:
    text = text or ""
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _coefficient_bits(expr) -> int:
    """The bits of the numbers at the top of ``expr`` (a number, a sum's constant, a coefficient)."""
    if expr.is_Rational:
        return _bits(expr)
    if expr.is_Add or expr.is_Mul:
        return max((_bits(a) for a in expr.args if a.is_Rational), default=0)
    return 0


def _exponent_problem(expr) -> str | None:
    """A symbolic power at the top of ``expr`` beyond MAX_SYMBOLIC_EXPONENT, as a message."""
    for part in (expr, *(expr.args if expr.is_Mul else ())):
        if part.is_Pow and part.exp.is_Rational and not part.base.is_Number:
            n = part.exp
            if max(abs(n.p), n.q) > MAX_SYMBOLIC_EXPONENT:
                return (f"the exponent {n} is too large (at most {MAX_SYMBOLIC_EXPONENT} in "
                        "magnitude, also for powers of powers)")
    return None


def _terms_of_power(terms: int, n: int, cap: int) -> int:
    """C(n + t - 1, t - 1), the terms of (a sum of t terms)**n, or ``cap + 1`` beyond ``cap``."""
    if terms <= 1 or n == 0:
        return 1
    k = min(n, terms - 1)
    top = n + terms - 1
    value = 1
    for i in range(1, k + 1):  # C(top - k + i, i), increasing in i
        value = value * (top - k + i) // i
        if value > cap:
            return cap + 1
    return value


def size_problem(expr, what: str = "the expression") -> str | None:
    """Why ``expr`` is too large to work with, or None (a bound on the work done with it).

    One pass over SymPy's shared tree (each distinct subexpression once) computes,
    for every subexpression, the nodes of its written-out tree (what printing and
    differentiation walk), an upper bound on the terms of its expansion (what the
    solver's polynomial arithmetic builds: C(n+k-1, k-1) for a sum of k terms to the
    n-th power), the largest number and the largest symbolic exponent in it.
    """
    cap_terms, cap_nodes = MAX_EXPANDED_TERMS, MAX_TREE_NODES
    sizes: dict = {}  # subexpression -> (nodes, terms, depth of nested functions)
    stack = [(expr, False)]
    while stack:
        node, ready = stack.pop()
        if node in sizes:
            continue
        if node.is_Rational:
            if _bits(node) > MAX_NUMBER_BITS:
                return _number_too_large(what)
            sizes[node] = (1, 1, 0)
            continue
        if not node.args:
            sizes[node] = (1, 1, 0)
            continue
        if not ready:
            stack.append((node, True))
            stack.extend((a, False) for a in node.args if a not in sizes)
            continue
        parts = [sizes[a] for a in node.args]
        nodes = min(1 + sum(p[0] for p in parts), cap_nodes + 1)
        opaque = not (node.is_Add or node.is_Mul or (node.is_Pow and node.exp.is_Integer))
        depth = max(p[2] for p in parts) + (1 if opaque and not node.is_Number else 0)
        if depth > MAX_FUNCTION_DEPTH:
            return (f"{what} nests functions more than {MAX_FUNCTION_DEPTH} deep (like "
                    "sin(cos(...))): each level multiplies the size of its derivative")
        if node.is_Pow and node.exp.is_Integer and node.exp < 0 and parts[0][1] > 1 and \
                _terms_of_power(parts[0][1], -int(node.exp), MAX_DENOMINATOR_TERMS) \
                > MAX_DENOMINATOR_TERMS:
            return (f"{what} divides by a sum to the power {int(node.exp)}: multiplied out "
                    f"that denominator could have more than {MAX_DENOMINATOR_TERMS} terms, "
                    "which the solver's exact fractions carry; use a smaller power")
        if node.is_Add:
            terms = sum(p[1] for p in parts)
        elif node.is_Mul:
            terms = 1
            for p in parts:
                terms = min(terms * p[1], cap_terms + 1)
        elif node.is_Pow and node.exp.is_Integer:
            terms = _terms_of_power(parts[0][1], abs(int(node.exp)), cap_terms)
        else:  # a function, a fractional power: one opaque term (its arguments bounded above)
            terms = 1
        if node.is_Pow and node.exp.is_Rational and not node.base.is_Number:
            problem = _exponent_problem(node)
            if problem:
                return problem
        if nodes > cap_nodes:
            return f"{what} is too large: written out it has more than {cap_nodes} parts"
        if terms > cap_terms:
            return (f"{what} is too large to expand: multiplied out it could have more than "
                    f"{cap_terms} terms")
        sizes[node] = (nodes, min(terms, cap_terms + 1), depth)
    return None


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
    _check_ascii_names(source, what)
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


def _check_ascii_names(source: Source, what: str) -> None:
    """A letter or digit outside ASCII is an error at its column.

    Python's parser normalizes identifiers (NFKC): the fullwidth ``Ｒ1`` would be read
    as ``R1`` and ``ｔheta`` as ``theta``; declared names are ASCII, so names in
    expressions must be too (a look-alike is not the name it resembles).
    """
    import unicodedata

    text = source.text
    for offset, char in enumerate(text):
        if char.isascii() or not ("a" + char).isidentifier():
            continue
        end = offset
        while end < len(text) and (text[end].isalnum() or text[end] == "_"):
            end += 1
        start = offset
        while start > 0 and (text[start - 1].isalnum() or text[start - 1] == "_"):
            start -= 1
        word = text[start:end]
        name = unicodedata.name(char, "a non-ASCII character")
        hint = ""
        folded = unicodedata.normalize("NFKC", word)
        if folded.isascii() and folded != word:
            hint = f" (it looks like `{folded}` but is not)"
        else:
            from .printing import GREEK

            spelled = "".join(next((k for k, v in GREEK.items() if v == c), c) for c in word)
            hint = f" (write `{spelled}`)" if spelled.isascii() and is_identifier(spelled) else ""
        raise ExpressionError(Diagnostic(
            source.at(offset), f"`{_shortened(word)}` in {what} is not an ASCII name: `{char}` "
            f"is U+{ord(char):04X} {name}{hint}; names are written with ASCII letters, "
            "digits and `_`", code="non-ascii-name"))


def _checked_size(expr, converter: "_Converter"):
    problem = size_problem(expr, converter.what)
    if problem:
        raise ExpressionError(Diagnostic(converter.source.loc, problem))
    return expr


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
    return _checked_size(_converted(converter, body), converter)


def parse_equation(source: Source, names: Mapping, *, forbidden=None, branches=None,
                   own_branch=None, what: str = "the law"):
    """Parse ``lhs == rhs`` and return ``lhs - rhs`` (the law is that this is zero)."""
    body, shifted = _parse_tree(source, what)
    converter = _Converter(shifted, names, forbidden or {}, branches, own_branch, what)
    if not (isinstance(body, ast.Compare) and len(body.ops) == 1 and isinstance(body.ops[0], ast.Eq)):
        converter.fail(None, "a law is written `lhs == rhs`, e.g. `f() == K*x()`")
    return _checked_size(_converted(converter, body.left)
                         - _converted(converter, body.comparators[0]), converter)


def _converted(converter: _Converter, node):
    try:
        return converter.convert(node)
    except RecursionError:
        converter.fail(None, f"the {converter.what} is nested too deeply")


def is_identifier(text: str) -> bool:
    return bool(IDENTIFIER.match(text))
