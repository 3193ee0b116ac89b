plane:
  origin: [1, 2, -0]
  x_axis: [1e300, 1e300, 0]
  y_axis: [0, 0, 1e-300]
  z_axis: [.nan, 0, 0]
tool: {at: midpoint, offset: [0, 0], x_axis: [1, 0, 0], y_axis: [0, 1, 0], z_axis: [0, 0, 1]}
