#include "experiment/agreement.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "base/error.h"
#include "base/random.h"

namespace lfgen::experiment {

std::vector<double> ranks(const std::vector<Measured>& values) {
  const std::size_t n = values.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  // Censored after every measured value; among measured ones, by value.
  auto less = [&](std::size_t i, std::size_t j) {
    if (!values[i] || !values[j]) return values[i].has_value() && !values[j].has_value();
    return *values[i] < *values[j];
  };
  std::stable_sort(order.begin(), order.end(), less);
  std::vector<double> r(n);
  for (std::size_t k = 0; k < n;) {
    std::size_t e = k + 1;
    while (e < n && !less(order[k], order[e]) && !less(order[e], order[k])) ++e;
    const double average = 0.5 * static_cast<double>(k + 1 + e);  // ranks k+1 .. e
    for (std::size_t m = k; m < e; ++m) r[order[m]] = average;
    k = e;
  }
  return r;
}

namespace {

double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  const auto n = static_cast<double>(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx == 0.0 || syy == 0.0) return std::nan("");
  return sxy / std::sqrt(sxx * syy);
}

}  // namespace

double spearman(const std::vector<Measured>& a, const std::vector<Measured>& b) {
  LFGEN_CHECK(a.size() == b.size());
  if (a.size() < 2) return std::nan("");
  return pearson(ranks(a), ranks(b));
}

Correlation spearman_with_interval(const std::vector<Measured>& a, const std::vector<Measured>& b,
                                   std::uint64_t seed, int resamples) {
  LFGEN_CHECK(a.size() == b.size() && resamples > 0);
  Correlation c;
  c.n = static_cast<int>(a.size());
  c.rho = spearman(a, b);
  c.ci_low = c.ci_high = std::nan("");
  if (a.size() < 2) return c;
  Rng rng(seed);
  std::vector<double> samples;
  samples.reserve(static_cast<std::size_t>(resamples));
  std::vector<Measured> ra(a.size()), rb(b.size());
  for (int s = 0; s < resamples; ++s) {
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::size_t k = rng.below(a.size());
      ra[i] = a[k];
      rb[i] = b[k];
    }
    const double rho = spearman(ra, rb);
    if (!std::isnan(rho)) samples.push_back(rho);
  }
  // As mean_ratio (metrics.h): resamples without a value cannot be left out without shifting
  // the interval, so more than 2.5% of them leave it undefined.
  if (static_cast<double>(resamples) - static_cast<double>(samples.size()) > 0.025 * resamples) {
    return c;
  }
  std::sort(samples.begin(), samples.end());
  c.ci_low = samples[static_cast<std::size_t>(0.025 * static_cast<double>(samples.size() - 1))];
  c.ci_high = samples[static_cast<std::size_t>(0.975 * static_cast<double>(samples.size() - 1))];
  return c;
}

}  // namespace lfgen::experiment
