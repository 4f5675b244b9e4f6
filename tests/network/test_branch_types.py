"""The table of branch types is the one place a type is defined: a new one is one entry.

The test adds a type the file format does not have, a *compliance* (x = c·f, a spring
given by its compliance), to the table alone, and shows that every part of the tool
takes it: reading a file (keys, required keys, the law), where θ may appear, the JSON
Schema, the solve (the same G and S as the spring it stands for), and the drawing.
"""

import pytest

from fingerlike_cli import api
from fingerlike_cli.network.branch_types import BRANCH_TYPES, BranchType
from fingerlike_cli.errors import NetworkError
from fingerlike_cli.network.loader import load_text
from fingerlike_cli.network.model import build_network

COMPLIANCE = BranchType(
    "compliance", ("compliance",), (), "compliance",
    residual=lambda x, f, e: x - e["compliance"] * f,
    configuration_rule=lambda own, law, exprs, depends: (
        ("a compliance may not depend on the configuration", None)
        if depends(exprs["compliance"]) else None),
    diagram="law", summary="a spring given by its compliance: x = compliance·f")

SPRING = "b3: {type: spring, stiffness: K, between: [n3, n4]}"


@pytest.fixture
def with_compliance(monkeypatch):
    monkeypatch.setitem(BRANCH_TYPES, "compliance", COMPLIANCE)


def example1(replacement: str):
    path, _ = api.locate("example1")
    source = open(path, encoding="utf-8").read()
    assert SPRING in source
    return source.replace(SPRING, replacement)


def test_a_new_type_in_the_table_reads_solves_and_draws(with_compliance):
    spring = api.solve(build_network(load_text(example1(SPRING), "s.yaml"), "s.yaml"))
    text = example1("b3: {type: compliance, compliance: 1/K, between: [n3, n4]}")
    network = build_network(load_text(text, "c.yaml"), "c.yaml")
    compliance = api.solve(network)
    assert (compliance.G - spring.G).applyfunc(lambda e: e.simplify()).is_zero_matrix
    assert (compliance.S - spring.S).applyfunc(lambda e: e.simplify()).is_zero_matrix
    assert "b3" in api.drawing(network) and "law" in api.drawing(network)


def test_a_new_type_gets_the_key_checks_and_the_schema(with_compliance):
    import jsonschema
    import yaml

    bad = example1("b3: {type: compliance, stiffness: K, between: [n3, n4]}")
    with pytest.raises(NetworkError) as info:
        build_network(load_text(bad, "c.yaml"), "c.yaml")
    messages = [d.message for d in info.value.diagnostics]
    assert "`stiffness` is not a key of a `compliance` branch (it belongs to `spring`)" in messages
    assert "branch `b3` (compliance) is missing `compliance`" in messages
    schema = api.schema()

    good = yaml.safe_load(example1("b3: {type: compliance, compliance: 1/K, between: [n3, n4]}"))
    jsonschema.validate(good, schema)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(yaml.safe_load(bad), schema)


def test_a_new_types_configuration_rule_is_applied(with_compliance):
    text = example1("b3: {type: compliance, compliance: theta/K, between: [n3, n4]}")
    with pytest.raises(NetworkError) as info:
        build_network(load_text(text, "c.yaml"), "c.yaml")
    assert [d.format() for d in info.value.diagnostics] == [
        "c.yaml:32:38: error: branch `b3`: a compliance may not depend on the configuration"]


def test_without_the_entry_the_type_is_unknown():
    text = example1("b3: {type: compliance, compliance: 1/K, between: [n3, n4]}")
    with pytest.raises(NetworkError, match="unknown branch type `compliance`"):
        build_network(load_text(text, "c.yaml"), "c.yaml")
