# An extensor-hood-like split on a two-joint finger (the PIP and DIP joints; the
# proximal phalanx is held fixed and is the reference).  The extensor muscle's
# tendon splits at the hood (node s, like n12 of the Buchner model, memo
# section 4.3, figures 5 and 6) into two compliant bands:
#   the central slip (spring Ka, cable Lc): dorsal to the PIP joint, inserts on
#     the middle phalanx (n1);
#   the lateral band (spring Kb, cable Ll), dorsal to the PIP joint, joins at
#     node h the oblique retinacular ligament (ORL) and goes on as the terminal
#     tendon (cable Lt), dorsal to the DIP joint, to the distal phalanx (n2):
#     it inserts further out and crosses both joints.
# The ORL (Landsmeer's ligament) is a passive spring Ko from the proximal
# phalanx, palmar to the PIP joint, into the lateral band at h.  It closes an
# actuator loop base -> s -> nb -> h <- base (closing branch b7, entry
# loops.b7).  A flexor (FDP, cable Lp) palmar to both joints inserts on the
# distal phalanx (n3).  Method: memo sections 3.2 (directions, augmentation),
# 3.3 (Theorem 2) and 4.3 (the Buchner spring divider b8/b9 and the loop
# displacement generators b19/b20); docs/network-file.md ("From G° to G*",
# augmentation) for the loop entry.
#
# Angles q1 (PIP) and q2 (DIP) are positive in FLEXION.  Origin-to-insertion
# lengths (definitions): Pc (ED via the central slip), Pl (ED via the lateral
# band and terminal tendon), Po (ORL via the terminal tendon), Pp (FDP).  The
# DIP moment arm of the terminal tendon grows with flexion (Rl2 + Rl2p*q2).
#
# Hand derivation (statics / virtual work; e = positions along the tendons):
#   Tree: b1 b2 b3 b4 b5 b6 b8 b9 (all outward), closing branch b7.
#   e_n1 = Pc, e_n2 = Pl, e_n3 = Pp (attachments);  e_h = Pl - Lt;
#   e_na = Pc - Lc;  e_nb = Pl - Lt - Ll;  e_s is unknown.
#   Loop entry (walk b7's direction base -> h, back down the tree h -> nb -> s
#   -> base; both routes run outward from base):
#     c = l(tree route to h) - l(route through b7) = (Pl - Lt) - (Po - Lt) = Pl - Po
#   so the ORL's length is x7 = e_h - c = Po - Lt, its tension
#     fo = Ko*(Po - Lt - ro).
#   Bands: fa = Ka*(yc - e_s), fb = Kb*(yl - e_s) with yc = Pc - Lc - rc,
#   yl = Pl - Lt - Ll - rl; the hood node s balances F1 = fa + fb, hence
#     fa = Ka/(Ka+Kb)*F1 + K*(yc - yl),  fb = Kb/(Ka+Kb)*F1 - K*(yc - yl),
#     K = Ka*Kb/(Ka+Kb) (the bands' series stiffness; Buchner's K).
#   Forces on the augmenting branches: f(attach_n1) = -fa,
#   f(attach_n2) = -(fb + fo) (the terminal tendon carries both),
#   f(attach_n3) = -F2, f(close_b7) = fo; with tau = sum_a (D_q P_a)^T f_a and
#   D_q c = D_q Pl - D_q Po the ORL's terms collapse to its own path:
#     tau = -(D Pc)^T fa - (D Pl)^T fb - (D Po)^T fo - (D Pp)^T F2
#   with D Pc = [Rc1, 0], D Pl = [Rl1, Rl2 + 2*Rl2p*q2],
#   D Po = [-Ro1, Rl2 + 2*Rl2p*q2], D Pp = [-Rp1, -Rp2]:
#     G = [[-(Ka*Rc1 + Kb*Rl1)/(Ka+Kb),       Rp1],
#          [-Kb*(Rl2 + 2*Rl2p*q2)/(Ka+Kb),    Rp2]]
#     S = -K*(yc - yl)*(D Pc - D Pl)^T - fo*(D Po)^T
#       = [-K*(yc - yl)*(Rc1 - Rl1) + Ro1*fo,
#           K*(yc - yl)*(Rl2 + 2*Rl2p*q2) - (Rl2 + 2*Rl2p*q2)*fo]
#   The band term of S vanishes only if the two band paths change length
#   alike (Rc1 = Rl1 and no DIP crossing); the ORL term is the PIP-DIP
#   tenodesis: extending the PIP (q1 < 0) stretches the ORL and extends the DIP.
#   (Linear springs: valid while the bands and the ORL stay taut.)
fingerlike: 1
name: hood_split
title: Extensor hood split with an oblique retinacular ligament loop (sections 3.2, 3.3, 4.3)
configuration: [q1, q2]
inputs: [F1, F2]
parameters:
  Ka: {unit: N/m, description: stiffness of the central slip (first band)}
  Kb: {unit: N/m, description: stiffness of the lateral band (second band)}
  Ko: {unit: N/m, description: stiffness of the oblique retinacular ligament}
  rc: {unit: m, description: rest length of the central slip's spring}
  rl: {unit: m, description: rest length of the lateral band's spring}
  ro: {unit: m, description: rest length of the ORL}
  Rc1: {unit: m, description: moment arm of the central slip at the PIP joint (dorsal)}
  Rl1: {unit: m, description: moment arm of the lateral band at the PIP joint (dorsal)}
  Rl2: {unit: m, description: "moment arm of the terminal tendon at the DIP joint (dorsal), at q2 = 0"}
  Rl2p: {unit: m, latex: "R'_{l2}", description: growth of the DIP moment arm with flexion}
  Ro1: {unit: m, description: moment arm of the ORL at the PIP joint (palmar)}
  Rp1: {unit: m, description: moment arm of the FDP at the PIP joint (palmar)}
  Rp2: {unit: m, description: moment arm of the FDP at the DIP joint (palmar)}
  Dc: {unit: m, description: ED origin to central-slip insertion at q = 0}
  Dl: {unit: m, description: ED origin to terminal-tendon insertion via the lateral band at q = 0}
  Do: {unit: m, description: ORL origin to terminal-tendon insertion at q = 0}
  Dp: {unit: m, description: FDP origin to insertion at q = 0}
  Lc: {unit: m, description: length of the central slip's cable (spring to insertion)}
  Ll: {unit: m, description: length of the lateral band's cable (spring to node h)}
  Lt: {unit: m, description: length of the terminal tendon (h to insertion)}
  Lp: {unit: m, description: length of the FDP tendon}
# Origin-to-insertion lengths (flexion positive: dorsal paths lengthen)
definitions:
  Pc: Dc + Rc1*q1                          # ED via the central slip
  Pl: Dl + Rl1*q1 + (Rl2 + Rl2p*q2)*q2     # ED via the lateral band + terminal tendon
  Po: Do - Ro1*q1 + (Rl2 + Rl2p*q2)*q2     # ORL + terminal tendon (shares the DIP crossing)
  Pp: Dp - Rp1*q1 - Rp2*q2                 # FDP
  # for the expect block
  yc: Pc - Lc - rc                         # central slip: e_s at which its spring is at rest
  yl: Pl - Lt - Ll - rl                    # lateral band: e_s at which its spring is at rest
  fo: Ko*(Po - Lt - ro)                    # ORL tension
nodes:
  base: reference            # the proximal phalanx (muscle and ORL origins)
  n1: mechanical             # central slip insertion (middle phalanx)
  n2: mechanical             # terminal tendon insertion (distal phalanx)
  n3: mechanical             # FDP insertion (distal phalanx)
  s: {actuator: [[b1], [b2, b4]]}    # the hood: the ED tendon splits into two bands
  na: {actuator: [[b2], [b3]]}
  nb: {actuator: [[b4], [b5]]}
  h: {actuator: [[b5, b7], [b6]]}    # lateral band and ORL pull the terminal tendon together
  k: {actuator: [[b8], [b9]]}
branches:
  b1: {type: force, value: F1, between: [base, s], cable: true, label: extensor (ED)}
  b2: {type: spring, stiffness: Ka, rest_length: rc, between: [s, na], label: central slip spring}
  b3: {type: displacement, value: Lc, between: [na, n1], label: central slip}
  b4: {type: spring, stiffness: Kb, rest_length: rl, between: [s, nb], label: lateral band spring}
  b5: {type: displacement, value: Ll, between: [nb, h], label: lateral band}
  b6: {type: displacement, value: Lt, between: [h, n2], label: terminal tendon}
  b7: {type: spring, stiffness: Ko, rest_length: ro, between: [base, h], label: oblique retinacular ligament}
  b8: {type: force, value: F2, between: [base, k], cable: true, label: flexor (FDP)}
  b9: {type: displacement, value: Lp, between: [k, n3], label: FDP tendon}
geometry:
  attachments:
    n1: Pc
    n2: Pl
    n3: Pp
  loops:
    b7: Pl - Po              # l(tree route to h) - l(ORL route to h); the Lt's cancel
expect:
  G:
    - [-(Ka*Rc1 + Kb*Rl1)/(Ka + Kb), Rp1]
    - [-Kb*(Rl2 + 2*Rl2p*q2)/(Ka + Kb), Rp2]
  S:
    - -Ka*Kb/(Ka + Kb)*(yc - yl)*(Rc1 - Rl1) + Ro1*fo
    - Ka*Kb/(Ka + Kb)*(yc - yl)*(Rl2 + 2*Rl2p*q2) - (Rl2 + 2*Rl2p*q2)*fo
