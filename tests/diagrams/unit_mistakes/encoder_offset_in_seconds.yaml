rigflow: 1
blocks:
  c: {type: constant, value: 0}
  enc: {type: encoder_input, counts_per_revolution: 2000, offset: 1 s, period: 1 ms}
wires: [c.out -> enc.angle]
simulation: {t_end: 1 s}
