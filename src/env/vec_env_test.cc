#include "env/vec_env.h"

#include <gtest/gtest.h>

#include "base/error.h"
#include "base/random.h"
#include "env/registry.h"
#include "oomdp/task.h"

namespace lfgen::env {
namespace {

oomdp::Task grid_task(double size = 6) {
  return oomdp::Task("craft", {{"arena", "wall", {{"width", size}, {"height", size}}},
                               {"trees", "tree", {{"count", 2.0}}},
                               {"rocks", "rock", {{"count", 1.0}}},
                               {"table", "crafting_table", {{"count", 1.0}}}});
}

std::vector<std::unique_ptr<Env>> grid_envs(int n, int max_steps = 10) {
  std::vector<std::unique_ptr<Env>> envs;
  EnvOptions o;
  o.values["max_steps"] = max_steps;
  for (int i = 0; i < n; ++i) envs.push_back(make_env("crafter_grid", grid_task(), o));
  return envs;
}

TEST(VecEnv, RowsMatchSingleEnvsSeededByDeriveSeed) {
  VecEnv vec(grid_envs(4), 99);
  EXPECT_EQ(vec.num_envs(), 4);
  EXPECT_EQ(vec.obs_dim(), 35);
  EXPECT_EQ(vec.action_dim(), 1);
  // Reference: env i alone, episode k seeded derive_seed(derive_seed(99, i), k).
  auto ref = grid_envs(4);
  std::vector<std::vector<float>> obs(4, std::vector<float>(35));
  std::vector<std::uint64_t> episode(4, 0);
  for (int i = 0; i < 4; ++i) ref[i]->reset(derive_seed(derive_seed(99, i), 0), obs[i]);
  Rng rng(1);
  std::vector<float> actions(4);
  int finished = 0;
  for (int t = 0; t < 35; ++t) {
    for (auto& a : actions) a = static_cast<float>(rng.below(5));
    vec.step(actions);
    for (int i = 0; i < 4; ++i) {
      const float a[1] = {actions[i]};
      const StepResult r = ref[i]->step(a, obs[i]);
      EXPECT_EQ(vec.rewards()[i], r.reward);
      EXPECT_EQ(bool(vec.terminated()[i]), r.terminated);
      EXPECT_EQ(bool(vec.truncated()[i]), r.truncated);
      if (r.done()) {
        // The final observation is kept; the row holds the next episode's first one.
        EXPECT_TRUE(
            std::equal(obs[i].begin(), obs[i].end(), vec.final_observations().begin() + 35 * i));
        ref[i]->reset(derive_seed(derive_seed(99, i), ++episode[i]), obs[i]);
      }
      EXPECT_TRUE(std::equal(obs[i].begin(), obs[i].end(), vec.observations().begin() + 35 * i));
    }
    for (const auto& s : vec.finished()) {
      EXPECT_EQ(s.length, 10);  // max_steps 10; the random policy does not craft in 10 steps
      EXPECT_EQ(s.success, false);
      EXPECT_DOUBLE_EQ(s.episode_return, -10.0);
      ++finished;
    }
  }
  EXPECT_EQ(finished, 4 * 3);  // 35 steps: episodes end at 10, 20, 30
  EXPECT_EQ(vec.total_steps(), 4 * 35);
}

TEST(VecEnv, RefusesMismatchedSpacesAndBadActionBuffers) {
  auto envs = grid_envs(1);
  oomdp::Task hf("craft", {{"arena", "wall", {{"width", 3.0}, {"height", 3.0}}}});
  envs.push_back(make_env("crafter_turtlebot", hf));
  EXPECT_THROW(VecEnv(std::move(envs), 0), Error);
  EXPECT_THROW(VecEnv({}, 0), Error);
  VecEnv vec(grid_envs(2), 0);
  std::vector<float> three(3, 0.0F);
  EXPECT_THROW(vec.step(three), Error);
  std::vector<float> bad = {0.0F, 7.0F};
  EXPECT_THROW(vec.step(bad), Error);
}

TEST(VecEnv, SameSeedSameBatch) {
  VecEnv a(grid_envs(8, 100), 5), b(grid_envs(8, 100), 5), c(grid_envs(8, 100), 6);
  EXPECT_TRUE(
      std::equal(a.observations().begin(), a.observations().end(), b.observations().begin()));
  EXPECT_FALSE(
      std::equal(a.observations().begin(), a.observations().end(), c.observations().begin()));
}

TEST(VecEnv, ResetWithASeedStartsAsAFreshBatchOfThatSeed) {
  VecEnv a(grid_envs(3, 4), 5), fresh(grid_envs(3, 4), 8);
  std::vector<float> actions(3, 1.0F);
  for (int t = 0; t < 9; ++t) a.step(actions);  // past two episode ends
  a.reset(8);
  EXPECT_TRUE(
      std::equal(a.observations().begin(), a.observations().end(), fresh.observations().begin()));
  for (int t = 0; t < 9; ++t) {
    a.step(actions);
    fresh.step(actions);
    ASSERT_TRUE(
        std::equal(a.observations().begin(), a.observations().end(), fresh.observations().begin()))
        << "step " << t;
    EXPECT_EQ(a.finished().size(), fresh.finished().size());
  }
}

}  // namespace
}  // namespace lfgen::env
