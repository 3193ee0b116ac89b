# The seed paper's Table I (Mucchiani, Kennedy, Yim and Seo, RA-L 2018; data/README.md)
# as a tippick benchmark suite: one case per table row (object x surface x task),
# 34 rows, all with a bundled object. Format: docs/benchmarking.md.
#
# delta: the finger distance at which the analytic planner solves the row's object,
# surface and task (`tippick plan OBJECT --delta D --surface S [--place]`, exit 0):
# no object file gives the real gripper opening, so it is the smallest delta in
# 0.5 mm steps from 20 to 150 mm whose plan does NOT rely on the fingers squeezing
# (no "NOTE: relies on the fingers squeezing" from `tippick plan`; re-checked after
# the gripper body became checked against the ground: rows 4 and 24 moved to 50 and
# 72 mm, rows 30 and 31 have no such delta and keep 34.5 mm; re-checked when the lift
# had to hold with finger 2's contact 0.1 mm to either side: rows 4, 28 and 33 moved to
# 51, 40.5 and 25.5 mm). The DVD and the
# index cards (14 and 16 mm thick) solve only below 20 mm, so their sweep went on
# down from 10 mm. Finger friction and rest edge are the object files' (0.5; edge 0
# for polygons, the planner's choice for meshes). Comment per case: table row,
# object #, task, platform, surface, the paper's successes/trials. The platform
# does not enter the model, so the two ABS cone rows (30, 31) are the same problem;
# row 31's name says Sawyer.
name: table1
time: 1.0
runs: 10
planners: [analytic, ompl:RRT, ompl:KPIECE1, ompl:EST, ompl:PDST, ompl:SST]
cases:
  # row 1: #1 Cylinder, picking, DD arm, rubber: 5/5; delta 50.5 mm; smaller deltas that solve (from 50 mm) need squeezing
  - {name: cylinder_rubber_pick, object: ../objects/cylinder.yaml, delta: 0.0505, surface: rubber}
  # row 2: #2 Aluminium 8020, picking, DD arm, rubber: 5/5; delta 25.5 mm
  - {name: aluminium_8020_rubber_pick, object: ../objects/aluminium_8020.yaml, delta: 0.0255, surface: rubber}
  # row 3: #3 Metal bar, picking, DD arm, rubber: 5/5; delta 25.5 mm
  - {name: metal_bar_rubber_pick, object: ../objects/metal_bar.yaml, delta: 0.0255, surface: rubber}
  # row 4: #4 Bottle brush, picking, DD arm, rubber: 2/5; delta 51 mm; smaller deltas that solve (from 39 mm) need squeezing (50 mm: its faces exactly delta apart, re-checked with the lift's 0.1 mm contact placement)
  - {name: bottle_brush_rubber_pick, object: ../objects/bottle_brush.yaml, delta: 0.0510, surface: rubber}
  # row 5: #5 Oil can, picking, DD arm, rubber: 1/5; delta 60.5 mm; smaller deltas that solve (from 60 mm) need squeezing
  - {name: oil_can_rubber_pick, object: ../objects/oil_can.yaml, delta: 0.0605, surface: rubber}
  # row 6: #6 Potato chip carton, picking, DD arm, rubber: 3/5; delta 60.5 mm; smaller deltas that solve (from 60 mm) need squeezing
  - {name: potato_chip_carton_rubber_pick, object: ../objects/potato_chip_carton.yaml, delta: 0.0605, surface: rubber}
  # row 7: #6 Potato chip carton, picking, Sawyer, carpet: 3/5; delta 60.5 mm; smaller deltas that solve (from 60 mm) need squeezing
  - {name: potato_chip_carton_carpet_pick, object: ../objects/potato_chip_carton.yaml, delta: 0.0605, surface: carpet}
  # row 8: #6 Potato chip carton, placing, DD arm, rubber: 3/5; delta 60.5 mm; smaller deltas that solve (from 60 mm) need squeezing
  - {name: potato_chip_carton_rubber_place, object: ../objects/potato_chip_carton.yaml, delta: 0.0605, surface: rubber, task: place}
  # row 9: #6 Potato chip carton, placing, DD arm, MDF: 2/5; delta 60.5 mm; smaller deltas that solve (from 60 mm) need squeezing
  - {name: potato_chip_carton_mdf_place, object: ../objects/potato_chip_carton.yaml, delta: 0.0605, surface: mdf, task: place}
  # row 10: #7 Beverage container, picking, DD arm, rubber: 27/30; delta 59 mm; smaller deltas that solve (from 58.5 mm) need squeezing
  - {name: beverage_container_rubber_pick, object: ../objects/beverage_container.yaml, delta: 0.059, surface: rubber}
  # row 11: #7 Beverage container (25 ml water), picking, DD arm, rubber: 10/10; delta 59 mm; smaller deltas that solve (from 58.5 mm) need squeezing
  - {name: beverage_container_25ml_rubber_pick, object: ../objects/beverage_container_25ml.yaml, delta: 0.059, surface: rubber}
  # row 12: #7 Beverage container (50 ml water), picking, DD arm, rubber: 8/10; delta 59 mm; smaller deltas that solve (from 58.5 mm) need squeezing
  - {name: beverage_container_50ml_rubber_pick, object: ../objects/beverage_container_50ml.yaml, delta: 0.059, surface: rubber}
  # row 13: #7 Beverage container, picking, DD arm, ABS plastic: 7/10; delta 59 mm; smaller deltas that solve (from 58.5 mm) need squeezing
  - {name: beverage_container_abs_plastic_pick, object: ../objects/beverage_container.yaml, delta: 0.059, surface: abs_plastic}
  # row 14: #7 Beverage container, picking, DD arm, MDF: 8/10; delta 59 mm; smaller deltas that solve (from 58.5 mm) need squeezing
  - {name: beverage_container_mdf_pick, object: ../objects/beverage_container.yaml, delta: 0.059, surface: mdf}
  # row 15: #7 Beverage container, picking, DD arm, paper: 8/10; delta 59 mm; smaller deltas that solve (from 58.5 mm) need squeezing
  - {name: beverage_container_paper_pick, object: ../objects/beverage_container.yaml, delta: 0.059, surface: paper}
  # row 16: #7 Beverage container, picking, DD arm, carpet: 41/50; delta 59 mm; smaller deltas that solve (from 58.5 mm) need squeezing
  - {name: beverage_container_carpet_pick, object: ../objects/beverage_container.yaml, delta: 0.059, surface: carpet}
  # row 17: #7 Beverage container, picking, DD arm, masking tape: 10/10; delta 59 mm; smaller deltas that solve (from 58.5 mm) need squeezing
  - {name: beverage_container_masking_tape_pick, object: ../objects/beverage_container.yaml, delta: 0.059, surface: masking_tape}
  # row 18: #7 Beverage container, placing, DD arm, rubber: 5/5; delta 59 mm; smaller deltas that solve (from 58.5 mm) need squeezing
  - {name: beverage_container_rubber_place, object: ../objects/beverage_container.yaml, delta: 0.059, surface: rubber, task: place}
  # row 19: #7 Beverage container, placing, DD arm, MDF: 4/5; delta 59 mm; smaller deltas that solve (from 58.5 mm) need squeezing
  - {name: beverage_container_mdf_place, object: ../objects/beverage_container.yaml, delta: 0.059, surface: mdf, task: place}
  # row 20: #7 Beverage container (25 ml water), placing, DD arm, MDF: 3/5; delta 59 mm; smaller deltas that solve (from 58.5 mm) need squeezing
  - {name: beverage_container_25ml_mdf_place, object: ../objects/beverage_container_25ml.yaml, delta: 0.059, surface: mdf, task: place}
  # row 21: #7 Beverage container (50 ml water), placing, DD arm, MDF: 3/5; delta 59 mm; smaller deltas that solve (from 58.5 mm) need squeezing
  - {name: beverage_container_50ml_mdf_place, object: ../objects/beverage_container_50ml.yaml, delta: 0.059, surface: mdf, task: place}
  # row 22: #8 DVD, picking, DD arm, rubber: 3/5; delta 14.5 mm; smaller deltas that solve (from 14 mm) need squeezing; BELOW the 20 mm sweep floor: nothing from 20 to 150 mm solves
  - {name: dvd_rubber_pick, object: ../objects/dvd.yaml, delta: 0.0145, surface: rubber}
  # row 23: #9 Pencil case, picking, DD arm, rubber: 2/5; delta 40.5 mm; smaller deltas that solve (from 40 mm) need squeezing
  - {name: pencil_case_rubber_pick, object: ../objects/pencil_case.yaml, delta: 0.0405, surface: rubber}
  # row 24: #10 Sip cup, picking, DD arm, rubber: 3/5; delta 72 mm; smaller deltas that solve (from 63.5 mm) need squeezing
  - {name: sip_cup_rubber_pick, object: ../objects/sip_cup.yaml, delta: 0.0720, surface: rubber}
  # row 25: #11 Index cards, picking, DD arm, rubber: 2/5; delta 16.5 mm; smaller deltas that solve (from 16 mm) need squeezing; BELOW the 20 mm sweep floor: nothing from 20 to 150 mm solves
  - {name: index_cards_rubber_pick, object: ../objects/index_cards.yaml, delta: 0.0165, surface: rubber}
  # row 26: #12 Wool spool, picking, DD arm, rubber: 5/5; delta 56 mm
  - {name: wool_spool_rubber_pick, object: ../objects/wool_spool.yaml, delta: 0.056, surface: rubber}
  # row 27: #13 Milk carton, picking, DD arm, rubber: 1/5; delta 70.5 mm; smaller deltas that solve (from 53 mm) need squeezing
  - {name: milk_carton_rubber_pick, object: ../objects/milk_carton.yaml, delta: 0.0705, surface: rubber}
  # row 28: #14 Water bottle, picking, Sawyer, carpet: 4/5; delta 40.5 mm; 40 mm (the cap's width) needs squeezing
  - {name: water_bottle_carpet_pick, object: ../objects/water_bottle.yaml, delta: 0.0405, surface: carpet}
  # row 29: #15 Conic glass container, picking, Sawyer, carpet: 4/5; delta 66 mm; smaller deltas that solve (from 60.5 mm) need squeezing
  - {name: conic_glass_container_carpet_pick, object: ../objects/conic_glass_container.yaml, delta: 0.066, surface: carpet}
  # row 30: #16 ABS cone, picking, DD arm, carpet: 3/5; delta 34.5 mm; smaller deltas that solve (from 20 mm) need squeezing; since the gripper body is checked against the ground no delta in 10..150 mm plans it without squeezing: no planner plans it by default (the analytic planner's --allow-squeeze plans it in the paper's model, which fails in every replay: docs/simulation.md)
  - {name: abs_cone_carpet_pick, object: ../objects/abs_cone.yaml, delta: 0.0345, surface: carpet}
  # row 31: #16 ABS cone, picking, Sawyer, carpet: 4/5; delta 34.5 mm; smaller deltas that solve (from 20 mm) need squeezing; since the gripper body is checked against the ground no delta in 10..150 mm plans it without squeezing: no planner plans it by default (the analytic planner's --allow-squeeze plans it in the paper's model, which fails in every replay: docs/simulation.md)
  - {name: abs_cone_carpet_pick_sawyer, object: ../objects/abs_cone.yaml, delta: 0.0345, surface: carpet}
  # row 32: #17 Pasta carton, picking, Sawyer, carpet: 4/5; delta 75.5 mm; smaller deltas that solve (from 75 mm) need squeezing
  - {name: pasta_carton_carpet_pick, object: ../objects/pasta_carton.yaml, delta: 0.0755, surface: carpet}
  # row 33: #18 Soap container, picking, Sawyer, carpet: 4/5; delta 25.5 mm; 25 mm (the cap's width) needs squeezing
  - {name: soap_container_carpet_pick, object: ../objects/soap_container.yaml, delta: 0.0255, surface: carpet}
  # row 34: #19 Aluminum foil carton, picking, Sawyer, carpet: 2/5; delta 45.5 mm; smaller deltas that solve (from 45 mm) need squeezing
  - {name: aluminum_foil_carton_carpet_pick, object: ../objects/aluminum_foil_carton.yaml, delta: 0.0455, surface: carpet}
