"""lfgen.make and the single env classes, with Gymnasium's API.

Seeding (the same as ``lfgen rollout``): ``reset(seed=S)`` starts a sequence of episodes whose
k-th episode (k = 0, 1, ...) is seeded ``derive_seed(S, k)``, and seeds ``env.np_random`` as
Gymnasium's ``super().reset(seed=S)`` does; ``reset()`` without a seed starts the next episode
of the current sequence. ``make(seed=S)`` makes the first ``reset()`` without a seed a
``reset(seed=S)``. An env never seeded draws its sequence's seed from ``env.np_random``, which
seeds itself from the OS's entropy as Gymnasium's does: unseeded envs differ from each other.

Actions: a Discrete env takes one integer (a Python int, a numpy integer, a 0-d array), a Box
env numbers of exactly the space's shape; other shapes raise lfgen.Error, as do Discrete values
outside the space. A Box action's finite values outside the bounds are clipped to them, as
panda-gym and Gymnasium-Robotics clip theirs; NaN and infinities raise lfgen.Error.

Pickling and copying (``pickle``, ``copy.deepcopy``, multiprocessing) rebuild the env from its
make() arguments and replay the current episode's actions from its seed, which restores its
state exactly (every draw of an episode comes from its seed); the Generators, spaces and
counters travel as they are.

Where lfgen's envs differ from Gymnasium's conventions (gymnasium.Env, Gymnasium-Robotics'
GoalEnv):
  - reset(options=...) takes only None or {}: the task is chosen at make(task=...).
  - seeds are integers in [0, 2**64) (numpy integers too); Gymnasium takes any non-negative
    Python int. A seed outside raises lfgen.Error, a ValueError.
  - the reset info is {"episode_seed": S, "episode": k}; the step info is {"success": bool}
    (Gymnasium-Robotics names it "is_success"), plus "episode_steps" for a GoalEnv.
  - render() returns the picture whatever render_mode is (None included).
  - an env truncates at spec.max_episode_steps itself; gymnasium.make adds a TimeLimit of the
    same length, which then never acts first.
  - GoalEnv.compute_terminated and compute_truncated follow step() (see GoalEnv), where
    Gymnasium-Robotics' robot envs return False from both and leave truncation to TimeLimit.
"""
import os

import numpy as np

from . import _gymnasium
from . import _lfgen
from . import spaces as _spaces

Error = _lfgen.Error

RENDER_MODES = ["rgb_array"]


def _check_options(options):
    """reset()'s options: lfgen envs take none (the task is chosen at make())."""
    if options is None or (isinstance(options, dict) and not options):
        return
    keys = sorted(options) if isinstance(options, dict) else options
    raise Error(f"reset options {keys!r} are not used by lfgen envs; pass None "
                "(choose the task with lfgen.make(task=...) and the layout with layout=...)")


def _check_seed(seed):
    """A seed as an int in [0, 2**64), else lfgen.Error (a ValueError)."""
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)) or not 0 <= seed < 2**64:
        raise Error(f"seed must be an integer in [0, 2**64), got {seed!r}")
    return int(seed)


def _entropy_seed(rng):
    """A sequence seed drawn from a Generator (an unseeded env's, seeded from entropy)."""
    return int(rng.integers(2**64, dtype=np.uint64))


def _check_render_mode(render_mode):
    if render_mode not in (None, *RENDER_MODES):
        raise Error(f"render_mode {render_mode!r} is not supported; use None or 'rgb_array'")


class Env(_gymnasium.Env):
    """An lfgen env with Gymnasium's API (a gymnasium.Env where gymnasium is importable).

    Build one with :func:`lfgen.make`. ``observation_space`` is a float32 Box, ``action_space`` a
    Discrete or a float32 Box. ``step`` returns ``(obs, reward, terminated, truncated, info)``
    with ``info["success"]`` (the task's goal holds); ``terminated`` means the goal was reached,
    ``truncated`` that the episode hit ``spec.max_episode_steps``. Stepping before the first
    reset or after the episode ended raises lfgen.Error: call ``reset()``. See the module doc
    for seeding, actions, pickling and what differs from Gymnasium.
    """

    metadata = {"render_modes": RENDER_MODES, "render_fps": 10}

    def __init__(self, core, spec_path=None, kwargs=None, render_mode=None, seed=None, build=None):
        if not isinstance(core, _lfgen._EnvCore):
            raise Error("build envs with lfgen.make(spec, fidelity, task=None, seed=None, ...), "
                        "not lfgen.Env(...)")
        _check_render_mode(render_mode)
        self._core = core
        self._build = build  # the _EnvCore arguments that rebuild it (pickling)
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
        self.spec = _gymnasium.env_spec(self.env_name, core.max_episode_steps, kwargs)
        self._first_seed = None if seed is None else _check_seed(seed)
        self._sequence = None  # S of the current sequence of episodes
        self._episode = 0
        self._render_width = 480

    # -- Gymnasium API -------------------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        """Starts an episode; returns ``(obs, info)``.

        seed: starts a new sequence of episodes (episode k seeded derive_seed(seed, k), as
        ``lfgen rollout --seed``) and seeds ``np_random``; None continues the current one (the
        first time: make()'s seed, else one drawn from ``np_random``, i.e. from entropy).
        options: must be None or {}.
        """
        _check_options(options)
        if seed is None and self._sequence is None:
            seed = self._first_seed
        if seed is not None:
            seed = _check_seed(seed)
            super().reset(seed=seed)
            self._sequence, self._episode = seed, 0
        elif self._sequence is None:
            self._sequence, self._episode = _entropy_seed(self.np_random), 0
        obs = self._core.reset(_lfgen.derive_seed(self._sequence, self._episode))
        self._episode += 1
        return self._observation(obs), {"episode_seed": self._sequence, "episode": self._episode - 1}

    def step(self, action):
        """Applies an action (an int for Discrete, a float array of the space's shape for Box,
        clipped to the bounds); returns ``(obs, reward, terminated, truncated, info)``; raises
        lfgen.Error for an action of another shape, a Discrete one outside ``action_space``,
        NaN or infinities, or a step before reset() or after the episode ended."""
        obs, reward, terminated, truncated, success = self._core.step(action)
        return self._observation(obs), float(reward), terminated, truncated, self._step_info(success)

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

    def _step_info(self, success):
        return {"success": success}

    # -- pickling and copying: rebuild the core, replay the current episode --------------
    def __getstate__(self):
        if self._build is None:
            raise Error("this lfgen.Env was not built by lfgen.make, so it cannot be pickled")
        state = self.__dict__.copy()
        state["_core"] = self._core.episode()
        return state

    def __setstate__(self, state):
        state = dict(state)
        episode = state["_core"]
        core = _lfgen._EnvCore(*state["_build"])
        if episode is not None:
            core.replay(*episode)
        state["_core"] = core
        self.__dict__.update(state)

    def __repr__(self):
        return f"<lfgen.Env {self.env_name} ({self.fidelity}) {self.task.describe()}>"


def _info_values(info, key, shape):
    """info[key] as an array of `shape` (0 where absent): info is one step's dict, a dict of
    batched arrays, or a sequence (or object array) of step dicts, as HER code passes it."""
    if isinstance(info, dict):
        return np.broadcast_to(np.asarray(info.get(key, 0)), shape)
    if isinstance(info, (list, tuple, np.ndarray)):
        values = [d.get(key, 0) if isinstance(d, dict) else 0 for d in np.ravel(np.asarray(info, dtype=object))]
        return np.broadcast_to(np.asarray(values).reshape(np.shape(info)), shape)
    return np.zeros(shape)


class GoalEnv(Env):
    """A goal-conditioned lfgen env, with Gymnasium-Robotics' GoalEnv conventions.

    Observations are dicts: ``achieved_goal`` and ``desired_goal`` (the goal floats of the flat
    observation) and ``observation`` (the flat observation without the desired goal).
    ``compute_reward``, ``compute_terminated`` and ``compute_truncated(achieved_goal,
    desired_goal, info)`` recompute a step's reward, terminated and truncated for any goals,
    batched over leading dimensions; for the goals and info of a step they equal what step()
    returned. Terminated: the goal holds, in envs whose episodes end at success
    (``terminates_on_success``: pick_place_grid); never in the others (panda_pick_place, as
    panda-gym's). Truncated: the step reached ``max_episode_steps`` (read from the step info's
    ``episode_steps``; False where the info has none) and did not terminate.
    """

    def __init__(self, core, spec_path=None, kwargs=None, render_mode=None, seed=None, build=None):
        super().__init__(core, spec_path, kwargs, render_mode, seed, build)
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

    @property
    def terminates_on_success(self):
        """Whether an episode ends (terminated) at the step where the goal holds."""
        return self._core.terminates_on_success

    def _observation(self, flat):
        return {
            "observation": flat[self._rest],
            "achieved_goal": flat[self._achieved],
            "desired_goal": flat[self._desired],
        }

    def _step_info(self, success):
        return {"success": success, "episode_steps": self._core.episode_steps}

    def compute_reward(self, achieved_goal, desired_goal, info=None):
        """The reward of goal pairs (arrays of shape (..., goal size)): shape (...)."""
        r = self._core.compute_reward(achieved_goal, desired_goal)
        return r if r.ndim else r.item()

    def _terminated(self, achieved_goal, desired_goal):
        if self._core.terminates_on_success:
            return self._core.is_success(achieved_goal, desired_goal).astype(bool)
        self._core.compute_reward(achieved_goal, desired_goal)  # the goals' shapes checked
        return np.zeros(np.shape(achieved_goal)[:-1], dtype=bool)

    def compute_terminated(self, achieved_goal, desired_goal, info=None):
        """Whether the episode ends at these goals: the goal holds, in an env that
        terminates_on_success; else always False. Batched like compute_reward."""
        r = self._terminated(achieved_goal, desired_goal)
        return r if r.ndim else bool(r)

    def compute_truncated(self, achieved_goal, desired_goal, info=None):
        """Whether the step was cut at the time limit: info's ``episode_steps`` reached
        ``max_episode_steps`` and the episode did not terminate. Batched like compute_reward,
        info then a dict of arrays or a sequence of step infos."""
        terminated = self._terminated(achieved_goal, desired_goal)
        steps = _info_values(info, "episode_steps", terminated.shape)
        r = (steps >= self._core.max_episode_steps) & ~terminated
        return r if r.ndim else bool(r)


def _spec_path(spec):
    if not isinstance(spec, (str, os.PathLike)):
        raise Error(f"spec must be a path to a spec file (YAML), got {type(spec).__name__}")
    return os.fspath(spec)


def _task_arg(task):
    """The task for the C++ core: None, a dict or an lfgen.Task (a path is read)."""
    if task is None or isinstance(task, (_lfgen.Task, dict)):
        return task
    if isinstance(task, (str, os.PathLike)):
        return _lfgen.Task.load(os.fspath(task))
    raise Error(f"task must be a dict, an lfgen.Task or a task file path, got {type(task).__name__}")


def _task_kwarg(task):
    """The task as spec.kwargs keeps it: as given, an lfgen.Task as its dict (picklable)."""
    return task.to_dict() if isinstance(task, _lfgen.Task) else task


def make(spec, fidelity="lf", task=None, seed=None, render_mode=None, **env_options):
    """Builds the env of a spec at one fidelity, with Gymnasium's API.

    Args:
      spec: path of the spec file (YAML), e.g. "src/domains/crafter/crafter.yaml".
      fidelity: "lf" (the low-fidelity env LF_Gen derives) or "hf" (the spec's own env).
      task: the task to build: a dict in task-file form ({"goal": ..., "objects": {...}}), an
        lfgen.Task, or a task file path. Default: the fidelity's target task (for "lf", the LF
        target LF_Gen maps the spec's target to).
      seed: the seed of the first reset() without a seed, as if it were reset(seed=seed);
        episode k of a seed S is seeded derive_seed(S, k), as in ``lfgen rollout --seed S``.
        None: the env seeds itself from entropy, as Gymnasium's do.
      render_mode: None or "rgb_array" (render() returns an RGB array either way).
      **env_options: the env's options on top of the spec's ``env:`` section, numbers by name
        (e.g. max_steps=50; an unknown name raises lfgen.Error listing the valid ones), and
        ``layout=`` a fixed layout dict (the env's layout form) for every episode.

    Returns:
      an lfgen.Env (a gymnasium.Env where gymnasium is importable); an lfgen.GoalEnv, with dict
      observations and compute_reward, for a goal-conditioned env (pick-and-place).
      ``env.spec.make(**kwargs)`` builds another from ``env.spec.kwargs`` (these arguments).

    Raises:
      lfgen.Error with the C++ message for a bad spec, fidelity, task, option or seed.
    """
    path = _spec_path(spec)
    _check_render_mode(render_mode)
    if seed is not None:
        _check_seed(seed)
    core_task = _task_arg(task)
    build = (path, fidelity, _task_kwarg(core_task), dict(env_options))
    core = _lfgen._EnvCore(*build)
    kwargs = dict(spec=path, fidelity=fidelity, task=_task_kwarg(task), seed=seed, **env_options)
    if render_mode is not None:
        kwargs["render_mode"] = render_mode
    cls = GoalEnv if core.goal_layout is not None else Env
    return cls(core, path, kwargs, render_mode=render_mode, seed=seed, build=build)
