rigflow: 1
blocks:
  plant: {type: tlip}
  volts: {type: constant, value: 2 V}
  join: {type: mux, inputs: 2}
  split: {type: demux, outputs: 2}
wires:
  - plant.x[1] -> join.in0
  - volts.out -> join.in1
  - join.out -> split.in
  - split.out0 -> plant.V
simulation: {t_end: 1 s}
