"""Fuzzing `check`: random mutations of the bundled networks, and random text.

Whatever the input, checking a file must end in a report (passed, or located
errors), never in an internal error.  The work is bounded by the limits the code
enforces (tested one by one in test_loader, test_expr and test_bad_files), not by
a clock.  The case counts scale with the Hypothesis profile (``conftest.py``):
about 700 fixed cases by default, five times as many fresh ones with
``pytest --hypothesis-profile=long tests/test_fuzz.py``.
"""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fingerlike_cli.check import check_file
from fingerlike_cli.core.resources import bundled_networks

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
    """``share`` times the profile's budget of examples (100 by default, 500 long)."""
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


# -- hostile files of the security review, grown from a small bundled network --------------

EXAMPLE1 = SOURCES["example1"]
PARAMETER_LINE = "  R1: {description: moment arm of the upper tendon}"
LENGTH_LINE = "  P1: R1*theta + L1"
assert PARAMETER_LINE in EXAMPLE1 and LENGTH_LINE in EXAMPLE1
SUMMANDS = ["theta", "R1", "L1", "R2", "K", "1"]
LOOK_ALIKES = {"R": ["\uff32", "\u0280"], "t": ["\uff54", "\u0442"], "e": ["\u0435", "\uff45"],
               "1": ["\uff11", "\u0661"], "L": ["\uff2c"], "h": ["\u04bb"]}


@st.composite
def nested_power(draw) -> str:
    base = " + ".join(draw(st.lists(st.sampled_from(SUMMANDS), min_size=1, max_size=6)))
    text = f"({base})"
    for _ in range(draw(st.integers(1, 3))):
        # negative powers only to -16: a fraction with (3 terms)**-63 is within the limits
        # but costs the solver's fraction field ~25 s (see the hostile-files report)
        text = f"({text}**{draw(st.integers(-16, 70))})"
    return text


@st.composite
def doubling_definitions(draw) -> tuple:
    """D1: theta + 1, then each D_i uses D_(i-1) twice: the written-out size doubles."""
    step = draw(st.sampled_from(["{d}*{d} + theta", "sin({d})*cos({d})", "{d}*({d} + 1)",
                                 "({d} + R1)**2 - {d}"]))
    count = draw(st.integers(2, 60))
    if step.startswith("sin") and 7 <= count <= 15:  # within the limits, but its derivative
        count = draw(st.sampled_from([6, 16]))  # grows 3x a level: D11 takes minutes
    lines = ["  D1: theta + 1"] + [f"  D{i}: " + step.format(d=f"D{i - 1}")
                                   for i in range(2, count + 1)]
    return "\n".join(lines), f"D{count}"


ODD_VALUES = st.one_of(
    st.sampled_from(["[1, 2]", "{a: 1}", "[]", "2001-12-14", "2001-12-14T21:59:43Z",
                     "0x10", "0o17", "0b101", "1_000", "1e400", "-1e400", "exp(1000)",
                     "exp(exp(exp(exp(1e400))))", "sinh(exp(1e3))", ".nan", ".inf", "-.inf",
                     "nan", "inf", "'nan'", "\"inf\"", "NaN", "1:30", "=",
                     "10**4000", "10**4500", "2**13001"]),
    st.tuples(st.sampled_from(["", "-"]), st.integers(309, 6000)).map(lambda t: t[0] + "7" * t[1]),
    st.integers(1, 12).map(lambda n: "exp(" * n + "1e400" + ")" * n),
)


@st.composite
def look_alike(draw) -> str:
    """The length P1 with one character of a name replaced by a look-alike."""
    expression = "R1*theta + L1"
    spots = [i for i, c in enumerate(expression) if c in LOOK_ALIKES]
    i = draw(st.sampled_from(spots))
    return expression[:i] + draw(st.sampled_from(LOOK_ALIKES[expression[i]])) + expression[i + 1:]


@st.composite
def hostile_network(draw) -> tuple:
    """(the text of a hostile variant of example1, whether it must have an error)."""
    kind = draw(st.sampled_from(["power", "definitions", "value", "look-alike"]))
    if kind == "power":
        return EXAMPLE1.replace(LENGTH_LINE, f"  P1: {draw(nested_power())}*theta + L1"), False
    if kind == "definitions":
        lines, last = draw(doubling_definitions())
        text = EXAMPLE1.replace(LENGTH_LINE, f"{lines}\n  P1: R1*{last} + L1")
        return text, False
    if kind == "value":
        value = draw(ODD_VALUES)
        flow = draw(st.booleans())
        line = f"  R1: {{value: {value}}}" if flow and not value.startswith("!!") else \
            f"  R1: {value}"
        return EXAMPLE1.replace(PARAMETER_LINE, line), True
    return EXAMPLE1.replace(LENGTH_LINE, f"  P1: {draw(look_alike())}"), True


@cases(1)
@given(case=hostile_network())
def test_hostile_networks_end_in_located_errors(tmp_path, case):
    text, must_fail = case
    report = checked(tmp_path, text)
    if must_fail:
        assert report.errors, text
        assert all(d.location is not None and d.location.line > 0 for d in report.errors)
