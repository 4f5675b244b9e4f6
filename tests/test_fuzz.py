"""Fuzzing `check`: random mutations of the bundled networks, and random text.

Whatever the input, checking a file must end in a report (passed, or located
errors), never in an internal error, and within a time bound.  The case
counts are sized for CI (a few thousand cases, well under a minute).
"""

import time

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fingerlike_cli.check import check_file
from fingerlike_cli.resources import bundled_networks

SOURCES = {p.stem if p.parent.name == "networks" else f"listings/{p.stem}": p.read_text()
           for p in bundled_networks()}
SMALL = [name for name in SOURCES if "buchner" not in name]  # fast to solve when still valid
TIME_LIMIT = 10.0  # seconds for one file, however hostile
YAML_CHARS = st.sampled_from(list(":-[]{}&*!|>'\"#,? \n\t") + list("abxf019_.()=+*/"))


def mutate(text: str, data) -> str:
    """A few random edits of the kinds people (and fuzzers) make."""
    lines = text.splitlines()
    for _ in range(data.draw(st.integers(1, 4))):
        kind = data.draw(st.sampled_from(["delete", "duplicate", "swap", "char", "insert",
                                          "truncate", "replace_token"]))
        if not lines:
            break
        i = data.draw(st.integers(0, len(lines) - 1))
        if kind == "delete":
            del lines[i]
        elif kind == "duplicate":
            lines.insert(i, lines[i])
        elif kind == "swap":
            j = data.draw(st.integers(0, len(lines) - 1))
            lines[i], lines[j] = lines[j], lines[i]
        elif kind == "char" and lines[i]:
            k = data.draw(st.integers(0, len(lines[i]) - 1))
            lines[i] = lines[i][:k] + data.draw(YAML_CHARS) + lines[i][k + 1:]
        elif kind == "insert":
            lines.insert(i, data.draw(st.text(alphabet=YAML_CHARS, max_size=40)))
        elif kind == "truncate":
            lines = lines[:i]
        elif kind == "replace_token":
            token = data.draw(st.sampled_from(["b1", "n1", "K", "theta", "F1", "0", "between",
                                               "from", "type", "force", "spring", "x(", "**"]))
            lines[i] = lines[i].replace(token, data.draw(st.sampled_from(
                ["b2", "n9", "KK", "9**9**9", "x(b1)", "", "law", "1e400", "(", "sin(", "é"])), 1)
    return "\n".join(lines) + "\n"


def checked(tmp_path, text: str):
    path = tmp_path / "fuzz.yaml"
    path.write_bytes(text.encode("utf-8", errors="surrogatepass"))
    start = time.perf_counter()
    report = check_file(str(path))  # must not raise: every problem is a diagnostic
    assert time.perf_counter() - start < TIME_LIMIT
    for d in report.diagnostics:
        assert d.severity in ("error", "warning") and d.message
        if "internal error" in d.message or "bug in fingerlike" in d.message:
            pytest.fail(f"internal error on:\n{text}\n{d.format()}")
    return report


FUZZ = settings(max_examples=1500, deadline=None, database=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow, HealthCheck.data_too_large])


@FUZZ
@given(name=st.sampled_from(SMALL), data=st.data())
def test_mutated_networks_never_crash_check(tmp_path, name, data):
    checked(tmp_path, mutate(SOURCES[name], data))


@settings(max_examples=1000, deadline=None, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(text=st.text(max_size=300))
def test_random_text_never_crashes_check(tmp_path, text):
    checked(tmp_path, text)


@settings(max_examples=300, deadline=None, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(data=st.binary(max_size=200))
def test_random_bytes_never_crash_check(tmp_path, data):
    path = tmp_path / "fuzz.yaml"
    path.write_bytes(data)
    check_file(str(path))
