# expect: {path}:12:27: error: `P_1` in the incidence list of `h` is a side of the pulley `P`: name the pulley, `P`, which stands for its sides at `h`
# the incidence list names the pulley `P` and its side `P_1`: P_1 would be listed twice
fingerlike: 1
name: pulley_side
configuration: [theta]
inputs: [F]
parameters:
  R1: {}
  R2: {}
nodes:
  o: reference
  h: {actuator: [[M], [P, P_1]]}
  c: mechanical
  d: mechanical
branches:
  M: {type: force, value: F, between: [o, h], cable: true}
  P: {type: pulley, between: [c, d], axle: h}
geometry:
  attachments: {c: R1*theta, d: R2*theta}
