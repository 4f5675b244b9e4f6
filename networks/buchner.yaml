# The Buchner et al. model of the human index finger (section 4.3, figures 5 and 6)
# in the undirected form: the anatomy as nodal incidence lists, the geometry as
# the path lengths of figure 6.  The tool directs the branches and adds the six
# augmenting displacement generators (b15-b20 of the listing, appendix C.4).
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
# Figure 6: n1-n4 are the attachment sites on the mechanism; the incidence
# lists give the 1-D arrangement at each actuator node (figure 2)
nodes:
  n0: reference
  n1: mechanical                       # ED insertion
  n2: mechanical                       # FDP insertion
  n3: mechanical                       # FDS insertion
  n4: mechanical                       # Int insertion
  n5: {actuator: [[b7, b13], [b6]]}    # ED terminal tendon joined by the lumbrical
  n6: {actuator: [[b8], [b7]]}
  n7: {actuator: [[b9], [b10]]}
  n8: {actuator: [[b4], [b11]]}
  n9: {actuator: [[b3], [b12]]}
  n10: {actuator: [[b2], [b5, b14]]}   # the lumbrical branches off the FDP tendon
  n11: {actuator: [[b5], [b13]]}
  n12: {actuator: [[b1], [b8, b9]]}    # the ED tendon splits at the extensor hood
branches:
  # Muscle elements
  b1: {type: force, value: F1, between: [n0, n12], cable: true, label: extensor digitorum (ED)}
  b2: {type: force, value: F2, between: [n0, n10], cable: true, label: flexor digitorum profundus (FDP)}
  b3: {type: force, value: F3, between: [n0, n9], cable: true, label: flexor digitorum superficialis (FDS)}
  b4: {type: force, value: F4, between: [n0, n8], cable: true, label: palmar and dorsal interosseus (Int)}
  b5: {type: force, value: F5, between: [n10, n11], cable: true, label: lumbricals (Lum)}
  # ED tendon segments (zero length: only differential relationships matter)
  b6: {type: displacement, value: 0, between: [n5, n1]}
  b7: {type: displacement, value: 0, between: [n6, n5]}
  # ED spring divider (the extensor hood)
  b8: {type: spring, stiffness: Ka, between: [n12, n6]}
  b9: {type: spring, stiffness: Kb, between: [n12, n7]}
  # Int-ED band to the Int insertion: closes the Int-ED loop
  b10: {type: displacement, value: 0, between: [n7, n4]}
  # Int, FDS, Lum and FDP tendon segments
  b11: {type: displacement, value: 0, between: [n8, n4]}
  b12: {type: displacement, value: 0, between: [n9, n3]}
  b13: {type: displacement, value: 0, between: [n11, n5]}
  b14: {type: displacement, value: 0, between: [n10, n2]}
geometry:
  attachments:          # origin-to-insertion lengths (b15-b18 of the listing)
    n1: P1              # ED
    n2: P2              # FDP
    n3: P3              # FDS
    n4: P4              # Int
  loops:                # the two actuator loops (b20 and b19 of the listing)
    b10: P6             # Int-ED loop
    b13: P5             # Lum-ED loop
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
