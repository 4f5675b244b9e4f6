"""A two-link network whose one route ``t`` runs through the points a test gives.

:data:`BASE` is the network (``POINTS`` stands for the points); :func:`small` writes it
with the points given, one ``- {body: ..., at: [...]}`` a line, and returns its path.
"""

from pathlib import Path

BASE = """\
fingerlike: 1
name: vp
configuration: [q1, q2]
inputs: [F]
nodes:
  o: reference
  n: mechanical
  a: {actuator: [[M], [T]]}
branches:
  M: {type: force, value: F, between: [o, a], cable: true}
  T: {type: displacement, value: 0, between: [a, n]}
geometry:
  routes:
    t:
      path: [M, T]
      points:
POINTS
mechanism:
  links:
    - {name: one, joint: q1, length: 0.04, mass: 0.01, com: 0.02, inertia: 1e-6, range: [-1, 0]}
    - {name: two, joint: q2, length: 0.03, mass: 0.01, com: 0.015, inertia: 1e-6, range: [-1.5, 0.5]}
"""


def small(tmp_path, points: str, text: str = BASE, name: str = "vp.yaml") -> Path:
    body = "\n".join("        " + line.strip() for line in points.strip().splitlines())
    path = tmp_path / name
    path.write_text(text.replace("POINTS", body), encoding="utf-8")
    return path
