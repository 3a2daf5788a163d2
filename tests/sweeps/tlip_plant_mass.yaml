# The pendulum's upper-link mass varied: the LQR trims and linearises the plant, so every run
# designs again (tests/framework/sweep_worker_test.cc).
rigflow_sweep: 1
diagram: ../../diagrams/tlip_momentum.yaml
t_end: 1 s
variables:
  mass: {list: [0.9, 1.0, 1.1]}
set:
  plant.m3: mass * 0.035   # 0.9, 1 and 1.1 times the upper link mass of Table 1 (papers.md)
metrics:
  peak_rate: {max_abs: "plant.x[1]"}
  final_angle: {final: "plant.x[0]"}
