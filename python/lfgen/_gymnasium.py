"""What lfgen's envs take from Gymnasium: the package's own classes where ``gymnasium`` is
importable, else stand-ins that behave as Gymnasium 1.x's do (written from its source:
gymnasium/core.py, gymnasium/vector/vector_env.py, gymnasium/envs/registration.py and
gymnasium/utils/seeding.py).

``gym`` is the gymnasium module or None; ``Env`` and ``VectorEnv`` are the base classes of
lfgen.Env and lfgen.VectorEnv; ``EnvSpec`` is the class of ``env.spec``; ``np_random(seed)`` is
gymnasium.utils.seeding.np_random; ``SAME_STEP`` is the value of ``metadata["autoreset_mode"]``.
"""
import numpy as np

try:  # pragma: no cover - depends on the machine
    import gymnasium as gym
except ImportError:  # gymnasium is optional: it is not a Debian package
    gym = None


def np_random(seed=None):
    """(Generator, seed) as gymnasium.utils.seeding.np_random: PCG64 seeded by a SeedSequence
    of ``seed``; for None a seed drawn from the OS's entropy, which it returns."""
    if seed is not None and not (isinstance(seed, int) and seed >= 0):
        from ._lfgen import Error

        raise Error(f"seed must be a non-negative Python integer, got {seed!r}")
    seq = np.random.SeedSequence(seed)
    return np.random.Generator(np.random.PCG64(seq)), seq.entropy


class _EnvBase:
    """gymnasium.Env's behaviour, for when gymnasium is not importable."""

    metadata = {"render_modes": []}
    render_mode = None
    spec = None
    _np_random = None
    _np_random_seed = None  # -1 once np_random is set by hand, as Gymnasium's

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._np_random, self._np_random_seed = np_random(seed)

    def close(self):
        pass

    @property
    def unwrapped(self):
        return self

    @property
    def np_random_seed(self):
        if self._np_random_seed is None:
            self._np_random, self._np_random_seed = np_random()
        return self._np_random_seed

    @property
    def np_random(self):
        if self._np_random is None:
            self._np_random, self._np_random_seed = np_random()
        return self._np_random

    @np_random.setter
    def np_random(self, value):
        self._np_random = value
        self._np_random_seed = -1

    def __str__(self):
        if self.spec is None:
            return f"<{type(self).__name__} instance>"
        return f"<{type(self).__name__}<{self.spec.id}>>"

    def __enter__(self):
        return self

    def __exit__(self, *args):
        self.close()
        return False

    def has_wrapper_attr(self, name):
        return hasattr(self, name)

    def get_wrapper_attr(self, name):
        return getattr(self, name)

    def set_wrapper_attr(self, name, value, *, force=True):
        if force or hasattr(self, name):
            setattr(self, name, value)
            return True
        return False


class _VectorEnvBase:
    """gymnasium.vector.VectorEnv's behaviour, for when gymnasium is not importable."""

    metadata = {}
    spec = None
    render_mode = None
    closed = False
    _np_random = None
    _np_random_seed = None

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._np_random, self._np_random_seed = np_random(seed)

    def close(self, **kwargs):
        if self.closed:
            return
        self.close_extras(**kwargs)
        self.closed = True

    def close_extras(self, **kwargs):
        pass

    np_random = _EnvBase.np_random
    np_random_seed = _EnvBase.np_random_seed

    @property
    def unwrapped(self):
        return self

    def __repr__(self):
        if self.spec is None:
            return f"{type(self).__name__}(num_envs={self.num_envs})"
        return f"{type(self).__name__}({self.spec.id}, num_envs={self.num_envs})"


class _EnvSpec:
    """gymnasium.envs.registration.EnvSpec's fields and make(), for when gymnasium is not
    importable; make(**kwargs) builds an env of the spec's kwargs updated by kwargs."""

    def __init__(self, id, entry_point, max_episode_steps, kwargs):
        self.id = id
        self.entry_point = entry_point
        self.reward_threshold = None
        self.nondeterministic = False
        self.max_episode_steps = max_episode_steps
        self.order_enforce = True
        self.disable_env_checker = False
        self.kwargs = kwargs
        self.namespace, self.name, self.version = None, id, None
        self.additional_wrappers = ()
        self.vector_entry_point = None

    def make(self, **kwargs):
        module, _, attr = self.entry_point.partition(":")
        import importlib

        return getattr(importlib.import_module(module), attr)(**{**self.kwargs, **kwargs})

    def __repr__(self):
        return f"EnvSpec(id={self.id!r}, max_episode_steps={self.max_episode_steps})"


if gym is not None:  # pragma: no cover - depends on the machine
    Env = gym.Env
    VectorEnv = gym.vector.VectorEnv
    EnvSpec = gym.envs.registration.EnvSpec
    SAME_STEP = gym.vector.AutoresetMode.SAME_STEP if hasattr(gym.vector, "AutoresetMode") else "same-step"
else:
    Env = _EnvBase
    VectorEnv = _VectorEnvBase
    EnvSpec = _EnvSpec
    SAME_STEP = "same-step"


def env_spec(name, max_steps, kwargs, vector=False):
    """The spec of an lfgen env (entry point lfgen:make) or VectorEnv (vector entry point
    lfgen:VectorEnv), with the kwargs that rebuild it."""
    if gym is not None:  # pragma: no cover - depends on the machine
        spec = EnvSpec(id=name, entry_point="lfgen:make", max_episode_steps=max_steps, kwargs=kwargs)
    else:
        spec = EnvSpec(name, "lfgen:make", max_steps, kwargs)
    if vector:
        spec.vector_entry_point = "lfgen:VectorEnv"
    return spec
