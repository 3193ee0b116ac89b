name: bottle
mass: 0.2
mass: 0.3
shape:
  polygon: [[-0.02, 0], [0.02, 0], [0.02, 0.1], [-0.02, 0.1]]
