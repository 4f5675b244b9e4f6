# Example 3 of the memo: the nonreciprocal stretch reflex (section 4.2, figure 4).
# An agonist-antagonist pair acting on the mass at node n3; each muscle's force
# is modified by the stretch of the opposing one through controlled force
# generators with gains g12 and g21.  Transcribed from appendix C.3 (example3.m).
fingerlike: 1
name: example3
title: Nonreciprocal stretch reflex (section 4.2, figure 4)
configuration: [theta]
inputs: [F1, F2]
parameters:
  K1: {description: stiffness of the agonist's series spring}
  K2: {description: stiffness of the antagonist's series spring}
  g12: {latex: "g_{12}", description: gain of the stretch of b5 onto the agonist}
  g21: {latex: "g_{21}", description: gain of the stretch of b1 onto the antagonist}
# Nodes(n1, n2, n3, n0)
nodes:
  n1: actuator
  n2: actuator
  n3: mechanical
  n0: reference
branches:
  # Agonist: centrally driven force F1 and the spindle reflex from the antagonist's stretch
  b1: {type: force, value: F1, from: n0, to: n1, cable: true}
  b2: {type: force, value: g12*x(b5), from: n0, to: n1}
  b3: {type: spring, stiffness: K1, from: n1, to: n3}
  # The mass's position: the augmenting displacement generator
  b4: {type: displacement, value: theta, from: n0, to: n3}
  # Antagonist: centrally driven force F2 and the spindle reflex from the agonist's stretch
  b5: {type: force, value: F2, from: n2, to: n0, cable: true}
  b6: {type: force, value: g21*x(b1), from: n2, to: n0}
  b7: {type: spring, stiffness: K2, from: n3, to: n2}
# tau = Simplify[FingerlikeTorques[ex3, {b4}, {theta}]]
torque_branches: [b4]
# Section 4.2
expect:
  G: [[-K2*(K1 + g21)/(K1*K2 - g12*g21), K1*(K2 + g12)/(K1*K2 - g12*g21)]]
  S: [(K1*K2*(g12 + g21) + g12*g21*(K1 + K2))/(K1*K2 - g12*g21)*theta]
