# expect: {path}:14:14: error: the document has more than 200000 values (an alias expanding too often?)
# a YAML alias bomb (billion laughs): must fail fast, not exhaust memory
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
description: &a0 [x, x, x, x, x, x, x, x, x, x]
title1: &a1 [*a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0]
title2: &a2 [*a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1]
title3: &a3 [*a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2]
title4: &a4 [*a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3]
title5: &a5 [*a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4]
title6: &a6 [*a5, *a5, *a5, *a5, *a5, *a5, *a5, *a5, *a5, *a5]
title7: &a7 [*a6, *a6, *a6, *a6, *a6, *a6, *a6, *a6, *a6, *a6]
title8: &a8 [*a7, *a7, *a7, *a7, *a7, *a7, *a7, *a7, *a7, *a7]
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
  b3: {type: spring, stiffness: K, from: n3, to: n4}
  b4: {type: displacement, value: L1, from: n4, to: n1}
  b5: {type: force, value: F2, from: base, to: n5, cable: true}
  b6: {type: displacement, value: L2, from: n5, to: n2}
  b7: {type: displacement, value: P2, from: base, to: n2}
torque_branches: [b1, b7]
