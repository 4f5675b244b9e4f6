"""`fingerlike solve` and friends: the CLI contract (README, docs/network-file.md).

Most tests run the click command in-process (click.testing.CliRunner); the ones
about start-up (bundled names from another folder, `--help` without SymPy) run a
fresh interpreter.
"""

import json
import os
import subprocess
import sys

import pytest
from click.testing import CliRunner

from helpers.listings import LISTING_NAMES, assert_matrix_equal, paper_GS
from helpers.paths import REPO_ROOT

JSON_KEYS = ("configuration", "inputs", "parameters", "parameter_values", "G", "S",
             "torque_branches", "well_posed")


def run(*args):
    from fingerlike_cli.cli import main

    return CliRunner().invoke(main, list(args), catch_exceptions=False)


def run_subprocess(args, cwd, code=None):
    env = dict(os.environ, PYTHONPATH=str(REPO_ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    command = [sys.executable, "-c", code] if code else [sys.executable, "-m", "fingerlike_cli.cli", *args]
    return subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, timeout=120)


def parse_back(text, network):
    """An expression string of the JSON output, read with our own safe parser."""
    from fingerlike_cli.errors import SourceLocation
    from fingerlike_cli.core.expr import Source, parse_expression

    return parse_expression(Source(text, SourceLocation("<json>")), network.symbols)


@pytest.mark.parametrize("name", LISTING_NAMES)
def test_json_G_and_S_are_the_papers(name, listing_network):
    import sympy

    result = run("solve", f"listings/{name}", "--format", "json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    network = listing_network(name)
    assert all(isinstance(e, str) for row in data["G"] for e in row)
    assert all(isinstance(e, str) for e in data["S"])
    G = sympy.Matrix([[parse_back(e, network) for e in row] for row in data["G"]])
    S = sympy.Matrix([parse_back(e, network) for e in data["S"]])
    expected_G, expected_S = paper_GS(name, lambda n: network.symbols[n])
    assert_matrix_equal(G, expected_G, "G")
    assert_matrix_equal(S, expected_S, "S")
    # the strings use only the file's names
    used = {s.name for s in G.free_symbols | S.free_symbols}
    assert used <= set(network.configuration) | {p.name for p in network.parameters}


@pytest.mark.parametrize("name", LISTING_NAMES)
def test_json_has_the_contract_keys(name, listing_network):
    result = run("solve", f"listings/{name}", "--format", "json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    for key in JSON_KEYS:
        assert key in data, key
    network = listing_network(name)
    assert data["configuration"] == list(network.configuration)
    assert data["inputs"] == list(network.inputs)
    assert data["parameters"] == [p.name for p in network.parameters]
    assert data["parameter_values"] == {p.name: None for p in network.parameters}
    assert data["torque_branches"] == list(network.torque_branches)
    assert data["well_posed"] is True
    assert len(data["G"]) == len(network.configuration)
    assert all(len(row) == len(network.inputs) for row in data["G"])
    assert len(data["S"]) == len(network.configuration)


def test_json_parameter_order_is_the_files():
    data = json.loads(run("solve", "listings/buchner", "--format", "json").stdout)
    assert data["parameters"][:3] == ["R11", "R12", "R12p"]
    assert data["parameters"][-2:] == ["Ka", "Kb"]
    assert data["torque_branches"] == ["b15", "b16", "b17", "b18", "b19", "b20"]


def test_solve_bundled_name_from_another_folder(tmp_path):
    result = run_subprocess(["solve", "buchner"], cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "bundled" in result.stderr
    assert "buchner.yaml" in result.stderr
    assert result.stdout.strip()


def test_solve_bundled_name_with_yaml_suffix(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = run("solve", "example1.yaml", "--format", "json")
    assert result.exit_code == 0, result.output
    assert "bundled" in result.stderr
    assert json.loads(result.stdout)["inputs"] == ["F1", "F2"]


def test_a_file_path_is_not_reported_as_bundled():
    result = run("solve", str(REPO_ROOT / "networks" / "listings" / "example1.yaml"))
    assert result.exit_code == 0, result.output
    assert "bundled" not in result.stderr


def test_latex_output():
    result = run("solve", "example1", "--format", "latex")
    assert result.exit_code == 0, result.output
    assert "\\begin{align*}" in result.stdout
    assert "\\end{align*}" in result.stdout


def test_names_print_alike_in_text_latex_and_the_latex_export(tmp_path):
    """R21p is R′₂₁ in the text, {R'_{21}} in `solve --format latex` and `export --latex`."""
    text = run("solve", "buchner").stdout
    latex = run("solve", "buchner", "--format", "latex").stdout
    assert run("export", "buchner", "--latex", "-o", str(tmp_path)).exit_code == 0
    document = (tmp_path / "buchner.tex").read_text()
    for shown, tex in (("R′₂₁", "{R'_{21}}"), ("Ka", "K_{a}"), ("φ₁", "\\phi_{1}")):
        assert shown in text and tex in latex and tex in document
    assert "R21p" not in latex and "R'_{12}^{2}" not in latex  # nor a double superscript
    assert "{R'_{12}}^{2}" in latex


def test_text_output_mentions_the_expectation():
    result = run("solve", "example3")
    assert result.exit_code == 0, result.output
    assert "expect: G and S match" in result.stdout


AT = "theta=0.5,R1=1,R2=2,R2p=3,K=4,L1=1,L2=1"


def test_at_evaluates_numerically_json():
    result = run("solve", "example1", "--format", "json", "--at", AT)
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    # G = (-R1, R2 + 2 R2' θ) at R1 = 1, R2 = 2, R2' = 3, θ = 0.5; S = 0
    assert data["G"] == [[pytest.approx(-1.0), pytest.approx(2 + 2 * 3 * 0.5)]]
    assert data["S"] == [pytest.approx(0.0)]


def test_at_evaluates_numerically_text():
    result = run("solve", "example1", "--at", AT)
    assert result.exit_code == 0, result.output
    numbers = []
    for line in result.stdout.splitlines():
        if line.strip().startswith("[") and line.strip().endswith("]"):
            numbers.append([float(v) for v in line.strip()[1:-1].split()])
    assert numbers[0] == [pytest.approx(-1.0), pytest.approx(5.0)]
    assert numbers[-1] == [pytest.approx(0.0)]


def test_at_accepts_expressions():
    result = run("solve", "example1", "--format", "json", "--at",
                 "theta=pi/6,R1=1/2,R2=2,R2p=3,K=4,L1=1,L2=1")
    assert result.exit_code == 0, result.output
    import math

    data = json.loads(result.stdout)
    assert data["G"][0] == [pytest.approx(-0.5), pytest.approx(2 + 6 * math.pi / 6)]


def test_at_missing_value_exits_1_naming_the_symbol():
    result = run("solve", "example1", "--at", "theta=0.5,R1=1,R2=2,K=4,L1=1,L2=1")
    assert result.exit_code == 1
    assert "no value for `R2p` (parameter)" in result.stderr
    assert "note: on the command line, values are given with --at NAME=VALUE" in result.stderr
    assert "Traceback" not in result.output


def test_at_missing_configuration_exits_1_naming_it():
    result = run("solve", "example1", "--at", "R1=1,R2=2,R2p=3")
    assert result.exit_code == 1
    assert "theta" in result.stderr


def test_at_unknown_name_exits_2():
    result = run("solve", "example1", "--at", "nosuch=1")
    assert result.exit_code == 2
    assert "nosuch" in result.output


@pytest.mark.parametrize("bad", ["theta", "theta=", "F1=1", "theta=1,theta=2", "theta=import"])
def test_at_malformed_exits_2(bad):
    result = run("solve", "example1", "--at", bad)
    assert result.exit_code == 2, result.output


def test_missing_network_exits_nonzero_without_traceback(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = run("solve", "no_such_network")
    assert result.exit_code in (1, 2)
    assert "Traceback" not in result.output
    assert "no_such_network" in result.output


def test_examples_lists_the_four_listings():
    result = run("examples")
    assert result.exit_code == 0, result.output
    listed = [line.split()[0] for line in result.stdout.splitlines() if line.strip()]
    for name in LISTING_NAMES:
        assert any(entry.endswith(name) for entry in listed), name
    assert "Buchner" in result.stdout


def test_version():
    from fingerlike_cli import __version__

    result = run("--version")
    assert result.exit_code == 0
    assert __version__ in result.stdout


HELP_WITHOUT_SYMPY = """
import sys
from fingerlike_cli.cli import main
assert 'sympy' not in sys.modules, 'imported by fingerlike_cli.cli'
code = main(['--help'], standalone_mode=False)
print('EXIT', code)
print('SYMPY', 'sympy' in sys.modules)
"""


def test_help_does_not_import_sympy(tmp_path):
    result = run_subprocess([], cwd=tmp_path, code=HELP_WITHOUT_SYMPY)
    assert result.returncode == 0, result.stderr
    assert "solve" in result.stdout and "examples" in result.stdout
    assert "SYMPY False" in result.stdout
    assert "EXIT 0" in result.stdout


def test_solve_help_does_not_import_sympy(tmp_path):
    code = HELP_WITHOUT_SYMPY.replace("['--help']", "['solve', '--help']")
    result = run_subprocess([], cwd=tmp_path, code=code)
    assert result.returncode == 0, result.stderr
    assert "--format" in result.stdout
    assert "SYMPY False" in result.stdout


# -- JSON round trip of non-polynomial results, --at with file values, ill-posed ----

def _example1_with(tmp_path, old, new, filename="variant.yaml"):
    text = (REPO_ROOT / "networks" / "listings" / "example1.yaml").read_text()
    text = text.split("\nexpect:")[0] + "\n"
    assert old in text
    path = tmp_path / filename
    path.write_text(text.replace(old, new))
    return path


def _json_round_trip(path):
    import sympy

    from fingerlike_cli.network.model import load_network

    result = run("solve", str(path), "--format", "json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    network = load_network(str(path))
    G = sympy.Matrix([[parse_back(e, network) for e in row] for row in data["G"]])
    S = sympy.Matrix([parse_back(e, network) for e in data["S"]])
    return network, G, S


@pytest.mark.parametrize("P1,dP1", [
    # (P1 as written, its θ-derivative by hand); G[0,0] = -dP1 since f1 = -F1
    ("sqrt(R1**2 + L1**2 - 2*R1*L1*cos(theta))",
     "R1*L1*sin(theta)/sqrt(R1**2 + L1**2 - 2*R1*L1*cos(theta))"),
    ("atan2(R1, theta) + exp(theta/R1) + pi*E*theta",
     "-R1/(R1**2 + theta**2) + exp(theta/R1)/R1 + pi*E"),
    ("log(R1 + theta**2) + tanh(theta)*asin(theta/2)",
     "2*theta/(R1 + theta**2) + (1 - tanh(theta)**2)*asin(theta/2) + tanh(theta)/sqrt(4 - theta**2)"),
    ("R1*theta**(1/2) + theta**(3/2)", "R1/(2*sqrt(theta)) + 3*sqrt(theta)/2"),
])
def test_json_round_trip_of_non_polynomial_path_lengths(tmp_path, P1, dP1):
    import sympy

    path = _example1_with(tmp_path, "P1: R1*theta + L1", f"P1: {P1}")
    network, G, S = _json_round_trip(path)
    from fingerlike_cli.errors import SourceLocation
    from fingerlike_cli.core.expr import Source, parse_expression

    derivative = parse_expression(Source(dP1, SourceLocation("<hand>")), network.symbols)
    s = network.symbols
    expected = sympy.Matrix([[-derivative, s["R2"] + 2 * s["R2p"] * s["theta"]]])
    assert sympy.simplify(G[0, 0] - expected[0, 0]) == 0
    assert sympy.cancel(G[0, 1] - expected[0, 1]) == 0
    assert S == sympy.Matrix([0])


def test_json_round_trip_when_sympy_introduces_abs(tmp_path):
    """Real symbols make sqrt(R1**2) into Abs(R1); JSON prints it as abs(R1), which parses back."""
    import sympy

    path = _example1_with(tmp_path, "P1: R1*theta + L1", "P1: sqrt(R1**2)*theta + L1")
    network, G, _ = _json_round_trip(path)  # raises ExpressionError on 'Abs'
    assert sympy.simplify(G[0, 0] + sympy.Abs(network.symbols["R1"])) == 0


def test_at_uses_the_files_parameter_values(tmp_path):
    path = _example1_with(tmp_path, "R1: {description", "R1: {value: 0.01, description")
    path.write_text(path.read_text().replace("R2: {description", "R2: {value: 2, description"))
    result = run("solve", str(path), "--format", "json", "--at", "theta=0.5,R2p=1")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["parameter_values"]["R1"] == pytest.approx(0.01)
    assert data["parameter_values"]["R2"] == 2
    assert data["parameter_values"]["R2p"] is None
    assert data["G"] == [[pytest.approx(-0.01), pytest.approx(2 + 2 * 1 * 0.5)]]
    # --at overrides a file value
    result = run("solve", str(path), "--format", "json", "--at", "theta=0.5,R1=3,R2p=1")
    assert json.loads(result.stdout)["G"][0][0] == pytest.approx(-3.0)


def test_without_at_parameter_values_are_not_substituted(tmp_path):
    path = _example1_with(tmp_path, "R1: {description", "R1: {value: 0.01, description")
    data = json.loads(run("solve", str(path), "--format", "json").stdout)
    assert data["G"][0][0] == "-R1"


def test_latex_with_at_is_a_command_line_error():
    result = run("solve", "example1", "--format", "latex", "--at", AT)
    assert result.exit_code == 2


def test_latex_with_incomplete_at_is_a_command_line_error():
    result = run("solve", "example1", "--format", "latex", "--at", "theta=1")
    assert result.exit_code == 2


def test_ill_posed_network_json(tmp_path):
    """A second generator base -> n1 in parallel with b1: a loop of displacement generators."""
    path = _example1_with(
        tmp_path, "  b7: {type: displacement, value: P2, from: base, to: n2}",
        "  b7: {type: displacement, value: P2, from: base, to: n2}\n"
        "  b8: {type: displacement, value: P1, from: base, to: n1}")
    path.write_text(path.read_text().replace("torque_branches: [b1, b7]",
                                             "torque_branches: [b1, b7, b8]"))
    result = run("solve", str(path), "--format", "json")
    assert result.exit_code == 1
    data = json.loads(result.stdout)
    assert data["well_posed"] is False
    assert data["diagnostics"]
    assert any("b8" in d["message"] and "b1" in d["message"] for d in data["diagnostics"])
    text = run("solve", str(path))
    assert text.exit_code == 1
    assert "ill-posed" in text.stderr
    assert "Traceback" not in text.output


@pytest.mark.parametrize("P1, at, message", [
    # G[1,1] = -dP1/dθ = R1/θ²: a pole at θ = 0 names the vanishing denominator
    ("R1/theta + L1", "theta=0", "G[1,1] is not a finite real number at these values: it "
                                  "divides by `theta`, which vanishes at theta=0"),
    ("R1/(theta - R2) + L1", "theta=2", "G[1,1] is not a finite real number at these values: "
                                         "it divides by `R2 - theta`, which vanishes at R2=2, theta=2"),
    ("sqrt(theta) + L1", "theta=-1", "G[1,1] is not a finite real number at these values: "
                                     "`1/sqrt(theta)` is not real at theta=-1"),
    ("log(theta) + L1", "theta=0", "G[1,1] is not a finite real number at these values: it "
                                   "divides by `theta`, which vanishes at theta=0"),
])
def test_a_pole_names_what_vanishes(tmp_path, P1, at, message):
    path = _example1_with(tmp_path, "P1: R1*theta + L1", f"P1: {P1}")
    result = run("solve", str(path), "--at", f"{at},R1=1,R2=2,R2p=1,K=1,L1=1,L2=1")
    assert result.exit_code == 1
    assert result.stderr == f"{path}: error: {message}\n"


def test_json_is_strict_a_value_no_double_holds_is_refused():
    result = run("solve", "example1", "--format", "json", "--at",
                 "theta=0.3,R1=0.01,R2=0.012,R2p=0.001,K=1e400,L1=1,L2=1")
    assert result.exit_code == 2
    assert "the value of `K` is too large for a double" in result.stderr
    assert "Infinity" not in result.stdout


def test_json_text_refuses_what_json_cannot_say():
    from fingerlike_cli.outputs.render import json_text

    assert json_text({"a": 1.5}, indent=None) == '{"a": 1.5}'
    with pytest.raises(ValueError):
        json_text({"a": float("inf")})


def test_a_pole_is_named_with_the_matrix_it_is_in():
    import sympy

    from fingerlike_cli import api
    from fingerlike_cli.errors import EvaluationError
    from fingerlike_cli.core.numeric import evaluate

    network = api.load("example1")
    theta = network.symbols["theta"]
    for name, matrix, where in (("M", sympy.Matrix([[1, 1 / theta]]), "M[1,2]"),
                                ("S", sympy.Matrix([1 / theta]), "S[1]")):
        with pytest.raises(EvaluationError) as info:
            evaluate(matrix, network, {"theta": sympy.S.Zero}, name)
        assert info.value.diagnostics[0].message.startswith(
            f"{where} is not a finite real number at these values: it divides by `theta`")


def one_joint_parts(count: int) -> str:
    """``count`` one-joint parts sharing a moment arm r: G is count×count, diagonal."""
    lines = ["fingerlike: 1", "name: parts", "configuration: [%s]" % ", ".join(
        f"q{j}" for j in range(count)), "inputs: [%s]" % ", ".join(f"F{j}" for j in range(count)),
        "parameters:", "  r: {value: 0.01, unit: m}", "nodes:", "  n0: reference"]
    for j in range(count):
        lines += [f"  a{j}: mechanical", f"  m{j}:", "    actuator:", f"    - - s{j}",
                  f"    - - d{j}"]
    lines.append("branches:")
    for j in range(count):
        lines += [f"  s{j}: {{type: force, value: F{j}, between: [n0, m{j}], cable: true}}",
                  f"  d{j}: {{type: displacement, value: 0, between: [m{j}, a{j}]}}"]
    lines += ["geometry:", "  attachments:"] + [f"    a{j}: r*q{j}*(1 + q{j})"
                                                 for j in range(count)]
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("count", [31, 32])  # 961 entries of G listed, then 1024: not
def test_a_large_G_is_listed_by_its_nonzero_entries_in_text(tmp_path, count):
    """Past EVERY_ENTRY entries the text lists the nonzero ones and counts the rest (a
    2490-joint file would otherwise print six million lines of `= 0`); the JSON keeps
    every entry (its contract)."""
    from fingerlike_cli.outputs.render import EVERY_ENTRY

    path = tmp_path / "parts.yaml"
    path.write_text(one_joint_parts(count))
    text = run("solve", str(path)).output
    data = json.loads(run("solve", str(path), "--format", "json").output)
    assert len(data["G"]) == count and all(len(row) == count for row in data["G"])
    lines = [line for line in text.splitlines() if line.startswith("G")]
    every = count * count <= EVERY_ENTRY
    assert len(lines) == (count * count if every else count)
    assert ("G₁₂ = 0" in lines) == every  # an entry off the diagonal
    assert "G₁₁ = -2⋅q₀⋅r - r" in lines and "G₃₁,₃₁ = -2⋅q₃₀⋅r - r" in lines  # the diagonal
    tail = f"(G is {count}×{count}: the {count * count - count} entries not listed are 0)"
    assert (tail in text) != every
