"""The memo's functions where users import them: ``fingerlike_cli.torques``.

Theorem 2 and the Mathematica functions of appendix B.2 live in
:mod:`fingerlike_cli.solver.torques`; this module keeps their public names importable
from the place the README has always given.
"""

from .solver.torques import (  # noqa: F401
    Torques,
    actuator_torques,
    fingerlike_extensions,
    fingerlike_matrices,
    fingerlike_torques,
    network_tableau,
)

__all__ = ["Torques", "actuator_torques", "fingerlike_extensions", "fingerlike_matrices",
           "fingerlike_torques", "network_tableau"]
