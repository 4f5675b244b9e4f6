"""Model building: laws, definitions, hinges, incidence lists, where θ may appear."""

import textwrap

import pytest
import sympy

from fingerlike_cli.errors import NetworkError
from fingerlike_cli.network.loader import load_text
from fingerlike_cli.network.model import build_network
from fingerlike_cli.solver.torques import actuator_torques
from fingerlike_cli.core.resources import bundled_directory

LISTINGS = bundled_directory("networks") / "listings"


def network_of(text, path="m.yaml"):
    return build_network(load_text(textwrap.dedent(text), path), path)


def errors_of(text):
    with pytest.raises(NetworkError) as info:
        network_of(text)
    return [d.format() for d in info.value.diagnostics]


def listing(name):
    return (LISTINGS / f"{name}.yaml").read_text()


def same_torques(a, b):
    ta, tb = actuator_torques(a), actuator_torques(b)
    return all(sympy.cancel(x - y) == 0 for x, y in zip(list(ta.G) + list(ta.S), list(tb.G) + list(tb.S)))


def test_controlled_sources_written_as_laws_solve_the_same():
    original = listing("example3")
    as_laws = original.replace("b2: {type: force, value: g12*x(b5),",
                               'b2: {type: law, law: "f() == g12*x(b5)",') \
                      .replace("b3: {type: spring, stiffness: K1,", 'b3: {type: law, law: "f() - K1*x() == 0",') \
                      .replace("b4: {type: displacement, value: theta,", 'b4: {type: law, law: "x() == theta",')
    assert as_laws.count("type: law") == 3
    assert same_torques(network_of(original), network_of(as_laws))


def test_spring_rest_length_does_not_change_the_torque():
    base = listing("example1")
    with_rest = base.replace("b3: {type: spring, stiffness: K,", "b3: {type: spring, stiffness: K, rest_length: 0.02,")
    assert same_torques(network_of(base), network_of(with_rest))


def test_definitions_may_use_later_definitions_and_values_are_exact():
    net = network_of("""
        fingerlike: 1
        name: d
        configuration: [theta]
        inputs: [F]
        parameters:
          R: 0.01
          deg: {value: pi/180}
        definitions:
          P: Q + 1
          Q: R*theta*deg
        nodes: {o: reference, m: mechanical, a: actuator}
        branches:
          g: {type: force, value: F, from: o, to: a}
          c: {type: displacement, value: 0, from: a, to: m}
          p: {type: displacement, value: P, from: o, to: m}
        torque_branches: [p]
        """)
    R, theta = net.symbols["R"], net.symbols["theta"]
    assert net.definitions["P"] == R * theta * net.symbols["deg"] + 1
    assert net.parameter_values == {"R": sympy.Rational(1, 100), "deg": sympy.pi / 180}
    assert actuator_torques(net).G[0, 0] == -R * net.symbols["deg"]


def test_hinge_joins_muscle_origins_onto_the_reference():
    text = listing("example1").replace("  base: reference", "  base: reference\n  origin2: mechanical") \
        .replace("b5: {type: force, value: F2, from: base,", "b5: {type: force, value: F2, from: origin2,")
    text += "hinge: [[base, origin2]]\n"
    hinged = network_of(text)
    assert [n.name for n in hinged.nodes if n.name == "origin2"] == []
    assert hinged.branch("b5").tail == "base"
    assert same_torques(hinged, network_of(listing("example1")))


def test_incidence_lists_are_checked_against_directions():
    good = listing("example1").replace("  n3: actuator", "  n3: {actuator: [[b2], [b3]]}")
    network_of(good)
    bad = listing("example1").replace("  n3: actuator", "  n3: {actuator: [[b2, b3], []]}")
    (message,) = errors_of(bad)
    assert message.endswith("error: directions contradict the incidence list of `n3`: `b2` enters "
                            "it and `b3` leaves it, but `b3` is on the same side as `b2`")


def test_incidence_list_must_partition_the_branches_at_its_node():
    bad = listing("example1").replace("  n3: actuator", "  n3: {actuator: [[b2], [b4]]}")
    messages = errors_of(bad)
    assert any("branch `b4` in the incidence list of `n3` is not incident on `n3`" in m for m in messages)
    assert any("the incidence list of `n3` is missing branch `b3`" in m for m in messages)


@pytest.mark.parametrize("old, new, expected", [
    ("b3: {type: spring, stiffness: K,", "b3: {type: spring, stiffness: K, rest_length: theta,",
     "a spring's `rest_length` may not depend on the configuration"),
    ("b4: {type: displacement, value: L1,", "b4: {type: displacement, value: theta*x(b3),",
     "a controlled displacement generator may not depend on the configuration"),
    ("b4: {type: displacement, value: L1,", "b4: {type: displacement, value: L1*theta,",
     "branch `b4` depends on the configuration but is not in `torque_branches`"),
    ("torque_branches: [b1, b7]", "torque_branches: [b1, b7, b3]",
     "torque branch `b3` must be an independent displacement generator"),
    ("configuration: [theta]", "configuration: [theta, x]", "`x` is reserved and cannot name a configuration variable"),
    ("inputs: [F1, F2]", "inputs: [F1, F2, K]", "`K` is already declared as an input"),
])
def test_rules_of_the_design(old, new, expected):
    text = listing("example1")
    assert old in text
    messages = errors_of(text.replace(old, new))
    assert any(expected in m for m in messages), messages


def test_geometry_is_not_part_of_a_directed_file():
    messages = errors_of(listing("example1") + "geometry: {attachments: {n1: P1}}\n")
    assert any("`geometry` belongs to the undirected form" in m for m in messages)


def test_every_mechanical_node_meets_a_torque_branch():
    text = listing("example1").replace("  n5: actuator", "  n5: actuator\n  n9: mechanical") \
        .replace("  b7: {type", "  b8: {type: displacement, value: 0, from: n5, to: n9}\n  b7: {type")
    messages = errors_of(text)
    assert messages == ["m.yaml:27:3: error: mechanical node `n9` meets no torque branch: in G* each "
                        "mechanical node is tied to the reference by an augmenting displacement "
                        "generator listed in `torque_branches`"]


def test_control_characters_never_reach_the_terminal(tmp_path):
    """A title or a key may hold terminal escapes or bidi overrides: what is echoed has none."""
    from click.testing import CliRunner

    from fingerlike_cli.cli import main
    from fingerlike_cli.errors import printable

    assert printable("a\x1b[2Jb\u202ec\td\ne\x9b") == "a[2Jbc\td\ne"
    path = tmp_path / "esc.yaml"
    path.write_text('fingerlike: 1\nname: esc\ntitle: "\\e[31mred\\u202e"\nconfiguration: [q]\n'
                    "inputs: [F]\nnodes: {o: reference, a: mechanical}\nbranches:\n"
                    "  b: {type: force, value: F, between: [o, a]}\n"
                    "geometry: {attachments: {a: q}}\n")
    solved = CliRunner().invoke(main, ["solve", str(path)])
    assert solved.exit_code == 0 and solved.stdout.startswith("esc: [31mred\n")
    bad = tmp_path / "bad.yaml"
    bad.write_text(path.read_text().replace("  b: {", '  "\\e[2Jx": {'))
    checked = CliRunner().invoke(main, ["check", str(bad)])
    assert checked.exit_code == 1 and "\x1b" not in checked.output
    assert "not `[2Jx`" in checked.output


@pytest.mark.parametrize("text, problem", [
    ("R'_2", None), (r"K_{\mathrm{s}}", None), (r"\hat{\phi}_{1}", None), (r"\alpha^{2}", None),
    (r"\input{/etc/passwd}", r"uses `\input`"), (r"\immediate\write18{id}", r"uses `\immediate`"),
    (r"\def\x{1}", r"uses `\def`"), (r"\catcode", r"uses `\catcode`"), ("x$y", "uses `$`"),
    ("50%", "uses `%`"), ("a}", "closes a brace `}` it did not open"),
    ("{a", "leaves a brace `{` open"), ("é", "uses `é`"),
])
def test_a_parameters_latex_is_a_symbol_name_only(text, problem):
    from fingerlike_cli.network.model import latex_symbol_problem

    assert latex_symbol_problem(text) == problem


def test_the_number_of_distinct_functions_is_bounded(monkeypatch):
    """Each sin(kθ) is a generator of the solver's ring: 6000 of them took minutes."""
    from fingerlike_cli.network import model as module
    from fingerlike_cli.core.resources import find_network

    monkeypatch.setattr(module, "MAX_DISTINCT_FUNCTIONS", 5)
    text = open(find_network("example1")[0], encoding="utf-8").read()
    text = text[:text.index("expect:")]
    six = " + ".join(f"sin({k}*theta)" for k in range(1, 7))
    with pytest.raises(NetworkError) as info:
        build_network(load_text(text.replace("P1: R1*theta + L1", f"P1: {six}"), "f.yaml"),
                      "f.yaml")
    assert [d.format() for d in info.value.diagnostics] == [
        "f.yaml:37:1: error: the network's expressions hold more than 5 distinct functions "
        "(sin(2*theta), sin(3*theta), sin(4*theta), …): each is a generator of the solver's "
        "exact arithmetic, whose work grows as their square"]
    five = " + ".join(f"sin({k}*theta)" for k in range(1, 6))
    build_network(load_text(text.replace("P1: R1*theta + L1", f"P1: {five}"), "f.yaml"), "f.yaml")
