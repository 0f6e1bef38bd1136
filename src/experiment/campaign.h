// The campaign every experiment kind is written on (the paper's protocol, experiment/runner.h;
// the fidelity report, experiment/fidelity.h; the HF race and the HF teacher to come): a kind is
// a run plan and a report, and the campaign does the rest of the orchestration once:
//   - the output folder: made, locked for one writer (every rank of one mpirun is one writer),
//     its config.json and inputs.json (experiment/inputs.h) checked against what it was made
//     with, and refused naming what changed;
//   - one stage config per fidelity (experiment/stage_config.h: the agent file, budgets,
//     evaluation), read from YAML in one place (config_yaml::read_stage) for every kind's config;
//   - one stage's training (train_stage): the only place where an rl::train call's inputs (the
//     agent, its seeds, the run options) are assembled;
//   - keyed runs spread over the ranks of a Comm (run k on rank k mod ranks) and, on each rank,
//     over `jobs` threads, with one progress line per finished run; their records (RunRecord)
//     gathered on every rank.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/folder_lock.h"
#include "base/json.h"
#include "env/space.h"
#include "experiment/comm.h"
#include "experiment/metrics.h"
#include "experiment/stage_config.h"
#include "oomdp/task.h"
#include "rl/config.h"
#include "rl/train.h"

namespace lfgen::experiment {

// How a campaign runs on this process: its folder, its threads, its voice.
struct RunnerOptions {
  std::string out_dir;
  int jobs = 1;        // runs trained at once on this rank
  bool quiet = false;  // no progress lines on stderr
};

// One training run of a stage: what rl::train takes besides the agent file.
struct StageRun {
  std::vector<rl::TrainTask> tasks;  // at least one; the last is the target
  long long budget = 0;              // rl::train's budget (recorded in config.json)
  // Seeds the agent (derive_seed(seed, 1)) and the envs (derive_seed(seed, 2)).
  std::uint64_t seed = 0;
  std::string dir;  // run directory (rl/train.h); empty: nothing is written
  rl::EvalOptions eval;
  Json extra = Json::object();  // more fields for config.json
  rl::Progress progress = rl::Progress::kNone;
  std::function<void(const rl::EpisodeRecord&)> on_episode;
  bool needs_final_agent = true;  // rl::RunOptions::needs_final_agent
  // The agent's spaces when the caller read them once from a probe env; unset: the agent is
  // made for an env of the first task (rl::make_agent_for, which refuses what cannot learn there).
  std::optional<env::Space> observation_space, action_space;
  // An agent state to start from (Agent::save_final_state bytes; empty: a fresh agent). The agent
  // is reseeded with its own seed after loading it.
  std::string start;
  // Steps per segment, in place of the agent file's checkpoint_every (rl::RunOptions).
  std::optional<long long> checkpoint_every;
  long long pause_at_total_steps = 0;  // rl::RunOptions::pause_at_total_steps
};

struct StageResult {
  rl::TrainResult result;
  std::unique_ptr<rl::Agent> agent;  // as the run left it
};

// Trains a fresh (or `run.start`'s) agent of `file` along `run.tasks` under its stop criterion,
// checkpointing every file.checkpoint_every steps when the file says so. Throws what rl::train
// throws.
StageResult train_stage(const rl::AgentFile& file, const StageRun& run);

// One finished run as it crosses between ranks: its key (the kind's, e.g. condition and seed),
// its last task's (the target's) episodes and evaluations, and the trainer's result.
struct RunRecord {
  Json key;
  long long offset = 0;  // steps of the tasks before the last
  long long budget = 0;  // of the last task, as the kind's metrics take it
  std::vector<CurvePoint> curve;
  std::vector<EvalPoint> evals;
  rl::TrainResult train_result;

  // The last task's metrics under `stop` (experiment/metrics.h).
  RunMetrics metrics(const rl::StopCriterion& stop) const;
  Json to_json() const;
  static RunRecord from_json(const Json& j);
};

// A run's record read back from its directory `dir` after `result` (its curve.csv and eval.csv;
// no eval.csv is no evaluations unless `evals_required`, when it is refused as damaged).
RunRecord read_run_record(const std::string& dir, const rl::TrainResult& result, Json key,
                          long long budget, bool evals_required);

class Campaign {
 public:
  Campaign(RunnerOptions options, Comm& comm);

  // Makes the folder, locks it (rank 0; experiment/inputs.h), then checks config.json against
  // `config` and inputs.json against `inputs`, and writes them where new (rank 0). `what` names
  // the folder's content in refusals ("an experiment").
  void open(const Json& config, const Json& inputs, const std::string& what);
  // The same for a folder inside an open campaign's (no lock, no inputs of its own).
  void open_within(const Json& config, const std::string& what) const;

  // A progress line on stderr, "[rank R] TEXT" (none when quiet).
  void say(const std::string& text) const;

  // Item k of `n` made by make(k) on rank k mod ranks (on `threads` threads); every rank gets
  // every item, rank 0's first, each rank's in order.
  std::vector<std::string> spread(int n, int threads,
                                  const std::function<std::string(int)>& make) const;
  // Run k of `n` (run(k)) spread so on the options' jobs threads, with a progress line
  // "[FINISHED/MINE] " + line(record, seconds) as each ends; every rank gets every record.
  std::vector<RunRecord> run_all(
      int n, const std::function<RunRecord(int)>& run,
      const std::function<std::string(const RunRecord&, double seconds)>& line) const;

  bool writer() const { return comm_.rank() == 0; }
  const std::string& out_dir() const { return options_.out_dir; }
  const RunnerOptions& options() const { return options_; }
  Comm& comm() const { return comm_; }

 private:
  RunnerOptions options_;
  Comm& comm_;
  FolderLock lock_;  // rank 0's, while the campaign runs
};

}  // namespace lfgen::experiment
