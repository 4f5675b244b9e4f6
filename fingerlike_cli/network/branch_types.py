"""The table of branch types: what each `type:` of a network file's branch means.

One :class:`BranchType` per type says everything the rest of fingerlike needs:
the keys it takes (beyond the common ``between``/``from``/``to``, ``cable``,
``label``, ``description``), which key errors about its law point at, its law
as a residual that vanishes (the device law of section 2.2, in the branch's own
x and f), where the configuration θ may appear in it, and how a diagram labels
it.  The model (reading files), the JSON Schema, the laws and the drawings read
this table, so a new type is one entry here (and its residual).

A type may stand for more than one branch: ``sides`` then splits one entry of
the file into the branches of the tableau, each with its own law (a pulley is
two branches, the cable's two sides, one law tying their lengths and one their
tensions).  ``node_keys`` name keys that hold a node rather than an expression.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable


@dataclass(frozen=True)
class BranchType:
    """What one branch type means."""

    name: str
    required: tuple  # keys it must have, beyond the common ones
    optional: tuple  # keys it may have
    main_key: str  # the key an error about its law points at
    residual: Callable  # (x_own, f_own, expressions by key) -> the law's residual, = 0
    configuration_rule: Callable | None  # (own, law, exprs, depends) -> problem text, key
    diagram: str  # how a drawing labels it: "force", "displacement", "spring" or "law"
    summary: str  # one line for the schema and the docs
    equation_keys: tuple = ()  # keys written `lhs == rhs` rather than an expression
    node_keys: tuple = ()  # keys that name a node (the pulley's `axle`)
    sides: Callable | None = None  # (name, (a, b), nodes by key, exprs) -> the branches it stands for
    linear: Callable | None = None  # (x, f, exprs) -> its linear model's residual (a nonlinear law)
    between_order: bool = False  # its law is written from `between`'s first node to its second
    value_signs: tuple = ()  # (key, "positive" or "nonnegative", why): what its law needs of
    #                          the key's value (an absent key counts as 0), checked once known

    @property
    def keys(self) -> tuple:
        return self.required + self.optional


def _spring_rule(own, law, exprs, depends):
    if depends(exprs.get("rest_length", 0)):
        return ("a spring's `rest_length` may not depend on the configuration; write the "
                "spring in series with a displacement generator of that length instead",
                "rest_length")
    return None


def _displacement_rule(own, law, exprs, depends):
    # only an independent generator (a torque branch, Theorem 2) carries θ
    if law.references != {own} and depends(exprs["value"]):
        return ("a controlled displacement generator may not depend on the configuration: "
                "only independent displacement generators (torque branches) carry θ", None)
    return None


def _law_rule(own, law, exprs, depends):
    if law.gamma and not law.is_independent_displacement and \
            any(depends(e) for e in (law.mu, *law.phi.values())):
        return ("the constant part of a law that involves displacements may not depend on "
                "the configuration: write that length as an independent displacement "
                "generator (a torque branch)", None)
    return None


def tendon_force(stretch, stiffness, toe):
    """The tendon's force at ``stretch`` = x − slack length: slack, a quadratic toe, then linear.

    f = 0 for s ≤ 0, k s²/(2 s_t) for 0 < s ≤ s_t, k (s − s_t/2) beyond: continuous with a
    continuous first derivative (0 at s = 0, k at s = s_t).  The shape (slack, a toe,
    then linear) is that of the tendon curves of Zajac (1989) and Thelen (2003, OpenSim's
    Thelen2003Muscle); the exponential-then-linear curve of the MaRDI portal's "Passive
    Tendon Force" (toe to 1.516 % strain) meets its line's slope only to four digits,
    the quadratic here exactly.
    """
    import sympy

    return sympy.Piecewise((sympy.S.Zero, stretch <= 0),
                           (stiffness * stretch**2 / (2 * toe), stretch <= toe),
                           (stiffness * (stretch - toe / 2), True))


def _tendon(x, f, e):
    return f - tendon_force(x - e.get("slack_length", 0), e["stiffness"], e["toe_length"])


def _tendon_linear(x, f, e):
    return f - e["stiffness"] * (x - e.get("slack_length", 0) - e["toe_length"] / 2)


def _tendon_rule(own, law, exprs, depends):
    for key in ("stiffness", "toe_length", "slack_length"):
        if depends(exprs.get(key, 0)):
            return (f"a tendon's `{key}` may not depend on the configuration", key)
    return None


def _pulley_sides(name, ends, nodes, exprs) -> tuple:
    """A frictionless pulley (or hook): one cable from end a round the axle to end b.

    Its two sides are branches a → axle and b → axle with one tension f (so the
    axle is pulled by 2f) and a fixed total length: x₁ + x₂ = length (default 0,
    a point pulley), which is MuJoCo's pulley divisor, x_axle + (x_a + x_b)/2
    fixed, and appendix A's hook constraint x₁ + (x₂ + x₃)/2 = C(θ).
    """
    from ..core.expr import branch_variable

    first, second = f"{name}_1", f"{name}_2"
    x1, x2 = branch_variable("x", first), branch_variable("x", second)
    f1, f2 = branch_variable("f", first), branch_variable("f", second)
    axle = nodes["axle"]
    return ((first, (ends[0], axle), x1 + x2 - exprs.get("length", 0)),
            (second, (ends[1], axle), f2 - f1))


def _pulley_rule(own, law, exprs, depends):
    if depends(exprs.get("length", 0)):
        return ("a pulley's cable `length` may not depend on the configuration: give the "
                "path's length to a route or attachment instead", "length")
    return None


BRANCH_TYPES = {t.name: t for t in (
    BranchType("force", ("value",), (), "value", lambda x, f, e: f - e["value"], None,
               "force", "a force generator: f = value (a muscle or motor, u or a law of them)"),
    BranchType("displacement", ("value",), (), "value", lambda x, f, e: x - e["value"],
               _displacement_rule, "displacement",
               "a displacement generator: x = value (an inextensible cable, a path length)"),
    BranchType("spring", ("stiffness",), ("rest_length",), "stiffness",
               lambda x, f, e: f - e["stiffness"] * (x - e.get("rest_length", 0)),
               _spring_rule, "spring", "a linear spring: f = stiffness·(x − rest_length)"),
    BranchType("law", ("law",), (), "law", lambda x, f, e: e["law"], _law_rule, "law",
               "a law `lhs == rhs` in x(), f(), x(b), f(b), inputs and θ: affine, or "
               "nonlinear (solved at a point by Newton's method)",
               equation_keys=("law",)),
    BranchType("tendon", ("stiffness", "toe_length"), ("slack_length",), "stiffness",
               _tendon, _tendon_rule, "law",
               "a tendon with a toe region: f = 0 slack, k·s²/(2·toe_length) in the toe, "
               "k·(s − toe_length/2) beyond (s = x − slack_length); nonlinear",
               linear=_tendon_linear, between_order=True,
               value_signs=(("toe_length", "positive", "the quadratic toe joins the slack "
                             "region to the linear one with a continuous slope only over a "
                             "length"),
                            ("slack_length", "nonnegative", "it is the length below which the "
                             "tendon is slack"))),
    BranchType("pulley", ("axle",), ("length",), "axle", None, _pulley_rule, "pulley",
               "a frictionless pulley or hook: `between` the cable's two ends, round `axle`; "
               "sides `<name>_1`, `<name>_2` of equal tension, x₁ + x₂ = length (default 0)",
               node_keys=("axle",), sides=_pulley_sides),
)}
