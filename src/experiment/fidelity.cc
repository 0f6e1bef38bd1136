#include "experiment/fidelity.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <set>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/folder_lock.h"
#include "base/parallel.h"
#include "base/quote.h"
#include "base/random.h"
#include "experiment/config_yaml.h"
#include "experiment/inputs.h"
#include "experiment/metrics.h"
#include "experiment/run_files.h"
#include "experiment/spec_train.h"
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
  check_keys(file, n, where, {"algo", "agent", "steps"});
  if (n["algo"]) {
    s.algo = text(file, n["algo"], where + ".algo");
    if (s.algo != "ppo" && s.algo != "reinforce" && s.algo != "her") {
      fail(file, n["algo"], where + ".algo",
           quote(s.algo) + " is unknown: use ppo, reinforce or her");
    }
  }
  if (n["agent"]) s.agent_file = resolve(file, text(file, n["agent"], where + ".agent"));
  if (n["steps"]) s.steps = integer(file, n["steps"], where + ".steps", 1, oomdp::kMaxSteps);
  return s;
}

Json stage_json(const FidelityStage& s) {
  Json o = Json{{"algo", s.algo}, {"agent", s.agent_file}};
  if (s.steps) o["steps"] = *s.steps;
  return o;
}

rl::AgentFile agent_file(const FidelityStage& s, oomdp::Fidelity f) {
  return rl::agent_file_for(rl::parse_algo(s.algo), f, s.agent_file);
}

// A task's size: the mean position of its ordered parameters within their LF ranges, in [0, 1]
// (0 when it has none).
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

// One run of one task in one fidelity, as it crosses between ranks.
struct FidelityRun {
  std::string fidelity;  // "lf" | "hf"
  int task = 0;
  long long budget = 0;
  RunMetrics metrics;  // time_to_threshold and censored are what the report uses
  std::optional<long long> trainer_steps_to_threshold;
  double wall_seconds = 0.0;
};

Json run_json(const FidelityRun& r) {
  return Json{{"fidelity", r.fidelity},
              {"task", r.task},
              {"budget", r.budget},
              {"steps_to_threshold", r.metrics.time_to_threshold},
              {"censored", r.metrics.censored},
              {"trainer_steps_to_threshold",
               r.trainer_steps_to_threshold ? Json(*r.trainer_steps_to_threshold) : Json(nullptr)},
              {"wall_seconds", r.wall_seconds}};
}

FidelityRun run_from_json(const Json& j) {
  FidelityRun r;
  r.fidelity = j.at("fidelity").get<std::string>();
  r.task = j.at("task").get<int>();
  r.budget = j.at("budget").get<long long>();
  r.metrics.time_to_threshold = j.at("steps_to_threshold").get<long long>();
  r.metrics.censored = j.at("censored").get<bool>();
  if (!j.at("trainer_steps_to_threshold").is_null())
    r.trainer_steps_to_threshold = j.at("trainer_steps_to_threshold").get<long long>();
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

class FidelityReport {
 public:
  FidelityReport(const std::string& spec_path, const FidelityConfig& cfg, const RunnerOptions& opts,
                 Comm& comm)
      : spec_path_(fs::absolute(spec_path).lexically_normal().string()),
        cfg_(cfg),
        opts_(opts),
        comm_(comm),
        spec_(oomdp::load_spec(spec_path)),
        lf_(lf_gen(spec_)),
        out_(opts.out_dir),
        lf_agent_(agent_file(cfg.lf, oomdp::Fidelity::kLow)),
        hf_agent_(agent_file(cfg.hf, oomdp::Fidelity::kHigh)),
        lf_steps_(cfg.lf.steps.value_or(spec_.curriculum.target_steps)),
        hf_steps_(cfg.hf.steps.value_or(kFidelityHfDefaultSteps)) {}

  FidelityResult run() {
    fs::create_directories(out_);
    lock_ = lock_folder_for_ranks(out_.string(), comm_);
    const Json config = config_json();
    const bool writer = comm_.rank() == 0;
    check_folder_config(out_.string(), config, "a fidelity report", false);
    check_inputs(out_.string(), experiment_inputs(spec_, lf_agent_, hf_agent_), "a fidelity report",
                 writer);
    if (writer) check_folder_config(out_.string(), config, "a fidelity report");
    const auto space = curriculum::TaskSpace::for_spec(spec_, lf_);
    lf_tasks_ = draw_fidelity_tasks(space, cfg_.tasks, cfg_.seed);
    for (const auto& t : lf_tasks_) hf_tasks_.push_back(lf_.to_hf(t));
    if (writer) write_file_atomic((out_ / "tasks.json").string(), tasks_json().dump(2) + "\n");
    const auto gathered = comm_.all_gather(my_runs());
    if (!writer) return {};
    return write_report(gathered);
  }

 private:
  Json config_json() const {
    Json j = cfg_.to_json();
    j["spec"] = spec_path_;
    return j;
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

  // This rank's runs (run k: task k / 2, LF for even k), on opts.jobs threads.
  std::vector<std::string> my_runs() {
    std::vector<int> mine;
    for (int k = 0; k < 2 * cfg_.tasks; ++k) {
      if (k % comm_.size() == comm_.rank()) mine.push_back(k);
    }
    std::vector<std::string> items(mine.size());
    std::mutex say_mu;
    int finished = 0;
    parallel_for(static_cast<int>(mine.size()), opts_.jobs, [&](int i) {
      const int k = mine[i];
      const FidelityRun r = run_task(k / 2, k % 2 == 0);
      items[i] = run_json(r).dump();
      std::lock_guard<std::mutex> lock(say_mu);
      ++finished;
      say(fmt::format("[{}/{}] task {} {}: {}", finished, mine.size(), r.task, r.fidelity,
                      r.metrics.censored
                          ? fmt::format("not reached in {} steps", r.budget)
                          : fmt::format("reached in {} steps", r.metrics.time_to_threshold)));
    });
    return items;
  }

  // One task in one fidelity from scratch (runs/F/task_K/), resumed or read back when there.
  FidelityRun run_task(int task, bool lf) {
    const rl::AgentFile& file = lf ? lf_agent_ : hf_agent_;
    const FidelityStage& stage = lf ? cfg_.lf : cfg_.hf;
    FidelityRun r;
    r.fidelity = lf ? "lf" : "hf";
    r.task = task;
    r.budget = lf ? lf_steps_ : hf_steps_;
    const fs::path dir = out_ / "runs" / r.fidelity / fmt::format("task_{}", task);
    SpecTrainRequest req;
    req.spec_path = spec_path_;
    req.fidelity = lf ? oomdp::Fidelity::kLow : oomdp::Fidelity::kHigh;
    req.task = lf ? lf_tasks_[task] : hf_tasks_[task];
    req.tasks_name = fmt::format("task {} ({})", task, r.fidelity);
    req.algo = stage.algo;
    req.steps = r.budget;
    req.seed = derive_seed(cfg_.seed, 100 + static_cast<std::uint64_t>(task));  // both twins
    req.config_path = stage.agent_file;
    req.out = dir.string();
    if (file.stop.on_evaluation()) {
      // The criterion's evaluations are the run's (as in the experiment's HF runs).
      req.eval_every = file.stop.eval_every;
      req.eval_episodes = file.stop.eval_episodes;
    }
    const rl::TrainResult result = train_on_spec(spec_, req);
    const auto curve = target_curve((dir / "curve.csv").string(), 0, 0);
    std::vector<EvalPoint> evals;
    if (fs::exists(dir / "eval.csv")) evals = target_evals((dir / "eval.csv").string(), 0);
    MetricsConfig mcfg;
    mcfg.stop = file.stop;
    r.metrics = run_metrics(curve, evals, 0, r.budget, mcfg);
    r.trainer_steps_to_threshold = result.tasks.front().steps_to_threshold;
    r.wall_seconds = result.wall_seconds;
    return r;
  }

  FidelityResult write_report(const std::vector<std::string>& gathered) {
    std::vector<FidelityRun> lf_runs(cfg_.tasks), hf_runs(cfg_.tasks);
    for (const auto& s : gathered) {
      FidelityRun r = run_from_json(Json::parse(s));
      (r.fidelity == "lf" ? lf_runs : hf_runs)[r.task] = r;
    }
    std::vector<FidelityPair> steps, seconds;
    std::vector<Measured> lf_steps, hf_steps;
    Json per_task = Json::array();
    Json timing_tasks = Json::array();
    auto side = [](const FidelityRun& r) {
      Json j = run_json(r);
      j.erase("fidelity");
      j.erase("task");
      j.erase("wall_seconds");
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
    report["budgets"] = Json{{"lf", lf_steps_}, {"hf", hf_steps_}};
    report["stop"] = Json{{"lf", lf_agent_.stop}, {"hf", hf_agent_.stop}};
    report["tasks"] = per_task;
    report["censored"] = Json{{"lf", lf_censored}, {"hf", hf_censored}};
    report["qualification"] = Json{{"fraction", q_steps},
                                   {"lf_faster", static_cast<int>(std::lround(q_steps * n))},
                                   {"tasks", n}};
    report["difficulty_agreement"] = Json{{"spearman", rho.rho},
                                          {"ci95", Json::array({rho.ci_low, rho.ci_high})},
                                          {"n", rho.n},
                                          {"censored_ranked_last", true}};
    const Json timing = Json{
        {"tasks", timing_tasks},
        {"qualification_seconds", Json{{"fraction", q_seconds},
                                       {"lf_faster", static_cast<int>(std::lround(q_seconds * n))},
                                       {"tasks", n}}}};

    std::string md = fmt::format("# lfgen fidelity: {}\n\n", spec_.domain.name());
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
    md += fmt::format(
        "\nQualification in wall-clock seconds (timing.json): {} of {} tasks ({}) reached the "
        "threshold sooner in LF.\n",
        static_cast<int>(std::lround(q_seconds * n)), n, number(q_seconds));
    write_file_atomic((out_ / "fidelity.json").string(), report.dump(2) + "\n");
    write_file_atomic((out_ / "timing.json").string(), timing.dump(2) + "\n");
    write_file_atomic((out_ / "fidelity.md").string(), md);
    return {report, md, (out_ / "fidelity.md").string()};
  }

  const std::string spec_path_;
  const FidelityConfig& cfg_;
  const RunnerOptions& opts_;
  Comm& comm_;
  const oomdp::Spec spec_;
  const LfGenResult lf_;
  const fs::path out_;
  const rl::AgentFile lf_agent_, hf_agent_;
  const long long lf_steps_, hf_steps_;
  std::vector<oomdp::Task> lf_tasks_, hf_tasks_;
  FolderLock lock_;
};

}  // namespace

Json FidelityConfig::to_json() const {
  return Json{{"tasks", tasks}, {"seed", seed}, {"lf", stage_json(lf)}, {"hf", stage_json(hf)}};
}

FidelityConfig parse_fidelity_config(const std::string& yaml_text, const std::string& path) {
  const YAML::Node root = load_root(yaml_text, path, "a fidelity config");
  FidelityConfig c;
  c.path = path;
  if (root.IsNull()) return c;  // an empty file: every default
  try {
    check_keys(path, root, "", {"tasks", "seed", "lf", "hf"});
    if (root["tasks"]) {
      c.tasks = static_cast<int>(integer(path, root["tasks"], "tasks", 1, kMaxFidelityTasks));
    }
    if (root["seed"]) {
      c.seed =
          static_cast<std::uint64_t>(integer(path, root["seed"], "seed", 0, 9'000'000'000'000'000));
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
                                             std::uint64_t seed) {
  const auto& goals = space.lf().lf_domain.goals();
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
    const double lo = static_cast<double>(stratum) / per_goal;
    const double hi = static_cast<double>(stratum + 1) / per_goal;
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
      } else if (!any_size) {
        any_size = task;
      }
    }
    if (!chosen) chosen = any_size;
    if (!chosen) {
      throw Error(fmt::format(
          "the task space has no more distinct tasks of goal {} after {} drawn: ask for fewer "
          "tasks (tasks: in the fidelity config)",
          quote(goal), out.size()));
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

double qualified_fraction(const std::vector<FidelityPair>& pairs) {
  if (pairs.empty()) return std::nan("");
  int faster = 0;
  for (const auto& p : pairs) {
    if (p.lf && (!p.hf || *p.lf < *p.hf)) ++faster;
  }
  return static_cast<double>(faster) / static_cast<double>(pairs.size());
}

FidelityResult run_fidelity(const std::string& spec_path, const FidelityConfig& config,
                            const RunnerOptions& options, Comm& comm) {
  std::error_code ec;
  if (!fs::exists(spec_path, ec) && !ec) {
    throw Error(fmt::format("spec {} does not exist: check --spec (e.g. src/domains/*/*.yaml)",
                            quote(spec_path)));
  }
  prepare_output_dir(options.out_dir);
  return FidelityReport(spec_path, config, options, comm).run();
}

FidelityResult run_fidelity_file(const std::string& spec_path, const std::string& config_path,
                                 const RunnerOptions& options, Comm& comm) {
  const FidelityConfig cfg =
      config_path.empty() ? FidelityConfig{} : load_fidelity_config(config_path);
  return run_fidelity(spec_path, cfg, options, comm);
}

}  // namespace lfgen::experiment
