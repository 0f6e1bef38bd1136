# Treasure: find keys in a walled room and open a chest with one. A domain with no C++ at all:
# its LF env is this spec's lf_dynamics: section, run by the declared_grid env
# (docs/new_domain.md walks through it; docs/lf_dynamics.md lists every key). It has no HF env:
# lfgen generates its LF domain, searches an LF curriculum and maps it to HF tasks (transfer),
# and a user brings the HF env to train on them.
domain: treasure
envs: {lf: declared_grid}
goals: [navigate, find_key, open_chest]
classes:
  room:  {width: {range: [1.0, 3.0], unit: m}, height: {range: [1.0, 3.0], unit: m}}
  key:   {count: {values: [0, 1, 2, 3]}}
  chest: {count: {values: [0, 1, 2]}}
  agent: {keys: {values: [0, 1]}}
target:
  goal: open_chest
  objects:
    arena: {class: room, width: 3.0, height: 3.0}
    keys: {class: key, count: 2}
    chests: {class: chest, count: 1}
    robot: {class: agent, keys: 0}
lf_gen:
  max_cardinality: 10
  discretization: {room.width: 0.25, room.height: 0.25}  # metres per LF cell
curriculum:
  requires:
    open_chest: {any: [{chest.count: 1, key.count: 1}, {chest.count: 1, agent.keys: 1}]}
    find_key: {key.count: 1}
    navigate: {any: [{key.count: 1}, {chest.count: 1}]}
  non_decreasing: [room.width, room.height]
  beam: {candidates: 6, width: 2, depth: 2}
  budget: {source_steps: 50000, target_steps: 200000}
lf_dynamics:
  grid:
    size: [room.width, room.height]   # LF cells
    limits: [2, 30]
    border: room                      # the room's walls ring the grid
  entities:                           # placed in this order
    - {class: key, count: key.count, max: 8, layout: keys, shape: circle, color: [0.85, 0.7, 0.1]}
    - {class: chest, count: chest.count, max: 4, layout: chests, color: [0.5, 0.3, 0.1]}
  placement: {spacing: no_shared_edge, connected: true, attempts: 64, fallback: packing}
  agent:
    headings: 4
    counters:
      keys: {init: agent.keys, max: 4}  # agent.keys + key.count at most; held in 0..4
      keys_found: {}
      chests_opened: {max: 16}          # within the observation's high: 16
  actions:                            # Discrete(5), in this order
    forward:
      - do: [move forward]
    left:
      - do: [turn left]
    right:
      - do: [turn right]
    pick_up:
      - when: faced(key)
        do: [remove faced, keys += 1, keys_found += 1, "event first_key if keys_found == 1"]
    open:
      - when: faced(chest) and keys >= 1
        do: [remove faced, keys -= 1, chests_opened += 1]
  observation:
    - {beams: 8, range: 23, classes: [room, key, chest]}
    - {counters: [keys, chests_opened], high: 16}
  goals:
    navigate: faced(any)
    find_key: keys_found >= 1
    open_chest: chests_opened >= 1
  rewards:
    step: {option: step_reward, value: -1}
    goal: {option: goal_reward, value: 1000}
    events:
      first_key: {option: key_bonus, value: 50, source_tasks_only: true}
  max_steps: 100
