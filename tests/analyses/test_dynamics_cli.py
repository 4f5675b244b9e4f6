"""`fingerlike dynamics` and `api.dynamics`: M(θ), C(θ, θ̇), N(θ) of a network's mechanism.

The JSON's expression strings are read back with our own parser and must equal
the symbolic dynamics; ``--at`` must give the same numbers as SymPy's evaluation;
rows follow the file's `configuration`; a velocity name never clashes with a
file's name; a network without `mechanism:` is a located error (exit 1).
"""

import json

import pytest
import sympy
from click.testing import CliRunner

from fingerlike_cli import api
from fingerlike_cli.errors import SourceLocation
from fingerlike_cli.core.expr import Source, parse_expression
from fingerlike_cli.network.model import load_network
from helpers.paths import REPO_ROOT

BUCHNER = REPO_ROOT / "networks" / "buchner.yaml"


def run(*args):
    from fingerlike_cli.cli import main

    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


def parse(text, names):
    return parse_expression(Source(text, SourceLocation("<json>")), names)


def velocity_swap(dynamics, names):
    """The Dynamics' Dummies -> real Symbols named as the JSON's `velocities`."""
    return {d: sympy.Symbol(n, real=True) for d, n in zip(dynamics.velocities, names)}


def assert_json_is_the_dynamics(document, network, dynamics):
    swap = velocity_swap(dynamics, document["velocities"])
    names = {**network.symbols, **{s.name: s for s in swap.values()}}
    n = len(network.configuration)
    assert document["configuration"] == list(network.configuration)
    for kind in ("M", "C"):
        assert len(document[kind]) == n and all(len(row) == n for row in document[kind])
        for i in range(n):
            for j in range(n):
                parsed = parse(document[kind][i][j], names)
                expected = getattr(dynamics, kind)[i, j].xreplace(swap)
                assert sympy.simplify(parsed - expected) == 0, (kind, i, j)
    assert len(document["N"]) == n
    for i in range(n):
        assert sympy.simplify(parse(document["N"][i], names) - dynamics.N[i]) == 0, ("N", i)


def test_json_parses_back_to_the_symbolic_dynamics():
    result = run("dynamics", "buchner", "--format", "json")
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    assert document["velocities"] == ["phi1_dot", "phi2_dot", "phi3_dot"]
    assert "phi2_dot" in document["C"][0][0]  # C depends on the velocities
    network = load_network(str(BUCHNER))
    assert_json_is_the_dynamics(document, network, api.dynamics(network))


def test_api_dynamics_takes_a_name_or_a_network():
    by_name = api.dynamics("buchner")
    network = api.load("buchner")
    assert by_name.M == api.dynamics(network).M
    assert by_name.coordinates == network.configuration_symbols
    assert by_name.M == by_name.M.T and by_name.M.shape == (3, 3)
    assert by_name.C.shape == (3, 3) and by_name.N.shape == (3, 1)


def test_rows_follow_the_configuration_not_the_links(tmp_path):
    text = BUCHNER.read_text(encoding="utf-8").replace(
        "configuration: [phi1, phi2, phi3]", "configuration: [phi3, phi1, phi2]")
    path = tmp_path / "shuffled.yaml"
    path.write_text(text, encoding="utf-8")
    shuffled, straight = api.dynamics(str(path)), api.dynamics("buchner")
    order = [2, 0, 1]  # shuffled row k is straight row order[k]
    swap = dict(zip(straight.velocities, [shuffled.velocities[order.index(k)] for k in range(3)]))
    for k in range(3):
        assert shuffled.N[k] == straight.N[order[k]]
        for m in range(3):
            assert shuffled.M[k, m] == straight.M[order[k], order[m]]
            assert shuffled.C[k, m] == straight.C[order[k], order[m]].xreplace(swap)
    document = json.loads(run("dynamics", path, "--format", "json").stdout)
    assert document["velocities"] == ["phi3_dot", "phi1_dot", "phi2_dot"]
    assert_json_is_the_dynamics(document, load_network(str(path)), shuffled)


def test_a_velocity_name_never_takes_a_files_name(tmp_path):
    text = BUCHNER.read_text(encoding="utf-8").replace(
        "parameters:\n", "parameters:\n  phi2_dot: {value: 7}\n", 1).replace(
        "mass: 6.79e-3", "mass: 6.79e-3*phi2_dot/7")
    path = tmp_path / "clash.yaml"
    path.write_text(text, encoding="utf-8")
    result = run("dynamics", path, "--format", "json")
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    assert document["velocities"] == ["phi1_dot", "phi2_dot_", "phi3_dot"]
    network = load_network(str(path))
    assert_json_is_the_dynamics(document, network, api.dynamics(network))
    values = "phi1=0.1,phi2=-0.2,phi3=0.3,phi1_dot=1,phi2_dot_=2,phi3_dot=3"
    numeric = json.loads(run("dynamics", path, "--format", "json", "--at", values).stdout)
    plain = json.loads(run("dynamics", "buchner", "--format", "json", "--at",
                           values.replace("phi2_dot_", "phi2_dot")).stdout)
    for got, want in zip(numeric["C"], plain["C"]):  # the parameter is 7: the mass is buchner's
        assert got == pytest.approx(want, rel=1e-12)


def test_at_gives_the_numbers_of_the_symbolic_dynamics():
    values = {"phi1": 0.3, "phi2": -0.7, "phi3": 0.25, "phi1_dot": 1.5, "phi2_dot": -2.0,
              "phi3_dot": 0.5}
    result = run("dynamics", "buchner", "--format", "json", "--at",
                 ",".join(f"{k}={v}" for k, v in values.items()))
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    assert document["at"] == values
    network = load_network(str(BUCHNER))
    dynamics = api.dynamics(network)
    subs = {network.symbols[p.name]: p.value for p in network.parameters if p.value is not None}
    subs.update({network.symbols[q]: sympy.Rational(repr(values[q])) for q in
                 network.configuration})
    subs.update({d: sympy.Rational(repr(values[f"{q}_dot"])) for d, q in
                 zip(dynamics.velocities, network.configuration)})
    for kind in ("M", "C"):
        expected = [[float(e.xreplace(subs).evalf(30)) for e in row]
                    for row in getattr(dynamics, kind).tolist()]
        for got, want in zip(document[kind], expected):
            assert got == pytest.approx(want, rel=1e-12, abs=1e-300)
    assert document["N"] == pytest.approx([float(e.xreplace(subs).evalf(30))
                                           for e in dynamics.N], rel=1e-12)


def test_at_without_the_velocities_names_them_and_exits_1():
    result = run("dynamics", "buchner", "--at", "phi1=0,phi2=0,phi3=0,phi1_dot=1")
    assert result.exit_code == 1
    assert "no value for `phi2_dot` (velocity), `phi3_dot` (velocity)" in result.stderr
    assert "Traceback" not in result.stderr


def test_at_unknown_name_exits_2_and_latex_refuses_at():
    result = run("dynamics", "buchner", "--at", "phi1_dott=1")
    assert result.exit_code == 2
    assert "not a configuration variable, velocity or parameter" in result.stderr
    assert run("dynamics", "buchner", "--format", "latex", "--at", "phi1=0").exit_code == 2


def test_without_a_mechanism_a_located_error_exit_1():
    result = run("dynamics", "example1")
    assert result.exit_code == 1
    from fingerlike_cli.core.resources import find_network

    path, _ = find_network("example1")  # the installed copy where the package is installed
    assert f"{path}:1:1: error: `example1` has no `mechanism:` section" in result.stderr
    assert "Traceback" not in result.stderr
    assert result.stdout == ""


def test_text_names_every_entry_with_dotted_velocities():
    result = run("dynamics", "buchner")
    assert result.exit_code == 0, result.output
    text = result.stdout
    assert "M(θ)·θ̈ + C(θ, θ̇)·θ̇ + N(θ) = τ" in text
    for i in range(1, 4):
        assert f"N{chr(0x2080 + i)} = " in text
        for j in range(1, 4):
            assert f"M{chr(0x2080 + i)}{chr(0x2080 + j)} = " in text
            assert f"C{chr(0x2080 + i)}{chr(0x2080 + j)} = " in text
    assert "C₃₃ = 0" in text and "φ̇₂⋅sin(φ₂)" in text and "cos(φ₁ + φ₂ + φ₃)" in text
    assert "velocities: phi1_dot, phi2_dot, phi3_dot" in text
    # the finger's measured values make exact coefficients like 39334503/2500000000000:
    # the text rounds them (said so), the JSON keeps them exact
    assert "M₁₁ = 1.57338e-5⋅cos(φ₂) + " in text and "/2500000000000" not in text
    assert "rounded to 6 digits here; --format json and the exports are exact" in text
    exact = json.loads(run("dynamics", "buchner", "--format", "json").stdout)
    assert exact["M"][0][0].startswith("39334503*cos(phi2)/2500000000000")
    numeric = run("dynamics", "buchner", "--at",
                  "phi1=0,phi2=0,phi3=0,phi1_dot=0,phi2_dot=0,phi3_dot=0").stdout
    assert "M =\n  [" in numeric and "C =\n" in numeric and "N =\n" in numeric


def test_latex_has_M_C_N_with_dotted_velocities():
    result = run("dynamics", "buchner", "--format", "latex")
    assert result.exit_code == 0, result.output
    text = result.stdout
    assert text.startswith("% buchner: M(")
    assert "M &= \\left(" in text and "C &= \\left(" in text and "N &= \\left(" in text
    assert "\\dot{\\phi_{2}}" in text and "\\cos{\\left(\\phi_{2} \\right)}" in text
    assert text.rstrip().endswith("\\end{align*}")
