# A pulley-driven planar arm with n = 2 revolute joints and n + 1 = 3 tendons: the
# classic "n+1" arrangement of tendon-driven hands and arms (Salisbury's hand,
# Tsai & Lee's structure matrices).  Three motors on the fixed base pull three
# cables over joint pulleys of constant radii, so every origin-to-insertion
# length is linear in the joint angles and G is constant (memo section 3.4,
# last paragraph).  Method: memo section 3.2 (direction assignment and
# augmentation), section 3.3 (Theorem 2, tau = (D_q P_a)^T f_a) and section 4.1
# (the same bookkeeping as example 1, whose G = -R1 for P1 = R1 theta + L1).
#
# Joint angles q1 (base-link 1) and q2 (link 1-link 2) are positive in FLEXION.
# Pulley radius r_ij: tendon i at joint j.  Routing (origins on the base):
#   tendon 1: over the flexor side of joint 1 and of joint 2, inserts on link 2
#             -> flexes both joints; its motor drives it through a series
#             elastic element K1 (a series-elastic actuator).
#   tendon 2: over the extensor side of joint 1, inserts on link 1
#             -> extends joint 1 only.
#   tendon 3: over an idler on the flexor side of joint 1, then the extensor
#             side of joint 2, inserts on link 2 -> flexes joint 1, extends
#             joint 2 (set r31 = 0 to pass it through the joint-1 axis).
#             A pretension spring Ks, anchored on the base, pulls the proximal
#             end of tendon 3 in parallel with motor 3 (a passive tensioner).
#
# Hand derivation (virtual work).  A tendon with origin-to-insertion length
# l_i(q) and tension t_i does power -t_i dl_i/dt on the arm, so
# tau = -sum_i (D_q l_i)^T t_i.  In the network: attach_n has f = -t_i (the
# insertion node balances t_i against the augmenting branch) and x = l_i.
#   t1 = F1      (motor 1 and the series spring K1 carry the same tension: a
#                 series spring in front of a force source changes neither G nor S)
#   t2 = F2
#   t3 = F3 + Ks*(x_b7 - s0), x_b7 = e_m3 = P3 - L3 (the spring spans base -> m3,
#                 the motor-side stretch of tendon 3: its path minus its cable)
#   D_q P1 = [-r11, -r12], D_q P2 = [r21, 0], D_q P3 = [-r31, r32]
#   tau = [r11, r12] F1 + [-r21, 0] F2 + [r31, -r32] (F3 + Ks*(P3 - L3 - s0))
# so the structure matrix is
#   G = [[r11, -r21,  r31],
#        [r12,    0, -r32]]
# and S = [r31, -r32]^T * Ks*(P3 - L3 - s0), a joint stiffness
# -Ks*[[r31^2, -r31*r32], [-r31*r32, r32^2]] about the spring's rest pose.
# G t = 0 has the positive solution t = (r21*r32, r11*r32 + r31*r12, r12*r21):
# the tendons can be pretensioned without moving the arm (force closure).
fingerlike: 1
name: planar_arm
title: Two-joint planar arm with n+1 = 3 tendons over pulleys (sections 3.2-3.4, 4.1)
configuration: [q1, q2]
inputs: [F1, F2, F3]
parameters:
  r11: {value: 0.012, unit: m, description: radius of tendon 1's pulley at joint 1 (flexor side)}
  r12: {value: 0.010, unit: m, description: radius of tendon 1's pulley at joint 2 (flexor side)}
  r21: {value: 0.012, unit: m, description: radius of tendon 2's pulley at joint 1 (extensor side)}
  r31: {value: 0.006, unit: m, description: radius of tendon 3's idler at joint 1 (flexor side)}
  r32: {value: 0.010, unit: m, description: radius of tendon 3's pulley at joint 2 (extensor side)}
  K1: {value: 5000, unit: N/m, description: stiffness of the series elastic element in tendon 1}
  Ks: {value: 800, unit: N/m, description: stiffness of the pretension spring on tendon 3}
  s0: {value: 0.05, unit: m, description: rest length of the pretension spring}
  D1: {value: 0.40, unit: m, description: origin-to-insertion length of tendon 1 at q = 0}
  D2: {value: 0.25, unit: m, description: origin-to-insertion length of tendon 2 at q = 0}
  D3: {value: 0.40, unit: m, description: origin-to-insertion length of tendon 3 at q = 0}
  L1: {value: 0.30, unit: m, description: length of tendon 1's cable (spring to insertion)}
  L2: {value: 0.20, unit: m, description: length of tendon 2's cable (motor to insertion)}
  L3: {value: 0.30, unit: m, description: length of tendon 3's cable (motor/spring node to insertion)}
# Origin-to-insertion lengths over constant-radius pulleys (flexion positive)
definitions:
  P1: D1 - r11*q1 - r12*q2     # flexor side of both joints
  P2: D2 + r21*q1              # extensor side of joint 1
  P3: D3 - r31*q1 + r32*q2     # flexor side of joint 1, extensor side of joint 2
nodes:
  base: reference              # the fixed base: motor and spring anchors
  n1: mechanical               # tendon 1's insertion on link 2
  n2: mechanical               # tendon 2's insertion on link 1
  n3: mechanical               # tendon 3's insertion on link 2
  m1: {actuator: [[b1], [b2]]}       # motor 1 in series with the spring K1
  k1: {actuator: [[b2], [b3]]}       # spring K1 in series with cable 1
  m2: {actuator: [[b4], [b5]]}       # motor 2 in series with cable 2
  m3: {actuator: [[b6, b7], [b8]]}   # motor 3 and the pretension spring side by side
branches:
  # Tendon 1: motor, series elastic element, cable
  b1: {type: force, value: F1, between: [base, m1], cable: true, label: motor 1}
  b2: {type: spring, stiffness: K1, between: [m1, k1], label: series elastic element}
  b3: {type: displacement, value: L1, between: [k1, n1], label: cable 1}
  # Tendon 2: motor, cable
  b4: {type: force, value: F2, between: [base, m2], cable: true, label: motor 2}
  b5: {type: displacement, value: L2, between: [m2, n2], label: cable 2}
  # Tendon 3: motor with a pretension spring in parallel, cable
  b6: {type: force, value: F3, between: [base, m3], cable: true, label: motor 3}
  b7: {type: spring, stiffness: Ks, rest_length: s0, between: [base, m3], label: pretension spring}
  b8: {type: displacement, value: L3, between: [m3, n3], label: cable 3}
geometry:
  attachments:                 # e_n(q): all-outward paths, the origin-to-insertion lengths
    n1: P1
    n2: P2
    n3: P3
  loops: {}                    # b6 || b7 close with zero length (parallel branches)
expect:
  G:
    - [r11, -r21, r31]
    - [r12, 0, -r32]
  S:
    - r31*Ks*(P3 - L3 - s0)
    - -r32*Ks*(P3 - L3 - s0)
