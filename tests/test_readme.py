"""The README's network example is a complete file that solves to its own `expect:`."""

import re
from pathlib import Path

from fingerlike_cli.expectations import compare_expectation
from fingerlike_cli.loader import load_text
from fingerlike_cli.model import build_network
from fingerlike_cli.torques import actuator_torques

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_network_example_solves_to_its_expectation():
    blocks = re.findall(r"```yaml\n(.*?)```", README.read_text(encoding="utf-8"), flags=re.S)
    assert blocks, "the README shows no network file"
    network = build_network(load_text(blocks[0], "README.md"), "README.md")
    assert network.expect is not None
    assert compare_expectation(network, actuator_torques(network)) == []


def test_readme_shows_the_two_setup_commands():
    text = README.read_text(encoding="utf-8")
    assert "pip install . && fingerlike solve buchner" in text
    assert "pip install '.[test]' && pytest" in text


def test_readme_lists_every_dependency_pip_installs():
    pyproject = (README.parent / "pyproject.toml").read_text()  # no tomllib on Python 3.10
    lists = re.findall(r"^(?:dependencies|test) = \[(.*?)\]", pyproject, flags=re.S | re.M)
    wanted = [name for block in lists for name in re.findall(r'"([A-Za-z0-9_.-]+)', block)]
    assert "matplotlib" in wanted and "hypothesis" in wanted
    setup = README.read_text(encoding="utf-8").split("## A tour")[0].lower()
    for requirement in wanted:
        name = requirement.lower()
        assert name in setup, f"the README's set-up does not name {name}"


def test_ci_runs_the_readme_test_command_and_the_long_fuzz_run():
    ci = (README.parent / ".ci" / "run").read_text()
    assert "pip install '.[test]' && pytest\n" in ci
    assert "--hypothesis-profile=long tests/test_fuzz.py" in ci
    assert "pytest --hypothesis-profile=long tests/test_fuzz.py" in README.read_text()
