"""lfgen.make: the Gymnasium API contract, seeding, rendering, the goal-conditioned env, and a
rollout equal step by step to `lfgen rollout --trace`."""
import json

import numpy as np
import pytest

import lfgen
from conftest import CRAFTER, PICK_PLACE, run_cli_json_lines


@pytest.mark.parametrize("fidelity, obs_dim", [("lf", 35), ("hf", 83)])
def test_crafter_env_has_the_gymnasium_api(fidelity, obs_dim):
    env = lfgen.make(CRAFTER, fidelity)
    assert env.env_name == {"lf": "crafter_grid", "hf": "crafter_turtlebot"}[fidelity]
    assert env.observation_space.shape == (obs_dim,)
    assert env.observation_space.dtype == np.float32
    assert env.action_space.n == 5 and env.action_space.shape == ()
    assert env.spec.id == env.env_name and env.spec.max_episode_steps == env.max_episode_steps
    assert "rgb_array" in env.metadata["render_modes"]
    obs, info = env.reset(seed=3)
    assert isinstance(info, dict)
    assert isinstance(obs, np.ndarray) and obs.dtype == np.float32 and obs.shape == (obs_dim,)
    assert env.observation_space.contains(obs)
    env.action_space.seed(0)
    for _ in range(20):
        a = env.action_space.sample()
        assert env.action_space.contains(a)
        obs, reward, terminated, truncated, info = env.step(a)
        assert env.observation_space.contains(obs)
        assert isinstance(reward, float) and isinstance(terminated, bool) and isinstance(truncated, bool)
        assert set(info) == {"success"}
        if terminated or truncated:
            obs, info = env.reset()
    assert not env.action_space.contains(5) and not env.action_space.contains(-1)
    env.close()
    env.close()


def test_same_seed_same_episodes_and_reset_without_seed_continues():
    a, b = lfgen.make(CRAFTER, "lf"), lfgen.make(CRAFTER, "lf", max_steps=6)
    o1, _ = a.reset(seed=11)
    o2, _ = lfgen.make(CRAFTER, "lf").reset(seed=11)
    assert np.array_equal(o1, o2)
    assert not np.array_equal(o1, lfgen.make(CRAFTER, "lf").reset(seed=12)[0])
    # Episode k of seed S is seeded derive_seed(S, k): the second reset differs from the first,
    # and seeding again starts the sequence over.
    first, _ = b.reset(seed=5)
    second, _ = b.reset()
    assert not np.array_equal(first, second)
    assert np.array_equal(b.reset(seed=5)[0], first)
    # make(seed=S) seeds the first reset() without a seed.
    assert np.array_equal(lfgen.make(CRAFTER, "lf", seed=11).reset()[0], o1)
    # Never seeded: the sequence's seed comes from entropy (as Gymnasium's unseeded envs), so
    # two unseeded envs start different streams of episodes.
    unseeded = [lfgen.make(CRAFTER, "lf") for _ in range(2)]
    streams = [np.stack([e.reset()[0] for _ in range(3)]) for e in unseeded]
    assert not np.array_equal(streams[0], streams[1])


def test_episode_ends_by_truncation_and_stepping_on_is_refused():
    env = lfgen.make(CRAFTER, "hf")
    env.reset(seed=0)
    steps, done = 0, False
    while not done:
        obs, reward, terminated, truncated, info = env.step(1)  # turning never ends the task
        steps += 1
        done = terminated or truncated
        assert reward == -1.0
    assert truncated and not terminated and steps == env.spec.max_episode_steps == 600
    with pytest.raises(lfgen.Error, match="reset"):
        env.step(1)


def test_bad_actions_and_options_are_refused_with_the_space_named():
    env = lfgen.make(CRAFTER, "lf")
    env.reset(seed=0)
    with pytest.raises(lfgen.Error, match="Discrete"):
        env.step(9)
    with pytest.raises(lfgen.Error, match="integer"):
        env.step("left")
    with pytest.raises(lfgen.Error, match="options"):
        env.reset(options={"task": 1})
    with pytest.raises(lfgen.Error, match="seed"):
        env.reset(seed=-1)
    with pytest.raises(lfgen.Error, match="render_mode"):
        lfgen.make(CRAFTER, "lf", render_mode="human")


def test_render_returns_an_rgb_picture_of_the_state():
    env = lfgen.make(CRAFTER, "lf", render_mode="rgb_array")
    env.reset(seed=1)
    pic = env.render()
    assert pic.dtype == np.uint8 and pic.ndim == 3 and pic.shape[2] == 3 and pic.shape[1] == 480
    assert len(np.unique(pic.reshape(-1, 3), axis=0)) > 3  # more than a blank canvas
    env.reset(seed=2)
    assert not np.array_equal(env.render(), pic)  # another layout, another picture


def test_task_and_layout_options_choose_the_scenario(tmp_path):
    task = {
        "goal": "navigate",
        "objects": {
            "arena": {"class": "wall", "width": 6, "height": 6},
            "trees": {"class": "tree", "count": 1},
        },
    }
    env = lfgen.make(CRAFTER, "lf", task=task)
    assert env.task == lfgen.Task(task) and env.source_task
    (tmp_path / "task.json").write_text(json.dumps(task))
    from_file = lfgen.make(CRAFTER, "lf", task=str(tmp_path / "task.json"))
    assert from_file.task == env.task
    assert np.array_equal(from_file.reset(seed=3)[0], env.reset(seed=3)[0])
    env.reset(seed=0)
    layout = env.layout()
    fixed = lfgen.make(CRAFTER, "lf", task=task, layout=layout)
    a, _ = fixed.reset(seed=1)
    b, _ = fixed.reset(seed=2)
    assert np.array_equal(a, b)  # a fixed layout: every episode starts alike


@pytest.mark.parametrize("fidelity, steps", [("lf", 400), ("hf", 700)])
def test_rollout_equals_the_cli_trace_step_by_step(fidelity, steps):
    actions = np.random.default_rng(4).integers(0, 5, size=steps).tolist()
    seed = 9
    trace = run_cli_json_lines(
        "rollout", "--spec", CRAFTER, "--fidelity", fidelity, "--seed", seed, "--trace",
        "--actions", ",".join(map(str, actions)),
    )[:-1]  # the last line is the summary
    assert len(trace) == len(actions)
    env = lfgen.make(CRAFTER, fidelity, seed=seed)
    env.reset()
    episodes = 0
    for t, (a, line) in enumerate(zip(actions, trace)):
        obs, reward, terminated, truncated, info = env.step(a)
        assert line["step"] == t and line["episode"] == episodes
        np.testing.assert_array_equal(obs, np.asarray(line["observation"], dtype=np.float32))
        assert reward == line["reward"] and terminated == line["terminated"]
        assert truncated == line["truncated"] and info["success"] == line["success"]
        state = env.state()
        for key in ("agent", "inventory", "effector", "object", "gripper", "held"):
            assert state.get(key) == line.get(key)
        if terminated or truncated:
            env.reset()
            episodes += 1
    assert episodes >= 1  # the comparison covered a reset


def test_pick_place_hf_is_a_goal_env_with_gymnasium_robotics_conventions():
    env = lfgen.make(PICK_PLACE, "hf")
    assert isinstance(env, lfgen.GoalEnv)
    obs, _ = env.reset(seed=0)
    assert set(obs) == {"observation", "achieved_goal", "desired_goal"}
    assert env.observation_space.contains(obs)
    assert env.action_space.shape == (4,) and env.action_space.dtype == np.float32
    env.action_space.seed(1)
    for _ in range(3):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert reward == env.compute_reward(obs["achieved_goal"], obs["desired_goal"], info)
        assert terminated == env.compute_terminated(obs["achieved_goal"], obs["desired_goal"], info)
    # Batched, as HER relabelling uses it: the desired goal set to the achieved one succeeds.
    ag = np.stack([obs["achieved_goal"]] * 4)
    dg = np.stack([obs["desired_goal"], obs["achieved_goal"], obs["desired_goal"], obs["achieved_goal"]])
    r = env.compute_reward(ag, dg, {})
    assert r.shape == (4,) and r[1] == r[3] and r[1] > r[0]
    # The HF env never terminates (as panda-gym's), so compute_terminated is False even for a
    # goal that holds: it agrees with step(), not with is_success.
    assert env.compute_terminated(ag, dg).tolist() == [False] * 4 and not env.terminates_on_success
    with pytest.raises(lfgen.Error, match="shape"):
        env.compute_reward(ag[:, :2], dg)
    # A VectorEnv of it has the flat rows, the goals where goal_layout says.
    achieved, desired, size = env.goal_layout
    vec = lfgen.VectorEnv(PICK_PLACE, "hf", num_envs=1, seed=0)
    flat, _ = vec.reset()
    first, _ = env.reset(seed=lfgen.derive_seed(0, 0))
    np.testing.assert_array_equal(flat[0, desired:desired + size], first["desired_goal"])
    np.testing.assert_array_equal(flat[0, achieved:achieved + size], first["achieved_goal"])
    # The LF pick-and-place env is a goal env too (Discrete actions), whose episodes end at the
    # goal: terminated is compute_terminated of its goals at every step.
    lf = lfgen.make(PICK_PLACE, "lf")
    assert isinstance(lf, lfgen.GoalEnv) and tuple(lf.goal_layout) == (11, 14, 3)
    obs, _ = lf.reset(seed=0)
    lf.action_space.seed(2)
    for _ in range(60):
        obs, reward, terminated, truncated, info = lf.step(lf.action_space.sample())
        assert reward == lf.compute_reward(obs["achieved_goal"], obs["desired_goal"], info)
        assert terminated == lf.compute_terminated(obs["achieved_goal"], obs["desired_goal"], info)
        if terminated or truncated:
            obs, _ = lf.reset()
    # Relabelled: a desired goal set to the achieved one holds and ends the episode there.
    ag = np.stack([obs["achieved_goal"]] * 2)
    dg = np.stack([obs["achieved_goal"], obs["desired_goal"]])
    assert lf.terminates_on_success and lf.compute_terminated(ag, dg).tolist()[0] is True


def test_box_actions_are_checked_against_the_bounds():
    env = lfgen.make(PICK_PLACE, "hf")
    env.reset(seed=0)
    with pytest.raises(lfgen.Error, match="4 numbers"):
        env.step([0.0, 0.0])
    # Finite values outside the bounds are clipped to them (as panda-gym and
    # Gymnasium-Robotics clip), NaN and infinities refused.
    for bad in (np.nan, np.inf, -np.inf):
        with pytest.raises(lfgen.Error, match="finite"):
            env.step(np.array([0.0, bad, 0.0, 0.0], dtype=np.float32))
    clipped = lfgen.make(PICK_PLACE, "hf")
    clipped.reset(seed=0)
    big = np.array([7.0, -3.0, 1.5, 0.25], dtype=np.float32)
    a = env.step(big)[0]
    b = clipped.step(np.clip(big, env.action_space.low, env.action_space.high))[0]
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])


def test_gymnasium_env_checker_passes_where_gymnasium_is_installed():
    gym = pytest.importorskip("gymnasium")
    from gymnasium.utils.env_checker import check_env

    for spec, fidelity in ((CRAFTER, "lf"), (CRAFTER, "hf"), (PICK_PLACE, "lf"), (PICK_PLACE, "hf")):
        env = lfgen.make(spec, fidelity, render_mode="rgb_array")
        assert isinstance(env, gym.Env)
        assert isinstance(env.observation_space, gym.spaces.Space)
        check_env(env, skip_render_check=False)


def test_spaces_without_gymnasium_have_its_shape():
    s = lfgen.spaces
    d = s.Discrete(3, seed=0)
    assert {int(d.sample()) for _ in range(50)} == {0, 1, 2}
    assert d.contains(2) and not d.contains(3) and not d.contains(1.5)
    b = s.Box(np.zeros(2), np.ones(2), seed=0)
    x = b.sample()
    assert x.dtype == np.float32 and x.shape == (2,) and b.contains(x)
    assert not b.contains(np.array([2.0, 0.0], dtype=np.float32)) and not b.contains(np.zeros(3))
    m = s.MultiDiscrete([5, 5], seed=0)
    assert m.contains(m.sample()) and not m.contains(np.array([5, 0]))
