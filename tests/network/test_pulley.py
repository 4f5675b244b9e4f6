"""The `pulley` branch type: a cable round an axle, equal tension, x₁ + x₂ fixed.

With it the memo's figure-10 hook, its one-branch self-loop, hook loops that are
not isolated and tendons that split through a floating pulley are ordinary,
directable networks (appendix A knows only the isolated loop).  Each case is
checked against the appendix-A transform where that applies, and against an
independent numeric solve of the same physics written out here.
"""

import textwrap

import numpy as np
import pytest
import sympy

from fingerlike_cli.errors import NetworkError
from fingerlike_cli.network.loader import load_text
from fingerlike_cli.network.model import build_network
from fingerlike_cli.solver.torques import actuator_torques, network_tableau

from helpers.networks import HOOK


def network_of(text, path="p.yaml"):
    return build_network(load_text(textwrap.dedent(text), path), path)


def plain(matrix):
    """``matrix`` with the network's symbols (which carry assumptions) as plain ones, by name."""
    return matrix.subs({s: sympy.Symbol(s.name) for s in matrix.free_symbols})


# the figure-10 loop of HOOK, as the physics has it: the cable b2 + b3 runs round a hook
# at h (the axle), both its ends tied at p on the mechanism, at the distance C(θ) = Rθ
HOOK_PULLEY = """
    fingerlike: 1
    name: hook_pulley
    configuration: [theta]
    inputs: [F]
    parameters: {R: {}, K2: {}, K3: {}}
    nodes:
      o: reference
      h: {actuator: [[b1], [P]]}        # the hook: the pulley's axle, pulled by b1
      q2: {actuator: [[P], [b2]]}       # the cable leaves the hook ...
      q3: {actuator: [[P], [b3]]}
      p: mechanical                      # ... and both its ends are tied at p
    branches:
      b1: {type: force, value: F, between: [o, h], cable: true}
      P: {type: pulley, between: [q2, q3], axle: h}
      b2: {type: spring, stiffness: K2, between: [q2, p]}
      b3: {type: spring, stiffness: K3, between: [q3, p]}
    geometry:
      attachments: {p: R*theta}
    """


def test_figure_10_in_pulley_form_equals_the_appendix_a_transform():
    cut = actuator_torques(network_of(HOOK))
    pulley = actuator_torques(network_of(HOOK_PULLEY))
    assert plain(pulley.G) == plain(cut.G) == sympy.Matrix([[-sympy.Symbol("R")]])
    assert pulley.S == cut.S
    s, sym = pulley.solution, network_of(HOOK_PULLEY).symbols
    # figure 10's relations: equal tension, the hook pulled by twice it, and the hook
    # constraint x1 + (x2 + x3)/2 = C(θ) through the springs' stretches
    assert sympy.simplify(s.f["P_1"] - s.f["P_2"]) == 0
    assert sympy.simplify(s.f["b2"] - s.f["b3"]) == 0
    assert sympy.simplify(s.f["b1"] - sym["F"]) == 0
    tension = s.f["b2"]
    assert sympy.simplify(2 * tension - sym["F"]) == 0
    assert sympy.simplify(s.x["b1"] + (s.x["b2"] + s.x["b3"]) / 2 - sym["R"] * sym["theta"]) == 0
    # and the same stretches as the cut loop
    hooked = cut.solution
    for b in ("b1", "b2", "b3"):
        assert sympy.simplify(s.x[b] - hooked.x[b]) == 0, b


def test_the_one_branch_hook_solves():
    text = """
        fingerlike: 1
        name: one_branch_hook
        configuration: [theta]
        inputs: [F]
        parameters: {R: {}}
        nodes:
          o: reference
          h: {actuator: [[b1], [P]]}
          p: mechanical
        branches:
          b1: {type: force, value: F, between: [o, h], cable: true}
          P: {type: pulley, between: [p, p], axle: h, length: 3}
        geometry:
          attachments: {p: R*theta}
        """
    network = network_of(text)
    result = actuator_torques(network)
    assert plain(result.G) == sympy.Matrix([[-sympy.Symbol("R")]])
    s = result.solution
    theta, R = network.symbols["theta"], network.symbols["R"]
    # the hook sits half the cable's length short of p: x1 + 3/2 = Rθ
    assert sympy.simplify(s.x["b1"] - (R * theta - sympy.Rational(3, 2))) == 0


def test_the_self_loop_without_a_pulley_is_refused_with_the_pulley_suggested():
    text = """
        fingerlike: 1
        name: self_loop
        configuration: [theta]
        inputs: [F]
        parameters: {R: {}}
        nodes:
          o: reference
          h: {actuator: [[b1], [b2, b3]]}
          p: mechanical
        branches:
          b1: {type: force, value: F, between: [o, h], cable: true}
          b2: {type: displacement, value: 0, between: [h, h]}
          b3: {type: displacement, value: 0, between: [h, p]}
        geometry:
          attachments: {p: R*theta}
        """
    with pytest.raises(NetworkError) as info:
        actuator_torques(network_of(text))
    assert any("as a `pulley` branch" in d.message for d in info.value.diagnostics)


def test_a_hook_loop_that_is_not_isolated_solves_in_pulley_form():
    # a second spring b4 beside b2 also holds the cable's first end: appendix A refuses
    # this loop (not isolated); with the pulley it is an ordinary network
    text = HOOK_PULLEY.replace("q2: {actuator: [[P], [b2]]}", "q2: {actuator: [[P], [b2, b4]]}") \
        .replace("    geometry:", "      b4: {type: spring, stiffness: K4, between: [q2, p]}\n    geometry:") \
        .replace("parameters: {R: {}, K2: {}, K3: {}}", "parameters: {R: {}, K2: {}, K3: {}, K4: {}}")
    network = network_of(text)
    result = actuator_torques(network)
    sym = network.symbols
    R, K2, K3, K4, F, theta = (sym[n] for n in ("R", "K2", "K3", "K4", "F", "theta"))
    # the numbers: positions e (o = 0), unknown tensions; the physics written out by hand
    values = {R: 0.02, K2: 300.0, K3: 500.0, K4: 200.0, F: 7.0, theta: 0.3}
    e_h, e_2, e_3, e_p = _hand_solution(values, R, K2, K3, K4, F, theta)
    s = result.solution
    numeric = {k: float(v.subs(values)) for k, v in s.e.items()}
    assert numeric["h"] == pytest.approx(e_h, rel=1e-12)
    assert numeric["q2"] == pytest.approx(e_2, rel=1e-12)
    assert numeric["q3"] == pytest.approx(e_3, rel=1e-12)
    # τ = −f(attach_p)·dC/dθ: the load the two springs put on p, times −R
    tau = float((result.G * sympy.Matrix([F]) + result.S)[0].subs(values))
    load_on_p = (K2 + K4) * (e_p - e_2) + K3 * (e_p - e_3)
    assert tau == pytest.approx(float((-R * load_on_p).subs(values)), rel=1e-12)


def _hand_solution(v, R, K2, K3, K4, F, theta):
    """Positions along the line of pull, from force balance and the pulley's cable."""
    # unknowns e_h, e_2, e_3 (e_p = Rθ); the pulley's sides run from q2, q3 to h (length 0):
    # (e_h − e_2) + (e_h − e_3) = 0; tension t in both sides;
    # at h: F = 2t; at q2: t = (K2 + K4)·(e_p − e_2); at q3: t = K3·(e_p − e_3)
    e_p = v[R] * v[theta]
    t = v[F] / 2
    e_3 = e_p - t / v[K3]
    e_2 = e_p - t / (v[K2] + v[K4])
    e_h = (e_2 + e_3) / 2
    return e_h, e_2, e_3, e_p


FLOATING = """
    fingerlike: 1
    name: floating
    configuration: [t1, t2]
    inputs: [F]
    parameters: PARAMETERS
    nodes:
      o: reference
      h: {actuator: [[M], [P]]}
      n1: mechanical
      n2: mechanical
    branches:
      M: {type: force, value: F, between: [o, h], cable: true}
      P: {type: pulley, between: [n1, n2], axle: h, length: LENGTH}
    geometry:
      GEOMETRY
    """


def floating(parameters, length, geometry):
    return FLOATING.replace("PARAMETERS", parameters).replace("LENGTH", length) \
        .replace("GEOMETRY", geometry)


def test_a_tendon_split_through_a_floating_pulley_divides_the_force():
    text = floating("{r1: {}, r2: {}}", "0", "routes: {to_n1: {path: [M, P_1], length: r1*t1}, "
                    "to_n2: {path: [M, P_2], length: r2*t2}}")
    result = actuator_torques(network_of(text))
    r1, r2 = sympy.symbols("r1 r2")
    # MuJoCo's divisor 2: ℓ = ℓ₀ + (ℓ₁ + ℓ₂)/2, τ = −F ∂ℓ/∂θ
    assert plain(result.G) == sympy.Matrix([[-r1 / 2], [-r2 / 2]])


def test_pulley_sides_follow_the_directions_the_tool_assigns():
    # reversing the first side's end in the incidence list flips it; the law follows
    text = HOOK_PULLEY.replace("q2: {actuator: [[P], [b2]]}", "q2: {actuator: [[b2], [P]]}") \
        .replace("b2: {type: spring, stiffness: K2, between: [q2, p]}",
                 "b2: {type: spring, stiffness: K2, between: [p, q2]}")
    network = network_of(text)
    tableau = network_tableau(network)
    result = actuator_torques(network)
    assert result.G == actuator_torques(network_of(HOOK_PULLEY)).G
    law = tableau.laws["P_1"]
    flipped = (tableau.tail["P_1"], tableau.head["P_1"]) != ("q2", "h")
    assert law.gamma["P_1"] == (-1 if flipped else 1) and law.gamma["P_2"] in (1, -1)


@pytest.mark.parametrize("change, message", [
    ("P: {type: pulley, between: [q2, q3], axle: q2}",
     "15:46: error: the pulley `P`: its `axle` `q2` is also an end of its cable; a cable's "
     "ends are not on the axle it runs round"),
    ("P: {type: pulley, between: [q2, q3]}",
     "15:6: error: branch `P` (pulley) is missing `axle`"),
    ("P: {type: pulley, between: [q2, q3], axle: nowhere}",
     "15:46: error: branch `P` is on undeclared node `nowhere`"),
    ("P: {type: pulley, between: [q2, q3], axle: h, length: theta}",
     "15:57: error: branch `P`: a pulley's cable `length` may not depend on the "
     "configuration: give the path's length to a route or attachment instead"),
    ("P_1: {type: spring, stiffness: K2, between: [q2, p]}\n  P: {type: pulley, between: [q2, q3], axle: h}",
     "the pulley `P` is written as branches `P_1` and `P_2`; the name `P_1` is taken"),
], ids=["axle-is-an-end", "no-axle", "unknown-axle", "length-of-theta", "name-taken"])
def test_bad_pulleys_are_located_errors(change, message):
    text = textwrap.dedent(HOOK_PULLEY).replace("P: {type: pulley, between: [q2, q3], axle: h}", change)
    with pytest.raises(NetworkError) as info:
        actuator_torques(network_of(text))
    assert any(message in d.format() for d in info.value.diagnostics), \
        [d.format() for d in info.value.diagnostics]


def test_the_pulley_is_one_entry_in_the_branch_table():
    from fingerlike_cli.network.branch_types import BRANCH_TYPES

    pulley = BRANCH_TYPES["pulley"]
    assert pulley.node_keys == ("axle",) and pulley.sides is not None
    sides = pulley.sides("P", ("a", "b"), {"axle": "h"}, {})
    assert [(name, ends) for name, ends, _ in sides] == [("P_1", ("a", "h")), ("P_2", ("b", "h"))]


def test_numeric_check_of_the_floating_pulley_against_virtual_work():
    """τ·δθ = F·δ(muscle length) for a rigid split: an independent check of G's sign."""
    text = floating("{a: {value: 0.01}, b: {value: 0.02}}", "0.1",
                    "attachments: {n1: 0.3 + a*sin(t1), n2: 0.35 + b*t2**2}")
    network = network_of(text)
    result = actuator_torques(network)
    t1, t2 = network.symbols["t1"], network.symbols["t2"]
    values = {network.symbols["a"]: 0.01, network.symbols["b"]: 0.02}
    rng = np.random.default_rng(5)
    for _ in range(5):
        q = {t1: rng.uniform(-1, 1), t2: rng.uniform(-1, 1)}

        def muscle(q1, q2):  # the axle sits midway, half the cable short: e_h = (e1 + e2 − L)/2
            e1 = 0.3 + 0.01 * np.sin(q1)
            e2 = 0.35 + 0.02 * q2 ** 2
            return (e1 + e2 - 0.1) / 2

        h = 1e-6
        grad = [(muscle(q[t1] + h, q[t2]) - muscle(q[t1] - h, q[t2])) / (2 * h),
                (muscle(q[t1], q[t2] + h) - muscle(q[t1], q[t2] - h)) / (2 * h)]
        G = result.G.subs({**values, **q})
        assert float(G[0]) == pytest.approx(-grad[0], abs=1e-9)
        assert float(G[1]) == pytest.approx(-grad[1], abs=1e-9)


@pytest.mark.parametrize("change, message", [
    ("P: {type: pulley, axle: h}",
     "the pulley `P` needs `between: [a, b]`, the two ends of its cable, and its `axle`"),
    ("P: {type: pulley, from: q2, to: q3, axle: h}",
     "the pulley `P` needs `between: [a, b]`, the two ends of its cable, not `from`/`to`: its "
     "sides are directed by the tool"),
], ids=["no-cable", "from-to"])
def test_a_pulley_without_its_cable_is_a_located_error(change, message):
    text = textwrap.dedent(HOOK_PULLEY).replace("P: {type: pulley, between: [q2, q3], axle: h}", change)
    with pytest.raises(NetworkError) as info:
        actuator_torques(network_of(text))
    formatted = [d.format() for d in info.value.diagnostics]
    assert any(f.startswith("p.yaml:15:") and message in f for f in formatted), formatted
