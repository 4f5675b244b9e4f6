"""The library's front door: load a network, solve it, evaluate it.

Everything the CLI does is available here for Python users::

    from fingerlike_cli import api
    network = api.load("buchner")          # a path or a bundled name
    result = api.solve(network)            # G, S (Theorem 2), the solution (Lemma 1)
    result.G, result.S, result.solution.f
    api.evaluate(result, phi1=0.1, phi2=0.2, phi3=0.3)
"""

from __future__ import annotations

from .model import Network, load_network
from .resources import find_network


def load(network: str) -> Network:
    """Load a network file, or a bundled network by name (``buchner``, ``example1``)."""
    path, _ = find_network(network)
    return load_network(path)


def solve(network: Network | str):
    """Build the tableau, solve it and return :class:`~fingerlike_cli.torques.Torques`."""
    from .torques import actuator_torques

    if isinstance(network, str):
        network = load(network)
    return actuator_torques(network)


def evaluate(torques, **values) -> dict:
    """G and S as floats at ``values`` (names to numbers); missing ones come from the file."""
    import sympy

    from .numeric import evaluate as evaluate_matrix

    network = torques.network
    exact = {name: _exact(value) for name, value in values.items()}
    return {"G": evaluate_matrix(torques.G, network, exact),
            "S": [row[0] for row in evaluate_matrix(torques.S, network, exact)]}


def _exact(value):
    """A Python or SymPy number as an exact SymPy number (a float by its decimal repr)."""
    import sympy

    if isinstance(value, sympy.Basic):
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError(f"expected a number, not {value!r}")
    return sympy.Integer(value) if isinstance(value, int) else sympy.Rational(repr(value))
