// The algorithm registry and its baseline entry, random.
#include "rl/algorithm.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "base/error.h"
#include "env/registry.h"
#include "env/space.h"
#include "rl/agent.h"
#include "rl/config.h"
#include "rl/ppo_config.h"
#include "rl/random_config.h"

namespace lfgen::rl {
namespace {

TEST(AlgorithmRegistry, ListsEveryAlgorithmInOrderAndRefusesOthersNamingThem) {
  EXPECT_EQ(algorithm_names(), "ppo, reinforce, her, random");
  EXPECT_EQ(algorithm("her").name, "her");
  EXPECT_TRUE(algorithm("her").goal_env);
  EXPECT_FALSE(algorithm("reinforce").box_actions);
  try {
    algorithm("sarsa");
    FAIL() << "sarsa was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "unknown algorithm 'sarsa': valid ones are ppo, reinforce, her, random");
  }
  EXPECT_THROW(AgentConfig::defaults("sarsa", oomdp::Fidelity::kLow), Error);
}

TEST(AlgorithmRegistry, ConfigJsonHoldsAnAlgorithmsSectionOnlyForItsRunsOrWhenSet) {
  AgentConfig ppo;
  const Json j = ppo;
  EXPECT_FALSE(j.contains("random"));
  EXPECT_TRUE(j.contains("ppo") && j.contains("reinforce"));  // always written (old runs)
  AgentConfig random = AgentConfig::defaults("random", oomdp::Fidelity::kHigh);
  const Json r = random;
  EXPECT_EQ(r["algo"], "random");
  EXPECT_EQ(r["random"], Json::parse(R"({"num_envs": 8})"));
  EXPECT_EQ(agent_config_from_json(r), random);
  random.section<RandomConfig>().num_envs = 2;
  EXPECT_EQ(agent_config_from_json(Json(random)), random);
  EXPECT_NE(agent_config_from_json(Json(random)),
            AgentConfig::defaults("random", oomdp::Fidelity::kHigh));
}

AgentConfig random_config(int num_envs) {
  AgentConfig c;
  c.algo = "random";
  c.section<RandomConfig>().num_envs = num_envs;
  return c;
}

TEST(RandomAgent, DrawsWithinTheBoundsFromItsSeedAndItsStateRestoresTheStream) {
  const auto obs = env::Space::box({2}, -1.0F, 1.0F);
  const auto box =
      env::Space::box({3}, std::vector<float>{-1, 0, 2}, std::vector<float>{1, 0.5F, 4});
  auto a = make_agent(random_config(2), obs, box, 7);
  auto b = make_agent(random_config(2), obs, box, 7);
  auto c = make_agent(random_config(2), obs, box, 8);
  std::vector<float> o(4, 0.0F), xa(6), xb(6), xc(6);
  a->act(o, xa, true);
  b->act(o, xb, false);
  c->act(o, xc, true);
  EXPECT_EQ(xa, xb);
  EXPECT_NE(xa, xc);
  for (int r = 0; r < 2; ++r) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_GE(xa[3 * r + i], box.low()[i]);
      EXPECT_LE(xa[3 * r + i], box.high()[i]);
    }
  }
  const std::string state = a->save_state();
  a->act(o, xa, true);
  b->load_state(state);
  b->act(o, xb, true);
  EXPECT_EQ(xa, xb);
  EXPECT_TRUE(a->flat_parameters().empty());
  auto other = make_agent(random_config(2), obs, env::Space::discrete(4), 7);
  EXPECT_THROW(other->load_state(state), Error);
  std::vector<float> d(2);
  other->act(o, d, true);
  for (float x : d) EXPECT_TRUE(x == 0 || x == 1 || x == 2 || x == 3);
  EXPECT_THROW(make_agent(random_config(2), obs, env::Space::box({1}, -INFINITY, 1.0F), 0), Error);
}

}  // namespace
}  // namespace lfgen::rl
