rigflow: 1
blocks:
  u: {type: constant, value: 1}
  h: {type: zero_order_hold, period: 0.1 s, offset: 2 V}
wires: [u.out -> h.in]
simulation: {t_end: 1 s}
