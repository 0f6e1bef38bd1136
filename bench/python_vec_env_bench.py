#!/usr/bin/env python3
"""lfgen.VectorEnv steps per second from Python against the C++ VecEnv on the same envs.

For each (env, num_envs) it measures, in one process and on the same VectorEnv:
  python  a Python loop: actions = rng.integers(0, n, num_envs) (numpy), vec.step(actions)
          (Box actions: rng.uniform(low, high)); copy=True (the default) and copy=False
  block   the same loop with copy=False, the random actions drawn by numpy 1000 batches at a
          time (rng.integers(0, n, (1000, num_envs))) and stepped row by row: numpy's fixed cost
          per call (a few microseconds, about what 64 grid envs take to step) is spread out
  c++     the same batch stepped by VecEnvCore.random_steps: actions drawn and the VecEnv
          stepped in C++ with no Python per step (what bench/env_bench.cc's BM_*Vec64 measure)
Each rate is the median of --repetitions runs of --seconds each (auto-resets included).

  PYTHONPATH=build/python /usr/bin/python3 bench/python_vec_env_bench.py
  PYTHONPATH=build/python /usr/bin/python3 bench/python_vec_env_bench.py --num-envs 64 256 --repetitions 5
"""
import argparse
import os
import statistics
import sys
import time

import numpy as np

import lfgen

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SPECS = {
    "crafter": os.path.join(ROOT, "src", "domains", "crafter", "crafter.yaml"),
    "pick_place": os.path.join(ROOT, "src", "domains", "pick_place", "pick_place.yaml"),
}


def drawer(vec, rng, rows):
    """A function drawing `rows` batches of random actions with numpy (rows=None: one batch)."""
    space = vec.single_action_space
    shape = (vec.num_envs,) if rows is None else (rows, vec.num_envs)
    if hasattr(space, "n"):
        return lambda: rng.integers(0, space.n, size=shape)
    low = np.broadcast_to(space.low, (*shape, *space.shape))
    high = np.broadcast_to(space.high, (*shape, *space.shape))
    return lambda: rng.uniform(low, high).astype(np.float32)


def python_rate(vec, seconds, seed, block=False):
    rng = np.random.default_rng(seed)
    draw = drawer(vec, rng, 1000 if block else None)
    vec.reset(seed=seed)
    step = vec.step
    batches = 0
    t0 = time.perf_counter()
    deadline = t0 + seconds
    while True:
        if block:
            for actions in draw():
                step(actions)
            batches += 1000
        else:
            for _ in range(100):
                step(draw())
            batches += 100
        now = time.perf_counter()
        if now >= deadline:
            return batches * vec.num_envs / (now - t0)


def cpp_rate(vec, seconds, seed):
    vec.reset(seed=seed)
    batches = 100
    while True:  # grow the batch count until one call takes a tenth of the time
        took = vec._native_random_steps(batches, seed)
        if took >= seconds / 10:
            break
        batches *= 4
    total_batches, total = 0, 0.0
    while total < seconds:
        total += vec._native_random_steps(batches, seed)
        total_batches += batches
    return total_batches * vec.num_envs / total


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--envs", nargs="+", default=["crafter:lf", "crafter:hf"],
                   help="DOMAIN:FIDELITY pairs (domains: %s)" % ", ".join(SPECS))
    p.add_argument("--num-envs", nargs="+", type=int, default=[64, 256])
    p.add_argument("--seconds", type=float, default=1.0, help="per measurement")
    p.add_argument("--repetitions", type=int, default=5)
    a = p.parse_args()

    print(f"lfgen {lfgen.__file__}; python {sys.version.split()[0]}; numpy {np.__version__}")
    print(f"medians of {a.repetitions} x {a.seconds:g} s; steps per second (env steps, all envs)")
    print(f"{'env':<22} {'num_envs':>8} {'c++ VecEnv':>11} {'py copy':>9} {'py view':>9} {'py block':>9}"
          f" {'copy/c++':>9} {'view/c++':>9} {'block/c++':>9}")
    for pair in a.envs:
        domain, fidelity = pair.split(":")
        for n in a.num_envs:
            views = lfgen.VectorEnv(SPECS[domain], fidelity, n, seed=1, copy=False)
            copies = lfgen.VectorEnv(SPECS[domain], fidelity, n, seed=1, copy=True)
            cpp, py_view, py_copy, py_block = [], [], [], []
            for r in range(a.repetitions):  # interleaved, so that machine load hits all four
                cpp.append(cpp_rate(views, a.seconds, r))
                py_copy.append(python_rate(copies, a.seconds, r))
                py_view.append(python_rate(views, a.seconds, r))
                py_block.append(python_rate(views, a.seconds, r, block=True))
            c, k, v, b = (statistics.median(x) for x in (cpp, py_copy, py_view, py_block))
            print(f"{views.env_name + ' (' + fidelity + ')':<22} {n:>8} {c:>11.3g} {k:>9.3g} {v:>9.3g} {b:>9.3g}"
                  f" {k / c:>9.2f} {v / c:>9.2f} {b / c:>9.2f}")


if __name__ == "__main__":
    main()
