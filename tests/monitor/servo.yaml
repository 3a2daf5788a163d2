rigflow: 1
name: servo
description: A first-order servo with a tunable set-point and gain, for the monitor's tests.
blocks:
  setpoint: {type: constant, value: 1, tunable: [value]}
  error: {type: sum, signs: "+-"}
  k: {type: gain, k: 5, tunable: [{k: [0, 50]}]}
  y: {type: integrator}
wires: [setpoint.out -> error.in0, y.out -> error.in1, error.out -> k.in, k.out -> y.in]
log: [y.out, setpoint.out, error.out, k.out]
simulation: {t_end: 5 s, solver: {method: rk4, step: 1e-3}}
