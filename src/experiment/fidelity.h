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
//     ranked last, with a bootstrap 95% interval (experiment/agreement.h);
//   - transfer agreement: pairs (source task, then the target), each trained from a fresh agent
//     in both fidelities, against the target from scratch: the LF gain of each source (in the
//     order the curriculum search ranks one-task curricula by) against the HF gain of its HF
//     twin (the experiment's time-to-threshold with the source's steps), their rank correlation
//     with its interval, and how often the two fidelities agree that the source helps (see
//     transfer_gain below);
//   - the HF cost model (curriculum/cost_model.h) fitted on these runs, written to
//     cost_model.json for `lfgen optimize --cost-model` and the experiment's lf_priced
//     condition, with its leave-one-task-out accuracy (cost_model_report below); a fit from too
//     little evidence is reported as refused, with what is missing, and writes no model.
// Every run is a directory, kept; a finished one is read back, a cut-off one resumes, so the
// same command after a kill finishes the report. Runs go to a thread pool (`jobs`) and over the
// ranks of a Comm (MPI); rank 0 writes the report.
//
// The config (YAML; every key checked; paths relative to the config file):
//   tasks: 30                     # tasks drawn (1..kMaxFidelityTasks)
//   seed: 0                       # draws the tasks and seeds each task's training
//   goals: [reach, pick]          # the goals drawn (default: every goal of the spec, in order)
//   max_size: 0.4                 # the largest task size drawn, in (0, 1] (default 1): a
//                                 # task's size is defined below; 0.4 keeps the smaller tasks,
//                                 # e.g. where HF runs of large ones are not affordable
//   transfer: 15                  # source tasks paired with the target (0..tasks; default:
//                                 # tasks): pair j's source is drawn task j * tasks / transfer
//   lf: {algo: ppo, agent: lf_agent.yaml, steps: 200000, source_steps: 200000}
//   hf: {algo: ppo, agent: hf_agent.yaml, steps: 2000000, source_steps: 500000}
// steps: the budget of each run's task (a drawn task, the target, or a pair's target; default
// LF: the spec's curriculum target_steps, HF: 2M); source_steps: a pair's source task's budget
// (default LF: the spec's curriculum source_steps, as the search's; HF: 2M, the experiment's).
// The stop criterion of each fidelity is its agent file's (rl/config.h); each run stops when it
// holds.
//
// Task draw (stratified, deterministic in the seed): task i has goal i mod G (the config's goals,
// or the spec's, in order); the tasks of one goal cover the size range [0, max_size] in equal
// strata, a task's size being the mean position of its ordered parameters (integer and
// continuous ranges, e.g. the arena's width and height; not sets of values such as counts)
// within their LF ranges. Each task is
// drawn by rejection from the task space (curriculum/task_space.h) until one of its goal, in its
// stratum and not drawn before, is found; when a stratum has none, any such task of the goal.
//
// Output folder:
//   config.json  inputs.json     the config as resolved, the spec and agent files by content
//   tasks.json                   the drawn tasks, LF and HF
//   runs/lf/task_K/ runs/hf/task_K/   each a run directory (rl/train.h): task K from scratch
//   runs/F/target/                the target from scratch (with transfer pairs)
//   runs/F/transfer_K/            task K, then the target (a transfer pair)
//   fidelity.json  fidelity.md   the report (fidelity.json holds no wall-clock number: the same
//                                inputs give the same bytes, resumed or not)
//   cost_model.json              the HF cost model fitted on the runs (when the fit is not refused)
//   timing.json                  wall-clock seconds per run and the qualification in seconds
//   lfgen.lock                   held by rank 0 while the report is made (base/folder_lock.h)
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/json.h"
#include "curriculum/cost_model.h"
#include "curriculum/task_space.h"
#include "experiment/agreement.h"
#include "experiment/campaign.h"
#include "experiment/comm.h"
#include "experiment/metrics.h"
#include "oomdp/task.h"

namespace lfgen::experiment {

inline constexpr int kMaxFidelityTasks = 10000;
inline constexpr long long kFidelityHfDefaultSteps = 2'000'000;
// The experiment's default HF source budget (experiment_config.h, hf.source_steps).
inline constexpr long long kFidelityHfDefaultSourceSteps = 2'000'000;

struct FidelityConfig {
  std::string path;  // the config file ("" when none: every default)
  int tasks = 10;
  std::uint64_t seed = 0;
  std::optional<int> transfer;     // source tasks paired with the target (default: every task)
  std::vector<std::string> goals;  // empty: every goal of the spec
  double max_size = 1.0;
  StageConfig lf, hf;  // algo, agent, steps, source_steps

  Json to_json() const;
};

// Reads and checks a fidelity config. Throws lfgen::Error (file:line: key: problem; what is
// valid) for an unknown key or a value of the wrong type or out of its range.
FidelityConfig load_fidelity_config(const std::string& path);
FidelityConfig parse_fidelity_config(const std::string& yaml_text, const std::string& path);

// A task's size as the draw strata take it: the mean position of its ordered parameters within
// their ranges in `lf_domain`, in [0, 1] (0 when it has none).
double task_size(const oomdp::Task& t, const oomdp::Domain& lf_domain);

// The task draw described above: `n` distinct LF tasks of `space`, of `goals` (empty: the spec's)
// and of sizes up to `max_size`. Throws lfgen::Error when a goal is not the spec's, or when the
// task space has fewer distinct tasks of a goal within max_size than the draw asks for.
std::vector<oomdp::Task> draw_fidelity_tasks(const curriculum::TaskSpace& space, int n,
                                             std::uint64_t seed,
                                             const std::vector<std::string>& goals = {},
                                             double max_size = 1.0);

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

// Transfer agreement. A pair is (source task, then the target), trained from a fresh agent: the
// source until its stop criterion or its budget, then the target until its criterion. Its cost
// is its steps to the target's threshold counting the source's steps (RunMetrics'
// time_to_threshold_with_offset: the beam search's score of a one-task curriculum in LF, the
// experiment's time-to-threshold with offset in HF); nullopt when the target never reached it.
Measured curriculum_cost(const RunMetrics& with_source);
struct TransferGain {
  Measured cost;
  Measured gain_steps;  // scratch - cost; nullopt when either is censored
  Measured ratio;       // cost / scratch (the experiment's ratio to scratch); nullopt likewise
  bool helps = false;   // cost < scratch, a censored one slower than any other (as qualification)
  // What the search ranks pairs that never reached the target by: the target's final success
  // rate (the trainer's, rl/train.h TaskResult::final_success_rate) and the steps spent.
  double target_success = 0.0;
  long long steps = 0;  // source + target steps
};
TransferGain transfer_gain(const RunMetrics& with_source, const Measured& scratch,
                           double target_success = 0.0);
// Each pair's rank (1 = the best; ties averaged) in the beam search's order of one-task
// curricula (curriculum/beam_search.cc): those that reached the target first, fewest steps
// first; then the others, highest target success first, then fewest steps. The gain the search
// relies on is this order: a pair that never reached the target still gains more than another
// when it left the target closer to its threshold.
std::vector<Measured> search_ranks(const std::vector<TransferGain>& gains);
struct TransferAgreement {
  // Spearman's rho between the LF gains (the search's order, search_ranks) and the HF gains
  // (the experiment's: cost, censored pairs ranked as the smallest gains) of the pairs, with its
  // bootstrap 95% interval. The gains of one fidelity share one scratch, so their ranks are the
  // costs' reversed (in LF the search's ranks), and rho is the costs' rho.
  Correlation rho;
  int lf_helps = 0, hf_helps = 0;  // pairs whose source helps, in each fidelity
  int agree = 0;                   // pairs where the two fidelities agree on helps
};
TransferAgreement transfer_agreement(const std::vector<TransferGain>& lf,
                                     const std::vector<TransferGain>& hf, std::uint64_t seed);

// The HF cost model's evidence in a report (fidelity.json's content, as lfgen fidelity writes it;
// `lf_target`: the spec's LF target, which the report does not hold): each drawn task alone (LF
// and HF steps to threshold, each its budget when censored), and with transfer pairs the target
// alone (its own fold) and the target after each pair's source (after_curriculum; in the source
// task's fold). Throws lfgen::Error when the report lacks a field it reads.
std::vector<curriculum::CostEvidence> cost_evidence(const Json& report,
                                                    const oomdp::Task& lf_target);
// The HF cost model's part of the report. json:
// fidelity.json's "cost_model": {"fitted", "refused" (the fit's message, when refused), "model"
// (cost_model.json's content), "loto": {"spearman", "ci95", "n" (Spearman's rho between the
// held-out predictions and the HF steps, censored runs ranked last, with its bootstrap interval,
// over the rows predicted), "median_abs_log_error" (over those that reached the threshold),
// "refused_folds", "after_curriculum": {"spearman", "ci95", "n"} (the same over the rows of a
// task after a curriculum: the target after each source, which a priced search ranks), "rows":
// [{"label", "predicted", "hf_steps", "censored"}]}}.
struct CostModelReport {
  Json json;
  std::string markdown;
  std::optional<curriculum::CostModel> model;  // nullopt when the fit was refused
};
CostModelReport cost_model_report(const std::vector<curriculum::CostEvidence>& evidence,
                                  const oomdp::Domain& lf_domain, std::uint64_t seed);

struct FidelityResult {
  Json report;           // fidelity.json's content (rank 0; empty elsewhere)
  std::string markdown;  // fidelity.md's content
  std::string report_path;
  Json calibration;  // calibration.json's content (with `calibrate`; else null)
  std::string calibration_markdown;
};

// `spec_path`: the spec file. Throws lfgen::Error for a bad spec, config, agent file, folder or
// `calibrate`, before any run.
//
// Calibration (`calibrate`: "PARAM=X1,X2,..." as lfgen/discretization_option.h parses it; empty:
// none): after the report, the LF side again for each candidate X (LF_Gen run on the spec with
// that X for PARAM) on the LF twins of the same HF tasks (each drawn task's HF twin mapped back
// through the candidate's mapping), the HF runs read back from the report's: OUT/calibrate/
// PARAM=X/ holds each candidate's LF runs and its fidelity.json and fidelity.md (a candidate
// equal to the spec's X is the report itself). OUT/calibration.json and calibration.md list
// every candidate's qualification and agreements with their intervals and the best X (by
// transfer agreement when there are transfer pairs, else by difficulty agreement), whether its
// interval separates it from the runner-up, and the `lfgen generate --discretization` that
// takes it.
FidelityResult run_fidelity(const std::string& spec_path, const FidelityConfig& config,
                            const RunnerOptions& options, Comm& comm,
                            const std::string& calibrate = "");
// What `lfgen fidelity` and Python's `lfgen.fidelity` run: the config file loaded (empty path:
// every default), then run_fidelity.
FidelityResult run_fidelity_file(const std::string& spec_path, const std::string& config_path,
                                 const RunnerOptions& options, Comm& comm,
                                 const std::string& calibrate = "");

}  // namespace lfgen::experiment
