obstacles:
  - name: a
    polygon: &p [[0.1, 0], [0.2, 0], [0.2, 0.1]]
  - name: b
    polygon: *p
  - {name: c, polygon: [[0.1, 0], [0.2, 0], [0.1, 0]]}
