"""fingerlike: joint torques τ = G(θ)u + S(θ) of tendon- and cable-driven mechanisms.

The method is Deno, Murray, Pister and Sastry, *Finger-like biomechanical
robots* (UCB/ERL M89/16, 1992).  Importing this package is cheap: SymPy is
loaded only when a network is solved.  Start with :mod:`fingerlike_cli.api`.
"""

__version__ = "0.1.0"
