"""Bundled files: the example networks (and, later, templates) shipped with the package.

In an installed wheel they live inside the package (``fingerlike_cli/networks``);
in a source checkout they are the top-level ``networks/`` folder.  A NETWORK
argument that is not an existing file is looked up here by name: the
undirected networks first, then the paper's listings (``networks/listings/``).
"""

from __future__ import annotations

from pathlib import Path


def bundled_directory(name: str) -> Path:
    """The folder of bundled ``name`` files (``networks`` or ``templates``)."""
    package = Path(__file__).resolve().parents[1]  # fingerlike_cli/, above core/
    installed = package / name
    if installed.is_dir():
        return installed
    return package.parent / name


def bundled_networks() -> list[Path]:
    """Every bundled network file, undirected ones first, then the listings."""
    root = bundled_directory("networks")
    return sorted(root.glob("*.yaml")) + sorted((root / "listings").glob("*.yaml"))


def is_file(path) -> bool:
    """Whether ``path`` names a file; False for a name the system refuses (too long, say),
    which the reader then reports as a located error."""
    try:
        return Path(path).is_file()
    except (OSError, ValueError):
        return False


def find_network(argument: str) -> tuple[str, bool]:
    """(path, is_bundled) for a NETWORK argument: a file, or the name of a bundled network."""
    if is_file(argument):
        return argument, False
    name = argument[:-5] if argument.endswith(".yaml") else argument
    root = bundled_directory("networks")
    for candidate in (root / f"{name}.yaml", root / "listings" / f"{name}.yaml"):
        if is_file(candidate) and candidate.resolve().is_relative_to(root.resolve()):
            return str(candidate), True
    return argument, False


def bundled_names() -> list[str]:
    """The names of the bundled networks, as `fingerlike examples` lists them."""
    root = bundled_directory("networks")
    return [path.relative_to(root).with_suffix("").as_posix() for path in bundled_networks()]


def missing_network(argument: str) -> str:
    """What to say about a NETWORK that is neither a file nor a bundled network's name.

    An argument that could be a name (``exampel1``, ``listings/exampel1.yaml``) is
    answered with the closest bundled name and `fingerlike examples`; a path elsewhere
    only with the system's "no such file".
    """
    from ..errors import closest

    name = argument[:-5] if argument.endswith(".yaml") else argument
    if "/" in name.removeprefix("listings/") or "\\" in name:
        return "cannot read the file: No such file or directory"
    match = closest(name, bundled_names())
    guess = f"; did you mean `{match}`?" if match else ""
    return (f"no such file, and no bundled network is called `{name}`{guess} "
            "(`fingerlike examples` lists the bundled networks)")
