"""Networks several test files share: which bundled ones are affine; the figure-10 hook.

A network with nonlinear laws has no symbolic G(θ) and S(θ) (section 3.4): it is
exported by nobody and checked through its linearized network; the tests that run
every bundled network through the symbolic path take :func:`affine_bundled`.
``tests/solver/test_nonlinear.py`` checks that :data:`NONLINEAR_BUNDLED` names exactly the
bundled networks with nonlinear laws.

:data:`HOOK` is the memo's figure-10 hook (both ends of a loop on one side, appendix A),
the case of ``tests/solver/test_graph.py`` and, in pulley form, of
``tests/network/test_pulley.py``.
"""

from fingerlike_cli.core.resources import bundled_networks

NONLINEAR_BUNDLED = ("buchner_toe",)


def affine_bundled() -> list:
    """The bundled network files whose laws are all affine."""
    return [p for p in bundled_networks() if p.stem not in NONLINEAR_BUNDLED]


HOOK = """
    fingerlike: 1
    name: hook
    configuration: [theta]
    inputs: [F]
    parameters: {R: {}, K2: {}, K3: {}}
    nodes:
      o: reference
      h: {actuator: [[b1], [b2, b3]]}   # both ends of the loop on one side: the hook
      p: {actuator: [[b2], [b3]]}       # the cable passes round p
    branches:
      b1: {type: force, value: F, between: [o, h], cable: true}
      b2: {type: spring, stiffness: K2, between: [h, p]}
      b3: {type: spring, stiffness: K3, between: [p, h]}
    geometry:
      loops: {b3: R*theta}              # the pulley's directed distance C(theta)
    """
