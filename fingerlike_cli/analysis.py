"""What G(θ), S(θ) and the solution say about a design (sections 3.4 and 4.4).

So far: reciprocity (section 3.4).  A network is reciprocal when a force applied
at one place moves another exactly as much as the same force applied there
moves the first: the node compliance ∂e_n/∂F_m is symmetric.  Springs and
independent sources are always reciprocal; controlled sources and laws can make
a network nonreciprocal (example 3 is reciprocal exactly when g₁₂ = g₂₁).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Asymmetry:
    """One pair of nodes where the compliance is not symmetric."""

    first: str
    second: str
    difference: object  # ∂e_first/∂F_second − ∂e_second/∂F_first, a SymPy expression


def reciprocity(network) -> list[Asymmetry]:
    """The node pairs whose compliance is asymmetric (empty: the network is reciprocal)."""
    import sympy

    from .solve import node_compliance, solve_tableau
    from .tableau import build_tableau

    solution = solve_tableau(build_tableau(network), injections=True)
    compliance = node_compliance(solution)
    nodes = solution.layout.nodes
    found = []
    for i, n in enumerate(nodes):
        for m in nodes[i + 1:]:
            difference = compliance[n, m] - compliance[m, n]
            if difference:
                expr = sympy.factor(solution.domain.coefficient_expression(difference))
                found.append(Asymmetry(n, m, expr))
    return found
