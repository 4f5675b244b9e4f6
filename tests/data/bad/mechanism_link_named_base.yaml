# expect: {path}:24:14: error: a link cannot be named `base`: in a point's `body:`, `base` is the base, the mechanism's fixed frame; rename it
# a link named `base`: both points would be on it (G = [0, 0] without a word)
fingerlike: 1
name: names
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
        - {body: base, at: [-0.02, -0.004]}
        - {body: q2, at: [0.01, -0.004]}
mechanism:
  links:
    - {name: proximal, joint: q1, length: 0.04, mass: 0.01, com: 0.02, inertia: 1e-6}
    - {name: base, joint: q2, length: 0.03, mass: 0.01, com: 0.015, inertia: 1e-6}
