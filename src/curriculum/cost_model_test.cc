// The HF cost model on synthetic evidence whose HF steps are a known log-linear function of the
// features.
#include "curriculum/cost_model.h"

#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"

namespace lfgen::curriculum {
namespace {

// Goals a and b; a box of size 1..3 and a shelf the evidence never varies (its feature is left
// out of the fit).
const char* kSpec = R"(domain: synthetic_costs
goals: [a, b]
classes:
  box:
    size: {values: [1, 2, 3]}
  shelf:
    level: {values: [0, 1, 2]}
target:
  goal: b
  objects:
    thing: {class: box, size: 3}
    rack: {class: shelf, level: 1}
lf_gen: {max_cardinality: 10}
)";

oomdp::Domain domain() {
  return lf_gen(oomdp::parse_spec(kSpec)).lf_domain;
}

oomdp::Task box(const std::string& goal, int size) {
  return oomdp::Task(goal, {{"thing", "box", {{"size", static_cast<double>(size)}}},
                            {"rack", "shelf", {{"level", 1.0}}}});
}

// log HF = a[goal] + 0.8 log LF + 0.5 after + 0.3 position(size).
constexpr double kA = 2.0, kB = 3.5, kLf = 0.8, kAfter = 0.5, kPos = 0.3;

double truth(const oomdp::Task& t, const CostInput& in) {
  const double pos = (t.value("thing", "size") - 1.0) / 2.0;
  return std::exp((t.goal() == "a" ? kA : kB) + kLf * std::log(static_cast<double>(in.lf_steps)) +
                  kAfter * (in.after ? 1.0 : 0.0) + kPos * pos);
}

std::vector<CostEvidence> synthetic() {
  std::vector<CostEvidence> ev;
  int fold = 0;
  for (const char* goal : {"a", "b"}) {
    for (int size = 1; size <= 3; ++size) {
      for (long long lf : {1000LL, 3000LL + 500 * size}) {
        for (bool after : {false, true}) {
          CostEvidence e;
          e.lf_task = box(goal, size);
          e.lf = {lf, false, after};
          e.hf_steps = std::llround(truth(e.lf_task, e.lf));
          e.fold = fold++;
          ev.push_back(e);
        }
      }
    }
  }
  return ev;
}

double slope(const CostModel& m, const std::string& name) {
  for (std::size_t k = 0; k < m.features.size(); ++k) {
    if (m.features[k] == name) return m.slopes[k];
  }
  ADD_FAILURE() << "no slope " << name;
  return 0.0;
}

TEST(CostModelTest, FitOnSyntheticDataRecoversItsCoefficients) {
  const auto ev = synthetic();
  const CostModel m = fit_cost_model(ev, domain());
  ASSERT_EQ(m.goals, (std::vector<std::string>{"a", "b"}));
  // Only the features the evidence varies: no lf_censored, no object counts (one box, one
  // shelf) and no shelf level (always 1).
  EXPECT_EQ(m.features,
            (std::vector<std::string>{"after_curriculum", "log_lf_steps", "position.box.size"}));
  // Rounding HF steps to integers and the tiny ridge leave errors well under 1e-3.
  EXPECT_NEAR(m.intercepts[0], kA, 1e-3);
  EXPECT_NEAR(m.intercepts[1], kB, 1e-3);
  EXPECT_NEAR(slope(m, "log_lf_steps"), kLf, 1e-3);
  EXPECT_NEAR(slope(m, "after_curriculum"), kAfter, 1e-3);
  EXPECT_NEAR(slope(m, "position.box.size"), kPos, 1e-3);
  EXPECT_EQ(m.rows, 24);
  EXPECT_EQ(m.reached, 24);
  EXPECT_EQ(m.tasks, 24);
  EXPECT_LT(m.rms_log_error, 1e-3);
  const CostInput in{2000, false, true};
  EXPECT_NEAR(m.predict(box("b", 2), domain(), in) / truth(box("b", 2), in), 1.0, 1e-3);
}

TEST(CostModelTest, CensoredRunsAreLowerBounds) {
  auto ev = synthetic();
  const CostModel plain = fit_cost_model(ev, domain());
  // A censored run whose budget is below the model's prediction changes nothing: the model
  // already says it costs more than that.
  CostEvidence low = ev[0];
  low.hf_censored = true;
  low.hf_steps = std::llround(truth(low.lf_task, low.lf) / 3.0);
  low.fold = 100;
  ev.push_back(low);
  const CostModel with_low = fit_cost_model(ev, domain());
  for (std::size_t i = 0; i < plain.intercepts.size(); ++i) {
    EXPECT_NEAR(with_low.intercepts[i], plain.intercepts[i], 1e-9);
  }
  for (std::size_t k = 0; k < plain.slopes.size(); ++k) {
    EXPECT_NEAR(with_low.slopes[k], plain.slopes[k], 1e-9);
  }
  EXPECT_EQ(with_low.reached, 24);
  EXPECT_EQ(with_low.rows, 25);
  // One whose budget is above it pulls the prediction up towards the bound, never past it.
  CostEvidence high = ev[0];
  high.hf_censored = true;
  high.hf_steps = std::llround(truth(high.lf_task, high.lf) * 50.0);
  high.fold = 101;
  ev.push_back(high);
  const CostModel with_high = fit_cost_model(ev, domain());
  const double before = plain.predict(high.lf_task, domain(), high.lf);
  const double after = with_high.predict(high.lf_task, domain(), high.lf);
  EXPECT_GT(after, before * 1.01);
  EXPECT_LT(after, static_cast<double>(high.hf_steps));
}

TEST(CostModelTest, TooLittleEvidenceIsRefusedWithWhatIsMissing) {
  auto ev = synthetic();
  // Two rows of goal a and one of b, all of size 1: 2 goals + 2 features (LF steps, after) + 2
  // needs 6 reached rows.
  std::vector<CostEvidence> few = {ev[0], ev[3], ev[13]};
  try {
    fit_cost_model(few, domain());
    FAIL() << "a fit on 3 rows was not refused";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("too little HF evidence"), std::string::npos) << msg;
    EXPECT_NE(msg.find("3 of 3 rows reached the HF threshold"), std::string::npos) << msg;
    EXPECT_NE(msg.find("over 2 goal(s)"), std::string::npos) << msg;
    EXPECT_NE(msg.find("at least 6 rows"), std::string::npos) << msg;
    EXPECT_NE(msg.find("b has 1"), std::string::npos) << msg;
  }
  // Enough rows, but goal b's only reached one: refused, naming b.
  ev.resize(12);  // goal a only
  CostEvidence b1 = synthetic()[12], b2 = synthetic()[13];
  b2.hf_censored = true;
  ev.push_back(b1);
  ev.push_back(b2);
  try {
    fit_cost_model(ev, domain());
    FAIL() << "a goal with one reached run was not refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("b has 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fit_cost_model({}, domain()), Error);
}

TEST(CostModelTest, JsonRoundTrip) {
  const CostModel m = fit_cost_model(synthetic(), domain());
  const Json j = cost_model_json(m);
  const CostModel back = cost_model_from_json(Json::parse(j.dump()));
  EXPECT_EQ(back, m);
  EXPECT_EQ(cost_model_json(back).dump(), j.dump());
  EXPECT_EQ(j.at("model"), "log_linear");
  EXPECT_THROW(cost_model_from_json(Json{{"model", "other"}}), Error);
  Json bad = j;
  bad["slopes"]["log_lf_steps"] = "x";
  EXPECT_THROW(cost_model_from_json(bad), Error);
  // A goal the model has no term for is refused when priced.
  CostModel only_a = m;
  only_a.goals = {"a"};
  only_a.intercepts = {m.intercepts[0]};
  EXPECT_THROW(only_a.predict(box("b", 1), domain(), {1000, false, false}), Error);
}

TEST(CostModelTest, LeaveOneTaskOutOnAKnownSmallCase) {
  // One goal, one task, one LF measurement: the model is its intercept, the mean log HF steps,
  // so each held-out row is predicted by the geometric mean of the other three.
  std::vector<CostEvidence> ev;
  for (long long hf : {100LL, 200LL, 400LL, 800LL}) {
    CostEvidence e;
    e.lf_task = box("a", 2);
    e.lf = {1000, false, false};
    e.hf_steps = hf;
    e.fold = static_cast<int>(ev.size());
    ev.push_back(e);
  }
  const LotoAccuracy acc = loto_accuracy(ev, domain());
  ASSERT_EQ(acc.predicted.size(), 4U);
  const double expected[] = {400.0, std::cbrt(100.0 * 400 * 800), std::cbrt(100.0 * 200 * 800),
                             200.0};
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(acc.predicted[i].has_value()) << i;
    EXPECT_NEAR(*acc.predicted[i], expected[i], 1e-6 * expected[i]) << i;
  }
  // |log errors|: log 4, log(4)/3, log(4)/3, log 4; the median is (2/3) log 4.
  EXPECT_NEAR(acc.median_abs_log_error, 2.0 / 3.0 * std::log(4.0), 1e-9);
  EXPECT_EQ(acc.predicted_rows, 4);
  EXPECT_EQ(acc.refused_folds, 0);
  // With three rows each fold keeps two, fewer than the fit needs (1 goal + 2): all refused.
  ev.pop_back();
  const LotoAccuracy none = loto_accuracy(ev, domain());
  EXPECT_EQ(none.refused_folds, 3);
  EXPECT_EQ(none.predicted_rows, 0);
  EXPECT_TRUE(std::isnan(none.median_abs_log_error));
}

}  // namespace
}  // namespace lfgen::curriculum
