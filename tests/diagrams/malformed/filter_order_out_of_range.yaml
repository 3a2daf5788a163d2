rigflow: 1
name: filter_order_out_of_range
blocks:
  f: {type: high_pass, cutoff: 5, order: 9}
