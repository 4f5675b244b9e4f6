# The Buchner finger (networks/buchner.yaml) with toe-region tendons in the extensor
# hood: its two springs b8 (to the terminal tendon, via the lateral bands) and b9 (the
# central slip) become `tendon` branches, slack, then a quadratic toe, then linear with
# the same stiffnesses Ka, Kb as the linear model (so the linear model is this one's
# large-load limit of the local G).  Everything else is buchner.yaml's, unchanged.
#
# Tendon parameters.  The toe ends at a strain eps_toe = 0.0152: the toe-to-linear
# strain of the tendon curve on the MaRDI portal's page "Passive Tendon Force" (QID
# Q6674125: an exponential toe to 0.01516, then linear; its source paper was not
# checked here).  The band lengths are CHOSEN (not measured here): La = 30 mm for the
# lateral bands from the hood to the terminal tendon's insertion, Lb = 15 mm for the
# central slip, of the order of the middle and distal segments (24.7 and 19.7 mm, An et
# al. 1983, in `mechanism:` below).  The geometry is zero-length (only differential
# relationships matter, as in buchner.yaml), so the slack lengths are 0 and the toe is
# given as a length: toe_length = eps_toe*L.
#
# The bands share the ED force F1: with F1 = 0 both are slack and the hood node n12 is
# not determined (a singular Jacobian, reported as such); give F1 > 0.  The toe ends at
# a band force of Ka*toe/2 (0.78 N for b8, 0.27 N for b9): above a few newtons the
# local G is the linear model's.
#
# The `expect:` block is the LINEARIZED network's G and S (each tendon replaced by its
# linear region, f = K*(x - toe/2)): G equals buchner.yaml's; S gains the toe offsets.
#
# buchner.yaml's own notes:
#
# The Buchner et al. model of the human index finger (section 4.3, figures 5 and 6)
# in the undirected form: the anatomy as nodal incidence lists, the geometry as
# the path lengths of figure 6.  The tool directs the branches and adds the six
# augmenting displacement generators (b15-b20 of the listing, appendix C.4).
# As in the listing, every tendon segment has zero length: only differential
# relationships matter for G and S.  Hinge angles phi1..phi3 are positive in
# extension; the finger is fully extended at phi = 0 (figure 6).
fingerlike: 1
name: buchner_toe
title: Buchner et al. finger with toe-region extensor-hood tendons (section 3.4)
configuration: [phi1, phi2, phi3]
inputs: [F1, F2, F3, F4, F5]
# Path-length coefficients of figure 6 (Buchner et al. quadratic approximations);
# a trailing p marks the memo's prime (R12p is R'12).  Ka, Kb: the extensor-hood
# springs of figure 5 (Ka = K/(1 - alpha), Kb = K/alpha).
#
# Numeric values.  Buchner et al.'s own table (J. Biomech. 21(6):459-468, 1988) is
# not available; the moment arms are public substitutes (docs/finger-data.md tables
# them): MyoSuite's MyoHand MuJoCo model (github.com/MyoHub/myo_sim, the files
# hand/assets/myohand_assets.xml, myohand_body.xml), index finger, r = -dL/dq
# fitted as r = a + b*q over 0-90 degrees of flexion of one joint, the others at 0
# (q = flexion angle in rad, r > 0: the tendon flexes the joint; a in mm, b in mm/rad).
#
# Derivation (one joint at a time, the others at 0).  dL/dq = -r(q) = -(a + b*q), so
#   L(q) = L0 - a*q - (b/2)*q**2,
# and with the memo's hinge angle phi = -q (positive in extension)
#   P(phi) - P(0) = a*phi - (b/2)*phi**2,  i.e.  dP/dphi = r(q = -phi) = a - b*phi.
# A flexor (a > 0) lengthens in extension, dP/dphi > 0; an extensor shortens.
# The torque of a cable of tension F is -F*dP/dphi (G = -dP/dphi column by column:
# G12 = -R21 - 2*R21p*phi1 = -dP2/dphi1), so G = -r: a flexor's column is negative
# (flexion is negative phi), an extensor's positive.  Each figure-6 term is then
# matched to a - b*phi with its printed sign:
#   +(R + Rp*phi)*phi  (P2, P3, and P4's R41):  R =  a, Rp = -b/2
#   -(R - Rp*phi)*phi  (P1's ED terms; P4's -R42*phi2): R = -a, Rp = -b/2  (a < 0)
# A fitted slope b whose term the memo does not have (EDC at MCP and DIP, FDS at PIP,
# UI at MCP and PIP, LU at MCP) is dropped: only the linear moment arm a is used.
# Every prime of the memo has a table slope, so none had to be chosen.
#
# The lumbrical (P5, F5).  In the memo its origin rides on the FDP tendon (node n10),
# so G's column 5 is FDP's -dP2/dphi plus the lumbrical's own route to the terminal
# tendon: -R51 at MCP (flexes), +(R52 + 2*R52p*phi2) at PIP (extends), +R13 at DIP
# (through the ED terminal tendon).  MyoHand's LU has a fixed origin, so its r is that
# own route, torque = -r: -R51 = -a at the MCP, so R51 = a; R52 + 2*R52p*phi2 =
# -r_PIP(q = -phi2) = -a + b*phi2, so R52 = -a,
# R52p = b/2 (b = -0.27, so R52p = -0.135 mm).  MyoHand's LU ends in the hood and has
# no DIP arm; the memo's DIP term is the ED's R13.
#
# Signs.  The memo (section 4.3) says Buchner's R41, R42 are positive; all R here are
# positive too.  All the primes come out negative: in the MyoHand data the FDP's, FDS's
# and Lum's moment arms grow with flexion (G12 = -(R21 + 2*R21p*phi1) with phi1 < 0),
# while the ED's at the PIP (R12 - 2*R12p*phi2 in P1's printed form) shrinks.  (Had
# Buchner's own primes been positive, the curvature would be the other way.)
#
# Springs: Ka, Kb are not published (docs/finger-data.md); they are CHOSEN.
# The solution splits the ED force F1 at the hood in the ratio Ka : Kb between the
# lateral bands/terminal tendon (b8, to n1 on the distal phalanx; G31 = Ka*R13/(Ka + Kb))
# and the central slip (b9-b10, to n4 on the middle phalanx).  Ratio: Ka/Kb = 1.7, the
# terminal:central slip force ratio Lee, Chen, Towles & Kamper measured in cadaver
# index fingers under EDC load (J. Biomech. Eng. 130(5):051014, 2008, abstract: about
# 1.7:1 across postures).  Size: the series spring K = Ka*Kb/(Ka + Kb) = 1259 N/m also
# gives the passive DIP stiffness dS3/dphi3 = -K*R13**2 = -0.017 N m/rad at phi = 0,
# which is of the order of measured passive finger-joint stiffness (healthy index MCP
# 0.03-0.05 N m/rad, PMC7775510 table 2).  A K equal to the tensile stiffness of isolated
# extensor-hood components (40-275 N/mm, Garcia-Elias et al., J. Hand Surg. 16A:1136,
# 1991) would make it 0.5-3.7 N m/rad, far too stiff: Ka, Kb are taken as the hood's
# effective compliance (its bands shift as well as stretch), of order 1e3 N/m.
parameters:
  R11: {value: 0.00826, unit: m, description: ED moment arm at the MCP}            # EDC at MCP: r = -8.26 + 0.78q mm; P1 term -R11*phi1 -> R11 = -a = 8.26 mm (b = 0.78 dropped: no R11p)
  R12: {value: 0.00518, unit: m, description: ED moment arm at the PIP}            # EDC at PIP: r = -5.18 + 1.89q mm; P1 term -(R12 - R12p*phi2)*phi2 -> R12 = -a = 5.18 mm
  R12p: {value: -0.000945, unit: m/rad^2, description: ED quadratic coefficient at the PIP}  # EDC at PIP: R12p = -b/2 = -0.945 mm (negative: the extensor arm R12 - 2*R12p*phi2 = 5.18 - 1.89q shrinks in flexion)
  R13: {value: 0.00365, unit: m, description: ED (terminal tendon) moment arm at the DIP}  # EDC at DIP: r = -3.65 + 1.10q mm; P1 term -R13*phi3 -> R13 = -a = 3.65 mm (b = 1.10 dropped: no R13p)
  R21: {value: 0.00878, unit: m, description: FDP moment arm at the MCP}           # FDP at MCP: r = 8.78 + 3.95q mm; P2 term +(R21 + R21p*phi1)*phi1 -> R21 = a = 8.78 mm (Ketchum 1978: 10.1 mm)
  R21p: {value: -0.001975, unit: m/rad^2, description: FDP quadratic coefficient at the MCP}  # FDP at MCP: R21p = -b/2 = -1.975 mm (flexor arm R21 + 2*R21p*phi1 = 8.78 + 3.95q grows in flexion)
  R22: {value: 0.00731, unit: m, description: FDP moment arm at the PIP}           # FDP at PIP: r = 7.31 + 2.31q mm; P2 term +(R22 + R22p*phi2)*phi2 -> R22 = a = 7.31 mm (Ketchum 1978: 9.8 mm)
  R22p: {value: -0.001155, unit: m/rad^2, description: FDP quadratic coefficient at the PIP}  # FDP at PIP: R22p = -b/2 = -1.155 mm
  R23: {value: 0.00489, unit: m, description: FDP moment arm at the DIP}           # FDP at DIP: r = 4.89 + 0.93q mm; P2 term +(R23 + R23p*phi3)*phi3 -> R23 = a = 4.89 mm (Ketchum 1978: 6.5 mm)
  R23p: {value: -0.000465, unit: m/rad^2, description: FDP quadratic coefficient at the DIP}  # FDP at DIP: R23p = -b/2 = -0.465 mm (from the table's b)
  R31: {value: 0.00942, unit: m, description: FDS moment arm at the MCP}           # FDS at MCP: r = 9.42 + 3.17q mm; P3 term +(R31 + R31p*phi1)*phi1 -> R31 = a = 9.42 mm (Ketchum 1978: 12.1 mm)
  R31p: {value: -0.001585, unit: m/rad^2, description: FDS quadratic coefficient at the MCP}  # FDS at MCP: R31p = -b/2 = -1.585 mm (from the table's b)
  R32: {value: 0.00556, unit: m, description: FDS moment arm at the PIP}           # FDS at PIP: r = 5.56 + 0.60q mm; P3 term +R32*phi2 -> R32 = a = 5.56 mm (b = 0.60 dropped: no R32p; Ketchum 1978: 8.3 mm)
  R41: {value: 0.00444, unit: m, description: Int moment arm at the MCP (palmar side)}   # UI at MCP: r = 4.44 - 2.24q mm; P4 term +R41*phi1 -> R41 = a = 4.44 mm (flexes the MCP; b dropped)
  R42: {value: 0.00185, unit: m, description: Int moment arm at the PIP (dorsal side)}   # UI at PIP: r = -1.85 - 0.76q mm; P4 term -R42*phi2 -> R42 = -a = 1.85 mm (extends the PIP; b dropped)
  R51: {value: 0.00377, unit: m, description: Lum moment arm at the MCP (palmar side)}   # LU at MCP: r = 3.77 - 0.67q mm; G15 = -dP2/dphi1 - R51 -> R51 = a = 3.77 mm (flexes the MCP; b dropped)
  R52: {value: 0.00332, unit: m, description: Lum moment arm at the PIP (dorsal side)}   # LU at PIP: r = -3.32 - 0.27q mm; G25 = -dP2/dphi2 + R52 + 2*R52p*phi2 -> R52 = -a = 3.32 mm (extends the PIP)
  R52p: {value: -0.000135, unit: m/rad^2, description: Lum quadratic coefficient at the PIP}  # LU at PIP: R52 + 2*R52p*phi2 = -r(q = -phi2) = 3.32 - 0.27*phi2 mm -> R52p = b/2 = -0.135 mm
  Ka: {value: 3400, unit: N/m, description: extensor-hood spring to the terminal tendon (lateral bands)}  # CHOSEN (not published): Ka/Kb = 1.7 (terminal:central slip force, Lee et al. 2008); K = Ka*Kb/(Ka + Kb) = 1259 N/m
  Kb: {value: 2000, unit: N/m, description: extensor-hood spring to the central slip (medial band)}      # CHOSEN (not published): see the note above; alpha = Ka/(Ka + Kb) = 0.63 (Ka = K/(1 - alpha), Kb = K/alpha)
  eps_toe: {value: 0.0152, description: tendon strain at the end of the toe region}   # MaRDI "Passive Tendon Force" (Q6674125): 0.01516
  La: {value: 0.030, unit: m, description: length of the lateral bands (hood to terminal tendon)}   # CHOSEN
  Lb: {value: 0.015, unit: m, description: length of the central slip}                             # CHOSEN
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
  # ED tendon divider (the extensor hood): toe-region tendons, written from the hood n12
  b8: {type: tendon, stiffness: Ka, toe_length: eps_toe*La, between: [n12, n6], label: lateral bands}
  b9: {type: tendon, stiffness: Kb, toe_length: eps_toe*Lb, between: [n12, n7], label: central slip}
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
# The finger's segments (Corollary 1's left-hand side), for `fingerlike trajectory`.
# Lengths: An et al. 1983; masses and inertias (about the centre of mass, flexion axis):
# Wu et al., J. Biomech. 41:668 (2008); both as the AnyBody model repository gives
# them (github.com/AnyBody/ammr, Application/Beta/IndexFinger_JohnWu/Model/
# Index_parameters.any; docs/finger-data.md tables them).  CHOSEN, not published: each centre
# of mass at half its segment's length, and the joint ranges (MCP 0-90, PIP 0-100,
# DIP 0-80 degrees of flexion, typical active ranges).  The hinge angles are the
# memo's phi (positive in extension, counterclockwise), so with the finger pointing
# along +x and gravity along -y the hand is palm down and gravity flexes the finger.
mechanism:
  angles: relative
  gravity: [0, -9.81]
  links:
    - {name: proximal, joint: phi1, length: 0.0436, mass: 1.55e-2, com: 0.0218,
       inertia: 2.83e-6, range: [-pi/2, 0]}
    - {name: middle, joint: phi2, length: 0.0247, mass: 6.79e-3, com: 0.01235,
       inertia: 4.51e-7, range: [-100*pi/180, 0]}
    - {name: distal, joint: phi3, length: 0.0197, mass: 3.91e-3, com: 0.00985,
       inertia: 1.70e-7, range: [-80*pi/180, 0]}
# The linearized network (each tendon replaced by its linear region), as the tool
# prints it; G is buchner.yaml's
expect:
  G:
    - [R11, -R21 - 2*R21p*phi1, -R31 - 2*R31p*phi1, -R41, R21 - R51 + 2*R21p*phi1]
    - [(Ka*R12 + Kb*R12 - 2*Ka*R12p*phi2)/(Ka + Kb), -R22 - 2*R22p*phi2, -R32, R42,
       R22 + R52 + 2*R22p*phi2 + 2*R52p*phi2]
    - [Ka*R13/(Ka + Kb), -R23 - 2*R23p*phi3, 0, 0, R13 + R23 + 2*R23p*phi3]
  S:
    - 0
    - (Ka*Kb*La*R12p*eps_toe*phi2 - Ka*Kb*Lb*R12p*eps_toe*phi2 - 2*Ka*Kb*R12p**2*phi2**3 + 2*Ka*Kb*R12p*R13*phi2*phi3)/(Ka + Kb)
    - (-Ka*Kb*La*R13*eps_toe/2 + Ka*Kb*Lb*R13*eps_toe/2 + Ka*Kb*R12p*R13*phi2**2 - Ka*Kb*R13**2*phi3)/(Ka + Kb)
