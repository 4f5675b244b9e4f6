"""Readable one-line Unicode maths for the text output: ``G₂₁ = (Ka⋅R₁₂ + …)/(Ka + Kb)``.

Names are written as the memo writes them: trailing digits become subscripts,
a ``p`` after them a prime (``R12p`` → ``R′₁₂``), Greek names their letters
(``phi1`` → ``φ₁``).  Small integer powers are superscripts.  This printer is a
thin :class:`sympy.printing.str.StrPrinter` subclass; it is also much cheaper
to start than SymPy's 2-D pretty printer, which imports ``sympy.physics.units``.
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
_NAME = re.compile(r"(?P<stem>[A-Za-z]+?)(?P<digits>\d+)(?P<primes>p*)\Z|(?P<word>[A-Za-z]+)\Z")


def subscript(number: int) -> str:
    """``21`` -> ``₂₁``."""
    return str(number).translate(_SUBSCRIPT)


def unicode_name(name: str) -> str:
    """``R12p`` → ``R′₁₂``, ``phi1`` → ``φ₁``, ``theta`` → ``θ``; other names unchanged."""
    match = _NAME.match(name)
    if not match:
        return name
    if match.group("word"):
        return GREEK.get(name, name)
    stem = GREEK.get(match.group("stem"), match.group("stem"))
    return stem + "′" * len(match.group("primes")) + match.group("digits").translate(_SUBSCRIPT)


def dotted_name(name: str) -> str:
    """The time derivative's name: ``phi1`` → ``φ̇₁``, ``theta`` → ``θ̇`` (a combining dot)."""
    text = unicode_name(name)
    stem = len(text.rstrip("′₀₁₂₃₄₅₆₇₈₉"))
    return text[:stem] + "\u0307" + text[stem:]


def unicode_text(expr, names: dict | None = None) -> str:
    """One line of Unicode maths for ``expr``; ``names`` (Symbol -> text) overrides names."""
    if names:
        return _printer("unicode", names).doprint(expr)
    return _printer("unicode").doprint(expr)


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
