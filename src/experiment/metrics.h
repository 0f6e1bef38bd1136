// Transfer metrics (Taylor & Stone 2009; the paper's Fig. 3) on the HF target task's learning
// curve, per run and aggregated over seeds.
//
// A curve is the target task's episodes in order, each with the target steps when it ended, its
// success and return. A curriculum run's curve is offset by the HF steps it spent on its source
// tasks: "with offset" metrics count them, as the paper does.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/json.h"

namespace lfgen::experiment {

struct CurvePoint {
  long long step = 0;  // steps on the target task when the episode ended
  bool success = false;
  double episode_return = 0.0;
  int length = 0;  // the episode's steps
};

// Time to threshold uses the training's stop criterion (rl::StopCriterion): at least
// min_episodes episodes, and over each of `windows` last episodes a success rate strictly above
// `threshold`; episodes are taken in the order they started (when num_envs > 0), each once all
// earlier-started ones have ended, so that a batch's quick successes do not count early.
struct MetricsConfig {
  double threshold = 0.85;              // success rate that counts as learnt
  int window = 40;                      // episodes in the rolling success rate (curves, areas)
  std::vector<int> windows = {10, 40};  // the criterion's windows
  int min_episodes = 30;                // no threshold before this many episodes
  int edge_episodes = 20;  // episodes averaged for jumpstart (first) and asymptote (last)
  // Envs the agent stepped in parallel. When > 0, jumpstart averages the first episode of every
  // env instead of the first edge_episodes to end (which would favour short, successful ones).
  int num_envs = 0;
};

struct RunMetrics {
  long long offset = 0;  // HF steps on source tasks
  long long budget = 0;  // steps the target was trained for
  // Target steps until the criterion first held (see MetricsConfig); when it never did the run
  // is censored and this is the budget.
  long long time_to_threshold = 0;
  bool censored = false;
  long long time_to_threshold_with_offset() const { return offset + time_to_threshold; }
  double jumpstart_success = 0.0;  // mean success of the first episodes (see num_envs)
  double jumpstart_return = 0.0;
  double asymptote_success = 0.0;  // mean success of the last edge_episodes episodes
  double asymptote_return = 0.0;
  double final_success_rate = 0.0;  // rolling success rate at the end
  // Area under the rolling success-rate curve against steps, offset included, over [0, horizon]
  // (set by aggregate() to a common horizon; the curve is 0 before the offset).
  double area = 0.0;
  std::vector<CurvePoint> curve;
};

RunMetrics run_metrics(const std::vector<CurvePoint>& curve, long long offset, long long budget,
                       const MetricsConfig& config);
// The last step (offset included) of any run's curve.
long long curve_horizon(const std::vector<std::vector<RunMetrics>>& runs);
// Area under the rolling success rate over [0, horizon] steps, offset included.
double success_area(const RunMetrics& run, long long horizon, const MetricsConfig& config);

struct Stat {
  double mean = 0.0;
  double stddev = 0.0;  // sample standard deviation (n - 1)
  double ci_low = 0.0;  // 95% confidence interval of the mean (Student's t)
  double ci_high = 0.0;
  int n = 0;
};
Stat describe(const std::vector<double>& values);

// A ratio of two means with a 95% bootstrap interval (seeds resampled, fixed seed).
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
  Stat time_to_threshold_with_offset;  // + HF source steps
  Stat offset;
  Stat jumpstart_success, jumpstart_return;
  Stat asymptote_success, final_success_rate;
  Stat area;
  // Against the scratch condition (absent for scratch itself or when there is none):
  std::optional<Ratio> ttt_ratio;   // time_to_threshold_with_offset / scratch's
  std::optional<Ratio> area_ratio;  // area / scratch's area
  double jumpstart_gain = 0.0;      // jumpstart_success - scratch's
};

// Summaries of every condition; `scratch` names the baseline condition for ratios. Areas are
// computed up to the last episode of any run (offset included); a run that stopped earlier
// holds its last rolling success rate from there on.
std::vector<ConditionSummary> summarize(const std::vector<std::string>& names,
                                        std::vector<std::vector<RunMetrics>>& runs,
                                        const std::string& scratch, const MetricsConfig& config);

Json summary_json(const std::vector<ConditionSummary>& s, const MetricsConfig& config);
// A Markdown table: condition, time-to-threshold (with offset) and its CI, ratio to scratch,
// jumpstart, final success, censored runs.
std::string summary_markdown(const std::vector<ConditionSummary>& s, const MetricsConfig& config);

}  // namespace lfgen::experiment
