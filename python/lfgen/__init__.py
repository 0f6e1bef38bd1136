"""lfgen: low-fidelity environments and curriculum schema transfer for RL, from Python.

Envs with Gymnasium's API (real gymnasium.Env objects where gymnasium is importable, else
stand-ins with its behaviour; lfgen.envs and lfgen.vector list what differs):
  make(spec, fidelity="lf", task=None, seed=None, render_mode=None, **env_options) -> Env
  VectorEnv(spec, fidelity, num_envs, task=None, seed=None, copy=True, render_mode=None,
            **env_options)
The spec's values and LF_Gen:
  generate(spec) -> dict            the `lfgen generate` document
  AffineMap(spec).to_hf(task) / .to_lf(task), Task(dict), to_hf(spec, lf_task)
  transfer(spec, curriculum, noise=False, noise_scale=1.0, seed=0) -> dict
The pipeline, with the CLI's semantics (GIL released while they run):
  train(spec, fidelity, ...) -> dict          `lfgen train`'s result.json
  optimize(spec, out, ...) -> dict            `lfgen optimize`'s curriculum.json
  experiment(config, out, ...) -> dict        `lfgen experiment`'s summary.json
  fidelity(spec, out, ...) -> dict            `lfgen fidelity`'s fidelity.json
Your own env, in Python, stepped by lfgen's C++ trainers (a spec's `envs: {hf: NAME}` names it):
  register_env(name, factory, options=None, doc="")
Every refused input raises lfgen.Error (a ValueError) with the C++ message.

`import lfgen` loads neither libtorch nor the RL layer: the four pipeline functions live in the
extension lfgen._lfgen_rl, imported on the first use of any of them (about 2 s, libtorch's load).
"""
import sys as _sys

from . import _lfgen
from ._lfgen import (
    AffineMap,
    Error,
    Task,
    derive_seed,
    env_names,
    generate,
    to_hf,
    transfer,
)
from . import spaces
from ._gymnasium import EnvSpec
from .envs import Env, GoalEnv, make
from .spaces import HAVE_GYMNASIUM
from .vector import VectorEnv

_PIPELINE = ("algorithms", "experiment", "fidelity", "optimize", "train")

# Every lfgen.register_env call, replayed into lfgen._lfgen_rl when it is imported: each of the
# two extension modules links its own copy of lfgen's env registry.
_PYTHON_ENVS = []
_IN_RL = set()  # the names registered into lfgen._lfgen_rl


def _register_in_rl(rl):
    for args in _PYTHON_ENVS:
        if args[0] not in _IN_RL:
            rl.register_env(*args)
            _IN_RL.add(args[0])


def register_env(name, factory, options=None, doc=""):
    """Registers an env written in Python under `name`, as a C++ env is registered: a spec's
    `envs: {hf: NAME}` (or lf) names it, and lfgen.make, train, optimize, experiment and fidelity
    build and step it as they do lfgen's own envs (the C++ trainers call it, taking the GIL for
    each call).

    factory(task, seed, options) -> env. task: the task as a dict ({"goal": ..., "objects":
    {...}}, as lfgen.Task.to_dict gives); seed: an int for whatever the env draws when it is
    built (a fixed function of the task and options; every episode is seeded by reset(seed=...));
    options: a dict of the env's options (the spec's `env: {hf: {...}}` on top of `options`'
    defaults). The env has Gymnasium's API: observation_space a Box, or a Dict of Boxes
    {observation, achieved_goal, desired_goal} (a GoalEnv, with compute_reward(achieved, desired,
    info) and is_success(achieved, desired)); action_space a Discrete (from 0) or a Box;
    reset(seed=...) -> (obs, info); step(action) -> (obs, reward, terminated, truncated, info);
    max_episode_steps (an int attribute, or spec.max_episode_steps). A step's success is
    info["is_success"] where present, else `terminated`. Box actions arrive as float32 arrays of
    the space's shape, Discrete ones as ints.
    options: {name: default number}, the options the spec may set (any other is refused).
    An exception raised by the factory or the env becomes lfgen.Error with its traceback. Raises
    lfgen.Error when the name is taken (a C++ env's or an earlier register_env's)."""
    options = {str(k): float(v) for k, v in (options or {}).items()}
    _lfgen.register_env(name, factory, options, doc)
    _PYTHON_ENVS.append((name, factory, options, doc))
    rl = _sys.modules.get(__name__ + "._lfgen_rl")
    if rl is not None:
        _register_in_rl(rl)


def __getattr__(name):
    """lfgen.train, optimize, experiment, fidelity and algorithms: the extension _lfgen_rl's functions, that
    module (and libtorch with it) imported on the first use of one."""
    if name in _PIPELINE:
        from . import _lfgen_rl

        _register_in_rl(_lfgen_rl)
        for n in _PIPELINE:
            globals()[n] = getattr(_lfgen_rl, n)
        return globals()[name]
    raise AttributeError(f"module 'lfgen' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_PIPELINE))


__all__ = [
    "AffineMap",
    "Env",
    "EnvSpec",
    "Error",
    "GoalEnv",
    "HAVE_GYMNASIUM",
    "Task",
    "VectorEnv",
    "algorithms",
    "derive_seed",
    "env_names",
    "experiment",
    "fidelity",
    "generate",
    "make",
    "optimize",
    "register_env",
    "spaces",
    "to_hf",
    "train",
    "transfer",
]
