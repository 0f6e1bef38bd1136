"""Gymnasium conformance of every registered env and of VectorEnv, without the gymnasium
package (the path `make test` runs here; with gymnasium importable the same checks run on its
classes, and test_env_api.py also runs gymnasium's own check_env).

The checks are those of gymnasium/utils/env_checker.py (check_env) and
gymnasium/utils/passive_env_checker.py, written out here, each named after Gymnasium's function;
where Gymnasium only warns, this test fails. Gymnasium-Robotics' GoalEnv rules
(gymnasium_robotics/core.py) are checked on the goal-conditioned envs, and VectorEnv is checked
against Gymnasium's SyncVectorEnv algorithm in same-step mode (gymnasium/vector/sync_vector_env.py
and VectorEnv._add_info) run over single lfgen envs.
"""
import glob
import inspect
import os
from copy import deepcopy

import numpy as np
import pytest

import lfgen
from conftest import SRC

S = lfgen.spaces
if lfgen.HAVE_GYMNASIUM:  # pragma: no cover - depends on the machine
    import gymnasium as gym

    SPACE, BOX, DISCRETE, MULTI, DICT = (gym.spaces.Space, gym.spaces.Box, gym.spaces.Discrete,
                                         gym.spaces.MultiDiscrete, gym.spaces.Dict)
else:
    SPACE, BOX, DISCRETE, MULTI, DICT = S.Space, S.Box, S.Discrete, S.MultiDiscrete, S.Dict

SPECS = sorted(glob.glob(os.path.join(SRC, "src", "domains", "*", "*.yaml")))


def _cases():
    """(spec, fidelity, env name) of every env a spec file in src/domains builds."""
    out = []
    for spec in SPECS:
        for fidelity in ("lf", "hf"):
            try:
                env = lfgen.make(spec, fidelity)
            except lfgen.Error:
                continue
            out.append((spec, fidelity, env.env_name))
    return out


CASES = _cases()
IDS = [f"{name}" for _, _, name in CASES]


def test_every_registered_env_is_checked():
    assert {name for _, _, name in CASES} == set(lfgen.env_names())


class Problems(list):
    """What Gymnasium's checkers would warn about or assert: every entry fails the test."""

    def warn(self, message):
        self.append(message)


# -- gymnasium/utils/env_checker.py: data_equivalence ---------------------------------------
def data_equivalence(a, b, exact=False):
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(data_equivalence(a[k], b[k], exact) for k in a)
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(data_equivalence(x, y, exact) for x, y in zip(a, b))
    if isinstance(a, np.ndarray):
        if a.shape != b.shape or a.dtype != b.dtype:
            return False
        if a.dtype == object:
            return all(data_equivalence(x, y, exact) for x, y in zip(a, b))
        return bool(np.all(a == b)) if exact else np.allclose(a, b, rtol=1e-5, atol=1e-5)
    return bool(a == b)


# -- gymnasium/utils/passive_env_checker.py --------------------------------------------------
def check_space(space, kind, problems):
    assert isinstance(space, SPACE), f"{kind} space is a {type(space)}, not a Space"
    if isinstance(space, BOX):
        assert space.low.shape == space.shape and space.high.shape == space.shape
        if np.any(space.low == space.high):
            problems.warn(f"A Box {kind} space maximum and minimum values are equal.")
        elif kind == "observation" and np.any(space.high < space.low):
            problems.warn("A Box observation space low value is greater than a high value.")
    elif isinstance(space, DISCRETE):
        assert space.n > 0 and space.shape == ()
    elif isinstance(space, MULTI):
        assert space.shape == space.nvec.shape and np.all(space.nvec > 0)
    elif isinstance(space, DICT):
        assert len(space.spaces) > 0, f"An empty Dict {kind} space is not allowed."
        for sub in space.values():
            check_space(sub, kind, problems)


def check_obs(obs, space, method, problems):
    pre = f"The obs returned by `{method}()`"
    if isinstance(space, DISCRETE):
        if not isinstance(obs, (np.int64, int)):
            problems.warn(f"{pre} should be an int or np.int64")
    elif isinstance(space, BOX):
        if space.shape != ():
            if not isinstance(obs, np.ndarray):
                problems.warn(f"{pre} was expecting a numpy array, actual type: {type(obs)}")
            elif obs.dtype != space.dtype:
                problems.warn(f"{pre} was expecting dtype {space.dtype}, actual: {obs.dtype}")
    elif isinstance(space, MULTI):
        if not isinstance(obs, np.ndarray):
            problems.warn(f"{pre} was expecting a numpy array")
    elif isinstance(space, DICT):
        assert isinstance(obs, dict), f"{pre} must be a dict"
        assert obs.keys() == space.spaces.keys(), f"{pre} keys differ from the space's"
        for key in space.spaces:
            check_obs(obs[key], space[key], method, problems)
    if obs not in space:
        problems.warn(f"{pre} is not within the observation space.")


def env_reset_passive_checker(env, problems, **kwargs):
    signature = inspect.signature(env.reset)
    assert "seed" in signature.parameters and "options" in signature.parameters
    if signature.parameters["seed"].default is not None:
        problems.warn("The default seed argument in `Env.reset` should be `None`")
    result = env.reset(**kwargs)
    assert isinstance(result, tuple) and len(result) == 2, "reset() must return (obs, info)"
    obs, info = result
    check_obs(obs, env.observation_space, "reset", problems)
    assert isinstance(info, dict)
    return result


def env_step_passive_checker(env, action, problems):
    result = env.step(action)
    assert isinstance(result, tuple) and len(result) == 5, "step() must return a 5-tuple"
    obs, reward, terminated, truncated, info = result
    if not isinstance(terminated, (bool, np.bool_)):
        problems.warn(f"Expects `terminated` signal to be a boolean, actual type: {type(terminated)}")
    if not isinstance(truncated, (bool, np.bool_)):
        problems.warn(f"Expects `truncated` signal to be a boolean, actual type: {type(truncated)}")
    check_obs(obs, env.observation_space, "step", problems)
    if not (np.issubdtype(type(reward), np.integer) or np.issubdtype(type(reward), np.floating)):
        problems.warn(f"The reward returned by `step()` must be a float, actual type: {type(reward)}")
    elif np.isnan(reward) or np.isinf(reward):
        problems.warn("The reward is a NaN or inf value.")
    assert isinstance(info, dict)
    return result


def env_render_passive_checker(env, problems):
    modes = env.metadata.get("render_modes")
    if modes is None:
        problems.warn("No render modes was declared in the environment")
    else:
        if not isinstance(modes, (list, tuple)) or not all(isinstance(m, str) for m in modes):
            problems.warn("Expects the render_modes to be a sequence of strings")
        fps = env.metadata.get("render_fps")
        if len(modes) > 0:
            if fps is None:
                problems.warn("No render fps was declared in the environment")
            elif not (np.issubdtype(type(fps), np.integer) or np.issubdtype(type(fps), np.floating)):
                problems.warn("Expects the `env.metadata['render_fps']` to be an integer or a float")
            else:
                assert fps > 0
        if len(modes) == 0:
            assert env.render_mode is None
        else:
            assert env.render_mode is None or env.render_mode in modes
    result = env.render()
    if env.render_mode == "rgb_array":
        if not isinstance(result, np.ndarray):
            problems.warn("RGB-array rendering should return a numpy array")
        elif result.dtype != np.uint8 or result.ndim != 3 or result.shape[2] != 3:
            problems.warn(f"RGB-array rendering should be uint8 (h, w, 3), got {result.dtype} {result.shape}")
    return result


# -- gymnasium/utils/env_checker.py -----------------------------------------------------------
def check_space_limit(space, kind, problems):
    if isinstance(space, BOX):
        if np.any(np.equal(space.low, -np.inf)):
            problems.warn(f"A Box {kind} space minimum value is -infinity.")
        if np.any(np.equal(space.high, np.inf)):
            problems.warn(f"A Box {kind} space maximum value is infinity.")
        if kind == "action" and len(space.shape) == 1:
            if (np.any(np.logical_and(space.low != np.zeros_like(space.low), np.abs(space.low) != np.abs(space.high)))
                    or np.any(space.low < -1) or np.any(space.high > 1)):
                problems.warn("For Box action spaces, we recommend a symmetric and normalized space")
    elif isinstance(space, DICT):
        for sub in space.values():
            check_space_limit(sub, kind, problems)


def check_reset_seed_determinism(env):
    signature = inspect.signature(env.reset)
    assert "seed" in signature.parameters
    obs_1, _ = env.reset(seed=123)
    assert obs_1 in env.observation_space
    assert env.unwrapped._np_random is not None, "reset(seed=...) must seed np_random"
    rng_1 = deepcopy(env.unwrapped._np_random)
    obs_2, _ = env.reset()
    assert obs_2 in env.observation_space
    obs_3, _ = env.reset(seed=123)
    assert obs_3 in env.observation_space
    rng_3 = deepcopy(env.unwrapped._np_random)
    obs_4, _ = env.reset()
    assert obs_4 in env.observation_space
    assert env.spec is not None and env.spec.nondeterministic is False
    assert data_equivalence(obs_1, obs_3, exact=True), "reset(seed=123) is non-deterministic"
    assert data_equivalence(obs_2, obs_4, exact=True), "reset(seed=123) then reset() is non-deterministic"
    assert rng_1.bit_generator.state == rng_3.bit_generator.state
    obs_5, _ = env.reset(seed=456)
    assert obs_5 in env.observation_space
    assert env.unwrapped._np_random.bit_generator.state != rng_1.bit_generator.state
    assert signature.parameters["seed"].default is None


def check_reset_options(env):
    assert "options" in inspect.signature(env.reset).parameters
    env.reset(options={})


def check_step_determinism(env, seed=123):
    env.action_space.seed(seed)
    action = env.action_space.sample()
    env.reset(seed=seed)
    obs_0, rew_0, term_0, trunc_0, info_0 = env.step(action)
    rng = env.unwrapped._np_random
    assert rng is not None
    seeded = deepcopy(rng)
    env.reset(seed=seed)
    obs_1, rew_1, term_1, trunc_1, info_1 = env.step(action)
    assert rng.bit_generator.state == seeded.bit_generator.state, "np_random is not updated after step"
    assert data_equivalence(obs_0, obs_1, exact=True)
    assert data_equivalence(rew_0, rew_1, exact=True)
    assert data_equivalence(term_0, term_1, exact=True)
    assert trunc_0 is False and trunc_1 is False, "the env truncates after 1 step"
    assert data_equivalence(info_0, info_1, exact=True)


def check_reset_return_type(env):
    result = env.reset()
    assert isinstance(result, tuple) and len(result) == 2
    obs, info = result
    assert obs in env.observation_space and isinstance(info, dict)


@pytest.mark.parametrize("spec, fidelity, name", CASES, ids=IDS)
def test_check_env(spec, fidelity, name):
    """gymnasium.utils.env_checker.check_env, every step of it, on the env as lfgen.make builds it."""
    problems = Problems()
    env = lfgen.make(spec, fidelity, render_mode="rgb_array")
    assert isinstance(env, lfgen.Env)
    if lfgen.HAVE_GYMNASIUM:  # pragma: no cover - depends on the machine
        assert isinstance(env, gym.Env)
    assert env.unwrapped is env
    check_space(env.action_space, "action", problems)
    check_space_limit(env.action_space, "action", problems)
    check_space(env.observation_space, "observation", problems)
    check_space_limit(env.observation_space, "observation", problems)
    # check_seed_deprecation, check_reset_return_info_deprecation
    if callable(getattr(env, "seed", None)):
        problems.warn("Official support for the `seed` function is dropped")
    if "return_info" in inspect.signature(env.reset).parameters:
        problems.warn("`return_info` is deprecated")
    check_reset_return_type(env)
    check_reset_seed_determinism(env)
    check_reset_options(env)
    env_reset_passive_checker(env, problems)
    env_step_passive_checker(env, env.action_space.sample(), problems)
    check_step_determinism(env)
    # The render checks: this env, and one built by spec.make for every declared render mode.
    env_render_passive_checker(env, problems)
    assert env.spec is not None
    for mode in env.metadata["render_modes"]:
        other = env.spec.make(render_mode=mode)
        other.reset()
        env_render_passive_checker(other, problems)
        other.close()
    # The close check: close() twice on a new env.
    other = env.spec.make()
    other.close()
    other.close()
    assert problems == [], problems


@pytest.mark.parametrize("spec, fidelity, name", CASES, ids=IDS)
def test_passive_checker_over_episodes_and_the_step_contract(spec, fidelity, name):
    """The passive checker on every step of a few episodes (to the time limit), rewards and
    flags of Gymnasium's types, info dicts, and stepping past an episode's end refused."""
    problems = Problems()
    env = lfgen.make(spec, fidelity, max_steps=15)
    env.action_space.seed(1)
    env_reset_passive_checker(env, problems, seed=2)
    ends = 0
    for _ in range(45):
        *_, terminated, truncated, _ = env_step_passive_checker(env, env.action_space.sample(), problems)
        assert type(terminated) is bool and type(truncated) is bool
        assert not (terminated and truncated)
        if terminated or truncated:
            ends += 1
            with pytest.raises(lfgen.Error, match="reset"):
                env.step(env.action_space.sample())
            env_reset_passive_checker(env, problems)
    assert ends >= 3
    assert problems == [], problems


GOAL_CASES = [c for c in CASES if isinstance(lfgen.make(c[0], c[1]), lfgen.GoalEnv)]


@pytest.mark.parametrize("spec, fidelity, name", GOAL_CASES, ids=[c[2] for c in GOAL_CASES])
def test_goal_env_rules(spec, fidelity, name):
    """Gymnasium-Robotics' GoalEnv: a Dict observation space with observation, achieved_goal
    and desired_goal; reward, terminated and truncated of every step equal compute_reward,
    compute_terminated and compute_truncated of its goals and info."""
    env = lfgen.make(spec, fidelity, max_steps=10)
    assert isinstance(env.observation_space, DICT)
    assert {"observation", "achieved_goal", "desired_goal"} <= set(env.observation_space.spaces)
    env.action_space.seed(4)
    obs, _ = env.reset(seed=4)
    truncations = 0
    for _ in range(30):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        ag, dg = obs["achieved_goal"], obs["desired_goal"]
        assert reward == env.compute_reward(ag, dg, info)
        assert terminated == env.compute_terminated(ag, dg, info)
        assert truncated == env.compute_truncated(ag, dg, info)
        truncations += truncated
        if terminated or truncated:
            obs, _ = env.reset()
    assert truncations >= 1
    # A relabelled goal that holds ends the episode exactly in the envs that end at success.
    ag = obs["achieved_goal"]
    assert env.compute_terminated(ag, ag, {}) is env.terminates_on_success


# -- VectorEnv ---------------------------------------------------------------------------------
def _add_info(n, infos, env_info, i):
    """gymnasium.vector.VectorEnv._add_info."""
    for key, value in env_info.items():
        if key == "final_obs":
            array = infos["final_obs"] if "final_obs" in infos else np.full(n, None, dtype=object)
            array[i] = value
        elif isinstance(value, dict):
            array = _add_info(n, infos.get(key, {}), value, i)
        else:
            if key not in infos:
                if type(value) in [int, float, bool] or issubclass(type(value), np.number):
                    array = np.zeros(n, dtype=type(value))
                elif isinstance(value, np.ndarray):
                    array = np.zeros((n, *value.shape), dtype=value.dtype)
                else:
                    array = np.full(n, None, dtype=object)
            else:
                array = infos[key]
            array[i] = value
        mask = infos.get(f"_{key}", np.zeros(n, dtype=np.bool_))
        mask[i] = True
        infos[key], infos[f"_{key}"] = array, mask
    return infos


class SameStepReference:
    """gymnasium.vector.SyncVectorEnv.step in AutoresetMode.SAME_STEP over single lfgen envs,
    env i seeded derive_seed(S, i) (lfgen's batch seeding), every key of their step infos
    batched, with what lfgen documents as different: no reset info of autoreset envs, the step
    info's keys present (all masked) also when every episode ended, and flat rows for goal envs'
    dict observations."""

    def __init__(self, spec, fidelity, n, seed, **options):
        self.envs = [lfgen.make(spec, fidelity, **options) for _ in range(n)]
        self.n = n
        self.obs = np.stack([self.row(e.reset(seed=lfgen.derive_seed(seed, i))[0])
                             for i, e in enumerate(self.envs)])

    def row(self, obs):
        """A GoalEnv's dict observation as its flat row (the inverse of GoalEnv's split)."""
        if not isinstance(obs, dict):
            return obs
        env = self.envs[0]
        achieved, desired, size = env.goal_layout
        flat = np.empty(env.flat_observation_space.shape, dtype=np.float32)
        flat[env._rest] = obs["observation"]
        flat[desired:desired + size] = obs["desired_goal"]
        return flat

    def step(self, actions):
        infos, rewards = {}, np.zeros(self.n, dtype=np.float32)
        term, trunc = np.zeros(self.n, dtype=bool), np.zeros(self.n, dtype=bool)
        for i, env in enumerate(self.envs):
            obs, rewards[i], term[i], trunc[i], info = env.step(actions[i])
            self.obs[i] = self.row(obs)
            step_info = info
            if term[i] or trunc[i]:
                infos = _add_info(self.n, infos, {"final_obs": self.obs[i].copy(), "final_info": info}, i)
                self.obs[i] = self.row(env.reset()[0])
                continue
            infos = _add_info(self.n, infos, info, i)
        if np.all(term | trunc):  # every episode ended: lfgen still gives the keys, all masked
            for key, value in step_info.items():
                infos[key] = np.zeros_like(_add_info(self.n, {}, {key: value}, 0)[key])
                infos[f"_{key}"] = np.zeros(self.n, dtype=bool)
        return self.obs.copy(), rewards, term, trunc, infos


@pytest.mark.parametrize("spec, fidelity, name", CASES, ids=IDS)
def test_vector_env_conformance(spec, fidelity, name):
    problems = Problems()
    n = 3
    vec = lfgen.VectorEnv(spec, fidelity, num_envs=n, max_steps=6)
    # Spaces: the single ones pass the env checks; the batched ones are batch_space's.
    check_space(vec.single_observation_space, "observation", problems)
    check_space(vec.single_action_space, "action", problems)
    single_obs, single_act = vec.single_observation_space, vec.single_action_space
    assert vec.observation_space == S.batch(single_obs, n) and vec.observation_space.shape == (n, *single_obs.shape)
    if isinstance(single_act, DISCRETE):
        assert isinstance(vec.action_space, MULTI) and vec.action_space.nvec.tolist() == [single_act.n] * n
    else:
        assert vec.action_space == S.batch(single_act, n)
    assert vec.metadata["autoreset_mode"] == (gym.vector.AutoresetMode.SAME_STEP if lfgen.HAVE_GYMNASIUM
                                              and hasattr(gym.vector, "AutoresetMode") else "same-step")
    assert vec.num_envs == n and vec.unwrapped is vec
    # reset: (obs in the space, dict); seeding as check_reset_seed_determinism asks of an env.
    obs_1, info = vec.reset(seed=123)
    assert obs_1 in vec.observation_space and obs_1.dtype == np.float32 and isinstance(info, dict)
    rng_1 = deepcopy(vec.np_random)
    obs_2, _ = vec.reset()
    assert vec.np_random.bit_generator.state == rng_1.bit_generator.state  # reset() keeps it
    obs_3, _ = vec.reset(seed=123)
    obs_4, _ = vec.reset()
    assert data_equivalence(obs_1, obs_3, exact=True) and data_equivalence(obs_2, obs_4, exact=True)
    assert not data_equivalence(obs_1, obs_2, exact=True)  # reset() went on to new episodes
    assert deepcopy(vec.np_random).bit_generator.state == rng_1.bit_generator.state
    vec.reset(seed=456)
    assert vec.np_random.bit_generator.state != rng_1.bit_generator.state
    vec.reset(options={})
    # step: Gymnasium's types and shapes, and determinism for the same seed and actions.
    vec.action_space.seed(7)
    actions = vec.action_space.sample()
    assert actions in vec.action_space
    vec.reset(seed=9)
    first = vec.step(actions)
    vec.reset(seed=9)
    again = vec.step(actions)
    obs, rewards, term, trunc, info = first
    assert obs in vec.observation_space and obs.shape == (n, *single_obs.shape) and obs.dtype == np.float32
    assert rewards.shape == (n,) and np.issubdtype(rewards.dtype, np.floating) and np.all(np.isfinite(rewards))
    assert term.shape == trunc.shape == (n,) and term.dtype == trunc.dtype == np.bool_
    assert isinstance(info, dict)
    for a, b in zip(first, again):
        assert data_equivalence(a, b, exact=True)
    # Same-step autoreset and the info, equal to Gymnasium's algorithm over single envs.
    seed = 11
    vec = lfgen.VectorEnv(spec, fidelity, num_envs=n, seed=seed, max_steps=6)
    ref = SameStepReference(spec, fidelity, n, seed, max_steps=6)
    np.testing.assert_array_equal(vec.reset()[0], ref.obs)
    vec.action_space.seed(3)
    ends = 0
    for t in range(20):
        actions = vec.action_space.sample()
        got, want = vec.step(actions), ref.step(actions)
        for a, b in zip(got[:4], want[:4]):
            assert data_equivalence(a, b, exact=True), t
        info = {k: v for k, v in got[4].items() if k not in ("episode", "_episode")}  # lfgen's extra
        assert data_equivalence(info, want[4], exact=True), (t, info, want[4])
        ends += int(np.sum(got[2] | got[3]))
    assert ends >= n  # every env autoreset at least once
    pictures = vec.render()
    assert len(pictures) == n and all(p.dtype == np.uint8 and p.ndim == 3 for p in pictures)
    vec.close()
    vec.close()
    assert vec.closed
    assert problems == [], problems



def _small(goal, **objects):
    return {"goal": goal, "objects": objects}


_CRAFTER_EASY = _small("navigate", arena={"class": "wall", "width": 4, "height": 4},
                       trees={"class": "tree", "count": 4}, rocks={"class": "rock", "count": 0},
                       table={"class": "crafting_table", "count": 0},
                       robot={"class": "agent", "wood": 0, "stone": 0})
_CRAFTER_HF_EASY = dict(_CRAFTER_EASY, objects=dict(_CRAFTER_EASY["objects"],
                                                    arena={"class": "wall", "width": 1, "height": 1}))
_REACH_EASY = _small("reach", workspace={"class": "wall", "length": 2, "width": 2, "height": 2},
                     cubes={"class": "object", "count": 1})
# (domain, fidelity, task, max_steps): episodes that end at different steps of the batch (easy
# goals reached by random actions) and all at once (the time limit).
_INFO_CASES = [("crafter", "lf", _CRAFTER_EASY, 8), ("crafter", "lf", None, 5),
               ("crafter", "hf", _CRAFTER_HF_EASY, 10), ("pick_place", "lf", _REACH_EASY, 6),
               ("pick_place", "hf", None, 5)]


@pytest.mark.parametrize("domain, fidelity, task, max_steps", _INFO_CASES,
                         ids=[f"{d}-{f}-{'easy' if t else 'target'}" for d, f, t, _ in _INFO_CASES])
def test_vector_env_infos_are_sync_vector_envs_key_for_key(domain, fidelity, task, max_steps):
    """Every key of the single env's step info, with its mask, in VectorEnv's step infos and in
    final_info (with final_obs) at autoreset, equal to SyncVectorEnv's over the same single envs
    and seeds: pick-and-place's episode_steps included."""
    spec = os.path.join(SRC, "src", "domains", domain, f"{domain}.yaml")
    n, seed = 4, 17
    single = lfgen.make(spec, fidelity, task=task, max_steps=max_steps)
    single.reset(seed=0)
    keys = set(single.step(single.action_space.sample())[4])
    assert ("episode_steps" in keys) == (domain == "pick_place")
    masked = keys | {f"_{k}" for k in keys}
    vec = lfgen.VectorEnv(spec, fidelity, num_envs=n, task=task, seed=seed, max_steps=max_steps)
    ref = SameStepReference(spec, fidelity, n, seed, task=task, max_steps=max_steps)
    np.testing.assert_array_equal(vec.reset()[0], ref.obs)
    vec.action_space.seed(5)
    some, every = 0, 0
    for t in range(40):
        actions = vec.action_space.sample()
        got, want = vec.step(actions), ref.step(actions)
        for a, b in zip(got[:4], want[:4]):
            assert data_equivalence(a, b, exact=True), t
        info = got[4]
        assert masked <= set(info), (t, sorted(info))
        ended = got[2] | got[3]
        if ended.any():
            assert set(info["final_info"]) == masked, (t, sorted(info["final_info"]))
            np.testing.assert_array_equal(info["final_info"]["_success"], ended)
            some += int(not ended.all())
            every += int(ended.all())
        mine = {k: v for k, v in info.items() if k not in ("episode", "_episode")}  # lfgen's extra
        assert data_equivalence(mine, want[4], exact=True), (t, mine, want[4])
    assert some + every >= 2, (some, every)
    if task is not None:
        assert some >= 1  # episodes that ended while others went on


def test_vector_env_equals_gymnasiums_sync_vector_env_where_gymnasium_is_installed():
    gym = pytest.importorskip("gymnasium")
    if not hasattr(gym.vector, "AutoresetMode"):
        pytest.skip("gymnasium < 1.1 has no same-step autoreset")

    class AsLfgenBatches(gym.Wrapper):
        """What lfgen.VectorEnv batches of a single env's infos (see SameStepReference)."""

        def reset(self, **kwargs):
            return self.env.reset(**kwargs)[0], {}

    spec, n, seed = os.path.join(SRC, "src", "domains", "crafter", "crafter.yaml"), 3, 5
    sync = gym.vector.SyncVectorEnv(
        [lambda: AsLfgenBatches(lfgen.make(spec, "lf", max_steps=5)) for _ in range(n)],
        autoreset_mode=gym.vector.AutoresetMode.SAME_STEP)
    vec = lfgen.VectorEnv(spec, "lf", num_envs=n, seed=seed, max_steps=5)
    np.testing.assert_array_equal(sync.reset(seed=[lfgen.derive_seed(seed, i) for i in range(n)])[0], vec.reset()[0])
    rng = np.random.default_rng(0)
    for t in range(23):
        actions = rng.integers(0, 5, size=n)
        got, want = vec.step(actions), sync.step(actions)
        for a, b in zip(got[:4], want[:4]):
            np.testing.assert_array_equal(a, b)
        info = {k: v for k, v in got[4].items() if k not in ("episode", "_episode")}
        expect = dict(want[4])
        expect.setdefault("success", np.zeros(n, dtype=bool))
        expect.setdefault("_success", np.zeros(n, dtype=bool))
        assert data_equivalence(info, expect, exact=True), (t, info, expect)
