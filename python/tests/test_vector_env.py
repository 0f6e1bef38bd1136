"""lfgen.VectorEnv: batched shapes, same-step autoreset, seeding, copies and views."""
import threading
import time

import numpy as np
import pytest

import lfgen
from conftest import CRAFTER, PICK_PLACE


def test_shapes_and_dtypes_of_a_batch():
    vec = lfgen.VectorEnv(CRAFTER, "lf", num_envs=8, seed=1)
    assert vec.num_envs == 8
    assert vec.single_observation_space.shape == (35,)
    assert vec.observation_space.shape == (8, 35)
    assert vec.single_action_space.n == 5 and vec.action_space.shape == (8,)
    obs, info = vec.reset(seed=1)
    assert obs.shape == (8, 35) and obs.dtype == np.float32 and info == {}
    actions = vec.action_space.sample()
    assert vec.action_space.contains(actions)
    obs, rew, term, trunc, info = vec.step(actions)
    assert obs.shape == (8, 35) and rew.shape == (8,) and rew.dtype == np.float32
    assert term.shape == trunc.shape == (8,) and term.dtype == trunc.dtype == np.bool_
    grid3d = lfgen.VectorEnv(PICK_PLACE, "lf", num_envs=3)
    assert grid3d.single_action_space.n == 7 and grid3d.observation_space.shape == (3, 17)


def test_rows_are_single_envs_seeded_by_derive_seed_with_same_step_autoreset():
    n, seed, max_steps = 4, 21, 7
    vec = lfgen.VectorEnv(CRAFTER, "lf", num_envs=n, seed=seed, max_steps=max_steps)
    if not lfgen.HAVE_GYMNASIUM:
        assert vec.metadata["autoreset_mode"] == "same-step"
    singles = [lfgen.make(CRAFTER, "lf", max_steps=max_steps) for _ in range(n)]
    episode = [0] * n
    ref = []
    for i, e in enumerate(singles):
        # env i's episode k is seeded derive_seed(derive_seed(seed, i), k)
        e.reset(seed=lfgen.derive_seed(seed, i))
        ref.append(e)
    obs, _ = vec.reset(seed=seed)
    for i in range(n):
        np.testing.assert_array_equal(obs[i], lfgen.make(CRAFTER, "lf", max_steps=max_steps).reset(seed=lfgen.derive_seed(seed, i))[0])
    rng = np.random.default_rng(0)
    ended = 0
    for t in range(3 * max_steps + 2):
        actions = rng.integers(0, 5, size=n)
        obs, rew, term, trunc, info = vec.step(actions)
        for i in range(n):
            o, r, te, tr, inf = ref[i].step(int(actions[i]))
            assert rew[i] == r and term[i] == te and trunc[i] == tr
            if te or tr:
                # Same step: the row already holds the next episode's first observation, the
                # last one of the ended episode is in final_obs.
                assert info["_final_obs"][i] and info["_episode"][i] and info["_final_info"][i]
                assert info["final_info"]["success"][i] == inf["success"]
                np.testing.assert_array_equal(info["final_obs"][i], o)
                assert info["episode"]["l"][i] == ref[i].episode_steps
                o, _ = ref[i].reset()  # continues the derive_seed(S_i, k) sequence
                ended += 1
            elif "_final_obs" in info:
                assert not info["_final_obs"][i] and info["final_obs"][i] is None
            np.testing.assert_array_equal(obs[i], o)
    assert ended >= n * 3  # every env went through three resets
    assert vec.total_steps == n * (3 * max_steps + 2)


def test_same_seed_same_batch_and_reset_seed_starts_over():
    a = lfgen.VectorEnv(CRAFTER, "lf", num_envs=5, seed=3)
    b = lfgen.VectorEnv(CRAFTER, "lf", num_envs=5, seed=3)
    c = lfgen.VectorEnv(CRAFTER, "lf", num_envs=5, seed=4)
    oa, ob, oc = a.reset()[0], b.reset()[0], c.reset()[0]
    assert np.array_equal(oa, ob) and not np.array_equal(oa, oc)
    acts = np.ones(5, dtype=np.int64)
    for _ in range(5):
        a.step(acts)
    assert np.array_equal(a.reset(seed=4)[0], oc)


def test_copy_false_returns_read_only_views_that_change_with_each_step():
    vec = lfgen.VectorEnv(CRAFTER, "lf", num_envs=2, copy=False)
    obs0, _ = vec.reset(seed=0)
    kept = obs0.copy()
    obs1, rew, *_ = vec.step(np.array([2, 2]))
    assert obs1 is obs0  # the same buffer, no copy
    assert not np.array_equal(kept, obs1)
    with pytest.raises(ValueError):
        obs1[0, 0] = 1.0
    copying = lfgen.VectorEnv(CRAFTER, "lf", num_envs=2)
    o0, _ = copying.reset(seed=0)
    o1, *_ = copying.step(np.array([2, 2]))
    assert o1 is not o0 and np.array_equal(o0, kept)


@pytest.mark.parametrize("dtype", [np.int64, np.int32, np.float32, np.float64, np.uint8])
def test_actions_of_any_numeric_dtype(dtype):
    a = lfgen.VectorEnv(CRAFTER, "lf", num_envs=3, seed=2)
    b = lfgen.VectorEnv(CRAFTER, "lf", num_envs=3, seed=2)
    acts = np.array([0, 3, 4])
    assert np.array_equal(a.step(acts)[0], b.step(acts.astype(dtype))[0])
    assert np.array_equal(a.step(acts[::-1])[0], b.step(acts[::-1].astype(dtype))[0])  # strided


def test_a_refused_batch_changes_nothing():
    vec = lfgen.VectorEnv(CRAFTER, "lf", num_envs=3, seed=2)
    before = vec.reset()[0].copy()
    with pytest.raises(lfgen.Error, match=r"actions\[2\]"):
        vec.step(np.array([0, 1, 5]))
    with pytest.raises(lfgen.Error, match=r"shape \(3,\)"):
        vec.step(np.zeros(4, dtype=np.int64))
    with pytest.raises(lfgen.Error, match="numeric"):
        vec.step(np.array(["a", "b", "c"]))
    assert vec.total_steps == 0
    fresh = lfgen.VectorEnv(CRAFTER, "lf", num_envs=3, seed=2)
    acts = np.array([1, 2, 3])
    np.testing.assert_array_equal(vec.step(acts)[0], fresh.step(acts)[0])
    np.testing.assert_array_equal(before, lfgen.VectorEnv(CRAFTER, "lf", num_envs=3, seed=2).reset()[0])


def test_box_action_batches():
    vec = lfgen.VectorEnv(PICK_PLACE, "hf", num_envs=2, seed=0)
    assert vec.action_space.shape == (2, 4)
    obs, *_ = vec.step(np.zeros((2, 4), dtype=np.float32))
    assert obs.shape == (2, vec.single_observation_space.shape[0])
    with pytest.raises(lfgen.Error, match=r"shape \(2, 4\)"):
        vec.step(np.zeros(8, dtype=np.float32))


def test_stepping_releases_the_gil():
    # While a thread steps a batch in C++ for a while, this thread keeps running Python: the
    # longest pause between its ticks is a small part of the C++ call (a held GIL would pause
    # it for the whole call).
    vec = lfgen.VectorEnv(CRAFTER, "hf", num_envs=64, seed=0)
    seconds = []
    t = threading.Thread(target=lambda: seconds.append(vec._native_random_steps(20000)))
    t.start()
    last = time.perf_counter()
    longest = 0.0
    while t.is_alive():
        now = time.perf_counter()
        longest = max(longest, now - last)
        last = now
    t.join()
    assert seconds[0] > 0.05
    assert longest < 0.5 * seconds[0], (longest, seconds[0])


def test_a_gymnasium_vector_env_in_same_step_mode_where_gymnasium_is_installed():
    gym = pytest.importorskip("gymnasium")
    vec = lfgen.VectorEnv(CRAFTER, "lf", num_envs=2)
    assert isinstance(vec, gym.vector.VectorEnv)
    if hasattr(gym.vector, "AutoresetMode"):  # gymnasium >= 1.1
        assert vec.metadata["autoreset_mode"] == gym.vector.AutoresetMode.SAME_STEP
    assert vec.single_observation_space == gym.spaces.Box(
        vec.single_observation_space.low, vec.single_observation_space.high, dtype=np.float32
    )
