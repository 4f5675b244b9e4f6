# expect: {path}:26:16: error: branch `K` is listed twice in `geometry.closing` (line 26)
# route form: a closing branch listed twice
fingerlike: 1
name: closing_twice
configuration: [theta]
inputs: [F]
parameters:
  R1: {}
  R2: {}
  R3: {}
  k: {}
nodes:
  o: reference
  h: {actuator: [[M], [P]]}
  c: mechanical
  d: mechanical
branches:
  M: {type: force, value: F, between: [o, h], cable: true}
  P: {type: pulley, between: [c, d], axle: h}
  K: {type: spring, stiffness: k, between: [o, c]}
geometry:
  routes:
    to_c: {path: [M, P_1], length: R1*theta}
    to_d: {path: [M, P_2], length: R2*theta}
    spring: {path: [K], length: R3*theta}
  closing: [K, K]
