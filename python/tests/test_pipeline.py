"""lfgen.train, lfgen.optimize, lfgen.experiment and lfgen.fidelity: the CLI's results for the
same seeds."""
import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

import lfgen
from conftest import CRAFTER, HANDCRAFTED, run_cli

WALL = {"wall_seconds", "steps_per_second"}  # wall-clock fields; every other is seeded


def without_wall(doc):
    if isinstance(doc, dict):
        return {k: without_wall(v) for k, v in doc.items() if k not in WALL}
    if isinstance(doc, list):
        return [without_wall(v) for v in doc]
    return doc


def curve(path):
    with open(os.path.join(path, "curve.csv")) as f:
        return [{k: v for k, v in row.items() if k not in WALL} for row in csv.DictReader(f)]


@pytest.mark.parametrize("algo, steps", [("reinforce", 3000), ("ppo", 20000)])
def test_a_tiny_train_equals_the_cli_run(tmp_path, algo, steps):
    py_dir, cli_dir = tmp_path / "py", tmp_path / "cli"
    result = lfgen.train(CRAFTER, "lf", algo=algo, steps=steps, seed=5, out=str(py_dir))
    cli = json.loads(run_cli("train", "--spec", CRAFTER, "--fidelity", "lf", "--algo", algo,
                             "--steps", steps, "--seed", 5, "--out", cli_dir))
    assert result["total_steps"] >= steps
    assert without_wall(result) == without_wall(cli)
    assert curve(py_dir) == curve(cli_dir) and len(curve(py_dir)) > 0
    with open(py_dir / "result.json") as f:
        assert without_wall(json.load(f)) == without_wall(result)
    # Without a directory: the same learning, nothing written.
    assert without_wall(lfgen.train(CRAFTER, "lf", algo=algo, steps=steps, seed=5)) == without_wall(result)
    # Another seed, other episodes (the result document is too coarse to tell at this budget).
    lfgen.train(CRAFTER, "lf", algo=algo, steps=steps, seed=6, out=str(tmp_path / "seed6"))
    assert curve(tmp_path / "seed6") != curve(py_dir)


FIRST_TASK = {"goal": "navigate",
              "objects": {"arena": {"class": "wall", "width": 6, "height": 6},
                          "trees": {"class": "tree", "count": 1}}}


def test_the_random_baseline_trains_as_the_cli_does_and_its_seed_draws_its_actions(tmp_path):
    task = tmp_path / "task.json"
    task.write_text(json.dumps(FIRST_TASK))
    py = lfgen.train(CRAFTER, "lf", task=FIRST_TASK, algo="random", steps=4000, seed=5,
                     out=str(tmp_path / "py"))
    cli = json.loads(run_cli("train", "--spec", CRAFTER, "--fidelity", "lf", "--task", task,
                             "--algo", "random", "--steps", 4000, "--seed", 5, "--out",
                             tmp_path / "cli"))
    assert without_wall(py) == without_wall(cli)
    assert curve(tmp_path / "py") == curve(tmp_path / "cli")
    # It succeeds by chance on this task, and another seed draws other episodes.
    assert 0 < py["final_success_rate"] < 1
    lfgen.train(CRAFTER, "lf", task=FIRST_TASK, algo="random", steps=4000, seed=6,
                out=str(tmp_path / "seed6"))
    assert curve(tmp_path / "seed6") != curve(tmp_path / "py")
    with open(tmp_path / "py" / "config.json") as f:
        assert json.load(f)["agent"]["random"] == {"num_envs": 8}


def test_the_algorithms_are_the_registrys_and_train_refuses_others(tmp_path):
    algos = lfgen.algorithms()
    assert [a["name"] for a in algos] == ["ppo", "reinforce", "her", "random"]
    assert next(a for a in algos if a["name"] == "her")["goal_env"]
    with pytest.raises(lfgen.Error, match="unknown algorithm 'sarsa': valid ones are ppo, "
                                          "reinforce, her, random"):
        lfgen.train(CRAFTER, "lf", algo="sarsa", steps=1000, out=str(tmp_path / "x"))


def test_train_along_a_curriculum_given_as_a_list(tmp_path):
    with open(HANDCRAFTED) as f:
        cur = json.load(f)
    by_list = lfgen.train(CRAFTER, "lf", curriculum=cur["tasks"], algo="reinforce", steps=1000, seed=1)
    by_dict = lfgen.train(CRAFTER, "lf", curriculum=cur, algo="reinforce", steps=1000, seed=1)
    cli = json.loads(run_cli("train", "--spec", CRAFTER, "--fidelity", "lf", "--curriculum", HANDCRAFTED,
                             "--algo", "reinforce", "--steps", 1000, "--seed", 1, "--out", tmp_path / "c"))
    assert len(by_list["tasks"]) == len(cur["tasks"])
    assert without_wall(by_list) == without_wall(by_dict) == without_wall(cli)


def test_training_releases_the_gil():
    out = []
    t = threading.Thread(target=lambda: out.append(lfgen.train(CRAFTER, "lf", algo="reinforce", steps=200000, seed=2)))
    start = time.perf_counter()
    t.start()
    last, longest = time.perf_counter(), 0.0
    while t.is_alive():
        now = time.perf_counter()
        longest, last = max(longest, now - last), now
    t.join()
    took = time.perf_counter() - start
    assert out and took > 0.05
    assert longest < 0.5 * took, (longest, took)


def test_a_tiny_search_equals_the_cli_search(tmp_path):
    args = dict(candidates=2, width=1, depth=1, source_steps=2000, target_steps=4000, seed=3)
    doc = lfgen.optimize(CRAFTER, str(tmp_path / "py"), **args)
    run_cli("optimize", "--spec", CRAFTER, "--out", tmp_path / "cli", "--candidates", 2, "--width", 1,
            "--depth", 1, "--source-steps", 2000, "--target-steps", 4000, "--seed", 3)
    with open(tmp_path / "cli" / "curriculum.json") as f:
        cli = json.load(f)
    with open(tmp_path / "py" / "curriculum.json") as f:
        assert json.load(f) == doc
    assert without_wall(doc) == without_wall(cli)
    assert doc["tasks"][-1] == lfgen.generate(CRAFTER)["lf"]["target"]
    lines = []
    lfgen.optimize(CRAFTER, str(tmp_path / "logged"), log=lines.append, **args)
    assert any("candidates per node" in line for line in lines)
    with pytest.raises(lfgen.Error, match="candidates"):
        lfgen.optimize(CRAFTER, str(tmp_path / "bad"), candidates=10**6)


def test_a_priced_search_equals_the_cli_one_and_can_answer_no_curriculum(tmp_path):
    # HF steps = LF steps (twice that after a curriculum): crafter's LF target is out of reach at
    # these budgets, so no curriculum reaches it and the empty curriculum, priced from scratch,
    # is the answer (as the CLI's CliOptimizeTest.APricedSearchCanAnswerNoCurriculum).
    model = tmp_path / "cost_model.json"
    model.write_text(json.dumps({
        "model": "log_linear", "goals": {"navigate": 0, "break": 0, "craft": 0},
        "slopes": {"log_lf_steps": 1.0, "after_curriculum": 0.7},
        "evidence": {"rows": 0, "reached": 0, "tasks": 0, "rms_log_error": 0}}))
    args = dict(candidates=2, width=1, depth=1, source_steps=8192, target_steps=8192)
    doc = lfgen.optimize(CRAFTER, str(tmp_path / "py"), cost_model=str(model), hf_source_steps=5000,
                         **args)
    assert doc["no_curriculum"] is True
    assert len(doc["tasks"]) == 1
    assert doc["hf_cost"] == pytest.approx(8192.0)
    assert all("hf_cost" in n for n in doc["search"]["nodes"])
    run_cli("optimize", "--spec", CRAFTER, "--out", tmp_path / "cli", "--candidates", 2, "--width", 1,
            "--depth", 1, "--source-steps", 8192, "--target-steps", 8192, "--cost-model", model,
            "--hf-source-steps", 5000)
    with open(tmp_path / "cli" / "curriculum.json") as f:
        assert without_wall(doc) == without_wall(json.load(f))
    # The unpriced search of the same settings has no price on any node.
    plain = lfgen.optimize(CRAFTER, str(tmp_path / "plain"), **args)
    assert "hf_cost" not in plain and all("hf_cost" not in n for n in plain["search"]["nodes"])
    # The priced search taking the unpriced one's nodes (share_nodes, --share-nodes) finds what it
    # found alone; a search of another seed is refused, naming the difference.
    shared = lfgen.optimize(CRAFTER, str(tmp_path / "shared"), cost_model=str(model),
                            hf_source_steps=5000, share_nodes=str(tmp_path / "plain"), **args)
    assert without_wall(shared) == without_wall(doc)
    log = (tmp_path / "shared" / "search.log").read_text()
    assert log.count(" (shared)\n") == 3
    assert "(3 nodes, " in log.splitlines()[-1] and "taken from" in log.splitlines()[-1]
    with pytest.raises(lfgen.Error, match="other settings.*seed"):
        lfgen.optimize(CRAFTER, str(tmp_path / "bad"), seed=1, share_nodes=str(tmp_path / "plain"),
                       **args)
    assert not (tmp_path / "bad").exists()
    with pytest.raises(lfgen.Error, match="give the cost model too"):
        lfgen.optimize(CRAFTER, str(tmp_path / "bad"), hf_source_steps=100, **args)
    assert not (tmp_path / "bad").exists()


def test_a_tiny_experiment_equals_the_cli_summary(tmp_path):
    src = os.path.dirname(os.path.dirname(CRAFTER))
    (tmp_path / "agent.yaml").write_text("stop: {threshold: 0.1, min_episodes: 5}\n")
    config = tmp_path / "tiny.yaml"
    config.write_text(
        f"spec: {CRAFTER}\nseeds: 1\nconditions: [scratch, handcrafted]\n"
        f"handcrafted: {HANDCRAFTED}\n"
        "lf:\n  algo: reinforce\n  beam: {candidates: 1, width: 1, depth: 1}\n"
        "  source_steps: 1000\n  target_steps: 2000\n"
        "hf:\n  algo: reinforce\n  source_steps: 2000\n  target_steps: 4000\n  agent: agent.yaml\n"
        "  eval: {every: 2000, episodes: 2}\n"
    )
    summary = lfgen.experiment(str(config), str(tmp_path / "py"))
    run_cli("experiment", config, "--out", tmp_path / "cli", "--quiet", "--no-plot")
    with open(tmp_path / "cli" / "summary.json") as f:
        assert without_wall(summary) == without_wall(json.load(f))
    assert (tmp_path / "py" / "summary.md").exists()
    with pytest.raises(lfgen.Error, match="does not exist|cannot"):
        lfgen.experiment(str(tmp_path / "none.yaml"), str(tmp_path / "x"))


def test_a_tiny_fidelity_report_equals_the_cli_report(tmp_path):
    config = tmp_path / "fidelity.yaml"
    config.write_text("tasks: 2\nlf: {steps: 8192, source_steps: 4096}\n"
                      "hf: {steps: 8192, source_steps: 4096}\n")
    report = lfgen.fidelity(CRAFTER, str(tmp_path / "py"), config=str(config))
    run_cli("fidelity", "--spec", CRAFTER, "--config", config, "--out", tmp_path / "cli", "--quiet",
            "--no-plot")
    with open(tmp_path / "cli" / "fidelity.json") as f:
        assert report == json.load(f)
    assert [t["goal"] for t in report["tasks"]] == ["navigate", "break"]
    assert [p["source"] for p in report["transfer_agreement"]["pairs"]] == [0, 1]
    # Calibration: the report's document with calibration.json's added.
    cal = lfgen.fidelity(CRAFTER, str(tmp_path / "py"), config=str(config),
                         calibrate="wall.width+wall.height=0.2")
    with open(tmp_path / "py" / "calibration.json") as f:
        assert cal.pop("calibration") == json.load(f)
    assert cal == report
    with pytest.raises(lfgen.Error, match="is not a number"):
        lfgen.fidelity(CRAFTER, str(tmp_path / "py"), config=str(config), calibrate="wall.width=x")
    with pytest.raises(lfgen.Error, match="does not exist"):
        lfgen.fidelity(str(tmp_path / "none.yaml"), str(tmp_path / "x"))


def test_ctrl_c_stops_a_training_run(tmp_path):
    # A run of several seconds, interrupted after one: KeyboardInterrupt within a
    # second or two, and the run directory left as a kill leaves it: run again, it finishes.
    code = (
        "import lfgen, sys\n"
        "train = lfgen.train  # libtorch loaded (the pipeline's extension) before the clock starts\n"
        "print('started', flush=True)\n"
        f"lfgen.train({CRAFTER!r}, 'lf', algo='reinforce', steps=2_000_000, seed=1, out={str(tmp_path / 'run')!r})\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, env=os.environ.copy())
    assert p.stdout.readline().strip() == "started"
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    start = time.perf_counter()
    try:
        _, err = p.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        pytest.fail("Ctrl-C did not stop the run within 30 s")
    assert time.perf_counter() - start < 5, "the run did not stop soon after Ctrl-C"
    assert p.returncode != 0 and "KeyboardInterrupt" in err, err
    assert not (tmp_path / "run" / "result.json").exists()
    again = lfgen.train(CRAFTER, "lf", algo="reinforce", steps=2_000_000, seed=1, out=str(tmp_path / "run"))
    assert again["total_steps"] >= 2_000_000 and (tmp_path / "run" / "result.json").exists()
