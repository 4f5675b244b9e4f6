"""Where things are, whatever folder of ``tests/`` a test file sits in.

``REPO_ROOT`` is the checkout (``networks/``, ``docs/``, ``pyproject.toml`` …);
``BAD_FILES`` is the bad-input corpus, ``tests/data/bad/``.  Tests take them from here
rather than from their own ``__file__``, so a test file's depth does not matter.
"""

from pathlib import Path

TESTS = Path(__file__).resolve().parents[1]  # tests/helpers/paths.py -> tests/
REPO_ROOT = TESTS.parent
BAD_FILES = TESTS / "data" / "bad"
