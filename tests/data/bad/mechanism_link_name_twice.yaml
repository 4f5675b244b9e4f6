# expect: {path}:24:14: error: the link name `finger` is taken by another link (line 23): a point's `body: finger` would mean either; rename one of them
# two links of one name: `body: finger` would mean either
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
        - {body: finger, at: [0.01, -0.004]}
mechanism:
  links:
    - {name: finger, joint: q1, length: 0.04, mass: 0.01, com: 0.02, inertia: 1e-6}
    - {name: finger, joint: q2, length: 0.03, mass: 0.01, com: 0.015, inertia: 1e-6}
