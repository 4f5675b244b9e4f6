"""The table of branch types: what each `type:` of a network file's branch means.

One :class:`BranchType` per type says everything the rest of fingerlike needs:
the keys it takes (beyond the common ``between``/``from``/``to``, ``cable``,
``label``, ``description``), which key errors about its law point at, its law
as a residual that vanishes (the device law of section 2.2, in the branch's own
x and f), where the configuration θ may appear in it, and how a diagram labels
it.  The model (reading files), the JSON Schema, the laws and the drawings read
this table, so a new type is one entry here (and its residual).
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
               "a general affine law `lhs == rhs` in x(), f(), x(b), f(b), inputs and θ",
               equation_keys=("law",)),
)}
