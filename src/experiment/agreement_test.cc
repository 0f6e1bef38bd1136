#include "experiment/agreement.h"

#include <cmath>

#include <gtest/gtest.h>

#include "base/random.h"

namespace lfgen::experiment {
namespace {

std::vector<Measured> m(std::initializer_list<double> v) {
  return {v.begin(), v.end()};
}

TEST(Agreement, RanksAverageTiesAndPutCensoredLast) {
  const std::vector<Measured> v = {30.0, std::nullopt, 10.0, 30.0, std::nullopt, 20.0};
  EXPECT_EQ(ranks(v), (std::vector<double>{3.5, 5.5, 1, 3.5, 5.5, 2}));
}

TEST(Agreement, SpearmanOfAKnownExample) {
  // Ranks of b: 1, 2, 3.5, 5, 3.5; of a: 1..5. rho = 8 / sqrt(10 * 9.5).
  EXPECT_NEAR(spearman(m({1, 2, 3, 4, 5}), m({5, 6, 7, 8, 7})), 8.0 / std::sqrt(95.0), 1e-12);
  // Any increasing map agrees perfectly, any decreasing one disagrees perfectly.
  EXPECT_DOUBLE_EQ(spearman(m({1, 2, 3, 4}), m({10, 100, 1000, 1e6})), 1.0);
  EXPECT_DOUBLE_EQ(spearman(m({1, 2, 3, 4}), m({4, 3, 2, 1})), -1.0);
  // A censored task is the hardest: last in both, it agrees.
  EXPECT_DOUBLE_EQ(spearman({1.0, 2.0, std::nullopt}, {5.0, 7.0, std::nullopt}), 1.0);
  EXPECT_DOUBLE_EQ(spearman({1.0, 2.0, std::nullopt}, {std::nullopt, 7.0, 5.0}), -1.0);
  // No order on one side: undefined.
  EXPECT_TRUE(std::isnan(spearman(m({1, 1, 1}), m({1, 2, 3}))));
  EXPECT_TRUE(std::isnan(spearman(m({1}), m({2}))));
}

TEST(Agreement, TheIntervalCoversTheCorrelationOfTheDrawingProcess) {
  // 60 tasks with y = x + noise of the same spread: Spearman's rho of a bivariate normal with
  // correlation r is (6 / pi) asin(r / 2); r = 1 / sqrt(2) gives 0.690.
  Rng rng(7);
  std::vector<Measured> x, y;
  for (int i = 0; i < 60; ++i) {
    const double a = rng.normal();
    x.push_back(a);
    y.push_back(a + rng.normal());
  }
  const Correlation c = spearman_with_interval(x, y);
  EXPECT_EQ(c.n, 60);
  EXPECT_LT(c.ci_low, c.rho);
  EXPECT_GT(c.ci_high, c.rho);
  const double expected = 6.0 / M_PI * std::asin(0.5 / std::sqrt(2.0));
  EXPECT_LT(c.ci_low, expected);
  EXPECT_GT(c.ci_high, expected);
  EXPECT_GT(c.ci_low, 0.3);  // and it excludes no agreement
  // Deterministic in its seed.
  const Correlation again = spearman_with_interval(x, y);
  EXPECT_EQ(again.ci_low, c.ci_low);
  EXPECT_EQ(again.ci_high, c.ci_high);
  // Two tasks resample to ties too often: no interval.
  EXPECT_TRUE(std::isnan(spearman_with_interval(m({1, 2}), m({1, 2})).ci_low));
}

}  // namespace
}  // namespace lfgen::experiment
