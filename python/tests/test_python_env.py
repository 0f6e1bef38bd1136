"""lfgen.register_env: envs written in Python, stepped by lfgen's C++ trainers."""
import csv
import os

import numpy as np
import pytest

import lfgen
import py_envs
from conftest import SRC

TREASURE = os.path.join(SRC, "src", "domains", "treasure", "treasure.yaml")
WALL = {"wall_seconds", "steps_per_second"}


def _broken_factory(task, seed, options):
    return {}["no such key"]


@pytest.fixture(autouse=True, scope="module")
def python_envs():
    """The test envs, registered when this module's tests start (not at import: the registry is
    the process's, and test_conformance.py checks that every registered env is a shipped one)."""
    if "py_line" in lfgen.env_names():
        return
    lfgen.register_env("py_line", lambda task, seed, options: py_envs.LineEnv(task, seed, options),
                       options={"target": 8.0})
    lfgen.register_env("py_line_box", lambda t, s, o: py_envs.LineEnv(t, s, o, box=True))
    lfgen.register_env("py_goal_line", py_envs.GoalLine)
    lfgen.register_env("py_broken_factory", _broken_factory)
    lfgen.register_env("py_bad_spaces", py_envs.BadSpaces)


def spec_with_hf(tmp_path, env):
    """treasure.yaml with `env` as its HF env."""
    with open(TREASURE) as f:
        text = f.read()
    assert "envs: {lf: declared_grid}" in text
    path = tmp_path / f"treasure_{env}.yaml"
    path.write_text(text.replace("envs: {lf: declared_grid}", f"envs: {{lf: declared_grid, hf: {env}}}"))
    return str(path)


def curve_rows(run):
    with open(os.path.join(run, "curve.csv")) as f:
        return [{k: v for k, v in row.items() if k not in WALL} for row in csv.DictReader(f)]


def test_registered_python_envs_are_listed_and_taken_once():
    assert "py_line" in lfgen.env_names()
    with pytest.raises(lfgen.Error, match="already registered"):
        lfgen.register_env("py_line", py_envs.LineEnv)
    with pytest.raises(lfgen.Error, match="already registered"):
        lfgen.register_env("crafter_grid", py_envs.LineEnv)
    with pytest.raises(lfgen.Error, match="callable"):
        lfgen.register_env("py_not_callable", 3)


def test_make_steps_the_python_env_through_the_bridge(tmp_path):
    env = lfgen.make(spec_with_hf(tmp_path, "py_line"), "hf")
    obs, _ = env.reset(seed=3)
    ref = py_envs.LineEnv({}, 0, {"target": 8.0})
    ref_obs, _ = ref.reset(seed=lfgen.derive_seed(3, 0))  # lfgen.Env seeds episode k so
    np.testing.assert_allclose(obs, ref_obs.astype(np.float32))
    for _ in range(5):
        obs, reward, terminated, truncated, _ = env.step(1)
        ref_obs, ref_reward, ref_term, ref_trunc, _ = ref.step(1)
        np.testing.assert_allclose(obs, ref_obs.astype(np.float32))
        assert (reward, terminated, truncated) == (ref_reward, ref_term, ref_trunc)
        if terminated:
            break
    # An option the env did not declare is refused, as for a C++ env.
    with pytest.raises(lfgen.Error, match="has no option 'speed'.*valid options: target"):
        lfgen.make(spec_with_hf(tmp_path, "py_line"), "hf", speed=2)


def test_a_goal_env_exposes_goals_and_its_reward(tmp_path):
    env = lfgen.make(spec_with_hf(tmp_path, "py_goal_line"), "hf")
    obs, _ = env.reset(seed=1)
    assert set(obs) == {"observation", "achieved_goal", "desired_goal"}
    a, d = np.array([1.0], np.float32), np.array([1.2], np.float32)
    assert env.unwrapped.compute_reward(a, d, {}) == 0.0
    assert env.unwrapped.compute_reward(a, d + 1, {}) == -1.0


def test_the_factorys_exception_is_an_lfgen_error_with_its_traceback(tmp_path):
    with pytest.raises(lfgen.Error) as e:
        lfgen.make(spec_with_hf(tmp_path, "py_broken_factory"), "hf")
    text = str(e.value)
    assert "python env 'py_broken_factory': the factory raised" in text
    assert "Traceback (most recent call last)" in text and "_broken_factory" in text
    assert "KeyError: 'no such key'" in text


def test_spaces_that_are_not_lfgens_are_refused_when_the_env_is_built(tmp_path):
    with pytest.raises(lfgen.Error, match="py_bad_spaces.*observation_space must be a Box"):
        lfgen.make(spec_with_hf(tmp_path, "py_bad_spaces"), "hf")


def test_spaces_that_the_agent_cannot_take_are_refused_before_training(tmp_path):
    spec = spec_with_hf(tmp_path, "py_line_box")
    with pytest.raises(lfgen.Error, match="(?i)discrete"):
        lfgen.train(spec, "hf", algo="reinforce", steps=1000, out=str(tmp_path / "r"))
    assert not os.path.exists(tmp_path / "r" / "curve.csv")
    with pytest.raises(lfgen.Error, match="her needs a goal-conditioned env"):
        lfgen.train(spec, "hf", algo="her", steps=1000, out=str(tmp_path / "h"))
    assert not os.path.exists(tmp_path / "h" / "curve.csv")


def test_training_is_seeded_and_an_env_error_leaves_the_run_resumable(tmp_path):
    spec = spec_with_hf(tmp_path, "py_line")
    agent = tmp_path / "agent.yaml"
    agent.write_text("checkpoint_every: 1000\nstop: {min_episodes: 100000}\n")  # never stops early
    args = dict(algo="reinforce", steps=4000, seed=7, config=str(agent))
    whole = lfgen.train(spec, "hf", out=str(tmp_path / "a"), **args)
    again = lfgen.train(spec, "hf", out=str(tmp_path / "b"), **args)
    assert curve_rows(tmp_path / "a") == curve_rows(tmp_path / "b")
    assert {k: v for k, v in whole.items() if k not in WALL} == {
        k: v for k, v in again.items() if k not in WALL}
    other = lfgen.train(spec, "hf", out=str(tmp_path / "c"), **{**args, "seed": 8})
    assert curve_rows(tmp_path / "c") != curve_rows(tmp_path / "a")
    assert other["total_steps"] >= 4000

    # The env raises after 2500 steps: lfgen.Error with the traceback; the run resumes.
    py_envs.FAIL_AFTER.update(steps=2500, taken=0)
    try:
        with pytest.raises(lfgen.Error) as e:
            lfgen.train(spec, "hf", out=str(tmp_path / "cut"), **args)
    finally:
        py_envs.FAIL_AFTER.update(steps=None, taken=0)
    text = str(e.value)
    assert "python env 'py_line': step raised an exception" in text
    assert "RuntimeError: the line env broke on purpose" in text and "py_envs.py" in text
    assert (tmp_path / "cut" / "checkpoint.bin").exists()
    assert not (tmp_path / "cut" / "result.json").exists()
    resumed = lfgen.train(spec, "hf", out=str(tmp_path / "cut"), **args)
    assert curve_rows(tmp_path / "cut") == curve_rows(tmp_path / "a")
    assert {k: v for k, v in resumed.items() if k not in WALL} == {
        k: v for k, v in whole.items() if k not in WALL}


def test_her_trains_on_a_python_goal_env(tmp_path):
    spec = spec_with_hf(tmp_path, "py_goal_line")
    agent = tmp_path / "agent.yaml"
    agent.write_text("her: {num_envs: 2, buffer_size: 2000, batch_size: 32, update_every: 10,\n"
                     "      gradient_steps: 2, hidden: [16]}\n")
    r = lfgen.train(spec, "hf", algo="her", steps=400, seed=1, config=str(agent))
    assert r["total_steps"] >= 400


def _treasure_arena():
    import importlib.util
    spec = importlib.util.spec_from_file_location("treasure_hf", os.path.join(SRC, "examples", "treasure_hf.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_treasure_arena_casts_exact_beams_and_opens_a_chest():
    t = _treasure_arena()
    task = {"goal": "open_chest", "objects": {"arena": {"class": "room", "width": 3.0, "height": 2.0},
                                              "keys": {"class": "key", "count": 1},
                                              "chests": {"class": "chest", "count": 1},
                                              "robot": {"class": "agent", "keys": 0}}}
    env = t.TreasureArena(task, 0, {"max_steps": 300, "wall_penalty": -10.0})
    env.reset(seed=4)
    # A hand-made layout: robot at (1, 1) facing +x, the key 0.4 m ahead, the chest behind it.
    env.pos, env.heading = np.array([1.0, 1.0]), 0.0
    env.items = np.array([[1.4, 1.0], [0.6, 1.0]])
    obs = env._observe()
    assert obs[0 * 3 + t.KEY] == pytest.approx(1 - 0.25 / 5.7)  # the key's near face, 0.25 m
    assert obs[5 * 3 + t.WALL] == pytest.approx(1 - 1.0 / 5.7)  # beam 5: pi/2, the wall at y = 2
    assert obs[10 * 3 + t.CHEST] == pytest.approx(1 - 0.25 / 5.7)  # beam 10: behind, the chest
    _, reward, terminated, _, _ = env.step(3)  # pick up the key in front
    assert (env.keys, env.keys_found, reward, terminated) == (1, 1, -1.0, False)
    for _ in range(9):  # turn round: 9 x pi/9
        env.step(1)
    _, reward, terminated, _, info = env.step(4)  # open the chest now in front
    assert terminated and info["is_success"] and reward == 999.0


def test_the_treasure_example_runs_the_pipeline_from_python(tmp_path):
    import subprocess
    import sys
    r = subprocess.run([sys.executable, os.path.join(SRC, "examples", "treasure_hf.py"), "--out",
                        str(tmp_path), "--tiny", "--jobs", "2"], capture_output=True, text=True, timeout=300,
                       env=dict(os.environ))
    assert r.returncode == 0, r.stderr
    assert "| scratch | 1 |" in r.stdout and "| lf_curriculum | 1 |" in r.stdout
    import json
    with open(tmp_path / "experiment" / "summary.json") as f:
        summary = json.load(f)
    assert list(summary["conditions"]) == ["scratch", "lf_curriculum", "lf_curriculum_noisy", "random"]
    configs = [os.path.join(d, "config.json") for d, _, files in os.walk(tmp_path / "experiment")
               if "config.json" in files]
    hf = [c for c in configs if '"treasure_hf"' in open(c).read()]
    assert hf, "no HF run trained in the Python arena"


def test_the_bridge_bench_runs():
    import subprocess
    import sys
    r = subprocess.run([sys.executable, os.path.join(SRC, "bench", "python_env_bench.py"), "--steps",
                        "2000", "--repetitions", "1"], capture_output=True, text=True, timeout=120,
                       env=dict(os.environ))
    assert r.returncode == 0, r.stderr
    assert "through the bridge" in r.stdout and "bridge cost" in r.stdout


def test_a_fidelity_report_runs_on_a_python_hf_env(tmp_path):
    spec = spec_with_hf(tmp_path, "py_line")
    config = tmp_path / "fidelity.yaml"
    config.write_text("tasks: 2\nlf: {algo: reinforce, steps: 2048, source_steps: 1024}\n"
                      "hf: {algo: reinforce, steps: 2048, source_steps: 1024}\n")
    report = lfgen.fidelity(spec, str(tmp_path / "f"), config=str(config), jobs=2)
    assert len(report["tasks"]) == 2
    assert report == lfgen.fidelity(spec, str(tmp_path / "g"), config=str(config))
