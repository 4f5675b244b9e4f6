"""Exports of G(θ) and S(θ) (and M, C, N): C99, Python (NumPy), LaTeX and JSON, through Jinja.

This module owns ``fingerlike export``.  One exporter layer serves every format
(the shape of pydy's ``codegen``): the code here decides the maths, the
templates in ``templates/`` decide only the layout of the files.

* **Argument layout** (:class:`Layout`): ``theta`` holds the configuration
  variables in the file's order, ``p`` *every* parameter of the file in file
  order (unused ones too, so that ``p`` is the same vector for every function
  and every network version), G is row-major (one row per configuration
  variable, one column per input).
* **Common subexpressions** (:func:`common_subexpressions`): ``sympy.cse`` over
  a block of entries.  There are three blocks: G alone, S alone, and G and S
  together (the ``NAME_GS`` function, whose temporaries serve both).
* **Dynamics**: a network with a `mechanism:` section also exports M(θ), C(θ, θ̇)
  and N(θ) of Corollary 1 (:mod:`dynamics`), one block each: ``NAME_M(theta, p, M)``,
  ``NAME_C(theta, theta_dot, p, C)`` (``theta_dot`` in the order of ``theta``) and
  ``NAME_N(theta, p, N)``, M and C row-major; in Python ``M(theta, p)``,
  ``C(theta, theta_dot, p)``, ``N(theta, p)``.  Without a mechanism the files are
  exactly what they were before dynamics existed.
* **Printers**: SymPy's C99 printer (:class:`CPrinter`: small integer powers
  multiplied out, rationals and number constants as exact doubles, only
  ``<math.h>``), its NumPy printer (:class:`NumPyModulePrinter`: the module
  imports numpy only), and its LaTeX printer with symbol names derived from
  the file's names (:func:`latex_name`) or taken from a parameter's ``latex:``.
  In code, symbols are printed as array elements (``theta[0]``, ``p[3]``), so a
  network name can never clash with a C or Python name.
* **Templates**: a Jinja2 environment over the bundled ``templates/`` folder
  (shipped in the wheel); ``template_dir`` overrides any template by name, and
  the bundled ones stay reachable as ``bundled/NAME``.  ``StrictUndefined``: a
  variable a template uses but the exporter does not provide is an
  :class:`ExportError` naming the template, its line and the variable.
* **One function per format** (:func:`render_c`, :func:`render_python`,
  :func:`render_latex`, :func:`render_json`) returns ``{file name: text}``;
  :func:`export` renders everything first (:func:`rendered`), then writes each file atomically
  (:mod:`files`), so a failed export writes nothing partial.

The output is deterministic: the same network gives byte-identical files (no
dates, no absolute paths, no hash-dependent ordering).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

from . import __version__
from .errors import Diagnostic, FingerlikeError, SourceLocation
from .printing import latex_names, latex_printer

FORMATS = ("c", "python", "latex", "json")
VECTORS = ("S", "N")  # exported as vectors, one index per entry
# function -> (the arrays it reads, the arrays it writes, what it is, for a comment)
FUNCTIONS = {
    "G": (("theta", "p"), ("G",), ""),
    "S": (("theta", "p"), ("S",), ""),
    "GS": (("theta", "p"), ("G", "S"), ""),
    "M": (("theta", "p"), ("M",), "the mass matrix"),
    "C": (("theta", "theta_dot", "p"), ("C",), "Coriolis and centrifugal terms, C theta_dot"),
    "N": (("theta", "p"), ("N",), "gravity, dV/dtheta"),
}
# format -> ((template name, output file name pattern), ...)
TEMPLATES = {
    "c": (("c_header.h.j2", "{name}.h"), ("c_source.c.j2", "{name}.c")),
    "python": (("python_module.py.j2", "{name}.py"),),
    "latex": (("latex_document.tex.j2", "{name}.tex"),),
    "json": (("json_result.json.j2", "{name}.json"),),
}
BUNDLED_PREFIX = "bundled"  # `{% extends "bundled/c_source.c.j2" %}` in a user template

SMALL_POWER = 8  # |n| up to this: x**n is printed as x*x*...*x in C
LATEX_LINE_WIDTH = 70.0  # estimated width (about one letter each) of a display line
LATEX_MAX_MATRIX_COLUMNS = 20
_EXACT_INTEGER = 2 ** 53  # integers below this are exact doubles


class ExportError(FingerlikeError):
    """An export failed: a template is broken, an expression cannot be printed, a file
    cannot be written.  Nothing partial is left behind."""


# -- argument layout ---------------------------------------------------------------

@dataclass(frozen=True)
class Layout:
    """The order of the arguments and outputs of every exported function."""

    configuration: tuple  # names, theta[i]
    inputs: tuple  # names, the columns of G
    parameters: tuple  # names, p[k], every parameter of the file in file order
    symbols: dict  # name -> SymPy symbol
    velocities: tuple = ()  # SymPy symbols of θ̇, theta_dot[i] (networks with a mechanism)

    @property
    def theta_symbols(self) -> tuple:
        return tuple(self.symbols[n] for n in self.configuration)

    @property
    def parameter_symbols(self) -> tuple:
        return tuple(self.symbols[n] for n in self.parameters)

    @property
    def rows(self) -> int:
        return len(self.configuration)

    @property
    def columns(self) -> int:
        return len(self.inputs)


def layout(network, named=None) -> Layout:
    """The argument layout; with ``named`` (:class:`dynamics.NamedDynamics`), θ̇ too."""
    velocities = tuple(named.symbols[v] for v in named.velocities) if named is not None else ()
    return Layout(tuple(network.configuration), tuple(network.inputs),
                  tuple(p.name for p in network.parameters), dict(network.symbols), velocities)


def exported_dynamics(network):
    """The network's :class:`dynamics.NamedDynamics`, or None without a `mechanism:`."""
    from .dynamics import named_dynamics

    return named_dynamics(network) if network.mechanism is not None else None


def _matrix_entries(kind: str, matrix) -> list:
    """(kind, flat index, row, column, expression) of every entry, row-major; a column
    vector (S, N) has no column index."""
    if kind in VECTORS:
        return [(kind, i, i, None, matrix[i]) for i in range(matrix.rows)]
    return [(kind, i * matrix.cols + j, i, j, matrix[i, j])
            for i in range(matrix.rows) for j in range(matrix.cols)]


def _checked(entries, allowed, what: str, network_name: str, known: str):
    stray = set().union(*(e[4].free_symbols for e in entries)) - set(allowed)
    if stray:
        names = ", ".join(f"`{s}`" for s in sorted(stray, key=str))
        raise ExportError(f"{what} of `{network_name}` depends on {names}, which is {known}")
    return entries


def _entries(torques, lay: Layout):
    """(kind, flat index, row, column, expression) of every entry of G (row-major), then S."""
    entries = _matrix_entries("G", torques.G) + _matrix_entries("S", torques.S)
    # G and S depend only on θ and the parameters (Theorem 2)
    return _checked(entries, (*lay.theta_symbols, *lay.parameter_symbols), "G or S",
                    torques.network.name, "neither a configuration variable nor a parameter")


def _dynamics_entries(named, lay: Layout):
    """The entries of M, C (row-major) and N, θ̇ as ``lay.velocities``."""
    entries = [e for kind, matrix in named.matrices for e in _matrix_entries(kind, matrix)]
    return _checked(entries, (*lay.theta_symbols, *lay.velocities, *lay.parameter_symbols),
                    "M, C or N", named.network.name,
                    "neither a configuration variable, a velocity nor a parameter")


# -- common subexpressions -----------------------------------------------------------

@dataclass(frozen=True)
class Block:
    """The entries of one exported function after common-subexpression elimination."""

    temporaries: tuple  # (symbol, expression), in evaluation order
    entries: tuple  # (kind, flat index, row, column, reduced expression)


def _temporary_symbols():
    """t0, t1, ...: their names contain a space, so no file name can be the same symbol."""
    import sympy

    k = 0
    while True:
        yield sympy.Symbol(f"cse t{k}")
        k += 1


def common_subexpressions(entries) -> Block:
    """``sympy.cse`` over every entry of the block at once (shared temporaries)."""
    import sympy

    if not entries:
        return Block((), ())
    replacements, reduced = sympy.cse([e[4] for e in entries], symbols=_temporary_symbols(),
                                      order="canonical", list=True)
    return Block(tuple(replacements),
                 tuple((kind, k, i, j, r) for (kind, k, i, j, _), r in zip(entries, reduced)))


def _temporary_name(symbol) -> str:
    return symbol.name.split(" ", 1)[1]


# -- printers ------------------------------------------------------------------------

def _exact_double(p: int, q: int = 1) -> str:
    """A C or Python double literal for p/q, correctly rounded."""
    if q == 1 and abs(p) < _EXACT_INTEGER:
        return f"{p}.0"
    if abs(p) < _EXACT_INTEGER and q < _EXACT_INTEGER:
        return f"{p}.0/{q}.0"  # both exact: IEEE division rounds the quotient correctly
    try:
        return repr(float(Fraction(p, q)))
    except OverflowError:
        raise ExportError(f"the number {p}/{q} is too large for a double") from None


def _printer_classes():
    from sympy.printing.c import C99CodePrinter
    from sympy.printing.numpy import NumPyPrinter

    class CPrinter(C99CodePrinter):
        """C99 for the generated functions: symbols as array elements, only <math.h>.

        ``x**n`` for a small integer n is the product ``(x*x*...)`` (a division for
        n < 0); a rational is the quotient of two exact doubles (``1.0/3.0``), an
        integer too large for ``int`` an exact double; π and e are their nearest
        doubles (``M_PI`` is not C99).
        """

        def __init__(self, names: dict):
            super().__init__({"math_macros": {}})
            self.names = names

        def _print_Symbol(self, expr):
            return self.names[expr]

        def _print_Pow(self, expr):
            exponent = expr.exp
            if exponent.is_Integer and 2 <= abs(exponent) <= SMALL_POWER:
                base = self.parenthesize(expr.base, 60, strict=True)  # PRECEDENCE["Pow"]
                product = "*".join([base] * abs(int(exponent)))
                return f"({product})" if exponent > 0 else f"(1.0/({product}))"
            return super()._print_Pow(expr)

        def _print_Rational(self, expr):
            return _exact_double(int(expr.p), int(expr.q))

        def _print_Integer(self, expr):
            return str(expr.p) if abs(expr.p) < 2 ** 31 else _exact_double(int(expr.p))

        def _print_NumberSymbol(self, expr):
            return repr(float(expr))

        _print_Pi = _print_Exp1 = _print_GoldenRatio = _print_EulerGamma = _print_NumberSymbol
        _print_Catalan = _print_TribonacciConstant = _print_NumberSymbol

    class NumPyModulePrinter(NumPyPrinter):
        """NumPy for the generated module: symbols as array columns (``p[..., 3]``)."""

        def __init__(self, names: dict):
            super().__init__({"fully_qualified_modules": True})
            self.names = names

        def _print_Symbol(self, expr):
            return self.names[expr]

        def _print_Rational(self, expr):
            return f"({_exact_double(int(expr.p), int(expr.q))})"

        def _print_Pow(self, expr, rational=False):
            if expr.exp == -1:  # not NumPy's x**(-1.0)
                return f"1/{self.parenthesize(expr.base, 60, strict=True)}"
            return super()._print_Pow(expr, rational)

    return CPrinter, NumPyModulePrinter


def _print_code(printer, expr, where: str) -> str:
    text = printer.doprint(expr)
    if getattr(printer, "_not_supported", None):
        unsupported = ", ".join(sorted(str(e) for e in printer._not_supported))
        printer._not_supported.clear()
        raise ExportError(f"cannot print {unsupported} in {where}")
    return text


# -- code: the data the C and Python templates lay out --------------------------------

@dataclass(frozen=True)
class Assignment:
    target: str  # C: G[3]; Python: G[..., 0, 3]
    code: str
    kind: str  # "G", "S", "M", "C" or "N"
    row: str  # the configuration variable of the row
    column: str | None  # the input (G) or configuration variable (M, C) of the column


@dataclass(frozen=True)
class Function:
    """One exported function: its name, temporaries and assignments, printed."""

    name: str  # G, S, GS, M, C or N (the C name is NAME_G ...)
    outputs: tuple  # "G", "S" or both; "M", "C" or "N"
    temporaries: tuple  # (name, code)
    assignments: tuple  # Assignment
    unused: tuple  # argument names the body does not read (C: (void)x;)
    arguments: tuple = ("theta", "p")  # the arrays it reads, in order (C: theta_dot too)
    description: str = ""  # what it computes, for a comment ("" for G and S)
    allocations: tuple = ()  # (output, shape text): Python's numpy.zeros(batch + shape)


def _shape(lay: Layout, kind: str) -> str:
    """The shape of one output array for Python, as text: ``(3, 5)``, ``(3,)``."""
    if kind in VECTORS:
        return f"({lay.rows},)"
    return f"({lay.rows}, {lay.columns if kind == 'G' else lay.rows})"


def _functions(blocks: dict, lay: Layout, printer, target, language: str, skip_zeros: bool):
    """Print the blocks (G, S, GS; M, C, N) with ``printer``; ``target(kind, k, i, j)``."""
    functions = []
    reads = {"theta": set(lay.theta_symbols), "theta_dot": set(lay.velocities),
             "p": set(lay.parameter_symbols)}
    columns = {"G": lay.inputs, "M": lay.configuration, "C": lay.configuration}
    for name, block in blocks.items():
        names = printer.names
        temporaries = []
        for symbol, expr in block.temporaries:
            names[symbol] = _temporary_name(symbol)
            temporaries.append((names[symbol], _print_code(printer, expr,
                                                           f"the {language} of {name}")))
        assignments = []
        used = set()
        for _, expr in block.temporaries:
            used |= expr.free_symbols
        for kind, k, i, j, expr in block.entries:
            used |= expr.free_symbols
            if skip_zeros and expr == 0:
                continue
            assignments.append(Assignment(target(kind, k, i, j),
                                          _print_code(printer, expr, f"the {language} of {name}"),
                                          kind, lay.configuration[i],
                                          columns[kind][j] if j is not None else None))
        arguments, outputs, description = FUNCTIONS[name]
        unused = [argument for argument in arguments if not used & reads[argument]]
        unused += [kind for kind in outputs
                   if not any(e[0] == kind for e in block.entries)]  # an empty G (no inputs)
        functions.append(Function(name, outputs, tuple(temporaries), tuple(assignments),
                                  tuple(unused), arguments, description,
                                  tuple((kind, _shape(lay, kind)) for kind in outputs)))
    return functions


def _blocks(torques, lay: Layout, named=None) -> dict:
    """G, S and GS; with ``named`` (:class:`dynamics.NamedDynamics`), M, C and N too."""
    entries = _entries(torques, lay)
    blocks = {"G": common_subexpressions([e for e in entries if e[0] == "G"]),
              "S": common_subexpressions([e for e in entries if e[0] == "S"]),
              "GS": common_subexpressions(entries)}
    if named is not None:
        dynamics = _dynamics_entries(named, lay)
        blocks.update({kind: common_subexpressions([e for e in dynamics if e[0] == kind])
                       for kind, _ in named.matrices})
    return blocks


def _argument_names(lay: Layout, theta: str, p: str, theta_dot: str | None = None) -> dict:
    names = {lay.symbols[n]: theta.format(i) for i, n in enumerate(lay.configuration)}
    names.update({lay.symbols[n]: p.format(k) for k, n in enumerate(lay.parameters)})
    if theta_dot is not None:
        names.update({s: theta_dot.format(i) for i, s in enumerate(lay.velocities)})
    return names


# -- numbers and text for the templates -----------------------------------------------

def _double_text(value) -> str | None:
    """The nearest double of an exact parameter value, as a literal (None: no value)."""
    if value is None:
        return None
    if value.is_Rational:
        try:
            return repr(float(Fraction(int(value.p), int(value.q))))
        except OverflowError:
            raise ExportError(f"the parameter value {value} is too large for a double") from None
    return repr(float(value.evalf(30)))


def _value_text(value) -> str | None:
    """A parameter value for people: an integer as written, otherwise its nearest double."""
    if value is None:
        return None
    if value.is_Integer:
        return str(value)
    return _double_text(value)


@dataclass(frozen=True)
class Symbol:
    """One row of the symbol table: a configuration variable, input or parameter."""

    name: str
    role: str  # "configuration", "input" or "parameter"
    argument: str  # theta[0], u[2] (column of G), p[5]
    index: int
    latex: str
    value: str | None  # a double literal (code) or None
    value_text: str | None  # for people (LaTeX, comments)
    unit: str | None
    description: str | None


def _symbol_table(network, lay: Layout) -> dict:
    parameters = {p.name: p for p in network.parameters}
    names = latex_names(network)
    table = {"configuration": [], "inputs": [], "parameters": []}
    for i, n in enumerate(lay.configuration):
        table["configuration"].append(Symbol(n, "configuration", f"theta[{i}]", i,
                                             names[n], None, None, None, None))
    for j, n in enumerate(lay.inputs):
        table["inputs"].append(Symbol(n, "input", f"u[{j}]", j, names[n], None, None, None, None))
    for k, n in enumerate(lay.parameters):
        p = parameters[n]
        table["parameters"].append(Symbol(n, "parameter", f"p[{k}]", k, names[n],
                                          _double_text(p.value), _value_text(p.value),
                                          p.unit, p.description))
    return table


def network_argument(network) -> str:
    """NETWORK as `fingerlike export` needs it to find this network again: the bundled
    name (``listings/example1``) for a bundled file, else the file's path."""
    from .resources import bundled_directory, find_network

    path = Path(network.path)
    root = bundled_directory("networks").resolve()
    if path.resolve().is_relative_to(root):
        name = path.resolve().relative_to(root).with_suffix("").as_posix()
        if Path(find_network(name)[0]).resolve() == path.resolve():
            return name
    return str(network.path)


def _common_context(torques, argument: str | None = None) -> dict:
    """What every template sees; ``argument`` is NETWORK as the user gave it (default:
    :func:`network_argument`), for the line saying how to regenerate the file."""
    import shlex

    network = torques.network
    lay = layout(network)
    table = _symbol_table(network, lay)
    missing = [s.name for s in table["parameters"] if s.value is None]
    return {
        "name": network.name,
        "title": network.title,
        "description": network.description,
        "source": Path(network.path).name,
        "version": __version__,
        "rows": lay.rows,
        "columns": lay.columns,
        "configuration": table["configuration"],
        "inputs": table["inputs"],
        "parameters": table["parameters"],
        "parameters_without_value": missing,
        "torque_branches": list(torques.torque_branches),
        "dynamics": network.mechanism is not None,  # NAME_M, NAME_C, NAME_N are exported
        "network_argument": shlex.quote(argument or network_argument(network)),
    }


def c_comment(text) -> str:
    """Text that is safe inside a C block comment, on one line."""
    text = " ".join(str(text).split())
    return text.replace("*/", "* /").replace("/*", "/ *").replace("??", "? ?")


def python_docstring(text) -> str:
    """Text that is safe inside a triple-quoted Python docstring, on one line."""
    text = " ".join(str(text).split()).replace("\\", "\\\\").replace('"', '\\"')
    return text


def python_literal(value) -> str:
    """A Python literal for a string, number, None or a tuple/list of them."""
    return repr(value)


_LATEX_SPECIAL = {"\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "$": r"\$", "&": r"\&",
                  "#": r"\#", "^": r"\textasciicircum{}", "_": r"\_", "%": r"\%",
                  "~": r"\textasciitilde{}", "<": r"\textless{}", ">": r"\textgreater{}",
                  "|": r"\textbar{}"}
_LATEX_UNICODE = {"–": "--", "—": "---", "‘": "`", "’": "'", "“": "``", "”": "''",
                  "…": r"\ldots{}", "·": r"\ensuremath{\cdot}", "⋅": r"\ensuremath{\cdot}",
                  "×": r"\ensuremath{\times}", "°": r"\ensuremath{^\circ}",
                  "′": r"\ensuremath{'}", "≥": r"\ensuremath{\geq}", "≤": r"\ensuremath{\leq}",
                  "→": r"\ensuremath{\to}", "←": r"\ensuremath{\leftarrow}",
                  "≠": r"\ensuremath{\neq}", "±": r"\ensuremath{\pm}", "−": "-",
                  "\u00a0": "~", "é": r"\'e", "è": r"\`e", "ä": r"\"a", "ö": r"\"o",
                  "ü": r"\"u", "ß": r"\ss{}"}


def latex_comment(text) -> str:
    """Text for a LaTeX ``%`` comment: one line."""
    return " ".join(str(text).split())


def latex_text(text) -> str:
    """Text for LaTeX's text mode: specials escaped, Greek letters and common symbols
    as commands, any other non-ASCII character as ``?`` (pdflatex cannot typeset it)."""
    from .printing import GREEK

    greek = {letter: rf"\ensuremath{{\{name}}}" for name, letter in GREEK.items()}
    out = []
    for ch in " ".join(str(text).split()):
        if ch in _LATEX_SPECIAL:
            out.append(_LATEX_SPECIAL[ch])
        elif ch.isascii():
            out.append(ch)
        elif ch in greek:
            out.append(greek[ch])
        elif ch in _LATEX_UNICODE:
            out.append(_LATEX_UNICODE[ch])
        elif "\u2080" <= ch <= "\u2089":
            out.append(rf"\ensuremath{{_{ord(ch) - 0x2080}}}")
        else:
            out.append("?")
    return "".join(out)


_UNIT_POWER = re.compile(r"(?:\^|\*\*)\{?(-?\d+(?:\.\d+)?)\}?")


def latex_unit(text) -> str:
    """A unit as written in a file (``m/rad^2``, ``N*m``, ``kg m**2``) for LaTeX's text mode:
    powers as superscripts, ``*`` as a centred dot, everything else as :func:`latex_text`."""
    out, start = [], 0
    text = str(text)
    for match in _UNIT_POWER.finditer(text):
        out.append(latex_text(text[start:match.start()].replace("*", "·")))
        power = match.group(1).replace("-", r"\ensuremath{-}")
        out.append(rf"\textsuperscript{{{power}}}")
        start = match.end()
    out.append(latex_text(text[start:].replace("*", "·")))
    return "".join(out)


# -- LaTeX names and layout ------------------------------------------------------------

_TEX_TOKEN = re.compile(r"\\[A-Za-z]+|\\.|[{}^_]|\s|.")
_TEX_ZERO = {r"\left", r"\right", r"\bigl", r"\bigr", r"\Bigl", r"\Bigr", r"\biggl", r"\biggr",
             r"\displaystyle", r"\limits", r"\!"}
_TEX_SPACE = {r"\,": 0.3, r"\:": 0.4, r"\;": 0.5, r"\ ": 0.5, r"\quad": 2.0, r"\qquad": 4.0}
_TEX_WORDS = {r"\operatorname", r"\mathrm", r"\mathit", r"\text", r"\mathbf"}


def latex_width(text: str) -> float:
    """A rough width of displayed LaTeX maths, in letters: a fraction is as wide as
    its wider part, sub- and superscripts count 0.7, a binary operator 2."""
    tokens = _TEX_TOKEN.findall(text)
    pos = 0

    def argument() -> float:
        nonlocal pos
        if pos < len(tokens) and tokens[pos] == "{":
            pos += 1
            width = sequence()
            pos += 1
            return width
        return item() if pos < len(tokens) else 0.0

    def sequence() -> float:
        width = 0.0
        while pos < len(tokens) and tokens[pos] != "}":
            width += item()
        return width

    def item() -> float:
        nonlocal pos
        token = tokens[pos]
        pos += 1
        if token == "{":
            width = sequence()
            pos += 1
            return width
        if token in "^_":
            return 0.7 * argument()
        if token in (r"\frac", r"\dfrac", r"\tfrac"):
            return max(argument(), argument()) + 0.6
        if token in _TEX_WORDS:
            return argument()
        if token in _TEX_ZERO:
            return 0.0
        if token in _TEX_SPACE:
            return _TEX_SPACE[token]
        if token.startswith("\\"):
            word = token[1:]
            return float(len(word)) if word in ("sin", "cos", "tan", "log", "exp", "sinh",
                                                "cosh", "tanh", "arcsin", "arccos",
                                                "arctan", "operatorname") else 1.0
        if token.isspace():
            return 0.0
        if token in "+-=<>":
            return 2.2
        return 1.0

    return sequence()


def _latex_label(kind: str, i: int, j: int | None) -> str:
    indices = (i + 1,) if j is None else (i + 1, j + 1)
    joined = "".join(map(str, indices)) if all(k < 10 for k in indices) else ",".join(
        map(str, indices))
    return f"{kind}_{{{joined}}}"


def _latex_lines(expr, printer, width: float) -> list:
    """The LaTeX of ``expr``, broken at its terms into lines of at most ``width``.

    A quotient N/D whose numerator is a sum is written (1/D)·(N) with the
    parentheses spanning the lines; a single term wider than a line stays whole.
    """
    import sympy

    text = printer.doprint(expr)
    if latex_width(text) <= width:
        return [text]
    numerator, denominator = sympy.fraction(expr)
    body, opening, closing = expr, "", ""
    if denominator != 1 and numerator.is_Add:
        body = numerator
        opening = rf"\frac{{1}}{{{printer.doprint(denominator)}}} \biggl("
        closing = r"\biggr)"
    if not body.is_Add:
        return [text]
    pieces = []
    for k, term in enumerate(printer._as_ordered_terms(body)):
        negative = term.as_coeff_Mul()[0].is_negative
        term_text = printer.doprint(-term if negative else term)
        if term.is_Add:  # pragma: no cover (a sum never has a sum as a term)
            term_text = rf"\left({term_text}\right)"
        sign = ("-" if negative else "") if k == 0 else ("- " if negative else "+ ")
        pieces.append(sign + term_text)
    lines, current = [], opening
    for piece in pieces:
        candidate = f"{current} {piece}".strip() if current else piece
        if current and current != opening and latex_width(candidate) > width:
            lines.append(current)
            current = piece
        else:
            current = candidate
    lines.append(f"{current} {closing}".strip())
    return lines


@dataclass(frozen=True)
class LatexEntry:
    label: str  # G_{21}
    lines: tuple  # the first after "&=", the others continuation lines


def _latex_matrix(rows) -> str:
    body = r" \\ ".join(" & ".join(row) for row in rows)
    return rf"\begin{{pmatrix}} {body} \end{{pmatrix}}"


def _latex_display(kind: str, matrix, printer, lay: Layout) -> dict:
    """G or S laid out for the page: a matrix when it fits, else a list of entries."""
    rows, columns = matrix.rows, matrix.cols
    texts = [[printer.doprint(matrix[i, j]) for j in range(columns)] for i in range(rows)]
    widths = [sum(latex_width(t) + 2.0 for t in row) + 2.0 for row in texts]
    # a matrix sets its entries in text style: only fraction-free entries read well there
    fits = (columns <= LATEX_MAX_MATRIX_COLUMNS and all(w <= LATEX_LINE_WIDTH for w in widths)
            and not any(r"\frac" in t for row in texts for t in row))
    entries, zeros = [], 0
    for i in range(rows):
        for j in range(columns):
            if matrix[i, j] == 0:
                zeros += 1
                continue
            entries.append(LatexEntry(_latex_label(kind, i, j if kind == "G" else None),
                                      tuple(_latex_lines(matrix[i, j], printer,
                                                         LATEX_LINE_WIDTH - 6.0))))
    return {"name": kind, "matrix": _latex_matrix(texts) if fits and rows and columns else None,
            "entries": entries, "zeros": zeros, "size": rows * columns}


# -- the templates ---------------------------------------------------------------------

def environment(template_dir=None):
    """The Jinja2 environment: ``template_dir`` (if given) first, then the bundled
    templates; the bundled ones are also ``bundled/NAME``."""
    import jinja2
    from jinja2.sandbox import ImmutableSandboxedEnvironment

    from .resources import bundled_directory

    bundled = jinja2.FileSystemLoader(str(bundled_directory("templates")))
    loaders = [jinja2.FileSystemLoader(str(template_dir))] if template_dir is not None else []
    loaders += [bundled, jinja2.PrefixLoader({BUNDLED_PREFIX: bundled}, delimiter="/")]
    # the sandbox: a template (the user's too) reads the context, it cannot reach Python's
    # internals (`cycler.__init__.__globals__.os`) nor change what it is given
    env = ImmutableSandboxedEnvironment(loader=jinja2.ChoiceLoader(loaders),
                                        undefined=jinja2.StrictUndefined, autoescape=False,
                                        keep_trailing_newline=True, trim_blocks=True,
                                        lstrip_blocks=True)
    env.filters.update(c_comment=c_comment, python_docstring=python_docstring,
                       python_literal=python_literal, latex_text=latex_text,
                       latex_unit=latex_unit, latex_comment=latex_comment)
    return env


def _template_line(exc) -> tuple:
    """(file, line) of the innermost template frame of a rendering error."""
    import os

    where = (None, 0)
    tb = exc.__traceback__
    while tb is not None:
        filename = tb.tb_frame.f_code.co_filename
        if not filename.endswith(".py") and os.path.isfile(filename):
            where = (filename, tb.tb_lineno)
        tb = tb.tb_next
    return where


def _is_bundled(filename: str) -> bool:
    from .resources import bundled_directory

    return Path(filename).resolve().is_relative_to(bundled_directory("templates").resolve())


def render_template(env, name: str, context: dict) -> str:
    """Render one template; every failure is an :class:`ExportError` naming it."""
    import jinja2

    try:
        template = env.get_template(name)
    except jinja2.TemplateSyntaxError as exc:
        raise ExportError(Diagnostic(SourceLocation(exc.filename or name, exc.lineno or 0, 1),
                                     f"template `{name}`: {exc.message}", code="template"))
    except jinja2.TemplateError as exc:
        raise ExportError(f"template `{name}`: {exc}")
    try:
        return template.render(context)
    except jinja2.UndefinedError as exc:
        filename, line = _template_line(exc)
        undefined = re.fullmatch(r"'(.+)' is undefined", str(exc))
        what = (f"the variable `{undefined.group(1)}` is not defined" if undefined
                else str(exc))
        known = ", ".join(sorted(context))
        raise ExportError(Diagnostic(
            SourceLocation(filename or template.filename or name, line, 1 if line else 0),
            f"template `{name}`: {what}", code="template",
            notes=(f"the variables of `{name}` are: {known}",)))
    except jinja2.TemplateError as exc:
        filename, line = _template_line(exc)
        raise ExportError(Diagnostic(
            SourceLocation(filename or template.filename or name, line, 1 if line else 0),
            f"template `{name}`: {exc}", code="template"))
    except RecursionError:
        raise ExportError(Diagnostic(SourceLocation(template.filename or name), f"template "
                                     f"`{name}` recurses without end (a template that includes, "
                                     "extends or calls itself)", code="template")) from None
    except (ArithmeticError, AttributeError, LookupError, TypeError, ValueError) as exc:
        filename, line = _template_line(exc)
        if filename is None or _is_bundled(filename):
            raise  # a bundled template that fails is a bug (exit code 3), not a user error
        raise ExportError(Diagnostic(
            SourceLocation(filename or template.filename or name, line, 1 if line else 0),
            f"template `{name}` failed: {type(exc).__name__}: {exc}", code="template"))


def _render_all(fmt: str, context: dict, template_dir) -> dict:
    env = environment(template_dir)
    return {pattern.format(name=context["name"]): render_template(env, template, context)
            for template, pattern in TEMPLATES[fmt]}


# -- one function per format -------------------------------------------------------------

def c_context(torques, argument: str | None = None) -> dict:
    """What the C templates see: the layout, and NAME_G, NAME_S, NAME_GS printed (and
    NAME_M, NAME_C, NAME_N for a network with a `mechanism:`)."""
    CPrinter, _ = _printer_classes()
    network = torques.network
    named = exported_dynamics(network)
    lay = layout(network, named)
    printer = CPrinter(_argument_names(lay, "theta[{}]", "p[{}]", "theta_dot[{}]"))
    functions = _functions(_blocks(torques, lay, named), lay, printer,
                           lambda kind, k, i, j: f"{kind}[{k}]", "C", skip_zeros=False)
    import hashlib

    context = _common_context(torques, argument)
    # NAME.h and NAME.c name one export: a pair from two exports fails to compile
    export_id = hashlib.sha256(repr((context, functions)).encode("utf-8")).hexdigest()[:12]
    # names keep their case (C does): networks `hand` and `HAND` can share a program
    context.update(functions=functions, guard=f"FINGERLIKE_{network.name}_H",
                   macro=network.name, header=f"{network.name}.h", export_id=export_id)
    return context


def python_context(torques, argument: str | None = None) -> dict:
    """What the Python template sees: the layout, and G, S, GS (M, C, N) printed for NumPy."""
    _, NumPyModulePrinter = _printer_classes()
    network = torques.network
    named = exported_dynamics(network)
    lay = layout(network, named)
    printer = NumPyModulePrinter(_argument_names(lay, "theta[..., {}]", "p[..., {}]",
                                                 "theta_dot[..., {}]"))

    def target(kind, k, i, j):
        return f"{kind}[..., {i}]" if j is None else f"{kind}[..., {i}, {j}]"

    functions = _functions(_blocks(torques, lay, named), lay, printer, target, "Python",
                           skip_zeros=True)
    modules = set(printer.module_imports)
    if not modules <= {"numpy"}:  # pragma: no cover (the printers of our functions need numpy)
        raise ExportError(f"the Python of `{network.name}` would import "
                          f"{', '.join(sorted(modules - {'numpy'}))}")
    context = _common_context(torques, argument)
    context.update(functions=functions)
    return context


def latex_context(torques, argument: str | None = None) -> dict:
    """What the LaTeX template sees: G and S laid out, the symbol table."""
    network = torques.network
    lay = layout(network)
    printer = latex_printer(network)
    context = _common_context(torques, argument)
    context.update(G=_latex_display("G", torques.G, printer, lay),
                   S=_latex_display("S", torques.S, printer, lay))
    return context


def json_context(torques, argument: str | None = None) -> dict:
    from .render import json_text, solve_json

    context = _common_context(torques, argument)
    context.update(json_text=json_text(solve_json(torques.network, torques)))
    return context


def render_c(torques, template_dir=None, argument: str | None = None) -> dict:
    """``{NAME.h: text, NAME.c: text}``."""
    return _render_all("c", c_context(torques, argument), template_dir)


def render_python(torques, template_dir=None, argument: str | None = None) -> dict:
    """``{NAME.py: text}``."""
    return _render_all("python", python_context(torques, argument), template_dir)


def render_latex(torques, template_dir=None, argument: str | None = None) -> dict:
    """``{NAME.tex: text}``: a standalone document for pdflatex."""
    return _render_all("latex", latex_context(torques, argument), template_dir)


def render_json(torques, template_dir=None, argument: str | None = None) -> dict:
    """``{NAME.json: text}``: the object of ``solve --format json``."""
    return _render_all("json", json_context(torques, argument), template_dir)


RENDERERS = {"c": render_c, "python": render_python, "latex": render_latex, "json": render_json}


def rendered(torques, fmt: str, template_dir=None, argument: str | None = None) -> dict:
    """``{file name: bytes}`` of ``fmt`` for ``torques``; ``argument``: NETWORK as given
    on the command line (the files say to run `fingerlike export ARGUMENT ...` again)."""
    if fmt not in RENDERERS:
        raise ValueError(f"unknown format {fmt!r}; use one of {', '.join(FORMATS)}")
    if template_dir is not None and not Path(template_dir).is_dir():
        raise ExportError(f"the template folder `{template_dir}` does not exist")
    return {filename: text.encode("utf-8")
            for filename, text in RENDERERS[fmt](torques, template_dir, argument).items()}


def export(torques, fmt: str, directory=".", template_dir=None,
           argument: str | None = None) -> list:
    """Render ``fmt`` for ``torques`` and write its files into ``directory`` (created
    when missing).

    Every file is rendered before any is written, and they are written all or none
    (:func:`files.write_all`); returns the paths written.
    """
    from .files import WriteError, output_folder, write_all

    files = rendered(torques, fmt, template_dir, argument)
    try:  # all or none: `NAME.h` is never left beside an old `NAME.c`
        directory = output_folder(directory)
        return write_all({directory / filename: data for filename, data in files.items()})
    except WriteError as exc:
        raise ExportError(exc.diagnostics) from None
