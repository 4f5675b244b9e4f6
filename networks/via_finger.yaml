# A planar three-joint index finger whose tendon geometry is given by points on the
# bones (as MuJoCo sites and OpenSim path points are), not by hand-written lengths:
# the tool derives every origin-to-insertion length l(phi) from the `mechanism:`
# section's forward kinematics (fingerlike_cli/geometry/via_points.py) and G = -(dl/dphi)^T
# column by column (memo sections 3-4).  Three muscles:
#
#   F1  flexor (FDP-like), palmar side, over link-fixed VIA POINTS just before and
#       after each joint: a straight segment crosses each joint, so its moment arm
#       varies with the posture (the "variable moment arm" of memo section 4.3) and,
#       as in the MyoHand data, grows with flexion (bowstringing).
#   F2  extensor (EDC-like), dorsal side, over circular PULLEYS centred on the three
#       joints: tangent, arc r*angle, tangent, so dl/dphi_j = -r_j exactly (the
#       memo's constant moment arm, section 4), whatever the other joints do.
#   F3  a split tendon (an intrinsic muscle, lumbrical-like): palmar to the MCP (it
#       flexes it, over via points), then dorsal through the extensor hood, where it
#       pulls the axle of a floating frictionless PULLEY ELEMENT (branch H).  The
#       pulley's cable runs on as the central slip (over a PIP pulley, inserting on
#       the middle phalanx, node nc) and as the terminal tendon (over PIP and DIP
#       pulleys, inserting on the distal phalanx, node nt).  The cable has one
#       tension, F3/2 in each slip, and the lengths obey MuJoCo's divisor-2 pulley
#       rule: l_F3 = l_0 + (l_c + l_t)/2, so G's column 3 is the average of the two
#       routes' -dl/dphi.  The hood is placed at a site on the proximal phalanx
#       (where MuJoCo's pulley branches would start), so both routes share the
#       points up to it.
#
# Conventions (those of buchner.yaml and fingerlike_cli/geometry/mechanics.py): the finger
# points along +x when extended (phi = 0); hinge angles phi1 (MCP), phi2 (PIP),
# phi3 (DIP) are positive counterclockwise = in EXTENSION, so flexion is phi < 0 and
# the palmar side is -y.  A point's `at` is [x, y] in metres in its body's frame: the
# base (metacarpal, world frame, the MCP axis at the origin) or a link (its frame at
# its proximal joint, x along the link).  The extensor runs left to right over the
# tops of its pulleys: clockwise (`turn: cw`).  Every tendon segment is a zero-length
# displacement branch: only the routes' lengths matter for G and S (S = 0 here:
# no springs).
#
# Numbers.  Link lengths, masses, inertias and joint ranges: as in buchner.yaml (An
# et al. 1983; Wu et al., J. Biomech. 41:668, 2008; ranges CHOSEN there).  Moment
# arms at full extension: MyoSuite's MyoHand MuJoCo model (github.com/MyoHub/myo_sim),
# index finger, as docs/finger-data.md tables it, r = a + b*q (q = flexion, rad, a in mm):
#   FDP  MCP 8.78 + 3.95q, PIP 7.31 + 2.31q, DIP 4.89 + 0.93q
#   EDC  MCP -8.26,        PIP -5.18,        DIP -3.65   (slopes dropped: pulleys)
#   LU   MCP 3.77,         PIP -3.32
# Flexor: the two via points beside a joint lie a (the joint's FDP moment arm at
# q = 0) below the links' axes, so at phi = 0 the moment arm is exactly a.  Their
# distances from the joint (before/after: MCP 11.5/13, PIP 9.5/14, DIP 9.5/4.5 mm)
# are CHOSEN, by a grid search, to follow MyoHand's a + b*q over the joint's range
# (within 0.9, 2.0, 1.0 mm; e.g. MCP 14.4 vs 15.0 mm at 90 deg) while the segment
# across the joint stays at least 5 mm long: closer points pass each other in deep
# flexion (at PIP 8 mm either side meet at 95 deg), where the length's derivative
# is singular and the moment arm changes sign.  Extensor pulley radii: EDC's a
# (8.26, 5.18, 3.65 mm); its via points beside the pulleys (2.5-3 mm inside the
# radius height, 6-12 mm from the joint) are CHOSEN, so that the tendon wraps each
# pulley over the whole range.  Split tendon: LU's MCP arm 3.77 mm (via points 8 mm
# either side of the MCP, CHOSEN), PIP pulley radius LU's 3.32 mm, DIP pulley
# radius EDC's 3.65 mm (the terminal tendon is the extensor's, as buchner.yaml's
# R13); the hood site (30 mm along the proximal phalanx, 4 mm dorsal), the slips'
# via points and insertions (5 mm past the joint, 2.5-3 mm dorsal) are CHOSEN.
# Origins on the forearm (x = -80 mm, -30 mm) are CHOSEN; a segment between two
# points on one body has a constant length, so they do not affect G.
fingerlike: 1
name: via_finger
title: Three-joint finger with via-point, joint-pulley and pulley-element tendon routes
configuration: [phi1, phi2, phi3]
inputs: [F1, F2, F3]
nodes:
  o: reference                     # the forearm and the metacarpal (the base)
  nf: mechanical                   # flexor insertion (distal phalanx, palmar)
  ne: mechanical                   # extensor insertion (distal phalanx, dorsal)
  nc: mechanical                   # central slip insertion (middle phalanx, dorsal)
  nt: mechanical                   # terminal tendon insertion (distal phalanx, dorsal)
  af: {actuator: [[Mf], [Tf]]}     # flexor muscle-tendon junction
  ae: {actuator: [[Me], [Te]]}     # extensor muscle-tendon junction
  h: {actuator: [[Ml], [H]]}       # the hood: the split tendon's floating pulley axle
branches:
  Mf: {type: force, value: F1, between: [o, af], cable: true, label: flexor (FDP-like)}
  Tf: {type: displacement, value: 0, between: [af, nf]}
  Me: {type: force, value: F2, between: [o, ae], cable: true, label: extensor (EDC-like)}
  Te: {type: displacement, value: 0, between: [ae, ne]}
  Ml: {type: force, value: F3, between: [o, h], cable: true, label: intrinsic (lumbrical-like)}
  # The floating pulley: its cable runs from nc round the axle h to nt; its sides
  # are the branches H_1 (nc - h, the central slip) and H_2 (nt - h, the terminal
  # tendon), of equal tension, x_H_1 + x_H_2 = 0.
  H: {type: pulley, between: [nc, nt], axle: h, label: extensor hood (floating pulley)}
geometry:
  routes:
    flexor:
      path: [Mf, Tf]
      points:
        - {body: base, at: [-0.080, -0.00878]}      # origin (forearm)
        - {body: base, at: [-0.0115, -0.00878]}     # before the MCP
        - {body: proximal, at: [0.013, -0.00878]}   # after the MCP
        - {body: proximal, at: [0.0341, -0.00731]}  # before the PIP (43.6 - 9.5 mm)
        - {body: middle, at: [0.014, -0.00731]}     # after the PIP
        - {body: middle, at: [0.0152, -0.00489]}    # before the DIP (24.7 - 9.5 mm)
        - {body: distal, at: [0.0045, -0.00489]}    # insertion
    extensor:
      path: [Me, Te]
      points:
        - {body: base, at: [-0.080, 0.006]}         # origin (forearm)
        - {body: base, at: [-0.012, 0.006]}
        - {pulley: phi1, radius: 0.00826, turn: cw}
        - {body: proximal, at: [0.012, 0.006]}
        - {body: proximal, at: [0.0356, 0.004]}     # 43.6 - 8 mm
        - {pulley: phi2, radius: 0.00518, turn: cw}
        - {body: middle, at: [0.008, 0.004]}
        - {body: middle, at: [0.0187, 0.003]}       # 24.7 - 6 mm
        - {pulley: phi3, radius: 0.00365, turn: cw}
        - {body: distal, at: [0.006, 0.003]}        # insertion
    central_slip:                    # the split tendon's first route: origin -> hood -> nc
      path: [Ml, H_1]
      points:
        - {body: base, at: [-0.030, -0.00377]}      # origin (palm)
        - {body: base, at: [-0.008, -0.00377]}      # palmar to the MCP
        - {body: proximal, at: [0.008, -0.00377]}
        - {body: proximal, at: [0.030, 0.004]}      # the hood (pulley) site
        - {body: proximal, at: [0.0376, 0.003]}     # 43.6 - 6 mm
        - {pulley: phi2, radius: 0.00332, turn: cw}
        - {body: middle, at: [0.005, 0.003]}        # insertion (middle phalanx base)
    terminal:                        # the second: origin -> hood -> nt (shares the prefix)
      path: [Ml, H_2]
      points:
        - {body: base, at: [-0.030, -0.00377]}
        - {body: base, at: [-0.008, -0.00377]}
        - {body: proximal, at: [0.008, -0.00377]}
        - {body: proximal, at: [0.030, 0.004]}      # the hood (pulley) site
        - {body: proximal, at: [0.0376, 0.003]}
        - {pulley: phi2, radius: 0.00332, turn: cw}
        - {body: middle, at: [0.005, 0.003]}
        - {body: middle, at: [0.0197, 0.0025]}      # 24.7 - 5 mm
        - {pulley: phi3, radius: 0.00365, turn: cw}
        - {body: distal, at: [0.005, 0.0025]}       # insertion (distal phalanx base)
# The finger's segments, as in buchner.yaml (see its comments for the sources).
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
# Derived by hand (the memo's tau = -(dl/dphi)^T F, section 3.3).  A flexor segment
# from B, fixed before joint j (in the frame of link j-1, relative to the joint),
# to P, fixed after it (in link j's frame), has
#   l_j^2 = |B|^2 + |P|^2 - 2*(C*cos(phi_j) + D*sin(phi_j)),
#   C = Bx*Px + By*Py,  D = By*Px - Bx*Py,
# so G = -dl_j/dphi_j = (D*cos(phi_j) - C*sin(phi_j))/l_j; the other segments lie on
# one body (constant).  Flexor, B and P in mm: MCP (-11.5, -8.78), (13, -8.78); PIP
# (-9.5, -7.31), (14, -7.31); DIP (-9.5, -4.89), (4.5, -4.89).  The split tendon's
# MCP: (-8, -3.77), (8, -3.77).  A joint pulley gives G = +r (cw, over the top).  The
# split tendon's column is the average of its routes' (the pulley element): at the PIP
# both slips cross the 3.32 mm pulley, (3.32 + 3.32)/2; at the DIP only the terminal
# one crosses the 3.65 mm pulley, 3.65/2 (the hood halves its moment arm).
expect:
  G:
    - ["(-0.00021511*cos(phi1) + 0.0000724116*sin(phi1))/sqrt(0.0004554268 + 0.0001448232*cos(phi1) + 0.00043022*sin(phi1))",
       0.00826,
       "(-0.00006032*cos(phi1) + 0.0000497871*sin(phi1))/sqrt(0.0001564258 + 0.0000995742*cos(phi1) + 0.00012064*sin(phi1))"]
    - ["(-0.000171785*cos(phi2) + 0.0000795639*sin(phi2))/sqrt(0.0003931222 + 0.0001591278*cos(phi2) + 0.00034357*sin(phi2))",
       0.00518, 0.00332]
    - ["(-0.00006846*cos(phi3) + 0.0000188379*sin(phi3))/sqrt(0.0001583242 + 0.0000376758*cos(phi3) + 0.00013692*sin(phi3))",
       0.00365, 0.00365/2]
  S: [0, 0, 0]
