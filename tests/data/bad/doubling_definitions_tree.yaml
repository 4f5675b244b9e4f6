# expect: {path}:26:3: error: the definition of `D10` nests functions more than 8 deep (like sin(cos(...))): each level multiplies the size of its derivative
# each definition uses the last twice: written out, 2**40 parts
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
  D2: sin(D1)*cos(D1)
  D3: sin(D2)*cos(D2)
  D4: sin(D3)*cos(D3)
  D5: sin(D4)*cos(D4)
  D6: sin(D5)*cos(D5)
  D7: sin(D6)*cos(D6)
  D8: sin(D7)*cos(D7)
  D9: sin(D8)*cos(D8)
  D10: sin(D9)*cos(D9)
  D11: sin(D10)*cos(D10)
  D12: sin(D11)*cos(D11)
  D13: sin(D12)*cos(D12)
  D14: sin(D13)*cos(D13)
  D15: sin(D14)*cos(D14)
  D16: sin(D15)*cos(D15)
  D17: sin(D16)*cos(D16)
  D18: sin(D17)*cos(D17)
  D19: sin(D18)*cos(D18)
  D20: sin(D19)*cos(D19)
  D21: sin(D20)*cos(D20)
  D22: sin(D21)*cos(D21)
  D23: sin(D22)*cos(D22)
  D24: sin(D23)*cos(D23)
  D25: sin(D24)*cos(D24)
  D26: sin(D25)*cos(D25)
  D27: sin(D26)*cos(D26)
  D28: sin(D27)*cos(D27)
  D29: sin(D28)*cos(D28)
  D30: sin(D29)*cos(D29)
  D31: sin(D30)*cos(D30)
  D32: sin(D31)*cos(D31)
  D33: sin(D32)*cos(D32)
  D34: sin(D33)*cos(D33)
  D35: sin(D34)*cos(D34)
  D36: sin(D35)*cos(D35)
  D37: sin(D36)*cos(D36)
  D38: sin(D37)*cos(D37)
  D39: sin(D38)*cos(D38)
  D40: sin(D39)*cos(D39)
nodes:
  n1: mechanical
  n2: mechanical
  n3: actuator
  n4: actuator
  n5: actuator
  base: reference
branches:
  b1: {type: displacement, value: D40, from: base, to: n1}
  b2: {type: force, value: F1, from: base, to: n3, cable: true}
  b3: {type: spring, stiffness: K, from: n3, to: n4}
  b4: {type: displacement, value: L1, from: n4, to: n1}
  b5: {type: force, value: F2, from: base, to: n5, cable: true}
  b6: {type: displacement, value: L2, from: n5, to: n2}
  b7: {type: displacement, value: P2, from: base, to: n2}
torque_branches: [b1, b7]
