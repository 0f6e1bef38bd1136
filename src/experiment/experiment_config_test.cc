#include "experiment/experiment_config.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"

namespace lfgen::experiment {
namespace {

std::string write_config(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() /
                 (name + "_" + std::to_string(static_cast<long>(getpid())) + ".yaml");
  std::ofstream(p) << text;
  return p.string();
}

const char* kBase = "spec: crafter.yaml\nconditions: [scratch]\n";

TEST(ExperimentConfig, HfEvaluationAndThresholdKeys) {
  const auto c = load_experiment_config(write_config(
      "exp_eval", std::string(kBase) + "hf: {target_steps: 1000, stop_at_threshold: true, "
                                       "eval: {every: 100, episodes: 8}}\n"));
  EXPECT_TRUE(c.hf.stop_at_threshold);
  EXPECT_EQ(c.hf.eval_every, 100);
  EXPECT_EQ(c.hf.eval_episodes, 8);
  const auto d = load_experiment_config(write_config("exp_default", kBase));
  EXPECT_FALSE(d.hf.stop_at_threshold);  // the target trains on to the horizon by default
  EXPECT_FALSE(d.hf.eval_every.has_value());
}

TEST(ExperimentConfig, RefusesBadEvaluationKeys) {
  for (const char* bad :
       {"hf: {eval: {evry: 100}}\n", "hf: {eval: {every: 0}}\n", "hf: {eval: {episodes: 100000}}\n",
        "hf: {stop_at_threshold: maybe}\n", "lf: {eval: {every: 100}}\n"}) {
    EXPECT_THROW(load_experiment_config(write_config("exp_bad", std::string(kBase) + bad)), Error)
        << bad;
  }
}

}  // namespace
}  // namespace lfgen::experiment
