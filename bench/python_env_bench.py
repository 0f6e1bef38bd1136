#!/usr/bin/env python3
"""The cost per step of lfgen.register_env's bridge: a trivial Python env stepped by lfgen's C++
(as its trainers step it) against the same env stepped in its own Python loop.

The env (numpy arithmetic, no physics): an 8-float Box observation x, Discrete(4) actions;
step: x = 0.99 x + 0.01 onehot-ish(action), reward -|x|.sum(), an episode of 200 steps.
  own     a Python loop: obs, r, term, trunc, info = env.step(a), with actions drawn by numpy in
          advance and a reset at each episode's end (what a plain Gymnasium loop costs)
  bridge  the same env registered with lfgen.register_env and stepped by the C++ VecEnv
          (VectorEnv's core, random actions drawn in C++, the GIL released and taken back for
          each call into Python, observations copied into C++'s buffers): what a trainer pays
Each figure is the median over --repetitions runs of --steps steps, in microseconds per step;
the bridge's cost is bridge - own.

  PYTHONPATH=build/python /usr/bin/python3 bench/python_env_bench.py
  PYTHONPATH=build/python /usr/bin/python3 bench/python_env_bench.py --steps 200000 --repetitions 7
"""
import argparse
import os
import statistics
import tempfile
import time

import numpy as np

import lfgen
from lfgen import spaces

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TREASURE = os.path.join(ROOT, "src", "domains", "treasure", "treasure.yaml")


class TrivialEnv:
    max_episode_steps = 200

    def __init__(self, task=None, seed=0, options=None):
        self.observation_space = spaces.box(np.full(8, -10.0), np.full(8, 10.0), (8,))
        self.action_space = spaces.discrete(4)
        self.push = np.eye(4, 8, dtype=np.float32)
        self.x = np.zeros(8, dtype=np.float32)
        self.t = 0

    def reset(self, seed=None, options=None):
        self.x = np.random.default_rng(seed).uniform(-1, 1, 8).astype(np.float32)
        self.t = 0
        return self.x, {}

    def step(self, action):
        self.x = 0.99 * self.x + 0.01 * self.push[action]
        self.t += 1
        return self.x, -float(np.abs(self.x).sum()), False, self.t >= 200, {}


def own_loop(steps, seed):
    env = TrivialEnv()
    actions = np.random.default_rng(seed).integers(0, 4, steps).tolist()
    env.reset(seed=seed)
    step, reset = env.step, env.reset
    t0 = time.perf_counter()
    for a in actions:
        _, _, term, trunc, _ = step(a)
        if term or trunc:
            reset(seed=seed)
    return (time.perf_counter() - t0) / steps * 1e6


def bridge(vec, steps, seed):
    vec.reset(seed=seed)
    return vec._core.random_steps(steps, seed) / steps * 1e6


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--steps", type=int, default=100000)
    p.add_argument("--repetitions", type=int, default=5)
    a = p.parse_args()
    lfgen.register_env("bench_trivial", TrivialEnv)
    with open(TREASURE) as f:
        text = f.read().replace("envs: {lf: declared_grid}", "envs: {lf: declared_grid, hf: bench_trivial}")
    with tempfile.TemporaryDirectory() as d:
        spec = os.path.join(d, "spec.yaml")
        with open(spec, "w") as f:
            f.write(text)
        vec = lfgen.VectorEnv(spec, "hf", num_envs=1, copy=False)
        own, through = [], []
        for r in range(a.repetitions):
            own.append(own_loop(a.steps, r))
            through.append(bridge(vec, a.steps, r))
    o, b = statistics.median(own), statistics.median(through)
    print(f"steps per run {a.steps}, repetitions {a.repetitions} (medians, microseconds per step)")
    print(f"own Python loop   {o:8.2f}")
    print(f"through the bridge {b:7.2f}")
    print(f"bridge cost        {b - o:7.2f}  ({b / o:.2f}x)")


if __name__ == "__main__":
    main()
