rigflow: 1
name: pid_anti_windup_without_limits
blocks:
  c: {type: pid, Kp: 2, anti_windup: clamping}
