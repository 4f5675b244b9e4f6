# expect: {path}:40:79: error: the link's `range` [-90, 0] is 90 rad wide, more than a full turn (2π): a range is in rad (degrees? write [-90*pi/180, 0])
# a joint range written in degrees: 90 rad is more than a full turn
fingerlike: 1
name: example1
title: One-joint robot with two tendons (sections 2.1 and 4.1, figures 1 and 3)
configuration: [theta]
inputs: [F1, F2]
parameters:
  R1: {description: moment arm of the upper tendon}
  R2: {description: moment arm of the lower tendon}
  R2p: {latex: "R'_2", description: change of the lower moment arm with theta}
  K: {description: stiffness of the upper tendon's spring}
  m1: {value: 0.1}
  L1: {description: length of the upper tendon}
  L2: {description: length of the lower tendon}
definitions:
  P1: R1*theta + L1
  P2: -(R2 + R2p*theta)*theta + L2
nodes:
  base: reference
  n1: mechanical
  n2: mechanical
  n3: {actuator: [[b2], [b3]]}   # muscle F1 pulls the spring: cojoined
  n4: {actuator: [[b3], [b4]]}
  n5: {actuator: [[b5], [b6]]}
branches:
  # Upper tendon: muscle F1, spring K, inextensible cable L1
  b2: {type: force, value: F1, between: [base, n3], cable: true, label: upper muscle}
  b3: {type: spring, stiffness: K, between: [n3, n4]}
  b4: {type: displacement, value: L1, between: [n4, n1]}
  # Lower (non-compliant) tendon: muscle F2, cable L2
  b5: {type: force, value: F2, between: [base, n5], cable: true, label: lower muscle}
  b6: {type: displacement, value: L2, between: [n5, n2]}
geometry:
  attachments:   # e_n(θ): the directed length from the reference to each insertion
    n1: P1
    n2: P2
mechanism:
  links:
    - {joint: theta, length: 0.1, mass: 0.1, com: 0.05, inertia: 1e-4, range: [-90, 0]}
expect:
  G: [[-R1, R2 + 2*R2p*theta]]
  S: [0]
