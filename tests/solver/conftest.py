"""Fixtures of the solver's tests: ``hood``, the nonlinear hood (``test_nonlinear.py``,
``test_uniqueness.py``)."""

import pytest


@pytest.fixture(scope="module")
def hood(tmp_path_factory):
    """hood_split with nonlinear bands, the parameters given values in the file."""
    from helpers.nonlinear import VALUES
    from helpers.paths import REPO_ROOT

    text = (REPO_ROOT / "networks" / "hood_split.yaml").read_text(encoding="utf-8")
    text = text[:text.index("\nexpect:")] + "\n"
    text = text.replace(
        "  b2: {type: spring, stiffness: Ka, rest_length: rc, between: [s, na], label: central slip spring}",
        "  b2: {type: tendon, stiffness: Ka, slack_length: rc, toe_length: tc, between: [s, na]}")
    text = text.replace(
        "  b4: {type: spring, stiffness: Kb, rest_length: rl, between: [s, nb], label: lateral band spring}",
        '  b4: {type: law, law: "f() == Kb*tb*(exp((x() - rl)/tb) - 1)", between: [s, nb]}')
    text = text.replace(
        "  b7: {type: spring, stiffness: Ko, rest_length: ro, between: [base, h], label: oblique retinacular ligament}",
        "  b7: {type: tendon, stiffness: Ko, slack_length: ro, toe_length: to, between: [base, h]}")
    lines = []
    for line in text.splitlines():
        name = line.strip().split(":")[0]
        if name in VALUES and "unit:" in line:
            line = line.replace("{unit:", f"{{value: {VALUES[name]}, unit:")
        lines.append(line)
    params = "parameters:\n" + "".join(
        f"  {n}: {{value: {VALUES[n]}, unit: m}}\n" for n in ("tc", "tb", "to"))
    text = "\n".join(lines).replace("parameters:\n", params, 1) + "\n"
    path = tmp_path_factory.mktemp("hood") / "hood_nl.yaml"
    path.write_text(text, encoding="utf-8")
    return path
