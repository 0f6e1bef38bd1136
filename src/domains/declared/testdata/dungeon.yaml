# A small dungeon for the tests of the declared format's endings, conditional effects, fixed
# cells, walk-on triggers, token removal and curriculum relations (docs/lf_dynamics.md). A door
# guards the exit in the top-right corner (a pillar beside it); keys lie at random and are
# picked up by walking on them; lava ends the episode. Not a shipped domain (a test's data).
domain: dungeon
envs: {lf: declared_grid}
goals: [escape, collect]
classes:
  room: {width: {values: [3, 4, 5, 6]}, height: {values: [3, 4, 5, 6]}}
  key:  {count: {values: [0, 1, 2]}}
  door: {count: {values: [0, 1]}}
  lava: {count: {values: [0, 1, 2]}}
target:
  goal: escape
  objects:
    arena: {class: room, width: 5, height: 4}
    keys: {class: key, count: 1}
    doors: {class: door, count: 1}
    pools: {class: lava, count: 2}
lf_gen:
  max_cardinality: 10
curriculum:
  requires:
    escape: {key.count: door.count}    # a relation: at least as many keys as doors
    collect: {key.count: 1}
  beam: {candidates: 2, width: 1, depth: 1}
  budget: {source_steps: 1000, target_steps: 1000}
lf_dynamics:
  grid: {size: [room.width, room.height], limits: [3, 6], border: room}
  entities:
    - {name: pillar, count: 1, at: [room.width - 2, room.height - 1]}
    - {class: door, count: door.count, max: 1, at: [room.width - 1, room.height - 2]}
    - {name: exit, count: 1, occupies: false, at: [room.width - 1, room.height - 1]}
    - {class: lava, count: lava.count, max: 2, occupies: false, at: [1, i]}
    - {class: key, count: key.count, max: 2, occupies: false, apart_from: [exit, lava, key]}
  agent:
    headings: 4
    start: {at: [0, 0], heading: 0}
    counters:
      keys: {max: 2}
      found: {max: 2}
      bumps: {max: 100}
  actions:
    forward:
      - do: [move forward]
    left:
      - do: [turn left]
    right:
      - do: [turn right]
    open:
      - when: faced(door)
        do:
          - if: keys >= 1
            do: [remove faced, keys -= 1, event opened]
            else: [bumps += 1]
  triggers:
    - when: on(key)
      do: [remove key, keys += 1, found += 1, event key_found]
  fails:
    burned: {when: on(lava), option: burn_reward, value: -10}
  observation:
    - {beams: 4, range: 8, classes: [room, door]}
    - {counters: [keys, found], high: 2}
    - {flags: [on(key), on(lava), faced(door)]}
  goals:
    escape: on(exit)
    collect: found >= key.count
  rewards:
    step: {option: step_reward, value: -1}
    goal: {option: goal_reward, value: 10}
    events:
      key_found: {value: 1}
      opened: {value: 2}
  max_steps: 50
