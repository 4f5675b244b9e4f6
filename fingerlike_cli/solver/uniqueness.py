"""When a nonlinear network's solution at (θ, u) is its only one: monotone laws.

Newton's method finds *a* solution of the tableau; its nonsingular Jacobian makes it
locally unique (the implicit function theorem) and no more.  This module owns the
global statement the memo's section 3.4 asks for ("provided the actuator kinematics
has a unique solution") in the case where it can be proved from the laws' form alone,
Duffin's (1947) argument for networks of monotone resistors carried over to
displacements and forces:

Let z and z' be two solutions at the same (θ, u) and Δ = z' − z.  Δx = AᵀΔe and
AΔf = 0, so Tellegen's theorem gives Σ_b Δx_b Δf_b = 0.  If every branch law is

* an independent source: x = μ(θ) (a displacement generator, a torque branch) or
  f = Φu + μ (a force generator), so that Δx_b = 0 or Δf_b = 0; or
* a nondecreasing relation between the branch's own x and f, f = φ(x) with φ' ≥ 0
  everywhere (a spring of stiffness k ≥ 0, a `tendon`, a `law` such as
  ``f() == K*d*(exp(x()/d) - 1)`` with K, d > 0),

every term is ≥ 0, so every term is 0: Δf = 0 on every monotone branch, and where
Δx ≠ 0 there φ is constant between the two points, so φ'(x) = 0 at z (φ is C¹ where
the solution uses it: the smoothness check).  Then Δ satisfies every row of the
linearized tableau at z (KCL, KVL, a source's row, and φ'(x)Δx − Δf = 0), that is
J(z)Δ = 0; J(z) is nonsingular at a solution Newton's method accepts, so Δ = 0.

Laws that tie branches together (controlled sources, gains, a pulley's two sides), a
spring of negative stiffness, and nonlinear laws whose monotonicity cannot be shown
(not of the form c·f + g(x) with c constant, or φ' not provably ≥ 0) leave the
statement local.  The proof of φ' ≥ 0 is SymPy's assumptions (exp of a real is
positive) or, piece by piece of a Piecewise, a polynomial of degree ≤ 1 checked at
the ends of its interval.
"""

from __future__ import annotations


def monotone_reason(tableau, substitution: dict) -> str | None:
    """Why the tableau has at most one solution at any (θ, u) with these parameter
    values (``substitution``: parameter symbol -> value), or None if this is not shown.
    The caller must also have a nonsingular Jacobian at its solution."""
    from ..network.laws import NonlinearLaw

    monotone = []
    for b in tableau.layout.branches:
        law = tableau.laws[b]
        if law.references - {law.own}:
            return None  # ties branches together: a controlled source, a gain, a pulley
        if isinstance(law, NonlinearLaw):
            if not _nondecreasing_law(law, substitution):
                return None
            monotone.append(b)
        else:
            kind = _affine_kind(law, substitution)
            if kind is None:
                return None
            if kind == "spring":
                monotone.append(b)
    return ("unique: every law is an independent source or a nondecreasing relation "
            "between its own x and f (" + ", ".join(monotone) + "), so by Tellegen's theorem "
            "the difference of two solutions would solve the linearized tableau, whose "
            "Jacobian is nonsingular here: there is no other solution (Duffin's argument)")


def _affine_kind(law, substitution) -> str | None:
    """"source" (x or f alone), "spring" (f = k x + c with k ≥ 0), or None."""
    import sympy

    gamma = sympy.sympify(law.gamma.get(law.own, 0)).xreplace(substitution)
    lam = sympy.sympify(law.lam.get(law.own, 0)).xreplace(substitution)
    if gamma == 0 or lam == 0:
        return "source"
    slope = sympy.simplify(-gamma / lam)  # Γx + Λf = … : df/dx = −Γ/Λ
    return "spring" if slope.is_number and slope >= 0 else None


def _nondecreasing_law(law, substitution) -> bool:
    """The residual r(x, f) = c·f + g(x), c a nonzero number, with φ' = −g'(x)/c ≥ 0 for
    every real x (f = φ(x) nondecreasing)."""
    import sympy

    from ..core.expr import branch_variable

    x, f = branch_variable("x", law.own), branch_variable("f", law.own)
    r = sympy.sympify(law.residual).xreplace(substitution)
    c = sympy.diff(r, f)
    if not c.is_number or c == 0 or (r - c * f).has(f):
        return False
    X = sympy.Dummy("x", real=True)
    slope = (-sympy.diff(r, x) / c).xreplace({x: X})
    if slope.free_symbols - {X}:
        return False  # θ or an input in it: not one function of x
    return _nonnegative_everywhere(slope, X)


def _nonnegative_everywhere(expr, X) -> bool:
    import sympy

    if not isinstance(expr, sympy.Piecewise):  # (its assumptions ignore where it is undefined)
        return _nonnegative_on(expr, X, sympy.S.Reals)
    pieces = expr.args
    covered = sympy.S.EmptySet
    for value, condition in pieces:
        try:
            where = sympy.S.Reals if condition == sympy.true else condition.as_set()
        except (NotImplementedError, TypeError, ValueError):
            return False
        region = sympy.Complement(where, covered)
        covered = sympy.Union(covered, where)
        if region != sympy.S.EmptySet and not _nonnegative_on(value, X, region):
            return False
    return covered == sympy.S.Reals


def _nonnegative_on(value, X, region) -> bool:
    """``value`` ≥ 0 on ``region`` (a union of intervals): by SymPy's assumptions, or for
    a polynomial of degree ≤ 1 at the ends of each interval (and its slope at ±∞)."""
    import sympy

    if value.is_nonnegative:
        return True
    if not value.is_polynomial(X) or sympy.degree(value, X) > 1:
        return False
    slope = sympy.diff(value, X)
    intervals = region.args if isinstance(region, sympy.Union) else (region,)
    for interval in intervals:
        if isinstance(interval, sympy.FiniteSet):
            ends = list(interval)
        elif isinstance(interval, sympy.Interval):
            ends = [interval.start, interval.end]
        else:
            return False
        for end in ends:
            if end == sympy.oo and slope < 0 or end == -sympy.oo and slope > 0:
                return False
            if end.is_finite and value.xreplace({X: end}) < 0:
                return False
    return True
