"""Branch laws: from a branch's type and keys to the affine law of the tableau.

Every branch law is brought to the form of the device-law rows of equation (5),

    Γ(θ) x + Λ(θ) f = Φ(θ) u + μ(θ),

one row per branch: ``gamma`` and ``lam`` map branch names to coefficients,
``phi`` maps inputs to coefficients, ``mu`` is the rest.  A law that is not
affine in the branch variables (or in the inputs) is an error naming the
offending term when the law must be affine (the symbolic path).

A law that is not affine in the branch variables (but adds its inputs, Φ(θ)u) is
held as a :class:`NonlinearLaw` (:func:`branch_law`): its residual r(x, f, θ, u) = 0 as
written, and the affine law of its linearization (the tangent at x = f = u = 0,
or the linear model its branch type names: a tendon's linear region), which the
structural diagnostics and the start of Newton's method (:mod:`nonlinear`) read.
The rules of the design on where θ may appear are enforced
here: a controlled displacement generator, a spring's rest length, and the
constant part of a ``law`` that involves displacements may not depend on θ,
since the torque formula of Theorem 2 would miss their power.
"""

from __future__ import annotations

from dataclasses import dataclass

from .branch_types import BRANCH_TYPES
from ..errors import NetworkError
from ..core.expr import branch_variable


@dataclass(frozen=True)
class BranchLaw:
    """One device-law row of branch ``own``: Σ gamma[b] x_b + Σ lam[b] f_b = Σ phi[u] u + mu."""

    own: str
    gamma: dict
    lam: dict
    phi: dict
    mu: object

    @property
    def is_independent_displacement(self) -> bool:
        """x_own = μ(θ) with no other branch variable and no input (a torque-branch candidate)."""
        return not self.lam and not self.phi and list(self.gamma) == [self.own]

    @property
    def references(self) -> set[str]:
        return set(self.gamma) | set(self.lam)


@dataclass(frozen=True)
class NonlinearLaw:
    """A branch law that is not affine: ``residual`` = 0, in x(b), f(b), θ, inputs, parameters.

    ``linear`` is the affine :class:`BranchLaw` of its linearization; its Γ, Λ, Φ, μ
    are what the structural diagnostics see (:attr:`gamma` and the others delegate
    to it).  Only :mod:`nonlinear` solves with the residual itself; the symbolic
    path (Lemma 1, Theorem 2) refuses a network holding one.
    """

    own: str
    residual: object  # SymPy expression
    linear: BranchLaw
    variables: tuple = ()  # the branch symbols x(b)/f(b) of the residual, sorted by name
    conditions: tuple = ()  # (key, expression, sign) its type asks of its keys' values
    #                         (BranchType.value_signs), checked where they become numbers

    gamma = property(lambda self: self.linear.gamma)
    lam = property(lambda self: self.linear.lam)
    phi = property(lambda self: self.linear.phi)
    mu = property(lambda self: self.linear.mu)
    is_independent_displacement = False

    @property
    def references(self) -> set[str]:
        return {v.name[2:-1] for v in self.variables} | self.linear.references

    def rescaled(self, branches: set, scale) -> NonlinearLaw:
        """The law in variables x = s·x′, f = f′/s of ``branches`` (a loop cut open, appendix A)."""
        import dataclasses

        subs = {}
        for v in self.variables:
            if v.name[2:-1] in branches:
                subs[v] = v * scale if v.name[0] == "x" else v / scale
        gamma = {c: g * scale if c in branches else g for c, g in self.linear.gamma.items()}
        lam = {c: g / scale if c in branches else g for c, g in self.linear.lam.items()}
        return NonlinearLaw(self.own, self.residual.xreplace(subs),
                            dataclasses.replace(self.linear, gamma=gamma, lam=lam), self.variables,
                            self.conditions)


class LawError(NetworkError):
    """A law is not affine, or θ appears where it may not; ``message`` says which.

    ``key`` names the branch key the problem is in, when it is not the law's main one.
    """

    def __init__(self, message: str, key: str | None = None):
        super().__init__(message)
        self.message, self.key = message, key


def residual_of(branch_type: str, own: str, exprs: dict):
    """The expression whose vanishing is the branch law (:mod:`branch_types`)."""
    return BRANCH_TYPES[branch_type].residual(branch_variable("x", own),
                                              branch_variable("f", own), exprs)


def linear_residual_of(branch_type: str, own: str, exprs: dict):
    """The affine residual of the type's linear model, or None (the tangent at zero is used)."""
    linear = BRANCH_TYPES[branch_type].linear
    return linear(branch_variable("x", own), branch_variable("f", own), exprs) if linear else None


def affine_law(own, residual, branch_names, input_symbols) -> BranchLaw:
    """Split ``residual == 0`` into Γ, Λ, Φ, μ; raise :class:`LawError` if it is not affine.

    ``branch_names`` and ``input_symbols`` are looked up, not walked (a dict or set of
    the network's branch names; the input symbols, best as a dict {symbol: position}
    in declaration order): only the symbols of ``residual`` itself are visited, so
    building every law of a network is linear in its size.
    """
    import sympy

    inputs = input_symbols if isinstance(input_symbols, dict) else \
        {u: i for i, u in enumerate(input_symbols)}
    variables = {v: (v.name[0], v.name[2:-1]) for v in _branch_symbols(residual, branch_names)}
    present = set(variables)
    gamma, lam = {}, {}
    for var in sorted(present, key=str):
        coefficient = sympy.diff(residual, var)
        if coefficient.free_symbols & present:
            raise LawError(_not_affine(residual, sorted(present, key=str), "the branch variables"))
        used = sorted(u.name for u in coefficient.free_symbols if u in inputs)
        if used:
            raise LawError(f"the law is not affine: the coefficient of `{var}` depends on the "
                           f"input `{used[0]}`; inputs may only be added to a law (Φ(θ)u)")
        if coefficient != 0:
            kind, name = variables[var]
            (gamma if kind == "x" else lam)[name] = coefficient
    rest = residual.xreplace({v: sympy.S.Zero for v in present})
    phi = {}
    used_inputs = sorted((u for u in rest.free_symbols if u in inputs), key=inputs.get)
    for u in used_inputs:
        coefficient = sympy.diff(rest, u)
        if coefficient.free_symbols & set(used_inputs):
            raise LawError(_not_affine(rest, used_inputs, "the inputs"))
        if coefficient != 0:
            phi[u.name] = -coefficient
    mu = -rest.xreplace({u: sympy.S.Zero for u in used_inputs})
    if not gamma and not lam:
        raise LawError("the law involves no branch displacement or force")
    return BranchLaw(own, gamma, lam, phi, mu)


def branch_law(own, residual, branch_names, input_symbols, linear_residual=None,
               conditions=()):
    """The affine :class:`BranchLaw` of ``residual``, or a :class:`NonlinearLaw` when it is
    not affine in the branch variables; one not affine in the inputs stays an error.

    ``linear_residual``: the affine residual of the branch type's linear model (a
    tendon's linear region); without one the linearization is the tangent at
    x = f = u = 0, which must exist and mention a branch variable.  ``conditions``:
    what the type asks of its keys' values (:func:`conditions_of`), kept on a
    nonlinear law for the values given when it is solved.
    """
    try:
        return affine_law(own, residual, branch_names, input_symbols)
    except LawError as exc:
        if not exc.message.startswith("the law is not affine in the branch variables"):
            raise  # inputs enter a law added (Φ(θ)u), nonlinear laws too
    import sympy

    present = _branch_symbols(residual, branch_names)
    inputs = [u for u in residual.free_symbols if u in input_symbols]
    if linear_residual is None:
        at_zero = {v: sympy.S.Zero for v in (*present, *inputs)}
        slopes = [sympy.diff(residual, v).xreplace(at_zero) for v in (*present, *inputs)]
        # a jump (sign) differentiates to DiracDelta: 0 away from it, none at it
        jumps = {d for s in slopes for d in s.atoms(sympy.DiracDelta)}
        linear_residual = residual.xreplace(at_zero) + sum(
            (s.xreplace({d: sympy.S.Zero for d in jumps}) * v
             for s, v in zip(slopes, (*present, *inputs))), sympy.S.Zero)
        if linear_residual.has(sympy.nan, sympy.zoo, sympy.oo, -sympy.oo) or \
                any(d.args[0] == 0 for d in jumps):
            raise LawError("the law has no tangent at x = f = 0 (its linearization, from "
                           "which Newton's method starts): write it so it is smooth there")
    try:
        linear = affine_law(own, sympy.expand(linear_residual), branch_names, input_symbols)
    except LawError as exc:
        raise LawError(f"its linearization at x = f = 0 is not usable: {exc.message}") from None
    return NonlinearLaw(own, residual, linear, tuple(sorted(present, key=str)), tuple(conditions))


# -- the values of a law's keys ------------------------------------------------------------

_SIGNS = {"positive": (lambda v: v > 0, "positive"),
          "nonnegative": (lambda v: v >= 0, "zero or positive")}  # sign -> (test, words)


def conditions_of(branch_type: str, exprs: dict) -> tuple:
    """(key, expression, sign) for every key whose value the type constrains (a tendon's
    toe and slack lengths), an absent key as its default 0."""
    import sympy

    return tuple((key, sympy.sympify(exprs.get(key, 0)), sign)
                 for key, sign, _ in BRANCH_TYPES[branch_type].value_signs)


def condition_problem(branch_type: str, key: str, expr, sign: str, values: dict) -> str | None:
    """Why ``expr`` (the value of ``key``) breaks its ``sign`` at ``values`` (symbol ->
    number), or None: also None while it still depends on a symbol without a value (it is
    checked again when it has one).  Exact arithmetic: 0 is not positive."""
    value = expr.xreplace(values)
    if value.free_symbols or value.is_real is not True:
        return None  # unknown yet, or not real (unreal_part says so)
    test, wanted = _SIGNS[sign]
    if test(value):
        return None
    why = {k: reason for k, _, reason in BRANCH_TYPES[branch_type].value_signs}[key]
    return f"a {branch_type}'s `{key}` must be {wanted}, not {shown_value(expr, value, values)}: {why}"


def unreal_part(expr, values: dict):
    """The first part of ``expr`` that ``values`` (symbol -> number; {}: none) make a number
    that is not a finite real one (``sqrt(-d)`` with d = 0.001), as (part, its value), or
    None.  Only the parts with no other symbol are looked at: what a branch variable,
    θ or an input is in cannot be judged before they have values.  A real sum or product
    of such parts is not looked into (sqrt(-d)*sqrt(-d) = -d is real)."""
    import sympy

    valued = set(values)

    def known(node):
        return node.free_symbols <= valued

    def bad(node):
        number = node.xreplace(values)
        if number.is_finite is False or number.has(sympy.nan):
            return node, number
        if number.is_real is True:
            return None
        if number.is_real is None:  # SymPy cannot tell (asin(sqrt(2) - 1)): numerically
            real, imaginary = number.evalf(30).as_real_imag()
            if real.is_finite and abs(imaginary) <= 1e-25 * max(1, abs(real)):
                return None
        return node, number

    def narrowed(found):  # the smallest bad part of a bad one: sqrt(-d) of K*sqrt(-d)
        inner = next((f for f in map(bad, found[0].args) if f is not None), None)
        return found if inner is None else narrowed(inner)

    def visit(node):
        if isinstance(node, sympy.logic.boolalg.Boolean):  # a Piecewise's condition:
            sides = node.args if isinstance(node, sympy.core.relational.Relational) else ()
            return next((f for f in map(visit, sides) if f is not None), None)  # its sides
        if known(node):
            found = bad(node)
            return narrowed(found) if found is not None else None
        rest = node.args
        if node.is_Add or node.is_Mul:  # the valued terms (factors) together, then each
            numbers = [a for a in node.args if known(a)]
            found = bad(node.func(*numbers)) if numbers else None
            if found is not None:
                return narrowed(found)
            rest = [a for a in node.args if not known(a)]
        return next((f for f in map(visit, rest) if f is not None), None)

    return visit(sympy.sympify(expr))


def unreal_message(found, values: dict, where: str) -> str:
    """The words for :func:`unreal_part`'s ``found`` (part, value) ``where`` ("at the
    file's parameter values")."""
    import sympy

    part, number = found
    finite = number.is_finite is not False and not number.has(sympy.nan)
    number, given = _number_and_values(part, number, values)
    return (f"`{part}` is not a {'' if finite else 'finite '}real number {where}: it is "
            f"{number}" + (f" ({given})" if given else "") + "; change the expression or the "
            "values")


def shown_value(expr, value, values) -> str:
    """``-d` = -0.001 (d = 0.001)`` for a value the symbols' values give, ```-0.001```
    for a number written as such."""
    number, given = _number_and_values(expr, value, values)
    if getattr(expr, "is_Symbol", False):
        return f"`{expr}` = {number}"
    return f"`{expr}` = {number} ({given})" if given else f"`{number}`"


def _number_and_values(expr, value, values):
    """(the value, to 6 digits; the values of the symbols of ``expr`` that made it)."""
    import sympy

    if value.is_finite is False or value.has(sympy.nan):
        number = str(value)  # zoo, nan
    else:
        real, imaginary = (float(c) for c in value.evalf(20).as_real_imag())
        number = f"{real:.6g}" if not imaginary else f"{imaginary:.6g}*I" if not real else \
            f"{real:.6g} {'+-'[imaginary < 0]} {abs(imaginary):.6g}*I"
    used = sorted((s for s in sympy.sympify(expr).free_symbols if s in values), key=str)
    return number, ", ".join(f"{s} = {float(values[s]):.6g}" for s in used)


def _branch_symbols(residual, branch_names) -> list:
    """The symbols x(b), f(b) of ``residual`` for branches b of ``branch_names``."""
    found = []
    for v in residual.free_symbols:
        kind, bracket, rest = v.name.partition("(")
        if kind in ("x", "f") and bracket and rest.endswith(")") and rest[:-1] in branch_names \
                and v == branch_variable(kind, rest[:-1]):
            found.append(v)
    return found


def check_configuration_use(branch_type: str, own: str, law: BranchLaw, exprs: dict,
                            configuration_symbols) -> None:
    """Enforce where θ may appear (the design's 'Where θ may appear'), per branch type.

    ``configuration_symbols`` is a set (it is looked up once per expression, not copied).
    """
    theta = configuration_symbols if isinstance(configuration_symbols, (set, frozenset)) \
        else set(configuration_symbols)

    def depends(expr) -> bool:
        return bool(getattr(expr, "free_symbols", set()) & theta)

    if isinstance(law, NonlinearLaw):
        if depends(law.residual):
            raise LawError("a nonlinear law may not depend on the configuration: only the "
                           "torque branches carry θ (their power is the torque formula's)")
        return
    rule = BRANCH_TYPES[branch_type].configuration_rule
    problem = rule(own, law, exprs, depends) if rule else None
    if problem:
        raise LawError(*problem)


def _not_affine(expr, variables, what: str) -> str:
    import sympy

    for term in sympy.Add.make_args(sympy.expand(expr)):
        inside = [v for v in variables if v in term.free_symbols]
        for v in inside:
            if sympy.diff(term, v).free_symbols & set(variables):
                shown = -term if term.could_extract_minus_sign() else term
                return f"the law is not affine in {what}: offending term `{shown}`"
    return f"the law is not affine in {what}"
