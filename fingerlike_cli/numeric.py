"""Numeric evaluation of symbolic results: ``--at name=value,...`` and parameter values.

Values given on the command line are parsed with the safe expression parser
(numbers, ``pi``, ``E`` and the whitelisted functions: ``--at phi1=pi/6``).
A symbol missing from ``--at`` takes its value from the file's ``parameters``;
a symbol with no value at all is an :class:`EvaluationError` naming it.
"""

from __future__ import annotations

from .errors import Diagnostic, EvaluationError, did_you_mean
from .expr import ExpressionError, Source, parse_expression
from .errors import SourceLocation


class AssignmentError(ValueError):
    """A malformed ``--at`` (a command-line error, exit code 2)."""


def parse_assignments(text: str | None, network) -> dict:
    """``"phi1=0.1,phi2=pi/4"`` -> {name: exact SymPy number}, names checked against the network."""
    if not text:
        return {}
    known = set(network.configuration) | {p.name for p in network.parameters}
    values = {}
    for item in text.split(","):
        if not item.strip():
            continue
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not value.strip():
            raise AssignmentError(f"`{item.strip()}` is not of the form name=value")
        if name in network.inputs:
            raise AssignmentError(f"`{name}` is an input: G and S do not depend on the inputs")
        if name not in known:
            raise AssignmentError(f"`{name}` is not a configuration variable or parameter of "
                                  f"`{network.name}`{did_you_mean(name, known)}")
        if name in values:
            raise AssignmentError(f"`{name}` is given twice")
        values[name] = _real_number(value.strip(), "--at", f"the value of `{name}`",
                                    f"the value of `{name}` must be a real number")
    return values


def _real_number(text: str, option: str, what: str, not_real: str):
    """A real constant written on the command line (``pi/6`` too), exact; errors are usage errors."""
    try:
        value = parse_expression(Source(text, SourceLocation(option)), {}, what=what)
    except ExpressionError as exc:
        raise AssignmentError(exc.diagnostics[0].message) from None
    if value.free_symbols or not value.is_real:
        raise AssignmentError(not_real)
    return value


def substitution(network, assignments: dict, needed) -> dict:
    """{symbol: number} for every symbol in ``needed``; missing values are an error."""
    values = {name: v for name, v in network.parameter_values.items() if v is not None}
    values.update(assignments)
    result, missing = {}, []
    for sym in sorted(needed, key=lambda s: s.name):
        if sym.name in values:
            result[sym] = values[sym.name]
        else:
            missing.append(sym.name)
    if missing:
        roles = ["configuration variable" if m in network.configuration else "parameter" for m in missing]
        listed = ", ".join(f"`{m}` ({r})" for m, r in zip(missing, roles))
        raise EvaluationError(Diagnostic(
            SourceLocation(network.path), f"no value for {listed}: give it with --at "
            f"{missing[0]}=... or a `value` in `parameters`", code="no-value"))
    return result


def evaluate(matrix, network, assignments: dict):
    """A SymPy matrix as nested lists of floats at the given values."""
    import math

    needed = set().union(*(entry.free_symbols for entry in matrix)) if len(matrix) else set()
    subs = substitution(network, assignments, needed)
    rows = []
    for i in range(matrix.rows):
        row = []
        for j in range(matrix.cols):
            value = matrix[i, j].xreplace(subs).evalf(17)
            number = complex(value)
            if number.imag != 0 or not math.isfinite(number.real):
                raise EvaluationError(Diagnostic(
                    SourceLocation(network.path), f"entry [{i + 1},{j + 1}] is not a finite real "
                    f"number at these values ({value})", code="not-finite"))
            row.append(number.real)
        rows.append(row)
    return rows


def parse_vector(text: str, length: int, what: str) -> list:
    """``"0.1,-0.2,0"`` -> floats; the count must be ``length`` (a command-line error if not)."""
    items = [item.strip() for item in text.split(",")] if text.strip() else []
    if len(items) != length:
        raise AssignmentError(f"{what} needs {length} value{'s' if length != 1 else ''}, "
                              f"one per configuration variable, not {len(items)}")
    return [float(_real_number(item, "--torque", f"`{item}`", f"`{item}` is not a real number"))
            for item in items]


def parse_bounds(text: str | None, inputs) -> list | None:
    """``"F1=0:100,F3=:50"`` -> [(low, high) per input], None meaning unbounded."""
    if not text:
        return None
    bounds = {name: (None, None) for name in inputs}
    for item in text.split(","):
        name, sep, interval = item.partition("=")
        name = name.strip()
        low, colon, high = interval.partition(":")
        if not sep or not colon:
            raise AssignmentError(f"`{item.strip()}` is not of the form input=low:high")
        if name not in bounds:
            raise AssignmentError(f"`{name}` is not an input{did_you_mean(name, inputs)}")
        try:
            bounds[name] = tuple(float(v) if v.strip() else None for v in (low, high))
        except ValueError:
            raise AssignmentError(f"the bounds of `{name}` must be numbers: `{interval}`") from None
    return [bounds[name] for name in inputs]
