rigflow: 1
blocks:
  angle: {type: constant, value: 0.1 rad}
  volts: {type: constant, value: 2 V}
  error: {type: sum, signs: "+-"}
  y: {type: integrator}
wires:
  - angle.out -> error.in0
  - volts.out -> error.in1
  - error.out -> y.in
simulation: {t_end: 1 s}
