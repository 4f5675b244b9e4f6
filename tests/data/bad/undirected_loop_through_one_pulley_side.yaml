# expect: {path}:24:3: error: the loop K, M, P_1 has no closing branch: name one of its branches in `geometry.loops` with the length that closes it
# A loop through ONE side of a pulley (o -M- h -P_1- c -K- o) is an ordinary loop: it
# needs a closing branch and its length.  Only a loop in by one side and out by the
# other closes at the axle with zero length (x_1 - x_2, which the pulley's law leaves
# free); treating this one so would drop the generator that closes it and give a
# wrong G without a word.
fingerlike: 1
name: one_side
configuration: [theta]
inputs: [F]
parameters:
  R1: {}
  R2: {}
  k: {}
nodes:
  o: reference
  h: {actuator: [[M], [P]]}        # the pulley's axle, pulled by the muscle M
  c: mechanical                    # the cable's two ends, on the mechanism
  d: mechanical
branches:
  M: {type: force, value: F, between: [o, h], cable: true}
  P: {type: pulley, between: [c, d], axle: h}
  # a spring from the reference to the end c closes a loop through the side P_1 only
  K: {type: spring, stiffness: k, between: [c, o]}
geometry:
  attachments: {c: R1*theta, d: R2*theta}
