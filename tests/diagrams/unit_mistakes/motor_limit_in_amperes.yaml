rigflow: 1
blocks:
  c: {type: constant, value: 0}
  drive: {type: motor_voltage_output, limit: 12 A, period: 1 ms}
wires: [c.out -> drive.command]
simulation: {t_end: 1 s}
