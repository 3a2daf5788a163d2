rigflow: 1
name: filter_cutoff_above_nyquist
blocks:
  f: {type: low_pass, cutoff: 60, order: 2, period: 0.01}
