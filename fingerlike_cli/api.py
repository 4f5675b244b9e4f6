"""The library's front door: load a network, solve it, evaluate it.

Everything the CLI does is available here for Python users::

    from fingerlike_cli import api
    network = api.load("buchner")          # a path or a bundled name
    result = api.solve(network)            # G, S (Theorem 2), the solution (Lemma 1)
    result.G, result.S, result.solution.f
    api.evaluate(result, phi1=0.1, phi2=0.2, phi3=0.3)
    metrics = api.workspace(result)        # section 4.4's design metrics on a grid
    motion = api.follow(result)            # forces along the memo's 1 s motion
    motion.torque, motion.min_norm, motion.nonnegative, motion.sensitivity
    dynamics = api.dynamics("buchner")     # M(θ), C(θ, θ̇), N(θ) of Corollary 1
    dynamics.M, dynamics.C, dynamics.N, dynamics.velocities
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


def dynamics(network: Network | str):
    """M(θ), C(θ, θ̇), N(θ) of the network's `mechanism:` (:class:`~fingerlike_cli.mechanics.Dynamics`).

    Rows and columns follow the file's `configuration` (the rows of G and S);
    ``velocities`` are the θ̇ symbols of C.  A network without a `mechanism:` section
    raises :class:`~fingerlike_cli.errors.EvaluationError`, located at the file.
    """
    from .dynamics import network_dynamics

    if isinstance(network, str):
        network = load(network)
    return network_dynamics(network)


def evaluate(torques, **values) -> dict:
    """G and S as floats at ``values`` (names to numbers); missing ones come from the file."""

    from .numeric import evaluate as evaluate_matrix

    network = torques.network
    exact = {name: _exact(value) for name, value in values.items()}
    return {"G": evaluate_matrix(torques.G, network, exact),
            "S": [row[0] for row in evaluate_matrix(torques.S, network, exact)]}


def workspace(torques, ranges=None, points: int = 9, **values):
    """Workspace metrics (:class:`~fingerlike_cli.analysis.WorkspaceMetrics`) on a grid.

    ``ranges``: (low, high) per configuration variable; default the links' `range`.
    """
    from .analysis import workspace_metrics
    from .numeric import parse_ranges

    if ranges is None:
        ranges = parse_ranges(None, torques.network)
    return workspace_metrics(torques, ranges, points, {k: _exact(v) for k, v in values.items()})


def follow(torques, trajectory=None, bounds=None, **values):
    """Torques and inputs along a motion (:class:`~fingerlike_cli.motion.MotionForces`).

    ``trajectory``: a :class:`~fingerlike_cli.trajectory.Trajectory`, a ``--trajectory``
    text (``"flex-extend:duration=2"``), or None for the memo's 1 s flex-then-extend.
    """
    from .motion import default_amplitudes, follow as follow_motion
    from .trajectory import parse_spec

    network = torques.network
    if trajectory is None or isinstance(trajectory, str):
        trajectory = parse_spec(trajectory or "flex-extend", network.configuration,
                                default_amplitudes(network))
    return follow_motion(torques, trajectory, {k: _exact(v) for k, v in values.items()}, bounds)


def _exact(value):
    """A real number (Python, NumPy or SymPy) as an exact SymPy number.

    A float is taken at its shortest decimal repr (0.1 is 1/10), so NumPy's float64
    and float32 give what they print; a non-finite or non-real value is a ValueError.
    """
    import math
    import numbers

    import sympy

    if isinstance(value, sympy.Basic):
        if value.free_symbols or value.is_real is not True or not value.is_finite:
            raise ValueError(f"expected a finite real number, not {value}")
        return value
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"expected a real number, not {value!r}")
    if isinstance(value, numbers.Integral):
        return sympy.Integer(int(value))
    if isinstance(value, numbers.Rational):  # fractions.Fraction
        return sympy.Rational(int(value.numerator), int(value.denominator))
    if not math.isfinite(float(value)):
        raise ValueError(f"expected a finite real number, not {value}")
    try:  # str, not repr: NumPy 2's repr is `np.float64(0.5)`, its str `0.5`
        return sympy.Rational(str(value))
    except (TypeError, ValueError):
        return sympy.Rational(repr(float(value)))
