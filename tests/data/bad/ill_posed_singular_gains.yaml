# expect: {path}:24:3: error: ill-posed: the tableau is singular for every value of the parameters; the forces of b7 are not determined by the laws
# ill-posed: reflex gains that make the tableau singular (K1 K2 = g12 g21)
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
  b2: {type: force, value: 2*x(b5), from: n0, to: n1}
  b3: {type: spring, stiffness: 2, from: n1, to: n3}
  b4: {type: displacement, value: theta, from: n0, to: n3}
  b5: {type: force, value: F2, from: n2, to: n0, cable: true}
  b6: {type: force, value: 2*x(b1), from: n2, to: n0}
  b7: {type: spring, stiffness: 2, from: n3, to: n2}
torque_branches: [b4]
