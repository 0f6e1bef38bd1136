#include "experiment/fidelity.h"

#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "base/error.h"
#include "base/files.h"
#include "curriculum/task_space.h"
#include "experiment/lf_priced.h"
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

// A pair's run: `source` steps on the source task, then the target learning at `learn_at`.
RunMetrics pair_run(long long source, int learn_at) {
  return run_metrics(curve(200, learn_at), {}, source, 20000, criterion());
}

TEST(FidelityTest, TransferAgreementOfSyntheticPairsIsTheirKnownRankCorrelation) {
  // Scratch: the target learns at episode 60 in LF (6900 steps), at 40 in HF (4900 steps).
  const Measured lf_scratch =
      steps_to_threshold(run_metrics(curve(200, 60), {}, 0, 20000, criterion()));
  const Measured hf_scratch =
      steps_to_threshold(run_metrics(curve(200, 40), {}, 0, 20000, criterion()));
  ASSERT_EQ(lf_scratch, 6900.0);
  ASSERT_EQ(hf_scratch, 4900.0);
  // LF gains in the order of the sources 0..5 (costs 1000 apart); HF swaps neighbours, as in the
  // difficulty test: rho = 29/35.
  std::vector<TransferGain> lf, hf;
  const std::vector<int> hf_order = {1, 0, 3, 2, 5, 4};
  for (int i = 0; i < 6; ++i) {
    lf.push_back(transfer_gain(pair_run(1000LL * i, 10), lf_scratch));  // cost 1900 + 1000 i
    hf.push_back(transfer_gain(pair_run(1000LL * hf_order[i], 20), hf_scratch));  // 2900 + ...
  }
  EXPECT_EQ(lf[0].cost, 1900.0);  // source steps counted, as the search's score counts them
  EXPECT_EQ(lf[0].gain_steps, 5000.0);
  EXPECT_NEAR(*lf[0].ratio, 1900.0 / 6900.0, 1e-12);
  EXPECT_EQ(lf[5].cost, 6900.0);
  EXPECT_FALSE(lf[5].helps);  // a tie with scratch (6900) is no help
  EXPECT_EQ(hf[4].cost, 7900.0);
  EXPECT_FALSE(hf[4].helps);  // costs more than HF's scratch
  EXPECT_LT(*hf[4].gain_steps, 0.0);
  const TransferAgreement a = transfer_agreement(lf, hf, 3);
  EXPECT_NEAR(a.rho.rho, 29.0 / 35.0, 1e-12);
  EXPECT_EQ(a.rho.n, 6);
  EXPECT_LE(a.rho.ci_low, a.rho.rho);
  EXPECT_GE(a.rho.ci_high, a.rho.rho);
  // The rho of the gains themselves (scratch - cost) is the same.
  std::vector<Measured> lf_gain, hf_gain;
  for (int i = 0; i < 6; ++i) {
    lf_gain.push_back(lf[i].gain_steps);
    hf_gain.push_back(hf[i].gain_steps);
  }
  EXPECT_NEAR(spearman(lf_gain, hf_gain), a.rho.rho, 1e-12);
  // Helps: in LF sources 0-4 (source 5 ties with scratch); in HF (costs 3900, 2900, 5900, 4900,
  // 7900, 6900 against 4900) sources 0 and 1; they agree on sources 0, 1 and 5.
  EXPECT_EQ(a.lf_helps, 5);
  EXPECT_EQ(a.hf_helps, 2);
  EXPECT_EQ(a.agree, 3);
  // Reversed HF order: rho = -1.
  std::vector<TransferGain> reversed;
  for (int i = 0; i < 6; ++i)
    reversed.push_back(transfer_gain(pair_run(1000LL * (5 - i), 20), hf_scratch));
  EXPECT_NEAR(transfer_agreement(lf, reversed, 3).rho.rho, -1.0, 1e-12);
}

TEST(FidelityTest, CensoredTransferPairsRankAsTheSmallestGains) {
  // The LF target is censored from scratch: every pair that reaches it helps, with no ratio.
  const Measured lf_scratch = std::nullopt;
  const TransferGain reached = transfer_gain(pair_run(500, 10), lf_scratch);
  EXPECT_TRUE(reached.helps);
  EXPECT_FALSE(reached.gain_steps.has_value());
  EXPECT_FALSE(reached.ratio.has_value());
  const TransferGain never = transfer_gain(pair_run(500, -1), lf_scratch);
  EXPECT_FALSE(never.cost.has_value());
  EXPECT_FALSE(never.helps);
  // HF: pair 1 censored, ranked after the others: HF ranks 1, 3, 2 against LF's 1, 2, 3.
  const Measured hf_scratch = 100000.0;
  const std::vector<TransferGain> lf = {transfer_gain(pair_run(0, 10), lf_scratch),
                                        transfer_gain(pair_run(1000, 10), lf_scratch),
                                        transfer_gain(pair_run(2000, 10), lf_scratch)};
  const std::vector<TransferGain> hf = {transfer_gain(pair_run(0, 10), hf_scratch),
                                        transfer_gain(pair_run(0, -1), hf_scratch),
                                        transfer_gain(pair_run(2000, 10), hf_scratch)};
  EXPECT_NEAR(transfer_agreement(lf, hf, 1).rho.rho, 0.5, 1e-12);
}

TEST(FidelityTest, UnreachedLfPairsRankAsTheSearchRanksThem) {
  // The beam search's order: reached first (fewest steps), then by the target's final success,
  // then by steps.
  const Measured scratch = std::nullopt;
  const std::vector<TransferGain> lf = {
      transfer_gain(pair_run(500, -1), scratch, 0.10),   // unreached, low success: rank 5
      transfer_gain(pair_run(3000, 10), scratch, 0.90),  // reached, cost 4900: rank 2
      transfer_gain(pair_run(900, -1), scratch, 0.70),   // unreached, 0.7, more steps: rank 4
      transfer_gain(pair_run(0, 10), scratch, 0.90),     // reached, cost 1900: rank 1
      transfer_gain(pair_run(100, -1), scratch, 0.70),   // unreached, 0.7, fewer steps: rank 3
      transfer_gain(pair_run(100, -1), scratch, 0.70),   // the same: ties with the one above
  };
  const auto r = search_ranks(lf);
  EXPECT_EQ(r, (std::vector<Measured>{6.0, 2.0, 5.0, 1.0, 3.5, 3.5}));
  // Against HF costs in the same order, rho = 1 (the ties aside); in reversed order, -1.
  const Measured hf_scratch = 1e6;
  std::vector<TransferGain> hf, reversed;
  for (double rank : {6.0, 2.0, 5.0, 1.0, 3.5, 3.5}) {
    hf.push_back(transfer_gain(pair_run(static_cast<long long>(rank * 1000), 10), hf_scratch));
    reversed.push_back(
        transfer_gain(pair_run(static_cast<long long>((7 - rank) * 1000), 10), hf_scratch));
  }
  EXPECT_NEAR(transfer_agreement(lf, hf, 2).rho.rho, 1.0, 1e-12);
  EXPECT_NEAR(transfer_agreement(lf, reversed, 2).rho.rho, -1.0, 1e-12);
  // Censored last without the search's order, the four unreached pairs would tie: not rho 1.
  std::vector<Measured> lf_cost, hf_cost;
  for (std::size_t i = 0; i < lf.size(); ++i) {
    lf_cost.push_back(lf[i].cost);
    hf_cost.push_back(hf[i].cost);
  }
  EXPECT_LT(spearman(lf_cost, hf_cost), 0.99);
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

TEST(FidelityTest, TaskDrawKeepsToTheGoalsAndSizesAskedFor) {
  const oomdp::Spec spec =
      oomdp::load_spec(std::string(LFGEN_SOURCE_DIR) + "/src/domains/pick_place/pick_place.yaml");
  const auto space = curriculum::TaskSpace::for_spec(spec, lf_gen(spec));
  const auto all = draw_fidelity_tasks(space, 12, 3);
  double largest = 0.0;
  for (const auto& t : all) largest = std::max(largest, task_size(t, lf_gen(spec).lf_domain));
  EXPECT_GT(largest, 0.5);  // the whole range, without max_size
  const auto small = draw_fidelity_tasks(space, 6, 3, {"reach", "pick"}, 0.3);
  ASSERT_EQ(small.size(), 6u);
  for (std::size_t i = 0; i < small.size(); ++i) {
    EXPECT_EQ(small[i].goal(), i % 2 == 0 ? "reach" : "pick");
    EXPECT_LE(task_size(small[i], lf_gen(spec).lf_domain), 0.3) << small[i].describe();
    EXPECT_TRUE(space.valid(small[i], {})) << space.why_invalid(small[i], {});
  }
  EXPECT_EQ(draw_fidelity_tasks(space, 6, 3, {"reach", "pick"}, 0.3), small);
  try {
    draw_fidelity_tasks(space, 2, 3, {"lift"});
    ADD_FAILURE() << "an unknown goal was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'lift' is not a goal of the spec; its goals are: reach"),
              std::string::npos)
        << e.what();
  }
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
  EXPECT_NE(
      message("task: 4\n")
          .find("unknown key; valid keys here: tasks, seed, transfer, goals, max_size, lf, hf"),
      std::string::npos);
  EXPECT_NE(message("tasks: 4\ntransfer: 5\n").find("transfer: 5 source tasks, more than the 4"),
            std::string::npos);
  EXPECT_EQ(parse_fidelity_config("tasks: 4\n", "f.yaml").to_json()["transfer"], 4);
  EXPECT_EQ(parse_fidelity_config("tasks: 4\ntransfer: 0\nlf: {source_steps: 7}\n", "f.yaml")
                .lf.source_steps,
            7);
  EXPECT_NE(message("tasks: 0\n").find("tasks: must be an integer in 1..10000"), std::string::npos);
  EXPECT_NE(message("lf: {algo: dqn}\n").find("lf.algo"), std::string::npos);
  EXPECT_NE(message("lf: {steps: 1.5}\n").find("lf.steps"), std::string::npos);
  const auto g = parse_fidelity_config("goals: [reach, pick]\nmax_size: 0.25\n", "f.yaml");
  EXPECT_EQ(g.goals, (std::vector<std::string>{"reach", "pick"}));
  EXPECT_DOUBLE_EQ(g.max_size, 0.25);
  EXPECT_EQ(g.to_json()["goals"], Json({"reach", "pick"}));
  EXPECT_FALSE(parse_fidelity_config("tasks: 4\n", "f.yaml").to_json().contains("max_size"));
  EXPECT_NE(message("goals: []\n").find("goals: must be a non-empty list"), std::string::npos);
  EXPECT_NE(message("goals: [reach, reach]\n").find("'reach' is listed twice"), std::string::npos);
  EXPECT_NE(message("max_size: 0\n").find("max_size: must be a number in (0, 1]"),
            std::string::npos);
  EXPECT_NE(message("max_size: 1.5\n").find("max_size: must be a number in (0, 1]"),
            std::string::npos);
}

// The cost model's part of the report on the known case of curriculum/cost_model_test.cc: one
// goal, HF steps 100, 200, 400, 800 of one task: each held-out row is predicted by the geometric
// mean of the others, so the predictions run against the steps (rho = -1).
TEST(FidelityTest, CostModelReportGivesTheLeaveOneTaskOutAccuracy) {
  const auto spec = oomdp::parse_spec(R"(domain: synthetic
goals: [a]
classes:
  box: {size: {values: [1, 2, 3]}}
target:
  goal: a
  objects: {thing: {class: box, size: 3}}
lf_gen: {max_cardinality: 10}
)");
  const oomdp::Domain lf = lf_gen(spec).lf_domain;
  std::vector<curriculum::CostEvidence> ev;
  for (long long hf : {100LL, 200LL, 400LL, 800LL}) {
    curriculum::CostEvidence e;
    e.lf_task = spec.target;
    e.lf = {1000, false, false};
    e.hf_steps = hf;
    e.fold = static_cast<int>(ev.size());
    e.label = "task " + std::to_string(e.fold);
    ev.push_back(e);
  }
  const CostModelReport r = cost_model_report(ev, lf, 1);
  ASSERT_TRUE(r.model.has_value());
  EXPECT_TRUE(r.json.at("fitted").get<bool>());
  EXPECT_NEAR(r.json.at("model").at("goals").at("a").get<double>(),
              std::log(std::sqrt(100.0 * 800.0)),
              1e-9);  // the mean log steps
  const Json& loto = r.json.at("loto");
  EXPECT_NEAR(loto.at("spearman").get<double>(), -1.0, 1e-12);
  EXPECT_EQ(loto.at("n"), 4);
  EXPECT_NEAR(loto.at("median_abs_log_error").get<double>(), 2.0 / 3.0 * std::log(4.0), 1e-9);
  EXPECT_EQ(loto.at("rows").size(), 4U);
  EXPECT_NEAR(loto.at("rows")[0].at("predicted").get<double>(), 400.0, 1e-6);
  EXPECT_NE(r.markdown.find("Leave-one-task-out"), std::string::npos);
  // Two rows: refused, with the fit's message, and no model.
  ev.resize(2);
  const CostModelReport refused = cost_model_report(ev, lf, 1);
  EXPECT_FALSE(refused.model.has_value());
  EXPECT_FALSE(refused.json.at("fitted").get<bool>());
  EXPECT_NE(refused.json.at("refused").get<std::string>().find("too little HF evidence"),
            std::string::npos);
  EXPECT_NE(refused.markdown.find("Not fitted"), std::string::npos);
}

// The evidence of the shipped crafter report (docs/fidelity/crafter: 30 tasks, 12 transfer pairs)
// and the model it fits; its accuracy is printed (docs/fidelity.md quotes it).
TEST(FidelityTest, CostModelOfTheShippedCrafterReport) {
  const std::string dir = std::string(LFGEN_SOURCE_DIR) + "/docs/fidelity/crafter/";
  const Json report = Json::parse(read_file(dir + "fidelity.json"));
  const auto spec =
      oomdp::load_spec(std::string(LFGEN_SOURCE_DIR) + "/src/domains/crafter/crafter.yaml");
  const LfGenResult lf = lf_gen(spec);
  const auto ev = cost_evidence(report, lf.lf_target);
  ASSERT_EQ(ev.size(), 30U + 1U + 12U);
  EXPECT_EQ(ev[30].label, "target");
  EXPECT_EQ(ev[30].fold, 30);
  EXPECT_TRUE(ev[30].lf.lf_censored);  // LF never learnt the craft target from scratch
  EXPECT_FALSE(ev[30].hf_censored);
  EXPECT_EQ(ev[30].hf_steps, 356032);
  EXPECT_TRUE(ev[31].lf.after);
  EXPECT_EQ(ev[31].fold, 0);  // pair 0's source is task 0
  EXPECT_EQ(ev[31].hf_steps, 302656);
  const CostModelReport r = cost_model_report(ev, lf.lf_domain, 0);
  std::cout << r.markdown;
  EXPECT_EQ(cost_model_report(ev, lf.lf_domain, 0).json.dump(), r.json.dump());  // deterministic
  EXPECT_THROW(cost_evidence(Json{{"tasks", Json::array({Json::object()})}}, lf.lf_target), Error);
}

// An experiment's lf_priced prices with a cost_model.json or with a fidelity report's
// fidelity.json, fitted on load: the same model as the fit of the report's evidence.
TEST(FidelityTest, AnExperimentsCostModelMayBeAFidelityReport) {
  const std::string report = std::string(LFGEN_SOURCE_DIR) + "/docs/fidelity/crafter/fidelity.json";
  const auto spec =
      oomdp::load_spec(std::string(LFGEN_SOURCE_DIR) + "/src/domains/crafter/crafter.yaml");
  const LfGenResult lf = lf_gen(spec);
  const auto space = curriculum::TaskSpace::for_spec(spec, lf);
  ExperimentConfig cfg;
  cfg.path = "x.yaml";
  cfg.conditions = {Condition::kScratch, Condition::kLfPriced};
  cfg.cost_model = report;
  const auto from_report = load_priced_cost_model(cfg, space);
  ASSERT_NE(from_report, nullptr);
  const auto fitted = curriculum::fit_cost_model(
      cost_evidence(Json::parse(read_file(report)), lf.lf_target), lf.lf_domain);
  EXPECT_EQ(curriculum::cost_model_json(*from_report).dump(),
            curriculum::cost_model_json(fitted).dump());
  cfg.cost_model = std::string(LFGEN_SOURCE_DIR) + "/docs/fidelity/pick_place/fidelity.json";
  try {
    load_priced_cost_model(cfg, space);
    ADD_FAILURE() << "a report too small to fit was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("x.yaml: cost_model: "), std::string::npos) << e.what();
  }
}

// Likewise the shipped pick-and-place report (docs/fidelity/pick_place).
TEST(FidelityTest, CostModelOfTheShippedPickPlaceReport) {
  const std::string dir = std::string(LFGEN_SOURCE_DIR) + "/docs/fidelity/pick_place/";
  const Json report = Json::parse(read_file(dir + "fidelity.json"));
  const auto spec =
      oomdp::load_spec(std::string(LFGEN_SOURCE_DIR) + "/src/domains/pick_place/pick_place.yaml");
  const LfGenResult lf = lf_gen(spec);
  const auto ev = cost_evidence(report, lf.lf_target);
  EXPECT_EQ(ev.size(), report.at("tasks").size() +
                           (report.contains("transfer_agreement")
                                ? 1 + report.at("transfer_agreement").at("pairs").size()
                                : 0));
  const CostModelReport r = cost_model_report(ev, lf.lf_domain, 0);
  std::cout << r.markdown;
}

// The arm's cost report (configs/pick_place_fidelity_cost.yaml, docs/fidelity/pick_place_cost):
// every goal of the task space has a term, so configs/pick_place_hf_aware.yaml's lf_priced can
// price its search; the 8-task report above cannot.
TEST(FidelityTest, TheArmsCostReportFitsAModelForEveryGoal) {
  const std::string src = std::string(LFGEN_SOURCE_DIR);
  const Json report = Json::parse(read_file(src + "/docs/fidelity/pick_place_cost/fidelity.json"));
  const auto spec = oomdp::load_spec(src + "/src/domains/pick_place/pick_place.yaml");
  const LfGenResult lf = lf_gen(spec);
  const auto ev = cost_evidence(report, lf.lf_target);
  ASSERT_EQ(ev.size(), 15U + 1U + 6U);
  const auto model = curriculum::fit_cost_model(ev, lf.lf_domain);
  for (const char* goal : {"reach", "pick", "pick_and_place"}) {
    EXPECT_TRUE(model.has_goal(goal)) << goal;
  }
  const auto cfg = load_experiment_config(src + "/configs/pick_place_hf_aware.yaml");
  const auto space = curriculum::TaskSpace::for_spec(spec, lf);
  const auto loaded = load_priced_cost_model(cfg, space);
  ASSERT_NE(loaded, nullptr);
  EXPECT_EQ(curriculum::cost_model_json(*loaded).dump(), curriculum::cost_model_json(model).dump());
  std::cout << cost_model_report(ev, lf.lf_domain, 0).markdown;
}

}  // namespace
}  // namespace lfgen::experiment
