# expect: {path}:27:24: error: branch `b3`: the law has no tangent at x = f = 0 (its linearization, from which Newton's method starts): write it so it is smooth there
# a nonlinear law that jumps at zero stretch: it has no tangent there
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
  n1: mechanical
  n2: mechanical
  n3: actuator
  n4: actuator
  n5: actuator
  base: reference
branches:
  b1: {type: displacement, value: P1, from: base, to: n1}
  b2: {type: force, value: F1, from: base, to: n3, cable: true}
  b3: {type: law, law: "f() == K*x() + K*R1*sign(x())", from: n3, to: n4}
  b4: {type: displacement, value: L1, from: n4, to: n1}
  b5: {type: force, value: F2, from: base, to: n5, cable: true}
  b6: {type: displacement, value: L2, from: n5, to: n2}
  b7: {type: displacement, value: P2, from: base, to: n2}
torque_branches: [b1, b7]
