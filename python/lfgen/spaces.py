"""Observation and action spaces with Gymnasium's behaviour.

Where the ``gymnasium`` package is importable, :func:`discrete`, :func:`box`, :func:`dict_space`
and :func:`batch` return ``gymnasium.spaces`` objects, so that lfgen's envs pass Gymnasium's
checks. Otherwise they return the classes below, written from Gymnasium 1.x's
gymnasium/spaces/*.py: the same attributes (``n``, ``start``, ``shape``, ``low``, ``high``,
``dtype``, ``nvec``, ``spaces``, ``np_random``), the same ``seed()`` return values (the int seed;
a dict of them for Dict, which also takes a dict of seeds), ``sample(mask=..., probability=...)``,
``contains()``, Dict as a Mapping of its keys (sorted, as Gymnasium sorts a plain dict's), and
the same draws as Gymnasium's for the same seed. What they leave out: Tuple, MultiBinary, Text,
Graph, Sequence and OneOf (no lfgen env uses them), to_jsonable/from_jsonable, flatten support
(``is_np_flattenable``), and the logger's warnings (``contains`` of a list does not warn).
Invalid masks and probabilities fail assertions, as Gymnasium's do; a bad seed raises
lfgen.Error where Gymnasium raises gymnasium.error.Error.
"""
import copy

import numpy as np

from ._gymnasium import gym as _gym
from ._gymnasium import np_random as _np_random

HAVE_GYMNASIUM = _gym is not None


class Space:
    """Base of the fallback spaces, as gymnasium.spaces.Space: a lazily seeded Generator."""

    def __init__(self, shape=None, dtype=None, seed=None):
        self._shape = None if shape is None else tuple(shape)
        self.dtype = None if dtype is None else np.dtype(dtype)
        self._np_random = None
        if seed is not None:
            if isinstance(seed, np.random.Generator):
                self._np_random = seed
            else:
                self.seed(seed)

    @property
    def shape(self):
        return self._shape

    @property
    def np_random(self):
        if self._np_random is None:
            self.seed()
        if self._np_random is None:
            self._np_random, _ = _np_random()
        return self._np_random

    def seed(self, seed=None):
        """Seeds sample(); returns the seed (drawn from entropy for None), as Gymnasium's."""
        self._np_random, used = _np_random(seed)
        return used

    def sample(self, mask=None, probability=None):
        raise NotImplementedError

    def contains(self, x):
        raise NotImplementedError

    def __contains__(self, x):
        return self.contains(x)


def _check_one_of(mask, probability):
    if mask is not None and probability is not None:
        raise ValueError(
            f"Only one of `mask` or `probability` can be provided, actual values: mask={mask}, "
            f"probability={probability}"
        )


def _masked_choice(rng, sub_mask, n, start, kind):
    """One draw of 0..n-1 (+ start) under a 0/1 mask or a probability vector, as Gymnasium's
    Discrete and MultiDiscrete draw them."""
    assert isinstance(sub_mask, np.ndarray), f"Expects the {kind} to be np.ndarray, actual type: {type(sub_mask)}"
    assert sub_mask.shape == (n,), f"Expects the {kind} shape to be {(int(n),)}, actual shape: {sub_mask.shape}"
    if kind == "mask":
        assert sub_mask.dtype == np.int8, f"Expects the mask dtype to be np.int8, actual dtype: {sub_mask.dtype}"
        valid = sub_mask == 1
        assert np.all(np.logical_or(sub_mask == 0, valid)), f"All mask values must be 0 or 1, actual: {sub_mask}"
        return rng.choice(np.where(valid)[0]) + start if np.any(valid) else start
    assert sub_mask.dtype == np.float64, f"Expects the probability dtype to be np.float64, actual dtype: {sub_mask.dtype}"
    assert np.all(np.logical_and(sub_mask >= 0, sub_mask <= 1)), f"All probabilities must be in [0, 1], actual: {sub_mask}"
    assert np.isclose(np.sum(sub_mask), 1), f"The probabilities must sum to 1, actual sum: {np.sum(sub_mask)}"
    return None


class Discrete(Space):
    """The integers start .. start + n - 1 (lfgen's Discrete action spaces have start 0)."""

    def __init__(self, n, seed=None, start=0, dtype=np.int64):
        if not np.issubdtype(type(n), np.integer):
            raise TypeError(f"Expects `n` to be an integer, actual dtype: {type(n)}")
        if n <= 0:
            raise ValueError(f"n (counts) have to be positive, actual value: {n}")
        self.dtype = np.dtype(dtype)
        self.n = self.dtype.type(n)
        self.start = self.dtype.type(start)
        super().__init__((), self.dtype, seed)

    def sample(self, mask=None, probability=None):
        """A uniform draw; with ``mask`` (int8 of shape (n,), 1 = allowed) among the allowed
        (``start`` if none is), with ``probability`` (float64 of shape (n,)) by those weights."""
        _check_one_of(mask, probability)
        if mask is not None:
            return self.dtype.type(_masked_choice(self.np_random, mask, self.n, self.start, "mask"))
        if probability is not None:
            _masked_choice(self.np_random, probability, self.n, self.start, "probability")
            return self.start + self.np_random.choice(np.arange(self.n, dtype=self.dtype), p=probability)
        return self.start + self.np_random.integers(self.n, dtype=self.dtype.type)

    def contains(self, x):
        if isinstance(x, int):
            info = np.iinfo(self.dtype)
            if not info.min <= x <= info.max:
                return False
            as_np = self.dtype.type(x)
        elif isinstance(x, (np.generic, np.ndarray)) and np.issubdtype(x.dtype, np.integer) and x.shape == ():
            as_np = x
        else:
            return False
        inside = int(self.start) <= int(as_np) < int(self.start) + int(self.n)
        return bool(inside and np.can_cast(as_np.dtype, self.dtype))

    def __repr__(self):
        info = [str(self.n)]
        if self.start != 0:
            info.append(f"start={self.start}")
        if self.dtype != np.int64:
            info.append(f"dtype={self.dtype}")
        return f"Discrete({', '.join(info)})"

    def __eq__(self, other):
        return (
            isinstance(other, Discrete)
            and self.n == other.n
            and self.start == other.start
            and self.dtype == other.dtype
        )


def _short_repr(a):
    return str(a.min()) if a.size > 0 and a.min() == a.max() else str(a)


class Box(Space):
    """A box of numbers (float32 in lfgen) with per-element bounds ``low`` and ``high``."""

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        dtype = np.dtype(dtype)
        if shape is not None:
            shape = tuple(int(d) for d in shape)
        elif isinstance(low, np.ndarray):
            shape = low.shape
        elif isinstance(high, np.ndarray):
            shape = high.shape
        else:
            shape = (1,)
        low64 = np.broadcast_to(np.asarray(low, dtype=np.float64), shape)
        high64 = np.broadcast_to(np.asarray(high, dtype=np.float64), shape)
        if np.any(np.isnan(low64)) or np.any(np.isnan(high64)):
            raise ValueError(f"No Box bound can be NaN, low={low}, high={high}")
        self.bounded_below = -np.inf < low64
        self.bounded_above = high64 < np.inf
        self.low = low64.astype(dtype)
        self.high = high64.astype(dtype)
        if np.any(self.low > self.high):
            raise ValueError(f"Box all low values must be <= high, low={self.low}, high={self.high}")
        super().__init__(shape, dtype, seed)

    def is_bounded(self, manner="both"):
        below, above = bool(np.all(self.bounded_below)), bool(np.all(self.bounded_above))
        if manner == "both":
            return below and above
        if manner == "below":
            return below
        if manner == "above":
            return above
        raise ValueError(f"manner is not in {{'below', 'above', 'both'}}, actual value: {manner}")

    def sample(self, mask=None, probability=None):
        """Uniform in bounded coordinates, shifted exponential in half-bounded, normal in
        unbounded ones (Gymnasium's draws); masks are not supported (lfgen.Error)."""
        if mask is not None or probability is not None:
            from ._lfgen import Error

            raise Error("Box.sample cannot be given a mask or a probability, as Gymnasium's")
        high = self.high if self.dtype.kind == "f" else self.high.astype("int64") + 1
        sample = np.empty(self.shape)
        unbounded = ~self.bounded_below & ~self.bounded_above
        upp_bounded = ~self.bounded_below & self.bounded_above
        low_bounded = self.bounded_below & ~self.bounded_above
        bounded = self.bounded_below & self.bounded_above
        rng = self.np_random
        sample[unbounded] = rng.normal(size=unbounded[unbounded].shape)
        sample[low_bounded] = rng.exponential(size=low_bounded[low_bounded].shape) + self.low[low_bounded]
        sample[upp_bounded] = -rng.exponential(size=upp_bounded[upp_bounded].shape) + high[upp_bounded]
        sample[bounded] = rng.uniform(low=self.low[bounded], high=high[bounded], size=bounded[bounded].shape)
        if self.dtype.kind in "iub":
            sample = np.floor(sample)
            info = np.iinfo(self.dtype) if self.dtype.kind != "b" else None
            if info is not None:
                sample = sample.clip(info.min + (2 if self.dtype.kind == "i" else 0),
                                     info.max - (2 if self.dtype.kind == "i" else 0))
        sample = sample.astype(self.dtype)
        if self.dtype == np.int64:
            sample = sample.clip(min=self.low, max=self.high)
        return sample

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
        return f"Box({_short_repr(self.low)}, {_short_repr(self.high)}, {self.shape}, {self.dtype})"

    def __eq__(self, other):
        return (
            isinstance(other, Box)
            and self.shape == other.shape
            and self.dtype == other.dtype
            and np.allclose(self.low, other.low)
            and np.allclose(self.high, other.high)
        )


class MultiDiscrete(Space):
    """One Discrete per element: element i takes start[i] .. start[i] + nvec[i] - 1 (a batch of
    Discrete actions)."""

    def __init__(self, nvec, dtype=np.int64, seed=None, start=None):
        self.dtype = np.dtype(dtype)
        self.nvec = np.array(nvec, dtype=self.dtype, copy=True)
        self.start = (np.zeros(self.nvec.shape, dtype=self.dtype) if start is None
                      else np.array(start, dtype=self.dtype, copy=True))
        if self.start.shape != self.nvec.shape:
            raise ValueError(f"start and nvec (counts) should have the same shape, got {self.start.shape} and {self.nvec.shape}")
        if not (self.nvec > 0).all():
            raise ValueError("nvec (counts) have to be positive")
        super().__init__(self.nvec.shape, self.dtype, seed)

    def sample(self, mask=None, probability=None):
        """A uniform draw per element; ``mask`` / ``probability``: a tuple of one per element,
        each as Discrete.sample takes it."""
        _check_one_of(mask, probability)
        given, kind = (mask, "mask") if mask is not None else (probability, "probability")
        if given is None:
            return (self.np_random.random(self.nvec.shape) * self.nvec).astype(self.dtype) + self.start
        assert isinstance(given, tuple) and len(given) == len(self.nvec), (
            f"Expects the {kind} to be a tuple of {len(self.nvec)} arrays, actual: {type(given)}"
        )
        out = []
        for sub, n, start in zip(given, self.nvec, self.start):
            if kind == "mask":
                out.append(_masked_choice(self.np_random, sub, n, start, "mask"))
            else:
                _masked_choice(self.np_random, sub, n, start, "probability")
                valid = np.logical_and(sub > 0, sub <= 1)
                out.append(self.np_random.choice(np.where(valid)[0], p=(sub / np.sum(sub))[valid]) + start)
        return np.array(out, dtype=self.dtype)

    def contains(self, x):
        if isinstance(x, (list, tuple)):
            x = np.array(x)
        return bool(
            isinstance(x, np.ndarray)
            and x.shape == self.shape
            and np.can_cast(x.dtype, self.dtype)
            and np.all(self.start <= x)
            and np.all(x <= self.start + (self.nvec - 1))
        )

    def __repr__(self):
        if np.any(self.start != 0):
            return f"MultiDiscrete({self.nvec}, start={self.start})"
        return f"MultiDiscrete({self.nvec})"

    def __eq__(self, other):
        return (
            isinstance(other, MultiDiscrete)
            and self.dtype == other.dtype
            and self.shape == other.shape
            and np.all(self.nvec == other.nvec)
            and np.all(self.start == other.start)
        )


class Dict(Space):
    """A dict of named spaces (the goal-conditioned envs' observation space): a Mapping of its
    keys, sorted where given as a plain dict, as Gymnasium's."""

    def __init__(self, spaces=None, seed=None, **spaces_kwargs):
        spaces = {} if spaces is None else spaces
        try:
            items = dict(sorted(spaces.items())) if isinstance(spaces, dict) else dict(spaces)
        except TypeError:
            items = dict(spaces.items())
        for key, space in spaces_kwargs.items():
            if key in items:
                raise ValueError(f"Dict space keyword '{key}' already exists in the spaces dictionary.")
            items[key] = space
        for key, space in items.items():
            if not isinstance(space, Space):
                raise TypeError(f"Dict space element is not an instance of Space: key='{key}', space={space}")
        self.spaces = items
        super().__init__(None, None, seed)

    def seed(self, seed=None):
        """None: each subspace from entropy; an int: seeds drawn for the subspaces from it; a
        dict {key: seed} with every key. Returns {key: the subspace's seed}."""
        if seed is None:
            return {key: s.seed(None) for key, s in self.spaces.items()}
        if isinstance(seed, int):
            super().seed(seed)
            subseeds = self.np_random.integers(np.iinfo(np.int32).max, size=len(self.spaces))
            return {key: s.seed(int(sub)) for (key, s), sub in zip(self.spaces.items(), subseeds)}
        if isinstance(seed, dict):
            if seed.keys() != self.spaces.keys():
                raise ValueError(f"The seed keys: {seed.keys()} are not identical to space keys: {self.spaces.keys()}")
            return {key: self.spaces[key].seed(seed[key]) for key in seed}
        raise TypeError(f"Expected seed type: dict, int or None, actual type: {type(seed)}")

    def sample(self, mask=None, probability=None):
        _check_one_of(mask, probability)
        for given, kind in ((mask, "mask"), (probability, "probability")):
            if given is not None:
                assert isinstance(given, dict) and given.keys() == self.spaces.keys(), (
                    f"Expected the sample {kind} to be a dict with the space's keys, actual: {given!r}"
                )
                return {k: s.sample(**{kind: given[k]}) for k, s in self.spaces.items()}
        return {k: s.sample() for k, s in self.spaces.items()}

    def contains(self, x):
        if isinstance(x, dict) and x.keys() == self.spaces.keys():
            return all(x[key] in self.spaces[key] for key in self.spaces)
        return False

    def __getitem__(self, key):
        return self.spaces[key]

    def __setitem__(self, key, value):
        if not isinstance(value, Space):
            raise TypeError(f"Trying to set {key} to Dict space with value that is not a space, actual type: {type(value)}")
        self.spaces[key] = value

    def __iter__(self):
        yield from self.spaces

    def __len__(self):
        return len(self.spaces)

    def keys(self):
        return self.spaces.keys()

    def values(self):
        return self.spaces.values()

    def items(self):
        return self.spaces.items()

    def get(self, key, default=None):
        return self.spaces.get(key, default)

    def __repr__(self):
        return "Dict(" + ", ".join(f"{k!r}: {s}" for k, s in self.spaces.items()) + ")"

    def __eq__(self, other):
        return isinstance(other, Dict) and self.spaces == other.spaces


def discrete(n):
    """Discrete(n): gymnasium's where importable."""
    return _gym.spaces.Discrete(int(n)) if _gym else Discrete(int(n))


def box(low, high, shape):
    """A float32 Box: gymnasium's where importable."""
    low = np.asarray(low, dtype=np.float32).reshape(shape)
    high = np.asarray(high, dtype=np.float32).reshape(shape)
    if _gym:
        return _gym.spaces.Box(low, high, shape=tuple(shape), dtype=np.float32)
    return Box(low, high, shape=tuple(shape))


def dict_space(spaces):
    """A Dict space (keys sorted, as Gymnasium's): gymnasium's where importable."""
    return _gym.spaces.Dict(spaces) if _gym else Dict(spaces)


def batch(space, n):
    """The space of n stacked elements of `space`, as gymnasium.vector.utils.batch_space: its
    Generator a copy of the space's."""
    if _gym:
        return _gym.vector.utils.batch_space(space, n)
    return _batch(space, n)


def _batch(space, n):
    """batch() of the fallback spaces."""
    rng = copy.deepcopy(space.np_random)
    if isinstance(space, Discrete):
        return MultiDiscrete(np.full((n,), space.n, dtype=space.dtype), dtype=space.dtype, seed=rng,
                             start=np.full((n,), space.start, dtype=space.dtype))
    if isinstance(space, Box):
        repeats = (n,) + (1,) * space.low.ndim
        return Box(np.tile(space.low, repeats), np.tile(space.high, repeats), dtype=space.dtype, seed=rng)
    raise TypeError(f"cannot batch {space!r}")


def from_core(d):
    """The space of a C++ space description {"kind", "n" | "shape", "low", "high"}."""
    if d["kind"] == "discrete":
        return discrete(d["n"])
    return box(d["low"], d["high"], tuple(d["shape"]))
