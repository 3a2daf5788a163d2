rigflow: 1
blocks:
  u: {type: step, time: 3 fortnights}
