"""Plain helper code the tests import by name (``from helpers.listings import ...``).

Fixtures live in ``conftest.py`` files (``tests/conftest.py`` for those of several
folders, a folder's own for its own); what is here is needed where a fixture cannot
reach: in ``parametrize`` lists and module-level tables built at collection, in shared
constants and networks, and in assertion helpers and Hypothesis strategies.  No test
file imports another: what two of them share is here.  ``helpers.paths`` says where the
repository and the test data are, whatever a test file's folder.

pytest's default (``prepend``) import mode puts ``tests/`` on ``sys.path`` when it
imports ``tests/conftest.py`` (which has no package), before any test module of any
folder: that makes ``helpers`` (and ``benchmarks``) importable from every folder, with
pytest-xdist's workers too.  The test folders have no ``__init__.py``, so each test
module is imported by its basename: basenames must be unique across folders
(``tests/test_layout.py`` checks it, and that no test file imports another).
"""
