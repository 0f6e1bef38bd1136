// The fidelity report's run plan (fidelity_report.h): its folder, its tasks and its runs.
#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/random.h"
#include "experiment/fidelity_report.h"
#include "experiment/inputs.h"
#include "experiment/spec_train.h"
#include "lfgen/discretization_option.h"

namespace lfgen::experiment {

namespace fs = std::filesystem;

FidelityReport::FidelityReport(const std::string& spec_path, const FidelityConfig& cfg,
                               const RunnerOptions& opts, Comm& comm, FidelityVariant variant)
    : spec_path_(fs::absolute(spec_path).lexically_normal().string()),
      cfg_(cfg),
      campaign_(opts, comm),
      variant_(std::move(variant)),
      base_spec_(oomdp::load_spec(spec_path)),
      spec_(with_discretization(base_spec_, variant_.params, variant_.x)),
      base_lf_(lf_gen(base_spec_)),
      lf_(lf_gen(spec_)),
      out_(opts.out_dir),
      lf_agent_(cfg.lf.agent(oomdp::Fidelity::kLow)),
      hf_agent_(cfg.hf.agent(oomdp::Fidelity::kHigh)),
      lf_steps_(cfg.lf.steps.value_or(spec_.curriculum.target_steps)),
      hf_steps_(cfg.hf.steps.value_or(kFidelityHfDefaultSteps)),
      lf_source_steps_(cfg.lf.source_steps.value_or(spec_.curriculum.source_steps)),
      hf_source_steps_(cfg.hf.source_steps.value_or(kFidelityHfDefaultSourceSteps)),
      pairs_(cfg.transfer.value_or(cfg.tasks)) {}

void FidelityReport::prepare() {
  if (lf_tasks_.empty()) draw_tasks();
}

FidelityResult FidelityReport::run() {
  const Json config = config_json();
  if (variant_.checks) {
    campaign_.open(config, experiment_inputs(base_spec_, lf_agent_, hf_agent_),
                   "a fidelity report");
  } else {
    campaign_.open_within(config, "a calibration candidate");
  }
  prepare();
  if (campaign_.writer()) {
    write_file_if_changed((out_ / "tasks.json").string(), tasks_json().dump(2) + "\n");
  }
  const std::vector<RunKey> keys = plan();
  const auto records = campaign_.run_all(
      static_cast<int>(keys.size()), [&](int k) { return run_one(keys[k]); },
      [&](const RunRecord& record, double) {
        const FidelityRun r = fidelity_run(record);
        const std::string what = r.kind == RunKind::kTask ? fmt::format("task {}", r.task)
                                 : r.kind == RunKind::kTarget
                                     ? std::string("target")
                                     : fmt::format("task {} then target", r.task);
        return fmt::format("{} {}: {}", what, r.fidelity,
                           r.metrics.censored
                               ? fmt::format("not reached in {} steps", r.budget)
                               : fmt::format("reached in {} steps", r.metrics.time_to_threshold));
      });
  if (!campaign_.writer()) return {};
  return write_report(records);
}

int FidelityReport::source_task(int j) const {
  return static_cast<int>(static_cast<long long>(j) * cfg_.tasks / pairs_);
}

Json FidelityReport::config_json() const {
  Json j = cfg_.to_json();
  j["spec"] = spec_path_;
  if (!variant_.params.empty()) j["discretization"] = variant_.label;
  return j;
}

// The LF tasks are drawn in the spec's own LF task space and mapped to HF; a variant's LF
// tasks are those HF tasks mapped back through its own mapping, so that every variant is
// compared on the same HF tasks.
void FidelityReport::draw_tasks() {
  const auto space = curriculum::TaskSpace::for_spec(base_spec_, base_lf_);
  const auto drawn = draw_fidelity_tasks(space, cfg_.tasks, cfg_.seed, cfg_.goals, cfg_.max_size);
  for (const auto& t : drawn) hf_tasks_.push_back(base_lf_.to_hf(t));
  if (variant_.params.empty()) {
    lf_tasks_ = drawn;
    return;
  }
  const auto variant_space = curriculum::TaskSpace::for_spec(spec_, lf_);
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    lf_tasks_.push_back(lf_.to_lf(hf_tasks_[i]));
    if (!variant_space.valid(lf_tasks_.back(), {})) {
      throw Error(fmt::format(
          "with {}, task {} ({}) maps to an LF task that is not valid ({}): choose another X",
          variant_.label, i, hf_tasks_[i].describe(),
          variant_space.why_invalid(lf_tasks_.back(), {})));
    }
  }
}

Json FidelityReport::tasks_json() const {
  Json tasks = Json::array();
  for (std::size_t i = 0; i < lf_tasks_.size(); ++i) {
    tasks.push_back(Json{{"index", i}, {"lf", lf_tasks_[i]}, {"hf", hf_tasks_[i]}});
  }
  return tasks;
}

// Each drawn task in both fidelities; with transfer pairs, the target and each pair too.
std::vector<RunKey> FidelityReport::plan() const {
  std::vector<RunKey> keys;
  for (int i = 0; i < cfg_.tasks; ++i) {
    keys.push_back({RunKind::kTask, i, true});
    keys.push_back({RunKind::kTask, i, false});
  }
  if (pairs_ > 0) {
    keys.push_back({RunKind::kTarget, 0, true});
    keys.push_back({RunKind::kTarget, 0, false});
    for (int j = 0; j < pairs_; ++j) {
      keys.push_back({RunKind::kTransfer, source_task(j), true});
      keys.push_back({RunKind::kTransfer, source_task(j), false});
    }
  }
  return keys;
}

fs::path FidelityReport::run_dir(const RunKey& key) const {
  fs::path parent = !key.lf && !variant_.hf_runs.empty() ? variant_.hf_runs
                                                         : out_ / "runs" / (key.lf ? "lf" : "hf");
  switch (key.kind) {
    case RunKind::kTask:
      return parent / fmt::format("task_{}", key.task);
    case RunKind::kTarget:
      return parent / "target";
    case RunKind::kTransfer:
      return parent / fmt::format("transfer_{}", key.task);
  }
  return parent;
}

RunRecord FidelityReport::run_one(const RunKey& key) {
  const bool lf = key.lf;
  const rl::AgentFile& file = lf ? lf_agent_ : hf_agent_;
  const StageConfig& stage = lf ? cfg_.lf : cfg_.hf;
  const std::string fidelity = lf ? "lf" : "hf";
  const long long budget = lf ? lf_steps_ : hf_steps_;
  const fs::path dir = run_dir(key);
  SpecTrainRequest req;
  req.spec_path = spec_path_;
  req.fidelity = lf ? oomdp::Fidelity::kLow : oomdp::Fidelity::kHigh;
  const oomdp::Task& target = lf ? lf_.lf_target : spec_.target;
  const oomdp::Task& task = lf ? lf_tasks_[key.task] : hf_tasks_[key.task];
  switch (key.kind) {
    case RunKind::kTask:
      req.task = task;
      req.tasks_name = fmt::format("task {} ({})", key.task, fidelity);
      req.seed = derive_seed(cfg_.seed, 100 + static_cast<std::uint64_t>(key.task));
      break;
    case RunKind::kTarget:
      req.task = target;
      req.tasks_name = fmt::format("the target ({})", fidelity);
      req.seed = derive_seed(cfg_.seed, 99);
      break;
    case RunKind::kTransfer:
      req.curriculum = curriculum::Curriculum{fidelity, {task, target}};
      req.tasks_name = fmt::format("task {} then the target ({})", key.task, fidelity);
      req.seed = derive_seed(cfg_.seed, 20000 + static_cast<std::uint64_t>(key.task));
      req.source_steps = lf ? lf_source_steps_ : hf_source_steps_;
      break;
  }
  req.algo = stage.algo;
  req.steps = budget;
  req.config_path = stage.agent_file;
  req.out = dir.string();
  if (file.stop.on_evaluation()) {
    // The criterion's evaluations are the run's (as in the experiment's HF runs).
    req.eval_every = file.stop.eval_every;
    req.eval_episodes = file.stop.eval_episodes;
  }
  // The HF side does not depend on the variant: its runs are the spec's own.
  const rl::TrainResult result = train_on_spec(lf ? spec_ : base_spec_, req);
  return read_run_record(
      dir.string(), result,
      Json{{"fidelity", fidelity}, {"kind", name_of(key.kind)}, {"task", key.task}}, budget, false);
}

FidelityRun FidelityReport::fidelity_run(const RunRecord& record) const {
  FidelityRun r;
  r.fidelity = record.key.at("fidelity").get<std::string>();
  r.kind = parse_enum<RunKind>(record.key.at("kind").get<std::string>());
  r.task = record.key.at("task").get<int>();
  r.budget = record.budget;
  r.metrics = record.metrics(r.fidelity == "lf" ? lf_agent_.stop : hf_agent_.stop);
  const rl::TaskResult& last = record.train_result.tasks.back();
  r.trainer_steps_to_threshold = last.steps_to_threshold;
  r.final_success = last.final_success_rate;
  r.wall_seconds = record.train_result.wall_seconds;
  return r;
}

}  // namespace lfgen::experiment
