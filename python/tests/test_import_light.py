"""`import lfgen` and stepping an env load neither libtorch nor the RL layer (issue 23: a
subprocess worker pays only for what it uses); the pipeline's functions load them on first use,
and their refusals are still lfgen.Error."""
import json
import os
import subprocess
import sys

from conftest import CRAFTER

PROBE = """
import json, sys
import lfgen
env = lfgen.make(sys.argv[1], "lf", seed=0)
env.reset()
env.step(0)
vec = lfgen.VectorEnv(sys.argv[1], "lf", num_envs=2, seed=0)
vec.step(vec.action_space.sample())
lfgen.generate(sys.argv[1])
def libs():
    with open("/proc/self/maps") as f:
        return sorted({l.split()[-1].rsplit("/", 1)[-1] for l in f if ".so" in l})
before = {"libs": libs(), "modules": sorted(m for m in sys.modules if "torch" in m or "_lfgen" in m)}
if len(sys.argv) > 2:
    train = lfgen.train
    try:
        lfgen.train("/nonexistent/spec.yaml", "lf")
        error = None
    except lfgen.Error as e:
        error = str(e)
    after = {"libs": libs(), "same": train is lfgen._lfgen_rl.train, "error": error}
else:
    after = None
print(json.dumps({"before": before, "after": after}))
"""


def _probe(*extra):
    r = subprocess.run([sys.executable, "-c", PROBE, CRAFTER, *extra], capture_output=True,
                       text=True, timeout=120, env=dict(os.environ))
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.splitlines()[-1])


def test_import_and_envs_load_no_libtorch():
    before = _probe()["before"]
    assert not [l for l in before["libs"] if "torch" in l or "libc10" in l], before["libs"]
    assert before["modules"] == ["lfgen._lfgen"], before["modules"]


def test_the_pipeline_loads_libtorch_on_first_use_and_raises_lfgen_error():
    out = _probe("pipeline")
    assert any(l.startswith("libtorch_cpu") for l in out["after"]["libs"])
    assert out["after"]["same"]
    assert "/nonexistent/spec.yaml" in out["after"]["error"]


def test_the_pipeline_names_are_listed_before_their_first_use():
    import lfgen

    for name in ("train", "optimize", "experiment", "fidelity", "algorithms"):
        assert name in dir(lfgen) and name in lfgen.__all__
