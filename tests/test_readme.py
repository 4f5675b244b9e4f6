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
