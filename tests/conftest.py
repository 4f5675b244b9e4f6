"""Shared test set-up: the Hypothesis profiles that size the fuzz tests.

``default`` (what ``pytest`` runs): a fixed, derandomized budget, the same cases on
every run and every machine, small enough for the README's test command.
``long`` (what ``.ci/run`` adds after it): five times the cases, freshly random each
run.  Choose one with ``pytest --hypothesis-profile=long`` (or the environment
variable ``HYPOTHESIS_PROFILE``); the fuzz tests scale their case counts from it.

The fixtures ``listing_network`` and ``listing_torques``: the paper's bundled listings
(``networks/listings/``) loaded and solved, each once a session; ``hood``: the nonlinear
hood, a file written once a module.  Plain helpers the tests import by name are in
``tests/helpers/``.
"""

import functools
import os

import pytest
from hypothesis import HealthCheck, settings

_QUIET = [HealthCheck.function_scoped_fixture, HealthCheck.too_slow, HealthCheck.data_too_large]

settings.register_profile("default", max_examples=100, derandomize=True, database=None,
                          deadline=None, suppress_health_check=_QUIET)
settings.register_profile("long", max_examples=500, derandomize=False, database=None,
                          deadline=None, suppress_health_check=_QUIET)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


@pytest.fixture(scope="session")
def listing_network():
    """``listing_network(name)``: the bundled listing ``name`` as a Network, loaded once."""
    from fingerlike_cli.network.model import load_network
    from helpers.listings import listing_path

    return functools.cache(lambda name: load_network(str(listing_path(name))))


@pytest.fixture(scope="session")
def listing_torques(listing_network):
    """``listing_torques(name)``: the actuator torques of the listing ``name``, solved once."""
    from fingerlike_cli.solver.torques import actuator_torques

    return functools.cache(lambda name: actuator_torques(listing_network(name)))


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
