rigflow: 1
description: The diagram the sweep files of the unit-mistake catalogue vary; it is itself correct.
parameters: {tau: 0.5 s}
blocks:
  u: {type: step, time: 0.1 s}
  e: {type: sum, signs: "+-"}
  k: {type: gain, k: 1/tau}
  y: {type: integrator}
wires: [u.out -> e.in0, y.out -> e.in1, e.out -> k.in, k.out -> y.in]
simulation: {t_end: 1 s}
