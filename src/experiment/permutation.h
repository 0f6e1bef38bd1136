// The two-sided permutation test of a difference in mean between two conditions' runs (the
// exchangeability test of Fisher and Pitman): under the null hypothesis that the condition does
// not matter, every split of the pooled runs into groups of the two sizes is as likely as the
// observed one, and p is the fraction of splits whose |mean(a) - mean(b)| is at least the
// observed one. Exact (every split enumerated) up to kExactSplits splits; beyond, that many
// splits drawn at random from a fixed seed, p = (hits + 1) / (draws + 1) (Phipson and Smyth,
// 2010: never 0). With a fixed total, |mean(a) - mean(b)| orders the splits as the ratio of means
// does, so this p and experiment/metrics.h's ratio of means test the same thing.
#pragma once

#include <cstdint>
#include <vector>

namespace lfgen::experiment {

inline constexpr double kExactSplits = 1e6;

struct PermutationTest {
  double p = 1.0;      // two-sided p; NaN when a group is empty
  double min_p = 1.0;  // the smallest p these group sizes allow (2 / C(n, k) for equal groups)
  double splits = 0;   // splits of the pooled runs into the two group sizes, C(n, k)
  bool exact = true;   // every split enumerated (else kExactSplits sampled)
};

PermutationTest permutation_test(const std::vector<double>& a, const std::vector<double>& b,
                                 std::uint64_t seed = 12345);

}  // namespace lfgen::experiment
