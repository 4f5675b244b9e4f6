"""Which bundled networks the symbolic exports and tree checks apply to.

A network with nonlinear laws has no symbolic G(θ) and S(θ) (section 3.4): it is
exported by nobody and checked through its linearized network; the tests that run
every bundled network through the symbolic path take :func:`affine_bundled`.
``tests/test_nonlinear.py`` checks that :data:`NONLINEAR_BUNDLED` names exactly the
bundled networks with nonlinear laws.
"""

from fingerlike_cli.core.resources import bundled_networks

NONLINEAR_BUNDLED = ("buchner_toe",)


def affine_bundled() -> list:
    """The bundled network files whose laws are all affine."""
    return [p for p in bundled_networks() if p.stem not in NONLINEAR_BUNDLED]
