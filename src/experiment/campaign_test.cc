// The campaign's shared parts: one stage parse for every kind, runs spread over ranks, records
// that cross between ranks unchanged.
#include "experiment/campaign.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "experiment/config_yaml.h"

namespace lfgen::experiment {
namespace {

std::string stage_refusal(const std::string& yaml, const StageKeys& has) {
  try {
    config_yaml::read_stage("x.yaml", YAML::Load(yaml)["hf"], "hf", has);
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(CampaignTest, OneStageParseServesEveryKindsKeys) {
  // The fidelity report's keys, in its order.
  EXPECT_EQ(stage_refusal("hf: {beam: 1}", {.steps = true}),
            "x.yaml:1: hf.beam: unknown key; valid keys here: algo, agent, steps, source_steps");
  // The experiment's HF stage.
  EXPECT_EQ(stage_refusal("hf: {steps: 1}", {.target_steps = true, .eval = true}),
            "x.yaml:1: hf.steps: unknown key; valid keys here: algo, agent, source_steps, "
            "target_steps, eval, stop_at_threshold");
  // One algorithm check, by the trainer's parser.
  EXPECT_NE(stage_refusal("hf: {algo: ddpg}", {}).find("x.yaml:1: hf.algo: 'ddpg' is unknown"),
            std::string::npos);
  const StageConfig s = config_yaml::read_stage(
      "x.yaml", YAML::Load("hf: {algo: her, steps: 5, source_steps: 3}")["hf"], "hf",
      {.steps = true});
  EXPECT_EQ(s.algo, "her");
  EXPECT_EQ(s.to_json().dump(), R"({"algo":"her","agent":"","steps":5,"source_steps":3})");
}

// One rank of several, alone: its all_gather returns its own items.
class RankComm : public Comm {
 public:
  RankComm(int rank, int size) : rank_(rank), size_(size) {}
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<std::string> all_gather(const std::vector<std::string>& mine) override {
    return mine;
  }

 private:
  int rank_, size_;
};

TEST(CampaignTest, RunKGoesToRankKModRanks) {
  for (int rank = 0; rank < 2; ++rank) {
    RankComm comm(rank, 2);
    Campaign c({"", 2, true}, comm);
    const auto items = c.spread(5, 2, [](int k) { return std::to_string(k); });
    const std::vector<std::string> expected =
        rank == 0 ? std::vector<std::string>{"0", "2", "4"} : std::vector<std::string>{"1", "3"};
    EXPECT_EQ(items, expected);
  }
}

TEST(CampaignTest, RecordsCrossRanksUnchanged) {
  RunRecord r;
  r.key = Json{{"condition", "scratch"}, {"seed", 3}};
  r.offset = 7;
  r.budget = 100;
  r.curve = {{10, true, 1.5, 4}, {20, false, -0.25, 9}};
  r.evals = {{0, 0.125, 0.5, 1.0, 2.0}};
  r.train_result.tasks = {{"a", 7, 2, std::nullopt, 0.0}, {"b", 100, 9, 20, 0.5}};
  r.train_result.total_steps = 107;
  r.train_result.wall_seconds = 1.0 / 3.0;
  const RunRecord back = RunRecord::from_json(Json::parse(r.to_json().dump()));
  EXPECT_EQ(back.to_json(), r.to_json());
  EXPECT_EQ(back.train_result.tasks, r.train_result.tasks);
  EXPECT_EQ(back.train_result.wall_seconds, r.train_result.wall_seconds);
}

}  // namespace
}  // namespace lfgen::experiment
