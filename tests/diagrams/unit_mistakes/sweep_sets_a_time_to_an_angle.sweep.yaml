rigflow_sweep: 1
diagram: sweep_target.yaml
variables:
  A: {list: [10 deg, 20 deg]}
set:
  tau: 2*A
metrics:
  last: {final: y.out}
