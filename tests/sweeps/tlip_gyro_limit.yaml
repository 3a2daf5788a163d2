# The pendulum's gyro saturation limit varied: no design reads it, so a sweep worker rebuilds the
# diagram for each run but keeps the LQR's design (tests/framework/sweep_worker_test.cc).
rigflow_sweep: 1
diagram: ../../diagrams/tlip_momentum.yaml
t_end: 1 s
variables:
  limit: {list: [1.2, 1.5, 1.8]}
set:
  gyro.upper: limit
  gyro.lower: -limit
metrics:
  peak_rate: {max_abs: "plant.x[1]"}
  final_angle: {final: "plant.x[0]"}
