"""Shared test set-up: the Hypothesis profiles that size the fuzz tests.

``default`` (what ``pytest`` runs): a fixed, derandomized budget, the same cases on
every run and every machine, small enough for the README's test command.
``long`` (what ``.ci/run`` adds after it): five times the cases, freshly random each
run.  Choose one with ``pytest --hypothesis-profile=long`` (or the environment
variable ``HYPOTHESIS_PROFILE``); the fuzz tests scale their case counts from it.
"""

import os

from hypothesis import HealthCheck, settings

_QUIET = [HealthCheck.function_scoped_fixture, HealthCheck.too_slow, HealthCheck.data_too_large]

settings.register_profile("default", max_examples=100, derandomize=True, database=None,
                          deadline=None, suppress_health_check=_QUIET)
settings.register_profile("long", max_examples=500, derandomize=False, database=None,
                          deadline=None, suppress_health_check=_QUIET)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))
