# expect: {path}:14:27: error: `P_2` in the incidence list of `e` is a side of the pulley `P` and joins d and h, not `e`: an incidence list names a pulley, by its own name, at the nodes its sides join
# a pulley's side in the incidence list of a node it does not touch
fingerlike: 1
name: pulley_side
configuration: [theta]
inputs: [F, F2]
parameters:
  R1: {}
  R2: {}
  R3: {}
nodes:
  o: reference
  h: {actuator: [[M], [P]]}
  e: {actuator: [[N], [S, P_2]]}
  c: mechanical
  d: mechanical
  g: mechanical
branches:
  M: {type: force, value: F, between: [o, h], cable: true}
  P: {type: pulley, between: [c, d], axle: h}
  N: {type: force, value: F2, between: [o, e], cable: true}
  S: {type: displacement, value: 0, between: [e, g]}
geometry:
  attachments: {c: R1*theta, d: R2*theta, g: R3*theta}
