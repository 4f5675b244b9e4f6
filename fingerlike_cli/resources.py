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
    installed = Path(__file__).resolve().parent / name
    if installed.is_dir():
        return installed
    return Path(__file__).resolve().parent.parent / name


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
