# Example 2 of the memo in the undirected form: example 1 with the attachment
# nodes (1) and (2) made coincident (section 4.1, last paragraph).  Joining them
# closes a loop through the mechanism; its closing branch is the lower tendon's
# cable b6, and the tool inserts the loop displacement generator close_b6 in
# series with it (b7 and node a1 of the listing, appendix C.2).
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
definitions:
  P1: R1*theta + L1               # upper tendon, origin to insertion (section 2.1)
  P2: -(R2 + R2p*theta)*theta + L2  # lower tendon, origin to insertion
nodes:
  base: reference
  n1: mechanical                   # the one shared insertion
  n3: {actuator: [[b2], [b3]]}
  n4: {actuator: [[b3], [b4]]}
  n5: {actuator: [[b5], [b6]]}
branches:
  b2: {type: force, value: F1, between: [base, n3], cable: true, label: upper muscle}
  b3: {type: spring, stiffness: K, between: [n3, n4]}
  b4: {type: displacement, value: L1, between: [n4, n1]}
  b5: {type: force, value: F2, between: [base, n5], cable: true, label: lower muscle}
  b6: {type: displacement, value: L2, between: [n5, n1]}
geometry:
  attachments:
    n1: P1                         # along the tree: the upper tendon's path
  loops:
    # both routes run outward from base: c = l(tree route) - l(route through b6)
    # (the listing writes L1 - L2 + P1 - P2; the constant changes no torque)
    b6: P1 - P2
# Section 4.1: the same tau as example 1, equation (7)
expect:
  G: [[-R1, R2 + 2*R2p*theta]]
  S: [0]
