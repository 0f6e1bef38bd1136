"""Tiny Gymnasium-shaped envs written in Python, for the lfgen.register_env tests.

LineEnv: a point on [0, 10] walks to a target; Discrete(2) (left, right) or, with box=True, a
Box(-1, 1) step. GoalLine: the same as a GoalEnv (Dict observation, compute_reward,
is_success). Both draw their start from reset(seed=...) alone.
"""
import numpy as np

from lfgen import spaces

# Set by a test: the env raises in step() once this many steps were taken in this process
# (None: never).
FAIL_AFTER = {"steps": None, "taken": 0}


def bounded(low, high, n):
    return spaces.box(np.full(n, low), np.full(n, high), (n,))


class LineEnv:
    max_episode_steps = 20

    def __init__(self, task, seed, options, box=False):
        self.task = task
        self.build_seed = seed
        self.options = options
        self.target = float(options.get("target", 8.0))
        self.observation_space = bounded(0.0, 10.0, 2)
        self.action_space = bounded(-1.0, 1.0, 1) if box else spaces.discrete(2)
        self.box = box
        self.rng = np.random.default_rng(0)
        self.pos = 0.0

    def _obs(self):
        return np.array([self.pos, self.target], dtype=np.float64)

    def reset(self, seed=None, options=None):
        self.rng = np.random.default_rng(seed)
        self.pos = float(self.rng.uniform(0.0, 4.0))
        return self._obs(), {}

    def step(self, action):
        if FAIL_AFTER["steps"] is not None:
            FAIL_AFTER["taken"] += 1
            if FAIL_AFTER["taken"] > FAIL_AFTER["steps"]:
                raise RuntimeError("the line env broke on purpose")
        move = float(action[0]) if self.box else (1.0 if int(action) == 1 else -1.0)
        self.pos = float(np.clip(self.pos + move + self.rng.normal(0.0, 0.1), 0.0, 10.0))
        done = abs(self.pos - self.target) < 0.5
        return self._obs(), (10.0 if done else -1.0), done, False, {"is_success": done}


class GoalLine:
    max_episode_steps = 10

    def __init__(self, task, seed, options):
        g = bounded(0.0, 10.0, 1)
        self.observation_space = spaces.dict_space(
            {"observation": bounded(0.0, 10.0, 1), "achieved_goal": g, "desired_goal": g})
        self.action_space = bounded(-1.0, 1.0, 1)
        self.pos, self.goal = 0.0, 5.0

    def _obs(self):
        p = np.array([self.pos], dtype=np.float32)
        return {"observation": p, "achieved_goal": p.copy(),
                "desired_goal": np.array([self.goal], dtype=np.float32)}

    def compute_reward(self, achieved, desired, info):
        return -float(np.abs(np.asarray(achieved) - np.asarray(desired)).max() > 0.5)

    def is_success(self, achieved, desired):
        return bool(np.abs(np.asarray(achieved) - np.asarray(desired)).max() <= 0.5)

    def reset(self, seed=None, options=None):
        rng = np.random.default_rng(seed)
        self.pos, self.goal = float(rng.uniform(0, 10)), float(rng.uniform(0, 10))
        return self._obs(), {}

    def step(self, action):
        self.pos = float(np.clip(self.pos + float(action[0]), 0.0, 10.0))
        o = self._obs()
        return o, self.compute_reward(o["achieved_goal"], o["desired_goal"], {}), False, False, {}


class BadSpaces(LineEnv):
    """A Discrete observation space: refused when the env is built."""

    def __init__(self, task, seed, options):
        super().__init__(task, seed, options)
        self.observation_space = spaces.discrete(3)
