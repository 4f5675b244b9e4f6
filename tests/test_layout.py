"""The tests' own layout: folders mirroring the package, no test file importing another.

``tests/core/`` … ``tests/interop/`` hold the tests of ``fingerlike_cli``'s subpackages of
the same names; end-to-end tests stay at the top of ``tests/``.  Besides those, only
``data/`` (inputs), ``helpers/`` (shared code, imported as ``helpers.x``) and
``benchmarks/`` (timings, run by hand) may be folders of ``tests/``.  What two test files
share is a helper or a fixture (``conftest.py``), never an import of one test file by
another.  The test folders have no ``__init__.py`` (pytest's ``prepend`` import mode
imports each test module by its basename), so basenames are unique.
"""

import ast

from helpers.paths import REPO_ROOT, TESTS

NOT_MIRRORS = {"data", "helpers", "benchmarks"}
PACKAGE = REPO_ROOT / "fingerlike_cli"


def suite_files():
    return sorted(p for p in TESTS.rglob("test_*.py")
                  if p.relative_to(TESTS).parts[0] not in NOT_MIRRORS)


def suite_folders():
    """Every folder of tests/ (at any depth) but data/, helpers/, benchmarks/, caches and
    hidden ones, relative to tests/."""
    found = []
    for path in sorted(TESTS.rglob("*")):
        parts = path.relative_to(TESTS).parts
        if not path.is_dir() or parts[0] in NOT_MIRRORS:
            continue
        if any(part == "__pycache__" or part.startswith(".") for part in parts):
            continue
        found.append(path.relative_to(TESTS))
    return found


def imported_test_modules(path) -> list:
    """``(line, name)`` of each import in ``path`` of a test module (``test_*``) or a conftest."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):  # `from test_x import …`, `from . import test_x`
            names = [node.module] if node.level == 0 else [alias.name for alias in node.names]
        else:
            continue
        found += [(node.lineno, name) for name in names
                  if any(part.startswith("test_") or part == "conftest" for part in name.split("."))]
    return found


def test_no_test_file_imports_another_test_file():
    files = suite_files()
    assert len(files) > 40  # the walk found the suite
    offenders = [f"{path.relative_to(TESTS)}:{line}: imports {name}"
                 for path in files for line, name in imported_test_modules(path)]
    assert not offenders, ("a test file imports another (share a helper in tests/helpers/ or a "
                           "fixture in conftest.py instead):\n" + "\n".join(offenders))


def test_every_test_folder_mirrors_a_subpackage():
    folders = suite_folders()
    assert folders, "the walk found no test folder"
    unmatched = [str(folder) for folder in folders
                 if not (PACKAGE / folder / "__init__.py").is_file()]
    assert not unmatched, (f"test folders with no subpackage of fingerlike_cli/ of that name: "
                           f"{unmatched} (tests/ may hold only the package's mirror and "
                           f"{sorted(NOT_MIRRORS)})")


def test_test_basenames_are_unique_and_test_folders_are_not_packages():
    files = suite_files()
    names = [p.name for p in files]
    twice = sorted({str(p.relative_to(TESTS)) for p in files if names.count(p.name) > 1})
    assert not twice, f"test files of one basename in two folders clash on import: {twice}"
    packages = [str(folder) for folder in [*suite_folders(), TESTS.relative_to(TESTS)]
                if (TESTS / folder / "__init__.py").exists()]
    assert not packages, f"test folders with an __init__.py (they have none): {packages}"
