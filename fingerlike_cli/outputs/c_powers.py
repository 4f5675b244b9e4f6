"""How the exported C writes a power: roots and small powers without ``pow``.

SymPy's C99 printer writes ``x**(-1/2)`` as ``pow(x, -1.0/2.0)`` and ``x**(3/2)`` as
``pow(x, 3.0/2.0)``: a call into libm's general ``pow`` (logarithm and exponential, tens
of nanoseconds) where one ``sqrt`` instruction and a multiplication or a division do.
Route lengths through via points put ``1/sqrt(d)`` in every moment arm, so the
via-point finger spent most of its time there.  The rules, for ``x**e`` with e rational:

* e = n, an integer with 2 ≤ |n| ≤ :data:`SMALL_POWER`: the product ``(x*x*...*x)``,
  its reciprocal ``(1.0/(x*...*x))`` for n < 0;
* e = n/2 with n odd and ⌊|e|⌋ ≤ :data:`SMALL_POWER`: ``sqrt(x)`` times ⌊|e|⌋ factors
  x, ``(x*sqrt(x))`` for 3/2; its reciprocal for e < 0, ``(1.0/sqrt(x))`` for -1/2;
* anything else (1/x, cbrt, other exponents): as SymPy's C99 printer writes it.

A product is parenthesized, so that it stays one factor in a quotient (``y/(x*sqrt(x))``,
where SymPy's ``_print_Mul`` puts the power with its exponent negated).  For x ≥ 0 the
results are those of ``pow`` to a few units in the last place (a product rounds once per
factor); for x < 0, where ``pow`` of a half-integer is NaN, ``sqrt`` is NaN too.
SymPy is imported when :func:`power_printer_class` is first called.
"""

from __future__ import annotations

SMALL_POWER = 8  # |n| up to this: x**n and x**(n + 1/2) are printed as products
_POW_PRECEDENCE = 60  # sympy.printing.precedence.PRECEDENCE["Pow"]
_CLASS = []  # the printer class, made once


def power_code(printer, expr) -> str | None:
    """The C of the power ``expr`` by the rules above, or None where SymPy's own
    printing applies; ``printer`` prints the base (a SymPy code printer)."""
    exponent = expr.exp
    if not exponent.is_Rational or exponent.q not in (1, 2):
        return None
    whole, half = divmod(abs(int(exponent.p)), int(exponent.q))  # |e| = whole + half/2
    if whole > SMALL_POWER or (not half and whole < 2):
        return None
    factors = [printer.parenthesize(expr.base, _POW_PRECEDENCE, strict=True)] * whole
    if half:
        factors.append(f"sqrt({printer._print(expr.base)})")
    product = "*".join(factors)
    if exponent > 0:
        return product if len(factors) == 1 else f"({product})"
    return f"(1.0/{product})" if len(factors) == 1 else f"(1.0/({product}))"


def power_printer_class():
    """SymPy's ``C99CodePrinter`` with its powers printed by :func:`power_code`."""
    if not _CLASS:
        from sympy.printing.c import C99CodePrinter

        class PowerC99Printer(C99CodePrinter):
            """C99 whose roots and small powers are ``sqrt`` and products, not ``pow``."""

            def _print_Pow(self, expr):
                code = power_code(self, expr)
                return code if code is not None else super()._print_Pow(expr)

        _CLASS.append(PowerC99Printer)
    return _CLASS[0]
