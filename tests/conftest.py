"""Shared test set-up: the Hypothesis profiles that size the fuzz tests.

``default`` (what ``pytest`` runs): a fixed, derandomized budget, the same cases on
every run and every machine, small enough for the README's test command.
``long`` (what ``.ci/run`` adds after it): five times the cases, freshly random each
run.  Choose one with ``pytest --hypothesis-profile=long`` (or the environment
variable ``HYPOTHESIS_PROFILE``); the fuzz tests scale their case counts from it.

The fixtures ``listing_network`` and ``listing_torques``: the paper's bundled listings
(``networks/listings/``) loaded and solved, each once a session, for tests of several
folders.  A folder's own fixtures are in its ``conftest.py``; plain helpers the tests
import by name are in ``tests/helpers/``.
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
