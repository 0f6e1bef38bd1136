"""lfgen.VectorEnv: a batch of envs stepped in C++ (the C++ VecEnv), with Gymnasium's vector
API and batched numpy arrays.

Autoreset: Gymnasium's **same-step** mode (``gymnasium.vector.AutoresetMode.SAME_STEP``; this is
not Gymnasium 1.x's default next-step mode). When env i's episode ends in a step, that step
already resets it: row i of the returned observations is the first observation of env i's next
episode and ``terminated[i]`` / ``truncated[i]`` say why the old one ended. No step is spent on
a reset, and the next action goes to the new episode.

Info, as Gymnasium's SyncVectorEnv in same-step mode batches lfgen.make envs' step infos
(``VectorEnv._add_info``): every key of the single env's step info, each with its mask
``_KEY``, True for the envs whose episode went on (an ended episode's step info is its final
info; its rows are 0 / False). The keys are ``info["success"]`` (bool per env) and, for
goal-conditioned envs (those lfgen.make builds as a GoalEnv: the pick-and-place envs),
``info["episode_steps"]`` (int64 per env: steps taken in the episode). Where every episode
ended, Gymnasium's info has none of these keys, lfgen's has them all-False masked. Where
episodes ended (masks ``info["_final_obs"]``, ``info["_final_info"]``): ``info["final_obs"]``,
an object array holding the ended episode's last observation in those rows and None elsewhere,
and ``info["final_info"]``, the ended episodes' last step infos batched the same way
(``{"success", "_success"}``, plus ``"episode_steps", "_episode_steps"`` for goal envs). lfgen
adds ``info["episode"]`` = ``{"r", "l", "success"}`` (return, length, success; 0 elsewhere)
with mask ``info["_episode"]``, as Gymnasium's RecordEpisodeStatistics gives ``r`` and ``l``.

Seeding: env i's k-th episode is seeded derive_seed(derive_seed(seed, i), k), as the trainer's
batches are; ``reset(seed=S)`` starts every env afresh from S (and seeds ``np_random``), and
``reset()`` without a seed ends every env's episode and starts its next one, continuing its
stream of episodes, as Gymnasium's reset(seed=None) does. The constructor's ``seed`` is the seed
of the first reset() (the batch is built reset with it, so step() may come first); without one
the batch draws it from ``np_random``, i.e. from the OS's entropy.

Where it differs from Gymnasium's SyncVectorEnv over the same envs: reset(seed=S) seeds env i
with derive_seed(S, i), not S + i, and takes no list of seeds; reset(options=...) takes only
None or {} (no ``reset_mask``); the infos of reset() and of envs autoreset in a step do not
carry the single envs' reset info (``episode_seed``, ``episode``: its ``episode`` would clash
with lfgen's episode statistics); observations are the flat rows for goal envs too (no dict
observations); there is no ``call``/``get_attr``/``set_attr``; and it is a context manager,
which Gymnasium's vector envs are not.

Pickling and copying (pickle, copy.deepcopy, multiprocessing) work as lfgen.make's envs': the
copy is built from the same arguments and seed, and each env is put back at its episode of its
stream by replaying that episode's actions (the core keeps them), so the copy steps exactly as
the original from there on. The last step's arrays are not carried over: the copy's rewards and
flags read as after a reset until its first step.
"""
import numpy as np

from . import _gymnasium
from . import _lfgen
from . import spaces as _spaces
from .envs import (Error, RENDER_MODES, _check_options, _check_render_mode, _check_seed,
                   _entropy_seed, _spec_path, _task_arg, _task_kwarg)


class VectorEnv(_gymnasium.VectorEnv):
    """``num_envs`` envs of a spec at one fidelity, stepped as a batch in C++.

    Args:
      spec: spec file (YAML). fidelity: "lf" or "hf".
      num_envs: envs in the batch (1..65536).
      task: dict, lfgen.Task or task file path; default the fidelity's target task.
      seed: the seed of the first reset() (None: drawn from entropy); see the module doc.
      copy: True (default, as Gymnasium's vector envs): step() and reset() return fresh arrays.
        False: they return read-only views of the C++ buffers, without a copy (info's arrays
        too); a view's contents change at the next step or reset (copy what you keep).
      render_mode: None or "rgb_array"; render() returns one picture per env either way.
      **env_options: env options by name on top of the spec's (see lfgen.make), and layout=.

    Observations are the envs' flat float32 vectors, for goal-conditioned envs too (their goals
    sit where lfgen.GoalEnv.goal_layout says; lfgen.make builds the dict-observation GoalEnv).

    step(actions) takes an int array of shape (num_envs,) (Discrete) or a float array
    (num_envs, action size) (Box, clipped to the bounds as lfgen.make's envs clip), and returns
    (obs (num_envs, obs size) float32, rewards (num_envs,) float32, terminated (num_envs,)
    bool, truncated (num_envs,) bool, info). The GIL is released while the envs step, so other
    Python threads run meanwhile; one VectorEnv must not be stepped from two threads at once.
    An action outside the action space (NaN or infinities for Box) raises lfgen.Error before
    any env steps.
    """

    metadata = {"autoreset_mode": _gymnasium.SAME_STEP, "render_modes": RENDER_MODES, "render_fps": 10}

    def __init__(self, spec, fidelity="lf", num_envs=1, task=None, seed=None, copy=True,
                 render_mode=None, **env_options):
        path = _spec_path(spec)
        if not isinstance(num_envs, (int, np.integer)):
            raise Error(f"num_envs must be an integer, got {num_envs!r}")
        _check_render_mode(render_mode)
        if seed is None:
            self._first_seed = (_entropy_seed(self.np_random), False)
        else:
            self._first_seed = (_check_seed(seed), True)
        self._build = (path, fidelity, int(num_envs), _task_arg(task), dict(env_options))
        self._core = _lfgen._VecEnvCore(*self._build[:4], self._first_seed[0], self._build[4])
        info = self._core.info
        self.env_name = info["env_name"]
        self.fidelity = info["fidelity"]
        self.task = _lfgen.Task(info["task"])
        self.num_envs = int(num_envs)
        self.copy = bool(copy)
        self.render_mode = render_mode
        self.single_observation_space = _spaces.from_core(self._core.observation_space)
        self.single_action_space = _spaces.from_core(self._core.action_space)
        self.observation_space = _spaces.batch(self.single_observation_space, self.num_envs)
        self.action_space = _spaces.batch(self.single_action_space, self.num_envs)
        kwargs = dict(spec=path, fidelity=fidelity, num_envs=self.num_envs, task=_task_kwarg(task),
                      seed=seed, copy=copy, **env_options)
        if render_mode is not None:
            kwargs["render_mode"] = render_mode
        self.spec = _gymnasium.env_spec(self.env_name, self._core.max_episode_steps, kwargs, vector=True)
        self._attach_views()
        self.closed = False

    def _attach_views(self):
        """Read-only numpy views of the core's buffers (rebuilt with the core when unpickled)."""
        self._obs, self._rewards, self._terminated, self._truncated, self._final_obs = self._core.views()
        self._episode = self._core.episode_views()
        self._success, self._success_mask, self._steps = self._core.step_info_views()
        self._goal = self._core.goal_conditioned
        for a in (self._obs, self._rewards, self._terminated, self._truncated, self._final_obs,
                  self._success, self._success_mask, self._steps, *self._episode):
            a.flags.writeable = False

    def reset(self, *, seed=None, options=None):
        """Starts episodes in every env; returns (observations, info). seed: the batch's new
        seed (every env afresh); None: every env's next episode (the first time: the
        constructor's seed)."""
        _check_options(options)
        first, self._first_seed = self._first_seed, None
        if seed is None and first is not None and first[1]:
            seed = first[0]
        if seed is not None:
            seed = _check_seed(seed)
            super().reset(seed=seed)
            self._core.reset(seed)
        elif first is not None:
            self._core.reset(first[0])  # the entropy seed the batch was built with
        else:
            self._core.start_next_episodes()
        return (self._obs.copy() if self.copy else self._obs), {}

    def step(self, actions):
        """Steps every env; see the module doc for the arrays, the info and the autoreset."""
        if not isinstance(actions, np.ndarray):
            actions = np.asarray(actions)
        ended = self._core.step(actions)
        c = self.copy
        keep = (lambda a: a.copy()) if c else (lambda a: a)  # noqa: E731
        info = {"success": keep(self._success), "_success": keep(self._success_mask)}
        if self._goal:  # lfgen.GoalEnv's step info
            info["episode_steps"] = keep(self._steps)
            info["_episode_steps"] = keep(self._success_mask)
        if ended:
            done, r, l, s = self._episode
            final = np.full(self.num_envs, None, dtype=object)
            for i in np.flatnonzero(done):
                final[i] = keep(self._final_obs[i])
            info["final_obs"] = final
            info["_final_obs"] = keep(done)
            info["final_info"] = {"success": keep(s), "_success": keep(done)}
            if self._goal:  # an ended episode's steps are its length
                info["final_info"]["episode_steps"] = keep(l)
                info["final_info"]["_episode_steps"] = keep(done)
            info["_final_info"] = keep(done)
            info["episode"] = {"r": keep(r), "l": keep(l), "success": keep(s)}
            info["_episode"] = keep(done)
        if c:
            return self._obs.copy(), self._rewards.copy(), self._terminated.copy(), self._truncated.copy(), info
        return self._obs, self._rewards, self._terminated, self._truncated, info

    def render(self, width=480):
        """The envs' current states as RGB pictures: a tuple of uint8 arrays (h, w, 3)."""
        return tuple(self._core.render(i, int(width)) for i in range(self.num_envs))

    def close_extras(self, **kwargs):
        """Releases nothing outside the process; close() is safe to call twice."""

    def __enter__(self):
        return self

    def __exit__(self, *args):
        self.close()
        return False

    # -- pickling and copying: rebuild the core, replay each env's current episode -----------
    _VIEWS = ("_obs", "_rewards", "_terminated", "_truncated", "_final_obs", "_episode",
              "_success", "_success_mask", "_steps")

    def __getstate__(self):
        state = {k: v for k, v in self.__dict__.items() if k not in self._VIEWS}
        state["_core"] = self._core.state()
        return state

    def __setstate__(self, state):
        state = dict(state)
        seed, episodes, actions, total_steps = state["_core"]
        build = state["_build"]
        core = _lfgen._VecEnvCore(*build[:4], seed, build[4])
        core.restore(episodes, actions, total_steps)
        state["_core"] = core
        self.__dict__.update(state)
        self._attach_views()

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
