# expect: {path}:31:5: error: the attachment of `n1` is given twice: here as `m1` and on line 30 as `n1` (hinged nodes are one node); give it once
# `m1` is hinged onto `n1`: two attachments for one node (the second won, G = -5*R1)
fingerlike: 1
name: example1
configuration: [theta]
inputs: [F1, F2]
parameters:
  R1: {}
  R2: {}
  K: {}
  L1: {}
  L2: {}
nodes:
  base: reference
  n1: mechanical
  m1: mechanical
  n2: mechanical
  n3: {actuator: [[b2], [b3]]}
  n4: {actuator: [[b3], [b4]]}
  n5: {actuator: [[b5], [b6]]}
hinge: [[n1, m1]]
branches:
  b2: {type: force, value: F1, between: [base, n3], cable: true}
  b3: {type: spring, stiffness: K, between: [n3, n4]}
  b4: {type: displacement, value: L1, between: [n4, n1]}
  b5: {type: force, value: F2, between: [base, n5], cable: true}
  b6: {type: displacement, value: L2, between: [n5, n2]}
geometry:
  attachments:
    n1: R1*theta
    m1: 5*R1*theta
    n2: R2*theta
