rigflow: 1
blocks:
  c: {type: constant, value: 0}
  prop: {type: propeller_thrust, time_constant: 20 Hz}
wires: [c.out -> prop.command]
simulation: {t_end: 1 s}
