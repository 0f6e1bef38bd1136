// The experiment config's refusals: every key checked, limits named, input quoted safely.
#include "experiment/experiment_config.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "oomdp/spec.h"
#include "rl/config.h"
#include "rl/her_config.h"

namespace lfgen::experiment {
namespace {

const char* kConfig = R"(spec: ../src/domains/crafter/crafter.yaml
seeds: 3
conditions: [scratch, lf_curriculum]
lf:
  algo: ppo
  beam: {candidates: 6, width: 2, depth: 3}
  source_steps: 200000
hf:
  target_steps: 2000000
)";

std::string with(const std::string& from, const std::string& to) {
  std::string s = kConfig;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

std::string refusal(const std::string& text) {
  try {
    parse_experiment_config(text, "configs/x.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ExperimentConfig, ReadsAndResolvesPaths) {
  const auto c = parse_experiment_config(kConfig, "configs/x.yaml");
  EXPECT_EQ(c.spec, "src/domains/crafter/crafter.yaml");
  EXPECT_EQ(c.seeds, (std::vector<std::uint64_t>{0, 1, 2}));
  EXPECT_EQ(c.conditions.size(), 2U);
  EXPECT_EQ(*c.lf.candidates, 6);
  EXPECT_EQ(*c.hf.target_steps, 2000000);
}

TEST(ExperimentConfig, AcceptsHerAndTheShippedPickPlaceConfig) {
  const auto c = parse_experiment_config(with("hf:\n", "hf:\n  algo: her\n"), "configs/x.yaml");
  EXPECT_EQ(c.hf.algo, "her");
  EXPECT_NE(refusal(with("algo: ppo", "algo: ddpg"))
                .find("'ddpg' is unknown: use ppo, reinforce, her or random"),
            std::string::npos);
  const auto pp =
      load_experiment_config(std::string(LFGEN_SOURCE_DIR) + "/configs/pick_place.yaml");
  EXPECT_EQ(pp.hf.algo, "her");
  EXPECT_EQ(pp.lf.algo, "her");  // DQN + HER on the LF grid
  EXPECT_EQ(pp.conditions.size(), 5U);
  EXPECT_TRUE(pp.hf.stop_at_threshold);
  const auto smoke =
      load_experiment_config(std::string(LFGEN_SOURCE_DIR) + "/configs/pick_place_smoke.yaml");
  EXPECT_EQ(smoke.hf.agent_file, pp.hf.agent_file);
}

// configs/pick_place_lf_held.yaml is configs/pick_place.yaml with held starts in LF: the same
// experiment but for the LF agent, whose file is the LF agent's with her.held_start 0.5.
TEST(ExperimentConfig, TheLfHeldConfigIsPickPlaceWithHeldStartsInLf) {
  const std::string dir = std::string(LFGEN_SOURCE_DIR) + "/configs/";
  const auto pp = load_experiment_config(dir + "pick_place.yaml");
  const auto held = load_experiment_config(dir + "pick_place_lf_held.yaml");
  Json a = pp.to_json(), b = held.to_json();
  EXPECT_NE(a["lf"]["agent"], b["lf"]["agent"]);
  a["lf"].erase("agent");
  b["lf"].erase("agent");
  EXPECT_EQ(a, b);
  const auto lf = rl::agent_file_for("her", oomdp::Fidelity::kLow, pp.lf.agent_file);
  const auto lf_held = rl::agent_file_for("her", oomdp::Fidelity::kLow, held.lf.agent_file);
  EXPECT_EQ(lf.agent.section<rl::HerConfig>().held_start, 0.0);
  EXPECT_EQ(lf_held.agent.section<rl::HerConfig>().held_start, 0.5);
  Json x = lf.agent, y = lf_held.agent;
  x["her"].erase("held_start");
  y["her"].erase("held_start");
  EXPECT_EQ(x, y);
  EXPECT_EQ(Json(lf.stop), Json(lf_held.stop));
}

// configs/crafter_hf_aware.yaml is make run's experiment (configs/crafter.yaml) with 10 seeds and
// the HF-aware conditions beside the paper's: the same LF and HF stages.
TEST(ExperimentConfig, TheHfAwareConfigIsMakeRunsWithTheNewConditions) {
  const std::string dir = std::string(LFGEN_SOURCE_DIR) + "/configs/";
  const auto run = load_experiment_config(dir + "crafter.yaml");
  const auto aware = load_experiment_config(dir + "crafter_hf_aware.yaml");
  EXPECT_EQ(aware.seeds.size(), 10U);
  for (Condition c : {Condition::kScratch, Condition::kLfCurriculum, Condition::kLfPriced,
                      Condition::kLfRaced, Condition::kTeacherLf, Condition::kTeacherUniform,
                      Condition::kRandom, Condition::kHandcrafted}) {
    EXPECT_TRUE(aware.has(c)) << condition_name(c);
  }
  EXPECT_EQ(aware.lf.to_json(), run.lf.to_json());
  EXPECT_EQ(aware.hf.to_json(), run.hf.to_json());
  EXPECT_EQ(aware.handcrafted, run.handcrafted);
  EXPECT_TRUE(std::filesystem::exists(aware.cost_model)) << aware.cost_model;
}

// configs/pick_place_hf_aware.yaml is configs/pick_place_lf_held.yaml's experiment (held starts
// in LF as in HF) with 6 seeds, a search per seed and the HF-aware conditions: the same LF and HF
// stages, so seeds 0-2 of scratch, handcrafted and random are configs/pick_place.yaml's runs.
// Its cost model is the arm's cost report (configs/pick_place_fidelity_cost.yaml).
TEST(ExperimentConfig, TheArmsHfAwareConfigIsTheHeldStartExperimentWithTheNewConditions) {
  const std::string dir = std::string(LFGEN_SOURCE_DIR) + "/configs/";
  const auto held = load_experiment_config(dir + "pick_place_lf_held.yaml");
  const auto pp = load_experiment_config(dir + "pick_place.yaml");
  const auto aware = load_experiment_config(dir + "pick_place_hf_aware.yaml");
  EXPECT_EQ(aware.seeds.size(), 6U);
  EXPECT_FALSE(aware.optimize_once);
  for (Condition c : {Condition::kScratch, Condition::kLfCurriculum, Condition::kLfPriced,
                      Condition::kLfRaced, Condition::kTeacherLf, Condition::kTeacherUniform,
                      Condition::kRandom, Condition::kHandcrafted}) {
    EXPECT_TRUE(aware.has(c)) << condition_name(c);
  }
  EXPECT_EQ(aware.lf.to_json(), held.lf.to_json());
  EXPECT_EQ(aware.hf.to_json(), held.hf.to_json());
  EXPECT_EQ(aware.hf.to_json(), pp.hf.to_json());
  EXPECT_EQ(aware.handcrafted, pp.handcrafted);
  EXPECT_NE(aware.cost_model.find("docs/fidelity/pick_place_cost/fidelity.json"), std::string::npos)
      << aware.cost_model;
}

TEST(ExperimentConfig, RefusesPastItsLimits) {
  EXPECT_NE(refusal(with("seeds: 3", "seeds: 1000000000000"))
                .find("seeds: must be an integer in 1..10000"),
            std::string::npos);
  EXPECT_NE(refusal(with("candidates: 6", "candidates: 1000000")).find("lf.beam.candidates"),
            std::string::npos);
  EXPECT_NE(refusal(with("candidates: 6, width: 2", "candidates: 500, width: 50"))
                .find("500 x 50 is more than the 10000 policies"),
            std::string::npos);
  EXPECT_NE(refusal(with("source_steps: 200000", "source_steps: 1e18")).find("1..1000000000000000"),
            std::string::npos);
  EXPECT_NE(refusal(with("target_steps: 2000000", "target_steps: 1e300")).find("hf.target_steps"),
            std::string::npos);
  EXPECT_NE(refusal(std::string(kConfig) + "noise_scale: -1\n").find("noise_scale"),
            std::string::npos);
  EXPECT_NE(refusal(with("seeds: 3", "seeds: [1, 2, 1]")).find("seed 1 is listed twice"),
            std::string::npos);
  EXPECT_NE(refusal(with("[scratch, lf_curriculum]", "[scratch, scratch]")).find("listed twice"),
            std::string::npos);
  const std::string big(oomdp::kMaxSpecBytes + 1, '#');
  EXPECT_NE(refusal(big).find("more than the 1048576"), std::string::npos);
}

TEST(ExperimentConfig, QuotesWhatItEchoes) {
  std::string m = refusal(with("algo: ppo", "algo: \"p\x1bpo\""));
  EXPECT_NE(m.find("'p\\x1bpo' is unknown"), std::string::npos) << m;
  m = refusal(with("[scratch, lf_curriculum]", "[scratch, \"sc\x01\"]"));
  EXPECT_NE(m.find("'sc\\x01'"), std::string::npos) << m;
  // Bytes that are not UTF-8 are refused with their place, before YAML parsing; a string that
  // is not UTF-8 could not be written into the run's JSON.
  m = refusal(with("crafter.yaml", "crafter\xff.yaml"));
  EXPECT_NE(m.find("configs/x.yaml: line 1, column 37: byte 0xff is not UTF-8 text"),
            std::string::npos)
      << m;
}

TEST(ExperimentConfig, WhatItAcceptsWritesAsJson) {
  const auto c = parse_experiment_config(
      with("spec: ../src/domains/crafter/crafter.yaml", "spec: \"caf\xC3\xA9.yaml\""),
      "configs/x.yaml");
  EXPECT_NO_THROW(c.to_json().dump());
}

TEST(ExperimentConfig, HfEvaluationAndThresholdKeys) {
  const auto c = parse_experiment_config(
      with("target_steps: 2000000",
           "target_steps: 1000\n  stop_at_threshold: true\n  eval: {every: 100, episodes: 8}"),
      "configs/x.yaml");
  EXPECT_TRUE(c.hf.stop_at_threshold);
  EXPECT_EQ(c.hf.eval_every, 100);
  EXPECT_EQ(c.hf.eval_episodes, 8);
  const auto d = parse_experiment_config(kConfig, "configs/x.yaml");
  EXPECT_FALSE(d.hf.stop_at_threshold);  // the target trains on to the horizon by default
  EXPECT_FALSE(d.hf.eval_every.has_value());
}

TEST(ExperimentConfig, RefusesBadEvaluationKeys) {
  for (const char* bad : {"eval: {evry: 100}", "eval: {every: 0}", "eval: {episodes: 100000}",
                          "stop_at_threshold: maybe"}) {
    const std::string m =
        refusal(with("target_steps: 2000000", std::string("target_steps: 2000000\n  ") + bad));
    EXPECT_NE(m, "(accepted)") << bad;
  }
  EXPECT_NE(refusal(with("source_steps: 200000", "source_steps: 200000\n  eval: {every: 100}")),
            "(accepted)");
}

TEST(ExperimentConfig, LfPricedNeedsACostModelResolvedAgainstTheConfig) {
  EXPECT_NE(refusal(with("lf_curriculum]", "lf_priced]"))
                .find("cost_model: missing; the lf_priced condition needs an HF cost model"),
            std::string::npos);
  const auto c = parse_experiment_config(
      with("lf_curriculum]", "lf_priced]\ncost_model: ../results/f/cost_model.json"),
      "configs/x.yaml");
  EXPECT_EQ(c.conditions.back(), Condition::kLfPriced);
  EXPECT_EQ(c.cost_model, "results/f/cost_model.json");
  EXPECT_EQ(c.to_json().at("cost_model"), "results/f/cost_model.json");
  // Without a cost model the config's JSON is as it was (folders made before still match), and
  // a config without conditions runs the paper's five, never lf_priced, even with a cost model.
  EXPECT_FALSE(parse_experiment_config(kConfig, "configs/x.yaml").to_json().contains("cost_model"));
  const std::string no_conditions =
      with("conditions: [scratch, lf_curriculum]\n", "handcrafted: h.json\n");
  const auto priced =
      parse_experiment_config(no_conditions + "cost_model: m.json\n", "configs/x.yaml");
  for (Condition k : priced.conditions) EXPECT_NE(k, Condition::kLfPriced);
}

TEST(ExperimentConfig, TeacherKeysAndConditions) {
  // Without a teacher condition or section, config.json has no teacher key (its form as before);
  // a config without `conditions` runs the paper's five.
  const auto plain = parse_experiment_config(kConfig, "configs/x.yaml");
  EXPECT_FALSE(plain.teacher.has_value());
  EXPECT_FALSE(plain.to_json().contains("teacher"));
  std::string no_conditions = kConfig;
  no_conditions.erase(no_conditions.find("conditions:"),
                      std::string("conditions: [scratch, lf_curriculum]\n").size());
  no_conditions += "handcrafted: ../src/domains/crafter/handcrafted.json\n";
  const auto paper = parse_experiment_config(no_conditions, "configs/x.yaml");
  EXPECT_EQ(paper.conditions.size(), 5U);
  EXPECT_FALSE(paper.teacher.has_value());
  // A teacher condition brings the defaults; the section sets them.
  const auto d = parse_experiment_config(with("[scratch, lf_curriculum]", "[scratch, teacher_lf]"),
                                         "configs/x.yaml");
  ASSERT_TRUE(d.teacher.has_value());
  EXPECT_EQ(d.teacher->sources, 3);
  EXPECT_FALSE(d.teacher->cap.has_value());
  EXPECT_EQ(d.to_json().at("teacher").at("window"), 40);
  const auto c =
      parse_experiment_config(with("[scratch, lf_curriculum]", "[teacher_lf, teacher_uniform]") +
                                  "teacher: {sources: 2, window: 10, epsilon: 0.5, cap: 30000}\n",
                              "configs/x.yaml");
  EXPECT_EQ(c.conditions.back(), Condition::kTeacherUniform);
  EXPECT_EQ(c.teacher->sources, 2);
  EXPECT_EQ(c.teacher->window, 10);
  EXPECT_EQ(c.teacher->epsilon, 0.5);
  EXPECT_EQ(c.teacher->cap, 30000);
  for (const char* bad : {"teacher: {sources: 0}", "teacher: {window: 1}", "teacher: {epsilon: 2}",
                          "teacher: {cap: -1}", "teacher: {m: 3}", "teacher: 3"}) {
    const std::string m = refusal(std::string(kConfig) + bad + "\n");
    EXPECT_NE(m.find("teacher"), std::string::npos) << bad << ": " << m;
  }
}

}  // namespace
}  // namespace lfgen::experiment
