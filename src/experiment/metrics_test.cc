#include "experiment/metrics.h"

#include <cmath>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "rl/criterion.h"

namespace lfgen::experiment {
namespace {

// Episodes released every 100 steps; success from episode `learn_at` on.
std::vector<CurvePoint> curve(int episodes, int learn_at) {
  std::vector<CurvePoint> c;
  for (int i = 0; i < episodes; ++i)
    c.push_back({100LL * (i + 1), i >= learn_at, i >= learn_at ? 900.0 : -100.0, 100});
  return c;
}

// Evaluations every `every` steps up to `end`: success 0 until `learn_at`, then 1 (greedy: half).
std::vector<EvalPoint> evals(long long every, long long end, long long learn_at) {
  std::vector<EvalPoint> e;
  for (long long s = 0; s <= end; s += every) {
    const double v = s >= learn_at ? 1.0 : 0.0;
    e.push_back({s, v, v / 2, v * 900, v * 450});
  }
  return e;
}

MetricsConfig cfg() {
  MetricsConfig c;
  c.stop.threshold = 0.85;
  c.stop.windows = {10};
  c.stop.min_episodes = 10;
  c.edge_evals = 2;
  return c;
}

TEST(MetricsTest, TimeToThresholdIsWhereTheCriterionFirstHolds) {
  // Learns at episode 20: over the last 10, 9 of 10 (0.9 > 0.85) after episode 29, at step 2900.
  const auto m = run_metrics(curve(60, 20), {}, 0, 10000, cfg());
  EXPECT_FALSE(m.censored);
  EXPECT_EQ(m.time_to_threshold, 2900);
  EXPECT_EQ(run_metrics(curve(60, 20), {}, 500, 10000, cfg()).time_to_threshold_with_offset(),
            3400);
}

TEST(MetricsTest, TimeToThresholdUsesTheStopCriterionAsTheTrainerDoes) {
  // The same episodes through rl::CriterionTracker give the same first step.
  const auto c = curve(80, 25);
  auto k = cfg();
  k.stop.windows = {10, 40};
  k.stop.min_episodes = 40;
  rl::CriterionTracker t(k.stop);
  long long expected = -1;
  for (const auto& p : c) {
    if (t.add(p.success, p.episode_return)) {
      expected = p.step;
      break;
    }
  }
  ASSERT_GT(expected, 0);
  EXPECT_EQ(run_metrics(c, {}, 0, 10000, k).time_to_threshold, expected);
  k.stop.threshold = 0.9;  // strictly above: the 40-window needs 37 of 40
  EXPECT_GT(run_metrics(c, {}, 0, 10000, k).time_to_threshold, expected);
}

TEST(MetricsTest, AnEvaluationCriterionReadsTheEvaluationsNotTheEpisodes) {
  // Evaluations every 1000 steps: success 1 from step 3000 on, greedy success half of it.
  auto k = cfg();
  k.stop.source = rl::CriterionSource::kEvaluation;
  k.stop.eval_every = 1000;
  k.stop.threshold = 0.4;
  const auto e = evals(1000, 10000, 3000);
  // The episodes alone would reach the threshold at 2900; the evaluations decide: greedy 0.5 >
  // 0.4 at the evaluation of step 3000.
  auto m = run_metrics(curve(60, 20), e, 200, 10000, k);
  EXPECT_FALSE(m.censored);
  EXPECT_EQ(m.time_to_threshold, 3000);
  EXPECT_EQ(m.time_to_threshold_with_offset(), 3200);
  // The same test as the trainer's, evaluation by evaluation.
  long long expected = -1;
  for (const auto& p : e) {
    if (k.stop.holds_for_evaluation(p.success, p.greedy_success)) {
      expected = p.step;
      break;
    }
  }
  EXPECT_EQ(m.time_to_threshold, expected);
  // Greedy success never exceeds 0.5: above 0.5 the greedy criterion is censored, the
  // stochastic one (success 1) is not.
  k.stop.threshold = 0.5;
  m = run_metrics(curve(60, 20), e, 0, 10000, k);
  EXPECT_TRUE(m.censored);
  EXPECT_EQ(m.time_to_threshold, 10000);
  k.stop.eval_policy = rl::EvalPolicy::kStochastic;
  EXPECT_EQ(run_metrics(curve(60, 20), e, 0, 10000, k).time_to_threshold, 3000);
  // A policy that passes at its first evaluation has learnt the task in 0 steps.
  EXPECT_EQ(run_metrics({}, evals(1000, 5000, 0), 0, 5000, k).time_to_threshold, 0);
}

TEST(MetricsTest, NoThresholdBeforeMinEpisodes) {
  auto c = cfg();
  c.stop.min_episodes = 30;
  EXPECT_EQ(run_metrics(curve(60, 0), {}, 0, 10000, c).time_to_threshold, 3000);
}

TEST(MetricsTest, NeverReachingIsCensoredAtTheBudget) {
  const auto m = run_metrics(curve(50, 1000), {}, 200, 5000, cfg());
  EXPECT_TRUE(m.censored);
  EXPECT_EQ(m.time_to_threshold, 5000);
  EXPECT_EQ(m.time_to_threshold_with_offset(), 5200);
}

TEST(MetricsTest, JumpstartAsymptoteAndFinalComeFromEvaluations) {
  const auto m = run_metrics(curve(60, 0), evals(100, 1000, 500), 0, 1000, cfg());
  EXPECT_DOUBLE_EQ(m.jumpstart_success, 0.0);  // the evaluation at step 0
  EXPECT_DOUBLE_EQ(m.final_success, 1.0);
  EXPECT_DOUBLE_EQ(m.final_greedy, 0.5);
  EXPECT_DOUBLE_EQ(m.asymptote_success, 1.0);  // the last 2
  auto e = evals(100, 1000, 500);
  e.back().success = 0.0;
  const auto dip = run_metrics(curve(60, 0), e, 0, 1000, cfg());
  EXPECT_DOUBLE_EQ(dip.final_success, 0.0);
  EXPECT_DOUBLE_EQ(dip.asymptote_success, 0.5);
  auto jump = evals(100, 1000, 0);
  EXPECT_DOUBLE_EQ(run_metrics({}, jump, 0, 1000, cfg()).jumpstart_success, 1.0);
  EXPECT_DOUBLE_EQ(run_metrics({}, jump, 0, 1000, cfg()).jumpstart_greedy, 0.5);
}

TEST(MetricsTest, AreaIsTheMeanEvaluatedSuccessWithZeroBeforeTheOffset) {
  // Success 1 from step 500 on, linear from 400 (0) to 500 (1): area over [0, 1000] =
  // (0.5 * 100 + 500) / 1000.
  auto m = run_metrics({}, evals(100, 1000, 500), 0, 1000, cfg());
  EXPECT_NEAR(success_area(m, 1000), 0.55, 1e-12);
  EXPECT_NEAR(eval_curve_at(m, 450, false), 0.5, 1e-12);
  EXPECT_NEAR(eval_curve_at(m, 450, true), 0.25, 1e-12);
  // Offset by 1000 and always 1: 0 before step 1000, 1 after, over [0, 2000] = 0.5; held at its
  // last value past the last evaluation.
  auto shifted = run_metrics({}, evals(100, 1000, 0), 1000, 1000, cfg());
  EXPECT_NEAR(success_area(shifted, 2000), 0.5, 1e-12);
  EXPECT_NEAR(success_area(shifted, 3000), 2.0 / 3.0, 1e-12);
  EXPECT_EQ(eval_curve_at(shifted, 999, false), 0.0);
}

// With an evaluation criterion on the greedy policy (the off-policy agents'), the area and the
// jumpstart gain read the greedy evaluations, the ones the criterion judges; with an episode
// criterion, or one on the stochastic policy, the stochastic ones.
TEST(MetricsTest, AreaAndJumpstartGainReadThePolicyTheCriterionJudges) {
  auto greedy = cfg();
  greedy.stop.source = rl::CriterionSource::kEvaluation;
  greedy.stop.eval_every = 100;
  EXPECT_TRUE(measures_greedy(greedy.stop));
  EXPECT_FALSE(measures_greedy(cfg().stop));
  auto stochastic = greedy;
  stochastic.stop.eval_policy = rl::EvalPolicy::kStochastic;
  EXPECT_FALSE(measures_greedy(stochastic.stop));

  // Success 1 (greedy 0.5) from step 500: the stochastic area is 0.55 (above), the greedy half.
  EXPECT_NEAR(success_area(run_metrics({}, evals(100, 1000, 500), 0, 1000, greedy), 1000), 0.275,
              1e-12);
  EXPECT_NEAR(success_area(run_metrics({}, evals(100, 1000, 500), 0, 1000, stochastic), 1000), 0.55,
              1e-12);

  // A curriculum that hands over a policy with success 1 (greedy 0.5) against scratch's 0.
  auto summary = [](const MetricsConfig& k) {
    std::vector<std::vector<RunMetrics>> runs = {
        {run_metrics({}, evals(100, 1000, 2000), 0, 1000, k)},
        {run_metrics({}, evals(100, 1000, 0), 0, 1000, k)}};
    auto s = summarize({"scratch", "lf_curriculum"}, runs, "scratch");
    return std::pair{s, runs[1][0].area};
  };
  const auto [g, g_area] = summary(greedy);
  EXPECT_DOUBLE_EQ(g[1].jumpstart_gain, 0.5);
  EXPECT_DOUBLE_EQ(g[1].area.mean, 0.5);
  EXPECT_DOUBLE_EQ(g_area, 0.5);
  const std::string md = summary_markdown(g, greedy);
  EXPECT_NE(md.find("jumpstart and area of the greedy policy"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0 | 0.50 | 1.00 (0.50) |"), std::string::npos) << md;
  const auto [st, st_area] = summary(stochastic);
  EXPECT_DOUBLE_EQ(st[1].jumpstart_gain, 1.0);
  EXPECT_DOUBLE_EQ(st_area, 1.0);
  EXPECT_NE(summary_markdown(st, stochastic).find("stochastic policy; greedy in summary.json"),
            std::string::npos);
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

TEST(MetricsTest, ARatioToAZeroMeanIsUndefined) {
  // Scratch never succeeded: no ratio of areas exists.
  const Ratio none = mean_ratio({0.1, 0.0, 0.2}, {0.0, 0.0, 0.0});
  EXPECT_TRUE(std::isnan(none.value));
  EXPECT_TRUE(std::isnan(none.ci_low) && std::isnan(none.ci_high));
  // One of three scratch runs succeeded once: the ratio of means exists, but a third of the
  // seeds' resamples (2/3)^3 have a zero denominator, so the interval does not.
  const Ratio rare = mean_ratio({0.0, 0.0, 0.0}, {0.0, 0.0025, 0.0});
  EXPECT_DOUBLE_EQ(rare.value, 0.0);
  EXPECT_TRUE(std::isnan(rare.ci_low) && std::isnan(rare.ci_high));
  // A zero denominator in fewer than 2.5% of the resamples leaves the interval defined.
  const Ratio most = mean_ratio({1, 1, 1, 1, 1, 1, 1, 1, 1, 1}, {0, 1, 1, 1, 1, 1, 1, 1, 1, 1});
  EXPECT_FALSE(std::isnan(most.ci_low));
}

// The claims are ratios between conditions, with the interval of mean_ratio, a permutation p and
// a verdict that reads both: at 6 runs against 6, the curriculum learning 5x sooner than scratch
// is supported, the noisy one learning later is contradicted, and one as fast as random is not
// resolved.
TEST(MetricsTest, ClaimsCompareTheSearchedCurriculumWithScratchAndRandom) {
  auto runs_learning_at = [](std::initializer_list<int> at) {
    std::vector<RunMetrics> rs;
    for (int a : at)
      rs.push_back(run_metrics(curve(200, a), evals(1000, 20000, 0), 0, 20000, cfg()));
    return rs;
  };
  const std::vector<std::string> names = {"scratch", "lf_curriculum", "lf_curriculum_noisy",
                                          "random"};
  std::vector<std::vector<RunMetrics>> runs = {
      runs_learning_at({50, 52, 54, 51, 53, 55}), runs_learning_at({10, 11, 12, 13, 10, 11}),
      runs_learning_at({90, 92, 94, 91, 93, 95}), runs_learning_at({12, 10, 11, 10, 13, 11})};
  const auto s = summarize(names, runs, "scratch");
  const auto cs = claims(s);
  ASSERT_EQ(cs.size(), 3U);
  EXPECT_EQ(cs[0].name, "searched_vs_scratch");
  EXPECT_EQ(cs[0].verdict, "supported");
  EXPECT_LT(cs[0].ratio.ci_high, 1.0);
  // Every curriculum run beats every scratch run: only that split and its mirror are as extreme.
  EXPECT_DOUBLE_EQ(cs[0].permutation.p, 2.0 / 924.0);
  EXPECT_DOUBLE_EQ(cs[0].permutation.min_p, 2.0 / 924.0);
  EXPECT_EQ(cs[0].runs_numerator, 6);
  // The table's ratio to scratch is the same number with the same interval.
  EXPECT_DOUBLE_EQ(cs[0].ratio.value, s[1].ttt_ratio->value);
  EXPECT_DOUBLE_EQ(cs[0].ratio.ci_low, s[1].ttt_ratio->ci_low);
  EXPECT_DOUBLE_EQ(cs[0].ratio.ci_high, s[1].ttt_ratio->ci_high);
  EXPECT_EQ(cs[1].name, "noisy_vs_scratch");
  EXPECT_EQ(cs[1].verdict, "contradicted");
  EXPECT_GT(cs[1].ratio.ci_low, 1.0);
  EXPECT_EQ(cs[2].name, "searched_vs_random");
  EXPECT_EQ(cs[2].numerator, "lf_curriculum");
  EXPECT_EQ(cs[2].denominator, "random");
  EXPECT_DOUBLE_EQ(cs[2].ratio.value, 1.0);
  EXPECT_LT(cs[2].ratio.ci_low, 1.0);
  EXPECT_GT(cs[2].ratio.ci_high, 1.0);
  EXPECT_EQ(cs[2].verdict, "not resolved");
  EXPECT_NEAR(cs[2].ratio.value,
              s[1].time_to_threshold_with_offset.mean / s[3].time_to_threshold_with_offset.mean,
              1e-12);

  const Json j = summary_json(s, cfg());
  ASSERT_EQ(j["claims"].size(), 3U);
  EXPECT_EQ(j["claims"][1]["claim"], "noisy_vs_scratch");
  EXPECT_EQ(j["claims"][1]["verdict"], "contradicted");
  EXPECT_EQ(j["claims"][2]["ratio_of"], Json::array({"lf_curriculum", "random"}));
  EXPECT_DOUBLE_EQ(j["claims"][0]["ttt_ratio"]["ci95"][1].get<double>(), cs[0].ratio.ci_high);
  const std::string md = summary_markdown(s, cfg());
  EXPECT_DOUBLE_EQ(j["claims"][0]["permutation_p"].get<double>(), 2.0 / 924.0);
  EXPECT_DOUBLE_EQ(j["claims"][2]["permutation_p"].get<double>(), 1.0);
  EXPECT_NE(md.find(fmt::format("- searched_vs_random: lf_curriculum / random = 1.00 [{:.2f}, "
                                "{:.2f}], p = 1 (smallest possible 0.0022, 6 vs 6 runs): not "
                                "resolved",
                                cs[2].ratio.ci_low, cs[2].ratio.ci_high)),
            std::string::npos)
      << md;

  // At 3 runs against 3 the smallest p is 0.1: an interval below 1 decides nothing.
  std::vector<std::vector<RunMetrics>> three = {runs_learning_at({50, 52, 54}),
                                                runs_learning_at({10, 11, 12})};
  const auto few = claims(summarize({"scratch", "lf_curriculum"}, three, "scratch"));
  ASSERT_EQ(few.size(), 1U);
  EXPECT_LT(few[0].ratio.ci_high, 1.0);
  EXPECT_DOUBLE_EQ(few[0].permutation.p, 0.1);
  EXPECT_EQ(few[0].verdict, "not resolved");

  // The new conditions' claims compare each with scratch, random and the LF search's curriculum.
  std::vector<std::vector<RunMetrics>> five = {runs[0], runs[1], runs[3], runs[1], runs[0]};
  const auto priced = claims(summarize(
      {"scratch", "lf_curriculum", "random", "lf_priced", "teacher_lf"}, five, "scratch"));
  std::vector<std::string> names_found;
  for (const auto& c : priced) names_found.push_back(c.name);
  EXPECT_EQ(names_found, (std::vector<std::string>{"searched_vs_scratch", "searched_vs_random",
                                                   "priced_vs_scratch", "priced_vs_random",
                                                   "priced_vs_searched", "teacher_vs_scratch",
                                                   "teacher_vs_random", "teacher_vs_searched"}));
  // With teacher_uniform too: teacher_lf against it, and it against scratch.
  std::vector<std::vector<RunMetrics>> six = {runs[0], runs[1], runs[3], runs[1], runs[0], runs[3]};
  const auto both = claims(summarize(
      {"scratch", "lf_curriculum", "random", "lf_priced", "teacher_lf", "teacher_uniform"}, six,
      "scratch"));
  ASSERT_EQ(both.size(), 10U);
  EXPECT_EQ(both[8].name, "teacher_vs_uniform");
  EXPECT_EQ(both[8].numerator, "teacher_lf");
  EXPECT_EQ(both[8].denominator, "teacher_uniform");
  EXPECT_EQ(both[9].name, "uniform_vs_scratch");
  EXPECT_EQ(both[9].numerator, "teacher_uniform");
  EXPECT_EQ(both[9].denominator, "scratch");

  // A claim whose conditions are not both there is left out.
  std::vector<std::vector<RunMetrics>> two = {runs[0], runs[1]};
  const auto only = claims(summarize({"scratch", "lf_curriculum"}, two, "scratch"));
  ASSERT_EQ(only.size(), 1U);
  EXPECT_EQ(only[0].name, "searched_vs_scratch");
}

TEST(MetricsTest, SummarizeComparesWithScratch) {
  std::vector<std::vector<RunMetrics>> runs = {
      {run_metrics(curve(100, 50), evals(1000, 10000, 6000), 0, 10000, cfg()),
       run_metrics(curve(100, 60), evals(1000, 10000, 7000), 0, 10000, cfg())},
      {run_metrics(curve(100, 10), evals(1000, 9000, 2000), 1000, 9000, cfg()),
       run_metrics(curve(100, 1000), evals(1000, 9000, 100000), 1000, 9000, cfg())}};
  const auto s = summarize({"scratch", "lf_curriculum"}, runs, "scratch");
  ASSERT_EQ(s.size(), 2U);
  EXPECT_FALSE(s[0].ttt_ratio);
  EXPECT_EQ(s[1].censored, 1);
  // scratch: 5900, 6900 -> 6400; curriculum: 1000 + 1900, 1000 + 9000 -> 6450.
  EXPECT_DOUBLE_EQ(s[0].time_to_threshold_with_offset.mean, 6400);
  EXPECT_DOUBLE_EQ(s[1].time_to_threshold_with_offset.mean, 6450);
  EXPECT_NEAR(s[1].ttt_ratio->value, 6450.0 / 6400.0, 1e-12);
  // Areas over the common horizon of 10000 steps.
  EXPECT_NEAR(runs[0][0].area, (0.5 * 1000 + 4000) / 10000.0, 1e-12);
  EXPECT_NEAR(runs[1][0].area, (0.5 * 1000 + 7000) / 10000.0, 1e-12);
  EXPECT_DOUBLE_EQ(s[1].final_success.mean, 0.5);
  const std::string md = summary_markdown(s, cfg());
  EXPECT_NE(md.find("| lf_curriculum | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("1/2"), std::string::npos);
  const Json j = summary_json(s, cfg());
  EXPECT_EQ(j["conditions"]["lf_curriculum"]["censored"], 1);
  EXPECT_NE(md.find("over the last 10 episodes, at least 10 episodes"), std::string::npos) << md;
  // The table's text names the criterion that made it.
  auto k = cfg();
  k.stop.source = rl::CriterionSource::kEvaluation;
  k.stop.eval_every = 5000;
  const std::string emd = summary_markdown(s, k);
  EXPECT_NE(emd.find("the first evaluation, every 5000 steps on 20 episodes, whose greedy success "
                     "rate is above 0.85"),
            std::string::npos)
      << emd;
}

}  // namespace
}  // namespace lfgen::experiment
