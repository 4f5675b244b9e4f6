# expect: {path}:23:3: error: the routes do not determine the loop closed by `K` (its entry c_K): add a route that runs through `K`
# The route form of undirected_loop_through_one_pulley_side.yaml: the loop through ONE
# side of the pulley (o -M- h -P_1- c -K- o) needs a route through its closing branch;
# only a loop in by one side and out by the other closes at the axle by itself.
fingerlike: 1
name: one_side
configuration: [theta]
inputs: [F]
parameters:
  R1: {}
  R2: {}
  k: {}
nodes:
  o: reference
  h: {actuator: [[M], [P]]}
  c: mechanical
  d: mechanical
branches:
  M: {type: force, value: F, between: [o, h], cable: true}
  P: {type: pulley, between: [c, d], axle: h}
  K: {type: spring, stiffness: k, between: [c, o]}
geometry:
  routes:
    to_c: {path: [M, P_1], length: R1*theta}
    to_d: {path: [M, P_2], length: R2*theta}
