# expect: {path}:21:32: error: the pulley's `radius` `sqrt(-r)` is not real at r=0.004: the mechanism's numbers are real (check the signs under roots and logs)
# a pulley's radius that is not real at the parameter's value (it said "needs numbers")
fingerlike: 1
name: vp
configuration: [q1, q2]
inputs: [F]
parameters: {r: 0.004}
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
        - {body: base, at: [-0.02, 0.003]}
        - {pulley: q1, radius: sqrt(-r), turn: cw}
        - {body: one, at: [0.01, 0.003]}
mechanism:
  links:
    - {name: one, joint: q1, length: 0.04, mass: 0.01, com: 0.02, inertia: 1e-6, range: [-1, 0]}
    - {name: two, joint: q2, length: 0.03, mass: 0.01, com: 0.015, inertia: 1e-6, range: [-1.5, 0.5]}
