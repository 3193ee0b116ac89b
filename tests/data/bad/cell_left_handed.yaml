name: bad_cell
plane:
  origin: [0.65, 0.0, -0.12]
  x_axis: [0.0, -1.0, 0.0]
  y_axis: [0.0, 0.0, 1.0]
  z_axis: [1.0, 0.0, 0.0]
tool:
  at: midpoint
  x_axis: [0.0, 1.0, 0.0]
  y_axis: [1.0, 0.0, 0.0]
  z_axis: [0.0, 0.0, -1.0]
