// Is the LF twin a good proxy for HF? (`lfgen fidelity`, issue 22.) Tasks drawn from the spec's
// task space are each trained from scratch in LF and, through the spec's mapping (LF_Gen's
// AffineMap), in HF; the report compares the two fidelities on the same tasks:
//   - per task: LF and HF steps to threshold (experiment/metrics.h's time-to-threshold, the
//     trainer's stop criterion replayed; a task that never reached it is censored);
//   - qualification: the fraction of tasks whose LF run reached its threshold in fewer steps
//     than its HF twin (the paper's Delta(M_LF - M_HF) > 0), and the same in wall-clock seconds;
//     a censored run counts as slower than any run that reached its threshold, two censored runs
//     as neither faster;
//   - difficulty agreement: Spearman's rho between LF and HF steps to threshold, censored tasks
//     ranked last, with a bootstrap 95% interval (experiment/agreement.h).
// Every run is a directory, kept; a finished one is read back, a cut-off one resumes, so the
// same command after a kill finishes the report. Runs go to a thread pool (`jobs`) and over the
// ranks of a Comm (MPI); rank 0 writes the report.
//
// The config (YAML; every key checked; paths relative to the config file):
//   tasks: 30                     # tasks drawn (1..kMaxFidelityTasks)
//   seed: 0                       # draws the tasks and seeds each task's training
//   lf: {algo: ppo, agent: lf_agent.yaml, steps: 200000}    # budget per LF run; default: the
//                                                           # spec's curriculum target_steps
//   hf: {algo: ppo, agent: hf_agent.yaml, steps: 2000000}   # budget per HF run (default 2M)
// The stop criterion of each fidelity is its agent file's (rl/config.h); each run stops when it
// holds.
//
// Task draw (stratified, deterministic in the seed): task i has goal i mod G (the spec's goals in
// order); the tasks of one goal cover the size range in equal strata, a task's size being the
// mean position of its ordered parameters (integer and continuous ranges, e.g. the arena's
// width and height; not sets of values such as counts) within their LF ranges. Each task is
// drawn by rejection from the task space (curriculum/task_space.h) until one of its goal, in its
// stratum and not drawn before, is found; when a stratum has none, any such task of the goal.
//
// Output folder:
//   config.json  inputs.json     the config as resolved, the spec and agent files by content
//   tasks.json                   the drawn tasks, LF and HF
//   runs/lf/task_K/ runs/hf/task_K/   each a run directory (rl/train.h)
//   fidelity.json  fidelity.md   the report (fidelity.json holds no wall-clock number: the same
//                                inputs give the same bytes, resumed or not)
//   timing.json                  wall-clock seconds per run and the qualification in seconds
//   lfgen.lock                   held by rank 0 while the report is made (base/folder_lock.h)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/json.h"
#include "curriculum/task_space.h"
#include "experiment/agreement.h"
#include "experiment/comm.h"
#include "experiment/metrics.h"
#include "experiment/runner.h"
#include "oomdp/task.h"

namespace lfgen::experiment {

inline constexpr int kMaxFidelityTasks = 10000;
inline constexpr long long kFidelityHfDefaultSteps = 2'000'000;

struct FidelityStage {
  std::string algo = "ppo";  // ppo | reinforce | her
  std::string agent_file;    // empty: the defaults of the algorithm and fidelity
  std::optional<long long> steps;
};

struct FidelityConfig {
  std::string path;  // the config file ("" when none: every default)
  int tasks = 10;
  std::uint64_t seed = 0;
  FidelityStage lf, hf;

  Json to_json() const;
};

// Reads and checks a fidelity config. Throws lfgen::Error (file:line: key: problem; what is
// valid) for an unknown key or a value of the wrong type or out of its range.
FidelityConfig load_fidelity_config(const std::string& path);
FidelityConfig parse_fidelity_config(const std::string& yaml_text, const std::string& path);

// The task draw described above: `n` distinct LF tasks of `space`. Throws lfgen::Error when the
// task space has fewer distinct tasks of a goal than the draw asks for.
std::vector<oomdp::Task> draw_fidelity_tasks(const curriculum::TaskSpace& space, int n,
                                             std::uint64_t seed);

// A run's steps to threshold as the agreement and the qualification take it (metrics.h's
// time_to_threshold): nullopt when the run is censored.
Measured steps_to_threshold(const RunMetrics& m);

// One fidelity's measurement of a task: steps to threshold (nullopt when censored) or seconds.
struct FidelityPair {
  Measured lf, hf;
};
// Fraction of pairs with lf < hf, a censored (nullopt) value slower than any other; NaN for no
// pairs.
double qualified_fraction(const std::vector<FidelityPair>& pairs);

struct FidelityResult {
  Json report;           // fidelity.json's content (rank 0; empty elsewhere)
  std::string markdown;  // fidelity.md's content
  std::string report_path;
};

// `spec_path`: the spec file. Throws lfgen::Error for a bad spec, config, agent file or folder.
FidelityResult run_fidelity(const std::string& spec_path, const FidelityConfig& config,
                            const RunnerOptions& options, Comm& comm);
// What `lfgen fidelity` and Python's `lfgen.fidelity` run: the config file loaded (empty path:
// every default), then run_fidelity.
FidelityResult run_fidelity_file(const std::string& spec_path, const std::string& config_path,
                                 const RunnerOptions& options, Comm& comm);

}  // namespace lfgen::experiment
