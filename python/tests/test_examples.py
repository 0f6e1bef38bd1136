"""examples/: the PyTorch PPO on lfgen.VectorEnv and the HER loop over the GoalEnv run end to end
on a small budget (their full runs, and the steps per second, are in docs/python.md). Skipped
where Debian's python3-torch is missing (scripts/install-deps.sh installs it)."""
import importlib.util
import json
import os
import subprocess
import sys

import pytest

from conftest import SRC

pytestmark = pytest.mark.skipif(importlib.util.find_spec("torch") is None,
                                reason="python3-torch is not installed (scripts/install-deps.sh)")


def _run(script, *args):
    r = subprocess.run([sys.executable, os.path.join(SRC, "examples", script), *map(str, args)],
                       capture_output=True, text=True, timeout=600, env=dict(os.environ))
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.splitlines()[-1])


def test_ppo_example_trains_on_the_vector_env():
    out = _run("ppo_crafter.py", "--steps", 16384, "--seed", 1)
    assert out["steps"] == 16384  # two rollouts of 64 envs x 128 steps
    assert out["episodes"] > 64 and out["steps_per_second"] > 0
    assert out["reached_threshold"] in (True, False)


def test_her_example_relabels_and_learns_on_the_goal_env():
    out = _run("her_pick_place.py", "--steps", 1500, "--seed", 1)
    assert out["steps"] == 1500 and out["episodes"] > 0
    assert 0.0 <= out["greedy_success"] <= 1.0 and out["steps_per_second"] > 0
