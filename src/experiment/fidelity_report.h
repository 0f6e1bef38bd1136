// One fidelity report (fidelity.h) as a run plan on a campaign (experiment/campaign.h): the
// drawn tasks, the runs they ask for in each fidelity (fidelity_runs.cc) and the report written
// from their records (fidelity_report.cc). run_fidelity makes one for the spec's own LF_Gen and,
// with calibration, one per candidate discretization. Internal to the experiment layer.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "base/enum_table.h"
#include "base/json.h"
#include "experiment/campaign.h"
#include "experiment/fidelity.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"

namespace lfgen::experiment {

// How a report's LF side differs from the spec's own (calibration: another X for one parameter)
// and where its HF runs are.
struct FidelityVariant {
  std::vector<oomdp::ParamRef> params;  // the parameters whose X is replaced (none: the spec's)
  double x = 0.0;
  std::string label;              // "wall.width=0.5"
  std::filesystem::path hf_runs;  // the HF run directories' parent; empty: OUT/runs/hf
  bool checks = true;  // lock the folder, check its config and inputs (else the caller's)
};

// What a run trains: a drawn task from scratch (runs/F/task_K), the target from scratch
// (runs/F/target) or the source task K and then the target (runs/F/transfer_K).
enum class RunKind { kTask, kTarget, kTransfer };
inline constexpr EnumTable<RunKind, 3> kRunKinds{
    "fidelity run kind",
    {{{RunKind::kTask, "task"}, {RunKind::kTarget, "target"}, {RunKind::kTransfer, "transfer"}}}};
constexpr const auto& table_of(RunKind) {
  return kRunKinds;
}

struct RunKey {
  RunKind kind = RunKind::kTask;
  int task = 0;  // the drawn task (kTask, kTransfer); 0 for kTarget
  bool lf = true;
};

// One run in one fidelity as the report reads it (from its RunRecord).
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

class FidelityReport {
 public:
  FidelityReport(const std::string& spec_path, const FidelityConfig& cfg, const RunnerOptions& opts,
                 Comm& comm, FidelityVariant variant = {});

  // Draws the tasks (throws lfgen::Error when a variant's LF twin of one is not valid): what
  // can be checked before any run.
  void prepare();

  // The runs and, on rank 0, the report.
  FidelityResult run();

 private:
  // The drawn task of transfer pair j: spread over the draw (task i has goal i mod G and the
  // tasks of a goal go up in size), so that the sources cover the goals and the sizes.
  int source_task(int j) const;
  Json config_json() const;
  void draw_tasks();
  Json tasks_json() const;
  std::vector<RunKey> plan() const;
  std::filesystem::path run_dir(const RunKey& key) const;
  // One run, resumed or read back when it is there.
  RunRecord run_one(const RunKey& key);
  FidelityRun fidelity_run(const RunRecord& record) const;
  FidelityResult write_report(const std::vector<RunRecord>& records);
  void add_transfer(const FidelityRun& lf_target, const FidelityRun& hf_target,
                    const std::vector<FidelityRun>& lf_transfer,
                    const std::vector<FidelityRun>& hf_transfer, Json& report, std::string& md,
                    Json& timing) const;
  // The HF cost model fitted on the report's runs (fidelity.h, cost_evidence and
  // cost_model_report): its part of the report, and cost_model.json when the fit is not refused.
  void add_cost_model(Json& report, std::string& md) const;

  const std::string spec_path_;
  const FidelityConfig& cfg_;
  Campaign campaign_;
  const FidelityVariant variant_;
  const oomdp::Spec base_spec_;
  const oomdp::Spec spec_;  // base_spec_ with the variant's X
  const LfGenResult base_lf_;
  const LfGenResult lf_;
  const std::filesystem::path out_;
  const rl::AgentFile lf_agent_, hf_agent_;
  const long long lf_steps_, hf_steps_;
  const long long lf_source_steps_, hf_source_steps_;
  const int pairs_;
  std::vector<oomdp::Task> lf_tasks_, hf_tasks_;
};

}  // namespace lfgen::experiment
