#!/usr/bin/env python3
"""Treasure in HF with no C++: a continuous arena written with numpy, registered with
lfgen.register_env, and the paper's pipeline run on it from Python.

The LF env is treasure.yaml's declared one (src/domains/treasure/treasure.yaml: keys, chests,
goals navigate / find_key / open_chest); the HF env is TreasureArena below, a kinematic
TurtleBot as crafter's HF env has it (src/domains/crafter/turtlebot_env.h, DOMAINS.md) but with
treasure's objects and goals:
  arena    [0, width] x [0, height] m (room.width, room.height); keys and chests are 0.3 m
           axis-aligned squares, centres at least 0.45 m apart and 0.2 m from the walls; the
           robot a point with a heading, at least 0.4 m from every centre
  actions  Discrete(5) as the LF env's: forward (0.25 m; blocked by an item; a move that would
           leave the arena does not happen and costs wall_penalty, -10), left / right (pi/9),
           pick_up (the key in front: removed, keys = min(keys + 1, 1), keys_found + 1), open
           (the chest in front with keys >= 1: removed, keys - 1, chests_opened + 1). "In front":
           the nearest item whose centre is within 0.45 m and pi/9 of the heading
  obs      20 beams at pi/10 (beam 0 along the heading, counter-clockwise), each with 3 slots
           (wall, key, chest): 1 - d / 5.7 in the slot of what it hits first; then the counters
           keys and chests_opened (62 floats)
  goals    navigate: an item in front; find_key: keys_found >= 1; open_chest: chests_opened >= 1
  reward   -1 a step, +1000 at the goal (terminated); in source tasks +50 for the first key
  episode  max_steps (default 300) steps
Every draw comes from reset(seed=...): same seed, same episode.

  PYTHONPATH=build/python /usr/bin/python3 examples/treasure_hf.py --out runs/treasure_hf
  PYTHONPATH=build/python /usr/bin/python3 examples/treasure_hf.py --out /tmp/t --tiny
"""
import argparse
import json
import os

import numpy as np

import lfgen
from lfgen import spaces

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TREASURE = os.path.join(ROOT, "src", "domains", "treasure", "treasure.yaml")

BEAMS, MAX_RANGE, HALF, STEP, REACH, TURN = 20, 5.7, 0.15, 0.25, 0.45, np.pi / 9
WALL, KEY, CHEST = 0, 1, 2


class TreasureArena:
    """treasure's HF env (see the module's docstring), with Gymnasium's API."""

    def __init__(self, task, seed, options):
        objects = task["objects"]
        self.goal = task["goal"]
        by_class = {o["class"]: o for o in objects.values()}
        self.width = float(by_class["room"]["width"])
        self.height = float(by_class["room"]["height"])
        self.n_keys = int(by_class.get("key", {}).get("count", 0))
        self.n_chests = int(by_class.get("chest", {}).get("count", 0))
        self.start_keys = int(by_class.get("agent", {}).get("keys", 0))
        self.source = options.get("source_task", 0.0) > 0.5
        self.wall_penalty = options["wall_penalty"]
        self.max_episode_steps = int(options["max_steps"])
        high = np.concatenate([np.ones(BEAMS * 3), np.full(2, 16.0)])
        self.observation_space = spaces.box(np.zeros(BEAMS * 3 + 2), high, (BEAMS * 3 + 2,))
        self.action_space = spaces.discrete(5)
        self.beam_angles = np.arange(BEAMS) * (np.pi / 10)
        self.obs = np.zeros(BEAMS * 3 + 2, dtype=np.float32)
        self.rng = np.random.default_rng(seed)

    # Placement: rejection sampling, every draw from the episode's generator.
    def _place(self):
        n = self.n_keys + self.n_chests
        for _ in range(64):
            centres = []
            for _ in range(n):
                for _ in range(256):
                    c = self.rng.uniform([0.2, 0.2], [self.width - 0.2, self.height - 0.2])
                    if all(np.hypot(*(c - o)) >= 0.45 for o in centres):
                        centres.append(c)
                        break
            if len(centres) < n:
                continue
            for _ in range(256):
                p = self.rng.uniform([0.0, 0.0], [self.width, self.height])
                if all(np.hypot(*(p - o)) >= 0.4 for o in centres):
                    return np.array(centres).reshape(n, 2), p
        raise ValueError(f"treasure_hf: {n} items do not fit a {self.width} x {self.height} m room")

    def reset(self, seed=None, options=None):
        self.rng = np.random.default_rng(seed)
        self.items, self.pos = self._place()
        self.kinds = np.array([KEY] * self.n_keys + [CHEST] * self.n_chests, dtype=int)
        self.alive = np.ones(len(self.kinds), dtype=bool)
        self.heading = float(self.rng.uniform(0.0, 2 * np.pi))
        self.keys, self.keys_found, self.opened, self.steps = self.start_keys, 0, 0, 0
        return self._observe(), {}

    def _cast(self, angles):
        """Distance and kind of the first hit of each beam, exact: the arena's exit by the slab
        test on its box, the items' squares by the slab test on each."""
        d = np.stack([np.cos(angles), np.sin(angles)], axis=1)  # (beams, 2)
        inv = 1.0 / np.where(np.abs(d) < 1e-12, 1e-12, d)
        size = np.array([self.width, self.height])
        exits = np.maximum(-self.pos * inv, (size - self.pos) * inv)  # per axis, leaving the box
        dist = exits.min(axis=1)
        kind = np.full(len(angles), WALL)
        live = self.alive
        if live.any():
            t1 = (self.items[live] - HALF - self.pos)[None] * inv[:, None, :]  # (beams, items, 2)
            t2 = (self.items[live] + HALF - self.pos)[None] * inv[:, None, :]
            near = np.minimum(t1, t2).max(axis=2)
            far = np.maximum(t1, t2).min(axis=2)
            t = np.where((far >= near) & (near >= 0.0), near, np.inf)
            best = t.argmin(axis=1)
            tb = t[np.arange(len(angles)), best]
            closer = tb < dist
            dist = np.where(closer, tb, dist)
            kind = np.where(closer, self.kinds[live][best], kind)
        return dist, kind

    def _observe(self):
        # Beam 0 (along the heading) is what a forward move checks: kept for the next step.
        self.dist, self.kind = self._cast(self.heading + self.beam_angles)
        self.obs[:] = 0.0
        seen = self.dist < MAX_RANGE
        self.obs[np.arange(BEAMS)[seen] * 3 + self.kind[seen]] = 1.0 - self.dist[seen] / MAX_RANGE
        self.obs[-2:] = self.keys, self.opened
        return self.obs.copy()

    def _in_front(self):
        """Index of the nearest live item within reach and pi/9 of the heading, or -1."""
        rel = self.items - self.pos
        d = np.hypot(rel[:, 0], rel[:, 1])
        ang = np.abs((np.arctan2(rel[:, 1], rel[:, 0]) - self.heading + np.pi) % (2 * np.pi) - np.pi)
        ok = self.alive & (d <= REACH) & (ang <= TURN)
        return int(np.where(ok, d, np.inf).argmin()) if ok.any() else -1

    def _goal_holds(self):
        if self.goal == "navigate":
            return self._in_front() >= 0
        if self.goal == "find_key":
            return self.keys_found >= 1
        return self.opened >= 1

    def step(self, action):
        reward = -1.0
        action = int(action)
        if action == 0:
            dist, kind = self.dist[0], self.kind[0]
            if kind == WALL and dist < STEP:
                reward = self.wall_penalty
            elif not (kind != WALL and dist <= STEP):
                self.pos = self.pos + STEP * np.array([np.cos(self.heading), np.sin(self.heading)])
        elif action in (1, 2):
            self.heading = (self.heading + (TURN if action == 1 else -TURN)) % (2 * np.pi)
        else:
            i = self._in_front()
            if action == 3 and i >= 0 and self.kinds[i] == KEY:
                self.alive[i] = False
                self.keys = min(self.keys + 1, 1)
                self.keys_found += 1
                if self.keys_found == 1 and self.source:
                    reward += 50.0
            elif action == 4 and i >= 0 and self.kinds[i] == CHEST and self.keys >= 1:
                self.alive[i] = False
                self.keys -= 1
                self.opened += 1
        self.steps += 1
        success = self._goal_holds()
        if success:
            reward += 1000.0
        truncated = not success and self.steps >= self.max_episode_steps
        return self._observe(), reward, success, truncated, {"is_success": success}


def register():
    """Registers the arena as env 'treasure_hf' (once per process)."""
    if "treasure_hf" not in lfgen.env_names():
        lfgen.register_env("treasure_hf", TreasureArena,
                           options={"max_steps": 300, "wall_penalty": -10.0},
                           doc="treasure's HF arena in numpy (examples/treasure_hf.py)")


def write_inputs(out, tiny, seeds, hf_source_steps=50000, hf_target_steps=300000):
    """The spec (treasure.yaml, HF env named) and the experiment config, written into `out`."""
    os.makedirs(out, exist_ok=True)
    with open(TREASURE) as f:
        spec = f.read().replace("envs: {lf: declared_grid}", "envs: {lf: declared_grid, hf: treasure_hf}")
    with open(os.path.join(out, "treasure_hf.yaml"), "w") as f:
        f.write(spec)
    if tiny:  # seconds: every path, nothing learnt
        lf = "  beam: {candidates: 2, width: 1, depth: 1}\n  source_steps: 1000\n  target_steps: 2000\n"
        hf = "  source_steps: 1000\n  target_steps: 3000\n  eval: {every: 1500, episodes: 2}\n"
    else:
        lf = "  beam: {candidates: 4, width: 2, depth: 2}\n  source_steps: 50000\n  target_steps: 200000\n"
        hf = (f"  source_steps: {hf_source_steps}\n  target_steps: {hf_target_steps}\n"
              f"  eval: {{every: {hf_target_steps // 4}, episodes: 8}}\n")
    with open(os.path.join(out, "agent.yaml"), "w") as f:
        f.write("stop: {threshold: 0.5, min_episodes: 10}\n")
    config = os.path.join(out, "experiment.yaml")
    with open(config, "w") as f:
        f.write(f"spec: treasure_hf.yaml\nseeds: {seeds}\n"
                "conditions: [scratch, lf_curriculum, lf_curriculum_noisy, random]\n"
                f"lf:\n  algo: reinforce\n{lf}"
                f"hf:\n  algo: reinforce\n  agent: agent.yaml\n{hf}")
    return config


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True)
    p.add_argument("--seeds", type=int, default=2)
    p.add_argument("--jobs", type=int, default=1)
    p.add_argument("--hf-source-steps", type=int, default=50000, help="HF steps per source task, at most")
    p.add_argument("--hf-target-steps", type=int, default=300000, help="HF steps of each run")
    p.add_argument("--tiny", action="store_true", help="a seconds-long run (the test's)")
    a = p.parse_args()
    register()
    config = write_inputs(a.out, a.tiny, 1 if a.tiny else a.seeds, a.hf_source_steps,
                          a.hf_target_steps)
    summary = lfgen.experiment(config, os.path.join(a.out, "experiment"), jobs=a.jobs)
    with open(os.path.join(a.out, "experiment", "summary.md")) as f:
        print(f.read())
    return summary


if __name__ == "__main__":
    main()
