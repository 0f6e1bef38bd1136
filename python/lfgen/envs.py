"""lfgen.make and the single env classes, with the Gymnasium API.

Seeding (the same as ``lfgen rollout``): ``reset(seed=S)`` starts a sequence of episodes whose
k-th episode (k = 0, 1, ...) is seeded ``derive_seed(S, k)``; ``reset()`` without a seed starts
the next episode of the current sequence. An env never given a seed uses ``make``'s ``seed``,
or 0: unlike Gymnasium's unseeded envs, an lfgen env is reproducible unless told otherwise.
"""
import os

import numpy as np

from . import _lfgen
from . import spaces as _spaces

try:  # pragma: no cover - depends on the machine
    import gymnasium as _gym

    _Base = _gym.Env
    _EnvSpec = _gym.envs.registration.EnvSpec
except ImportError:
    _gym = None
    _Base = object
    _EnvSpec = None

Error = _lfgen.Error

RENDER_MODES = ["rgb_array"]


class EnvSpec:
    """The fields of gymnasium.envs.registration.EnvSpec that lfgen fills in (without gymnasium)."""

    def __init__(self, id, entry_point, max_episode_steps, kwargs):
        self.id = id
        self.entry_point = entry_point
        self.max_episode_steps = max_episode_steps
        self.kwargs = kwargs
        self.reward_threshold = None
        self.nondeterministic = False
        self.order_enforce = True
        self.disable_env_checker = False

    def __repr__(self):
        return f"EnvSpec(id={self.id!r}, max_episode_steps={self.max_episode_steps})"


def _env_spec(name, max_steps, kwargs):
    if _EnvSpec is not None:
        return _EnvSpec(id=name, entry_point="lfgen:make", max_episode_steps=max_steps, kwargs=kwargs)
    return EnvSpec(name, "lfgen:make", max_steps, kwargs)


def _check_options(options):
    """reset()'s options: lfgen envs take none (the task is chosen at make())."""
    if options is None or (isinstance(options, dict) and not options):
        return
    keys = sorted(options) if isinstance(options, dict) else options
    raise Error(f"reset options {keys!r} are not used by lfgen envs; pass None "
                "(choose the task with lfgen.make(task=...) and the layout with layout=...)")


class Env(_Base):
    """An lfgen env with the Gymnasium API (a gymnasium.Env where gymnasium is importable).

    Build one with :func:`lfgen.make`. ``observation_space`` is a float32 Box, ``action_space`` a
    Discrete or a float32 Box. ``step`` returns ``(obs, reward, terminated, truncated, info)``
    with ``info["success"]`` (the task's goal holds); ``terminated`` means the goal was reached,
    ``truncated`` that the episode hit ``spec.max_episode_steps``. Stepping after the episode
    ended raises lfgen.Error: call ``reset()``.
    """

    metadata = {"render_modes": RENDER_MODES, "render_fps": 10}

    def __init__(self, core, spec_path=None, kwargs=None, render_mode=None, seed=None):
        if not isinstance(core, _lfgen._EnvCore):
            raise Error("build envs with lfgen.make(spec, fidelity, task=None, seed=None, ...), "
                        "not lfgen.Env(...)")
        if render_mode not in (None, *RENDER_MODES):
            raise Error(f"render_mode {render_mode!r} is not supported; use None or 'rgb_array'")
        self._core = core
        info = core.info
        self.env_name = info["env_name"]
        self.fidelity = info["fidelity"]
        self.task = _lfgen.Task(info["task"])
        self.source_task = info["source_task"]
        self.env_options = info["options"]
        self.spec_path = spec_path
        self.render_mode = render_mode
        self.observation_space = _spaces.from_core(core.observation_space)
        self.action_space = _spaces.from_core(core.action_space)
        self.spec = _env_spec(self.env_name, core.max_episode_steps, kwargs)
        self._seed = 0 if seed is None else int(seed)
        self._episode = 0
        self._render_width = 480

    # -- Gymnasium API -------------------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        """Starts an episode; returns ``(obs, info)``.

        seed: starts a new sequence of episodes (episode k seeded derive_seed(seed, k), as
        ``lfgen rollout --seed``); None continues the current one. options: must be None.
        """
        _check_options(options)
        if seed is not None:
            if not isinstance(seed, (int, np.integer)) or seed < 0:
                raise Error(f"seed must be a non-negative integer, got {seed!r}")
            self._seed = int(seed)
            self._episode = 0
        if _gym is not None:
            super().reset(seed=seed)
        obs = self._core.reset(_lfgen.derive_seed(self._seed, self._episode))
        self._episode += 1
        return self._observation(obs), {"episode_seed": self._seed, "episode": self._episode - 1}

    def step(self, action):
        """Applies an action (an int for Discrete, a float array for Box); returns
        ``(obs, reward, terminated, truncated, info)``; raises lfgen.Error for an action outside
        ``action_space`` or a step after the episode ended."""
        obs, reward, terminated, truncated, success = self._core.step(action)
        return self._observation(obs), float(reward), terminated, truncated, {"success": success}

    def render(self):
        """The current state as an RGB picture: uint8 array (height, width, 3)."""
        return self._core.render(self._render_width, False)

    def close(self):
        """Releases nothing (the env holds no outside resources); safe to call twice."""

    # -- lfgen extras --------------------------------------------------------------------
    @property
    def max_episode_steps(self):
        return self._core.max_episode_steps

    @property
    def episode_steps(self):
        """Steps taken in the current episode."""
        return self._core.episode_steps

    def state(self):
        """The episode's state (agent pose, inventory, items, ...) as a dict."""
        return self._core.state()

    def layout(self):
        """The current layout in the form the env's ``layout`` option accepts."""
        return self._core.layout()

    def _observation(self, flat):
        return flat

    def __repr__(self):
        return f"<lfgen.Env {self.env_name} ({self.fidelity}) {self.task.describe()}>"


class GoalEnv(Env):
    """A goal-conditioned lfgen env, with Gymnasium-Robotics' GoalEnv conventions.

    Observations are dicts: ``achieved_goal`` and ``desired_goal`` (the goal floats of the flat
    observation) and ``observation`` (the flat observation without the desired goal).
    ``compute_reward(achieved_goal, desired_goal, info)`` recomputes rewards for any goals,
    batched over leading dimensions; the env's own step reward equals it.
    """

    def __init__(self, core, spec_path=None, kwargs=None, render_mode=None, seed=None):
        super().__init__(core, spec_path, kwargs, render_mode, seed)
        achieved, desired, size = core.goal_layout
        flat = core.observation_space
        dim = flat["shape"][0]
        self._achieved = np.arange(achieved, achieved + size)
        self._desired = np.arange(desired, desired + size)
        self._rest = np.setdiff1d(np.arange(dim), self._desired)
        low, high = np.asarray(flat["low"]), np.asarray(flat["high"])
        part = lambda idx: _spaces.box(low[idx], high[idx], (idx.size,))  # noqa: E731
        self.flat_observation_space = self.observation_space
        self.observation_space = _spaces.dict_space(
            {
                "observation": part(self._rest),
                "achieved_goal": part(self._achieved),
                "desired_goal": part(self._desired),
            }
        )

    @property
    def goal_layout(self):
        """(achieved_offset, desired_offset, size): where the goals sit in the flat observation
        (the layout of lfgen.VectorEnv's rows for this env)."""
        return self._core.goal_layout

    def _observation(self, flat):
        return {
            "observation": flat[self._rest],
            "achieved_goal": flat[self._achieved],
            "desired_goal": flat[self._desired],
        }

    def compute_reward(self, achieved_goal, desired_goal, info=None):
        """The reward of goal pairs (arrays of shape (..., goal size)): shape (...)."""
        r = self._core.compute_reward(achieved_goal, desired_goal)
        return r if r.ndim else r.item()

    def compute_terminated(self, achieved_goal, desired_goal, info=None):
        """Whether the goal holds (episodes terminate at success), batched like compute_reward."""
        r = self._core.is_success(achieved_goal, desired_goal).astype(bool)
        return r if r.ndim else bool(r)

    def compute_truncated(self, achieved_goal, desired_goal, info=None):
        """Always False: truncation depends on the step count, not on goals."""
        shape = np.shape(achieved_goal)[:-1]
        return np.zeros(shape, dtype=bool) if shape else False


def _spec_path(spec):
    if not isinstance(spec, (str, os.PathLike)):
        raise Error(f"spec must be a path to a spec file (YAML), got {type(spec).__name__}")
    return os.fspath(spec)


def _task_arg(task):
    if task is None or isinstance(task, (_lfgen.Task, dict)):
        return task
    if isinstance(task, (str, os.PathLike)):
        return _lfgen.Task.load(os.fspath(task))
    raise Error(f"task must be a dict, an lfgen.Task or a task file path, got {type(task).__name__}")


def make(spec, fidelity="lf", task=None, seed=None, render_mode=None, **env_options):
    """Builds the env of a spec at one fidelity, with the Gymnasium API.

    Args:
      spec: path of the spec file (YAML), e.g. "src/domains/crafter/crafter.yaml".
      fidelity: "lf" (the low-fidelity env LF_Gen derives) or "hf" (the spec's own env).
      task: the task to build: a dict in task-file form ({"goal": ..., "objects": {...}}), an
        lfgen.Task, or a task file path. Default: the fidelity's target task (for "lf", the LF
        target LF_Gen maps the spec's target to).
      seed: the seed of the first reset() without a seed (default 0); episode k of a seed S is
        seeded derive_seed(S, k), as in ``lfgen rollout --seed S``.
      render_mode: None or "rgb_array" (render() returns an RGB array either way).
      **env_options: the env's options on top of the spec's ``env:`` section, numbers by name
        (e.g. max_steps=50; an unknown name raises lfgen.Error listing the valid ones), and
        ``layout=`` a fixed layout dict (the env's layout form) for every episode.

    Returns:
      an lfgen.Env (a gymnasium.Env where gymnasium is importable); an lfgen.GoalEnv, with dict
      observations and compute_reward, for a goal-conditioned env (pick-and-place).

    Raises:
      lfgen.Error with the C++ message for a bad spec, fidelity, task or option.
    """
    path = _spec_path(spec)
    core = _lfgen._EnvCore(path, fidelity, _task_arg(task), env_options)
    kwargs = dict(spec=path, fidelity=fidelity, task=task, **env_options)
    cls = GoalEnv if core.goal_layout is not None else Env
    return cls(core, path, kwargs, render_mode=render_mode, seed=seed)
