"""`check` library: every bundled network passes; each failure kind is found and reported."""

import json
import textwrap
from pathlib import Path

import pytest
import yaml

from fingerlike_cli.check import check_file, format_github, format_json, format_text
from fingerlike_cli.network.model import load_network
from fingerlike_cli.core.resources import bundled_networks
from fingerlike_cli.network.schema import network_schema
from fingerlike_cli.solver.torques import actuator_torques
from helpers.paths import BAD_FILES, REPO_ROOT

BUNDLED = bundled_networks()


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.stem if p.parent.name == "networks"
                         else f"listings/{p.stem}")
def test_every_bundled_network_passes(path):
    report = check_file(str(path))
    assert report.errors == [] and report.passed()
    if path.stem == "example3":  # the memo's nonreciprocal example (section 4.2)
        assert [w.code for w in report.warnings] == ["nonreciprocal"]
    else:
        assert report.diagnostics == () and report.passed(strict=True)


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_every_bundled_network_fits_the_json_schema(path):
    jsonschema = pytest.importorskip("jsonschema")
    jsonschema.validate(yaml.safe_load(path.read_text(encoding="utf-8")), network_schema())


def test_the_schema_rejects_what_the_loader_rejects():
    jsonschema = pytest.importorskip("jsonschema")
    document = yaml.safe_load((BUNDLED[0]).read_text(encoding="utf-8"))
    document["branches"]["b1"]["stiffnes"] = 3  # a typo: an unknown key
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(document, network_schema())


def example3_with_values(tmp_path, **values) -> Path:
    text = (Path(BUNDLED[0]).parent / "example3.yaml").read_text(encoding="utf-8")
    for name, value in values.items():
        text = text.replace(f"  {name}: {{", f"  {name}: {{value: {value}, ")
    path = tmp_path / "ex3.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_a_network_singular_only_at_its_parameter_values(tmp_path):
    path = example3_with_values(tmp_path, K1=2, K2=3, g12=2, g21=3)  # K1 K2 = g12 g21
    (error,) = check_file(str(path)).errors
    assert error.message == ("ill-posed at the file's parameter values: the tableau is singular "
                             "when `K1*K2 - g12*g21 = 0`, which holds for K1=2, K2=3, g12=2, g21=3")
    regular = example3_with_values(tmp_path, K1=2, K2=3, g12=1, g21=3)
    report = check_file(str(regular))
    assert report.errors == [] and [w.code for w in report.warnings] == ["nonreciprocal"]


def test_expect_mismatch_shows_expected_and_got(tmp_path):
    text = (Path(BUNDLED[0]).parent / "example1.yaml").read_text(encoding="utf-8")
    path = tmp_path / "e1.yaml"
    path.write_text(text.replace("G: [[-R1, R2 + 2*R2p*theta]]", "G: [[R1, R2 + 2*R2p*theta]]"),
                    encoding="utf-8")
    (error,) = check_file(str(path)).errors
    assert error.message == "G[1,1] differs from `expect`: expected `R1`, got `-R1`"


def test_a_wrong_S_entry_alone_is_reported_by_check_and_solve(tmp_path):
    """Only S[2] of the planar arm's `expect:` is wrong (its sign): G and S[1] still match."""
    text = (Path(BUNDLED[0]).parent / "planar_arm.yaml").read_text(encoding="utf-8")
    right = "    - -r32*Ks*(P3 - L3 - s0)\n"
    assert text.count(right) == 1
    path = tmp_path / "arm.yaml"
    path.write_text(text.replace(right, "    - r32*Ks*(P3 - L3 - s0)\n"), encoding="utf-8")
    line = text[:text.index(right)].count("\n") + 1
    (error,) = check_file(str(path)).errors
    assert error.code == "expect-mismatch"
    assert (error.location.line, error.location.col) == (line, 7)
    assert error.message.startswith("S[2] differs from `expect`: expected `")
    got = actuator_torques(load_network(str(path))).S[1]  # compared with S[2], not another row
    assert error.message.endswith(f", got `{got}`")
    checked = run_cli("check", str(path))
    assert checked.exit_code == 1
    assert f"arm.yaml:{line}:7: error: S[2] differs from `expect`" in checked.output
    assert "G[" not in checked.output and "S[1]" not in checked.output
    solved = run_cli("solve", str(path))
    assert solved.exit_code == 0  # solve shows the difference; `check` is the gate
    assert "  expect: 1 entry differs\n    S[2] differs from `expect`" in solved.output


@pytest.mark.parametrize("network, branch", [
    ("example1", "b3"),  # spring in series with F1: the extra power is quadratic in u
    ("tendon_loop", "b1"),  # motor F1 at a carriage moved by q: linear in u
    ("tendon_loop", "b5"),  # the pretension spring: free of u
])
def test_a_solver_that_breaks_tellegen_is_reported_as_a_bug(monkeypatch, network, branch):
    """Theorem 1: xᵀf = 0 on any solution.  A solver whose f is wrong on one branch (not
    a torque branch, so G, S and `expect:` still agree) must fail `check` on Tellegen."""
    from fingerlike_cli.solver.solve import Solution

    combination = Solution.combination

    def corrupted(self, kind, name):
        result = combination(self, kind, name)
        return {c: 2 * v for c, v in result.items()} if (kind, name) == ("f", branch) else result

    monkeypatch.setattr(Solution, "combination", corrupted)
    path = str(Path(BUNDLED[0]).parent / f"{network}.yaml")
    (error,) = check_file(path).errors
    assert (error.code, error.message) == ("tellegen", "Tellegen's theorem xᵀf = 0 fails on the "
                                           "solution: this is a bug in fingerlike, please report it")
    result = run_cli("check", path)
    assert result.exit_code == 1
    assert f"{path}:1:1: error: Tellegen's theorem xᵀf = 0 fails on the solution" in result.output


def test_a_cable_that_can_only_push_is_a_warning(tmp_path):
    path = tmp_path / "cable.yaml"
    path.write_text(textwrap.dedent("""\
        fingerlike: 1
        name: slack
        configuration: [theta]
        inputs: []
        parameters: {R: 1}
        nodes: {o: reference, m: mechanical, a: {actuator: [[c], [s]]}}
        branches:
          c: {type: force, value: -2, between: [o, a], cable: true}
          s: {type: displacement, value: 0, between: [a, m]}
        geometry: {attachments: {m: R*theta}}
        """), encoding="utf-8")
    report = check_file(str(path))
    assert [w.message for w in report.warnings] == [
        "the tension of cable `c` is -2 whatever the inputs: a cable cannot push"]
    assert report.passed() and not report.passed(strict=True)


def test_report_formats(tmp_path):
    bad = BAD_FILES / "unknown_name.yaml"
    reports = [check_file(str(BUNDLED[0])), check_file(str(bad))]
    text = format_text(reports)
    assert text.splitlines()[-1] == "checked 2 files: 1 passed, 1 failed (1 error, 0 warnings)"
    assert f"{bad}:27:33: error: unknown name `KK` (did you mean `K`?)" in text
    github = format_github(reports).splitlines()
    assert github[0] == f"::error file={bad},line=27,col=33::unknown name `KK` (did you mean `K`?)"
    data = format_json(reports)
    assert data["passed"] is False and [f["passed"] for f in data["files"]] == [True, False]
    assert json.loads(json.dumps(data)) == data


def run_cli(*args):
    from click.testing import CliRunner

    from fingerlike_cli.cli import main

    return CliRunner().invoke(main, list(args))


def test_check_command_exit_codes_and_formats():
    good = [str(p) for p in BUNDLED]
    result = run_cli("check", *good)
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines()[-1] == (f"checked {len(good)} files: {len(good)} passed, "
                                              "0 failed (0 errors, 2 warnings)")  # example 3, both forms
    assert run_cli("check", *good, "--strict").exit_code == 1
    bad = str(BAD_FILES / "unknown_name.yaml")
    result = run_cli("check", good[0], bad, "--format", "github")
    assert result.exit_code == 1
    assert result.stdout.splitlines()[0] == \
        f"::error file={bad},line=27,col=33::unknown name `KK` (did you mean `K`?)"
    result = run_cli("check", bad, "--format", "json")
    assert result.exit_code == 1 and json.loads(result.stdout)["passed"] is False
    assert run_cli("check").exit_code == 2
    assert run_cli("check", good[0], "--format", "xml").exit_code == 2


def test_schema_command_prints_the_schema():
    result = run_cli("schema")
    assert result.exit_code == 0
    assert json.loads(result.stdout) == network_schema()


def test_pre_commit_hook_runs_check():
    hooks = yaml.safe_load((REPO_ROOT / ".pre-commit-hooks.yaml").read_text())
    (hook,) = hooks
    assert hook["id"] == "fingerlike-check" and hook["entry"] == "fingerlike check"




@pytest.mark.parametrize("path", sorted(BAD_FILES.glob("*.yaml"))
                         + sorted((BAD_FILES / "check").glob("*.yaml")),
                         ids=lambda p: p.relative_to(BAD_FILES).as_posix())
def test_check_reports_every_bad_file_with_its_exact_errors(path):
    """`check` gives the same located errors as `solve` on the corpus, and its own on bad/check/."""
    import re

    expected = [line[len("# expect: "):].replace("{path}", str(path))
                for line in path.read_text(encoding="utf-8", errors="replace").splitlines()
                if line.startswith("# expect: ")]
    result = run_cli("check", str(path))
    assert result.exit_code == 1
    got = [line for line in result.stdout.splitlines() if re.match(r"^\S.*?: error: ", line)]
    assert got == expected


@pytest.mark.parametrize("listing", [False, True])
def test_example3_is_reciprocal_exactly_when_g12_equals_g21(listing):
    from fingerlike_cli.analyses.analysis import reciprocity
    from fingerlike_cli.network.loader import load_text
    from fingerlike_cli.network.model import build_network

    folder = Path(BUNDLED[0]).parent / ("listings" if listing else "")
    text = (folder / "example3.yaml").read_text(encoding="utf-8")
    network = build_network(load_text(text, "ex3.yaml"), "ex3.yaml")
    (first, *_) = reciprocity(network)
    g12, g21 = network.symbols["g12"], network.symbols["g21"]
    assert first.difference.subs(g21, g12) == 0 and first.difference != 0
    symmetric = text.replace("g21*x(b1)", "g12*x(b1)").replace("expect:", "unused_expect:")
    symmetric = symmetric[:symmetric.index("unused_expect:")]
    assert reciprocity(build_network(load_text(symmetric, "ex3s.yaml"), "ex3s.yaml")) == []


def test_the_schema_covers_the_mechanism_section():
    jsonschema = pytest.importorskip("jsonschema")
    path = next(p for p in BUNDLED if p.stem == "buchner" and p.parent.name == "networks")
    document = yaml.safe_load(path.read_text(encoding="utf-8"))
    jsonschema.validate(document, network_schema())  # the bundled finger has one
    for mutate in (lambda m: m["links"][0].update(mas=1),      # unknown link key
                   lambda m: m["links"][1].pop("inertia"),     # a required key missing
                   lambda m: m.update(angles="polar"),         # not a convention
                   lambda m: m.update(gravity=[0, -9.81, 0]),  # not a plane vector
                   lambda m: m.pop("links")):
        broken = yaml.safe_load(path.read_text(encoding="utf-8"))
        mutate(broken["mechanism"])
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate(broken, network_schema())


@pytest.mark.parametrize("link, code, message", [
    ("{joint: theta, length: 0.1, mass: 0.1, com: 0.05, inertia: 1e-4}", None, None),
    ("{joint: theta, length: 0.1, mass: 0.1, com: 0.2, inertia: 1e-4}", "mechanism-com",
     "the centre of mass of the link of `theta` lies off the link (com = 0.2, length = 0.1)"),
    ("{joint: theta, length: 0.1, mass: K, com: 0.05, inertia: 1e-4}", "mechanism-no-value",
     "the link of `theta` uses `K` without a value: `trajectory` needs one (a `value`, or --at)"),
    ("{joint: theta, length: 0.1, mass: 0.1, com: 0.05, inertia: 1e-4}\n  base_angle: K",
     "mechanism-no-value", "the mechanism's gravity or base angle uses `K` without a value"),
    ("{joint: theta, length: 0.1, mass: 0.1, com: 0, inertia: 0}", "mechanism-singular",
     "the mechanism's inertia matrix M(θ) is singular at θ = 0: some joint moves no mass"),
])
def test_check_warns_about_a_mechanism_trajectory_could_not_use(tmp_path, link, code, message):
    text = (Path(BUNDLED[0]).parent / "example1.yaml").read_text(encoding="utf-8")
    path = tmp_path / "arm.yaml"
    path.write_text(text.replace("expect:", f"mechanism:\n  links:\n    - {link}\nexpect:"),
                    encoding="utf-8")
    report = check_file(str(path))
    assert report.errors == []
    if code is None:
        assert report.warnings == []
    else:
        (warning,) = report.warnings
        assert warning.code == code and warning.message.startswith(message)
        assert warning.location.line >= text[:text.index("expect:")].count("\n") + 1
