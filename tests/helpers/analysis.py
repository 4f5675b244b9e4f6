"""Networks of the analyses' tests (tests/analyses/): example 1 at values, two tendons.

``EXAMPLE1``: example 1's parameter values, and :func:`example1_at` its numeric network
at an angle; :data:`TWO_TENDONS`, a two-joint network whose paths ``L1PATH`` and
``L2PATH`` a test fills in, read by :func:`network`.
"""

import textwrap

import sympy

from fingerlike_cli import api
from fingerlike_cli.analyses.analysis import numeric_network
from fingerlike_cli.network.loader import load_text
from fingerlike_cli.network.model import build_network

EXAMPLE1 = dict(R1="0.01", R2="0.012", R2p="0.001", K="2000", L1="0.3", L2="0.3")


def example1_at(theta):
    values = {k: sympy.Rational(v) for k, v in EXAMPLE1.items()}
    values["theta"] = sympy.Rational(str(theta))
    return numeric_network(api.solve("example1"), values)


def network(text):
    return build_network(load_text(textwrap.dedent(text), "c.yaml"), "c.yaml")


TWO_TENDONS = """
    fingerlike: 1
    name: two
    configuration: [q1, q2]
    inputs: [F1, F2]
    parameters: {a: 0.01, b: 0.02}
    nodes:
      o: reference
      m1: mechanical
      m2: mechanical
      t1: {actuator: [[u1], [c1]]}
      t2: {actuator: [[u2], [c2]]}
    branches:
      u1: {type: force, value: F1, between: [o, t1], cable: true}
      c1: {type: displacement, value: 0, between: [t1, m1]}
      u2: {type: force, value: F2, between: [o, t2], cable: true}
      c2: {type: displacement, value: 0, between: [t2, m2]}
    geometry:
      attachments: {m1: L1PATH, m2: L2PATH}
    """
