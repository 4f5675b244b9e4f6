# expect: {path}:27:48: error: branch `b3`: a tendon's `toe_length` must be positive, not `-R1/10` = -0.001 (R1 = 0.01): the quadratic toe joins the slack region to the linear one with a continuous slope only over a length
# a tendon whose toe length is negative at the file's values
fingerlike: 1
name: example1
configuration: [theta]
inputs: [F1, F2]
parameters:
  R1: {value: 0.01}
  R2: {}
  R2p: {}
  K: {}
  L1: {}
  L2: {}
definitions:
  P1: R1*theta + L1
  P2: -(R2 + R2p*theta)*theta + L2
nodes:
  n1: mechanical
  n2: mechanical
  n3: actuator
  n4: actuator
  n5: actuator
  base: reference
branches:
  b1: {type: displacement, value: P1, from: base, to: n1}
  b2: {type: force, value: F1, from: base, to: n3, cable: true}
  b3: {type: tendon, stiffness: K, toe_length: -R1/10, from: n3, to: n4}
  b4: {type: displacement, value: L1, from: n4, to: n1}
  b5: {type: force, value: F2, from: base, to: n5, cable: true}
  b6: {type: displacement, value: L2, from: n5, to: n2}
  b7: {type: displacement, value: P2, from: base, to: n2}
torque_branches: [b1, b7]
