// Agreement between two measurements of the same tasks (issue 22: is the LF twin a good proxy
// for HF?): Spearman's rank correlation between, say, each task's LF and HF steps to threshold,
// with a bootstrap 95% interval. One definition, used by the fidelity report and its tests.
//
// Censoring: a task that never reached its threshold in a fidelity has no steps to threshold,
// only "more than the budget". Such tasks rank after every task that reached it, and tie among
// themselves (average rank), so that a censored task counts as the hardest without inventing
// how hard. Ties get the average of the ranks they span (the usual tie rule), and rho is the
// Pearson correlation of the ranks.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

namespace lfgen::experiment {

// One task's value in one fidelity: nullopt when censored (ranked last).
using Measured = std::optional<double>;

// Average ranks (1-based) of `values`, censored ones last.
std::vector<double> ranks(const std::vector<Measured>& values);

// Spearman's rho of paired values (a[i], b[i]); NaN when fewer than 2 pairs or when either
// side's ranks are all equal (no order to agree with).
double spearman(const std::vector<Measured>& a, const std::vector<Measured>& b);

struct Correlation {
  double rho = 0.0;
  double ci_low = 0.0;   // 95% bootstrap interval: pairs resampled with replacement, percentile
  double ci_high = 0.0;  // NaN when more than 2.5% of the resamples have no defined rho
  int n = 0;             // pairs
};
// rho with its interval; deterministic in `seed`.
Correlation spearman_with_interval(const std::vector<Measured>& a, const std::vector<Measured>& b,
                                   std::uint64_t seed = 12345, int resamples = 2000);

}  // namespace lfgen::experiment
