name: s
planners: [analytic, analytic]
cases: [{object: ../objects/cylinder.yaml, delta: 0.05, surface: ice}]
