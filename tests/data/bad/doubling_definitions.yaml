# expect: {path}:22:3: error: the definition of `D6` is too large to expand: multiplied out it could have more than 10000 terms
# each definition squares the last: the expansion doubles at every step
fingerlike: 1
name: example1
configuration: [theta]
inputs: [F1, F2]
parameters:
  R1: {}
  R2: {}
  R2p: {}
  K: {}
  L1: {}
  L2: {}
definitions:
  P1: R1*theta + L1
  P2: -(R2 + R2p*theta)*theta + L2
  D1: theta + 1
  D2: D1*D1 + theta
  D3: D2*D2 + theta
  D4: D3*D3 + theta
  D5: D4*D4 + theta
  D6: D5*D5 + theta
  D7: D6*D6 + theta
  D8: D7*D7 + theta
  D9: D8*D8 + theta
  D10: D9*D9 + theta
  D11: D10*D10 + theta
  D12: D11*D11 + theta
  D13: D12*D12 + theta
  D14: D13*D13 + theta
  D15: D14*D14 + theta
  D16: D15*D15 + theta
  D17: D16*D16 + theta
  D18: D17*D17 + theta
  D19: D18*D18 + theta
  D20: D19*D19 + theta
  D21: D20*D20 + theta
  D22: D21*D21 + theta
  D23: D22*D22 + theta
  D24: D23*D23 + theta
  D25: D24*D24 + theta
  D26: D25*D25 + theta
  D27: D26*D26 + theta
  D28: D27*D27 + theta
  D29: D28*D28 + theta
  D30: D29*D29 + theta
  D31: D30*D30 + theta
  D32: D31*D31 + theta
  D33: D32*D32 + theta
  D34: D33*D33 + theta
  D35: D34*D34 + theta
  D36: D35*D35 + theta
  D37: D36*D36 + theta
  D38: D37*D37 + theta
  D39: D38*D38 + theta
  D40: D39*D39 + theta
  D41: D40*D40 + theta
  D42: D41*D41 + theta
  D43: D42*D42 + theta
  D44: D43*D43 + theta
  D45: D44*D44 + theta
  D46: D45*D45 + theta
  D47: D46*D46 + theta
  D48: D47*D47 + theta
  D49: D48*D48 + theta
  D50: D49*D49 + theta
  D51: D50*D50 + theta
  D52: D51*D51 + theta
  D53: D52*D52 + theta
  D54: D53*D53 + theta
  D55: D54*D54 + theta
  D56: D55*D55 + theta
  D57: D56*D56 + theta
  D58: D57*D57 + theta
  D59: D58*D58 + theta
  D60: D59*D59 + theta
nodes:
  n1: mechanical
  n2: mechanical
  n3: actuator
  n4: actuator
  n5: actuator
  base: reference
branches:
  b1: {type: displacement, value: D60, from: base, to: n1}
  b2: {type: force, value: F1, from: base, to: n3, cable: true}
  b3: {type: spring, stiffness: K, from: n3, to: n4}
  b4: {type: displacement, value: L1, from: n4, to: n1}
  b5: {type: force, value: F2, from: base, to: n5, cable: true}
  b6: {type: displacement, value: L2, from: n5, to: n2}
  b7: {type: displacement, value: P2, from: base, to: n2}
torque_branches: [b1, b7]
