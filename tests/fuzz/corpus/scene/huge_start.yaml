start_x: 1e16
obstacles:
  - name: wall
    polygon: [[0.1, 0], [0.2, 0], [0.2, 0.1], [0.1, 0.1]]
