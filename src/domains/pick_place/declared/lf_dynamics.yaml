# pick_place_grid (grid_env.h) written as a declaration: the declared_grid env runs it and gives
# the same observations, rewards, flags, success and goal functions at every step
# (src/domains/declared/pick_place_equivalence_test.cc). A spec names it with
# `lf_dynamics: declared/lf_dynamics.yaml`; every key is in docs/lf_dynamics.md.
grid:
  size: [wall.length, wall.width, wall.height]   # a 3D grid, LF cells (x, y, z; z = 0 the floor)
  limits: [1, 8]
  cell_size: 0.05                # metres per cell: positions and goals are cell * 0.05
# No border: the workspace's bounds are bare; a move past them does nothing.
entities:                        # drawn in this order, then the agent (the effector)
  # The second object, when there is one: a floor cell whose removal keeps the workspace
  # connected; none on a 1 x 1 floor, where it is left out.
  - {name: distractor, class: object, count: object.count - 1, max: 1, on: floor,
     keeps_connected: true, optional: true, color: [0.85, 0.55, 0.2]}
  # The cube to place: a uniform free floor cell. It occupies no cell: the effector enters it.
  - {name: cube, class: object, count: 1, max: 1, occupies: false, on: floor, falls: true,
     layout: object, color: [0.2, 0.6, 0.9]}
  # The target: on the floor with probability 0.3, else on a uniform layer; never on the cube
  # unless no other floor cell is left.
  - {name: target, count: 1, max: 1, occupies: false, on: {floor_probability: 0.3},
     apart_from: [cube], otherwise: cube, shape: circle, color: [0.2, 0.8, 0.3]}
agent:
  headings: 0
  counters:
    closed: {max: 1}             # the gripper, 0 open
  start: {apart_from: [cube], otherwise: cube}
actions:                         # Discrete(7), in this order
  plus_x: [{do: [move +x]}]
  minus_x: [{do: [move -x]}]
  plus_y: [{do: [move +y]}]
  minus_y: [{do: [move -y]}]
  plus_z: [{do: [move +z]}]
  minus_z: [{do: [move -z]}]
  toggle:                        # closing on the cube grasps it; opening lets it fall
    - when: closed == 0
      do: [closed = 1, grasp cube]
    - do: [closed = 0, release]
observation:                     # 11 floats, then the goals (6)
  - {positions: [agent, cube, target]}
  - {flags: [closed, "held(cube)"]}
goals:                           # goal vectors in cells, matched with half a cell
  reach: {achieved: agent, desired: cube}
  pick:
    achieved: [x(cube), y(cube), "held(cube) * z(cube)"]   # only a held cube's height counts
    desired: [x0(cube), y0(cube), z0(cube) + 1]              # one cell above its start
    match: [any, any, at_least]
  pick_and_place: {achieved: cube, desired: target}
rewards:
  step: {option: step_reward, value: -1}
  goal: {option: goal_reward, value: 1000}
max_steps: 50
terminates_on_goal: true
