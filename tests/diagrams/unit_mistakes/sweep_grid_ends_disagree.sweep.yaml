rigflow_sweep: 1
diagram: sweep_target.yaml
variables:
  T: {grid: {from: 0.1 s, to: 1 V, count: 3}}
set:
  tau: T
metrics:
  last: {final: y.out}
