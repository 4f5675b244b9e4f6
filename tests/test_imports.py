"""The package's import graph: modules import along the data path, never in a circle.

Data flows load → graph → tableau → solve → torques → analysis/export (see
docs/development.md), so a module imports only modules upstream of it.  Every import counts,
at the top of a module and inside its functions alike: a deferred import keeps
start-up cheap, but it is still a dependency, and a circle of them means two
modules own one concern.
"""

import ast
import subprocess
import sys
from pathlib import Path


import fingerlike_cli

PACKAGE = "fingerlike_cli"
SOURCE = Path(fingerlike_cli.__file__).parent


def _module_name(path: Path) -> str:
    return PACKAGE if path.stem == "__init__" else f"{PACKAGE}.{path.stem}"


MODULES = {_module_name(p): p for p in sorted(SOURCE.glob("*.py"))}


def imported_modules(path: Path) -> set:
    """The package's modules that the module at ``path`` imports, anywhere in its body.

    ``import fingerlike_cli.x``, ``from fingerlike_cli.x import y``, ``from .x import y``,
    ``from . import x`` and ``from fingerlike_cli import x`` all name ``fingerlike_cli.x``;
    ``from . import __version__`` names the package itself.
    """
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name == PACKAGE or alias.name.startswith(PACKAGE + "."):
                    found.add(alias.name)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                assert node.level == 1, f"{path.name}: no subpackages to import from"
                base = PACKAGE + (f".{node.module}" if node.module else "")
            elif node.module == PACKAGE or (node.module or "").startswith(PACKAGE + "."):
                base = node.module
            else:
                continue
            if base == PACKAGE:  # from . import x: a module, or a name of __init__
                for alias in node.names:
                    name = f"{PACKAGE}.{alias.name}"
                    found.add(name if name in MODULES else PACKAGE)
            else:
                found.add(base)
    found.discard(_module_name(path))
    return found


def import_graph() -> dict:
    graph = {name: imported_modules(path) for name, path in MODULES.items()}
    for name, targets in graph.items():
        unknown = targets - set(MODULES)
        assert not unknown, f"{name} imports modules that do not exist: {sorted(unknown)}"
    return graph


def find_cycle(graph: dict):
    """One cycle [a, b, ..., a] of the directed graph, or None (depth first, iterative)."""
    state = {}  # node -> "open" while on the stack, "done" after
    for root in sorted(graph):
        if root in state:
            continue
        stack = [(root, iter(sorted(graph[root])))]
        state[root] = "open"
        while stack:
            node, children = stack[-1]
            child = next(children, None)
            if child is None:
                state[node] = "done"
                stack.pop()
            elif state.get(child) == "open":
                path = [n for n, _ in stack]
                return path[path.index(child):] + [child]
            elif child not in state:
                state[child] = "open"
                stack.append((child, iter(sorted(graph[child]))))
    return None


def test_the_walk_sees_every_form_of_import(tmp_path):
    sample = tmp_path / "sample.py"
    sample.write_text(
        "from . import api, __version__\n"
        "from .model import Network\n"
        "import fingerlike_cli.graph\n"
        "from fingerlike_cli.tableau import build_tableau\n"
        "from fingerlike_cli import solve\n"
        "import os\n"
        "def later():\n"
        "    from .torques import actuator_torques\n"
        "    import fingerlike_cli.draw as draw\n", encoding="utf-8")
    assert imported_modules(sample) == {
        PACKAGE, f"{PACKAGE}.api", f"{PACKAGE}.model", f"{PACKAGE}.graph",
        f"{PACKAGE}.tableau", f"{PACKAGE}.solve", f"{PACKAGE}.torques", f"{PACKAGE}.draw"}


def test_cycle_finder_reports_the_cycle():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b", "c"}, "b": {"c"}, "c": set()}) is None


def test_the_import_graph_has_no_cycle():
    cycle = find_cycle(import_graph())
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def test_loading_a_network_imports_no_numerics():
    """The model holds the mechanism's data; the dynamics (NumPy, lambdify) load when used."""
    code = ("import sys, fingerlike_cli.model; print(sorted(m for m in ('numpy', "
            "'sympy.utilities.lambdify', 'fingerlike_cli.mechanics', 'fingerlike_cli.numeric') "
            "if m in sys.modules))")
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True, cwd=SOURCE.parent).stdout.strip()
    assert loaded == "[]"


CLI_MAY_IMPORT = {PACKAGE, f"{PACKAGE}.api", f"{PACKAGE}.errors", f"{PACKAGE}.printing",
                  f"{PACKAGE}.render", f"{PACKAGE}.plots"}  # the API, and how results print
MAX_COMMAND_LINES = 16  # a command: parse, one or two api calls, print


def test_cli_imports_only_the_api_errors_and_rendering():
    extra = imported_modules(MODULES[f"{PACKAGE}.cli"]) - CLI_MAY_IMPORT
    assert not extra, f"cli.py imports library modules: {sorted(extra)}"


def test_every_command_body_is_short():
    import ast

    tree = ast.parse(MODULES[f"{PACKAGE}.cli"].read_text(encoding="utf-8"))
    commands = [node for node in tree.body if isinstance(node, ast.FunctionDef)
                and any("command" in ast.unparse(d) for d in node.decorator_list)]
    assert len(commands) >= 10
    for node in commands:
        body = node.body[1:] if ast.get_docstring(node) else node.body
        lines = body[-1].end_lineno - body[0].lineno + 1
        assert lines <= MAX_COMMAND_LINES, f"`{node.name}` is {lines} lines long"
