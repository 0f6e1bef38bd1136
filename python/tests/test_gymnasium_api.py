"""What a Gymnasium user's code relies on (issue 23): GoalEnv's compute_* agreeing with step(),
entropy seeding and reset() continuing the stream, actions of the wrong shape and seeds out of
range refused, Box actions clipped, the fallback classes' Gymnasium surface, pickling and
copying mid-episode, and VectorEnv's per-step info."""
import copy
import pickle

import numpy as np
import pytest

import lfgen
from conftest import CRAFTER, PICK_PLACE

NAVIGATE = {  # a small arena where a random walk often faces the tree: frequent successes
    "goal": "navigate",
    "objects": {"arena": {"class": "wall", "width": 5, "height": 5}, "trees": {"class": "tree", "count": 1}},
}


@pytest.mark.parametrize("fidelity, max_steps", [("hf", 12), ("lf", 6)])
def test_goal_env_compute_terminated_and_truncated_agree_with_step(fidelity, max_steps):
    env = lfgen.make(PICK_PLACE, fidelity, max_steps=max_steps)
    env.action_space.seed(3)
    obs, _ = env.reset(seed=1)
    rows, ends = [], {"terminated": 0, "truncated": 0}
    for _ in range(4 * max_steps):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        ag, dg = obs["achieved_goal"], obs["desired_goal"]
        assert reward == env.compute_reward(ag, dg, info)
        assert env.compute_terminated(ag, dg, info) is terminated
        assert env.compute_truncated(ag, dg, info) is truncated
        rows.append((ag, dg, info, terminated, truncated))
        if terminated or truncated:
            ends["terminated" if terminated else "truncated"] += 1
            obs, _ = env.reset()
    assert ends["truncated"] >= 1  # the time limit was reached and agreed on
    if fidelity == "hf":
        assert ends["terminated"] == 0  # the HF env never terminates, whatever the goals
    # Batched, with the infos as a list of step infos (as HER code passes them) or as a dict of
    # arrays (a vector env's): the same flags.
    AG = np.stack([r[0] for r in rows])
    DG = np.stack([r[1] for r in rows])
    infos = [r[2] for r in rows]
    term, trunc = [r[3] for r in rows], [r[4] for r in rows]
    assert env.compute_terminated(AG, DG, infos).tolist() == term
    assert env.compute_truncated(AG, DG, infos).tolist() == trunc
    batched = {"episode_steps": np.array([i["episode_steps"] for i in infos])}
    assert env.compute_truncated(AG, DG, batched).tolist() == trunc
    # Without step infos (relabelled goals of unknown steps), nothing is truncated.
    assert not env.compute_truncated(AG, DG, {}).any()


def test_unseeded_envs_seed_from_entropy_and_seeded_ones_stay_reproducible():
    a, b = lfgen.make(CRAFTER, "lf"), lfgen.make(CRAFTER, "lf")
    assert a.np_random_seed != b.np_random_seed
    # reset(seed=S) seeds np_random as Gymnasium's seeding does.
    a.reset(seed=123)
    ref = np.random.Generator(np.random.PCG64(np.random.SeedSequence(123)))
    assert a.np_random_seed == 123
    assert a.np_random.bit_generator.state == ref.bit_generator.state
    # reset() without a seed does not touch np_random and continues the episodes.
    first = a.reset(seed=9)[0]
    state = copy.deepcopy(a.np_random.bit_generator.state)
    later = [a.reset()[0] for _ in range(3)]
    assert a.np_random.bit_generator.state == state
    assert all(not np.array_equal(first, o) for o in later)
    again = lfgen.make(CRAFTER, "lf")
    assert np.array_equal(again.reset(seed=9)[0], first)
    assert all(np.array_equal(again.reset()[0], o) for o in later)


def test_vector_env_reset_without_a_seed_continues_each_envs_stream():
    n, seed = 3, 4
    vec = lfgen.VectorEnv(CRAFTER, "lf", num_envs=n, seed=seed)
    first, _ = vec.reset()  # the constructor's seed: episode 0 of every env
    second, _ = vec.reset()  # episode 1: not the same episodes again
    third, _ = vec.reset()
    assert not np.array_equal(first, second) and not np.array_equal(second, third)
    for i in range(n):
        single = lfgen.make(CRAFTER, "lf")
        np.testing.assert_array_equal(single.reset(seed=lfgen.derive_seed(seed, i))[0], first[i])
        np.testing.assert_array_equal(single.reset()[0], second[i])
        np.testing.assert_array_equal(single.reset()[0], third[i])
    # Reproducible where seeded: reset(seed=S) starts over, and the same calls give the same.
    np.testing.assert_array_equal(vec.reset(seed=seed)[0], first)
    np.testing.assert_array_equal(vec.reset()[0], second)
    assert vec.np_random_seed == seed
    # Unseeded batches differ from each other.
    u, v = lfgen.VectorEnv(CRAFTER, "lf", num_envs=n), lfgen.VectorEnv(CRAFTER, "lf", num_envs=n)
    assert not np.array_equal(np.stack([u.reset()[0] for _ in range(2)]), np.stack([v.reset()[0] for _ in range(2)]))


def test_actions_of_the_wrong_shape_are_refused():
    grid = lfgen.make(CRAFTER, "lf", seed=0)
    grid.reset()
    for bad in (np.array([1]), [1], np.array([[1]]), "left"):
        with pytest.raises(lfgen.Error, match="one integer"):
            grid.step(bad)
    for good in (1, np.int64(1), np.int32(1), np.array(1)):
        grid.step(good)
    arm = lfgen.make(PICK_PLACE, "hf", seed=0)
    arm.reset()
    for bad in (np.zeros((1, 4)), np.zeros((2, 2)), np.zeros(5), 0.0):
        with pytest.raises(lfgen.Error, match=r"shape \(4,\)"):
            arm.step(bad)
    arm.step([0.0, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError):  # lfgen.Error is a ValueError, as Gymnasium-Robotics' refusal
        arm.step(np.zeros((1, 4)))


def test_vector_box_actions_are_clipped_and_non_finite_ones_refused():
    a = lfgen.VectorEnv(PICK_PLACE, "hf", num_envs=2, seed=0)
    b = lfgen.VectorEnv(PICK_PLACE, "hf", num_envs=2, seed=0)
    big = np.array([[5.0, -5.0, 0.5, 2.0], [0.1, 0.2, -9.0, 0.0]], dtype=np.float32)
    space = a.single_action_space
    np.testing.assert_array_equal(a.step(big)[0], b.step(np.clip(big, space.low, space.high))[0])
    bad = big.copy()
    bad[1, 2] = np.nan
    with pytest.raises(lfgen.Error, match=r"actions\[1\].*finite"):
        a.step(bad)
    assert a.total_steps == 2  # the refused batch stepped nothing


def test_seeds_outside_64_bits_are_refused_with_lfgen_error():
    assert issubclass(lfgen.Error, ValueError)
    env = lfgen.make(CRAFTER, "lf")
    for bad in (2**64 + 1, 2**64, -1, 1.5, True, "3"):
        with pytest.raises(lfgen.Error, match="seed"):
            env.reset(seed=bad)
    env.reset(seed=2**64 - 1)
    with pytest.raises(lfgen.Error, match="seed"):
        lfgen.make(CRAFTER, "lf", seed=2**64 + 1)
    with pytest.raises(lfgen.Error, match="seed"):
        lfgen.VectorEnv(CRAFTER, "lf", num_envs=2, seed=2**64 + 1)
    vec = lfgen.VectorEnv(CRAFTER, "lf", num_envs=2)
    with pytest.raises(lfgen.Error, match="seed"):
        vec.reset(seed=2**64 + 1)


def test_env_names_lists_the_registered_envs():
    names = lfgen.env_names()
    assert isinstance(names, list) and all(isinstance(n, str) for n in names)
    assert {"crafter_grid", "crafter_turtlebot", "pick_place_grid", "panda_pick_place"} <= set(names)


def test_step_before_the_first_reset_says_so():
    for spec, fidelity in ((CRAFTER, "lf"), (PICK_PLACE, "hf")):
        env = lfgen.make(spec, fidelity)
        with pytest.raises(lfgen.Error, match="before the first reset"):
            env.step(env.action_space.sample())


def test_env_has_gymnasiums_surface():
    env = lfgen.make(CRAFTER, "lf", seed=7, max_steps=9)
    assert env.unwrapped is env
    assert isinstance(env.np_random, np.random.Generator)
    env.reset()
    assert env.np_random_seed == 7  # make's seed acts as reset(seed=7)
    env.np_random = np.random.default_rng(1)
    assert env.np_random_seed == -1
    with lfgen.make(CRAFTER, "lf") as inside:
        assert isinstance(inside, lfgen.Env)
    assert env.get_wrapper_attr("env_name") == "crafter_grid" and env.has_wrapper_attr("task")
    assert env.set_wrapper_attr("note", 1) and env.note == 1
    assert not env.set_wrapper_attr("absent", 1, force=False)
    assert str(env) == f"<{type(env).__name__}<{env.spec.id}>>"
    # spec.make() rebuilds the env from spec.kwargs, the seed included.
    assert env.spec.kwargs["seed"] == 7 and env.spec.kwargs["max_steps"] == 9
    other = env.spec.make()  # wrapped by gymnasium.make where gymnasium is importable
    assert other.unwrapped.max_episode_steps == 9 and other.unwrapped.spec.kwargs["seed"] == 7
    np.testing.assert_array_equal(other.reset()[0], lfgen.make(CRAFTER, "lf", seed=7, max_steps=9).reset()[0])
    assert env.spec.make(render_mode="rgb_array").unwrapped.render_mode == "rgb_array"
    assert lfgen.make(CRAFTER, "lf", task=lfgen.Task(NAVIGATE)).spec.kwargs["task"] == lfgen.Task(NAVIGATE).to_dict()


def test_spaces_seed_and_sample_as_gymnasiums():
    env = lfgen.make(CRAFTER, "lf")
    d = env.action_space
    assert d.seed(123) == 123 and isinstance(d.seed(5), int)
    assert isinstance(d.seed(None), int)  # the entropy it drew
    d.seed(3)
    ref = np.random.Generator(np.random.PCG64(np.random.SeedSequence(3)))
    assert d.sample() == ref.integers(5)  # Gymnasium's draw for the same seed
    mask = np.array([0, 0, 1, 0, 0], dtype=np.int8)
    assert {int(d.sample(mask=mask)) for _ in range(20)} == {2}
    assert d.sample(mask=np.zeros(5, dtype=np.int8)) == d.start
    p = np.array([0, 0.5, 0, 0.5, 0], dtype=np.float64)
    assert {int(d.sample(probability=p)) for _ in range(40)} == {1, 3}
    with pytest.raises(ValueError):
        d.sample(mask=mask, probability=p)
    goal = lfgen.make(PICK_PLACE, "hf").observation_space
    assert list(goal) == ["achieved_goal", "desired_goal", "observation"] and len(goal) == 3
    assert [k for k, _ in goal.items()] == list(goal.keys())
    # An int seeds a Generator that draws one seed per subspace, as Gymnasium's Dict does.
    subseeds = np.random.Generator(np.random.PCG64(np.random.SeedSequence(5))).integers(
        np.iinfo(np.int32).max, size=3)
    assert goal.seed(5) == {k: int(s) for k, s in zip(goal, subseeds)}
    given = {"achieved_goal": 1, "desired_goal": 2, "observation": 3}
    assert goal.seed(given) == given
    x = goal.sample()
    assert goal.contains(x) and x in goal
    np.testing.assert_array_equal(x["observation"], _sample_with(goal["observation"], 3))
    vec = lfgen.VectorEnv(CRAFTER, "lf", num_envs=3)
    masks = tuple(np.array([1, 0, 0, 0, 0], dtype=np.int8) for _ in range(3))
    assert vec.action_space.sample(mask=masks).tolist() == [0, 0, 0]


def _sample_with(space, seed):
    space.seed(seed)
    return space.sample()


def test_vector_env_has_gymnasiums_surface():
    with lfgen.VectorEnv(CRAFTER, "lf", num_envs=2, seed=1, render_mode="rgb_array") as vec:
        assert vec.unwrapped is vec and isinstance(vec.np_random, np.random.Generator)
        vec.reset()
        assert vec.np_random_seed == 1
        pictures = vec.render()
        assert isinstance(pictures, tuple) and len(pictures) == 2
        assert all(p.dtype == np.uint8 and p.ndim == 3 and p.shape[2] == 3 for p in pictures)
        assert vec.spec.kwargs["num_envs"] == 2 and vec.spec.kwargs["seed"] == 1
        twin = lfgen.VectorEnv(**vec.spec.kwargs)
        np.testing.assert_array_equal(twin.reset()[0], lfgen.VectorEnv(CRAFTER, "lf", num_envs=2, seed=1).reset()[0])
    assert vec.closed
    vec.close()  # twice is fine


CASES = [(CRAFTER, "lf", 30), (CRAFTER, "hf", 40), (PICK_PLACE, "lf", 20), (PICK_PLACE, "hf", 25)]


def _same(a, b):
    if isinstance(a, dict):
        assert a.keys() == b.keys()
        for k in a:
            _same(a[k], b[k])
    else:
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("spec, fidelity, steps", CASES)
@pytest.mark.parametrize("how", ["pickle", "deepcopy"])
def test_envs_pickle_and_copy_mid_episode_exactly(spec, fidelity, steps, how):
    duplicate = (lambda e: pickle.loads(pickle.dumps(e))) if how == "pickle" else copy.deepcopy
    env = lfgen.make(spec, fidelity, seed=5)
    env.action_space.seed(0)
    fresh = duplicate(env)  # before any reset
    _same(fresh.reset()[0], env.reset()[0])
    taken = 0
    while taken < steps:
        *_, terminated, truncated, _ = env.step(env.action_space.sample())
        taken += 1
        if terminated or truncated:
            env.reset()
    twin = duplicate(env)
    assert twin.state() == env.state() and twin.episode_steps == env.episode_steps
    assert twin.np_random.bit_generator.state == env.np_random.bit_generator.state
    assert twin.action_space.np_random.bit_generator.state == env.action_space.np_random.bit_generator.state
    # Both go on alike, through the episode's end and the next reset (the stream continues).
    for _ in range(env.max_episode_steps + 3):
        a = env.action_space.sample()
        assert twin.action_space.contains(a)
        out_a, out_b = env.step(a), twin.step(a)
        _same(out_a[0], out_b[0])
        assert out_a[1:] == out_b[1:]
        if out_a[2] or out_a[3]:
            _same(env.reset()[0], twin.reset()[0])
    # A copy is independent of its original.
    env.step(env.action_space.sample())
    assert twin.episode_steps != env.episode_steps or twin.state() != env.state()


VEC_CASES = [(CRAFTER, "lf", 3, 17, {"max_steps": 7}), (CRAFTER, "hf", 2, 30, {}),
             (PICK_PLACE, "lf", 2, 25, {"max_steps": 9}), (PICK_PLACE, "hf", 2, 12, {})]


@pytest.mark.parametrize("spec, fidelity, n, steps, options", VEC_CASES)
@pytest.mark.parametrize("how", ["pickle", "deepcopy"])
def test_vector_envs_pickle_and_copy_mid_episode_exactly(spec, fidelity, n, steps, options, how):
    duplicate = (lambda e: pickle.loads(pickle.dumps(e))) if how == "pickle" else copy.deepcopy
    vec = lfgen.VectorEnv(spec, fidelity, num_envs=n, **options)  # unseeded: an entropy seed
    fresh = duplicate(vec)  # before any reset: the same first reset
    np.testing.assert_array_equal(fresh.reset()[0], vec.reset()[0])
    vec.action_space.seed(1)
    ended = 0
    for _ in range(steps):  # past episode ends (7-step and 9-step episodes)
        *_, term, trunc, _ = vec.step(vec.action_space.sample())
        ended += int(np.sum(term | trunc))
    assert ended > 0 or fidelity == "hf"
    twin = duplicate(vec)
    assert twin.total_steps == vec.total_steps and twin.num_envs == n
    assert twin.np_random.bit_generator.state == vec.np_random.bit_generator.state
    assert twin.action_space.np_random.bit_generator.state == vec.action_space.np_random.bit_generator.state
    # The copy goes on exactly as the original: observations, rewards, flags, infos, through
    # episode ends and a reset() that continues every env's stream.
    for t in range(40):
        if t == 30:
            np.testing.assert_array_equal(vec.reset()[0], twin.reset()[0])
        a = vec.action_space.sample()
        out_a, out_b = vec.step(a), twin.step(a)
        for x, y in zip(out_a[:4], out_b[:4]):
            np.testing.assert_array_equal(x, y)
        assert out_a[4].keys() == out_b[4].keys()
        for k in ("success", "_success", "_final_obs"):
            if k in out_a[4]:
                np.testing.assert_array_equal(out_a[4][k], out_b[4][k])
        if "episode" in out_a[4]:
            for k in ("r", "l", "success"):
                np.testing.assert_array_equal(out_a[4]["episode"][k], out_b[4]["episode"][k])
    # A copy is independent of its original.
    vec.step(vec.action_space.sample())
    assert twin.total_steps == vec.total_steps - n


def test_vector_env_copies_are_independent_and_keep_the_views_read_only():
    vec = lfgen.VectorEnv(CRAFTER, "lf", num_envs=2, seed=3, copy=False)
    vec.reset()
    vec.step(np.array([1, 2]))
    twin = copy.deepcopy(vec)
    obs, *_ = twin.step(np.array([3, 3]))
    assert not obs.flags.writeable
    assert not np.shares_memory(obs, vec.step(np.array([3, 3]))[0])


def test_a_copy_of_an_ended_episode_still_refuses_to_step():
    env = lfgen.make(CRAFTER, "lf", seed=0, max_steps=3)
    env.reset()
    for _ in range(3):
        env.step(1)
    twin = copy.deepcopy(env)
    with pytest.raises(lfgen.Error, match="reset"):
        twin.step(1)
    twin.reset()


def test_vector_info_gives_success_every_step_masked_as_gymnasium():
    n = 4
    vec = lfgen.VectorEnv(CRAFTER, "lf", num_envs=n, seed=2, task=NAVIGATE, max_steps=12)
    singles = [lfgen.make(CRAFTER, "lf", task=NAVIGATE, max_steps=12, seed=lfgen.derive_seed(2, i)) for i in range(n)]
    vec.reset()
    for s in singles:
        s.reset()
    rng = np.random.default_rng(0)
    # Navigate episodes end at success, so a success is always an ended episode's (final_info);
    # the rows of envs that went on hold their step's success, False here.
    seen = {"final_success": 0, "went_on": 0}
    for _ in range(80):
        actions = rng.integers(0, 5, size=n)
        obs, rew, term, trunc, info = vec.step(actions)
        assert info["success"].dtype == np.bool_ and info["_success"].dtype == np.bool_
        np.testing.assert_array_equal(info["_success"], ~(term | trunc))
        ended = term | trunc
        for i, s in enumerate(singles):
            o, r, te, tr, inf = s.step(int(actions[i]))
            if te or tr:
                assert info["_final_obs"][i] and info["final_info"]["_success"][i]
                assert not info["success"][i]  # the ended episode's success is its final info's
                assert info["final_info"]["success"][i] == inf["success"]
                np.testing.assert_array_equal(info["final_obs"][i], o)
                seen["final_success"] += inf["success"]
                s.reset()
            else:
                assert info["success"][i] == inf["success"]
                seen["went_on"] += 1
                if ended.any():
                    assert info["final_obs"][i] is None and not info["final_info"]["success"][i]
                    assert info["episode"]["l"][i] == 0
    assert seen["final_success"] > 0 and seen["went_on"] > 0


def _same_sample(a, b):
    if isinstance(a, dict):
        assert a.keys() == b.keys()
        for k in a:
            _same_sample(a[k], b[k])
        return
    a, b = np.asarray(a), np.asarray(b)
    assert a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b), (a, b)


def test_fallback_spaces_draw_as_gymnasiums_where_gymnasium_is_installed():
    gym = pytest.importorskip("gymnasium")
    from gymnasium.vector.utils import batch_space

    S, G = lfgen.spaces, gym.spaces
    low = np.array([-1, 0, -np.inf, -np.inf], np.float32)
    high = np.array([1, 2, np.inf, 4], np.float32)
    mask = np.array([0, 1, 1, 0, 1], np.int8)
    prob = np.array([0.1, 0.2, 0.3, 0.4, 0.0])
    for seed in (0, 3, 123):
        pairs = [(S.Discrete(5), G.Discrete(5)), (S.Box(low, high), G.Box(low, high)),
                 (S.MultiDiscrete([5, 5, 3]), G.MultiDiscrete([5, 5, 3]))]
        for s, g in pairs:
            assert s.seed(seed) == g.seed(seed) and repr(s) == repr(g)
            for _ in range(5):
                _same_sample(s.sample(), g.sample())
        d, gd = S.Discrete(5, seed=seed), G.Discrete(5, seed=seed)
        md, gmd = S.MultiDiscrete([5, 5], seed=seed), G.MultiDiscrete([5, 5], seed=seed)
        for _ in range(5):
            _same_sample(d.sample(mask=mask), gd.sample(mask=mask))
            _same_sample(d.sample(probability=prob), gd.sample(probability=prob))
            _same_sample(md.sample(mask=(mask, mask)), gmd.sample(mask=(mask, mask)))
            _same_sample(md.sample(probability=(prob, prob)), gmd.sample(probability=(prob, prob)))
        parts = {"observation": (-1, 1, (3,)), "achieved_goal": (-1, 1, (2,)), "desired_goal": (0, 1, (2,))}
        sd = S.Dict({k: S.Box(*v) for k, v in parts.items()})
        gdd = G.Dict({k: G.Box(*v) for k, v in parts.items()})
        assert list(sd) == list(gdd) and repr(sd) == repr(gdd)
        given = {"observation": 1, "achieved_goal": 2, "desired_goal": 3}
        for dict_seed in (seed, given):
            assert sd.seed(dict_seed) == gdd.seed(dict_seed)
            _same_sample(sd.sample(), gdd.sample())
        for single, gsingle in ((S.Discrete(5, seed=seed), G.Discrete(5, seed=seed)),
                                (S.Box(-1, 1, (4,), seed=seed), G.Box(-1, 1, (4,), seed=seed))):
            bs, bg = S._batch(single, 3), batch_space(gsingle, 3)
            assert repr(bs) == repr(bg)
            _same_sample(bs.sample(), bg.sample())
    for v in (2, np.int64(2), np.array(2), 2.0, np.array([2]), 7, -1):
        assert S.Discrete(5).contains(v) == G.Discrete(5).contains(v), v
