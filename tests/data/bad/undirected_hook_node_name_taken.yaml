# expect: {path}:13:3: error: the node name `hook_b3` is taken by the node that opens the isolated loop of `b3` at its hook `h` (appendix A); rename it
# a node named like the one appendix A's cut of the loop of b3 adds (hook_b3):
# the two were merged into one node without a word
fingerlike: 1
name: hook
configuration: [theta]
inputs: [F, F2]
parameters: {R: {}, K2: {}, K3: {}, K4: {}}
nodes:
  o: reference
  h: {actuator: [[b1], [b2, b3]]}
  p: {actuator: [[b2], [b3]]}
  hook_b3: mechanical
  a: {actuator: [[b4], [b5]]}
branches:
  b1: {type: force, value: F, between: [o, h], cable: true}
  b2: {type: spring, stiffness: K2, between: [h, p]}
  b3: {type: spring, stiffness: K3, between: [p, h]}
  b4: {type: force, value: F2, between: [o, a], cable: true}
  b5: {type: spring, stiffness: K4, between: [a, hook_b3]}
geometry:
  loops: {b3: R*theta}
  attachments: {hook_b3: 2*R*theta}
