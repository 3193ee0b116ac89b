name: s
planners: [analytic]
cases:
  - {object: ../objects/cylinder.yaml, delta: 0.0505, rest_edge: 99}
  - {object: ../objects/missing.yaml, delta: 0.05}
