domain: crafter
envs: {hf: crafter_turtlebot, lf: crafter_grid}
goals: [navigate, break, craft]
classes:
  wall:
    width: {range: [1.0, 3.0], unit: m}
    height: {range: [1.0, 3.0], unit: m}
  tree: {count: {values: [0, 1, 2, 3, 4, 5]}}
  rock: {count: {range: [0, 3], integer: true}}
target:
  goal: craft
  objects:
    arena: {class: wall, width: 3.0, height: 3.0}
    trees: {class: tree, count: 4}
    rocks: {class: rock, count: 2}
lf_gen:
  max_cardinality: 10
  discretization: {wall.width: 0.25, wall.height: 0.25}
curriculum:
  requires:
    craft: {tree.count: 2, rock.count: 1}
    break: {any: [{tree.count: 1}, {rock.count: 1}]}
  non_decreasing: [wall.width]
  beam: {candidates: 5, width: 2, depth: 1}
env:
  lf: {max_steps: 50}
