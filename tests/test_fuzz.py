"""Fuzzing `check`: random mutations of the bundled networks, and random text.

Whatever the input, checking a file must end in a report (passed, or located
errors), never in an internal error.  The work is bounded by the limits the code
enforces (tested one by one in test_loader, test_expr and test_bad_files), not by
a clock.  The case counts scale with the Hypothesis profile (``conftest.py``):
about 600 fixed cases by default, twenty times as many fresh ones with
``pytest --hypothesis-profile=long tests/test_fuzz.py``.
"""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fingerlike_cli.check import check_file
from fingerlike_cli.resources import bundled_networks

SOURCES = {p.stem if p.parent.name == "networks" else f"listings/{p.stem}": p.read_text()
           for p in bundled_networks()}
SMALL = [name for name in SOURCES if "buchner" not in name]  # fast to solve when still valid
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
    report = check_file(str(path))  # must not raise: every problem is a diagnostic
    for d in report.diagnostics:
        assert d.severity in ("error", "warning") and d.message
        if "internal error" in d.message or "bug in fingerlike" in d.message:
            pytest.fail(f"internal error on:\n{text}\n{d.format()}")
    return report


def cases(share: float) -> settings:
    """``share`` times the profile's budget of examples (100 by default, 2000 long)."""
    return settings(max_examples=max(1, round(share * settings.default.max_examples)))


@cases(3)
@given(name=st.sampled_from(SMALL), data=st.data())
def test_mutated_networks_never_crash_check(tmp_path, name, data):
    checked(tmp_path, mutate(SOURCES[name], data))


@cases(2)
@given(text=st.text(max_size=300))
def test_random_text_never_crashes_check(tmp_path, text):
    checked(tmp_path, text)


@cases(1)
@given(data=st.binary(max_size=200))
def test_random_bytes_never_crash_check(tmp_path, data):
    path = tmp_path / "fuzz.yaml"
    path.write_bytes(data)
    check_file(str(path))
