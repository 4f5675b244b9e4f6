"""Direction assignment and augmentation (section 3.2, appendix A) on small networks."""

import textwrap

import pytest
import sympy

from fingerlike_cli.errors import NetworkError
from fingerlike_cli.network.loader import load_text
from fingerlike_cli.network.model import build_network
from fingerlike_cli.solver.torques import actuator_torques, network_tableau
from helpers.networks import HOOK
from helpers.paths import BAD_FILES


def network_of(text, path="g.yaml"):
    return build_network(load_text(textwrap.dedent(text), path), path)


def test_figure_10_hook_constraint_and_tensions():
    network = network_of(HOOK)
    result = actuator_torques(network)
    s, F = result.solution, network.symbols["F"]
    R, theta = network.symbols["R"], network.symbols["theta"]
    # figure 10: f2 = f3, f2 + f3 = f1, x1 + (x2 + x3)/2 = C(theta)
    assert sympy.simplify(s.f["b2"] - s.f["b3"]) == 0
    assert sympy.simplify(s.f["b2"] + s.f["b3"] - s.f["b1"]) == 0
    assert sympy.simplify(s.f["b1"] - F) == 0
    assert sympy.simplify(s.x["b1"] + (s.x["b2"] + s.x["b3"]) / 2 - R * theta) == 0
    # the pulley carries 2 f2 = F at distance C(θ): τ = −C′(θ) F, as the muscle of example 1
    assert result.G == sympy.Matrix([[-R]])
    assert result.S == sympy.Matrix([0])
    report = network_tableau(network).graph
    assert report.hooks == (("b3", "h", ("b2", "b3")),)
    assert report.added == ("attach_hook_b3",)


def test_hook_loop_of_tendon_segments_halves_their_lengths():
    text = HOOK.replace("b2: {type: spring, stiffness: K2,", "b2: {type: displacement, value: 2,") \
               .replace("b3: {type: spring, stiffness: K3,", "b3: {type: displacement, value: 4,")
    network = network_of(text)
    s = actuator_torques(network).solution
    theta, R = network.symbols["theta"], network.symbols["R"]
    assert sympy.simplify(s.x["b1"] - (R * theta - 3)) == 0  # x1 = C − (2 + 4)/2


def _law_residual(law, solution, symbols):
    """Γ x + Λ f − Φ u − μ of one branch law, on the solution's (original) x and f."""
    return (sum(g * solution.x[b] for b, g in law.gamma.items())
            + sum(g * solution.f[b] for b, g in law.lam.items())
            - sum(g * symbols[u] for u, g in law.phi.items()) - law.mu)


@pytest.mark.parametrize("b2_is_spring", [True, False], ids=["two springs", "tendon and spring"])
def test_hook_loop_branches_obey_their_own_laws_in_the_original_variables(b2_is_spring):
    """Appendix A solves the cut loop in x′ = x/2, f′ = 2f; the solution it reports
    must satisfy each branch's law as written in the file (the figure 10 test only
    checks the topological relations, which a wrong rescaling of f keeps)."""
    text = HOOK if b2_is_spring else \
        HOOK.replace("b2: {type: spring, stiffness: K2,", "b2: {type: displacement, value: 2,")
    network = network_of(text)
    s = actuator_torques(network).solution
    sym = network.symbols
    K3, F, R, theta = sym["K3"], sym["F"], sym["R"], sym["theta"]
    for branch in network.branches:  # the laws of the file, before the cut
        assert sympy.simplify(_law_residual(branch.law, s, sym)) == 0, branch.name
    # the same, typed in from table 1: spring f = K x (rest length 0), muscle f = F
    assert sympy.simplify(s.f["b3"] - K3 * s.x["b3"]) == 0
    assert sympy.simplify(s.f["b1"] - F) == 0
    if b2_is_spring:
        assert sympy.simplify(s.f["b2"] - sym["K2"] * s.x["b2"]) == 0
        # figure 10 worked out: f2 = f3 = F/2, so x1 = C − (F/2K2 + F/2K3)/2
        expected_x1 = R * theta - (F / (2 * sym["K2"]) + F / (2 * K3)) / 2
    else:
        assert s.x["b2"] == 2
        expected_x1 = R * theta - (2 + F / (2 * K3)) / 2
    assert sympy.simplify(s.x["b1"] - expected_x1) == 0


def test_a_tendon_sling_through_the_mechanism_is_directable():
    # m -> a1 -> a2 -> m: the loop passes a mechanical node, which imposes nothing (G^m)
    network = network_of("""
        fingerlike: 1
        name: sling
        configuration: [theta]
        inputs: [F]
        parameters: {R: {}, K: {}}
        nodes:
          o: reference
          m: mechanical
          a1: {actuator: [[s1, u], [s12]]}
          a2: {actuator: [[s12], [s2]]}
        branches:
          u: {type: force, value: F, between: [o, a1], cable: true}
          s1: {type: displacement, value: 0, between: [m, a1]}
          s12: {type: spring, stiffness: K, between: [a1, a2]}
          s2: {type: displacement, value: 0, between: [a2, m]}
        geometry:
          attachments: {m: R*theta}
          loops: {s2: 0}
        """)
    tableau = network_tableau(network)
    assert tableau.graph.links == ("s2",)
    assert (tableau.tail["s12"], tableau.head["s12"]) in {("a1", "a2"), ("a2", "a1")}
    actuator_torques(network)  # well-posed


def test_an_odd_loop_that_is_not_isolated_is_reported_with_its_clash():
    text = HOOK.replace("p: {actuator: [[b2], [b3]]}", "p: {actuator: [[b2, b9], [b3]]}") \
               .replace("    geometry:", "      b9: {type: force, value: 0, between: [o, p]}\n    geometry:") \
               .replace("loops: {b3: R*theta}", "loops: {b3: R*theta, b9: 0}")
    with pytest.raises(NetworkError) as info:
        actuator_torques(network_of(text))
    (message,) = [d.format() for d in info.value.diagnostics]
    assert message == (
        "g.yaml:14:3: error: undirectable loop h -> p -> h (b2, b3): at `h` its two branches are on "
        "the same side of the incidence list, so its directions cannot agree all the way round; "
        "only an isolated loop (no branches at its nodes but its own, except at the hook node "
        "nearest the reference) can be transformed (appendix A). If the cable turns at `h` round "
        "a pulley or a hook, write that turn as a `pulley` branch (`between` the cable's two ends, "
        "`axle` the node it turns round): a pulley's two sides pull its axle the same way, so the "
        "loop is directable")


def test_fixed_branches_are_never_flipped():
    text = HOOK.replace("b1: {type: force, value: F, between: [o, h],", "b1: {type: force, value: F, from: h, to: o,")
    tableau = network_tableau(network_of(text))
    assert (tableau.tail["b1"], tableau.head["b1"]) == ("h", "o")


def test_a_floating_part_of_a_directed_file_suggests_its_hinge():

    from fingerlike_cli.errors import IllPosedError
    from fingerlike_cli.network.model import load_network

    path = BAD_FILES / "ill_posed_disconnected.yaml"
    with pytest.raises(IllPosedError) as info:
        actuator_torques(load_network(str(path)))
    (diagnostic,) = info.value.diagnostics
    assert diagnostic.notes == ("if this part hangs from the reference frame, join it there "
                                "with `hinge: [[base, n6]]`",)
