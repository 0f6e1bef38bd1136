// A finished (or cut-off) training run's target task, read back from its run directory
// (rl/train.h): the episodes the stop criterion saw (curve.csv) and the evaluations of its policy
// (eval.csv), as the metrics take them (experiment/metrics.h). The experiment's HF runs and the
// fidelity report's LF and HF runs are read through these, so a run's time-to-threshold has one
// definition. A missing or damaged file throws lfgen::Error naming it and saying to redo the run.
#pragma once

#include <string>
#include <vector>

#include "experiment/metrics.h"

namespace lfgen::experiment {

// Task `task_index`'s episodes from CSV (a curve.csv), in the criterion's order, at their release
// step less `offset` (the task's first step).
std::vector<CurvePoint> target_curve(const std::string& csv, int task_index, long long offset);
// Task `task_index`'s evaluations from CSV (an eval.csv), at task steps.
std::vector<EvalPoint> target_evals(const std::string& csv, int task_index);

}  // namespace lfgen::experiment
