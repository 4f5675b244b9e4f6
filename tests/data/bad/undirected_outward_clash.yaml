# expect: {path}:68:3: error: undirectable: `b1` runs outward from `base` and `b3` runs outward from `base`, but the incidence lists of `a1`, `a2` give them opposite directions; check the sides of those lists (or fix a direction with `from`/`to`)
# covers: two muscles outward from the reference whose incidence lists ask for opposite directions (no silent reversal)
# A cable-driven joint with an antagonist pair of motors and a pretension spring
# closing the cable loop (a pull-pull drive with a tensioner).  One revolute
# joint q with a two-groove joint pulley: the flexor run (radius r1) and the
# extensor run (radius r2) are clamped on the pulley at n1 and n2.  Motor 1
# pulls carriage a1, which holds the flexor run; motor 2 pulls carriage a2,
# which holds the extensor run.  The two carriages ride on one rail and a
# tension spring Kp joins them, a1 -> a2, so that the cable forms one closed
# loop: a1 -> flexor run -> joint pulley -> extensor run -> a2 -> spring -> a1.
# Through the motors the spring also closes an actuator loop
# base -> a1 -> a2 <- base, whose closing branch is the spring b5.  The spring
# pulls a1 away from motor 1 (the same side as the flexor run) and a2 towards
# motor 2 (the same side as motor 2): the loop is directable (memo section 3.2;
# a spring reversing round an idler instead would make it undirectable,
# appendix A, figure 10).  Method: memo sections 3.2, 3.3 (Theorem 2), 3.4
# (constant radii -> constant G), 4.1 (example 1's signs); docs/network-file.md
# (augmentation) for the loop entry.
#
# q is positive in FLEXION.  Rail positions: motor 1 is anchored at 0, motor 2
# at d further along the rail; carriage a1 sits at s1, a2 at s2 (s1 < s2).
#
# Hand derivation.
#   Paths: P1 = D1 - r1*q (flexor run shortens), P2 = D2 + r2*q (extensor run
#   lengthens); attachments e_n1 = P1, e_n2 = P2.
#   Tree: b1 b2 b3 b4, closing branch b5.  e_a1 = P1 - L1 = s1 (motor 1's
#   length), e_a2 = P2 - L2 = s2 - d (motor 2's length).
#   Loop entry: walking b5's direction a1 -> a2, then down the tree a2 -> base
#   (b3 against) and up to a1 (b1 along) ... both routes run outward from base:
#     c = l(tree route to a2) - l(route through b5) = (s2 - d) - (s1 + (s2 - s1)) = -d
#   (constant: the loop lies on the base, so close_b5 carries no torque).
#   Spring length x5 = e_a2 - e_a1 - c = (P2 - L2) - (P1 - L1) + d = s2 - s1,
#   tension fp = Kp*(x5 - p0): flexion moves the carriages apart by (r1 + r2)*q.
#   Balance at a1: F1 = t1 + fp; at a2: t2 = F2 + fp (flexor and extensor run
#   tensions).  f(attach_n1) = -t1, f(attach_n2) = -t2, f(close_b5) = fp.
#   tau = -(dP1/dq)*t1 - (dP2/dq)*t2 = r1*(F1 - fp) - r2*(F2 + fp):
#     G = [[r1, -r2]]
#     S = [-(r1 + r2)*Kp*(P2 - L2 - P1 + L1 + d - p0)]
#   i.e. a pretension torque plus a joint stiffness (r1 + r2)^2*Kp from the
#   tensioner (energy check: V = Kp*(s2 - s1 - p0)^2/2, S = -dV/dq).
fingerlike: 1
name: tendon_loop
title: Antagonist motors on a closed cable loop with a pretension spring (sections 3.2-3.4)
configuration: [q]
inputs: [F1, F2]
parameters:
  r1: {value: 0.015, unit: m, description: joint pulley radius under the flexor run}
  r2: {value: 0.015, unit: m, description: joint pulley radius under the extensor run}
  Kp: {value: 2000, unit: N/m, description: stiffness of the pretension spring between the carriages}
  p0: {value: 0.02, unit: m, description: rest length of the pretension spring}
  d: {value: 0.01, unit: m, description: offset of motor 2's anchor from motor 1's along the rail}
  D1: {value: 0.35, unit: m, description: motor 1 anchor to the flexor clamp at q = 0}
  D2: {value: 0.38, unit: m, description: motor 2 anchor to the extensor clamp at q = 0}
  L1: {value: 0.30, unit: m, description: length of the flexor run (carriage a1 to clamp)}
  L2: {value: 0.30, unit: m, description: length of the extensor run (carriage a2 to clamp)}
definitions:
  P1: D1 - r1*q              # motor 1 anchor -> a1 -> flexor run -> clamp n1
  P2: D2 + r2*q              # motor 2 anchor -> a2 -> extensor run -> clamp n2
nodes:
  base: reference            # the frame: motor anchors and rail
  n1: mechanical             # flexor clamp on the joint pulley
  n2: mechanical             # extensor clamp on the joint pulley
  a1: {actuator: [[b1], [b2, b5]]}   # carriage 1: motor 1 against the flexor run and the spring
  a2: {actuator: [[b3], [b4, b5]]}   # carriage 2: motor 2 and the spring against the extensor run
branches:
  b1: {type: force, value: F1, between: [base, a1], cable: true, label: motor 1 (flexor)}
  b2: {type: displacement, value: L1, between: [a1, n1], label: flexor run}
  b3: {type: force, value: F2, between: [base, a2], cable: true, label: motor 2 (extensor)}
  b4: {type: displacement, value: L2, between: [a2, n2], label: extensor run}
  b5: {type: spring, stiffness: Kp, rest_length: p0, between: [a1, a2], label: pretension spring}
geometry:
  attachments:
    n1: P1
    n2: P2
  loops:
    b5: -d                   # l(motor 2 to a2) - l(motor 1, then the spring, to a2)
expect:
  G: [[r1, -r2]]
  S: [-(r1 + r2)*Kp*(P2 - L2 - P1 + L1 + d - p0)]
