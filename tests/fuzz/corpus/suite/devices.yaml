name: s
name: t
planners: [analytic]
cases: [{object: /dev/zero, delta: 1e-300, scene: ../scenes/bin.yaml}, {object: ../objects, delta: 0.05}]
