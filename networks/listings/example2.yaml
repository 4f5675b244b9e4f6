# Example 2 of the memo: example 1 with the attachment nodes (1) and (2) made
# coincident (section 4.1, last paragraph).  Joining them closes a loop, so an
# extra node a1 and a loop displacement generator b7 are added; the torque
# must be example 1's.  Transcribed from appendix C.2 (example2.m).
fingerlike: 1
name: example2
title: Example 1 with coincident attachment nodes (section 4.1, last paragraph)
configuration: [theta]
inputs: [F1, F2]
parameters:
  R1: {description: moment arm of the upper tendon}
  R2: {description: moment arm of the lower tendon}
  R2p: {latex: "R'_2", description: change of the lower moment arm with theta}
  K: {description: stiffness of the upper tendon's spring}
  L1: {description: length of the upper tendon}
  L2: {description: length of the lower tendon}
# Tendon displacement functions, as in example 1 (section 2.1)
definitions:
  P1: R1*theta + L1
  P2: -(R2 + R2p*theta)*theta + L2
# Nodes(n1, a1, n3, n4, n5, base)
nodes:
  n1: mechanical
  a1: actuator
  n3: actuator
  n4: actuator
  n5: actuator
  base: reference
branches:
  # Displacement generator across the mechanical interface at n1
  b1: {type: displacement, value: P1, from: base, to: n1}
  # Branch laws for the upper tendon
  b2: {type: force, value: F1, from: base, to: n3, cable: true, label: upper muscle}
  b3: {type: spring, stiffness: K, from: n3, to: n4}
  b4: {type: displacement, value: L1, from: n4, to: n1}
  # Branch laws for the lower (non-compliant) tendon, now ending at the shared node n1
  b5: {type: force, value: F2, from: base, to: n5, cable: true, label: lower muscle}
  b6: {type: displacement, value: L2, from: n5, to: a1}
  # Loop displacement generator in series with the link (as written in the listing)
  b7: {type: displacement, value: L1 - L2 + P1 - P2, from: a1, to: n1}
# FingerlikeTorques[ex2, {b1, b7}, {theta}]
torque_branches: [b1, b7]
# Section 4.1: the same tau as example 1, equation (7)
expect:
  G: [[-R1, R2 + 2*R2p*theta]]
  S: [0]
