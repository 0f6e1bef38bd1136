// Transfer metrics (Taylor & Stone 2009; the paper's Fig. 3) on the HF target task, per run and
// aggregated over seeds. Each metric has one definition, here, and the reports read it from here.
//
// A run gives two series on the target task:
//   - its training episodes in the order the stop criterion saw them (curve.csv, rl/train.h);
//     time-to-threshold replays them through the trainer's own CriterionTracker
//     (rl/criterion.h), so it is the trainer's steps_to_threshold, not a second opinion; with
//     an evaluation criterion (StopCriterion::source, rl/config.h) it is the step of the first
//     evaluation that passes StopCriterion::holds_for_evaluation, the trainer's test, so the
//     evaluation cadence is its resolution;
//   - evaluations of its policy at fixed step intervals on fixed seeds (eval.csv, rl/evaluate.h),
//     stochastic and greedy; jumpstart (at target step 0), asymptote, final success and area come
//     from them, so that a run that stops early or ends many short episodes is not favoured.
// The area and the jumpstart gain read the policy the stop criterion judges (measures_greedy):
// with an evaluation criterion on the greedy policy, the greedy evaluations, since an exploring
// off-policy agent's stochastic success says little of what it has learnt; otherwise the
// stochastic policy's, the one that trains.
// A curriculum run's target steps are offset by the HF steps it spent on its source tasks:
// "with offset" metrics count them, as the paper does.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/json.h"
#include "experiment/permutation.h"
#include "rl/config.h"

namespace lfgen::experiment {

// One training episode of the target task, as the criterion saw it.
struct CurvePoint {
  long long step = 0;  // target steps when the criterion saw it (its release)
  bool success = false;
  double episode_return = 0.0;
  int length = 0;  // the episode's steps
};

// One evaluation of the target task's policy.
struct EvalPoint {
  long long step = 0;  // target steps when it was evaluated
  double success = 0.0, greedy_success = 0.0;
  double episode_return = 0.0, greedy_return = 0.0;
  double success_of(bool greedy) const { return greedy ? greedy_success : success; }
};

struct MetricsConfig {
  rl::StopCriterion stop;  // the HF training's stop criterion: defines time-to-threshold
  int edge_evals = 3;      // evaluations averaged for the asymptote (the last ones)
};

// Whether a run under this criterion is measured by its greedy evaluations (area, jumpstart gain):
// an evaluation criterion on the greedy policy. Otherwise by the stochastic policy's.
bool measures_greedy(const rl::StopCriterion& stop);

struct RunMetrics {
  long long offset = 0;  // HF steps on source tasks
  bool greedy = false;   // measures_greedy of its criterion: which evaluations area reads
  long long budget = 0;  // steps the target was trained for
  // Target steps until the stop criterion first held; when it never did the run is censored and
  // this is the budget.
  long long time_to_threshold = 0;
  bool censored = false;
  long long time_to_threshold_with_offset() const { return offset + time_to_threshold; }
  // Evaluation at target step 0: the policy the curriculum hands to the target.
  double jumpstart_success = 0.0, jumpstart_greedy = 0.0, jumpstart_return = 0.0;
  // The jumpstart of the measured policy (`greedy`).
  double measured_jumpstart() const { return greedy ? jumpstart_greedy : jumpstart_success; }
  // Mean of the last edge_evals evaluations, and the last one.
  double asymptote_success = 0.0, asymptote_greedy = 0.0;
  double final_success = 0.0, final_greedy = 0.0;
  // Mean evaluated success (greedy when `greedy`) over [0, horizon] HF steps, offset included (0
  // before the offset, linear between evaluations, the last one held after it); set by
  // summarize() to a common horizon.
  double area = 0.0;
  std::vector<EvalPoint> evals;
};

RunMetrics run_metrics(const std::vector<CurvePoint>& curve, const std::vector<EvalPoint>& evals,
                       long long offset, long long budget, const MetricsConfig& config);
// The last evaluated step (offset included) of any run.
long long curve_horizon(const std::vector<std::vector<RunMetrics>>& runs);
// A run's evaluated success (or greedy success) at HF step x, offset included (see area).
double eval_curve_at(const RunMetrics& run, long long x, bool greedy);
// Mean evaluated success over [0, horizon] HF steps, offset included, of the run's measured
// policy (RunMetrics::greedy).
double success_area(const RunMetrics& run, long long horizon);

struct Stat {
  double mean = 0.0;
  double stddev = 0.0;  // sample standard deviation (n - 1)
  double ci_low = 0.0;  // 95% confidence interval of the mean (Student's t)
  double ci_high = 0.0;
  int n = 0;
};
Stat describe(const std::vector<double>& values);

// A ratio of two means with a 95% bootstrap interval (seeds resampled, fixed seed). Undefined
// (NaN: null in summary.json, "undefined" in summary.md) where the denominator's mean is 0; the
// interval is undefined too when more than 2.5% of the resamples have a zero denominator (their
// ratio has no value, and leaving them out would shift the interval).
struct Ratio {
  double value = 0.0;
  double ci_low = 0.0;
  double ci_high = 0.0;
};
Ratio mean_ratio(const std::vector<double>& num, const std::vector<double>& den,
                 std::uint64_t seed = 12345, int resamples = 2000);

// Metrics of one condition over its seeds.
struct ConditionSummary {
  std::string name;
  int runs = 0;
  int censored = 0;        // runs that never reached the threshold (counted at their budget)
  Stat time_to_threshold;  // target steps only
  Stat time_to_threshold_with_offset;   // + HF source steps
  std::vector<double> ttt_with_offset;  // each run's, in seed order (for ratios between conditions)
  Stat offset;
  Stat jumpstart_success, jumpstart_greedy, jumpstart_return;
  Stat asymptote_success, asymptote_greedy;
  Stat final_success, final_greedy;
  Stat area;
  // Against the scratch condition (absent for scratch itself or when there is none):
  std::optional<Ratio> ttt_ratio;   // time_to_threshold_with_offset / scratch's
  std::optional<Ratio> area_ratio;  // area / scratch's area
  // Jumpstart of the measured policy (greedy where the runs are measured greedy) - scratch's.
  double jumpstart_gain = 0.0;
};

// Summaries of every condition; `scratch` names the baseline condition for ratios. Areas are
// computed up to the last evaluation of any run (offset included).
std::vector<ConditionSummary> summarize(const std::vector<std::string>& names,
                                        std::vector<std::vector<RunMetrics>>& runs,
                                        const std::string& scratch);

// The claims about a chosen curriculum, each a ratio of mean time-to-threshold (source steps
// included, censored runs at their budget) with its 95% bootstrap interval (mean_ratio) and the
// two-sided permutation p of the difference in mean (experiment/permutation.h):
//   searched_vs_scratch  lf_curriculum / scratch        (the curriculum found in LF helps)
//   noisy_vs_scratch     lf_curriculum_noisy / scratch  (it helps through a noisy mapping)
//   searched_vs_random   lf_curriculum / random         (the search beats random curricula)
// and, for each of lf_priced (priced_), lf_raced (raced_) and teacher_lf (teacher_), the same
// against scratch, random and lf_curriculum (X_vs_scratch, X_vs_random, X_vs_searched), and
//   teacher_vs_uniform   teacher_lf / teacher_uniform  (LF's ranking helps the teacher)
//   uniform_vs_scratch   teacher_uniform / scratch     (LF's tasks, drawn without its ranking)
// A claim is "supported" when the interval lies below 1 and p < kClaimAlpha, "contradicted"
// when it lies above 1 and p < kClaimAlpha, "not resolved" otherwise (so at run counts whose
// smallest possible p is kClaimAlpha or more, 3 against 3 say, no claim is ever decided), and
// "undefined" without an interval. A claim whose two conditions are not both in the experiment
// is left out. With censored runs in the denominator a ratio is an upper bound (their true time
// is beyond the budget); in the numerator a lower one.
inline constexpr double kClaimAlpha = 0.05;
struct Claim {
  std::string name, numerator, denominator;
  Ratio ratio;
  PermutationTest permutation;
  int runs_numerator = 0, runs_denominator = 0;
  std::string verdict;
};
std::vector<Claim> claims(const std::vector<ConditionSummary>& s);

// summary.json's metrics: "conditions" (each condition's metrics) and "claims".
Json summary_json(const std::vector<ConditionSummary>& s, const MetricsConfig& config);
// A Markdown table: condition, time-to-threshold (with offset) and its CI, ratio to scratch,
// source steps, jumpstart, final success (stochastic and greedy), area ratio, censored runs;
// then the claims, a line each.
std::string summary_markdown(const std::vector<ConditionSummary>& s, const MetricsConfig& config);

}  // namespace lfgen::experiment
