"""Route lengths: the tendon geometry stated once, whatever tree the tool picks.

A *route* is a physical path through the actuator graph G°: from its origin (the
reference, or a mechanical node) through a chain of branches to an insertion (a
mechanical node, or the reference), with its length ℓ(θ), the sum of the lengths
of the branches it runs through, each counted along the way the route walks it.
Routes do not depend on the spanning tree, so a file that gives them need not
know which branches the tool will make closing branches.

The memo's augmentation (section 3.2) needs, for the tree it picks, the length
e_n(θ) of the tree path from the reference to every mechanical node n and, for
every closing branch b, the loop entry c_b(θ) of the generator in series with it.
Both follow from the routes.  Write Y_n for the tree path to n and Z_b for the
fundamental loop of b (b along its direction, then back down the tree), so that
Σ_Y x = e_n and Σ_Z x = −c_b.  A route R from u to v differs from Y_v − Y_u by a
loop, which is Σ_b R[b]·Z_b over the closing branches it walks (R[b] = +1 along
b's direction, −1 against), so each route gives one linear equation

    ℓ_R(θ) = e_v − e_u − Σ_b R[b]·c_b,            (e of the reference = 0)

with integer coefficients.  The routes must determine every unknown e_n and c_b
exactly once: an unknown no combination of routes fixes is *missing*, a route
whose equation follows from the others is *surplus* (and, when its length does not
follow, *inconsistent*).  Loops that close with zero length by construction
(parallel branches, a cable's two sides meeting at a pulley's axle) have no entry
and need no route.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from ..errors import DiagnosticSink, SourceLocation


@dataclass(frozen=True)
class Route:
    """One entry of `geometry.routes`: a path of branches and its length ℓ(θ)."""

    name: str
    branches: tuple  # branch names, origin to insertion
    nodes: tuple  # the nodes walked: origin first, insertion last (one more than branches)
    length: object  # SymPy expression
    loc: SourceLocation
    points: tuple = ()  # via-point items the length was derived from (:mod:`via_points`)

    @property
    def origin(self) -> str:
        return self.nodes[0]

    @property
    def insertion(self) -> str:
        return self.nodes[-1]

    def steps(self):
        """(branch, from node, to node) along the route."""
        return zip(self.branches, self.nodes, self.nodes[1:])


@dataclass(frozen=True)
class Derived:
    """A length the routes determine: an attachment e_n or a loop entry c_b."""

    kind: str  # "attachment" or "loop"
    name: str  # the mechanical node, or the closing branch
    value: object  # SymPy expression
    routes: tuple  # (coefficient as a Fraction, route name): value = Σ coefficient·ℓ(route)


def combination_text(terms) -> str:
    """``-ED_central + Int`` for [(−1, "ED_central"), (1, "Int")]: Σ coefficient·ℓ(route)."""
    parts = []
    for coefficient, route in terms:
        size = abs(coefficient)
        shown = route if size == 1 else f"{size}*{route}"
        sign = "-" if coefficient < 0 else "+"
        parts.append(f"{'-' if sign == '-' else ''}{shown}" if not parts else f"{sign} {shown}")
    return " ".join(parts)


def describe_unknown(kind: str, name: str) -> str:
    return f"the attachment of `{name}` (e_{name})" if kind == "attachment" else \
        f"the loop closed by `{name}` (its entry c_{name})"


def derive_lengths(routes, mechanical, reference, closing, direction, missing_loc,
                   zero_loops=()) -> list:
    """The attachments of ``mechanical`` and the entries of ``closing`` from ``routes``.

    ``direction`` maps each closing branch to its (tail, head).  ``zero_loops`` are
    closed routes of length 0 that hold by construction (parallel branches, a loop
    round a pulley); they join the equations first and are never reported.  Returns
    one :class:`Derived` per unknown, mechanical nodes first; raises NetworkError
    with every missing, surplus or inconsistent route located.
    """
    import sympy

    unknowns = [("attachment", n) for n in mechanical] + [("loop", b) for b in closing]
    column = {u: i for i, u in enumerate(unknowns)}
    sink = DiagnosticSink()
    rows = []  # (coefficients {column: Fraction}, combination {route index: Fraction})
    pivots = {}  # column -> index into rows of the row that has it as pivot
    implicit = len(zero_loops)
    routes = tuple(zero_loops) + tuple(routes)
    for index, route in enumerate(routes):
        coefficients: dict = {}

        def add(col, value):
            coefficients[col] = coefficients.get(col, 0) + value

        if route.insertion != route.origin:  # a closed route meets no attachment
            if route.insertion != reference:
                add(column["attachment", route.insertion], Fraction(1))
            if route.origin != reference:
                add(column["attachment", route.origin], Fraction(-1))
        for branch, u, v in route.steps():
            if ("loop", branch) in column:
                along = direction[branch] == (u, v)
                add(column["loop", branch], Fraction(-1 if along else 1))
        coefficients = {c: v for c, v in coefficients.items() if v}
        combination = {index: Fraction(1)}
        for col in sorted(coefficients):  # eliminate the pivots found so far
            if col in pivots and coefficients.get(col):
                _subtract(coefficients, combination, rows[pivots[col]], coefficients[col])
        if not coefficients:
            if index >= implicit:
                sink.error(route.loc, _surplus(route, routes, combination, sympy),
                           code="surplus-route")
            continue
        pivot = min(coefficients)
        scale = coefficients[pivot]
        coefficients = {c: v / scale for c, v in coefficients.items()}
        combination = {r: v / scale for r, v in combination.items()}
        for other in rows:  # keep the rows reduced (Gauss-Jordan)
            if other[0].get(pivot):
                _subtract(other[0], other[1], (coefficients, combination), other[0][pivot])
        pivots[pivot] = len(rows)
        rows.append((coefficients, combination))
    sink.raise_if_errors()
    determined = {}
    for col, row_index in pivots.items():
        coefficients, combination = rows[row_index]
        if set(coefficients) == {col}:
            determined[col] = combination
    undetermined = [unknowns[c] for c in range(len(unknowns)) if c not in determined]
    if undetermined:
        shown = [describe_unknown(*u) for u in undetermined[:6]]
        more = f" and {len(undetermined) - 6} more" if len(undetermined) > 6 else ""
        sink.error(missing_loc, "the routes do not determine " + _listing(shown) + more +
                   ": add a route " + _advice(undetermined[0]), code="missing-route")
        sink.raise_if_errors()
    result = []
    for col, (kind, name) in enumerate(unknowns):
        combination = {r: c for r, c in determined[col].items() if c and r >= implicit}
        terms = tuple((c, routes[r].name) for r, c in sorted(combination.items()))
        value = sympy.Add(*(sympy.Rational(c.numerator, c.denominator) * routes[r].length
                            for r, c in sorted(combination.items())))
        result.append(Derived(kind, name, value, terms))
    return result


def _subtract(coefficients, combination, row, factor):
    """coefficients −= factor·row's coefficients, and the same for the combinations."""
    for c, v in row[0].items():
        coefficients[c] = coefficients.get(c, 0) - factor * v
        if not coefficients[c]:
            del coefficients[c]
    for r, v in row[1].items():
        combination[r] = combination.get(r, 0) - factor * v
        if not combination[r]:
            del combination[r]


def _surplus(route, routes, combination, sympy) -> str:
    others = {r: -c for r, c in combination.items() if routes[r] is not route}
    named = {r: c for r, c in others.items() if routes[r].length != 0 or not routes[r].name.startswith("(")}
    zero = [routes[r].name.strip("()") for r in others if r not in named]
    said = " + ".join(f"{_coefficient_text(c)}`{routes[r].name}`" for r, c in sorted(named.items()))
    implied = sympy.Add(*(sympy.Rational(c.numerator, c.denominator) * routes[r].length
                          for r, c in named.items()))
    agrees = same_function(route.length, implied)
    verdict = ("and its length agrees with theirs: remove it" if agrees else
               f"but its length {route.length} differs from what they give, {sympy.simplify(implied)}: "
               "one of them is wrong")
    what = [f"the routes {said}"] if named else []
    what += [f"the zero-length loop{'s' if len(zero) > 1 else ''} " + ", ".join(zero)] if zero else []
    if not what:
        what = ["nothing: it walks a loop that closes by itself"]
    return f"route `{route.name}` is surplus: its equation follows from {' and '.join(what)}, {verdict}"


def _coefficient_text(c: Fraction) -> str:
    if c == 1:
        return ""
    if c == -1:
        return "−"
    return f"{c}·"


def _listing(items) -> str:
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " or " + items[-1]


def _advice(unknown) -> str:
    kind, name = unknown
    return f"that ends at `{name}`" if kind == "attachment" else f"that runs through `{name}`"


def same_function(a, b, trials: int = 3) -> bool:
    """Whether two expressions of the same symbols are equal: exactly, or at random points.

    Expansion decides polynomials and most rational functions; where it cannot
    (square roots, trigonometric identities) the difference is evaluated at a few
    random positive points to 30 digits, relative to the terms' size.
    """
    import random

    import sympy

    difference = sympy.expand(a - b)
    if difference == 0:
        return True
    a, b = sympy.sympify(a), sympy.sympify(b)
    symbols = sorted(a.free_symbols | b.free_symbols, key=str)
    rng = random.Random(20261216)
    for _ in range(trials):
        point = {s: sympy.Float(rng.uniform(0.1, 1.0), 30) for s in symbols}
        value = complex(difference.evalf(30, subs=point))
        scale = max(1.0, abs(complex(a.evalf(30, subs=point))))
        if abs(value) > 1e-12 * scale:
            return False
    return True
