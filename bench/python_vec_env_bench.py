#!/usr/bin/env python3
"""lfgen.VectorEnv steps per second from Python against the C++ VecEnv on the same envs.

For each (env, num_envs) it measures, in one process and on the same VectorEnv:
  python  a Python loop: actions = rng.integers(0, n, num_envs) (numpy), vec.step(actions)
          (Box actions: rng.uniform(low, high)); copy=True (the default) and copy=False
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


def python_rate(vec, seconds, seed):
    rng = np.random.default_rng(seed)
    space = vec.single_action_space
    n = vec.num_envs
    if hasattr(space, "n"):
        draw = lambda: rng.integers(0, space.n, size=n)  # noqa: E731
    else:
        low = np.broadcast_to(space.low, (n, *space.shape))
        high = np.broadcast_to(space.high, (n, *space.shape))
        draw = lambda: rng.uniform(low, high).astype(np.float32)  # noqa: E731
    vec.reset(seed=seed)
    step = vec.step
    batches = 0
    t0 = time.perf_counter()
    deadline = t0 + seconds
    while True:
        for _ in range(100):
            step(draw())
        batches += 100
        now = time.perf_counter()
        if now >= deadline:
            return batches * n / (now - t0)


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
    print(f"{'env':<22} {'num_envs':>8} {'c++ VecEnv':>12} {'python copy':>12} {'python view':>12} {'view/c++':>9} {'copy/c++':>9}")
    for pair in a.envs:
        domain, fidelity = pair.split(":")
        for n in a.num_envs:
            views = lfgen.VectorEnv(SPECS[domain], fidelity, n, seed=1, copy=False)
            copies = lfgen.VectorEnv(SPECS[domain], fidelity, n, seed=1, copy=True)
            cpp, py_view, py_copy = [], [], []
            for r in range(a.repetitions):  # interleaved, so that machine load hits all three
                cpp.append(cpp_rate(views, a.seconds, r))
                py_view.append(python_rate(views, a.seconds, r))
                py_copy.append(python_rate(copies, a.seconds, r))
            c, v, k = (statistics.median(x) for x in (cpp, py_view, py_copy))
            print(f"{views.env_name + ' (' + fidelity + ')':<22} {n:>8} {c:>12.3g} {k:>12.3g} {v:>12.3g} {v / c:>9.2f} {k / c:>9.2f}")


if __name__ == "__main__":
    main()
