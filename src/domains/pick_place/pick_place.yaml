# Panda pick-and-place (paper, Section IV): pick a 4 cm cube and place it at a target. The HF env
# is a Franka Panda in MuJoCo (metres); the LF env is a 3D gridworld of 5 cm cells. See
# ../shared/DOMAINS.md for the exact dynamics.
domain: pick_place
envs: {hf: panda_pick_place, lf: pick_place_grid}
goals: [reach, pick, pick_and_place]
classes:
  wall:                          # the workspace box in which the object and target are drawn
    length: {range: [0.05, 0.4], unit: m}   # x
    width:  {range: [0.05, 0.4], unit: m}   # y
    height: {range: [0.05, 0.4], unit: m}   # z
  object: {count: {values: [1, 2]}}         # the first is placed; others are distractors
target:
  goal: pick_and_place
  objects:
    workspace: {class: wall, length: 0.3, width: 0.3, height: 0.2}
    cubes: {class: object, count: 1}
lf_gen:
  max_cardinality: 10
  discretization: {wall.length: 0.05, wall.width: 0.05, wall.height: 0.05}  # metres per cell
curriculum:
  requires:
    pick: {wall.height: 0.1}             # lifting needs at least 2 cells of height
    # pick_and_place has none: one cell high (HF 0.05 m) it is a push on the table, the source
    # task that lets DDPG + HER learn the target (docs/results.md, "Pick-and-place on the
    # target task").
  non_decreasing: []
