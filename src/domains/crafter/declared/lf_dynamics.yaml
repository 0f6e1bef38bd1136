# crafter_grid (grid_env.h) written as a declaration: the declared_grid env runs it and gives the
# same observations, rewards and flags at every step (src/domains/declared/equivalence_test.cc).
# A spec names it with `lf_dynamics: lf_dynamics.yaml`; every key is in docs/lf_dynamics.md.
grid:
  size: [wall.width, wall.height]   # LF cells
  limits: [2, 30]
  border: wall
entities:                           # placed in this order
  - {class: tree, count: tree.count, max: 16, layout: trees, shape: circle, color: [0.13, 0.55, 0.13]}
  - {class: rock, count: rock.count, max: 16, layout: rocks, color: [0.55, 0.55, 0.6]}
  - {class: crafting_table, count: crafting_table.count, max: 4, layout: tables, color: [0.6, 0.4, 0.2]}
placement: {spacing: no_shared_edge, connected: true, attempts: 64, fallback: packing}
agent:
  headings: 4
  counters:
    wood: {init: agent.wood, max: 16}
    stone: {init: agent.stone, max: 16}
    stone_axe: {}
    trees_broken: {}
    rocks_broken: {}
    crafted: {}
actions:                            # Discrete(5), in this order
  forward:
    - do: [move forward]
  left:
    - do: [turn left]
  right:
    - do: [turn right]
  break:
    - when: faced(tree)
      do: [remove faced, wood += 1, trees_broken += 1,
           "event useful_break if trees_broken <= min(2, tree.count)"]
    - when: faced(rock)
      do: [remove faced, stone += 1, rocks_broken += 1,
           "event useful_break if rocks_broken <= min(1, rock.count)"]
  craft:
    - when: faced(crafting_table) and wood >= 2 and stone >= 1
      do: [wood -= 2, stone -= 1, stone_axe += 1, crafted = 1]
observation:
  - {beams: 8, range: 23, classes: [wall, tree, rock, crafting_table]}
  - {counters: [wood, stone, stone_axe], high: 64}
goals:
  navigate: faced(any)
  break: wood >= min(2, tree.count) and stone >= min(1, rock.count)
  craft: crafted >= 1
rewards:
  step: {option: step_reward, value: -1}
  goal: {option: goal_reward, value: 1000}
  events:
    useful_break: {option: break_bonus, value: 50, source_tasks_only: true}
max_steps: 100
