"""What G(θ), S(θ) and the solution say about a design (sections 3.4 and 4.4).

Reciprocity (section 3.4): a network is reciprocal when a force applied
at one place moves another exactly as much as the same force applied there
moves the first: the node compliance ∂e_n/∂F_m is symmetric.  Springs and
independent sources are always reciprocal; controlled sources and laws can make
a network nonreciprocal (example 3 is reciprocal exactly when g₁₂ = g₂₁).

Force distribution and tendon controllability (section 4.4), at one configuration:
the minimum-norm inputs u⁺ = G⁺(τ − S) (equation 8), the smallest inputs that keep
every cable taut (a convex QP), and whether some u in ker G pulls every cable
taut (a linear program), with its certificate or the reason there is none.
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


# -- force distribution and tendon controllability (section 4.4) -----------------

@dataclass(frozen=True)
class NumericNetwork:
    """G, S and the cable tensions f_c = P_c + Q_c u as numbers at one configuration."""

    G: object  # numpy array (n_theta, n_inputs)
    S: object  # numpy array (n_theta,)
    cables: tuple  # names of the cable branches (`cable: true`)
    P_c: object  # numpy array (n_cables,)
    Q_c: object  # numpy array (n_cables, n_inputs)


def numeric_network(torques, values: dict) -> NumericNetwork:
    """Evaluate G, S and the cable tensions at ``values`` (name -> number; file values fill in)."""
    import numpy
    import sympy

    from .numeric import evaluate

    network, solution = torques.network, torques.solution
    cables = tuple(b.name for b in network.branches if b.cable)
    n_inputs = len(network.inputs)
    P_rows, Q_rows = [], []
    for name in cables:
        P, Q = solution.affine("f", name)
        P_rows.append(solution.domain.expression(P))
        Q_rows.append([solution.domain.expression(Q[j]) if j in Q else sympy.S.Zero
                       for j in range(n_inputs)])
    P_c = evaluate(sympy.Matrix(len(cables), 1, P_rows), network, values) if cables else []
    Q_c = evaluate(sympy.Matrix(len(cables), n_inputs, [q for row in Q_rows for q in row]),
                   network, values) if cables else []
    return NumericNetwork(
        G=numpy.array(evaluate(torques.G, network, values), dtype=float).reshape(
            torques.G.rows, torques.G.cols),
        S=numpy.array(evaluate(torques.S, network, values), dtype=float).reshape(-1),
        cables=cables,
        P_c=numpy.array(P_c, dtype=float).reshape(-1),
        Q_c=numpy.array(Q_c, dtype=float).reshape(len(cables), n_inputs))


@dataclass(frozen=True)
class Controllability:
    """Is there u in ker G with every cable tension strictly positive (section 4.4)?"""

    controllable: bool
    certificate: object  # u in ker G with Q_c u ≥ 1 (a list), or None
    reason: str | None


def controllability(numeric: NumericNetwork, tolerance: float = 1e-9) -> Controllability:
    """Section 4.4: u ∈ ker G with Q_c u > 0 lets any torque be made with taut cables.

    Solved as a linear program (HiGHS through scipy): find u with G u = 0 and
    Q_c u ≥ 1 (the scale is free, so > 0 and ≥ 1 are the same question).
    """
    import numpy
    from scipy.optimize import linprog

    G, Q = numeric.G, numeric.Q_c
    n_theta, n_inputs = G.shape
    if n_inputs < n_theta:
        return Controllability(False, None, f"more degrees of freedom ({n_theta}) than "
                               f"actuators ({n_inputs})")
    idle = [i for i in range(n_theta) if numpy.all(numpy.abs(G[i]) <= tolerance)]
    if idle:
        return Controllability(False, None, f"no tendon crosses joint {idle[0] + 1} "
                               "(its row of G is zero)")
    if numpy.linalg.matrix_rank(G, tol=tolerance) < n_theta:
        return Controllability(False, None, "G does not have full row rank: some torques "
                               "cannot be produced at all")
    if not len(numeric.cables):
        return Controllability(True, [0.0] * n_inputs, None)
    result = linprog(numpy.zeros(n_inputs), A_ub=-Q, b_ub=-numpy.ones(len(Q)), A_eq=G,
                     b_eq=numpy.zeros(n_theta), bounds=[(None, None)] * n_inputs,
                     method="highs")
    if result.status != 0:
        return Controllability(False, None, "no input in ker G pulls every cable taut: the "
                               "tendons' sign pattern cannot be balanced")
    return Controllability(True, [float(v) for v in result.x], None)


@dataclass(frozen=True)
class ForceDistribution:
    """Inputs that produce a torque τ at one configuration (equation 8 and its constrained form)."""

    min_norm: list  # u⁺ = G⁺(τ − S)
    nonnegative: list | None  # smallest ‖u‖ with G u = τ − S and every cable tension ≥ 0
    cable_tensions: dict  # cable -> tension at `nonnegative` (at `min_norm` when infeasible)
    controllable: Controllability


def force_distribution(numeric: NumericNetwork, torque, bounds=None,
                       tolerance: float = 1e-7) -> ForceDistribution:
    """The minimum-norm inputs and the smallest inputs keeping every cable taut.

    The second is the convex QP  min ½‖u‖²  s.t.  G u = τ − S,  P_c + Q_c u ≥ 0,
    optional bounds on each u.  Feasibility is decided first by a linear program
    (HiGHS), whose point also starts SLSQP on the QP; the QP's answer is checked
    against every constraint, so an infeasible problem is reported as such
    (``nonnegative`` None), never as a NaN.
    """
    import numpy
    from scipy.optimize import linprog, minimize

    G, S, P, Q = numeric.G, numeric.S, numeric.P_c, numeric.Q_c
    target = numpy.asarray(torque, dtype=float) - S
    n_inputs = G.shape[1]
    min_norm = numpy.linalg.pinv(G) @ target
    box = bounds or [(None, None)] * n_inputs
    feasible = linprog(numpy.zeros(n_inputs), A_ub=-Q if len(Q) else None,
                       b_ub=P if len(Q) else None, A_eq=G, b_eq=target, bounds=box,
                       method="highs")
    nonnegative = None
    if feasible.status == 0:
        constraints = [{"type": "eq", "fun": lambda u: G @ u - target, "jac": lambda u: G}]
        if len(Q):
            constraints.append({"type": "ineq", "fun": lambda u: P + Q @ u, "jac": lambda u: Q})
        result = minimize(lambda u: 0.5 * u @ u, feasible.x, jac=lambda u: u,
                          constraints=constraints, bounds=box if bounds else None,
                          method="SLSQP", options={"maxiter": 500, "ftol": 1e-12})
        u = result.x if result.success else feasible.x
        scale = 1 + numpy.abs(target).max(initial=0)
        if numpy.abs(G @ u - target).max(initial=0) <= tolerance * scale and \
                (not len(Q) or (P + Q @ u).min() >= -tolerance * scale):
            nonnegative = [float(v) for v in _snapped(u)]
    chosen = numpy.array(nonnegative if nonnegative is not None else min_norm)
    tensions = {name: float(t) for name, t in zip(numeric.cables, _snapped(P + Q @ chosen))} \
        if len(Q) else {}
    return ForceDistribution([float(v) for v in min_norm], nonnegative, tensions,
                             controllability(numeric))


def _snapped(values, relative: float = 1e-9):
    """Round-off (a tension of -6e-17 N) shown as the exact zero it stands for."""
    import numpy

    values = numpy.asarray(values, dtype=float)
    scale = max(1.0, float(numpy.abs(values).max(initial=0)))
    return numpy.where(numpy.abs(values) < relative * scale, 0.0, values) + 0.0
