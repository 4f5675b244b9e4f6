"""The bad-input corpus: every file in tests/data/bad/ must be rejected cleanly.

Each ``tests/data/bad/*.yaml`` is a small network (a copy of the appendix C
listing of example 1 or example 3) with one defect, and begins with one
``# expect: <line>`` comment per error the CLI must print, the file's path
written as ``{path}``.  ``fingerlike solve FILE`` runs in a process of its own (as a
user would run it: :mod:`helpers.cli_process`) and must:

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
import re
import subprocess
from dataclasses import dataclass
from pathlib import Path

import pytest

from helpers.cli_process import fingerlike
from helpers.paths import BAD_FILES, REPO_ROOT

TIMEOUT = 300  # seconds for one CLI run: a guard against hangs, not a speed test

EXPECT_PREFIX = "# expect: "
ERROR_LINE = re.compile(r"^\S.*?: error: ")
OTHER_ALLOWED_LINE = re.compile(r"^(    note: |\S.*?: warning: )")

# file stem -> why the current message is wrong (the file holds the message it should print)
XFAIL = {
}


@dataclass(frozen=True)
class Run:
    returncode: int
    stdout: str
    stderr: str


def run_cli(path: Path | str, *args: str) -> Run:
    """``fingerlike solve PATH ARGS...`` in a process of its own, from the repository root."""
    try:
        done = fingerlike("solve", str(path), *args, cwd=REPO_ROOT, timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        pytest.fail(f"`fingerlike solve {path}` did not finish within {TIMEOUT} s (a hang?)")
    return Run(done.returncode, done.stdout, done.stderr)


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
    for path in sorted(BAD_FILES.glob("*.yaml")):
        marks = ()
        if path.stem in XFAIL:
            marks = (pytest.mark.xfail(reason=XFAIL[path.stem], strict=True),)
        params.append(pytest.param(path, id=path.stem, marks=marks))
    return params


BAD_CASES = _bad_files()


@pytest.mark.parametrize("path", BAD_CASES)
def test_bad_file_is_rejected_with_located_errors(path):
    expected = expected_lines(path)
    assert expected, f"{path.name} has no `# expect:` line at the top"
    assert_rejected(path, expected)


def test_corpus_is_consistent():
    """Every XFAIL entry names a file, and every file's expectations name it by `{path}`."""
    stems = {p.stem for p in BAD_FILES.glob("*.yaml")}
    assert len(stems) >= 20
    assert set(XFAIL) <= stems, sorted(set(XFAIL) - stems)
    for path in BAD_FILES.glob("*.yaml"):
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


ILL_POSED = [p for p in BAD_CASES if p.values[0].stem.startswith("ill_posed_")]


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


def test_flat_sum_of_many_terms_is_not_too_deep(tmp_path):
    """The flip side of the nesting limit: a long but flat expression is fine."""
    text = (REPO_ROOT / "networks" / "listings" / "example1.yaml").read_text(encoding="utf-8")
    assert "stiffness: K," in text
    path = tmp_path / "long_sum.yaml"
    path.write_text(text.replace("stiffness: K,", "stiffness: " + " + ".join(["K/120"] * 120) + ","),
                    encoding="utf-8")
    run = run_cli(path)
    assert run.returncode == 0, run.stderr
