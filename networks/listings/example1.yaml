# Example 1 of the memo: the one-joint robot with two tendons.
# Section 2.1 (figure 1), analysed as a finger-like system in section 4.1
# (figure 3); transcribed from appendix C.1 (example1.m) in its directed form.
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
  L1: {description: length of the upper tendon}
  L2: {description: length of the lower tendon}
# Tendon displacement functions (section 2.1: g1 = R1 theta, g2 = -(R2 + R2' theta) theta)
definitions:
  P1: R1*theta + L1
  P2: -(R2 + R2p*theta)*theta + L2
# Nodes(n1, n2, n3, n4, n5, base): the reference is the last node of the listing.
nodes:
  n1: mechanical
  n2: mechanical
  n3: actuator
  n4: actuator
  n5: actuator
  base: reference
branches:
  # Displacement generator across the mechanical interface at n1 (augmenting branch b1)
  b1: {type: displacement, value: P1, from: base, to: n1}
  # Branch laws for the upper tendon: muscle F1, spring K, inextensible cable L1
  b2: {type: force, value: F1, from: base, to: n3, cable: true, label: upper muscle}
  b3: {type: spring, stiffness: K, from: n3, to: n4}
  b4: {type: displacement, value: L1, from: n4, to: n1}
  # Branch laws for the lower (non-compliant) tendon: muscle F2, cable L2
  b5: {type: force, value: F2, from: base, to: n5, cable: true, label: lower muscle}
  b6: {type: displacement, value: L2, from: n5, to: n2}
  # Displacement generator across the mechanical interface at n2 (augmenting branch b7)
  b7: {type: displacement, value: P2, from: base, to: n2}
# FingerlikeTorques[ex1, {b1, b7}, {theta}]
torque_branches: [b1, b7]
# Section 4.1, equation (7): tau = (-R1, R2 + 2 R2' theta) (F1, F2)
expect:
  G: [[-R1, R2 + 2*R2p*theta]]
  S: [0]
