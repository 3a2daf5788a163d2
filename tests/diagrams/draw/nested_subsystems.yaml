# For the diagram-picture tests: subsystems nested two deep (two_lags holds two lag instances),
# element selections through subsystem ports (pick), and subsystem outputs only logged.
rigflow: 1
name: draw_nested
blocks:
  source: {type: step, time: 0.1 s}
  vector: {type: constant, value: [1, 2, 3]}
  lags:
    type: subsystem
    file: ../subsystems/two_lags.yaml
    parameters: {first: 0.2 s, second: 0.5 s}
  picked: {type: subsystem, file: ../subsystems/pick.yaml}
  total: {type: sum, signs: "++"}
wires:
  - source.out -> lags.u
  - lags.y -> total.in0
  - lags.middle -> total.in1
  - vector.out -> picked.u
log: [total.out, picked.y, picked.first]
simulation: {t_end: 1 s}
