"""The spec's values from Python: LF_Gen, AffineMap, Task, transfer, and the error type."""
import json
import os
import time

import pytest

import lfgen
from conftest import CRAFTER, HANDCRAFTED, SRC, run_cli


def test_generate_gives_the_lf_target_and_the_mapping():
    doc = lfgen.generate(CRAFTER)
    assert doc["lf"]["target"]["objects"]["arena"]["width"] == 12
    assert doc["lf"]["classes"]["wall"]["width"]["range"] == [4, 12]
    assert doc["mapping"]["arena"]["width"] == {"k": 0.25, "l": 0}
    with open(os.path.join(SRC, "tests", "golden", "crafter_generate.json")) as f:
        assert doc == json.load(f)


def test_generate_equals_the_cli_document():
    assert lfgen.generate(CRAFTER) == json.loads(run_cli("generate", CRAFTER))


def test_affine_map_maps_both_ways_and_round_trips_the_target():
    f = lfgen.AffineMap(CRAFTER)
    assert f.get("arena", "width") == (0.25, 0.0)
    lf_target = lfgen.Task(lfgen.generate(CRAFTER)["lf"]["target"])
    hf = f.to_hf(lf_target)
    assert isinstance(hf, lfgen.Task)
    assert hf.to_dict()["objects"]["arena"]["width"] == 3.0
    assert f.to_lf(hf) == lf_target
    # to_lf rounds into the LF range: 2.1 m / 0.25 = 8.4 -> 8 cells.
    d = hf.to_dict()
    d["objects"]["arena"]["width"] = 2.1
    assert f.to_lf(d).to_dict()["objects"]["arena"]["width"] == 8
    plain = lfgen.AffineMap.from_dict(f.to_dict())
    assert plain == f and plain.to_hf(lf_target) == hf
    with pytest.raises(lfgen.Error, match="LF domain"):
        plain.to_lf(hf)
    with pytest.raises(lfgen.Error):
        f.get("arena", "depth")


def test_task_values_are_immutable_and_compare_by_value():
    d = {"goal": "navigate", "objects": {"arena": {"class": "wall", "width": 6, "height": 6}}}
    t = lfgen.Task(d)
    d["goal"] = "craft"
    assert t.goal == "navigate" and t == lfgen.Task(t.to_dict())
    t.validate(CRAFTER, "lf")
    with pytest.raises(lfgen.Error, match="width"):
        lfgen.Task({"goal": "navigate", "objects": {"arena": {"class": "wall", "width": 40, "height": 6}}}).validate(CRAFTER, "lf")


def test_transfer_and_to_hf_follow_the_mapping_and_equal_the_cli(tmp_path):
    with open(HANDCRAFTED) as f:
        lf_curriculum = json.load(f)
    hf = lfgen.transfer(CRAFTER, lf_curriculum)
    assert hf["fidelity"] == "hf"
    assert hf["tasks"][0]["objects"]["arena"]["width"] == 1.5
    assert lfgen.to_hf(CRAFTER, lf_curriculum["tasks"][1])["objects"]["arena"]["width"] == 2.0
    noisy = lfgen.transfer(CRAFTER, lf_curriculum, noise=True, seed=2)
    assert noisy == lfgen.transfer(CRAFTER, lf_curriculum, noise=True, seed=2)
    assert noisy != hf
    assert hf == json.loads(run_cli("transfer", "--spec", CRAFTER, "--curriculum", HANDCRAFTED))
    assert noisy == json.loads(
        run_cli("transfer", "--spec", CRAFTER, "--curriculum", HANDCRAFTED, "--noise", "--seed", 2)
    )


def test_every_refused_input_is_lfgen_error_with_the_cpp_message():
    assert issubclass(lfgen.Error, Exception)
    with pytest.raises(lfgen.Error, match="does not exist"):
        lfgen.generate("/no/such/spec.yaml")
    with pytest.raises(lfgen.Error, match="fidelity"):
        lfgen.make(CRAFTER, "mf")
    with pytest.raises(lfgen.Error, match="max_stepz"):  # the unknown option, named
        lfgen.make(CRAFTER, "lf", max_stepz=3)
    with pytest.raises(lfgen.Error, match="goal"):
        lfgen.make(CRAFTER, "lf", task={"goal": "fly", "objects": {}})
    with pytest.raises(lfgen.Error, match="must be a number"):
        lfgen.make(CRAFTER, "lf", max_steps="ten")
    with pytest.raises(lfgen.Error, match="task must be"):
        lfgen.make(CRAFTER, "lf", task=42)
    with pytest.raises(lfgen.Error, match="curriculum"):
        lfgen.transfer(CRAFTER, {"fidelity": "lf"})
    with pytest.raises(lfgen.Error, match="lfgen.make"):
        lfgen.Env(CRAFTER, "lf")  # the module's old constructor points to make
    with pytest.raises(lfgen.Error, match="num_envs"):
        lfgen.VectorEnv(CRAFTER, "lf", 0)
    with pytest.raises(lfgen.Error, match="algo|ppo"):
        lfgen.train(CRAFTER, "lf", algo="dqn", steps=10)
    with pytest.raises(lfgen.Error, match="not both"):
        lfgen.train(CRAFTER, "lf", task=lfgen.generate(CRAFTER)["lf"]["target"], curriculum=[], steps=10)


def test_refused_values_and_pipeline_inputs_name_the_problem(tmp_path):
    with pytest.raises(lfgen.Error, match="k"):
        lfgen.AffineMap.from_dict({"arena": {"width": {"k": 0, "l": 0}}})  # k = 0 has no inverse
    with pytest.raises(lfgen.Error, match="goal"):
        lfgen.Task({"objects": {}})
    with pytest.raises(lfgen.Error, match="JSON"):
        lfgen.transfer(CRAFTER, {"fidelity": "lf", "tasks": [float("nan")]})
    with pytest.raises(lfgen.Error, match="no_such.yaml"):
        lfgen.train(CRAFTER, "lf", algo="reinforce", steps=10, config=str(tmp_path / "no_such.yaml"))
    (tmp_path / "file").write_text("x")
    with pytest.raises(lfgen.Error, match="cannot create"):
        lfgen.train(CRAFTER, "lf", algo="reinforce", steps=1000, out=str(tmp_path / "file" / "run"))
    with pytest.raises(lfgen.Error, match="steps"):
        lfgen.train(CRAFTER, "lf", steps=10**17)
    with pytest.raises(lfgen.Error, match="jobs"):
        lfgen.experiment(os.path.join(SRC, "configs", "crafter.yaml"), str(tmp_path / "x"), jobs=0)


def test_values_python_cannot_write_as_json_are_one_line_errors():
    # NaN, infinity: json.dumps's message, without the stack pybind11 would append; nesting past
    # lfgen's JSON limits (also past Python's recursion limit, once a RecursionError): the CLI's
    # message, the value being read by the CLI's reader as it is walked.
    nested = []
    inner = nested
    for _ in range(100000):
        inner.append([])
        inner = inner[0]
    shallow = []
    inner = shallow
    for _ in range(100):
        inner.append([])
        inner = inner[0]
    cases = [({"arena": {"width": {"k": float("nan"), "l": 0}}}, "Out of range float values"),
             ({"arena": {"width": {"k": float("inf"), "l": 0}}}, "Out of range float values"),
             ({"arena": nested}, "nest deeper than 64 levels"),
             ({"arena": shallow}, "nest deeper than 64 levels")]
    for mapping, expected in cases:
        with pytest.raises(lfgen.Error) as e:
            lfgen.AffineMap.from_dict(mapping)
        assert expected in str(e.value)
        assert "\n" not in str(e.value), str(e.value)


def test_values_past_the_readers_limits_are_refused_as_they_are_read():
    # 400,000 objects: once converted whole with json.dumps and parsed (more than 30 s); now the
    # reader of a task file counts while the dict is walked and refuses the 1001st object.
    task = {"goal": "craft", "objects": {f"o{i}": {"class": "tree", "count": 1} for i in range(400000)}}
    mapping = {f"o{i}": {"count": {"k": 1.0, "l": 0.0}} for i in range(400000)}
    cases = [(lambda: lfgen.Task(task), "task is beyond what lfgen reads: an object has more than "
              "1000 members (a task holds at most 1000 objects)"),
             (lambda: lfgen.make(CRAFTER, "lf", task=task), "a task holds at most 1000 objects"),
             (lambda: lfgen.transfer(CRAFTER, {"fidelity": "lf", "tasks": [task]}),
              "a task holds at most 1000 objects"),
             (lambda: lfgen.AffineMap.from_dict(mapping), "the mapping is beyond what lfgen reads: "
              "an object has more than 1000 members (a mapping has an entry for each object of a "
              "task, at most 1000)")]
    for call, expected in cases:
        t0 = time.perf_counter()
        with pytest.raises(lfgen.Error) as e:
            call()
        elapsed = time.perf_counter() - t0
        assert expected in str(e.value)
        assert elapsed < 0.5, f"{expected}: {elapsed:.2f} s"
    # The reader's other refusals, as for a file: a key json.dumps would write twice (1 and "1"),
    # a fidelity the curriculum is not used in.
    with pytest.raises(lfgen.Error, match="has the key '1' twice in one object"):
        lfgen.AffineMap.from_dict({"a": {1: {"k": 1, "l": 0}, "1": {"k": 2, "l": 0}}})
    with open(HANDCRAFTED) as f:
        hf_curriculum = dict(json.load(f), fidelity="hf")
    with pytest.raises(lfgen.Error, match="it is an HF curriculum"):
        lfgen.transfer(CRAFTER, hf_curriculum)
    # What json.dumps takes is taken alike: tuples, int/float/bool/None keys, big integers.
    m = lfgen.AffineMap.from_dict({"arena": {"width": {"k": 2**63, "l": -(2**63)}}})
    assert m.get("arena", "width") == (2.0**63, -(2.0**63))
    with pytest.raises(lfgen.Error, match="Object of type set is not JSON serializable"):
        lfgen.AffineMap.from_dict({"arena": {"width": {"k": {1}, "l": 0}}})


def test_help_explains_make_and_the_pipeline():
    doc = lfgen.make.__doc__
    for arg in ("spec", "fidelity", "task", "seed", "render_mode", "env_options", "lfgen.Error"):
        assert arg in doc
    for fn in (lfgen.train, lfgen.optimize, lfgen.experiment, lfgen.generate, lfgen.transfer):
        assert len(fn.__doc__) > 100
    assert "same-step" in lfgen.vector.__doc__ and "autoreset" in lfgen.VectorEnv.__doc__.lower() + lfgen.vector.__doc__.lower()


@pytest.mark.parametrize("module", ["_lfgen", "_lfgen_rl"])
def test_the_type_stubs_name_exactly_what_the_extension_defines(module):
    import ast
    import importlib

    stub = os.path.join(os.path.dirname(lfgen.__file__), module + ".pyi")
    with open(stub) as f:
        tree = ast.parse(f.read())
    stubbed = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    ext = importlib.import_module("lfgen." + module)
    defined = {n for n in dir(ext) if not n.startswith("__")}
    assert stubbed == defined
