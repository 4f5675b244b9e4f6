# MyoHand's index finger (MyoSuite's MyoHand model, Apache-2.0; MyoSuite 3.0.0 and
# myo-sim 0.2.4 from PyPI), made by `fingerlike import` and not edited since.  The
# model file `myohand.xml` is a wrapper of our own, since MyoSuite's scene files rely
# on path rewriting at import time (myohand_model in tests/helpers/myohand.py writes it):
#   <mujoco model="myohand">
#     <include file="SITE/myosuite/envs/myo/assets/hand/assets/myohand_assets.xml"/>
#     <compiler meshdir="SITE/myo_sim/models" texturedir="SITE/myo_sim/models"/>
#     <worldbody><include file="SITE/myosuite/envs/myo/assets/hand/assets/myohand_body.xml"/></worldbody>
#   </mujoco>
# (SITE: where `pip install --no-deps myosuite myo-sim` put the packages).  The
# correctness witness is MuJoCo itself: tests/interop/test_mujoco.py compares this file's G
# with MuJoCo's moment arms on fresh poses (within 3% RMS of each tendon's largest).
#
# Imported from a MuJoCo model by `fingerlike import` (fingerlike 0.1.0, MuJoCo 4.1.0):
#   model: myohand.xml
#   command:
#     fingerlike import myohand.xml --joints mcp2_flexion,pm2_flexion,md2_flexion --tendons FDP2,FDS2,EDC2,LU_RB2,UI_UB2 --degree 3 --expect
# Configuration: MuJoCo's joint angles (rad), over these ranges:
#   mcp2_flexion: [0, 1.5708]
#   pm2_flexion: [0, 1.5708]
#   md2_flexion: [0, 1.5708]
# Every other joint is held at 0.
# Each tendon is a force input (its tension, N) pulling from the reference; its
# route length is MuJoCo's tendon length L(q), so G = -dL/dq^T: MuJoCo's moment
# arm dL/dq (ten_J) with the opposite sign.
# Tendons:
#   FDP2 (MuJoCo `FDP2_tendon`): polynomial of total degree 3, least squares on 300 poses' lengths and moment arms (the hinge axes are not parallel (up to 0.199 rad apart))
#     moment-arm error on 200 held-out poses: RMS 0.233 mm (1.61% of its largest moment arm, 14.4 mm), largest 0.848 mm (5.88%)
#   FDS2 (MuJoCo `FDS2_tendon`): polynomial of total degree 3, least squares on 300 poses' lengths and moment arms (the hinge axes are not parallel (up to 0.199 rad apart))
#     moment-arm error on 200 held-out poses: RMS 0.11 mm (0.80% of its largest moment arm, 13.6 mm), largest 0.525 mm (3.85%)
#   EDC2 (MuJoCo `EDC2_tendon`): polynomial of total degree 3, least squares on 300 poses' lengths and moment arms (the hinge axes are not parallel (up to 0.199 rad apart))
#     moment-arm error on 200 held-out poses: RMS 0.217 mm (2.49% of its largest moment arm, 8.72 mm), largest 0.776 mm (8.90%)
#   LU_RB2 (MuJoCo `LU_RB2_tendon`): polynomial of total degree 3, least squares on 300 poses' lengths and moment arms (the hinge axes are not parallel (up to 0.199 rad apart))
#     moment-arm error on 200 held-out poses: RMS 0.0387 mm (0.99% of its largest moment arm, 3.9 mm), largest 0.171 mm (4.39%)
#   UI_UB2 (MuJoCo `UI_UB2_tendon`): polynomial of total degree 3, least squares on 300 poses' lengths and moment arms (the hinge axes are not parallel (up to 0.199 rad apart))
#     moment-arm error on 200 held-out poses: RMS 0.0174 mm (0.46% of its largest moment arm, 3.74 mm), largest 0.0789 mm (2.11%)
# Mechanism: approximate (the hinge axes are not parallel (up to 0.199 rad apart)): the chain in the plane of the first hinge, for the dynamics only; G comes from the routes
fingerlike: 1
name: myohand_index
title: "5 tendons over 3 joints of the MuJoCo model myohand"
description: "Imported from the MuJoCo model myohand.xml (MuJoCo 4.1.0) by fingerlike 0.1.0: FDP2 fitted (degree 3, held-out moment-arm RMS error 1.61%); FDS2 fitted (degree 3, held-out moment-arm RMS error 0.80%); EDC2 fitted (degree 3, held-out moment-arm RMS error 2.49%); LU_RB2 fitted (degree 3, held-out moment-arm RMS error 0.99%); UI_UB2 fitted (degree 3, held-out moment-arm RMS error 0.46%)."
configuration: [mcp2_flexion, pm2_flexion, md2_flexion]
inputs: [FDP2, FDS2, EDC2, LU_RB2, UI_UB2]
nodes:
  o: reference
  a_FDP2: {actuator: [[M_FDP2], [T_FDP2]]}
  n_FDP2: mechanical
  a_FDS2: {actuator: [[M_FDS2], [T_FDS2]]}
  n_FDS2: mechanical
  a_EDC2: {actuator: [[M_EDC2], [T_EDC2]]}
  n_EDC2: mechanical
  a_LU_RB2: {actuator: [[M_LU_RB2], [T_LU_RB2]]}
  n_LU_RB2: mechanical
  a_UI_UB2: {actuator: [[M_UI_UB2], [T_UI_UB2]]}
  n_UI_UB2: mechanical
branches:
  M_FDP2: {type: force, value: FDP2, between: [o, a_FDP2], cable: true, label: "FDP2 (MuJoCo tendon FDP2_tendon)"}
  T_FDP2: {type: displacement, value: 0, between: [a_FDP2, n_FDP2]}
  M_FDS2: {type: force, value: FDS2, between: [o, a_FDS2], cable: true, label: "FDS2 (MuJoCo tendon FDS2_tendon)"}
  T_FDS2: {type: displacement, value: 0, between: [a_FDS2, n_FDS2]}
  M_EDC2: {type: force, value: EDC2, between: [o, a_EDC2], cable: true, label: "EDC2 (MuJoCo tendon EDC2_tendon)"}
  T_EDC2: {type: displacement, value: 0, between: [a_EDC2, n_EDC2]}
  M_LU_RB2: {type: force, value: LU_RB2, between: [o, a_LU_RB2], cable: true, label: "LU_RB2 (MuJoCo tendon LU_RB2_tendon)"}
  T_LU_RB2: {type: displacement, value: 0, between: [a_LU_RB2, n_LU_RB2]}
  M_UI_UB2: {type: force, value: UI_UB2, between: [o, a_UI_UB2], cable: true, label: "UI_UB2 (MuJoCo tendon UI_UB2_tendon)"}
  T_UI_UB2: {type: displacement, value: 0, between: [a_UI_UB2, n_UI_UB2]}
geometry:
  routes:
    FDP2: {path: [M_FDP2, T_FDP2], length: "0.3889357102 - 0.008660486073*mcp2_flexion - 0.006843689616*pm2_flexion - 0.004100537753*md2_flexion - 0.002091953647*mcp2_flexion**2 - 0.0000345752404467*mcp2_flexion*pm2_flexion + 0.0000697676120698*mcp2_flexion*md2_flexion - 0.002112231204*pm2_flexion**2 + 0.0000308396402355*pm2_flexion*md2_flexion - 0.00197685146*md2_flexion**2 + 0.0000115862012225*mcp2_flexion**3 + 0.0000564600818189*mcp2_flexion**2*pm2_flexion - 0.0000526750468502*mcp2_flexion**2*md2_flexion - 0.0000073407722453*mcp2_flexion*pm2_flexion**2 - 0.0000430482514157*mcp2_flexion*pm2_flexion*md2_flexion + 0.0000200505104679*mcp2_flexion*md2_flexion**2 + 0.0004030983164*pm2_flexion**3 + 0.0000053997460665*pm2_flexion**2*md2_flexion - 0.0000003459486829*pm2_flexion*md2_flexion**2 + 0.0006077188731*md2_flexion**3"}
    FDS2: {path: [M_FDS2, T_FDS2], length: "0.3739106675 - 0.008473468865*mcp2_flexion - 0.004496696817*pm2_flexion + 0.0000081473409485*md2_flexion - 0.003490315052*mcp2_flexion**2 + 0.0000796173703996*mcp2_flexion*pm2_flexion + 0.0000086114965595*mcp2_flexion*md2_flexion - 0.002377051578*pm2_flexion**2 - 0.0000478749086907*pm2_flexion*md2_flexion + 0.0000046191295444*md2_flexion**2 + 0.000795427996*mcp2_flexion**3 - 0.0000129523227683*mcp2_flexion**2*pm2_flexion - 0.0000018275577061*mcp2_flexion**2*md2_flexion - 0.0000422408800499*mcp2_flexion*pm2_flexion**2 + 0.0000067238363669*mcp2_flexion*pm2_flexion*md2_flexion - 0.0000098587020759*mcp2_flexion*md2_flexion**2 + 0.0008608097241*pm2_flexion**3 + 0.0000272184108988*pm2_flexion**2*md2_flexion + 0.0000003772388312*pm2_flexion*md2_flexion**2 + 0.0000009678040884*md2_flexion**3"}
    EDC2: {path: [M_EDC2, T_EDC2], length: "0.4162234005 + 0.009714998843*mcp2_flexion + 0.005522783737*pm2_flexion + 0.003849804659*md2_flexion - 0.002905700636*mcp2_flexion**2 - 0.0000543290545184*mcp2_flexion*pm2_flexion - 0.0001579266226*mcp2_flexion*md2_flexion - 0.001551808695*pm2_flexion**2 - 0.0000173883393514*pm2_flexion*md2_flexion - 0.0007726371399*md2_flexion**2 + 0.000997902049*mcp2_flexion**3 + 0.0000361464914645*mcp2_flexion**2*pm2_flexion + 0.0000971425690195*mcp2_flexion**2*md2_flexion - 0.0000108060067282*mcp2_flexion*pm2_flexion**2 + 0.0000133563328859*mcp2_flexion*pm2_flexion*md2_flexion - 0.0000097667330265*mcp2_flexion*md2_flexion**2 + 0.0002583004254*pm2_flexion**3 - 0.0000168966411111*pm2_flexion**2*md2_flexion + 0.0000162083460717*pm2_flexion*md2_flexion**2 + 0.0000805455969175*md2_flexion**3"}
    LU_RB2: {path: [M_LU_RB2, T_LU_RB2], length: "0.09730383457 - 0.002899661655*mcp2_flexion + 0.003489182239*pm2_flexion + 0.0000029975424397*md2_flexion - 0.001409291606*mcp2_flexion**2 + 0.0000042167407978*mcp2_flexion*pm2_flexion - 0.0000061258690478*mcp2_flexion*md2_flexion - 0.0002009980414*pm2_flexion**2 + 0.0000042836419012*pm2_flexion*md2_flexion - 0.0000024297509586*md2_flexion**2 + 0.0007331507269*mcp2_flexion**3 - 0.0000014210758156*mcp2_flexion**2*pm2_flexion + 0.0000034683067968*mcp2_flexion**2*md2_flexion + 0.0000027996186217*mcp2_flexion*pm2_flexion**2 - 0.0000092087848523*mcp2_flexion*pm2_flexion*md2_flexion + 0.0000029443952894*mcp2_flexion*md2_flexion**2 + 0.0001425415785*pm2_flexion**3 + 0.0000004884212844*pm2_flexion**2*md2_flexion + 0.0000008395289976*pm2_flexion*md2_flexion**2 + 0.0000000128909913*md2_flexion**3"}
    UI_UB2: {path: [M_UI_UB2, T_UI_UB2], length: "0.09735502218 - 0.003590341219*mcp2_flexion + 0.002479341188*pm2_flexion + 0.0000040861381346*md2_flexion - 0.000593498918*mcp2_flexion**2 + 0.0000004226928381*mcp2_flexion*pm2_flexion - 0.0000023391618472*mcp2_flexion*md2_flexion - 0.0008818270087*pm2_flexion**2 - 0.0000098932978602*pm2_flexion*md2_flexion - 0.0000004768524276*md2_flexion**2 + 0.0007283465349*mcp2_flexion**3 - 0.0000015956563996*mcp2_flexion**2*pm2_flexion + 0.0000028054844934*mcp2_flexion**2*md2_flexion + 0.0000021234632677*mcp2_flexion*pm2_flexion**2 - 0.0000019253532336*mcp2_flexion*pm2_flexion*md2_flexion - 0.0000000867527725*mcp2_flexion*md2_flexion**2 + 0.0005322222914*pm2_flexion**3 + 0.0000053544607775*pm2_flexion**2*md2_flexion + 0.0000008752035604*pm2_flexion*md2_flexion**2 - 0.0000000608434947*md2_flexion**3"}
mechanism:
  angles: relative
  gravity: [-0.963867799524, -0.168858452352]
  links:
    - {joint: mcp2_flexion, length: 0.0424531635232, mass: 0.01,
       com: 0.0, inertia: 0.0001, range: [0.0, 1.5708]}
    - {joint: pm2_flexion, length: 0.0251259748201, mass: 0.003,
       com: 0.0, inertia: 0.0001, range: [0.0, 1.5708]}
    - {joint: md2_flexion, length: 0.0181107702763, mass: 0.002,
       com: 0.0, inertia: 0.0001, range: [0.0, 1.5708]}
# The tool's own G and S, written by `fingerlike import --expect`: a guard against
# regressions, NOT a check of correctness (the witness of that is MuJoCo itself:
# tests/interop/test_mujoco.py compares G with MuJoCo's moment arms).
expect:
  G:
    - ["-13903441467*mcp2_flexion**2/400000000000000 + 263375234251*mcp2_flexion*md2_flexion/2500000000000000 - 564600818189*mcp2_flexion*pm2_flexion/5000000000000000 + 2091953647*mcp2_flexion/500000000000 - 200505104679*md2_flexion**2/10000000000000000 + 430482514157*md2_flexion*pm2_flexion/10000000000000000 - 348838060349*md2_flexion/5000000000000000 + 73407722453*pm2_flexion**2/10000000000000000 + 345752404467*pm2_flexion/10000000000000000 + 8660486073/1000000000000", "-596570997*mcp2_flexion**2/250000000000 + 18275577061*mcp2_flexion*md2_flexion/5000000000000000 + 129523227683*mcp2_flexion*pm2_flexion/5000000000000000 + 872578763*mcp2_flexion/125000000000 + 98587020759*md2_flexion**2/10000000000000000 - 67238363669*md2_flexion*pm2_flexion/10000000000000000 - 17222993119*md2_flexion/2000000000000000 + 422408800499*pm2_flexion**2/10000000000000000 - 199043425999*pm2_flexion/2500000000000000 + 1694693773/200000000000", "-2993706147*mcp2_flexion**2/1000000000000 - 194285138039*mcp2_flexion*md2_flexion/1000000000000000 - 72292982929*mcp2_flexion*pm2_flexion/1000000000000000 + 726425159*mcp2_flexion/125000000000 + 19533466053*md2_flexion**2/2000000000000000 - 133563328859*md2_flexion*pm2_flexion/10000000000000000 + 789633113*md2_flexion/5000000000000 + 54030033641*pm2_flexion**2/5000000000000000 + 16977829537*pm2_flexion/312500000000000 - 9714998843/1000000000000", "-21994521807*mcp2_flexion**2/10000000000000 - 541922937*mcp2_flexion*md2_flexion/78125000000000 + 3552689539*mcp2_flexion*pm2_flexion/1250000000000000 + 704645803*mcp2_flexion/250000000000 - 14721976447*md2_flexion**2/5000000000000000 + 92087848523*md2_flexion*pm2_flexion/10000000000000000 + 30629345239*md2_flexion/5000000000000000 - 27996186217*pm2_flexion**2/10000000000000000 - 21083703989*pm2_flexion/5000000000000000 + 579932331/200000000000", "-21850396047*mcp2_flexion**2/10000000000000 - 14027422467*mcp2_flexion*md2_flexion/2500000000000000 + 3989140999*mcp2_flexion*pm2_flexion/1250000000000000 + 296749459*mcp2_flexion/250000000000 + 34701109*md2_flexion**2/400000000000000 + 1203345771*md2_flexion*pm2_flexion/625000000000000 + 2923952309*md2_flexion/1250000000000000 - 21234632677*pm2_flexion**2/10000000000000000 - 4226928381*pm2_flexion/10000000000000000 + 3590341219/1000000000000"]
    - ["-564600818189*mcp2_flexion**2/10000000000000000 + 430482514157*mcp2_flexion*md2_flexion/10000000000000000 + 73407722453*mcp2_flexion*pm2_flexion/5000000000000000 + 345752404467*mcp2_flexion/10000000000000000 + 3459486829*md2_flexion**2/10000000000000000 - 10799492133*md2_flexion*pm2_flexion/1000000000000000 - 61679280471*md2_flexion/2000000000000000 - 3023237373*pm2_flexion**2/2500000000000 + 528057801*pm2_flexion/125000000000 + 427730601/62500000000", "129523227683*mcp2_flexion**2/10000000000000000 - 67238363669*mcp2_flexion*md2_flexion/10000000000000000 + 422408800499*mcp2_flexion*pm2_flexion/5000000000000000 - 199043425999*mcp2_flexion/2500000000000000 - 471548539*md2_flexion**2/1250000000000000 - 68046027247*md2_flexion*pm2_flexion/1250000000000000 + 478749086907*md2_flexion/10000000000000000 - 25824291723*pm2_flexion**2/10000000000000 + 1188525789*pm2_flexion/250000000000 + 4496696817/1000000000000", "-72292982929*mcp2_flexion**2/2000000000000000 - 133563328859*mcp2_flexion*md2_flexion/10000000000000000 + 54030033641*mcp2_flexion*pm2_flexion/2500000000000000 + 16977829537*mcp2_flexion/312500000000000 - 162083460717*md2_flexion**2/10000000000000000 + 168966411111*md2_flexion*pm2_flexion/5000000000000000 + 86941696757*md2_flexion/5000000000000000 - 3874506381*pm2_flexion**2/5000000000000 + 310361739*pm2_flexion/100000000000 - 5522783737/1000000000000", "3552689539*mcp2_flexion**2/2500000000000000 + 92087848523*mcp2_flexion*md2_flexion/10000000000000000 - 27996186217*mcp2_flexion*pm2_flexion/5000000000000000 - 21083703989*mcp2_flexion/5000000000000000 - 1049411247*md2_flexion**2/1250000000000000 - 1221053211*md2_flexion*pm2_flexion/1250000000000000 - 10709104753*md2_flexion/2500000000000000 - 855249471*pm2_flexion**2/2000000000000 + 1004990207*pm2_flexion/2500000000000 - 3489182239/1000000000000", "3989140999*mcp2_flexion**2/2500000000000000 + 1203345771*mcp2_flexion*md2_flexion/625000000000000 - 21234632677*mcp2_flexion*pm2_flexion/5000000000000000 - 4226928381*mcp2_flexion/10000000000000000 - 2188008901*md2_flexion**2/2500000000000000 - 2141784311*md2_flexion*pm2_flexion/200000000000000 + 49466489301*md2_flexion/5000000000000000 - 7983334371*pm2_flexion**2/5000000000000 + 8818270087*pm2_flexion/5000000000000 - 619835297/250000000000"]
    - ["263375234251*mcp2_flexion**2/5000000000000000 - 200505104679*mcp2_flexion*md2_flexion/5000000000000000 + 430482514157*mcp2_flexion*pm2_flexion/10000000000000000 - 348838060349*mcp2_flexion/5000000000000000 - 18231566193*md2_flexion**2/10000000000000 + 3459486829*md2_flexion*pm2_flexion/5000000000000000 + 98842573*md2_flexion/25000000000 - 10799492133*pm2_flexion**2/2000000000000000 - 61679280471*pm2_flexion/2000000000000000 + 4100537753/1000000000000", "18275577061*mcp2_flexion**2/10000000000000000 + 98587020759*mcp2_flexion*md2_flexion/5000000000000000 - 67238363669*mcp2_flexion*pm2_flexion/10000000000000000 - 17222993119*mcp2_flexion/2000000000000000 - 7258530663*md2_flexion**2/2500000000000000 - 471548539*md2_flexion*pm2_flexion/625000000000000 - 11547823861*md2_flexion/1250000000000000 - 68046027247*pm2_flexion**2/2500000000000000 + 478749086907*pm2_flexion/10000000000000000 - 16294681897/2000000000000000", "-194285138039*mcp2_flexion**2/2000000000000000 + 19533466053*mcp2_flexion*md2_flexion/1000000000000000 - 133563328859*mcp2_flexion*pm2_flexion/10000000000000000 + 789633113*mcp2_flexion/5000000000000 - 96654716301*md2_flexion**2/400000000000000 - 162083460717*md2_flexion*pm2_flexion/5000000000000000 + 7726371399*md2_flexion/5000000000000 + 168966411111*pm2_flexion**2/10000000000000000 + 86941696757*pm2_flexion/5000000000000000 - 3849804659/1000000000000", "-541922937*mcp2_flexion**2/156250000000000 - 14721976447*mcp2_flexion*md2_flexion/2500000000000000 + 92087848523*mcp2_flexion*pm2_flexion/10000000000000000 + 30629345239*mcp2_flexion/5000000000000000 - 386729739*md2_flexion**2/10000000000000000 - 1049411247*md2_flexion*pm2_flexion/625000000000000 + 12148754793*md2_flexion/2500000000000000 - 1221053211*pm2_flexion**2/2500000000000000 - 10709104753*pm2_flexion/2500000000000000 - 29975424397/10000000000000000", "-14027422467*mcp2_flexion**2/5000000000000000 + 34701109*mcp2_flexion*md2_flexion/200000000000000 + 1203345771*mcp2_flexion*pm2_flexion/625000000000000 + 2923952309*mcp2_flexion/1250000000000000 + 1825304841*md2_flexion**2/10000000000000000 - 2188008901*md2_flexion*pm2_flexion/1250000000000000 + 1192131069*md2_flexion/1250000000000000 - 2141784311*pm2_flexion**2/400000000000000 + 49466489301*pm2_flexion/5000000000000000 - 20430690673/5000000000000000"]
  S: ["0", "0", "0"]
