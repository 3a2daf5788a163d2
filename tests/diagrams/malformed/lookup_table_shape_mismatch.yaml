rigflow: 1
name: lookup_table_shape_mismatch
blocks:
  map:
    type: lookup_table
    row_breakpoints: [0, 1]
    column_breakpoints: [0, 1, 2]
    table: [[1, 2], [3, 4]]
