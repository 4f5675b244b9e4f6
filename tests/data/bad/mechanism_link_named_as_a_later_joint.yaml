# expect: {path}:24:29: error: the joint `q2` is the name of another link (line 23): a point's `body: q2` would mean either; rename one of them
# a link named as the next link's joint: `body: q2` would mean either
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
    - {name: q2, joint: q1, length: 0.04, mass: 0.01, com: 0.02, inertia: 1e-6}
    - {name: middle, joint: q2, length: 0.03, mass: 0.01, com: 0.015, inertia: 1e-6}
