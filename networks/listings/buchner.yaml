# The Buchner et al. model of the human index finger (section 4.3, figures 5 and 6),
# transcribed from appendix C.4 (buchner.m) in its directed form G*.
# As in the listing, every tendon segment has zero length: only differential
# relationships matter for G and S.  Hinge angles phi1..phi3 are positive in
# extension; the finger is fully extended at phi = 0 (figure 6).
fingerlike: 1
name: buchner
title: Buchner et al. human finger model (section 4.3, figures 5 and 6)
configuration: [phi1, phi2, phi3]
inputs: [F1, F2, F3, F4, F5]
# Path-length coefficients of figure 6 (Buchner et al. quadratic approximations);
# a trailing p marks the memo's prime (R12p is R'12).  Ka, Kb: the extensor-hood
# springs of figure 5 (Ka = K/(1 - alpha), Kb = K/alpha).  Symbolic only.
parameters:
  R11: {}
  R12: {}
  R12p: {}
  R13: {}
  R21: {}
  R21p: {}
  R22: {}
  R22p: {}
  R23: {}
  R23p: {}
  R31: {}
  R31p: {}
  R32: {}
  R41: {}
  R42: {}
  R51: {}
  R52: {}
  R52p: {}
  Ka: {}
  Kb: {}
# The displacement functions of figure 6 / buchner.m
definitions:
  P1: -R11*phi1 - (R12 - R12p*phi2)*phi2 - R13*phi3                           # ED
  P2: (R21 + R21p*phi1)*phi1 + (R22 + R22p*phi2)*phi2 + (R23 + R23p*phi3)*phi3  # FDP
  P3: (R31 + R31p*phi1)*phi1 + R32*phi2                                       # FDS
  P4: R41*phi1 - R42*phi2                                                     # Int
  P5: -(R51*phi1 - (R52 + R52p*phi2)*phi2 + R11*phi1 + (R12 - R12p*phi2)*phi2)  # Lum-ED
  P6: -(-R11*phi1 - R12*phi2 - R41*phi1 + R42*phi2)                           # Int-ED
# Nodes(n1, ..., n14, n0); n1-n4 are the attachment sites on the mechanism (figure 6)
nodes:
  n1: mechanical
  n2: mechanical
  n3: mechanical
  n4: mechanical
  n5: actuator
  n6: actuator
  n7: actuator
  n8: actuator
  n9: actuator
  n10: actuator
  n11: actuator
  n12: actuator
  n13: actuator
  n14: actuator
  n0: reference
branches:
  # Muscle elements
  b1: {type: force, value: F1, from: n0, to: n12, cable: true, label: extensor digitorum (ED)}
  b2: {type: force, value: F2, from: n0, to: n10, cable: true, label: flexor digitorum profundus (FDP)}
  b3: {type: force, value: F3, from: n0, to: n9, cable: true, label: flexor digitorum superficialis (FDS)}
  b4: {type: force, value: F4, from: n0, to: n8, cable: true, label: palmar and dorsal interosseus (Int)}
  b5: {type: force, value: F5, from: n10, to: n11, cable: true, label: lumbricals (Lum)}
  # ED tendon segments
  b6: {type: displacement, value: 0, from: n5, to: n1}
  b7: {type: displacement, value: 0, from: n6, to: n5}
  # ED spring divider (the extensor hood)
  b8: {type: spring, stiffness: Ka, from: n12, to: n6}
  b9: {type: spring, stiffness: Kb, from: n12, to: n7}
  b10: {type: displacement, value: 0, from: n13, to: n4}
  # Int tendon segment
  b11: {type: displacement, value: 0, from: n8, to: n4}
  # FDS tendon segment
  b12: {type: displacement, value: 0, from: n9, to: n3}
  # Lum tendon segment
  b13: {type: displacement, value: 0, from: n14, to: n5}
  # FDP tendon segment
  b14: {type: displacement, value: 0, from: n10, to: n2}
  # Displacement generators across the mechanical interface nodes
  b15: {type: displacement, value: P1, from: n0, to: n1, label: ED}
  b16: {type: displacement, value: P4, from: n0, to: n4, label: Int}
  b17: {type: displacement, value: P2, from: n0, to: n2, label: FDP}
  b18: {type: displacement, value: P3, from: n0, to: n3, label: FDS}
  # Displacement generators due to actuator loops
  b19: {type: displacement, value: P5, from: n11, to: n14, label: Lum-ED loop}
  b20: {type: displacement, value: P6, from: n7, to: n13, label: Int-ED loop}
# ActuatorBranches = {b15, b16, b17, b18, b19, b20}
torque_branches: [b15, b16, b17, b18, b19, b20]
# Section 4.3, as printed
expect:
  G:
    - [R11, -R21 - 2*R21p*phi1, -R31 - 2*R31p*phi1, -R41, R21 - R51 + 2*R21p*phi1]
    - [(Ka*R12 + Kb*R12 - 2*Ka*R12p*phi2)/(Ka + Kb), -R22 - 2*R22p*phi2, -R32, R42,
       R22 + R52 + 2*R22p*phi2 + 2*R52p*phi2]
    - [Ka*R13/(Ka + Kb), -R23 - 2*R23p*phi3, 0, 0, R13 + R23 + 2*R23p*phi3]
  S:
    - 0
    - -2*Ka*Kb*R12p*phi2*(R12p*phi2**2 - R13*phi3)/(Ka + Kb)
    - -Ka*Kb*R13*(-R12p*phi2**2 + R13*phi3)/(Ka + Kb)
