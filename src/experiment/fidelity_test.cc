#include "experiment/fidelity.h"

#include <cmath>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "base/error.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"

namespace lfgen::experiment {
namespace {

// Episodes released every 100 steps; success from episode `learn_at` on (never when < 0).
std::vector<CurvePoint> curve(int episodes, int learn_at) {
  std::vector<CurvePoint> c;
  for (int i = 0; i < episodes; ++i) {
    const bool s = learn_at >= 0 && i >= learn_at;
    c.push_back({100LL * (i + 1), s, s ? 1.0 : 0.0, 100});
  }
  return c;
}

MetricsConfig criterion() {
  MetricsConfig c;
  c.stop.threshold = 0.85;
  c.stop.windows = {10};
  c.stop.min_episodes = 10;
  return c;
}

// The tasks' steps to threshold through the metrics' own time-to-threshold.
std::vector<Measured> measured(const std::vector<int>& learn_at) {
  std::vector<Measured> out;
  for (int l : learn_at) {
    out.push_back(steps_to_threshold(run_metrics(curve(200, l), {}, 0, 20000, criterion())));
  }
  return out;
}

TEST(FidelityTest, DifficultyAgreementOfSyntheticRunsIsTheirKnownRankCorrelation) {
  // LF orders six tasks 1..6; HF swaps neighbours: every |d| = 1, rho = 1 - 6*6/(6*35) = 29/35.
  const auto lf = measured({10, 20, 30, 40, 50, 60});
  const auto hf = measured({25, 15, 45, 35, 65, 55});
  for (const auto& v : lf) ASSERT_TRUE(v.has_value());
  // The criterion holds 9 episodes after learning starts (9 of the last 10 > 0.85).
  EXPECT_EQ(*lf[0], 100.0 * (10 + 9));
  const Correlation c = spearman_with_interval(lf, hf, 3);
  EXPECT_NEAR(c.rho, 29.0 / 35.0, 1e-12);
  EXPECT_EQ(c.n, 6);
  EXPECT_LE(c.ci_low, c.rho);
  EXPECT_GE(c.ci_high, c.rho);
  // Reversed HF order: rho = -1.
  EXPECT_NEAR(spearman(lf, measured({60, 50, 40, 30, 20, 10})), -1.0, 1e-12);
}

TEST(FidelityTest, CensoredRunsRankLastInTheAgreement) {
  // Task 2 never learns in HF (censored, ranked last); the order is otherwise the same.
  const auto lf = measured({10, 20, 30, 40});
  const auto hf = measured({10, 20, -1, 30});
  ASSERT_FALSE(hf[2].has_value());
  // HF ranks 1, 2, 4, 3 against LF's 1, 2, 3, 4: rho = 1 - 6*2/(4*15) = 0.8.
  EXPECT_NEAR(spearman(lf, hf), 0.8, 1e-12);
}

TEST(FidelityTest, QualificationCountsLfFasterWithCensoredSlowest) {
  const std::vector<FidelityPair> pairs = {
      {1.0, 2.0},                    // LF faster
      {3.0, 2.0},                    // HF faster
      {5.0, std::nullopt},           // HF censored: LF faster
      {std::nullopt, 4.0},           // LF censored: not faster
      {std::nullopt, std::nullopt},  // both censored: not faster
      {2.0, 2.0},                    // a tie is not faster
  };
  EXPECT_DOUBLE_EQ(qualified_fraction(pairs), 2.0 / 6.0);
  EXPECT_TRUE(std::isnan(qualified_fraction({})));
}

const std::string kCrafter = std::string(LFGEN_SOURCE_DIR) + "/src/domains/crafter/crafter.yaml";

TEST(FidelityTest, TaskDrawIsStratifiedDistinctValidAndSeeded) {
  const oomdp::Spec spec = oomdp::load_spec(kCrafter);
  const auto space = curriculum::TaskSpace::for_spec(spec, lf_gen(spec));
  const auto a = draw_fidelity_tasks(space, 9, 4);
  ASSERT_EQ(a.size(), 9u);
  std::map<std::string, int> per_goal;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].goal(), spec.domain.goals()[i % spec.domain.goals().size()]);
    EXPECT_TRUE(space.valid(a[i], {})) << space.why_invalid(a[i], {});
    EXPECT_TRUE(seen.insert(a[i].describe()).second) << "drawn twice: " << a[i].describe();
    ++per_goal[a[i].goal()];
  }
  for (const auto& [goal, n] : per_goal) EXPECT_EQ(n, 3) << goal;
  EXPECT_EQ(draw_fidelity_tasks(space, 9, 4), a);
  EXPECT_NE(draw_fidelity_tasks(space, 9, 5), a);
}

TEST(FidelityTest, ConfigRefusesUnknownKeysAndOutOfRangeValues) {
  const auto c = parse_fidelity_config("tasks: 4\nseed: 2\nhf: {steps: 5000}\n", "f.yaml");
  EXPECT_EQ(c.tasks, 4);
  EXPECT_EQ(c.seed, 2u);
  EXPECT_EQ(c.hf.steps, 5000);
  EXPECT_FALSE(c.lf.steps.has_value());
  EXPECT_EQ(
      load_fidelity_config(std::string(LFGEN_SOURCE_DIR) + "/configs/crafter_fidelity.yaml").tasks,
      30);
  auto message = [](const std::string& yaml) {
    try {
      parse_fidelity_config(yaml, "f.yaml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message("task: 4\n").find("unknown key; valid keys here: tasks, seed, lf, hf"),
            std::string::npos);
  EXPECT_NE(message("tasks: 0\n").find("tasks: must be an integer in 1..10000"), std::string::npos);
  EXPECT_NE(message("lf: {algo: dqn}\n").find("lf.algo"), std::string::npos);
  EXPECT_NE(message("lf: {steps: 1.5}\n").find("lf.steps"), std::string::npos);
}

}  // namespace
}  // namespace lfgen::experiment
