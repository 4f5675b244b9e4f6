# expect: {path}:28:30: error: the link's `length` cannot depend on the configuration variable `theta` (through a definition it uses)
# a link's length that moves with the configuration through a definition
fingerlike: 1
name: arm
configuration: [theta]
inputs: [F1, F2]
parameters:
  R1: {value: 0.01}
  R2: {value: 0.012}
definitions:
  P1: R1*theta
  P2: -R2*theta
nodes:
  base: reference
  n1: mechanical
  n2: mechanical
  n3: {actuator: [[b2], [b4]]}
  n5: {actuator: [[b5], [b6]]}
branches:
  b2: {type: force, value: F1, between: [base, n3], cable: true}
  b4: {type: displacement, value: 0, between: [n3, n1]}
  b5: {type: force, value: F2, between: [base, n5], cable: true}
  b6: {type: displacement, value: 0, between: [n5, n2]}
geometry:
  attachments: {n1: P1, n2: P2}
mechanism:
  links:
    - {joint: theta, length: 1 + P1, mass: 0.1, com: 0.05, inertia: 1e-4}
