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
Every refused input raises lfgen.Error (a ValueError) with the C++ message.

`import lfgen` loads neither libtorch nor the RL layer: the four pipeline functions live in the
extension lfgen._lfgen_rl, imported on the first use of any of them (about 2 s, libtorch's load).
"""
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


def __getattr__(name):
    """lfgen.train, optimize, experiment, fidelity and algorithms: the extension _lfgen_rl's functions, that
    module (and libtorch with it) imported on the first use of one."""
    if name in _PIPELINE:
        from . import _lfgen_rl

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
    "spaces",
    "to_hf",
    "train",
    "transfer",
]
