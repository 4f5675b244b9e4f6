"""The tableau solution (Lemma 1), Tellegen's theorem and Theorem 2, checked independently.

* structural identities on the symbolic solution (A f = 0);
* KVL x = Aᵀ e and Tellegen's xᵀ f = 0 against an independent numeric solve (the
  solver builds x as Aᵀ e, so checking its own x against its own e proves nothing);
* a numeric solve of the library's dense T and of a tableau assembled here from
  the raw YAML (``IndependentTableau``), both with numpy, against the symbolic
  solution evaluated at random values;
* τ = (D_θ P_a)ᵀ f_a from the numeric forces and independently differentiated
  path lengths (exact derivative and central finite differences) against G u + S;
* Lemma 1's decomposition and the Mathematica-equivalent functions.
"""

import functools
import tempfile
from pathlib import Path

import numpy as np
import pytest
import sympy
import yaml

from helpers.listings import (LISTING_NAMES, IndependentTableau, assert_matrix_equal,
                              listing_path, merge_at_reference, renamed_copy)

N_SAMPLES = 4


def _vector(mapping, names):
    return sympy.Matrix([mapping[n] for n in names])


def _text_variant(base, replacements):
    def make():
        text = listing_path(base).read_text().split("\nexpect:")[0] + "\n"
        for old, new in replacements:
            assert old in text, old
            text = text.replace(old, new)
        return text
    return make


def _coupled_parts():
    """Two copies of example1 at one reference, the second's muscle driven by the first's
    spring stretch and the first's lower tendon force: a law refers across the parts."""
    raw = yaml.safe_load(listing_path("example1").read_text())
    raw.pop("expect")
    second, _ = renamed_copy(raw, "_2", keep=("base",))
    merged = merge_at_reference(raw, second, "coupled")
    merged["parameters"]["g"] = {}
    merged["parameters"]["h"] = {}
    merged["branches"]["b2_2"]["value"] = "F1_2 + g*x(b3) + h*f(b6)"
    return yaml.safe_dump(merged, sort_keys=False)


# Networks beyond the listings, for the numeric cross-checks: non-rational path
# lengths and gains (opaque atoms in the exact solver), θ-dependent gains, laws that
# refer to forces, and a law referring across otherwise independent parts.
VARIANTS = {
    "example3_opaque": _text_variant("example3", [
        ("value: theta,", "value: sin(theta) + theta**2,"), ("stiffness: K1,", "stiffness: sqrt(K1),"),
        ("g12*x(b5)", "g12*exp(theta)*x(b5)")]),
    "example3_force_reference": _text_variant("example3", [("g21*x(b1)", "g21*f(b3) + x(b1)")]),
    "example1_trig": _text_variant("example1", [
        ("P1: R1*theta + L1", "P1: sqrt(R1**2 + L1**2 - 2*R1*L1*cos(theta))"),
        ("stiffness: K,", "stiffness: K/(1 + K**2), rest_length: L2,"),
        ("b4: {type: displacement, value: L1,", "b4: {type: law, law: '2*x() - L1 == x()',")]),
    "buchner_trig": _text_variant("buchner", [
        ("P4: R41*phi1 - R42*phi2", "P4: R41*cos(phi1) - R42*phi2*phi3"),
        ("stiffness: Ka,", "stiffness: Ka*Kb + 1,")]),
    "coupled_parts": _coupled_parts,
}


_VARIANT_DIR = tempfile.TemporaryDirectory(prefix="fingerlike-test-")  # removed at exit


@functools.cache
def _build_case(name, listing_network, listing_torques):
    from fingerlike_cli.network.model import load_network
    from fingerlike_cli.solver.torques import actuator_torques, network_tableau

    if name in VARIANTS:
        path = Path(_VARIANT_DIR.name) / f"{name}.yaml"
        path.write_text(VARIANTS[name]())
        network = load_network(str(path))
        torques = actuator_torques(network)
    else:
        path = listing_path(name)
        network, torques = listing_network(name), listing_torques(name)
    return dict(name=name, network=network, torques=torques, solution=torques.solution,
                tableau=network_tableau(network), independent=IndependentTableau(path))


ALL_CASES = list(LISTING_NAMES) + list(VARIANTS)


@pytest.fixture(scope="module", params=ALL_CASES)
def case(request, listing_network, listing_torques):
    """A listing or one of the variants."""
    return _build_case(request.param, listing_network, listing_torques)


@pytest.fixture(scope="module", params=LISTING_NAMES)
def listing(request, listing_network, listing_torques):
    """One of the paper's four listings."""
    return _build_case(request.param, listing_network, listing_torques)


# -- structure --------------------------------------------------------------------

def test_kcl_holds_on_the_solution(case):
    tableau, solution = case["tableau"], case["solution"]
    f = _vector(solution.f, tableau.layout.branches)
    A_a = tableau.incidence_matrix(reduced=False)
    assert A_a.shape == (len(tableau.layout.nodes) + 1, len(tableau.layout.branches))
    assert (A_a * f).applyfunc(sympy.cancel) == sympy.zeros(A_a.rows, 1)


def test_incidence_matrix_matches_an_independent_one(case):
    """+1 where a branch enters (``to``), -1 where it leaves (``from``), reference last."""
    tableau, independent = case["tableau"], case["independent"]
    assert list(tableau.layout.nodes) == independent.nodes
    assert list(tableau.layout.branches) == independent.branches
    assert tableau.incidence_matrix(reduced=False) == independent.incidence()


def test_every_column_enters_once_and_leaves_once(case):
    A_a = case["tableau"].incidence_matrix(reduced=False)
    for j in range(A_a.cols):
        column = list(A_a[:, j])
        assert sorted(column)[0] == -1 and sorted(column)[-1] == 1
        assert sum(abs(v) for v in column) == 2


def test_device_laws_hold_on_the_solution(case):
    """Γ x + Λ f = Φ u + μ with the library's matrices, and each branch's own law by type."""
    tableau, solution, network = case["tableau"], case["solution"], case["network"]
    gamma, lam, phi, mu = tableau.law_matrices()
    x = _vector(solution.x, tableau.layout.branches)
    f = _vector(solution.f, tableau.layout.branches)
    u = sympy.Matrix(network.input_symbols)
    residual = gamma * x + lam * f - phi * u - mu
    assert residual.applyfunc(sympy.cancel) == sympy.zeros(residual.rows, 1)
    independent = case["independent"]
    subs = {}
    for b in independent.branches:
        subs[independent.xs[b]] = solution.x[b]
        subs[independent.fs[b]] = solution.f[b]
    for b, r in independent.residuals.items():
        assert sympy.cancel(r.xreplace(subs)) == 0, b


# -- numeric, independent ------------------------------------------------------

def _random_values(rng, independent):
    """Values in [0.5, 2] for every symbol; redrawn while the tableau is ill-conditioned."""
    for _ in range(50):
        values = {s: float(rng.uniform(0.5, 2.0)) for s in independent.all_symbols}
        T, _ = independent.numeric_system(values)
        if np.linalg.cond(T) < 1e4:
            return values
    raise AssertionError("no well-conditioned sample found")


def _evaluator(exprs, symbols):
    """A float evaluator of a list of expressions (lambdify; each call takes a values dict)."""
    f = sympy.lambdify(list(symbols), list(exprs), modules="numpy")
    return lambda values: np.array(f(*[values[s] for s in symbols]), dtype=float).ravel()


@pytest.fixture(scope="module")
def samples(case):
    rng = np.random.default_rng([20240917, ALL_CASES.index(case["name"])])
    return [_random_values(rng, case["independent"]) for _ in range(N_SAMPLES)]


@pytest.fixture(scope="module")
def symbolic_values(case):
    """The symbolic e, x, f (library order) as one float evaluator."""
    layout, solution = case["tableau"].layout, case["solution"]
    exprs = [solution.e[n] for n in layout.nodes] + [solution.x[b] for b in layout.branches] + \
            [solution.f[b] for b in layout.branches]
    return _evaluator(exprs, case["independent"].all_symbols)


def test_numeric_solve_of_the_librarys_T_matches_the_symbolic_solution(case, samples,
                                                                       symbolic_values):
    tableau, independent = case["tableau"], case["independent"]
    layout = tableau.layout
    T_sym, rhs_sym = tableau.matrix(), tableau.rhs()
    assert T_sym.shape == (layout.size, layout.size)
    assert rhs_sym.shape == (layout.size, 1)
    free = set().union(*(e.free_symbols for e in list(T_sym) + list(rhs_sym)))
    assert free <= set(independent.all_symbols)
    T_of = sympy.lambdify(independent.all_symbols, T_sym, modules="numpy")
    rhs_of = sympy.lambdify(independent.all_symbols, rhs_sym, modules="numpy")
    for values in samples:
        args = [values[s] for s in independent.all_symbols]
        T = np.array(T_of(*args), dtype=float)
        rhs = np.array(rhs_of(*args), dtype=float).ravel()
        w = np.linalg.solve(T, rhs)
        # the unknowns in the layout's order: e (nodes), x (branches), f (branches)
        order = [layout.e_column(n) for n in layout.nodes] + \
                [layout.x_column(b) for b in layout.branches] + \
                [layout.f_column(b) for b in layout.branches]
        np.testing.assert_allclose(w[order], symbolic_values(values), rtol=1e-9, atol=1e-12)


def test_independent_tableau_matches_the_symbolic_solution(case, samples, symbolic_values):
    independent, layout = case["independent"], case["tableau"].layout
    for values in samples:
        e, x, f, _ = independent.solve_numeric(values)
        numeric = [e[n] for n in layout.nodes] + [x[b] for b in layout.branches] + \
                  [f[b] for b in layout.branches]
        np.testing.assert_allclose(numeric, symbolic_values(values), rtol=1e-9, atol=1e-12)


def _library_at(case, symbolic_values, values):
    """The solver's e, x, f at ``values``, as name -> float dicts."""
    layout = case["tableau"].layout
    w = iter(symbolic_values(values))
    e = {n: next(w) for n in layout.nodes}
    x = {b: next(w) for b in layout.branches}
    f = {b: next(w) for b in layout.branches}
    return e, x, f


def _assert_same(got, expected, what):
    names = list(expected)
    np.testing.assert_allclose([got[n] for n in names], [expected[n] for n in names],
                               rtol=1e-9, atol=1e-12, err_msg=f"{what} ({', '.join(names)})")


def test_kvl_holds_on_the_solution(case, samples, symbolic_values):
    """x = Aᵀ e with A and e of the tableau assembled here (``IndependentTableau``).

    The solver builds x as Aᵀe from its own e, so its x is only checked by comparing
    e and x with an independent numeric solve of equation (5) (KCL, KVL and the
    device laws as one dense system).
    """
    independent = case["independent"]
    A = np.array(independent.incidence(with_reference=False), dtype=float)
    for values in samples:
        e_ind, x_ind, f_ind, _ = independent.solve_numeric(values)
        e, x, f = _library_at(case, symbolic_values, values)
        _assert_same(e, e_ind, "e")
        _assert_same(x, x_ind, "x")
        kvl = A.T @ np.array([e_ind[n] for n in independent.nodes])
        _assert_same(x, dict(zip(independent.branches, kvl)), "x = Aᵀe")


def test_tellegen_power_is_conserved(case, samples, symbolic_values):
    """Theorem 1: xᵀ f = 0, on an independent numeric solve and on the solver's x and f."""
    independent = case["independent"]
    for values in samples:
        _, x_ind, f_ind, _ = independent.solve_numeric(values)
        _, x, f = _library_at(case, symbolic_values, values)
        for xs, fs, who in ((x_ind, f_ind, "independent"), (x, f, "solver")):
            terms = np.array([xs[b] * fs[b] for b in independent.branches])
            assert abs(terms.sum()) <= 1e-9 * np.abs(terms).sum(), (who, terms.sum())
        _assert_same(x, x_ind, "x")
        _assert_same(f, f_ind, "f")


def test_theorem2_torque_from_numeric_forces_and_path_length_derivatives(case, samples):
    """τ_i = Σ_a ∂P_a/∂θ_i f_a (virtual work), with f_a from the independent numeric solve."""
    torques, independent = case["torques"], case["independent"]
    theta, symbols = independent.configuration, independent.all_symbols
    u = sympy.Matrix(independent.inputs)
    tau_library = _evaluator(list(torques.G * u + torques.S), symbols)
    branches = independent.torque_branches
    P_of = _evaluator([independent.values[a] for a in branches], symbols)
    dP_of = _evaluator([sympy.diff(independent.values[a], t) for a in branches for t in theta],
                       symbols)
    h = 1e-6
    for values in samples:
        _, _, f, _ = independent.solve_numeric(values)
        f_a = np.array([f[a] for a in branches])
        jacobian = dP_of(values).reshape(len(branches), len(theta))
        fd = np.column_stack([(P_of({**values, t: values[t] + h}) - P_of({**values, t: values[t] - h}))
                              / (2 * h) for t in theta])
        expected = tau_library(values)
        np.testing.assert_allclose(jacobian.T @ f_a, expected, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(fd.T @ f_a, expected, rtol=1e-6, atol=1e-8)


def test_torque_branch_displacements_are_the_files_path_lengths(case):
    from fingerlike_cli.solver.torques import fingerlike_extensions

    solution, independent = case["solution"], case["independent"]
    branches = independent.torque_branches
    for b, x in zip(branches, fingerlike_extensions(solution, branches)):
        assert sympy.cancel(x - independent.values[b]) == 0, b
        assert sympy.cancel(case["tableau"].torque_displacement(b) - independent.values[b]) == 0


# -- Lemma 1 and the Mathematica-equivalent functions --------------------------------

def test_lemma1_decomposition(listing):
    """f = P_f + Q_f u, e = P_e + Q_e u, with P, Q free of u."""
    tableau, solution, network = listing["tableau"], listing["solution"], listing["network"]
    u = sympy.Matrix(network.input_symbols)
    e = _vector(solution.e, tableau.layout.nodes)
    f = _vector(solution.f, tableau.layout.branches)
    assert solution.P_e.shape == (len(tableau.layout.nodes), 1)
    assert solution.Q_e.shape == (len(tableau.layout.nodes), len(u))
    assert solution.P_f.shape == (len(tableau.layout.branches), 1)
    assert solution.Q_f.shape == (len(tableau.layout.branches), len(u))
    assert_matrix_equal(solution.P_e + solution.Q_e * u, e, "e")
    assert_matrix_equal(solution.P_f + solution.Q_f * u, f, "f")
    for M in (solution.P_e, solution.Q_e, solution.P_f, solution.Q_f):
        assert not (set().union(*(m.free_symbols for m in M)) & set(u))
    # P is the solution at u = 0, Q its Jacobian in u
    zero = {s: sympy.S.Zero for s in u}
    assert_matrix_equal(solution.P_f, f.xreplace(zero), "P_f")
    assert_matrix_equal(solution.Q_f, f.jacobian(u), "Q_f")
    assert_matrix_equal(solution.P_e, e.xreplace(zero), "P_e")
    assert_matrix_equal(solution.Q_e, e.jacobian(u), "Q_e")


def test_theorem2_from_lemma1_parts(listing):
    """S = (D_θ P_a)ᵀ P_f|_a and G = (D_θ P_a)ᵀ Q_f|_a."""
    tableau, solution, torques = listing["tableau"], listing["solution"], listing["torques"]
    independent = listing["independent"]
    rows = [tableau.layout.branch_index(a) for a in independent.torque_branches]
    Pa = sympy.Matrix([independent.values[a] for a in independent.torque_branches])
    J = Pa.jacobian(independent.configuration)
    P_fa = sympy.Matrix([solution.P_f[r, 0] for r in rows])
    Q_fa = solution.Q_f.extract(rows, list(range(solution.Q_f.cols)))
    assert_matrix_equal(J.T * Q_fa, torques.G, "G")
    assert_matrix_equal(J.T * P_fa, torques.S, "S")


def test_mathematica_equivalents_give_G_and_S(listing):
    from fingerlike_cli.solver.torques import fingerlike_matrices, fingerlike_torques

    network, solution, torques = listing["network"], listing["solution"], listing["torques"]
    tau = fingerlike_torques(solution, network.torque_branches, network.configuration_symbols)
    assert len(tau) == len(network.configuration)
    G, S = fingerlike_matrices(tau, network.input_symbols)
    assert_matrix_equal(G, torques.G, "G")
    assert_matrix_equal(S, torques.S, "S")
    assert_matrix_equal(sympy.Matrix(tau), torques.tau, "tau")


def test_fingerlike_matrices_splits_an_affine_tau():
    from fingerlike_cli.solver.torques import fingerlike_matrices

    a, b, t, u1, u2 = sympy.symbols("a b t u1 u2")
    G, S = fingerlike_matrices([a * u1 + t * (u2 + 1), b * u2 - t ** 2], [u1, u2])
    assert G == sympy.Matrix([[a, t], [0, b]])
    assert S == sympy.Matrix([t, -t ** 2])
