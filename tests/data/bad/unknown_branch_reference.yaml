# expect: {path}:19:34: error: unknown branch `b55` (did you mean `b5`?)
# x(b) of an unknown branch (a typo of `b5`)
fingerlike: 1
name: example3
configuration: [theta]
inputs: [F1, F2]
parameters:
  K1: {}
  K2: {}
  g12: {}
  g21: {}
nodes:
  n1: actuator
  n2: actuator
  n3: mechanical
  n0: reference
branches:
  b1: {type: force, value: F1, from: n0, to: n1, cable: true}
  b2: {type: force, value: g12*x(b55), from: n0, to: n1}
  b3: {type: spring, stiffness: K1, from: n1, to: n3}
  b4: {type: displacement, value: theta, from: n0, to: n3}
  b5: {type: force, value: F2, from: n2, to: n0, cable: true}
  b6: {type: force, value: g21*x(b1), from: n2, to: n0}
  b7: {type: spring, stiffness: K2, from: n3, to: n2}
torque_branches: [b4]
