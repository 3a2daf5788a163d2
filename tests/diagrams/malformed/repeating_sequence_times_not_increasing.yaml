rigflow: 1
name: repeating_sequence_times_not_increasing
blocks:
  u: {type: repeating_sequence, times: [0, 2, 1], values: [0, 1, 0]}
