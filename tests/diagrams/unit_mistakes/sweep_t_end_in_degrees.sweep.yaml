rigflow_sweep: 1
diagram: sweep_target.yaml
t_end: 10 deg
variables:
  T: {grid: {from: 0.1 s, to: 1 s, count: 3}}
set:
  tau: T
metrics:
  last: {final: y.out}
