"""The bad-input corpus: every file in tests/data/bad/ must be rejected cleanly.

Each ``tests/data/bad/*.yaml`` is a small network (a copy of the appendix C
listing of example 1 or example 3) with one defect, and begins with one
``# expect: <line>`` comment per error the CLI must print, the file's path
written as ``{path}``.  ``fingerlike solve FILE`` runs in a subprocess (as a
user would run it; ``PYTHONPATH`` points at this checkout so the test works
installed or not) and must:

* exit with code 1 (an invalid or ill-posed network; 3 would be a bug),
* print no traceback and nothing on stdout,
* print on stderr exactly the expected ``error:`` lines, in order (other lines
  may only be ``    note: ...`` continuations or warnings),
* finish within ``TIMEOUT`` seconds (``9**9**9**9``, alias bombs: no hangs).

A file whose message is known to be wrong or poor is kept with the message it
*should* print and is listed in ``XFAIL`` (strict: fixing the message makes the
test pass, and then the entry must go).
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]
BAD_DIR = Path(__file__).resolve().parent / "data" / "bad"
TIMEOUT = 20  # seconds for one CLI run

EXPECT_PREFIX = "# expect: "
ERROR_LINE = re.compile(r"^\S.*?: error: ")
OTHER_ALLOWED_LINE = re.compile(r"^(    note: |\S.*?: warning: )")

_CASCADE = ("follow-on error: a name whose own definition failed is then reported as "
            "`unknown name` (and its branch's node as lacking a torque branch), although it is "
            "declared; only the first error should be printed")

# file stem -> why the current message is wrong (the file holds the message it should print)
XFAIL = {
    "circular_definition": "follow-on errors after a cycle: `unknown name `P1`` although P1 is "
                           "declared, and `unknown name `P2`` for the other definitions resolved "
                           "after the cycle is found (definition_order stops at the first cycle)",
    "self_definition": "follow-on errors after a cycle: `unknown name `P1`` and `unknown name "
                       "`P2`` although P2 is a valid definition",
    "unknown_name_in_definition": _CASCADE,
    "input_in_definition": _CASCADE,
    "branch_reference_in_definition": _CASCADE,
    "deep_nesting": "'syntax error in the the stiffness ...: the the stiffness ... is nested too "
                    "deeply': doubled 'the the', the text repeats itself, and it is not a syntax error",
    "deep_nesting_unary": "'the the stiffness of branch `b3`': `what` already starts with 'the'",
    "division_by_zero": "'division by zero in the the stiffness of branch `b3`'",
    "expression_syntax_error": "'syntax error in the the stiffness of branch `b3`'",
    "infinite_parameter": "'syntax error in the the value of `K`'",
    "branch_reference_in_expect": "'not allowed in a an entry of `expect.S`'",
    "branch_reference_in_parameter": "'not allowed in a the value of `K`'",
    "expect_wrong_shape": "grammar: 'has 1 entries'",
    "geometry_in_directed": "located at the first key inside `geometry` (line 34) instead of "
                            "the `geometry` key the message is about (33:1)",
    "hinge_reference_not_first": "follow-on errors: 'no reference node' and 'branch `b1` starts "
                                 "and ends at node `n1`' after the reference was (wrongly) "
                                 "hinged away; only the hinge error is real",
    "hinge_unknown_node": "follow-on error: 'a `hinge` group joins at least two nodes', but the "
                          "group does name two nodes; one of them is unknown",
    "ill_posed_disconnected": "grammar: 'nodes n6, n7 are not connected ... (its branches: b8)'",
    "ill_posed_force_cutset": "unclear: 'they separate n3, n4 from the reference, whose position "
                              "is then undetermined' reads as the reference's position",
    "ill_posed_zero_stiffness": "unclear: 'from the reference, whose position is then "
                                "undetermined' reads as the reference's position",
    "missing_nodes": "14 follow-on errors 'branch `bN` is on undeclared node ...' when `nodes` "
                     "itself is missing",
    "wrong_type_nodes_list": "14 follow-on errors 'branch `bN` is on undeclared node ...' when "
                             "`nodes` is there but has the wrong type",
    "wrong_type_inputs": "follow-on errors 'unknown name `F1`' / '`F2`' after `inputs: F1`: the "
                         "names are written in `inputs`, only its form is wrong",
    "name_declared_twice": "grammar: 'already declared as a input'",
    "reserved_input_name": "grammar: 'cannot name a input'",
    "rest_length_depends_on_theta": "located at `stiffness` (27:33) instead of the offending "
                                    "`rest_length` value (27:49)",
    "unknown_node_kind": "follow-on errors 'branch `b6` is on undeclared node `n2`': n2 is "
                         "declared, only its kind is misspelt",
    "code_starred_argument": "wrong message for `sin(*K)`: '`sin` takes 1 argument, not 1'",
    "version_as_text": "confusing: 'unsupported schema version `1`: this fingerlike reads "
                       "`fingerlike: 1`' for `fingerlike: \"1\"` (the text, not the number)",
    "yaml_control_character": "not located (1:1 instead of 4:11), PyYAML's wording, and a second "
                              "stderr line '  in \"<unicode string>\", position 24' that is "
                              "neither an error nor a note",
    "torque_branch_unknown": "follow-on errors for a misspelt torque branch (`b77`): 'mechanical "
                             "node `n2` meets no torque branch' and 'branch `b7` depends on the "
                             "configuration but is not in `torque_branches`'; the did-you-mean "
                             "already says it all",
    "multiline_expression": "an error inside a block scalar (`|`) is located at the `|` (29:16) "
                            "instead of the name on its line (31:9)",
    "undirected_between_three_nodes": "follow-on errors 'branch `b3` in the incidence list of "
                                      "`n3` is not incident on `n3`' (and `n4`): b3 is written "
                                      "between them, only its `between` is malformed",
    "undirected_fixed_directions_contradict": "the same error is printed twice",
    "undirected_attachment_of_actuator": "grammar: 'which is a actuator node'",
    "undirected_undirectable_loop": "exit code 3: StopIteration in graph.py `undirectable` "
                                    "(`next(...)` finds no common node); the expected message "
                                    "is a proposal, adjust it when the crash is fixed",
}


@dataclass(frozen=True)
class Run:
    returncode: int
    stdout: str
    stderr: str


def run_cli(path: Path | str, *args: str) -> Run:
    """``fingerlike solve PATH ARGS...`` in a subprocess, from the repository root."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO_ROOT), env.get("PYTHONPATH")]))
    env["PYTHONIOENCODING"] = "utf-8"
    command = [sys.executable, "-m", "fingerlike_cli.cli", "solve", str(path), *args]
    try:
        done = subprocess.run(command, cwd=REPO_ROOT, env=env, capture_output=True,
                              timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        pytest.fail(f"`fingerlike solve {path}` did not finish within {TIMEOUT} s (a hang?)")
    return Run(done.returncode, done.stdout.decode("utf-8", errors="replace"),
               done.stderr.decode("utf-8", errors="replace"))


def expected_lines(path: Path) -> list[str]:
    """The ``# expect:`` lines at the top of ``path`` (the file need not be valid UTF-8)."""
    lines = []
    for line in path.read_bytes().decode("utf-8", errors="replace").splitlines():
        if not line.startswith(EXPECT_PREFIX):
            break
        lines.append(line[len(EXPECT_PREFIX):])
    return lines


def shown_path(path: Path) -> str:
    """The path as passed on the command line (relative to the repository when possible)."""
    try:
        return str(path.relative_to(REPO_ROOT))
    except ValueError:
        return str(path)


def assert_rejected(path: Path, expected: list[str]) -> None:
    """Run the CLI on ``path`` and check the exit code, the streams and the error lines."""
    shown = shown_path(path)
    run = run_cli(shown)
    output = run.stdout + run.stderr
    assert "Traceback" not in output, output
    assert "internal error" not in run.stderr, run.stderr
    assert run.returncode == 1, f"exit code {run.returncode}\n{output}"
    assert run.stdout == "", run.stdout
    lines = run.stderr.splitlines()
    stray = [l for l in lines if not ERROR_LINE.match(l) and not OTHER_ALLOWED_LINE.match(l)]
    errors = [l for l in lines if ERROR_LINE.match(l)]
    want = [line.replace("{path}", shown) for line in expected]
    assert errors == want
    assert not stray, f"stderr lines that are neither errors nor notes: {stray}"


def _bad_files():
    params = []
    for path in sorted(BAD_DIR.glob("*.yaml")):
        marks = ()
        if path.stem in XFAIL:
            marks = (pytest.mark.xfail(reason=XFAIL[path.stem], strict=True),)
        params.append(pytest.param(path, id=path.stem, marks=marks))
    return params


BAD_FILES = _bad_files()


@pytest.mark.parametrize("path", BAD_FILES)
def test_bad_file_is_rejected_with_located_errors(path):
    expected = expected_lines(path)
    assert expected, f"{path.name} has no `# expect:` line at the top"
    assert_rejected(path, expected)


def test_corpus_is_consistent():
    """Every XFAIL entry names a file, and every file's expectations name it by `{path}`."""
    stems = {p.stem for p in BAD_DIR.glob("*.yaml")}
    assert len(stems) >= 20
    assert set(XFAIL) <= stems, sorted(set(XFAIL) - stems)
    for path in BAD_DIR.glob("*.yaml"):
        for line in expected_lines(path):
            assert line.startswith("{path}:") and ": error: " in line, (path.name, line)


def test_zero_byte_file(tmp_path):
    path = tmp_path / "zero.yaml"
    path.write_bytes(b"")
    assert_rejected(path, ["{path}:1:1: error: the file is empty: expected a mapping with "
                           "`fingerlike: 1`"])


def test_invalid_utf8_written_at_setup(tmp_path):
    path = tmp_path / "latin1.yaml"
    path.write_bytes(b"fingerlike: 1\nname: r\xe9seau\n")
    assert_rejected(path, ["{path}:2:8: error: the file is not valid UTF-8 (byte 0xe9)"])


ILL_POSED = [p for p in BAD_FILES if p.values[0].stem.startswith("ill_posed_")]


@pytest.mark.parametrize("path", [pytest.param(p.values[0], id=p.id) for p in ILL_POSED])
def test_json_format_reports_ill_posed_network(path):
    run = run_cli(shown_path(path), "--format", "json")
    assert "Traceback" not in run.stdout + run.stderr
    assert run.returncode == 1, run.stdout + run.stderr
    data = json.loads(run.stdout)
    assert isinstance(data, dict)
    assert data["well_posed"] is False
    diagnostics = data["diagnostics"]
    assert isinstance(diagnostics, list) and diagnostics
    for diagnostic in diagnostics:
        assert diagnostic["severity"] == "error"
        assert diagnostic["message"].startswith("ill-posed: ")
        assert isinstance(diagnostic["line"], int) and diagnostic["line"] > 0


@pytest.mark.xfail(strict=True, reason="the nesting limit counts a flat sum's left-deep AST: a "
                   "sum of 120 terms is rejected as 'nested more than 100 levels deep'")
def test_flat_sum_of_many_terms_is_not_too_deep(tmp_path):
    """The flip side of the nesting limit: a long but flat expression is fine."""
    text = (REPO_ROOT / "networks" / "listings" / "example1.yaml").read_text(encoding="utf-8")
    assert "stiffness: K," in text
    path = tmp_path / "long_sum.yaml"
    path.write_text(text.replace("stiffness: K,", "stiffness: " + " + ".join(["K/120"] * 120) + ","),
                    encoding="utf-8")
    run = run_cli(path)
    assert run.returncode == 0, run.stderr
