#include "experiment/campaign.h"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/files.h"
#include "base/parallel.h"
#include "base/random.h"
#include "base/run_folder.h"
#include "experiment/inputs.h"
#include "experiment/run_files.h"
#include "rl/agent.h"

namespace lfgen::experiment {

namespace fs = std::filesystem;

StageResult train_stage(const rl::AgentFile& file, const StageRun& run) {
  const std::uint64_t agent_seed = derive_seed(run.seed, 1);
  StageResult out;
  if (run.observation_space && run.action_space) {
    out.agent = rl::make_agent(file.agent, *run.observation_space, *run.action_space, agent_seed);
  } else {
    const auto probe = run.tasks.front().make_env();
    out.agent = rl::make_agent_for(file.agent, *probe, agent_seed);
  }
  if (!run.start.empty()) {
    out.agent->load_state(run.start);
    // load_state brings the parent's random stream: each child samples from its own seed.
    out.agent->reseed(agent_seed);
  }
  rl::RunOptions options;
  options.seed = derive_seed(run.seed, 2);
  options.dir = run.dir;
  if (file.checkpoint_every) options.checkpoint_every = *file.checkpoint_every;
  if (run.checkpoint_every) options.checkpoint_every = *run.checkpoint_every;
  options.pause_at_total_steps = run.pause_at_total_steps;
  options.progress = run.progress;
  options.extra = run.extra;
  options.eval = run.eval;
  options.on_episode = run.on_episode;
  options.needs_final_agent = run.needs_final_agent;
  out.result = rl::train(*out.agent, run.tasks, file.stop, run.budget, options);
  return out;
}

RunMetrics RunRecord::metrics(const rl::StopCriterion& stop) const {
  MetricsConfig config;
  config.stop = stop;
  return run_metrics(curve, evals, offset, budget, config);
}

Json RunRecord::to_json() const {
  Json c = Json::array();
  for (const auto& p : curve)
    c.push_back(Json::array({p.step, p.success ? 1 : 0, p.episode_return, p.length}));
  Json e = Json::array();
  for (const auto& v : evals) {
    e.push_back(
        Json::array({v.step, v.success, v.greedy_success, v.episode_return, v.greedy_return}));
  }
  return Json{{"key", key}, {"offset", offset}, {"budget", budget},
              {"curve", c}, {"evals", e},       {"train_result", train_result.to_json()}};
}

RunRecord RunRecord::from_json(const Json& j) {
  RunRecord r;
  r.key = j.at("key");
  r.offset = j.at("offset").get<long long>();
  r.budget = j.at("budget").get<long long>();
  for (const auto& p : j.at("curve"))
    r.curve.push_back(
        {p[0].get<long long>(), p[1].get<int>() != 0, p[2].get<double>(), p[3].get<int>()});
  for (const auto& e : j.at("evals")) {
    r.evals.push_back({e[0].get<long long>(), e[1].get<double>(), e[2].get<double>(),
                       e[3].get<double>(), e[4].get<double>()});
  }
  r.train_result = rl::TrainResult::from_json(j.at("train_result"));
  return r;
}

RunRecord read_run_record(const std::string& dir, const rl::TrainResult& result, Json key,
                          long long budget, bool evals_required) {
  RunRecord r;
  r.key = std::move(key);
  const int last = static_cast<int>(result.tasks.size()) - 1;
  for (int i = 0; i < last; ++i) r.offset += result.tasks[static_cast<std::size_t>(i)].steps;
  r.budget = budget;
  const fs::path d = dir;
  r.curve = target_curve((d / "curve.csv").string(), last, r.offset);
  if (evals_required || fs::exists(d / "eval.csv")) {
    r.evals = target_evals((d / "eval.csv").string(), last);
  }
  r.train_result = result;
  return r;
}

Campaign::Campaign(RunnerOptions options, Comm& comm) : options_(std::move(options)), comm_(comm) {}

void Campaign::open(const Json& config, const Json& inputs, const std::string& what) {
  const std::string& dir = options_.out_dir;
  fs::create_directories(dir);
  // Not another command's folder (the config tells an experiment's from a fidelity report's).
  check_run_folder(dir, run_kind_of_config(config));
  // A folder this process cannot write it cannot damage either: it is read back unlocked (a
  // finished campaign writes nothing then), and whatever it would have to write fails naming the
  // file (a run to go on with, its own lock).
  if (folder_writable(dir)) lock_ = lock_folder_for_ranks(dir, comm_);
  // config.json first compared only: a folder of another config is refused before its inputs.
  check_folder_config(dir, config, what, false);
  check_inputs(dir, inputs, what, writer());
  if (writer()) check_folder_config(dir, config, what);
}

void Campaign::open_within(const Json& config, const std::string& what) const {
  fs::create_directories(options_.out_dir);
  check_folder_config(options_.out_dir, config, what, writer());
}

void Campaign::say(const std::string& text) const {
  if (!options_.quiet) std::cerr << fmt::format("[rank {}] {}\n", comm_.rank(), text);
}

std::vector<std::string> Campaign::spread(int n, int threads,
                                          const std::function<std::string(int)>& make) const {
  std::vector<int> mine;
  for (int k = 0; k < n; ++k) {
    if (k % comm_.size() == comm_.rank()) mine.push_back(k);
  }
  std::vector<std::string> items(mine.size());
  parallel_for(static_cast<int>(mine.size()), threads, [&](int i) { items[i] = make(mine[i]); });
  return comm_.all_gather(items);
}

std::vector<RunRecord> Campaign::run_all(
    int n, const std::function<RunRecord(int)>& run,
    const std::function<std::string(const RunRecord&, double seconds)>& line) const {
  int mine = 0;
  for (int k = 0; k < n; ++k) mine += k % comm_.size() == comm_.rank() ? 1 : 0;
  std::mutex say_mu;
  int finished = 0;
  const auto gathered = spread(n, options_.jobs, [&](int k) {
    const auto t0 = std::chrono::steady_clock::now();
    const RunRecord r = run(k);
    std::string item = r.to_json().dump();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard<std::mutex> lock(say_mu);
    ++finished;
    say(fmt::format("[{}/{}] {}", finished, mine, line(r, seconds)));
    return item;
  });
  std::vector<RunRecord> records;
  records.reserve(gathered.size());
  for (const auto& s : gathered) records.push_back(RunRecord::from_json(Json::parse(s)));
  return records;
}

}  // namespace lfgen::experiment
