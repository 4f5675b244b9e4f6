"""How names and expressions print: one reading of a name for text, LaTeX and exports.

A file's name is read once (:func:`name_parts`) as the memo writes it: a word,
trailing digits as a subscript, a ``p`` after them a prime (``R12p`` is R′₁₂),
a Greek word as its letter (``phi1`` is φ₁).  :func:`unicode_name` and
:func:`latex_name` render that reading, so ``solve`` (text and ``--format
latex``) and ``export --latex`` name every symbol alike.

The expressions of the text output are one line of Unicode maths
(``G₂₁ = (Ka⋅R₁₂ + …)/(Ka + Kb)``), small integer powers as superscripts, from a
thin :class:`sympy.printing.str.StrPrinter` subclass; it is much cheaper to start
than SymPy's 2-D pretty printer, which imports ``sympy.physics.units``.
"""

from __future__ import annotations

import re

GREEK = {
    "alpha": "α", "beta": "β", "gamma": "γ", "delta": "δ", "epsilon": "ε", "zeta": "ζ",
    "eta": "η", "theta": "θ", "iota": "ι", "kappa": "κ", "mu": "μ", "nu": "ν", "xi": "ξ",
    "rho": "ρ", "sigma": "σ", "tau": "τ", "upsilon": "υ", "phi": "φ", "chi": "χ", "psi": "ψ",
    "omega": "ω", "Gamma": "Γ", "Delta": "Δ", "Theta": "Θ", "Lambda": "Λ", "Xi": "Ξ",
    "Pi": "Π", "Sigma": "Σ", "Phi": "Φ", "Psi": "Ψ", "Omega": "Ω",
}
_SUBSCRIPT = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")
_SUPERSCRIPT = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")
_NAME = re.compile(r"(?P<word>[A-Za-z]+?)(?P<digits>\d+)(?P<primes>p*)\Z|(?P<bare>[A-Za-z]+)\Z")


def article(noun: str) -> str:
    """'an input', 'a parameter'."""
    return ("an " if noun[:1] in "aeiou" else "a ") + noun


def counted(n: int, singular: str, plural: str | None = None) -> str:
    """'1 cable', '2 cables', '1 degree of freedom': a count with its noun in the right number
    (``plural`` where it is not the singular with an s)."""
    return f"{n} {singular if n == 1 else plural or singular + 's'}"


def subscript(number: int) -> str:
    """``21`` -> ``₂₁``."""
    return str(number).translate(_SUBSCRIPT)


def name_parts(name: str) -> tuple | None:
    """(word, digits, primes) of a name as the memo writes it, or None (``K_a``, ``x2y``).

    ``R12p`` -> ("R", "12", 1), ``phi1`` -> ("phi", "1", 0), ``Ka`` -> ("Ka", "", 0).
    """
    match = _NAME.match(name)
    if not match:
        return None
    return (match.group("word") or match.group("bare"), match.group("digits") or "",
            len(match.group("primes") or ""))


def unicode_name(name: str) -> str:
    """``R12p`` → ``R′₁₂``, ``phi1`` → ``φ₁``, ``theta`` → ``θ``; other names unchanged."""
    parts = name_parts(name)
    if parts is None:
        return name
    word, digits, primes = parts
    return GREEK.get(word, word) + "′" * primes + digits.translate(_SUBSCRIPT)


def latex_name(name: str) -> str:
    """The LaTeX of a symbol name, the same reading as :func:`unicode_name`.

    ``R12p`` → ``R'_{12}``, ``phi1`` → ``\\phi_{1}``, ``theta`` → ``\\theta``; in a
    short name the letters after the first are a subscript too (``Ka`` → ``K_{a}``,
    ``Rl2p`` → ``R'_{l2}``); a longer word is set in italic as one word (``mass`` →
    ``\\mathit{mass}``).  Names with an underscore are left to SymPy (``K_a`` → ``K_{a}``).
    """
    parts = name_parts(name)
    if parts is None:
        import sympy

        return sympy.latex(sympy.Symbol(name))
    word, digits, primes = parts
    if word in GREEK:
        head, rest = f"\\{word}", ""
    else:
        prefix = next((g for g in sorted(GREEK, key=len, reverse=True)
                       if word.startswith(g) and 0 < len(word) - len(g) <= 2), None)
        if prefix is not None:
            head, rest = f"\\{prefix}", word[len(prefix):]
        elif len(word) <= 3:
            head, rest = word[0], word[1:]
        else:
            head, rest = f"\\mathit{{{word}}}", ""
    subscript = rest + digits
    return head + "'" * primes + (f"_{{{subscript}}}" if subscript else "")


def latex_names(network) -> dict:
    """Name -> LaTeX for every configuration variable, input and parameter (a parameter's
    own ``latex:`` first)."""
    names = {n: latex_name(n) for n in (*network.configuration, *network.inputs)}
    for p in network.parameters:
        names[p.name] = p.latex if p.latex else latex_name(p.name)
    return names


def latex_printer(network, extra_names: dict | None = None, **settings):
    """SymPy's LaTeX printer naming the network's symbols by :func:`latex_names`
    (and ``extra_names``, symbol -> LaTeX, for symbols not in the file such as θ̇)."""
    from sympy.printing.latex import LatexPrinter

    def grouped(tex):  # R'_{12}^{2} would be a double superscript: {R'_{12}}^{2}
        return f"{{{tex}}}" if "'" in tex or "^" in tex else tex

    names = {network.symbols[n]: t for n, t in latex_names(network).items()}
    names.update(extra_names or {})
    return LatexPrinter({**settings, "symbol_names": {s: grouped(t) for s, t in names.items()}})


def dotted_name(name: str) -> str:
    """The time derivative's name: ``phi1`` → ``φ̇₁``, ``theta`` → ``θ̇`` (a combining dot)."""
    text = unicode_name(name)
    stem = len(text.rstrip("′₀₁₂₃₄₅₆₇₈₉"))
    return text[:stem] + "\u0307" + text[stem:]


def unicode_text(expr, names: dict | None = None) -> str:
    """One line of Unicode maths for ``expr``; ``names`` (Symbol -> text) overrides names."""
    return _printer("unicode", names).doprint(expr)


def file_syntax(expr) -> str:
    """``expr`` in the network-file syntax, readable by our own parser (JSON output)."""
    return _printer("file").doprint(expr)


def _printer_classes():
    from sympy.printing.str import StrPrinter

    class FileSyntaxPrinter(StrPrinter):
        """SymPy's str printer, with the parser's name for Abs."""

        def _print_Abs(self, expr):
            return f"abs({self._print(expr.args[0])})"

    class UnicodePrinter(StrPrinter):
        _default_settings = {**StrPrinter._default_settings, "symbol_names": {}}

        def _print_Symbol(self, expr):
            return self._settings["symbol_names"].get(expr) or unicode_name(expr.name)

        def _print_Pow(self, expr, rational=False):
            exponent = expr.exp
            if exponent.is_Integer and 1 < exponent <= 99:
                base = self.parenthesize(expr.base, 60, strict=False)  # PRECEDENCE["Pow"]
                return base + str(int(exponent)).translate(_SUPERSCRIPT)
            return super()._print_Pow(expr, rational).replace("**", "^")

        def _print_Mul(self, expr):
            return super()._print_Mul(expr).replace("*", "⋅")

        def _print_NumberSymbol(self, expr):
            return {"pi": "π", "E": "e"}.get(str(expr), str(expr))

        def _print_Exp1(self, expr):
            return "e"

        def _print_Pi(self, expr):
            return "π"

        def _print_Abs(self, expr):
            return f"|{self._print(expr.args[0])}|"

    return {"file": FileSyntaxPrinter, "unicode": UnicodePrinter}


_PRINTERS: dict = {}


def _printer(kind: str, names: dict | None = None):
    """A printer instance; the classes are built on first use so importing stays cheap."""
    if not _PRINTERS:
        _PRINTERS.update(_printer_classes())
    settings = {"order": "lex"} if kind == "file" else {}
    if names:
        settings["symbol_names"] = names
    return _PRINTERS[kind](settings=settings)
