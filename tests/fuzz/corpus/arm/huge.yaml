link_a: 1e300
base: [0, 0]
joints:
  theta1: {min: -1e300, max: 1e300, max_speed: 1e-300, max_acceleration: 1}
  theta2: {min: 0, max: 1, max_speed: 1, max_acceleration: 1}
