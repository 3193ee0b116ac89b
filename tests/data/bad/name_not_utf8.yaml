name: "bottle ÿþ"
mass: 0.2
shape:
  polygon: [[-0.02, 0], [0.02, 0], [0.02, 0.1], [-0.02, 0.1]]
