"""The paper's four listings (appendix C) against its printed results (sections 4.1-4.3).

Expected values come from the memo's text (typed into ``helpers.listings.PAPER``)
or from hand derivations written out below, never from the library's output.
"""

import pytest
import sympy

from helpers.listings import LISTING_NAMES, assert_matrix_equal, paper_GS


def lookup_for(network):
    return lambda name: network.symbols[name]


@pytest.mark.parametrize("name", LISTING_NAMES)
def test_library_gives_the_papers_G_and_S(name, listing_network, listing_torques):
    network = listing_network(name)
    torques = listing_torques(name)
    G, S = paper_GS(name, lookup_for(network))
    assert torques.G.shape == (len(network.configuration), len(network.inputs))
    assert torques.S.shape == (len(network.configuration), 1)
    assert_matrix_equal(torques.G, G, f"{name} G")
    assert_matrix_equal(torques.S, S, f"{name} S")


@pytest.mark.parametrize("name", LISTING_NAMES)
def test_tau_is_G_u_plus_S(name, listing_network, listing_torques):
    network = listing_network(name)
    torques = listing_torques(name)
    G, S = paper_GS(name, lookup_for(network))
    u = sympy.Matrix(network.input_symbols)
    assert_matrix_equal(torques.tau, G * u + S, f"{name} tau")


@pytest.mark.parametrize("name", LISTING_NAMES)
def test_the_files_expect_block_is_the_papers(name, listing_network):
    network = listing_network(name)
    assert network.expect is not None and network.expect.G is not None
    assert network.expect.S is not None
    G, S = paper_GS(name, lookup_for(network))
    assert_matrix_equal(sympy.Matrix([list(r) for r in network.expect.G]), G, f"{name} expect.G")
    assert_matrix_equal(sympy.Matrix(list(network.expect.S)), S, f"{name} expect.S")


@pytest.mark.parametrize("name", LISTING_NAMES)
def test_expectation_check_agrees(name, listing_network, listing_torques):
    from fingerlike_cli.solver.expectations import compare_expectation

    assert compare_expectation(listing_network(name), listing_torques(name)) == []


def test_example2_gives_example1s_tau(listing_torques):
    """Section 4.1, last paragraph: coincident nodes (1), (2) give the same torque."""
    one, two = listing_torques("example1"), listing_torques("example2")
    assert_matrix_equal(two.tau, one.tau, "tau")
    assert_matrix_equal(two.G, one.G, "G")
    assert_matrix_equal(two.S, one.S, "S")


def test_example2_gives_example1s_actuator_branch_forces(listing_network, listing_torques):
    """'... yields the same solutions for actuator branch variables' (section 4.1).

    The forces of the actuator branches b2..b6 agree exactly; their displacements
    agree up to constants (example2.m's loop generator L1 - L2 + P1 - P2 shifts the
    lower muscle's length by L2 - L1), so their θ-derivatives agree.
    """
    one, two = listing_torques("example1"), listing_torques("example2")
    theta = listing_network("example1").symbols["theta"]
    for b in ("b2", "b3", "b4", "b5", "b6"):
        assert sympy.cancel(one.solution.f[b] - two.solution.f[b]) == 0, b
        assert sympy.cancel(sympy.diff(one.solution.x[b] - two.solution.x[b], theta)) == 0, b


def test_example1_incidence_matrix_is_the_printed_one(listing_network):
    """Section 4.1 prints A_a, rows (1)..(5) then (0), columns b1..b7."""
    from fingerlike_cli.solver.torques import network_tableau

    tableau = network_tableau(listing_network("example1"))
    printed = sympy.Matrix([
        [+1, 0, 0, +1, 0, 0, 0],
        [0, 0, 0, 0, 0, +1, +1],
        [0, +1, -1, 0, 0, 0, 0],
        [0, 0, +1, -1, 0, 0, 0],
        [0, 0, 0, 0, +1, -1, 0],
        [-1, -1, 0, 0, -1, 0, -1],
    ])
    assert list(tableau.layout.nodes) == ["n1", "n2", "n3", "n4", "n5"]
    assert tableau.layout.reference == "base"
    assert list(tableau.layout.branches) == [f"b{i}" for i in range(1, 8)]
    assert tableau.incidence_matrix(reduced=False) == printed
    assert tableau.incidence_matrix(reduced=True) == printed[:5, :]


@pytest.fixture(scope="module")
def ctx(listing_network, listing_torques):
    network = listing_network("example1")
    s = network.symbols
    theta, R1, R2, R2p, K, L1, L2, F1, F2 = (s[n] for n in (
        "theta", "R1", "R2", "R2p", "K", "L1", "L2", "F1", "F2"))
    P1 = R1 * theta + L1
    P2 = -(R2 + R2p * theta) * theta + L2
    return dict(solution=listing_torques("example1").solution, P1=P1, P2=P2, K=K,
                L1=L1, L2=L2, F1=F1, F2=F2)


class TestExample1Solution:
    """The solution printed in section 4.1, with its misprints corrected by derivation.

    Convention: incidence +1 where a branch enters a node, -1 where it leaves;
    x_b = e(head) - e(tail); f is tension.  Derivation:
      e1 = x1 = P1, e2 = x7 = P2 (the augmenting generators from base);
      x4 = L1 -> e4 = P1 - L1;  x6 = L2 -> e5 = P2 - L2;
      f2 = F1, KCL at (3): f2 - f3 = 0, at (4): f3 - f4 = 0 -> f3 = f4 = F1;
      spring: x3 = f3/K = F1/K -> e3 = e4 - F1/K = P1 - F1/K - L1;
      KCL at (1): f1 + f4 = 0 -> f1 = -F1;
      f5 = F2, KCL at (5): f5 - f6 = 0 -> f6 = F2, at (2): f6 + f7 = 0 -> f7 = -F2.
    The paper prints f with eight entries and f_a = (F1, F2); the signs derived
    here give tau = (DθP1 f1, DθP2 f7) = (-R1 F1, (R2 + 2R2'θ) F2), equation (7).
    """

    def test_node_displacements(self, ctx):
        P1, P2, F1, K, L1, L2 = (ctx[k] for k in ("P1", "P2", "F1", "K", "L1", "L2"))
        expected = {"n1": P1, "n2": P2, "n3": P1 - F1 / K - L1, "n4": P1 - L1, "n5": P2 - L2}
        e = ctx["solution"].e
        assert set(e) == set(expected)
        for node, value in expected.items():
            assert sympy.cancel(e[node] - value) == 0, node

    def test_branch_displacements(self, ctx):
        P1, P2, F1, K, L1, L2 = (ctx[k] for k in ("P1", "P2", "F1", "K", "L1", "L2"))
        expected = {"b1": P1, "b2": P1 - F1 / K - L1, "b3": F1 / K, "b4": L1,
                    "b5": P2 - L2, "b6": L2, "b7": P2}
        x = ctx["solution"].x
        assert set(x) == set(expected)
        for branch, value in expected.items():
            assert sympy.cancel(x[branch] - value) == 0, branch

    def test_branch_forces(self, ctx):
        F1, F2 = ctx["F1"], ctx["F2"]
        expected = {"b1": -F1, "b2": F1, "b3": F1, "b4": F1, "b5": F2, "b6": F2, "b7": -F2}
        f = ctx["solution"].f
        assert set(f) == set(expected)
        for branch, value in expected.items():
            assert sympy.cancel(f[branch] - value) == 0, branch


def test_example3_solution_by_hand(listing_network, listing_torques):
    """Section 4.2's network solved by hand (node equations at n1, n2), then compared.

    b4: e3 = θ.  b1, b2 enter n1 from n0; b3 (spring K1) n1 -> n3; b5, b6 leave n2
    to n0; b7 (spring K2) n3 -> n2.  x1 = e1, x5 = -e2.
    KCL n1: F1 + g12 x5 - K1 (θ - e1) = 0;  KCL n2: K2 (e2 - θ) - F2 - g21 x1 = 0.
    """
    network = listing_network("example3")
    s = network.symbols
    K1, K2, g12, g21, theta, F1, F2 = (s[n] for n in ("K1", "K2", "g12", "g21", "theta", "F1", "F2"))
    e1, e2 = sympy.symbols("e1 e2")
    sol = sympy.solve([F1 + g12 * (-e2) - K1 * (theta - e1),
                       K2 * (e2 - theta) - F2 - g21 * e1], [e1, e2], dict=True)[0]
    solution = listing_torques("example3").solution
    assert sympy.cancel(solution.e["n1"] - sol[e1]) == 0
    assert sympy.cancel(solution.e["n2"] - sol[e2]) == 0
    assert sympy.cancel(solution.e["n3"] - theta) == 0
    f3 = K1 * (theta - sol[e1])
    f7 = K2 * (sol[e2] - theta)
    expected_f = {"b1": F1, "b2": g12 * (-sol[e2]), "b3": f3, "b4": f7 - f3, "b5": F2,
                  "b6": g21 * sol[e1], "b7": f7}
    for b, v in expected_f.items():
        assert sympy.cancel(solution.f[b] - v) == 0, b
