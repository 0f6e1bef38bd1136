"""The Python bindings as a user relies on them."""
import json
import os

import numpy as np
import pytest

import lfgen

SRC = os.environ.get("LFGEN_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CRAFTER = os.path.join(SRC, "src", "domains", "crafter", "crafter.yaml")
HANDCRAFTED = os.path.join(SRC, "src", "domains", "crafter", "handcrafted.json")


def test_generate_gives_the_lf_target_and_the_mapping():
    doc = lfgen.generate(CRAFTER)
    assert doc["lf"]["target"]["objects"]["arena"]["width"] == 12
    assert doc["lf"]["classes"]["wall"]["width"]["range"] == [4, 12]
    assert doc["mapping"]["arena"]["width"] == {"k": 0.25, "l": 0}
    with open(os.path.join(SRC, "tests", "golden", "crafter_generate.json")) as f:
        assert doc == json.load(f)


def test_errors_are_lfgen_error_with_the_message():
    with pytest.raises(lfgen.Error, match="does not exist"):
        lfgen.generate("/no/such/spec.yaml")
    with pytest.raises(lfgen.Error, match="fidelity"):
        lfgen.Env(CRAFTER, "mf")


def test_env_steps_with_numpy_observations_and_is_seeded():
    env = lfgen.Env(CRAFTER, "lf")
    assert env.name == "crafter_grid"
    assert env.observation_space["shape"] == [35]
    obs = env.reset(seed=3)
    assert isinstance(obs, np.ndarray) and obs.shape == (35,) and obs.dtype == np.float32
    first = [env.step(a) for a in (0, 1, 0, 3)]
    again = lfgen.Env(CRAFTER, "lf")
    assert np.array_equal(again.reset(seed=3), obs)
    for a, (o, r, term, trunc, info) in zip((0, 1, 0, 3), first):
        o2, r2, term2, trunc2, info2 = again.step(a)
        assert np.array_equal(o, o2) and r == r2 and term == term2 and info == info2
    assert not np.array_equal(lfgen.Env(CRAFTER, "lf").reset(seed=4), obs)
    with pytest.raises(lfgen.Error):
        env.step(9)


def test_hf_env_runs_an_episode_to_its_limit():
    env = lfgen.Env(CRAFTER, "hf")
    obs = env.reset(seed=0)
    assert obs.shape == (83,)
    steps, done = 0, False
    while not done:
        obs, reward, terminated, truncated, info = env.step(1)  # turning never ends the task
        steps += 1
        done = terminated or truncated
        assert reward == -1.0
    assert truncated and steps == env.max_episode_steps == 600


def test_transfer_and_to_hf_follow_the_mapping():
    with open(HANDCRAFTED) as f:
        lf_curriculum = json.load(f)
    hf = lfgen.transfer(CRAFTER, lf_curriculum)
    assert hf["fidelity"] == "hf"
    assert hf["tasks"][0]["objects"]["arena"]["width"] == 1.5
    assert lfgen.to_hf(CRAFTER, lf_curriculum["tasks"][1])["objects"]["arena"]["width"] == 2.0
    noisy = lfgen.transfer(CRAFTER, lf_curriculum, noise=True, seed=2)
    assert noisy == lfgen.transfer(CRAFTER, lf_curriculum, noise=True, seed=2)
    assert noisy != hf
