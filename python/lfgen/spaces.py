"""Observation and action spaces with Gymnasium's shape.

Where the ``gymnasium`` package is importable, :func:`discrete`, :func:`box` and :func:`dict_space`
return ``gymnasium.spaces`` objects, so that lfgen's envs pass Gymnasium's checks. Otherwise they
return the small classes below, which have the same attributes and methods (``n``, ``shape``,
``low``, ``high``, ``dtype``, ``sample()``, ``contains()``, ``seed()``).
"""
import numpy as np

try:  # pragma: no cover - depends on the machine
    import gymnasium as _gym
except ImportError:  # gymnasium is optional
    _gym = None

HAVE_GYMNASIUM = _gym is not None


class Space:
    """Base of the fallback spaces: a seeded numpy Generator for sample()."""

    def __init__(self, shape, dtype, seed=None):
        self._shape = None if shape is None else tuple(shape)
        self.dtype = None if dtype is None else np.dtype(dtype)
        self._np_random = None
        if seed is not None:
            self.seed(seed)

    @property
    def shape(self):
        return self._shape

    @property
    def np_random(self):
        if self._np_random is None:
            self.seed()
        return self._np_random

    def seed(self, seed=None):
        """Seeds sample(); returns [seed]."""
        self._np_random = np.random.default_rng(seed)
        return [seed]

    def __contains__(self, x):
        return self.contains(x)


class Discrete(Space):
    """Actions 0 .. n-1 (``start`` is always 0 here)."""

    def __init__(self, n, seed=None):
        super().__init__((), np.int64, seed)
        self.n = np.int64(n)
        self.start = np.int64(0)

    def sample(self, mask=None):
        if mask is not None:
            choices = np.flatnonzero(np.asarray(mask, dtype=np.int8))
            return np.int64(self.np_random.choice(choices)) if choices.size else self.start
        return np.int64(self.np_random.integers(self.n))

    def contains(self, x):
        if isinstance(x, (int, np.integer)):
            v = int(x)
        elif isinstance(x, np.ndarray) and x.shape == () and np.issubdtype(x.dtype, np.integer):
            v = int(x)
        else:
            return False
        return 0 <= v < int(self.n)

    def __repr__(self):
        return f"Discrete({int(self.n)})"

    def __eq__(self, other):
        return isinstance(other, Discrete) and other.n == self.n


class Box(Space):
    """A box of float32 values with per-element bounds ``low`` and ``high``."""

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        dtype = np.dtype(dtype)
        if shape is None:
            shape = np.shape(low)
        self.low = np.broadcast_to(np.asarray(low, dtype=dtype), shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=dtype), shape).copy()
        super().__init__(shape, dtype, seed)

    def sample(self, mask=None):
        lo = np.where(np.isfinite(self.low), self.low, -1.0).astype(np.float64)
        hi = np.where(np.isfinite(self.high), self.high, 1.0).astype(np.float64)
        return self.np_random.uniform(lo, hi).astype(self.dtype)

    def contains(self, x):
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (ValueError, TypeError):
                return False
        return bool(
            np.can_cast(x.dtype, self.dtype)
            and x.shape == self.shape
            and np.all(x >= self.low)
            and np.all(x <= self.high)
        )

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    def __eq__(self, other):
        return (
            isinstance(other, Box)
            and other.shape == self.shape
            and np.array_equal(other.low, self.low)
            and np.array_equal(other.high, self.high)
        )


class MultiDiscrete(Space):
    """One Discrete per element: element i takes 0 .. nvec[i]-1 (a batch of Discrete actions)."""

    def __init__(self, nvec, seed=None):
        self.nvec = np.asarray(nvec, dtype=np.int64)
        super().__init__(self.nvec.shape, np.int64, seed)

    def sample(self, mask=None):
        return self.np_random.integers(self.nvec).astype(np.int64)

    def contains(self, x):
        x = np.asarray(x)
        return bool(
            x.shape == self.shape
            and np.issubdtype(x.dtype, np.integer)
            and np.all(x >= 0)
            and np.all(x < self.nvec)
        )

    def __repr__(self):
        return f"MultiDiscrete({self.nvec.tolist()})"


class Dict(Space):
    """A dict of named spaces (the goal-conditioned envs' observation space)."""

    def __init__(self, spaces, seed=None):
        self.spaces = dict(spaces)
        super().__init__(None, None, seed)

    def seed(self, seed=None):
        rng = np.random.default_rng(seed)
        for i, s in enumerate(self.spaces.values()):
            s.seed(None if seed is None else int(rng.integers(2**63)) + i)
        self._np_random = rng
        return [seed]

    def sample(self, mask=None):
        return {k: s.sample() for k, s in self.spaces.items()}

    def contains(self, x):
        return (
            isinstance(x, dict)
            and x.keys() == self.spaces.keys()
            and all(s.contains(x[k]) for k, s in self.spaces.items())
        )

    def __getitem__(self, key):
        return self.spaces[key]

    def keys(self):
        return self.spaces.keys()

    def __repr__(self):
        return "Dict(" + ", ".join(f"{k!r}: {s}" for k, s in self.spaces.items()) + ")"


def discrete(n):
    """Discrete(n): gymnasium's where importable."""
    return _gym.spaces.Discrete(int(n)) if _gym else Discrete(n)


def box(low, high, shape):
    """A float32 Box: gymnasium's where importable."""
    low = np.asarray(low, dtype=np.float32).reshape(shape)
    high = np.asarray(high, dtype=np.float32).reshape(shape)
    if _gym:
        return _gym.spaces.Box(low, high, shape=tuple(shape), dtype=np.float32)
    return Box(low, high, shape=tuple(shape))


def dict_space(spaces):
    """A Dict space (ordered as given): gymnasium's where importable."""
    return _gym.spaces.Dict(spaces) if _gym else Dict(spaces)


def batch(space, n):
    """The space of n stacked elements of `space` (gymnasium.vector.utils.batch_space's shape)."""
    if _gym:
        return _gym.vector.utils.batch_space(space, n)
    if isinstance(space, Discrete):
        return MultiDiscrete(np.full(n, space.n))
    if isinstance(space, Box):
        return Box(np.stack([space.low] * n), np.stack([space.high] * n), shape=(n, *space.shape))
    raise TypeError(f"cannot batch {space!r}")


def from_core(d):
    """The space of a C++ space description {"kind", "n" | "shape", "low", "high"}."""
    if d["kind"] == "discrete":
        return discrete(d["n"])
    return box(d["low"], d["high"], tuple(d["shape"]))
