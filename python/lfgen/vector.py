"""lfgen.VectorEnv: a batch of envs stepped in C++ (the C++ VecEnv), with Gymnasium's vector
API and batched numpy arrays.

Autoreset: Gymnasium's **same-step** mode (``gymnasium.vector.AutoresetMode.SAME_STEP``; this is
not Gymnasium 1.x's default next-step mode). When env i's episode ends in a step, that step
already resets it: row i of the returned observations is the first observation of env i's next
episode, ``terminated[i]`` / ``truncated[i]`` say why the old one ended, and its last
observation is ``info["final_obs"][i]`` (valid where ``info["_final_obs"][i]``). The ended
episode's return, length and success are in ``info["episode"]`` ({"r", "l", "success"}, valid
where ``info["_episode"]``); ``info["final_info"]`` holds the ended episode's step info
(``{"success", "_success"}``), as Gymnasium's same-step vector envs give it. No step is spent on a reset, and the next action goes to the new
episode.

Seeding: env i's k-th episode is seeded derive_seed(derive_seed(seed, i), k), as the trainer's
batches are; ``reset(seed=S)`` starts every env afresh from S.
"""
import numpy as np

from . import _lfgen
from . import spaces as _spaces
from .envs import Error, _check_options, _env_spec, _spec_path, _task_arg

try:  # pragma: no cover - depends on the machine
    import gymnasium as _gym

    _Base = _gym.vector.VectorEnv
    _SAME_STEP = _gym.vector.AutoresetMode.SAME_STEP if hasattr(_gym.vector, "AutoresetMode") else "same-step"
except ImportError:
    _gym = None
    _Base = object
    _SAME_STEP = "same-step"


class VectorEnv(_Base):
    """``num_envs`` envs of a spec at one fidelity, stepped as a batch in C++.

    Args:
      spec: spec file (YAML). fidelity: "lf" or "hf".
      num_envs: envs in the batch (1..65536).
      task: dict, lfgen.Task or task file path; default the fidelity's target task.
      seed: the batch's seed (default 0); see the module doc for the episode seeds.
      copy: True (default, as Gymnasium's vector envs): step() and reset() return fresh arrays.
        False: they return read-only views of the C++ buffers, without a copy (info's arrays
        too); a view's contents change at the next step or reset (copy what you keep).
      **env_options: env options by name on top of the spec's (see lfgen.make), and layout=.

    Observations are the envs' flat float32 vectors, for goal-conditioned envs too (their goals
    sit where lfgen.GoalEnv.goal_layout says; lfgen.make builds the dict-observation GoalEnv).

    step(actions) takes an int array of shape (num_envs,) (Discrete) or a float array
    (num_envs, action size) (Box), and returns (obs (num_envs, obs size) float32, rewards
    (num_envs,) float32, terminated (num_envs,) bool, truncated (num_envs,) bool, info). The
    GIL is released while the envs step, so other Python threads run meanwhile; one
    VectorEnv must not be stepped from two threads at once. An action outside the action space
    raises lfgen.Error before any env steps.
    """

    metadata = {"autoreset_mode": _SAME_STEP, "render_modes": []}

    def __init__(self, spec, fidelity="lf", num_envs=1, task=None, seed=None, copy=True, **env_options):
        path = _spec_path(spec)
        if not isinstance(num_envs, (int, np.integer)):
            raise Error(f"num_envs must be an integer, got {num_envs!r}")
        self._seed = 0 if seed is None else int(seed)
        self._core = _lfgen._VecEnvCore(path, fidelity, int(num_envs), _task_arg(task), self._seed, env_options)
        info = self._core.info
        self.env_name = info["env_name"]
        self.fidelity = info["fidelity"]
        self.task = _lfgen.Task(info["task"])
        self.num_envs = int(num_envs)
        self.copy = bool(copy)
        self.render_mode = None
        self.single_observation_space = _spaces.from_core(self._core.observation_space)
        self.single_action_space = _spaces.from_core(self._core.action_space)
        self.observation_space = _spaces.batch(self.single_observation_space, self.num_envs)
        self.action_space = _spaces.batch(self.single_action_space, self.num_envs)
        self.spec = _env_spec(self.env_name, self._core.max_episode_steps,
                              dict(spec=path, fidelity=fidelity, task=task, **env_options))
        self._obs, self._rewards, self._terminated, self._truncated, self._final_obs = self._core.views()
        self._episode = self._core.episode_views()
        for a in (self._obs, self._rewards, self._terminated, self._truncated, self._final_obs, *self._episode):
            a.flags.writeable = False
        self.closed = False

    def reset(self, *, seed=None, options=None):
        """Starts every env afresh; returns (observations, info). seed: the batch's new seed
        (None: the current one again, so reset() repeats the first episodes)."""
        _check_options(options)
        if seed is not None:
            if not isinstance(seed, (int, np.integer)) or seed < 0:
                raise Error(f"seed must be a non-negative integer, got {seed!r}")
            self._seed = int(seed)
        self._core.reset(self._seed)
        return (self._obs.copy() if self.copy else self._obs), {}

    def step(self, actions):
        """Steps every env; see the class doc for the arrays and the autoreset."""
        if not isinstance(actions, np.ndarray):
            actions = np.asarray(actions)
        ended = self._core.step(actions)
        c = self.copy
        info = {}
        if ended:
            done, r, l, s = self._episode
            if c:
                done, r, l, s, final = done.copy(), r.copy(), l.copy(), s.copy(), self._final_obs.copy()
            else:
                final = self._final_obs
            info["final_obs"] = final
            info["_final_obs"] = done
            info["episode"] = {"r": r, "l": l, "success": s}
            info["_episode"] = done
            info["final_info"] = {"success": s, "_success": done}
            info["_final_info"] = done
        if c:
            return self._obs.copy(), self._rewards.copy(), self._terminated.copy(), self._truncated.copy(), info
        return self._obs, self._rewards, self._terminated, self._truncated, info

    def close(self, **kwargs):
        """Releases nothing outside the process; safe to call twice."""
        self.closed = True

    @property
    def total_steps(self):
        """Env steps taken by the batch since it was built."""
        return self._core.total_steps

    def _native_random_steps(self, batches, seed=0):
        """Benchmark hook: ``batches`` batch steps with random actions drawn in C++ (no Python
        per step); returns the seconds taken."""
        return self._core.random_steps(int(batches), int(seed))

    def __repr__(self):
        return f"<lfgen.VectorEnv {self.env_name} ({self.fidelity}) x{self.num_envs}>"
