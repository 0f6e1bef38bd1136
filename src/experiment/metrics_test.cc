#include "experiment/metrics.h"

#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace lfgen::experiment {
namespace {

// Episodes of 100 steps each; success from episode `learn_at` on.
std::vector<CurvePoint> curve(int episodes, int learn_at) {
  std::vector<CurvePoint> c;
  for (int i = 0; i < episodes; ++i)
    c.push_back({100LL * (i + 1), i >= learn_at, i >= learn_at ? 900.0 : -100.0});
  return c;
}

MetricsConfig cfg() {
  MetricsConfig c;
  c.threshold = 0.85;
  c.window = 10;
  c.windows = {10};
  c.min_episodes = 10;
  c.edge_episodes = 5;
  return c;
}

TEST(MetricsTest, TimeToThresholdIsWhereTheRollingRateFirstReachesIt) {
  // Learns at episode 20: the rolling rate over 10 reaches 0.9 >= 0.85 after episode 29 (9 of 10).
  const auto m = run_metrics(curve(60, 20), 0, 10000, cfg());
  EXPECT_FALSE(m.censored);
  EXPECT_EQ(m.time_to_threshold, 2900);
  EXPECT_EQ(run_metrics(curve(60, 20), 500, 10000, cfg()).time_to_threshold_with_offset(), 3400);
  EXPECT_DOUBLE_EQ(m.jumpstart_success, 0.0);
  EXPECT_DOUBLE_EQ(m.jumpstart_return, -100.0);
  EXPECT_DOUBLE_EQ(m.asymptote_success, 1.0);
  EXPECT_DOUBLE_EQ(m.final_success_rate, 1.0);
}

TEST(MetricsTest, JumpstartCountsTheFirstEpisodeOfEveryEnv) {
  // 4 envs: two succeed fast (10 batch steps), two fail at the limit (50 batch steps); the fast
  // ones go on succeeding. The first 4 episodes to end hold 2 successes per env before the
  // failures show up, but the first wave is 2 of 4.
  std::vector<CurvePoint> c = {{40, true, 900, 10},   {40, true, 900, 10},  {80, true, 900, 10},
                               {80, true, 900, 10},   {120, true, 900, 10}, {120, true, 900, 10},
                               {200, false, -50, 50}, {200, false, -50, 50}};
  auto k = cfg();
  k.edge_episodes = 4;
  EXPECT_DOUBLE_EQ(run_metrics(c, 0, 1000, k).jumpstart_success, 1.0);  // the first 4 to end
  k.num_envs = 4;
  EXPECT_DOUBLE_EQ(run_metrics(c, 0, 1000, k).jumpstart_success, 0.5);  // each env's first
}

TEST(MetricsTest, TimeToThresholdTakesEpisodesInStartOrder) {
  // 2 envs. Env A succeeds in 10-step episodes; env B's first episode fails at the 100-step
  // limit. In end order the first 10 episodes are all A's successes; in start order B's failure
  // comes second and is released only at step 200, when it ends.
  std::vector<CurvePoint> c;
  for (int i = 1; i <= 15; ++i) c.push_back({20LL * i, true, 900, 10});
  c.insert(c.begin() + 10, {200, false, -100, 100});
  auto k = cfg();
  k.windows = {10};
  k.min_episodes = 10;
  EXPECT_EQ(run_metrics(c, 0, 1000, k).time_to_threshold, 200);  // end order: the 10th at 200
  k.num_envs = 2;
  // Start order: A1 (start 0), B1 (start 0), A2, ..., A9 -> 9 of 10 = 0.9 > 0.85, released when
  // B1 ended at 200 and A9 at 180: 200. One more window of 10 with B1 in it still holds 0.9.
  EXPECT_EQ(run_metrics(c, 0, 1000, k).time_to_threshold, 200);
  k.threshold = 0.9;  // strictly above: needs 10 of 10, i.e. B1 out of the window (A2..A11)
  EXPECT_EQ(run_metrics(c, 0, 1000, k).time_to_threshold, 220);
}

TEST(MetricsTest, NoThresholdBeforeMinEpisodes) {
  auto c = cfg();
  c.min_episodes = 30;
  EXPECT_EQ(run_metrics(curve(60, 0), 0, 10000, c).time_to_threshold, 3000);
}

TEST(MetricsTest, NeverReachingIsCensoredAtTheBudget) {
  const auto m = run_metrics(curve(50, 1000), 200, 5000, cfg());
  EXPECT_TRUE(m.censored);
  EXPECT_EQ(m.time_to_threshold, 5000);
  EXPECT_EQ(m.time_to_threshold_with_offset(), 5200);
}

TEST(MetricsTest, AreaCountsZeroBeforeTheOffset) {
  auto m = run_metrics(curve(10, 0), 0, 1000, cfg());     // always succeeds, 100..1000
  EXPECT_NEAR(success_area(m, 1000, cfg()), 0.9, 1e-12);  // rate 1 from step 100 on
  auto shifted = run_metrics(curve(10, 0), 1000, 1000, cfg());
  EXPECT_NEAR(success_area(shifted, 2000, cfg()), 0.45, 1e-12);  // 1 from step 1100 to 2000
}

TEST(MetricsTest, DescribeGivesMeanStdAndStudentInterval) {
  const Stat s = describe({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.stddev, 1.2909944, 1e-6);
  EXPECT_NEAR(s.ci_high - s.mean, 3.182 * 1.2909944 / 2.0, 1e-6);
  EXPECT_EQ(describe({5}).stddev, 0.0);
}

TEST(MetricsTest, RatioHasABootstrapInterval) {
  const Ratio r = mean_ratio({50, 60, 70}, {100, 100, 100});
  EXPECT_DOUBLE_EQ(r.value, 0.6);
  EXPECT_LE(r.ci_low, 0.6);
  EXPECT_GE(r.ci_high, 0.6);
  EXPECT_GE(r.ci_low, 0.5);
  EXPECT_LE(r.ci_high, 0.7);
  const Ratio again = mean_ratio({50, 60, 70}, {100, 100, 100});
  EXPECT_EQ(r.ci_low, again.ci_low);  // seeded
}

TEST(MetricsTest, SummarizeComparesWithScratch) {
  std::vector<std::vector<RunMetrics>> runs = {
      {run_metrics(curve(100, 50), 0, 10000, cfg()), run_metrics(curve(100, 60), 0, 10000, cfg())},
      {run_metrics(curve(100, 10), 1000, 10000, cfg()),
       run_metrics(curve(100, 1000), 1000, 10000, cfg())}};
  const auto s = summarize({"scratch", "lf_curriculum"}, runs, "scratch", cfg());
  ASSERT_EQ(s.size(), 2U);
  EXPECT_FALSE(s[0].ttt_ratio);
  EXPECT_EQ(s[1].censored, 1);
  // scratch: 5900, 6900 -> 6400; curriculum: 1000 + 1900, 1000 + 10000 -> 6950.
  EXPECT_DOUBLE_EQ(s[0].time_to_threshold_with_offset.mean, 6400);
  EXPECT_DOUBLE_EQ(s[1].time_to_threshold_with_offset.mean, 6950);
  EXPECT_NEAR(s[1].ttt_ratio->value, 6950.0 / 6400.0, 1e-12);
  const std::string md = summary_markdown(s, cfg());
  EXPECT_NE(md.find("| lf_curriculum | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("1/2"), std::string::npos);
  const Json j = summary_json(s, cfg());
  EXPECT_EQ(j["conditions"]["lf_curriculum"]["censored"], 1);
}

}  // namespace
}  // namespace lfgen::experiment
