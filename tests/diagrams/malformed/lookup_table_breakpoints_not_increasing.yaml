rigflow: 1
name: lookup_table_breakpoints_not_increasing
blocks:
  map: {type: lookup_table, breakpoints: [0, 1, 1, 2], table: [0, 1, 2, 3]}
