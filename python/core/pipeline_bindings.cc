// lfgen.train, lfgen.optimize, lfgen.experiment and lfgen.fidelity: the pipeline's runs with the
// semantics of `lfgen train`, `lfgen optimize`, `lfgen experiment` and `lfgen fidelity` (the same
// library functions), the GIL released while they run. Each returns the run's result document as a
// dict.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "bindings.h"
#include "convert.h"
#include "curriculum/curriculum.h"
#ifdef LFGEN_WITH_TORCH
#include "experiment/fidelity.h"
#include "experiment/runner.h"
#include "experiment/spec_optimize.h"
#include "experiment/spec_train.h"
#endif
#include "oomdp/spec.h"
#include "rl/algorithm.h"

namespace lfgen::python {
namespace {

#ifdef LFGEN_WITH_TORCH

// A curriculum given as {"tasks": [...]} (the file form), or a list of task dicts / Tasks.
curriculum::Curriculum curriculum_from_py(const py::handle& c) {
  if (py::isinstance<py::dict>(c)) return curriculum_dict_from_py(c);
  if (!py::isinstance<py::list>(c) && !py::isinstance<py::tuple>(c)) {
    throw Error("curriculum must be a dict {\"tasks\": [...]} or a list of tasks");
  }
  curriculum::Curriculum out;
  int i = 0;
  for (const auto& t : c) {
    auto task = task_from_py(t, "curriculum[" + std::to_string(i++) + "]");
    if (!task) throw Error("curriculum[" + std::to_string(i - 1) + "] is None; give a task");
    out.tasks.push_back(std::move(*task));
  }
  return out;
}

// A log sink: False: none; True: stderr; a callable: called with each line (holding the GIL).
std::function<void(const std::string&)> log_sink(const py::object& log) {
  if (log.is_none() || (py::isinstance<py::bool_>(log) && !log.cast<bool>())) return {};
  if (py::isinstance<py::bool_>(log)) {
    return [](const std::string& line) { std::cerr << line << "\n"; };
  }
  if (!PyCallable_Check(log.ptr())) throw Error("log must be a bool or a callable taking a line");
  return [log](const std::string& line) {
    py::gil_scoped_acquire acquire;
    try {
      log(line);
    } catch (py::error_already_set& e) {
      e.discard_as_unraisable("lfgen log callback");
    }
  };
}

// Thrown by the interrupt check to unwind a run; the KeyboardInterrupt it saw stays set.
struct Interrupted {};

// A per-episode hook that lets Ctrl-C stop a run: at most every 0.2 s it takes the GIL and runs
// Python's signal handlers. Only on the main thread (where Python handles signals); elsewhere
// no hook, so that the run never waits for the GIL.
std::function<void(const rl::EpisodeRecord&)> interrupt_check() {
  const py::object threading = py::module_::import("threading");
  if (!threading.attr("current_thread")().is(threading.attr("main_thread")())) return {};
  auto last =
      std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  return [last](const rl::EpisodeRecord&) {
    const auto now = std::chrono::steady_clock::now();
    if (now - *last < std::chrono::milliseconds(200)) return;
    *last = now;
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) throw Interrupted{};
  };
}

py::object train(const std::string& spec_path, const std::string& fidelity, const py::object& task,
                 const py::object& curriculum, const std::string& algo, long long steps,
                 std::uint64_t seed, const std::string& config, const std::string& out,
                 long long eval_every, int eval_episodes, bool progress) {
  experiment::SpecTrainRequest r;
  r.spec_path = spec_path;
  r.fidelity = fidelity_from_py(fidelity);
  r.task = task_from_py(task, "task");
  if (!curriculum.is_none()) {
    r.curriculum = curriculum_from_py(curriculum);
    r.tasks_name = "curriculum";
  }
  r.algo = algo;
  r.steps = steps;
  r.seed = seed;
  r.config_path = config;
  r.out = out;
  r.eval_every = eval_every;
  r.eval_episodes = eval_episodes;
  r.progress = progress ? rl::Progress::kPlain : rl::Progress::kNone;
  if (eval_episodes < 1 || eval_episodes > 4096) {
    throw Error("eval_episodes must be 1..4096, got " + std::to_string(eval_episodes));
  }
  if (eval_every < 0) throw Error("eval_every must be >= 0 (0: never)");
  r.on_episode = interrupt_check();
  Json doc;
  try {
    py::gil_scoped_release release;
    doc = experiment::train_on_spec(oomdp::load_spec(spec_path), r).to_json();
  } catch (const Interrupted&) {
    throw py::error_already_set();  // the KeyboardInterrupt (or the handler's exception)
  }
  return to_py(doc);
}

py::object optimize(const std::string& spec_path, const std::string& out, std::uint64_t seed,
                    int jobs, const std::string& config, const std::string& algo,
                    std::optional<int> candidates, std::optional<int> width,
                    std::optional<int> depth, std::optional<long long> source_steps,
                    std::optional<long long> target_steps, bool baselines,
                    const std::string& handcrafted, const std::string& cost_model,
                    std::optional<long long> hf_source_steps, const std::string& share_nodes,
                    const py::object& log) {
  experiment::SpecOptimizeRequest r;
  r.spec_path = spec_path;
  r.out = out;
  r.seed = seed;
  r.jobs = jobs;
  r.config_path = config;
  r.algo = algo;
  r.candidates = candidates;
  r.width = width;
  r.depth = depth;
  r.source_steps = source_steps;
  r.target_steps = target_steps;
  r.baselines = baselines;
  r.handcrafted = handcrafted;
  r.cost_model = cost_model;
  r.hf_source_steps = hf_source_steps;
  r.share_nodes = share_nodes;
  r.log = log_sink(log);
  Json doc;
  {
    py::gil_scoped_release release;
    doc = experiment::optimize_on_spec(oomdp::load_spec(spec_path), r).document;
  }
  return to_py(doc);
}

py::object run_experiment(const std::string& config, const std::string& out, int jobs, bool quiet) {
  if (jobs < 1) throw Error("jobs must be at least 1, got " + std::to_string(jobs));
  Json summary;
  {
    py::gil_scoped_release release;
    experiment::Comm one_process;
    summary = experiment::run_experiment_file(config, {out, jobs, quiet}, one_process).summary;
  }
  return to_py(summary);
}

py::object run_fidelity(const std::string& spec, const std::string& out, const std::string& config,
                        int jobs, bool quiet, const std::string& calibrate) {
  if (jobs < 1) throw Error("jobs must be at least 1, got " + std::to_string(jobs));
  Json report;
  {
    py::gil_scoped_release release;
    experiment::Comm one_process;
    auto r =
        experiment::run_fidelity_file(spec, config, {out, jobs, quiet}, one_process, calibrate);
    report = std::move(r.report);
    if (!calibrate.empty()) report["calibration"] = std::move(r.calibration);
  }
  return to_py(report);
}

#else
// Built without libtorch (LFGEN_WITH_TORCH=OFF): the runs that train agents are refused.
[[noreturn]] void no_torch() {
  throw Error(
      "this lfgen was built without the RL agents (LFGEN_WITH_TORCH=OFF); rebuild with "
      "-DLFGEN_WITH_TORCH=ON to train, optimize or run experiments");
}
py::object train(const std::string&, const std::string&, const py::object&, const py::object&,
                 const std::string&, long long, std::uint64_t, const std::string&,
                 const std::string&, long long, int, bool) {
  no_torch();
}
py::object optimize(const std::string&, const std::string&, std::uint64_t, int, const std::string&,
                    const std::string&, std::optional<int>, std::optional<int>, std::optional<int>,
                    std::optional<long long>, std::optional<long long>, bool, const std::string&,
                    const std::string&, std::optional<long long>, const py::object&) {
  no_torch();
}
py::object run_experiment(const std::string&, const std::string&, int, bool) {
  no_torch();
}
py::object run_fidelity(const std::string&, const std::string&, const std::string&, int, bool,
                        const std::string&) {
  no_torch();
}
#endif

}  // namespace

void bind_pipeline(py::module_& m) {
  m.def(
      "algorithms",
      [] {
        py::list out;
        for (const rl::Algorithm& a : rl::algorithms()) {
          py::dict d;
          d["name"] = a.name;
          d["summary"] = a.summary;
          d["discrete_actions"] = a.discrete_actions;
          d["box_actions"] = a.box_actions;
          d["goal_env"] = a.goal_env;
          out.append(d);
        }
        return out;
      },
      R"(The registered algorithms, in order: a list of dicts with name (what `algo` takes),
summary, and what each needs of an env (discrete_actions, box_actions, goal_env).)");
  m.def("train", &train, py::arg("spec"), py::arg("fidelity"), py::kw_only(),
        py::arg("task") = py::none(), py::arg("curriculum") = py::none(), py::arg("algo") = "ppo",
        py::arg("steps") = 0, py::arg("seed") = 0, py::arg("config") = "", py::arg("out") = "",
        py::arg("eval_every") = 0, py::arg("eval_episodes") = 32, py::arg("progress") = false,
        R"(Trains an agent as `lfgen train` does; returns result.json's document as a dict.

spec: spec file (YAML). fidelity: "lf" or "hf".
task: one task (dict or lfgen.Task); default the fidelity's target task.
curriculum: {"tasks": [...]} or a list of tasks, the last one the target (not with task).
algo: a registered algorithm (lfgen.algorithms() lists them). steps: step budget of each task; 0: LF the spec's curriculum
  budgets (source_steps / target_steps), HF 20,000,000.
seed: seeds the agent (derive_seed(seed, 1)) and the envs (derive_seed(seed, 2)); the same
  seed gives the same result as `lfgen train --seed`.
config: agent file (YAML: threads, a section per algorithm, stop, checkpoint_every); "" the
  defaults.
out: run directory (config.json, curve.csv, checkpoint.bin, result.json); "" writes nothing.
  A finished directory is not trained again; a cut-off one resumes.
eval_every, eval_episodes: evaluate the target's policy every N steps into out/eval.csv.
progress: print progress lines on stderr.
The GIL is released while training; Ctrl-C (on the main thread) stops the run within about
0.2 s of an episode end, as a kill would: run again on the same out, it resumes.)");
  m.def("optimize", &optimize, py::arg("spec"), py::arg("out"), py::kw_only(), py::arg("seed") = 0,
        py::arg("jobs") = 1, py::arg("config") = "", py::arg("algo") = "ppo",
        py::arg("candidates") = py::none(), py::arg("width") = py::none(),
        py::arg("depth") = py::none(), py::arg("source_steps") = py::none(),
        py::arg("target_steps") = py::none(), py::arg("baselines") = false,
        py::arg("handcrafted") = "", py::arg("cost_model") = "",
        py::arg("hf_source_steps") = py::none(), py::arg("share_nodes") = "",
        py::arg("log") = false,
        R"(The LF curriculum search (ACuTE beam search) as `lfgen optimize` runs it.

Writes out/curriculum.json and out/search.log and returns curriculum.json's document (the best
LF curriculum under "tasks", its score, every node of the search) as a dict.
candidates, width, depth, source_steps, target_steps: override the spec's curriculum section.
jobs: candidates trained in parallel. baselines: also score the none, random and (with
handcrafted, a curriculum file) handcrafted curricula. cost_model: an HF cost model (the
cost_model.json that `lfgen fidelity` writes), as --cost-model: the priced search, whose answer
may be no curriculum (curriculum.json's "no_curriculum"); hf_source_steps: the HF budget per
source task that caps a source's predicted HF steps (needs cost_model), as --hf-source-steps.
share_nodes: an earlier search's out of the same settings and seed (priced or not), as
--share-nodes: its trained nodes are taken instead of trained again, with the same result.
log: False, True (stderr) or a callable
taking each line. The GIL is released while the search runs.)");
  m.def("experiment", &run_experiment, py::arg("config"), py::arg("out"), py::kw_only(),
        py::arg("jobs") = 1, py::arg("quiet") = true,
        R"(The paper's experiment end to end, as `lfgen experiment CONFIG --out OUT` runs it
(one process; no plot). Returns summary.json's document as a dict; out/summary.md holds the
table. A finished experiment is not run again; a cut-off one resumes. jobs: runs trained in
parallel. quiet: no progress lines. The GIL is released while it runs.)");
  m.def("fidelity", &run_fidelity, py::arg("spec"), py::arg("out"), py::kw_only(),
        py::arg("config") = "", py::arg("jobs") = 1, py::arg("quiet") = true,
        py::arg("calibrate") = "",
        R"(LF against HF on tasks drawn from the spec, as `lfgen fidelity --spec SPEC --out OUT`
runs it (one process; no plot). config: fidelity config (YAML: tasks, seed, transfer, lf/hf
algo, agent, steps, source_steps); "" every default. Returns fidelity.json's document as a dict
(per-task LF and HF steps to threshold, qualification, difficulty and transfer agreement with
their intervals); out/fidelity.md holds the tables, out/timing.json the wall-clock
qualification. calibrate: "CLASS.PARAM=X1,X2,..." as `--calibrate`; the document then also has
"calibration", calibration.json's. A finished report is not run again; a cut-off one resumes.
The GIL is released while it runs.)");
}

}  // namespace lfgen::python
