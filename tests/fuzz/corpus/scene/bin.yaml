# The beverage container standing at x = 0 in a bin: walls 35 mm away on both sides,
# 150 mm tall, sunk 10 mm into the table (the part below y = 0 has no effect). There
# is room for the fingers at the start but not to tip the container far either way.
start_x: 0.0
obstacles:
  - name: left_wall
    polygon: [[-0.08, -0.01], [-0.07, -0.01], [-0.07, 0.15], [-0.08, 0.15]]
  - name: right_wall
    polygon: [[0.07, -0.01], [0.08, -0.01], [0.08, 0.15], [0.07, 0.15]]
