// Learning checks: PPO on a Box task and on the small crafter LF task, REINFORCE on the latter.
#include <gtest/gtest.h>

#include <chrono>

#include "env/registry.h"
#include "rl/agent.h"
#include "rl/ppo_config.h"
#include "rl/test_envs_test.h"
#include "rl/train.h"

namespace lfgen::rl {
namespace {

std::unique_ptr<Agent> agent_for(const AgentConfig& c, const std::string& env_name,
                                 const oomdp::Task& task, std::uint64_t seed) {
  auto e = env::make_env(env_name, task);
  return make_agent(c, e->observation_space(), e->action_space(), seed);
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

TEST(Learn, PpoContinuousPointReachesGoal) {
  testing::register_test_envs();
  AgentConfig c;
  c.section<PpoConfig>().num_envs = 16;
  c.section<PpoConfig>().rollout_steps = 64;
  c.section<PpoConfig>().entropy_coef = 0.0;
  auto agent = agent_for(c, "rl_point", oomdp::Task{}, 1);
  // Success > 0.9 comes within ~20k steps; train on to 150k for a precise deterministic policy
  // (the criterion's threshold above 1 never holds).
  StopCriterion stop;
  stop.threshold = 1.0;
  long long first_90 = -1;
  long long wins_in_row = 0;
  RunOptions run;
  run.seed = 2;
  run.on_episode = [&](const EpisodeRecord& e) {
    wins_in_row = e.success ? wins_in_row + 1 : 0;
    if (first_90 < 0 && wins_in_row >= 40) first_90 = e.global_step;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = train(*agent, {train_task({"rl_point", oomdp::Task{}, {}})}, stop, 150'000, run);
  std::printf("point: 40 successes in a row after %lld steps, %.1f s\n", first_90,
              seconds_since(t0));
  EXPECT_GT(first_90, 0);
  EXPECT_GT(r.final_success_rate, 0.95);
  // The deterministic policy (the mean) reaches the goal too.
  auto e = env::make_env("rl_point", oomdp::Task{});
  int wins = 0;
  std::vector<float> obs(4), act(2);
  for (int ep = 0; ep < 50; ++ep) {
    e->reset(1000 + ep, obs);
    for (int t = 0; t < e->max_episode_steps(); ++t) {
      agent->act(obs, act, true);
      const auto s = e->step(act, obs);
      if (s.done()) {
        wins += s.success;
        break;
      }
    }
  }
  EXPECT_GE(wins, 45);
}

TEST(Learn, PpoLearnsSmallCrafterNavigate) {
  const auto task = testing::small_navigate_task();
  AgentConfig c;  // the default PPO config
  auto agent = agent_for(c, "crafter_grid", task, 7);
  StopCriterion stop;
  stop.threshold = 0.9;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r =
      train(*agent, {train_task({"crafter_grid", task, {}})}, stop, 300'000, {.seed = 3});
  std::printf("ppo navigate 6x6: steps to threshold %lld, %.1f s\n",
              r.tasks[0].steps_to_threshold.value_or(-1), seconds_since(t0));
  ASSERT_TRUE(r.tasks[0].steps_to_threshold.has_value());
  EXPECT_LE(*r.tasks[0].steps_to_threshold, 300'000);
  EXPECT_GT(r.final_success_rate, 0.9);
}

TEST(Learn, PpoSharedTrunkTanhValueClipLearnsSmallCrafterNavigate) {
  const auto task = testing::small_navigate_task();
  AgentConfig c;
  c.section<PpoConfig>().shared_network = true;
  c.section<PpoConfig>().activation = Activation::kTanh;
  c.section<PpoConfig>().value_clip = 0.2;
  c.section<PpoConfig>().linear_lr_decay = true;
  auto agent = agent_for(c, "crafter_grid", task, 8);
  StopCriterion stop;
  stop.threshold = 0.9;
  const auto r =
      train(*agent, {train_task({"crafter_grid", task, {}})}, stop, 300'000, {.seed = 4});
  std::printf("ppo (shared, tanh, value clip) navigate 6x6: steps to threshold %lld\n",
              r.tasks[0].steps_to_threshold.value_or(-1));
  ASSERT_TRUE(r.tasks[0].steps_to_threshold.has_value());
}

TEST(Learn, ReinforceLearnsSmallCrafterNavigate) {
  const auto task = testing::small_navigate_task();
  auto c = AgentConfig::defaults("reinforce", oomdp::Fidelity::kLow);
  auto agent = agent_for(c, "crafter_grid", task, 7);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = train(*agent, {train_task({"crafter_grid", task, {}})}, StopCriterion{}, 3'000'000,
                       {.seed = 3});
  std::printf("reinforce navigate 6x6: steps to threshold %lld, %.1f s\n",
              r.tasks[0].steps_to_threshold.value_or(-1), seconds_since(t0));
  ASSERT_TRUE(r.tasks[0].steps_to_threshold.has_value());
  EXPECT_GT(r.final_success_rate, 0.85);
}

}  // namespace
}  // namespace lfgen::rl
