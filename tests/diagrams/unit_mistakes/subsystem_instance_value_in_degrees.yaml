rigflow: 1
blocks:
  u: {type: step}
  lag: {type: subsystem, file: ../subsystems/lag.yaml, parameters: {tau: 5 deg}}
wires: [u.out -> lag.u]
simulation: {t_end: 1 s}
