link_a: 0.05
link_a: 0.06
base: first_pole
joints: {theta1: {min: 0, max: 1, max_speed: 1, max_acceleration: 1}, theta2: {min: 0, max: 1, max_speed: 1, max_acceleration: 1, min: 2}}
