"""Nonlinear networks of the tests: the hood's values, a one-element series network.

``VALUES``: the parameter values the nonlinear hood is given (the fixture ``hood`` of
``tests/solver/conftest.py`` writes them into its file); :data:`SERIES` and
:func:`series`: a muscle in series with one element of a given kind and keys, the
network of the nonlinear laws' error cases; :func:`run`: the CLI in this process.
"""

from click.testing import CliRunner

VALUES = dict(Ka=2000, Kb=1500, Ko=800, rc=0.002, rl=0.007, ro=0.001, tc=0.0005, tb=0.0008,
              to=0.0004, Rc1=0.004, Rl1=0.003, Rl2=0.002, Rl2p=0.0005, Ro1=0.002, Rp1=0.006,
              Rp2=0.004, Dc=0.05, Dl=0.07, Do=0.033, Dp=0.08, Lc=0.045, Ll=0.03, Lt=0.03,
              Lp=0.075)


def run(*args):
    from fingerlike_cli.cli import main

    return CliRunner().invoke(main, list(args), catch_exceptions=False)


SERIES = """\
fingerlike: 1
name: series
configuration: [q]
inputs: [F]
parameters:
  R: {{value: 0.01}}
  K: {{value: 1000}}
  d: {{value: 0.001}}
nodes:
  ground: reference
  m: mechanical
  a: {{actuator: [[muscle], [element]]}}
branches:
  muscle: {{type: force, value: F, between: [ground, a], cable: true}}
  element: {{type: {kind}, between: [a, m]{keys}}}
geometry:
  attachments:
    m: R*q
"""


def series(tmp_path, kind, keys):
    path = tmp_path / "series.yaml"
    path.write_text(SERIES.format(kind=kind, keys=keys), encoding="utf-8")
    return str(path)
