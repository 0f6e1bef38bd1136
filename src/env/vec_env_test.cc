#include "env/vec_env.h"

#include <gtest/gtest.h>

#include <functional>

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

std::vector<std::unique_ptr<Env>> grid_envs(int n, int max_steps = 10,
                                            const oomdp::Task& task = grid_task()) {
  std::vector<std::unique_ptr<Env>> envs;
  EnvOptions o;
  o.values["max_steps"] = max_steps;
  for (int i = 0; i < n; ++i) envs.push_back(make_env("crafter_grid", task, o));
  return envs;
}

// The envs of a batch seeded `seed`, each stepped alone: env i's episode k is seeded
// derive_seed(derive_seed(seed, i), k), as VecEnv seeds them.
struct Singles {
  Singles(std::vector<std::unique_ptr<Env>> e, std::uint64_t s)
      : envs(std::move(e)),
        seed(s),
        obs(envs.size(), std::vector<float>(35)),
        episode(envs.size(), 0) {
    for (std::size_t i = 0; i < envs.size(); ++i) {
      envs[i]->reset(derive_seed(derive_seed(seed, i), 0), obs[i]);
    }
  }
  StepResult step(std::size_t i, float action) {
    const float a[1] = {action};
    return envs[i]->step(a, obs[i]);
  }
  void next_episode(std::size_t i) {
    envs[i]->reset(derive_seed(derive_seed(seed, i), ++episode[i]), obs[i]);
  }
  bool row_is(std::size_t i, std::span<const float> rows) const {
    return std::equal(obs[i].begin(), obs[i].end(), rows.begin() + 35 * i);
  }

  std::vector<std::unique_ptr<Env>> envs;
  std::uint64_t seed;
  std::vector<std::vector<float>> obs;
  std::vector<std::uint64_t> episode;
};

// Steps `vec` and its envs stepped alone (`ref`) with the same random actions, `steps` times,
// checking that every row agrees: reward, flags, success, final and next observation.
// after_step runs after each step. Returns the successes seen.
int step_alike(
    VecEnv& vec, Singles& ref, std::uint64_t action_seed, int steps,
    const std::function<void()>& after_step = [] {}) {
  Rng rng(action_seed);
  std::vector<float> actions(ref.envs.size());
  int successes = 0;
  for (int t = 0; t < steps; ++t) {
    for (auto& a : actions) a = static_cast<float>(rng.below(5));
    vec.step(actions);
    for (std::size_t i = 0; i < actions.size(); ++i) {
      const StepResult r = ref.step(i, actions[i]);
      EXPECT_EQ(vec.rewards()[i], r.reward);
      EXPECT_EQ(bool(vec.terminated()[i]), r.terminated);
      EXPECT_EQ(bool(vec.truncated()[i]), r.truncated);
      EXPECT_EQ(bool(vec.successes()[i]), r.success) << "step " << t << " env " << i;
      successes += r.success;
      if (r.done()) {
        // The final observation is kept; the row holds the next episode's first one.
        EXPECT_TRUE(ref.row_is(i, vec.final_observations()));
        ref.next_episode(i);
      }
      EXPECT_TRUE(ref.row_is(i, vec.observations()));
    }
    after_step();
  }
  return successes;
}

TEST(VecEnv, RowsMatchSingleEnvsSeededByDeriveSeed) {
  VecEnv vec(grid_envs(4), 99);
  EXPECT_EQ(vec.num_envs(), 4);
  EXPECT_EQ(vec.obs_dim(), 35);
  EXPECT_EQ(vec.action_dim(), 1);
  Singles ref(grid_envs(4), 99);
  int finished = 0;
  step_alike(vec, ref, 1, 35, [&] {
    for (const auto& s : vec.finished()) {
      EXPECT_EQ(s.length, 10);  // max_steps 10; the random policy does not craft in 10 steps
      EXPECT_EQ(s.success, false);
      EXPECT_DOUBLE_EQ(s.episode_return, -10.0);
      ++finished;
    }
  });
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

TEST(VecEnv, StartNextEpisodesContinuesEachEnvsStreamOfEpisodes) {
  VecEnv a(grid_envs(3, 4), 5), again(grid_envs(3, 4), 5);
  std::vector<float> actions(3, 1.0F);
  for (int t = 0; t < 5; ++t) a.step(actions);  // every env ended episode 0 at step 4
  a.start_next_episodes();                      // ends episode 1 early, starts episode 2
  EXPECT_TRUE(a.finished().empty());
  EXPECT_EQ(a.terminated()[0] + a.truncated()[0] + a.successes()[0], 0);
  Singles ref(grid_envs(3, 4), 5);
  for (std::size_t i = 0; i < 3; ++i) ref.next_episode(i);
  // Not the batch's first episodes again (what reset(seed) gives).
  EXPECT_FALSE(
      std::equal(a.observations().begin(), a.observations().end(), again.observations().begin()));
  again.start_next_episodes();  // episode 0 -> 1: the same streams, one episode on
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(ref.row_is(i, again.observations())) << i;
  for (std::size_t i = 0; i < 3; ++i) {
    ref.next_episode(i);
    EXPECT_TRUE(ref.row_is(i, a.observations())) << i;
  }
}

TEST(VecEnv, SuccessesAreEachEnvsStepSuccess) {
  // Navigate to the one tree of a small arena: a random walk faces it now and then.
  const oomdp::Task task("navigate", {{"arena", "wall", {{"width", 5.0}, {"height", 5.0}}},
                                      {"trees", "tree", {{"count", 1.0}}}});
  VecEnv vec(grid_envs(4, 30, task), 3);
  Singles ref(grid_envs(4, 30, task), 3);
  EXPECT_GT(step_alike(vec, ref, 2, 300), 0);
  vec.reset(3);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(vec.successes()[i], 0);
}

TEST(VecEnv, RestoreEnvPutsACopyWhereTheBatchStands) {
  // Steps with different actions per env, past episode ends, keeping each env's current
  // episode's actions as lfgen.VectorEnv's pickling does; a batch built with the same seed and
  // restored env by env then steps exactly as the original does.
  VecEnv a(grid_envs(3, 7), 11);
  Rng rng(4);
  std::vector<float> actions(3);
  std::vector<std::vector<float>> episode(3);
  for (int t = 0; t < 17; ++t) {
    for (auto& x : actions) x = static_cast<float>(rng.below(5));
    a.step(actions);
    for (std::size_t i = 0; i < 3; ++i) {
      if (a.terminated()[i] || a.truncated()[i]) {
        episode[i].clear();
      } else {
        episode[i].push_back(actions[i]);
      }
    }
  }
  VecEnv b(grid_envs(3, 7), a.seed());
  for (int i = 0; i < 3; ++i) b.restore_env(i, a.episode_index(i), episode[i]);
  b.set_total_steps(a.total_steps());
  EXPECT_TRUE(
      std::equal(a.observations().begin(), a.observations().end(), b.observations().begin()));
  EXPECT_EQ(a.episode_index(0), 2U);  // 17 steps of 7-step episodes: the third one
  for (int t = 0; t < 20; ++t) {
    for (auto& x : actions) x = static_cast<float>(rng.below(5));
    a.step(actions);
    b.step(actions);
    ASSERT_TRUE(
        std::equal(a.observations().begin(), a.observations().end(), b.observations().begin()))
        << "step " << t;
    ASSERT_EQ(a.finished().size(), b.finished().size());
    for (std::size_t k = 0; k < a.finished().size(); ++k) {
      EXPECT_EQ(a.finished()[k].length, b.finished()[k].length);
      EXPECT_EQ(a.finished()[k].episode_return, b.finished()[k].episode_return);
    }
  }
  EXPECT_EQ(a.total_steps(), b.total_steps());
  // Actions that end the episode are not an episode's steps so far.
  const std::vector<float> eight(8, 1.0F);
  EXPECT_THROW(b.restore_env(0, 0, eight), Error);
  EXPECT_THROW(b.restore_env(3, 0, {}), Error);
}

}  // namespace
}  // namespace lfgen::env
