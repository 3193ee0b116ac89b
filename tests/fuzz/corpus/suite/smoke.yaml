# A quick check of `tippick bench` for CI: three cases, 3 runs of 0.5 s per planner
# (at most 3 x 6 x 3 x 0.5 s = 27 s of planning). Format: docs/benchmarking.md.
# Deltas as in table1.yaml (rows 10 and 1); the wall case is the beverage container
# with a wall 35 mm to its left, which blocks the analytic counter-clockwise plan
# (data/README.md, "Scenes"); the analytic planner solves all three.
name: smoke
time: 0.5
runs: 3
planners: [analytic, ompl:RRT, ompl:KPIECE1, ompl:EST, ompl:PDST, ompl:SST]
cases:
  - object: ../objects/beverage_container.yaml     # name: beverage_container
    delta: 0.059
    surface: rubber
  - object: ../objects/cylinder.yaml               # name: cylinder
    delta: 0.0505
    surface: rubber
  - name: wall_left
    object: ../objects/beverage_container.yaml
    delta: 0.059
    surface: rubber
    scene: ../scenes/wall_left.yaml
