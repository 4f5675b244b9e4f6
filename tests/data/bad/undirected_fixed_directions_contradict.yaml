# expect: {path}:26:3: error: undirectable: `b2` is fixed and `b3` is fixed, but the incidence list of `n3` gives them opposite directions; check the sides of the lists and the `from`/`to` directions
# undirected form: two fixed directions (b2 and b3 both enter n3) that contradict n3's incidence list
fingerlike: 1
name: example1
configuration: [theta]
inputs: [F1, F2]
parameters:
  R1: {}
  R2: {}
  R2p: {}
  K: {}
  L1: {}
  L2: {}
definitions:
  P1: R1*theta + L1
  P2: -(R2 + R2p*theta)*theta + L2
nodes:
  base: reference
  n1: mechanical
  n2: mechanical
  n3: {actuator: [[b2], [b3]]}
  n4: {actuator: [[b3], [b4]]}
  n5: {actuator: [[b5], [b6]]}
branches:
  b2: {type: force, value: F1, from: base, to: n3, cable: true}
  b3: {type: spring, stiffness: K, from: n4, to: n3}
  b4: {type: displacement, value: L1, between: [n4, n1]}
  b5: {type: force, value: F2, between: [base, n5], cable: true}
  b6: {type: displacement, value: L2, between: [n5, n2]}
geometry:
  attachments:
    n1: P1
    n2: P2
  loops: {}
