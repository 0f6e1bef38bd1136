# Crafter-TurtleBot navigation (paper, Section IV): collect 2 wood and 1 stone, then craft a
# stone axe at the crafting table. The HF env is a TurtleBot in a walled arena (metres); the LF
# env is a gridworld (cells). See ../shared/DOMAINS.md for the exact dynamics.
domain: crafter
envs: {hf: crafter_turtlebot, lf: crafter_grid}
goals: [navigate, break, craft]
classes:
  wall:           {width: {range: [1.0, 3.0], unit: m}, height: {range: [1.0, 3.0], unit: m}}
  tree:           {count: {values: [0, 1, 2, 3, 4, 5]}}
  rock:           {count: {values: [0, 1, 2, 3]}}
  crafting_table: {count: {values: [0, 1]}}
  agent:          {wood: {values: [0, 1, 2]}, stone: {values: [0, 1]}}
target:
  goal: craft
  objects:
    arena: {class: wall, width: 3.0, height: 3.0}
    trees: {class: tree, count: 4}
    rocks: {class: rock, count: 2}
    table: {class: crafting_table, count: 1}
    robot: {class: agent, wood: 0, stone: 0}
lf_gen:
  max_cardinality: 10                                    # n
  discretization: {wall.width: 0.25, wall.height: 0.25}  # X[c, p]: metres per LF cell
curriculum:
  requires:                      # each goal's minimum requirements (HF units)
    craft: {tree.count: 2, rock.count: 1, crafting_table.count: 1}
    break: {any: [{tree.count: 1}, {rock.count: 1}]}
    navigate: {any: [{tree.count: 1}, {rock.count: 1}, {crafting_table.count: 1}]}
  non_decreasing: [wall.width, wall.height]   # the arena never shrinks along a curriculum
  unique_goals: false
  beam: {candidates: 15, width: 4, depth: 3}
