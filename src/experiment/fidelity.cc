#include "experiment/fidelity.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/folder_lock.h"
#include "base/kill_point.h"
#include "base/parallel.h"
#include "base/quote.h"
#include "base/random.h"
#include "experiment/config_yaml.h"
#include "experiment/inputs.h"
#include "experiment/metrics.h"
#include "experiment/run_files.h"
#include "experiment/spec_train.h"
#include "lfgen/discretization_option.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"
#include "rl/config.h"

namespace lfgen::experiment {

namespace fs = std::filesystem;
using namespace config_yaml;

namespace {

FidelityStage read_fidelity_stage(const std::string& file, const YAML::Node& n,
                                  const std::string& where) {
  FidelityStage s;
  if (!n.IsDefined()) return s;
  check_keys(file, n, where, {"algo", "agent", "steps", "source_steps"});
  if (n["algo"]) {
    s.algo = text(file, n["algo"], where + ".algo");
    if (s.algo != "ppo" && s.algo != "reinforce" && s.algo != "her") {
      fail(file, n["algo"], where + ".algo",
           quote(s.algo) + " is unknown: use ppo, reinforce or her");
    }
  }
  if (n["agent"]) s.agent_file = resolve(file, text(file, n["agent"], where + ".agent"));
  if (n["steps"]) s.steps = integer(file, n["steps"], where + ".steps", 1, oomdp::kMaxSteps);
  if (n["source_steps"]) {
    s.source_steps = integer(file, n["source_steps"], where + ".source_steps", 1, oomdp::kMaxSteps);
  }
  return s;
}

Json stage_json(const FidelityStage& s) {
  Json o = Json{{"algo", s.algo}, {"agent", s.agent_file}};
  if (s.steps) o["steps"] = *s.steps;
  if (s.source_steps) o["source_steps"] = *s.source_steps;
  return o;
}

rl::AgentFile agent_file(const FidelityStage& s, oomdp::Fidelity f) {
  return rl::agent_file_for(s.algo, f, s.agent_file);
}

// What a run trains: a drawn task from scratch (runs/F/task_K), the target from scratch
// (runs/F/target) or the source task K and then the target (runs/F/transfer_K).
enum class RunKind { kTask, kTarget, kTransfer };

const char* kind_name(RunKind k) {
  switch (k) {
    case RunKind::kTask:
      return "task";
    case RunKind::kTarget:
      return "target";
    case RunKind::kTransfer:
      return "transfer";
  }
  return "";
}

RunKind kind_from_name(const std::string& s) {
  if (s == "target") return RunKind::kTarget;
  if (s == "transfer") return RunKind::kTransfer;
  return RunKind::kTask;
}

struct RunKey {
  RunKind kind = RunKind::kTask;
  int task = 0;  // the drawn task (kTask, kTransfer); 0 for kTarget
  bool lf = true;
};

// One run in one fidelity, as it crosses between ranks.
struct FidelityRun {
  std::string fidelity;  // "lf" | "hf"
  RunKind kind = RunKind::kTask;
  int task = 0;
  long long budget = 0;  // of the run's last task
  // The run's last task: the drawn task or the target; time_to_threshold and censored are what
  // the report uses, metrics.offset the steps spent on the source task first (kTransfer).
  RunMetrics metrics;
  std::optional<long long> trainer_steps_to_threshold;  // the trainer's, of the last task
  double final_success = 0.0;  // the trainer's final success rate of the last task
  double wall_seconds = 0.0;
};

Json run_json(const FidelityRun& r) {
  return Json{{"fidelity", r.fidelity},
              {"kind", kind_name(r.kind)},
              {"task", r.task},
              {"budget", r.budget},
              {"source_steps", r.metrics.offset},
              {"steps_to_threshold", r.metrics.time_to_threshold},
              {"censored", r.metrics.censored},
              {"trainer_steps_to_threshold",
               r.trainer_steps_to_threshold ? Json(*r.trainer_steps_to_threshold) : Json(nullptr)},
              {"final_success", r.final_success},
              {"wall_seconds", r.wall_seconds}};
}

FidelityRun run_from_json(const Json& j) {
  FidelityRun r;
  r.fidelity = j.at("fidelity").get<std::string>();
  r.kind = kind_from_name(j.at("kind").get<std::string>());
  r.task = j.at("task").get<int>();
  r.budget = j.at("budget").get<long long>();
  r.metrics.offset = j.at("source_steps").get<long long>();
  r.metrics.time_to_threshold = j.at("steps_to_threshold").get<long long>();
  r.metrics.censored = j.at("censored").get<bool>();
  if (!j.at("trainer_steps_to_threshold").is_null())
    r.trainer_steps_to_threshold = j.at("trainer_steps_to_threshold").get<long long>();
  r.final_success = j.at("final_success").get<double>();
  r.wall_seconds = j.at("wall_seconds").get<double>();
  return r;
}

Measured steps_of(const FidelityRun& r) {
  return steps_to_threshold(r.metrics);
}
Measured seconds_of(const FidelityRun& r) {
  if (r.metrics.censored) return std::nullopt;
  return r.wall_seconds;
}

std::string number(double v) {
  return std::isfinite(v) ? fmt::format("{:.3f}", v) : std::string("undefined");
}

Json number_or_null(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

Json measured_json(const Measured& m) {
  return m ? Json(*m) : Json(nullptr);
}

// How a report's LF side differs from the spec's own (calibration: another X for one parameter)
// and where its HF runs are.
struct FidelityVariant {
  std::vector<oomdp::ParamRef> params;  // the parameters whose X is replaced (none: the spec's)
  double x = 0.0;
  std::string label;   // "wall.width=0.5"
  fs::path hf_runs;    // the HF run directories' parent; empty: OUT/runs/hf
  bool checks = true;  // lock the folder, check its config and inputs (else the caller's)
};

class FidelityReport {
 public:
  FidelityReport(const std::string& spec_path, const FidelityConfig& cfg, const RunnerOptions& opts,
                 Comm& comm, FidelityVariant variant = {})
      : spec_path_(fs::absolute(spec_path).lexically_normal().string()),
        cfg_(cfg),
        opts_(opts),
        comm_(comm),
        variant_(std::move(variant)),
        base_spec_(oomdp::load_spec(spec_path)),
        spec_(with_discretization(base_spec_, variant_.params, variant_.x)),
        base_lf_(lf_gen(base_spec_)),
        lf_(lf_gen(spec_)),
        out_(opts.out_dir),
        lf_agent_(agent_file(cfg.lf, oomdp::Fidelity::kLow)),
        hf_agent_(agent_file(cfg.hf, oomdp::Fidelity::kHigh)),
        lf_steps_(cfg.lf.steps.value_or(spec_.curriculum.target_steps)),
        hf_steps_(cfg.hf.steps.value_or(kFidelityHfDefaultSteps)),
        lf_source_steps_(cfg.lf.source_steps.value_or(spec_.curriculum.source_steps)),
        hf_source_steps_(cfg.hf.source_steps.value_or(kFidelityHfDefaultSourceSteps)),
        pairs_(cfg.transfer.value_or(cfg.tasks)) {}

  // Draws the tasks (throws lfgen::Error when a variant's LF twin of one is not valid): what
  // can be checked before any run.
  void prepare() {
    if (lf_tasks_.empty()) draw_tasks();
  }

  // The runs and, on rank 0, the report.
  FidelityResult run() {
    fs::create_directories(out_);
    const bool writer = comm_.rank() == 0;
    const Json config = config_json();
    if (variant_.checks) {
      lock_ = lock_folder_for_ranks(out_.string(), comm_);
      check_folder_config(out_.string(), config, "a fidelity report", false);
      check_inputs(out_.string(), experiment_inputs(base_spec_, lf_agent_, hf_agent_),
                   "a fidelity report", writer);
      if (writer) check_folder_config(out_.string(), config, "a fidelity report");
    } else {
      check_folder_config(out_.string(), config, "a calibration candidate", writer);
    }
    prepare();
    if (writer) {
      write_file_atomic((out_ / "tasks.json").string(), tasks_json().dump(2) + "\n");
    }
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
    const auto gathered = comm_.all_gather(my_runs(keys));
    if (!writer) return {};
    return write_report(gathered);
  }

 private:
  // The drawn task of transfer pair j: spread over the draw (task i has goal i mod G and the
  // tasks of a goal go up in size), so that the sources cover the goals and the sizes.
  int source_task(int j) const {
    return static_cast<int>(static_cast<long long>(j) * cfg_.tasks / pairs_);
  }

  Json config_json() const {
    Json j = cfg_.to_json();
    j["spec"] = spec_path_;
    if (!variant_.params.empty()) j["discretization"] = variant_.label;
    return j;
  }

  // The LF tasks are drawn in the spec's own LF task space and mapped to HF; a variant's LF
  // tasks are those HF tasks mapped back through its own mapping, so that every variant is
  // compared on the same HF tasks.
  void draw_tasks() {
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

  Json tasks_json() const {
    Json tasks = Json::array();
    for (std::size_t i = 0; i < lf_tasks_.size(); ++i) {
      tasks.push_back(Json{{"index", i}, {"lf", lf_tasks_[i]}, {"hf", hf_tasks_[i]}});
    }
    return tasks;
  }

  void say(const std::string& s) const {
    if (!opts_.quiet) std::cerr << fmt::format("[rank {}] {}\n", comm_.rank(), s);
  }

  // This rank's runs (run k of `keys` when k mod ranks is this rank), on opts.jobs threads.
  std::vector<std::string> my_runs(const std::vector<RunKey>& keys) {
    std::vector<RunKey> mine;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      if (static_cast<int>(k % static_cast<std::size_t>(comm_.size())) == comm_.rank()) {
        mine.push_back(keys[k]);
      }
    }
    std::vector<std::string> items(mine.size());
    std::mutex say_mu;
    int finished = 0;
    parallel_for(static_cast<int>(mine.size()), opts_.jobs, [&](int i) {
      const FidelityRun r = run_one(mine[i]);
      items[i] = run_json(r).dump();
      std::lock_guard<std::mutex> lock(say_mu);
      ++finished;
      const std::string what = r.kind == RunKind::kTask ? fmt::format("task {}", r.task)
                               : r.kind == RunKind::kTarget
                                   ? std::string("target")
                                   : fmt::format("task {} then target", r.task);
      say(fmt::format("[{}/{}] {} {}: {}", finished, mine.size(), what, r.fidelity,
                      r.metrics.censored
                          ? fmt::format("not reached in {} steps", r.budget)
                          : fmt::format("reached in {} steps", r.metrics.time_to_threshold)));
    });
    return items;
  }

  fs::path run_dir(const RunKey& key) const {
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

  // One run, resumed or read back when it is there.
  FidelityRun run_one(const RunKey& key) {
    const bool lf = key.lf;
    const rl::AgentFile& file = lf ? lf_agent_ : hf_agent_;
    const FidelityStage& stage = lf ? cfg_.lf : cfg_.hf;
    FidelityRun r;
    r.fidelity = lf ? "lf" : "hf";
    r.kind = key.kind;
    r.task = key.task;
    r.budget = lf ? lf_steps_ : hf_steps_;
    const fs::path dir = run_dir(key);
    SpecTrainRequest req;
    req.spec_path = spec_path_;
    req.fidelity = lf ? oomdp::Fidelity::kLow : oomdp::Fidelity::kHigh;
    const oomdp::Task& target = lf ? lf_.lf_target : spec_.target;
    const oomdp::Task& task = lf ? lf_tasks_[key.task] : hf_tasks_[key.task];
    int last = 0;  // the index of the run's last task
    switch (key.kind) {
      case RunKind::kTask:
        req.task = task;
        req.tasks_name = fmt::format("task {} ({})", key.task, r.fidelity);
        req.seed = derive_seed(cfg_.seed, 100 + static_cast<std::uint64_t>(key.task));
        break;
      case RunKind::kTarget:
        req.task = target;
        req.tasks_name = fmt::format("the target ({})", r.fidelity);
        req.seed = derive_seed(cfg_.seed, 99);
        break;
      case RunKind::kTransfer:
        req.curriculum = curriculum::Curriculum{r.fidelity, {task, target}};
        req.tasks_name = fmt::format("task {} then the target ({})", key.task, r.fidelity);
        req.seed = derive_seed(cfg_.seed, 20000 + static_cast<std::uint64_t>(key.task));
        req.source_steps = lf ? lf_source_steps_ : hf_source_steps_;
        last = 1;
        break;
    }
    req.algo = stage.algo;
    req.steps = r.budget;
    req.config_path = stage.agent_file;
    req.out = dir.string();
    if (file.stop.on_evaluation()) {
      // The criterion's evaluations are the run's (as in the experiment's HF runs).
      req.eval_every = file.stop.eval_every;
      req.eval_episodes = file.stop.eval_episodes;
    }
    // The HF side does not depend on the variant: its runs are the spec's own.
    const rl::TrainResult result = train_on_spec(lf ? spec_ : base_spec_, req);
    long long offset = 0;
    for (int i = 0; i < last; ++i) offset += result.tasks[static_cast<std::size_t>(i)].steps;
    const auto curve = target_curve((dir / "curve.csv").string(), last, offset);
    std::vector<EvalPoint> evals;
    if (fs::exists(dir / "eval.csv")) evals = target_evals((dir / "eval.csv").string(), last);
    MetricsConfig mcfg;
    mcfg.stop = file.stop;
    r.metrics = run_metrics(curve, evals, offset, r.budget, mcfg);
    r.trainer_steps_to_threshold = result.tasks.back().steps_to_threshold;
    r.final_success = result.tasks.back().final_success_rate;
    r.wall_seconds = result.wall_seconds;
    return r;
  }

  FidelityResult write_report(const std::vector<std::string>& gathered) {
    std::vector<FidelityRun> lf_runs(cfg_.tasks), hf_runs(cfg_.tasks);
    std::vector<FidelityRun> lf_transfer(pairs_), hf_transfer(pairs_);
    FidelityRun lf_target, hf_target;
    for (const auto& s : gathered) {
      FidelityRun r = run_from_json(Json::parse(s));
      const bool lf = r.fidelity == "lf";
      switch (r.kind) {
        case RunKind::kTask:
          (lf ? lf_runs : hf_runs)[r.task] = r;
          break;
        case RunKind::kTarget:
          (lf ? lf_target : hf_target) = r;
          break;
        case RunKind::kTransfer:
          for (int j = 0; j < pairs_; ++j) {
            if (source_task(j) == r.task) (lf ? lf_transfer : hf_transfer)[j] = r;
          }
          break;
      }
    }
    std::vector<FidelityPair> steps, seconds;
    std::vector<Measured> lf_steps, hf_steps;
    Json per_task = Json::array();
    Json timing_tasks = Json::array();
    auto side = [](const FidelityRun& r) {
      Json j = run_json(r);
      for (const char* k : {"fidelity", "kind", "task", "wall_seconds", "source_steps"}) j.erase(k);
      return j;
    };
    int lf_censored = 0, hf_censored = 0;
    for (int i = 0; i < cfg_.tasks; ++i) {
      const FidelityRun& a = lf_runs[i];
      const FidelityRun& b = hf_runs[i];
      steps.push_back({steps_of(a), steps_of(b)});
      seconds.push_back({seconds_of(a), seconds_of(b)});
      lf_steps.push_back(steps_of(a));
      hf_steps.push_back(steps_of(b));
      lf_censored += a.metrics.censored ? 1 : 0;
      hf_censored += b.metrics.censored ? 1 : 0;
      per_task.push_back(Json{{"index", i},
                              {"goal", lf_tasks_[i].goal()},
                              {"lf_task", lf_tasks_[i]},
                              {"hf_task", hf_tasks_[i]},
                              {"lf", side(a)},
                              {"hf", side(b)},
                              {"lf_faster", qualified_fraction({steps.back()}) == 1.0}});
      timing_tasks.push_back(
          Json{{"index", i}, {"lf_seconds", a.wall_seconds}, {"hf_seconds", b.wall_seconds}});
    }
    const double q_steps = qualified_fraction(steps);
    const double q_seconds = qualified_fraction(seconds);
    const Correlation rho = spearman_with_interval(lf_steps, hf_steps, cfg_.seed);
    const int n = cfg_.tasks;
    Json report = Json::object();
    report["domain"] = spec_.domain.name();
    if (!variant_.params.empty()) {
      Json d = Json::object();
      for (const auto& p : variant_.params) d[p.str()] = variant_.x;
      report["discretization"] = d;
    }
    report["budgets"] = Json{{"lf", lf_steps_}, {"hf", hf_steps_}};
    report["stop"] = Json{{"lf", lf_agent_.stop}, {"hf", hf_agent_.stop}};
    report["tasks"] = per_task;
    report["censored"] = Json{{"lf", lf_censored}, {"hf", hf_censored}};
    report["qualification"] = Json{{"fraction", q_steps},
                                   {"lf_faster", static_cast<int>(std::lround(q_steps * n))},
                                   {"tasks", n}};
    report["difficulty_agreement"] =
        Json{{"spearman", number_or_null(rho.rho)},
             {"ci95", Json::array({number_or_null(rho.ci_low), number_or_null(rho.ci_high)})},
             {"n", rho.n},
             {"censored_ranked_last", true}};
    Json timing = Json{
        {"tasks", timing_tasks},
        {"qualification_seconds", Json{{"fraction", q_seconds},
                                       {"lf_faster", static_cast<int>(std::lround(q_seconds * n))},
                                       {"tasks", n}}}};

    std::string md = fmt::format("# lfgen fidelity: {}\n\n", spec_.domain.name());
    if (!variant_.params.empty()) {
      md += fmt::format(
          "LF_Gen's discretization {} (a calibration candidate; the HF runs are the "
          "main report's).\n\n",
          variant_.label);
    }
    md += fmt::format(
        "{} tasks drawn from the task space (seed {}, stratified over goals and sizes), each "
        "trained from scratch in LF ({}, at most {} steps) and, through the spec's mapping, in HF "
        "({}, at most {} steps), each until its stop criterion held.\n\n",
        n, cfg_.seed, cfg_.lf.algo, lf_steps_, cfg_.hf.algo, hf_steps_);
    md += "| task | goal | LF steps to threshold | HF steps to threshold | LF faster |\n";
    md += "|---:|---|---:|---:|:---:|\n";
    auto cell = [](const FidelityRun& r) {
      return r.metrics.censored ? fmt::format("> {} (censored)", r.budget)
                                : std::to_string(r.metrics.time_to_threshold);
    };
    for (int i = 0; i < n; ++i) {
      md += fmt::format("| {} | {} | {} | {} | {} |\n", i, lf_tasks_[i].goal(), cell(lf_runs[i]),
                        cell(hf_runs[i]), per_task[i]["lf_faster"].get<bool>() ? "yes" : "no");
    }
    md += fmt::format(
        "\nQualification (LF reached its threshold in fewer steps than HF, the paper's Delta > 0): "
        "{} of {} tasks ({}). Censored: {} LF, {} HF.\n",
        report["qualification"]["lf_faster"].get<int>(), n, number(q_steps), lf_censored,
        hf_censored);
    md += fmt::format(
        "\nDifficulty agreement: Spearman's rho between LF and HF steps to threshold = {} (95% "
        "bootstrap interval [{}, {}], {} tasks; censored tasks ranked last).\n",
        number(rho.rho), number(rho.ci_low), number(rho.ci_high), rho.n);
    if (pairs_ > 0) {
      add_transfer(lf_target, hf_target, lf_transfer, hf_transfer, report, md, timing);
    }
    md += fmt::format(
        "\nQualification in wall-clock seconds (timing.json): {} of {} tasks ({}) reached the "
        "threshold sooner in LF.\n",
        static_cast<int>(std::lround(q_seconds * n)), n, number(q_seconds));
    write_file_atomic((out_ / "fidelity.json").string(), report.dump(2) + "\n");
    write_file_atomic((out_ / "timing.json").string(), timing.dump(2) + "\n");
    write_file_atomic((out_ / "fidelity.md").string(), md);
    FidelityResult result;
    result.report = report;
    result.markdown = md;
    result.report_path = (out_ / "fidelity.md").string();
    return result;
  }

  // The transfer agreement: each pair's gain in both fidelities (transfer_gain), their rank
  // correlation and how often the two fidelities agree that the source helps.
  void add_transfer(const FidelityRun& lf_target, const FidelityRun& hf_target,
                    const std::vector<FidelityRun>& lf_transfer,
                    const std::vector<FidelityRun>& hf_transfer, Json& report, std::string& md,
                    Json& timing) const {
    const Measured lf_scratch = steps_of(lf_target), hf_scratch = steps_of(hf_target);
    Json pairs = Json::array();
    Json timing_pairs = Json::array();
    auto side = [](const FidelityRun& r, const TransferGain& g) {
      return Json{
          {"source_steps", r.metrics.offset},
          {"target_budget", r.budget},
          {"target_steps_to_threshold", r.metrics.time_to_threshold},
          {"censored", r.metrics.censored},
          {"trainer_steps_to_threshold",
           r.trainer_steps_to_threshold ? Json(*r.trainer_steps_to_threshold) : Json(nullptr)},
          {"steps_to_threshold_with_source", measured_json(g.cost)},
          {"gain_steps", measured_json(g.gain_steps)},
          {"ratio_to_scratch", measured_json(g.ratio)},
          {"helps", g.helps},
          {"target_final_success", g.target_success}};
    };
    std::vector<TransferGain> lf_gains, hf_gains;
    for (int i = 0; i < pairs_; ++i) {
      lf_gains.push_back(
          transfer_gain(lf_transfer[i].metrics, lf_scratch, lf_transfer[i].final_success));
      hf_gains.push_back(
          transfer_gain(hf_transfer[i].metrics, hf_scratch, hf_transfer[i].final_success));
      pairs.push_back(Json{{"source", source_task(i)},
                           {"goal", lf_tasks_[source_task(i)].goal()},
                           {"lf", side(lf_transfer[i], lf_gains.back())},
                           {"hf", side(hf_transfer[i], hf_gains.back())}});
      timing_pairs.push_back(Json{{"source", source_task(i)},
                                  {"lf_seconds", lf_transfer[i].wall_seconds},
                                  {"hf_seconds", hf_transfer[i].wall_seconds}});
    }
    const TransferAgreement a = transfer_agreement(lf_gains, hf_gains, cfg_.seed);
    const std::vector<Measured> lf_rank = search_ranks(lf_gains);
    for (int i = 0; i < pairs_; ++i) pairs[i]["lf"]["search_rank"] = *lf_rank[i];
    auto target_json = [](const FidelityRun& r) {
      return Json{
          {"budget", r.budget},
          {"steps_to_threshold", r.metrics.time_to_threshold},
          {"censored", r.metrics.censored},
          {"trainer_steps_to_threshold",
           r.trainer_steps_to_threshold ? Json(*r.trainer_steps_to_threshold) : Json(nullptr)}};
    };
    report["transfer_agreement"] =
        Json{{"scratch", Json{{"lf", target_json(lf_target)}, {"hf", target_json(hf_target)}}},
             {"source_budgets", Json{{"lf", lf_source_steps_}, {"hf", hf_source_steps_}}},
             {"pairs", pairs},
             {"spearman", number_or_null(a.rho.rho)},
             {"ci95", Json::array({number_or_null(a.rho.ci_low), number_or_null(a.rho.ci_high)})},
             {"n", a.rho.n},
             {"helps", Json{{"lf", a.lf_helps}, {"hf", a.hf_helps}, {"agree", a.agree}}},
             {"censored_ranked_last", true}};
    timing["transfer"] = Json{{"scratch", Json{{"lf_seconds", lf_target.wall_seconds},
                                               {"hf_seconds", hf_target.wall_seconds}}},
                              {"pairs", timing_pairs}};

    auto scratch_cell = [](const FidelityRun& r) {
      return r.metrics.censored ? fmt::format("> {} (censored)", r.budget)
                                : std::to_string(r.metrics.time_to_threshold);
    };
    md += fmt::format(
        "\n## Transfer agreement\n\n{} of the tasks (spread over the draw) each as a source task, "
        "then the target "
        "(source budget {} LF, {} HF steps; the target's as above), against the target from "
        "scratch: {} LF steps, {} HF steps. A pair's cost is its steps to the target's threshold "
        "counting the source's steps (the curriculum search's score in LF, the experiment's "
        "time-to-threshold with offset in HF); its gain is scratch's steps less the cost, its "
        "ratio the cost over scratch's (the experiment's ratio to scratch).\n\n",
        pairs_, lf_source_steps_, hf_source_steps_, scratch_cell(lf_target),
        scratch_cell(hf_target));
    md +=
        "| source | goal | LF cost | LF target success | LF search rank | HF cost | HF ratio | "
        "helps (LF, HF) |\n";
    md += "|---:|---|---:|---:|---:|---:|---:|:---:|\n";
    auto cost_cell = [](const FidelityRun& r, const TransferGain& g) {
      return g.cost ? fmt::format("{:.0f}", *g.cost)
                    : fmt::format("> {} (censored)", r.metrics.offset + r.budget);
    };
    auto ratio_cell = [](const TransferGain& g) {
      return g.ratio ? fmt::format("{:.2f}", *g.ratio) : std::string("—");
    };
    for (int i = 0; i < pairs_; ++i) {
      md += fmt::format("| {} | {} | {} | {:.2f} | {:g} | {} | {} | {}, {} |\n", source_task(i),
                        lf_tasks_[source_task(i)].goal(), cost_cell(lf_transfer[i], lf_gains[i]),
                        lf_gains[i].target_success, *lf_rank[i],
                        cost_cell(hf_transfer[i], hf_gains[i]), ratio_cell(hf_gains[i]),
                        lf_gains[i].helps ? "yes" : "no", hf_gains[i].helps ? "yes" : "no");
    }
    md += fmt::format(
        "\nTransfer agreement: Spearman's rho between the LF and HF gains of the {} source "
        "tasks = {} (95% bootstrap interval [{}, {}]; LF gains in the curriculum search's order: "
        "pairs that reached the target by cost, then the others by the target's final success; "
        "HF pairs that never reached it ranked as the smallest gains). The source helps (costs "
        "fewer steps than scratch) in {} pairs in LF, {} in HF; "
        "the two fidelities agree on it in {} of {}.\n",
        a.rho.n, number(a.rho.rho), number(a.rho.ci_low), number(a.rho.ci_high), a.lf_helps,
        a.hf_helps, a.agree, pairs_);
  }

  const std::string spec_path_;
  const FidelityConfig& cfg_;
  const RunnerOptions& opts_;
  Comm& comm_;
  const FidelityVariant variant_;
  const oomdp::Spec base_spec_;
  const oomdp::Spec spec_;  // base_spec_ with the variant's X
  const LfGenResult base_lf_;
  const LfGenResult lf_;
  const fs::path out_;
  const rl::AgentFile lf_agent_, hf_agent_;
  const long long lf_steps_, hf_steps_;
  const long long lf_source_steps_, hf_source_steps_;
  const int pairs_;
  std::vector<oomdp::Task> lf_tasks_, hf_tasks_;
  FolderLock lock_;
};

}  // namespace

double task_size(const oomdp::Task& t, const oomdp::Domain& lf_domain) {
  double sum = 0.0;
  int n = 0;
  for (const auto& o : t.objects()) {
    for (const auto& [param, v] : o.values) {
      const oomdp::Range& r = lf_domain.get_parameter(o.cls, param).range;
      if (r.kind() == oomdp::Range::Kind::kDiscrete || !(r.hi() > r.lo())) continue;
      sum += (v - r.lo()) / (r.hi() - r.lo());
      ++n;
    }
  }
  return n == 0 ? 0.0 : sum / n;
}

Json FidelityConfig::to_json() const {
  Json j{{"tasks", tasks},
         {"seed", seed},
         {"transfer", transfer.value_or(tasks)},
         {"lf", stage_json(lf)},
         {"hf", stage_json(hf)}};
  // Only when set: a report made before these keys existed reads back the same config.
  if (!goals.empty()) j["goals"] = goals;
  if (max_size < 1.0) j["max_size"] = max_size;
  return j;
}

FidelityConfig parse_fidelity_config(const std::string& yaml_text, const std::string& path) {
  const YAML::Node root = load_root(yaml_text, path, "a fidelity config");
  FidelityConfig c;
  c.path = path;
  if (root.IsNull()) return c;  // an empty file: every default
  try {
    check_keys(path, root, "", {"tasks", "seed", "transfer", "goals", "max_size", "lf", "hf"});
    if (const YAML::Node gs = root["goals"]; gs) {
      if (!gs.IsSequence() || gs.size() == 0) {
        fail(path, gs, "goals", "must be a non-empty list of the spec's goals");
      }
      for (const auto& g : gs) {
        std::string goal = text(path, g, "goals");
        if (std::find(c.goals.begin(), c.goals.end(), goal) != c.goals.end()) {
          fail(path, g, "goals",
               fmt::format("{} is listed twice: list each goal once", quote(goal)));
        }
        c.goals.push_back(std::move(goal));
      }
    }
    if (const YAML::Node ms = root["max_size"]; ms) {
      double v = 0;
      if (!ms.IsScalar() || !YAML::convert<double>::decode(ms, v) || !(v > 0.0) || v > 1.0) {
        fail(path, ms, "max_size",
             "must be a number in (0, 1]: the largest task size drawn (1: every size)");
      }
      c.max_size = v;
    }
    if (root["tasks"]) {
      c.tasks = static_cast<int>(integer(path, root["tasks"], "tasks", 1, kMaxFidelityTasks));
    }
    if (root["seed"]) {
      c.seed =
          static_cast<std::uint64_t>(integer(path, root["seed"], "seed", 0, 9'000'000'000'000'000));
    }
    if (root["transfer"]) {
      c.transfer =
          static_cast<int>(integer(path, root["transfer"], "transfer", 0, kMaxFidelityTasks));
      if (*c.transfer > c.tasks) {
        fail(path, root["transfer"], "transfer",
             fmt::format("{} source tasks, more than the {} tasks drawn: at most tasks ({})",
                         *c.transfer, c.tasks, c.tasks));
      }
    }
    c.lf = read_fidelity_stage(path, root["lf"], "lf");
    c.hf = read_fidelity_stage(path, root["hf"], "hf");
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}: {}", escape(path), e.mark.line + 1, escape(e.msg)));
  }
  return c;
}

FidelityConfig load_fidelity_config(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec) && !ec) {
    throw Error(fmt::format("fidelity config {} does not exist: check the path (see configs/)",
                            quote(path)));
  }
  return parse_fidelity_config(read_file(path, oomdp::kMaxSpecBytes), path);
}

std::vector<oomdp::Task> draw_fidelity_tasks(const curriculum::TaskSpace& space, int n,
                                             std::uint64_t seed,
                                             const std::vector<std::string>& only_goals,
                                             double max_size) {
  const auto& spec_goals = space.lf().lf_domain.goals();
  for (const auto& goal : only_goals) {
    if (std::find(spec_goals.begin(), spec_goals.end(), goal) == spec_goals.end()) {
      throw Error(fmt::format("goals: {} is not a goal of the spec; its goals are: {}", quote(goal),
                              fmt::join(spec_goals, ", ")));
    }
  }
  const std::vector<std::string>& goals = only_goals.empty() ? spec_goals : only_goals;
  const int g = static_cast<int>(goals.size());
  Rng rng(derive_seed(seed, 7));
  std::vector<oomdp::Task> out;
  std::set<std::string> seen;  // describe() of the tasks drawn
  constexpr int kTries = 20000;
  for (int i = 0; i < n; ++i) {
    const std::string& goal = goals[i % g];
    // The tasks of this goal: i / g-th of `per_goal`, one size stratum each.
    const int per_goal = n / g + (i % g < n % g ? 1 : 0);
    const int stratum = i / g;
    const double lo = max_size * static_cast<double>(stratum) / per_goal;
    const double hi = max_size * static_cast<double>(stratum + 1) / per_goal;
    std::optional<oomdp::Task> any_size;
    std::optional<oomdp::Task> chosen;
    for (int t = 0; t < kTries && !chosen; ++t) {
      std::optional<oomdp::Task> c = space.sample(rng, {}, 1000);
      if (!c) break;
      oomdp::Task task = c->with_goal(goal);
      if (!space.valid(task, {}) || seen.count(task.describe())) continue;
      const double size = task_size(task, space.lf().lf_domain);
      const bool last = stratum + 1 == per_goal;
      if (size >= lo && (size < hi || (last && size <= hi))) {
        chosen = task;
      } else if (!any_size && size <= max_size) {
        any_size = task;
      }
    }
    if (!chosen) chosen = any_size;
    if (!chosen) {
      throw Error(fmt::format(
          "the task space has no more distinct tasks of goal {}{} after {} drawn: ask for fewer "
          "tasks (tasks: in the fidelity config){}",
          quote(goal), max_size < 1.0 ? fmt::format(" of size <= {}", max_size) : "", out.size(),
          max_size < 1.0 ? " or raise max_size" : ""));
    }
    seen.insert(chosen->describe());
    out.push_back(*chosen);
  }
  return out;
}

Measured steps_to_threshold(const RunMetrics& m) {
  if (m.censored) return std::nullopt;
  return static_cast<double>(m.time_to_threshold);
}

Measured curriculum_cost(const RunMetrics& m) {
  if (m.censored) return std::nullopt;
  return static_cast<double>(m.time_to_threshold_with_offset());
}

TransferGain transfer_gain(const RunMetrics& with_source, const Measured& scratch,
                           double target_success) {
  TransferGain g;
  g.cost = curriculum_cost(with_source);
  g.helps = qualified_fraction({{g.cost, scratch}}) == 1.0;
  if (g.cost && scratch) {
    g.gain_steps = *scratch - *g.cost;
    if (*scratch > 0) g.ratio = *g.cost / *scratch;
  }
  g.target_success = target_success;
  g.steps = with_source.offset + with_source.time_to_threshold;
  return g;
}

std::vector<Measured> search_ranks(const std::vector<TransferGain>& gains) {
  // beam_search.cc's better(), without its node-id tie break: equal pairs tie.
  auto better = [](const TransferGain& a, const TransferGain& b) {
    if (a.cost.has_value() != b.cost.has_value()) return a.cost.has_value();
    if (a.cost) return *a.cost < *b.cost;
    if (a.target_success != b.target_success) return a.target_success > b.target_success;
    return a.steps < b.steps;
  };
  std::vector<Measured> out;
  for (std::size_t i = 0; i < gains.size(); ++i) {
    double above = 0, equal = 0;
    for (std::size_t j = 0; j < gains.size(); ++j) {
      if (better(gains[j], gains[i])) {
        ++above;
      } else if (!better(gains[i], gains[j])) {
        ++equal;  // i itself included
      }
    }
    out.push_back(above + (equal + 1.0) / 2.0);
  }
  return out;
}

TransferAgreement transfer_agreement(const std::vector<TransferGain>& lf,
                                     const std::vector<TransferGain>& hf, std::uint64_t seed) {
  LFGEN_CHECK(lf.size() == hf.size());
  TransferAgreement a;
  std::vector<Measured> hf_cost;
  for (std::size_t i = 0; i < lf.size(); ++i) {
    hf_cost.push_back(hf[i].cost);
    a.lf_helps += lf[i].helps ? 1 : 0;
    a.hf_helps += hf[i].helps ? 1 : 0;
    a.agree += lf[i].helps == hf[i].helps ? 1 : 0;
  }
  // Gain = scratch - cost with one scratch per fidelity: the gains rank in the reverse order of
  // the costs (in LF of the search's ranks), so their rho is the costs'.
  a.rho = spearman_with_interval(search_ranks(lf), hf_cost, seed);
  return a;
}

double qualified_fraction(const std::vector<FidelityPair>& pairs) {
  if (pairs.empty()) return std::nan("");
  int faster = 0;
  for (const auto& p : pairs) {
    if (p.lf && (!p.hf || *p.lf < *p.hf)) ++faster;
  }
  return static_cast<double>(faster) / static_cast<double>(pairs.size());
}

namespace {

// One candidate's agreement, as calibration.json holds it.
struct CandidateScore {
  double x = 0.0;
  std::string folder;
  Json report;
};

double rho_of(const Json& agreement) {
  const Json& v = agreement.at("spearman");
  return v.is_null() ? std::nan("") : v.get<double>();
}

std::string interval_text(const Json& a) {
  auto num = [](const Json& v) {
    return v.is_null() ? std::string("undefined") : fmt::format("{:.3f}", v.get<double>());
  };
  return fmt::format("{} [{}, {}]", num(a.at("spearman")), num(a.at("ci95")[0]),
                     num(a.at("ci95")[1]));
}

// calibration.json and calibration.md: each candidate's agreement, and the X whose agreement is
// highest (transfer agreement when the report has pairs: it is what the search relies on; else
// difficulty agreement; an undefined rho ranks last, ties go to the candidate given first).
std::pair<Json, std::string> calibration_report(const std::string& spec_path,
                                                const oomdp::Spec& spec,
                                                const DiscretizationOption& option,
                                                const std::vector<CandidateScore>& candidates) {
  const bool transfer = candidates.front().report.contains("transfer_agreement");
  // Transfer agreement when any candidate has one defined, else difficulty agreement.
  bool transfer_defined = false;
  for (const auto& c : candidates) {
    transfer_defined =
        transfer_defined || (transfer && !std::isnan(rho_of(c.report.at("transfer_agreement"))));
  }
  const std::string criterion = transfer_defined ? "transfer_agreement" : "difficulty_agreement";
  std::vector<std::size_t> order(candidates.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto key = [&](std::size_t i) {
    const double r = rho_of(candidates[i].report.at(criterion));
    return std::isnan(r) ? -2.0 : r;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return key(a) > key(b); });
  const CandidateScore& best = candidates[order.front()];
  const Json& best_a = best.report.at(criterion);
  const bool chosen = !std::isnan(rho_of(best_a));
  // Clear when the best's interval lies above the runner-up's.
  bool clear = false;
  if (chosen && order.size() > 1) {
    const Json& next = candidates[order[1]].report.at(criterion);
    clear = !best_a.at("ci95")[0].is_null() && !next.at("ci95")[1].is_null() &&
            best_a.at("ci95")[0].get<double>() > next.at("ci95")[1].get<double>();
  }
  Json spec_x = Json::object();
  for (const auto& p : option.params) spec_x[p.str()] = spec.lf_gen.discretization.at(p);
  const std::string generate =
      fmt::format("lfgen generate {} --discretization {}", spec_path, option.label(order.front()));
  Json cands = Json::array();
  for (const auto& c : candidates) {
    Json j = Json{{"x", c.x},
                  {"folder", c.folder},
                  {"qualification", c.report.at("qualification")},
                  {"censored", c.report.at("censored")},
                  {"difficulty_agreement", c.report.at("difficulty_agreement")}};
    if (transfer) j["transfer_agreement"] = c.report.at("transfer_agreement");
    if (transfer) {
      for (const char* k : {"pairs", "scratch"}) j["transfer_agreement"].erase(k);
    }
    cands.push_back(j);
  }
  Json doc = Json{{"parameters", option.params_text()},
                  {"spec_x", spec_x},
                  {"criterion", criterion},
                  {"candidates", cands},
                  {"best", chosen ? Json{{"x", best.x}, {"agreement", best_a}} : Json(nullptr)},
                  {"clear", clear},
                  {"generate", chosen ? Json(generate) : Json(nullptr)}};
  std::string md = fmt::format("# lfgen fidelity --calibrate {}\n\n", option.params_text());
  md += fmt::format(
      "The same tasks in HF (trained once) against their LF twins under each candidate X (the "
      "spec has {}). Each row's LF runs are in its folder; its fidelity.md has the details.\n\n",
      spec_x.dump());
  md += "| X | qualification | difficulty agreement (rho, 95% CI) |";
  md += transfer ? " transfer agreement (rho, 95% CI) | LF censored |\n|---:|---:|---|---|---:|\n"
                 : " LF censored |\n|---:|---:|---|---:|\n";
  for (const auto& c : candidates) {
    const Json& q = c.report.at("qualification");
    md +=
        fmt::format("| {} | {} of {} | {} |", fmt::format("{}", c.x), q.at("lf_faster").get<int>(),
                    q.at("tasks").get<int>(), interval_text(c.report.at("difficulty_agreement")));
    if (transfer) md += fmt::format(" {} |", interval_text(c.report.at("transfer_agreement")));
    md += fmt::format(" {} |\n", c.report.at("censored").at("lf").get<int>());
  }
  if (!chosen) {
    md +=
        "\nNo candidate's agreement is defined (too few tasks reached their thresholds, or "
        "their ranks are all tied): no X is chosen; give more tasks or larger budgets.\n";
    return {doc, md};
  }
  md += fmt::format(
      "\nBest by {}: X = {} (rho {}). {}\n\nTo use it: `{}` (or set lf_gen.discretization in the "
      "spec).\n",
      transfer_defined ? "transfer agreement" : "difficulty agreement", best.x,
      interval_text(best_a),
      clear ? "Its 95% interval lies above the runner-up's: the evidence separates them."
            : "Its 95% interval overlaps the runner-up's: the evidence does not separate them; "
              "more tasks (tasks:, transfer:) would narrow the intervals.",
      generate);
  return {doc, md};
}

}  // namespace

FidelityResult run_fidelity(const std::string& spec_path, const FidelityConfig& config,
                            const RunnerOptions& options, Comm& comm,
                            const std::string& calibrate) {
  std::error_code ec;
  if (!fs::exists(spec_path, ec) && !ec) {
    throw Error(fmt::format("spec {} does not exist: check --spec (e.g. src/domains/*/*.yaml)",
                            quote(spec_path)));
  }
  // Everything that can be refused is refused before any run: the option, and each candidate's
  // LF twins of the drawn tasks.
  std::optional<DiscretizationOption> option;
  const oomdp::Spec spec = oomdp::load_spec(spec_path);
  std::vector<RunnerOptions> candidate_options;
  std::vector<std::unique_ptr<FidelityReport>> candidates;
  const fs::path out = options.out_dir;
  if (!calibrate.empty()) {
    option = parse_discretization_option(calibrate, spec, "--calibrate");
    candidate_options.reserve(option->values.size());
    for (std::size_t i = 0; i < option->values.size(); ++i) {
      RunnerOptions o = options;
      o.out_dir = (out / "calibrate" / option->label(i)).string();
      candidate_options.push_back(o);
    }
  }
  FidelityReport main(spec_path, config, options, comm);
  main.prepare();
  std::vector<bool> is_spec_x;
  if (option) {
    for (std::size_t i = 0; i < option->values.size(); ++i) {
      bool same = true;
      for (const auto& p : option->params) {
        same = same && spec.lf_gen.discretization.at(p) == option->values[i];
      }
      is_spec_x.push_back(same);
      FidelityVariant v;
      v.params = option->params;
      v.x = option->values[i];
      v.label = option->label(i);
      v.hf_runs = out / "runs" / "hf";
      v.checks = false;
      candidates.push_back(
          std::make_unique<FidelityReport>(spec_path, config, candidate_options[i], comm, v));
      candidates.back()->prepare();
    }
  }
  prepare_output_dir(options.out_dir);
  FidelityResult result = main.run();
  if (!option) return result;
  // Each candidate's LF runs (its HF runs are the main report's, read back); the spec's own X
  // is the main report.
  std::vector<CandidateScore> scores;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (!is_spec_x[i]) kill_point("fidelity_candidate");
    FidelityResult r = is_spec_x[i] ? result : candidates[i]->run();
    scores.push_back(
        {option->values[i],
         is_spec_x[i] ? std::string(".") : fs::path("calibrate").append(option->label(i)).string(),
         r.report});
  }
  if (comm.rank() != 0) return result;
  auto [doc, md] = calibration_report(fs::absolute(spec_path).lexically_normal().string(), spec,
                                      *option, scores);
  write_file_atomic((out / "calibration.json").string(), doc.dump(2) + "\n");
  write_file_atomic((out / "calibration.md").string(), md);
  result.calibration = doc;
  result.calibration_markdown = md;
  return result;
}

FidelityResult run_fidelity_file(const std::string& spec_path, const std::string& config_path,
                                 const RunnerOptions& options, Comm& comm,
                                 const std::string& calibrate) {
  const FidelityConfig cfg =
      config_path.empty() ? FidelityConfig{} : load_fidelity_config(config_path);
  return run_fidelity(spec_path, cfg, options, comm, calibrate);
}

}  // namespace lfgen::experiment
