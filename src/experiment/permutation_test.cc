#include "experiment/permutation.h"

#include <cmath>

#include <gtest/gtest.h>

namespace lfgen::experiment {
namespace {

TEST(PermutationTest, SeparatedGroupsOfThreeGiveTheSmallestPTheyAllow) {
  // Of the 20 splits of six runs into three and three, only the observed one and its mirror are
  // as far apart.
  const PermutationTest t = permutation_test({1, 2, 3}, {4, 5, 6});
  EXPECT_TRUE(t.exact);
  EXPECT_DOUBLE_EQ(t.splits, 20);
  EXPECT_DOUBLE_EQ(t.p, 0.1);
  EXPECT_DOUBLE_EQ(t.min_p, 0.1);
  EXPECT_DOUBLE_EQ(permutation_test({4, 5, 6}, {1, 2, 3}).p, 0.1);
}

TEST(PermutationTest, CountsEverySplitAtLeastAsExtreme) {
  // a = {10} against {1, 2, 3}: gaps 8 (observed), 4, 2.67, 1.33: one split of four.
  const PermutationTest t = permutation_test({10}, {1, 2, 3});
  EXPECT_DOUBLE_EQ(t.splits, 4);
  EXPECT_DOUBLE_EQ(t.p, 0.25);
  EXPECT_DOUBLE_EQ(t.min_p, 0.25);
  // a = {2} against {1, 3, 10}: the observed gap 2.67 is reached or passed by 10 and 1 too.
  EXPECT_DOUBLE_EQ(permutation_test({2}, {1, 3, 10}).p, 0.75);
  // Equal groups: every split is as extreme.
  EXPECT_DOUBLE_EQ(permutation_test({5, 5}, {5, 5}).p, 1.0);
  // Interleaved groups: {1, 4} against {2, 3} has gap 0, so every split counts.
  EXPECT_DOUBLE_EQ(permutation_test({1, 4}, {2, 3}).p, 1.0);
}

TEST(PermutationTest, TenAgainstTenIsExact) {
  std::vector<double> a, b;
  for (int i = 0; i < 10; ++i) {
    a.push_back(100 + i);
    b.push_back(200 + i);
  }
  const PermutationTest t = permutation_test(a, b);
  EXPECT_TRUE(t.exact);
  EXPECT_DOUBLE_EQ(t.splits, 184756);
  EXPECT_DOUBLE_EQ(t.p, 2.0 / 184756);
  EXPECT_DOUBLE_EQ(t.p, t.min_p);
}

TEST(PermutationTest, PastAMillionSplitsItSamplesFromAFixedSeed) {
  std::vector<double> a, b, same(13, 7.0);
  for (int i = 0; i < 13; ++i) {
    a.push_back(100 + i);
    b.push_back(200 + i);
  }
  const PermutationTest t = permutation_test(a, b);
  EXPECT_FALSE(t.exact);
  EXPECT_DOUBLE_EQ(t.splits, 10400600);
  // Two of 10.4M splits are as extreme: a million draws hit them about 0.19 times.
  EXPECT_LT(t.p, 5e-6);
  EXPECT_GT(t.p, 0.0);
  EXPECT_EQ(t.p, permutation_test(a, b).p);
  EXPECT_DOUBLE_EQ(permutation_test(same, same).p, 1.0);
}

TEST(PermutationTest, AnEmptyGroupHasNoP) {
  EXPECT_TRUE(std::isnan(permutation_test({}, {1, 2}).p));
  EXPECT_TRUE(std::isnan(permutation_test({1}, {}).p));
}

}  // namespace
}  // namespace lfgen::experiment
