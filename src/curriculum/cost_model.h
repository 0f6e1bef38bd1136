// An HF cost model (issue 38): predicts a task's HF steps to threshold from what the LF search
// knows of it (its LF steps to threshold and its features), so that a search in LF can price a
// curriculum in HF steps (beam_search.h, "Priced search").
//
// The model is log-linear:
//   log(HF steps) = a[goal] + sum_k b[k] * x[k]
// with one intercept per goal and a slope per feature that varied in the evidence:
//   log_lf_steps       log of the task's LF steps to threshold (its LF budget when censored)
//   lf_censored        1 when the LF run never reached its threshold (log_lf_steps is then a lower
//                      bound; this term prices how much more such a task costs in HF)
//   after_curriculum   1 when the task is trained after source tasks (a curriculum's target, or a
//                      source after another), 0 when from scratch
//   position.C.P       the mean position of parameter P over the objects of class C within its LF
//                      range, in [0, 1] (a discrete set of values by the value's index)
//   objects.C          how many objects of class C the task holds
// A feature the evidence holds constant is left out (it cannot be fitted; it predicts nothing).
//
// Fit: least squares on log steps. A run that never reached its HF threshold (censored) is a
// lower bound, not a value: it costs nothing when the prediction is at or above log(its budget),
// its squared shortfall below it otherwise (a one-sided squared loss; the objective is convex and
// is minimised by refitting with each censored row's value set to max(log budget, prediction)
// until the coefficients no longer move). A ridge of 1e-6 on the slopes (not on the goal
// terms) keeps collinear features determined. A fit is refused (lfgen::Error) unless every goal
// has at least kMinReachedPerGoal rows that reached their HF threshold and the rows that reached
// it outnumber the coefficients by at least kMinResidualRows.
//
// Leave-one-task-out (loto_accuracy): each fold holds out one task's rows (a drawn task alone and
// the curriculum it is the source of; the target alone), fits on the rest and predicts them.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "base/json.h"
#include "oomdp/domain.h"
#include "oomdp/task.h"

namespace lfgen::curriculum {

inline constexpr int kMinReachedPerGoal = 2;
inline constexpr int kMinResidualRows = 2;

// What the model knows of one training of one task, besides the task itself.
struct CostInput {
  long long lf_steps = 0;    // LF steps to threshold; the LF budget when censored
  bool lf_censored = false;  // the LF run never reached its threshold
  bool after = false;        // trained after source tasks
};

// One row of HF evidence: an LF task, what LF measured of it, and what HF did.
struct CostEvidence {
  oomdp::Task lf_task;
  CostInput lf;
  long long hf_steps = 0;    // HF steps to threshold; the HF budget when censored
  bool hf_censored = false;  // then hf_steps is a lower bound
  int fold = 0;              // rows of one task share a fold (leave-one-task-out)
  std::string label;         // e.g. "task 3", "target after task 3"
};

// Every candidate feature of a task (names as above), computed against the LF domain.
std::map<std::string, double> cost_features(const oomdp::Task& lf_task,
                                            const oomdp::Domain& lf_domain, const CostInput& in);

struct CostModel {
  std::vector<std::string> goals;     // in the evidence's order of first appearance
  std::vector<double> intercepts;     // a[goal], log HF steps
  std::vector<std::string> features;  // the fitted slopes' names, sorted
  std::vector<double> slopes;         // b[feature]
  // The evidence it was fitted on: rows, those that reached the HF threshold, tasks (folds),
  // and the root mean squared log error over the rows that reached it.
  int rows = 0, reached = 0, tasks = 0;
  double rms_log_error = 0.0;

  bool has_goal(const std::string& goal) const;
  // Predicted HF steps to threshold (> 0). Throws lfgen::Error when the task's goal has no term.
  double predict(const oomdp::Task& lf_task, const oomdp::Domain& lf_domain,
                 const CostInput& in) const;
  bool operator==(const CostModel&) const = default;
};

// Fits the model (see above). Throws lfgen::Error naming what is missing when the evidence is
// too little: how many rows reached the HF threshold, over how many goals, against how many the
// fit needs, and the goals with too few.
CostModel fit_cost_model(const std::vector<CostEvidence>& evidence, const oomdp::Domain& lf_domain);

// Leave-one-task-out: for each row, its prediction by the model fitted without its fold
// (nullopt where that fit was refused), and the median |log predicted - log actual| over the rows
// that reached the HF threshold and have a prediction (NaN when none).
struct LotoAccuracy {
  std::vector<std::optional<double>> predicted;  // per evidence row
  double median_abs_log_error = 0.0;
  int predicted_rows = 0;  // rows with a prediction
  int refused_folds = 0;   // folds whose fit was refused
};
LotoAccuracy loto_accuracy(const std::vector<CostEvidence>& evidence,
                           const oomdp::Domain& lf_domain);

// cost_model.json: {"model": "log_linear", "goals": {GOAL: a}, "slopes": {FEATURE: b},
// "evidence": {"rows", "reached", "tasks", "rms_log_error"}}.
Json cost_model_json(const CostModel& m);
// Throws lfgen::Error naming the problem.
CostModel cost_model_from_json(const Json& j);
// Reads cost_model.json; throws lfgen::Error naming the file.
CostModel load_cost_model(const std::string& path);

}  // namespace lfgen::curriculum
