# expect: {path}:20:27: error: a point's `at` is 1e+200: a mechanism's lengths and coordinates are in m, at most 1e+06 in magnitude
# a via point at 1e200 m: an internal error (OverflowError) before the bound
fingerlike: 1
name: segment2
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
        - {body: q2, at: [1e200, -0.003]}
mechanism:
  angles: relative
  base_angle: 0
  links:
    - {joint: q1, length: 0.03, mass: 0.01, com: 0.015, inertia: 1e-6, range: [-0.3, 0.3]}
    - {joint: q2, length: 0.034999999999999996, mass: 0.01, com: 0.017499999999999998, inertia: 1e-6, range: [-0.3, 0.3]}
