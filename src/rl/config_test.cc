#include "rl/config.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "rl/ppo_config.h"
#include "rl/random_config.h"
#include "rl/reinforce_config.h"

namespace lfgen::rl {
namespace {

// What parse_agent_file says of `text`: its refusal, or "(accepted)".
std::string refusal(const std::string& text) {
  try {
    parse_agent_file(text, AgentFile{}, "agent.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(AgentConfig, DefaultsPerFidelity) {
  const auto lf = AgentConfig::defaults("reinforce", oomdp::Fidelity::kLow);
  const auto hf = AgentConfig::defaults("reinforce", oomdp::Fidelity::kHigh);
  EXPECT_EQ(lf.section<ReinforceConfig>().hidden, std::vector<int>{10});
  EXPECT_EQ(hf.section<ReinforceConfig>().hidden, std::vector<int>{16});
  EXPECT_DOUBLE_EQ(lf.section<ReinforceConfig>().gamma, 0.95);
  EXPECT_DOUBLE_EQ(hf.section<ReinforceConfig>().gamma, 0.995);
  EXPECT_DOUBLE_EQ(lf.section<ReinforceConfig>().learning_rate, 1e-3);
  EXPECT_DOUBLE_EQ(lf.section<ReinforceConfig>().rmsprop_alpha, 0.99);
  EXPECT_DOUBLE_EQ(lf.section<ReinforceConfig>().epsilon, 0.1);
  EXPECT_EQ(StopCriterion::defaults(oomdp::Fidelity::kLow).min_episodes, 30);
  EXPECT_EQ(StopCriterion::defaults(oomdp::Fidelity::kHigh).min_episodes, 40);
}

TEST(AgentConfig, YamlOverridesOnlyWhatItSays) {
  AgentFile base;
  base.agent = AgentConfig::defaults("ppo", oomdp::Fidelity::kHigh);
  const auto f = parse_agent_file(
      "threads: 2\nppo: {epochs: 3, hidden: [32, 16], activation: tanh}\n"
      "stop: {threshold: 0.9, windows: [20], min_mean_return: 5}\ncheckpoint_every: 5000\n",
      base);
  EXPECT_EQ(f.agent.threads, 2);
  EXPECT_EQ(f.agent.section<PpoConfig>().epochs, 3);
  EXPECT_EQ(f.agent.section<PpoConfig>().hidden, (std::vector<int>{32, 16}));
  EXPECT_EQ(f.agent.section<PpoConfig>().activation, Activation::kTanh);
  EXPECT_DOUBLE_EQ(f.agent.section<PpoConfig>().gamma, 0.995);  // the HF default stays
  EXPECT_DOUBLE_EQ(f.stop.threshold, 0.9);
  EXPECT_EQ(f.stop.windows, std::vector<int>{20});
  EXPECT_EQ(f.stop.min_mean_return, 5.0);
  EXPECT_EQ(f.checkpoint_every, 5000);
}

TEST(AgentConfig, YamlRefusesUnknownKeysAndBadValues) {
  try {
    parse_agent_file("ppo:\n  epocs: 3\n", AgentFile{}, "agent.yaml");
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("agent.yaml:2"), std::string::npos) << m;
    EXPECT_NE(m.find("epocs"), std::string::npos) << m;
    EXPECT_NE(m.find("epochs"), std::string::npos) << m;  // lists the valid keys
  }
  // A key given twice (yaml-cpp would keep both, and one of them would silently win).
  for (const char* twice : {"ppo: {learning_rate: 0.001, learning_rate: 0.5}\n",
                            "ppo: {learning_rate: 0.001}\nppo: {epochs: 3}\n"}) {
    try {
      parse_agent_file(twice, AgentFile{}, "agent.yaml");
      ADD_FAILURE() << twice;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("given twice; give it once"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(parse_agent_file("ppo: {epochs: many}\n", AgentFile{}), Error);
  EXPECT_THROW(parse_agent_file("ppo: {epochs: 0}\n", AgentFile{}), Error);
  EXPECT_THROW(parse_agent_file("reinforce: {epsilon: 2}\n", AgentFile{}), Error);
  EXPECT_THROW(parse_agent_file("ppo: {activation: sigmoid}\n", AgentFile{}), Error);
  EXPECT_THROW(parse_agent_file("speed: 3\n", AgentFile{}), Error);
  EXPECT_THROW(parse_agent_file("ppo: [1, 2\n", AgentFile{}), Error);
  // minibatches must divide num_envs * rollout_steps, else samples would be dropped each epoch.
  try {
    parse_agent_file("ppo: {num_envs: 10, rollout_steps: 10, minibatches: 3}\n", AgentFile{});
    FAIL() << "a minibatch count that does not divide the batch was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("divide"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(
      parse_agent_file("ppo: {num_envs: 10, rollout_steps: 10, minibatches: 4}\n", AgentFile{}));
}

TEST(AgentConfig, JsonRoundTrip) {
  AgentConfig c = AgentConfig::defaults("reinforce", oomdp::Fidelity::kHigh);
  c.section<PpoConfig>().hidden = {7};
  c.section<PpoConfig>().linear_lr_decay = true;
  c.threads = 3;
  const Json j = c;
  EXPECT_EQ(agent_config_from_json(j), c);
  StopCriterion s;
  s.min_mean_return = -3.5;
  EXPECT_EQ(stop_criterion_from_json(Json(s)), s);
  EXPECT_THROW(agent_config_from_json(Json::parse(R"({"ppo": {"nope": 1}})")), Error);
}

TEST(AgentConfig, YamlRefusesPastTheLimits) {
  // Each would need gigabytes (or overflow an int) before the first step.
  EXPECT_NE(refusal("ppo: {num_envs: 100000}\n").find("ppo.num_envs = 100000 is more than"),
            std::string::npos);
  EXPECT_NE(refusal("ppo: {num_envs: 4096, rollout_steps: 1000000}\n")
                .find("num_envs x ppo.rollout_steps"),
            std::string::npos);
  EXPECT_NE(refusal("ppo: {hidden: [100000]}\n").find("ppo.hidden = 100000"), std::string::npos);
  EXPECT_NE(refusal("ppo: {hidden: [8, 8, 8, 8, 8, 8, 8, 8, 8]}\n").find("(layers)"),
            std::string::npos);
  EXPECT_NE(refusal("reinforce: {batch_episodes: 1000000}\n").find("reinforce.batch_episodes"),
            std::string::npos);
  EXPECT_NE(refusal("threads: 100000\n").find("threads = 100000"), std::string::npos);
  EXPECT_NE(refusal("stop: {windows: [1000000000]}\n").find("stop.windows"), std::string::npos);
  EXPECT_NE(refusal("ppo: {num_envs: 99999999999}\n").find("ppo.num_envs: must be an integer in"),
            std::string::npos);
  EXPECT_NE(refusal("ppo: {gamma: 1.5}\n").find("ppo.gamma = 1.5 must be in [0, 1]"),
            std::string::npos);
  EXPECT_NE(refusal("ppo: {learning_rate: 0}\n").find("must be in (0, 1]"), std::string::npos);
  EXPECT_NE(refusal("stop: {threshold: 2}\n").find("stop.threshold"), std::string::npos);
  // What the user wrote is quoted safely, and bytes that are not UTF-8 are refused.
  EXPECT_NE(refusal("ppo: {epo\x01"
                    "chs: 3}\n")
                .find("ppo.epo\\x01chs: unknown key"),
            std::string::npos);
  EXPECT_NE(refusal("ppo: {activation: \"re\x1blu\"}\n").find("'re\\x1blu'"), std::string::npos);
  EXPECT_NE(refusal("threads: 1\xff\n").find("byte 0xff is not UTF-8"), std::string::npos);
  // The defaults and the shipped fuzz seed (every key) are within the limits.
  EXPECT_EQ(refusal("threads: 1\n"), "(accepted)");
}

TEST(StopCriterion, ReferenceRule) {
  StopCriterion s;  // >= 30 episodes, > 0.85 over the last 10 and the last 40
  std::vector<unsigned char> wins(29, 1);
  std::vector<double> ret(29, 0.0);
  EXPECT_FALSE(s.holds(29, wins, ret));
  wins.push_back(1);
  ret.push_back(0.0);
  EXPECT_TRUE(s.holds(30, wins, ret));
  // 40 episodes, 6 failures early: 34/40 = 0.85 is not above 0.85.
  std::vector<unsigned char> w40(40, 1);
  for (int i = 0; i < 6; ++i) w40[i] = 0;
  std::vector<double> r40(40, 0.0);
  EXPECT_FALSE(s.holds(40, w40, r40));
  w40[0] = 1;  // 35/40
  EXPECT_TRUE(s.holds(40, w40, r40));
  w40[39] = 0;
  w40[38] = 0;  // last 10: 8/10
  EXPECT_FALSE(s.holds(40, w40, r40));
  s = StopCriterion{};
  s.min_mean_return = 1.0;
  std::vector<unsigned char> all(40, 1);
  EXPECT_FALSE(s.holds(40, all, r40));
  EXPECT_TRUE(s.holds(40, all, std::vector<double>(40, 2.0)));
}

TEST(StopCriterion, AnEvaluationSourceIsReadCheckedAndWrittenOnlyWhenUsed) {
  const auto f = parse_agent_file(
      "stop: {source: evaluation, eval_every: 5000, eval_episodes: 16, eval_policy: stochastic, "
      "threshold: 0.5}\n",
      AgentFile{});
  EXPECT_TRUE(f.stop.on_evaluation());
  EXPECT_EQ(f.stop.eval_every, 5000);
  EXPECT_EQ(f.stop.eval_episodes, 16);
  EXPECT_EQ(f.stop.eval_policy, EvalPolicy::kStochastic);
  EXPECT_TRUE(f.stop.holds_for_evaluation(0.6, 0.0));   // reads the stochastic policy
  EXPECT_FALSE(f.stop.holds_for_evaluation(0.5, 1.0));  // strictly above
  EXPECT_EQ(stop_criterion_from_json(Json(f.stop)), f.stop);
  StopCriterion greedy = f.stop;
  greedy.eval_policy = EvalPolicy::kGreedy;
  EXPECT_TRUE(greedy.holds_for_evaluation(0.0, 0.6));
  EXPECT_FALSE(greedy.holds_for_evaluation(0.9, 0.5));
  // An episode criterion's JSON is what it was before the source existed (run folders and
  // summaries of earlier runs compare equal).
  EXPECT_EQ(Json(StopCriterion{}).dump(),
            R"({"min_episodes":30,"windows":[10,40],"threshold":0.85,"min_mean_return":null})");
  EXPECT_NE(refusal("stop: {source: evaluations}\n").find("valid ones are episodes, evaluation"),
            std::string::npos);
  EXPECT_NE(refusal("stop: {eval_policy: best}\n").find("valid ones are greedy, stochastic"),
            std::string::npos);
  EXPECT_NE(refusal("stop: {eval_every: 0}\n").find("stop.eval_every must be positive"),
            std::string::npos);
  EXPECT_NE(refusal("stop: {eval_episodes: 1000000}\n").find("stop.eval_episodes"),
            std::string::npos);
}

TEST(AlgorithmRegistry, EverySectionIsReadFromAnAgentFileAndCheckedByItsTable) {
  const auto f = parse_agent_file("random: {num_envs: 3}\nppo: {epochs: 2}", AgentFile{});
  EXPECT_EQ(f.agent.section<RandomConfig>().num_envs, 3);
  EXPECT_EQ(f.agent.section<PpoConfig>().epochs, 2);
  EXPECT_NE(refusal("random: {num_envs: 0}").find("agent.yaml: random.num_envs must be positive"),
            std::string::npos);
  EXPECT_NE(refusal("random: {num_envs: 5000}").find("random.num_envs = 5000 is more than"),
            std::string::npos);
  EXPECT_NE(refusal("random: {steps: 1}")
                .find("agent.yaml:1: random.steps: unknown key; valid keys here: num_envs"),
            std::string::npos);
  EXPECT_NE(
      refusal("sarsa: {}")
          .find("sarsa: unknown key; valid keys here: threads, ppo, reinforce, her, random, stop, "
                "checkpoint_every"),
      std::string::npos);
}

}  // namespace
}  // namespace lfgen::rl
