"""Large networks give the same results as small ones (issue 15's scaling work).

No test here times anything: the benchmarks (tests/benchmarks/bench_scale.py) do.
These check that the structure the solver uses to stay linear (one exact field per
group of independent parts, derivatives only by the θ a displacement has, the
reciprocity and Tellegen checks per part) leaves G, S and the diagnostics as they
were.
"""

import pytest
import sympy

from benchmarks.scale_networks import (FINGER, chain_document, fingers_within, hand_document,
                                       hand_network, load_finger, network_of, text_of)
from fingerlike_cli.check import tellegen_problems
from fingerlike_cli.network.model import MAX_BRANCHES, load_network
from fingerlike_cli.solver.solve import node_compliance, solve_tableau
from fingerlike_cli.solver.torques import actuator_torques, network_tableau


@pytest.fixture(scope="module")
def finger():
    return load_finger(FINGER)


@pytest.fixture(scope="module")
def one():
    network = load_network(str(FINGER))
    return network, actuator_torques(network)


def renamed(single, hand, k):
    return {single.symbols[n]: hand.symbols[f"{n}_{k}"]
            for n in single.symbols if f"{n}_{k}" in hand.symbols}


def test_a_hands_G_and_S_are_copies_of_one_fingers_entry_for_entry(finger, one):
    single, torques = one
    n = 3
    hand = hand_network(finger, n)
    result = actuator_torques(hand)
    rows, cols = torques.G.shape
    assert result.G.shape == (n * rows, n * cols)
    for k in range(1, n + 1):
        names = renamed(single, hand, k)
        block = result.G[(k - 1) * rows:k * rows, (k - 1) * cols:k * cols]
        assert block == torques.G.xreplace(names)  # the same expressions, not just equal
        assert result.S[(k - 1) * rows:k * rows, 0] == torques.S.xreplace(names)
    off = [(i, j) for (i, j), v in result.G.todok().items() if i // rows != j // cols]
    assert off == []


def test_each_finger_computes_in_a_field_of_its_own_as_small_as_one_fingers(finger, one):
    _, torques = one
    single_field = torques.solution.domain_of("f", "b1")
    hand = actuator_torques(hand_network(finger, 4)).solution
    fields = {id(hand.domain_of("f", f"b1_{k}")): hand.domain_of("f", f"b1_{k}")
              for k in range(1, 5)}
    assert len(fields) == 4
    for field in fields.values():
        assert len(field.coefficient_gens) == len(single_field.coefficient_gens)
        assert len(field.ring_gens) <= len(single_field.ring_gens)
    assert len(hand.determinants()) == 4


def test_fingers_sharing_a_joint_share_a_field_and_add_up(finger, one):
    """Two fingers on one θ (phi1 of both is `phi1`): one field, their torques add."""
    single, torques = one
    document = hand_document(finger, 2)
    text = text_of(document).replace("phi1_2", "phi1_1")
    text = text.replace("configuration:\n- phi1_1\n- phi2_1\n- phi3_1\n- phi1_1\n",
                        "configuration:\n- phi1_1\n- phi2_1\n- phi3_1\n")
    hand = network_of(text, "<shared>")
    assert len(hand.configuration) == 5
    result = actuator_torques(hand)
    solution = result.solution
    assert solution.domain_of("f", "b1_1") is solution.domain_of("f", "b1_2")
    first, second = renamed(single, hand, 1), renamed(single, hand, 2)
    second[single.symbols["phi1"]] = hand.symbols["phi1_1"]
    # row phi1: finger 1's inputs in columns 0-4, finger 2's in 5-9
    for j in range(5):
        assert sympy.cancel(result.G[0, j] - torques.G[0, j].xreplace(first)) == 0
        assert sympy.cancel(result.G[0, 5 + j] - torques.G[0, j].xreplace(second)) == 0
    expected = torques.S[0].xreplace(first) + torques.S[0].xreplace(second)
    assert sympy.cancel(result.S[0] - expected) == 0


def test_compliance_is_listed_within_parts_and_symmetric_without_controlled_laws(finger):
    hand = hand_network(finger, 2)
    solution = solve_tableau(network_tableau(hand), injections=True)
    compliance = node_compliance(solution)
    assert compliance, "the parts' nodes are listed"
    assert all(n.endswith(m[-2:]) for n, m in compliance)  # no pair across fingers
    # the shortcut of analysis.reciprocity (own-branch laws only: reciprocal) holds here
    assert all(compliance[n, m] == compliance[m, n] for n, m in compliance)


@pytest.mark.parametrize("path", ["networks/buchner.yaml", "networks/example1.yaml",
                                  "networks/example2.yaml", "networks/tendon_loop.yaml",
                                  "networks/planar_arm.yaml", "networks/hood_split.yaml"])
def test_networks_with_own_branch_laws_only_are_reciprocal_by_the_full_solve(path):
    """The theorem behind reciprocity's shortcut, on the bundled networks it applies to."""
    network = load_network(path)
    tableau = network_tableau(network)
    assert all(law.references <= {b} for b, law in tableau.laws.items())  # (example3's has not)
    compliance = node_compliance(solve_tableau(tableau, injections=True))
    assert all(compliance[n, m] == compliance[m, n] for n, m in compliance)


def test_tellegen_is_checked_per_part_and_catches_a_wrong_force(finger):
    torques = actuator_torques(hand_network(finger, 2))
    solution = torques.solution
    assert tellegen_problems(torques.network, solution) == []
    key = ("f", "b8_2")  # a hood spring of the second finger (its x is not zero)
    column, value = next(iter(solution.combinations[key].items()))
    solution.combinations[key] = {**solution.combinations[key], column: value + 1}
    (problem,) = tellegen_problems(torques.network, solution)
    assert problem.code == "tellegen"


def test_the_largest_generated_hand_is_within_the_loaders_limit(finger):
    n = fingers_within(finger, MAX_BRANCHES)
    assert len(hand_document(finger, n)["branches"]) <= MAX_BRANCHES
    assert len(hand_document(finger, n + 1)["branches"]) > MAX_BRANCHES


def test_a_chain_of_springs_passes_the_motors_force_to_the_joint():
    """Every branch of the chain carries F, so f_joint = -F at m and τ = (-r)(-F) = rF."""
    network = network_of(text_of(chain_document(30)), "<chain>")
    torques = actuator_torques(network)
    r = network.symbols["r"]
    assert torques.G == sympy.Matrix([[r]]) and torques.S == sympy.Matrix([[0]])


def test_eliminating_a_chain_is_linear_work(monkeypatch):
    """The pivot search looks at an entry again only when its row or column changed: the
    entries examined grow as the chain does (they grew as its square when every remaining
    row was scanned for every pivot: 4× for twice the springs)."""
    from fingerlike_cli.solver import solve

    examined = []
    original = solve.RationalField.is_constant

    def counted(value):
        examined[-1] += 1
        return original(value)

    monkeypatch.setattr(solve.RationalField, "is_constant", staticmethod(counted))
    for n in (50, 100, 200):
        network = network_of(text_of(chain_document(n)), "<chain>")
        examined.append(0)
        actuator_torques(network)
    assert examined[1] / examined[0] < 2.3 and examined[2] / examined[1] < 2.3, examined
