#include "experiment/permutation.h"

#include <cmath>
#include <limits>
#include <numeric>

#include "base/random.h"

namespace lfgen::experiment {
namespace {

double binomial(int n, int k) {
  double c = 1.0;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return std::round(c);
}

}  // namespace

PermutationTest permutation_test(const std::vector<double>& a, const std::vector<double>& b,
                                 std::uint64_t seed) {
  PermutationTest t;
  if (a.empty() || b.empty()) {
    t.p = t.min_p = std::numeric_limits<double>::quiet_NaN();
    return t;
  }
  std::vector<double> pooled(a);
  pooled.insert(pooled.end(), b.begin(), b.end());
  const int n = static_cast<int>(pooled.size());
  const int k = static_cast<int>(a.size());
  const double total = std::accumulate(pooled.begin(), pooled.end(), 0.0);
  // |mean(a) - mean(b)| of a split with sum(a) = s; the observed one less a relative tolerance,
  // so that splits equal to it up to rounding count as at least as extreme.
  auto gap = [&](double s) { return std::abs(s / k - (total - s) / (n - k)); };
  const double observed = gap(std::accumulate(a.begin(), a.end(), 0.0));
  const double bar = observed - 1e-9 * std::max(1.0, observed);
  t.splits = binomial(n, k);
  t.min_p = (k == n - k ? 2.0 : 1.0) / t.splits;
  if (t.splits <= kExactSplits) {
    // Every k-subset of the n runs, in lexicographic order of indices.
    std::vector<int> idx(k);
    std::iota(idx.begin(), idx.end(), 0);
    double hits = 0;
    for (;;) {
      double s = 0;
      for (int i : idx) s += pooled[i];
      if (gap(s) >= bar) ++hits;
      int i = k - 1;
      while (i >= 0 && idx[i] == n - k + i) --i;
      if (i < 0) break;
      ++idx[i];
      for (int j = i + 1; j < k; ++j) idx[j] = idx[j - 1] + 1;
    }
    t.p = hits / t.splits;
    return t;
  }
  // Random splits: a partial Fisher-Yates shuffle draws the k runs of group a.
  t.exact = false;
  Rng rng(seed);
  std::vector<double> v = pooled;
  const auto draws = static_cast<long long>(kExactSplits);
  long long hits = 0;
  for (long long d = 0; d < draws; ++d) {
    double s = 0;
    for (int i = 0; i < k; ++i) {
      const auto j = i + static_cast<int>(rng.below(static_cast<std::uint64_t>(n - i)));
      std::swap(v[i], v[j]);
      s += v[i];
    }
    if (gap(s) >= bar) ++hits;
  }
  t.p = static_cast<double>(hits + 1) / static_cast<double>(draws + 1);
  return t;
}

}  // namespace lfgen::experiment
