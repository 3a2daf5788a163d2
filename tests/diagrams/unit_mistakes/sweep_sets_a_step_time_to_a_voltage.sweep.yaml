rigflow_sweep: 1
diagram: sweep_target.yaml
variables:
  level: {list: [1 V, 2 V]}
set:
  u.time: level
metrics:
  last: {final: y.out}
