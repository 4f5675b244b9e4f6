# Example 3 of the memo in the undirected form: the nonreciprocal stretch reflex
# (section 4.2, figure 4).  Both muscles are written outward from the reference;
# the mass at n3 sits between them, at theta from the reference along the
# agonist's side and at -theta along the antagonist's, so the loop they close
# through the mass has c = theta - (-theta) = 2 theta (docs/network-file.md, augmentation).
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
nodes:
  n0: reference
  n1: {actuator: [[b1, b2], [b3]]}   # agonist: central drive and reflex side by side
  n2: {actuator: [[b5, b6], [b7]]}   # antagonist
  n3: mechanical                     # the mass
branches:
  b1: {type: force, value: F1, between: [n0, n1], cable: true}
  b2: {type: force, value: g12*x(b5), between: [n0, n1], label: reflex from the antagonist's stretch}
  b3: {type: spring, stiffness: K1, between: [n1, n3]}
  b5: {type: force, value: F2, between: [n0, n2], cable: true}
  b6: {type: force, value: g21*x(b1), between: [n0, n2], label: reflex from the agonist's stretch}
  b7: {type: spring, stiffness: K2, between: [n2, n3]}
geometry:
  attachments: {n3: theta}
  loops: {b7: 2*theta}
# Section 4.2
expect:
  G: [[-K2*(K1 + g21)/(K1*K2 - g12*g21), K1*(K2 + g12)/(K1*K2 - g12*g21)]]
  S: [(K1*K2*(g12 + g21) + g12*g21*(K1 + K2))/(K1*K2 - g12*g21)*theta]
