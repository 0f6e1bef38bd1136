// EpisodeRecord and replay_episode: what a copy of an env relies on (lfgen.Env's and
// lfgen.VectorEnv's pickling). A replayed env stands where the original does, bit for bit: its
// observation, state and layout, and what the next steps give (observation, reward, flags),
// on the registered envs of the shipped specs (their target tasks).
#include "env/episode_record.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/random.h"
#include "env/suite_cases.h"
#include "env/vec_env.h"

namespace lfgen::env {
namespace {

using testing::random_action;
using testing::SuiteCase;

// The first (target-task) case of each env that the tests replay.
std::vector<SuiteCase> replay_cases() {
  const std::vector<std::string> names = {"crafter_grid", "crafter_turtlebot", "pick_place_grid",
                                          "panda_pick_place"};
  std::vector<SuiteCase> out;
  for (const auto& c : testing::suite_cases(0)) {
    for (const auto& name : names) {
      if (c.env == name &&
          std::none_of(out.begin(), out.end(), [&](const SuiteCase& o) { return o.env == name; })) {
        out.push_back(c);
      }
    }
  }
  return out;
}

bool same_bytes(std::span<const float> a, std::span<const float> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// A step's results as bytes: reward and flags.
std::string step_bytes(const StepResult& r) {
  std::string s(reinterpret_cast<const char*>(&r.reward), sizeof r.reward);
  s += {char(r.terminated), char(r.truncated), char(r.success)};
  return s;
}

TEST(EpisodeRecord, ReplayedEnvGoesOnAsTheOriginalBitForBit) {
  const std::vector<SuiteCase> cases = replay_cases();
  ASSERT_EQ(cases.size(), 4U);
  for (const auto& c : cases) {
    SCOPED_TRACE(c.label());
    auto original = make_env(c.env, c.task, c.options);
    auto copy = make_env(c.env, c.task, c.options);
    const int dim = original->action_space().flat_size();
    std::vector<float> obs(original->observation_space().flat_size());
    std::vector<float> copy_obs(obs.size());
    Rng rng(7);
    // The copy is a used env: it has run part of another episode first.
    copy->reset(99, copy_obs);
    copy->step(random_action(copy->action_space(), rng), copy_obs);

    EpisodeRecord record(dim);
    const std::uint64_t seed = derive_seed(5, 0);
    original->reset(seed, obs);
    record.start(seed);
    // Short of the time limit, so that both can go on (an episode that ends at success is
    // replayed to its end).
    const int taken = std::min(c.steps(60), original->max_episode_steps() - 1);
    StepResult last;
    for (int t = 0; t < taken && !last.done(); ++t) {
      const auto a = random_action(original->action_space(), rng);
      last = original->step(a, obs);
      record.record(a);
    }
    ASSERT_GT(record.steps(), 0);
    const Replayed r = replay_episode(*copy, record, copy_obs);
    EXPECT_EQ(r.steps, record.steps());
    EXPECT_EQ(step_bytes(r.last), step_bytes(last));
    EXPECT_TRUE(same_bytes(obs, copy_obs));
    EXPECT_EQ(original->state_json().dump(), copy->state_json().dump());
    EXPECT_EQ(original->layout_json().dump(), copy->layout_json().dump());
    EXPECT_EQ(original->episode_steps(), copy->episode_steps());
    if (last.done()) continue;
    // Both go on alike: observation, reward and info (flags, success, state) at every step.
    for (int t = 0; t < c.steps(40); ++t) {
      const auto a = random_action(original->action_space(), rng);
      const StepResult ro = original->step(a, obs);
      const StepResult rc = copy->step(a, copy_obs);
      ASSERT_EQ(step_bytes(ro), step_bytes(rc)) << "step " << t;
      ASSERT_TRUE(same_bytes(obs, copy_obs)) << "step " << t;
      ASSERT_EQ(original->state_json().dump(), copy->state_json().dump()) << "step " << t;
      if (ro.done()) break;
    }
  }
}

TEST(EpisodeRecord, ReplayStopsAtTheEpisodesEnd) {
  const SuiteCase c = replay_cases().front();  // crafter_grid
  EnvOptions o = c.options;
  o.values["max_steps"] = 3;
  auto env = make_env(c.env, c.task, o);
  std::vector<float> obs(env->observation_space().flat_size());
  const std::vector<float> five(5, 0.0F);  // 5 one-float actions: the 3rd ends it at the latest
  const Replayed r = replay_episode(*env, 1, five, obs);
  EXPECT_LE(r.steps, 3);
  EXPECT_TRUE(r.last.done());
  const Replayed none = replay_episode(*env, 1, {}, obs);
  EXPECT_EQ(none.steps, 0);
  EXPECT_EQ(none.episode_return, 0.0);
  EXPECT_FALSE(none.last.done());
}

TEST(EpisodeRecord, RecordsAndRefusesActionsOfTheWrongSize) {
  EpisodeRecord record(2);
  record.start(3);
  record.record(std::vector<float>{1.0F, 2.0F});
  record.record(std::vector<float>{3.0F, 4.0F});
  EXPECT_EQ(record.seed(), 3U);
  EXPECT_EQ(record.steps(), 2);
  EXPECT_TRUE(same_bytes(record.actions(), std::vector<float>{1.0F, 2.0F, 3.0F, 4.0F}));
  EXPECT_THROW(record.record(std::vector<float>{1.0F}), Error);
  EXPECT_THROW(record.assign(4, std::vector<float>{1.0F, 2.0F, 3.0F}), Error);
  record.assign(4, std::vector<float>{5.0F, 6.0F});
  EXPECT_EQ(record.seed(), 4U);
  EXPECT_EQ(record.steps(), 1);
  record.start(8);
  EXPECT_EQ(record.steps(), 0);
}

TEST(EpisodeRecord, VecEnvRecordsEachEnvsCurrentEpisodeForRestoreEnv) {
  const SuiteCase c = replay_cases().front();  // crafter_grid
  EnvOptions o = c.options;
  o.values["max_steps"] = 7;
  auto envs = [&] {
    std::vector<std::unique_ptr<Env>> e;
    e.reserve(3);
    for (int i = 0; i < 3; ++i) e.push_back(make_env(c.env, c.task, o));
    return e;
  };
  VecEnv a(envs(), 11, /*record_episodes=*/true);
  EXPECT_THROW(VecEnv(envs(), 11).episode_record(0), Error);
  Rng rng(4);
  std::vector<float> actions(3);
  for (int t = 0; t < 17; ++t) {  // past episode ends (7-step episodes)
    for (auto& x : actions) x = static_cast<float>(rng.below(5));
    a.step(actions);
  }
  VecEnv b(envs(), a.seed(), /*record_episodes=*/true);
  std::vector<float> obs(a.obs_dim());
  int recorded = 0;
  for (int i = 0; i < 3; ++i) {
    // Env i's record is its current episode: as long, and replayed alone it gives its row.
    const EpisodeRecord& rec = a.episode_record(i);
    EXPECT_EQ(rec.seed(), derive_seed(derive_seed(a.seed(), i), a.episode_index(i)));
    EXPECT_EQ(rec.steps(), a.env(i).episode_steps()) << "env " << i;
    recorded += rec.steps();
    auto alone = make_env(c.env, c.task, o);
    replay_episode(*alone, rec, obs);
    EXPECT_TRUE(same_bytes(obs, a.observations().subspan(std::size_t(i) * obs.size(), obs.size())));
    b.restore_env(i, a.episode_index(i), rec.actions());
    EXPECT_TRUE(same_bytes(b.episode_record(i).actions(), rec.actions()));
  }
  EXPECT_GT(recorded, 0);
  EXPECT_TRUE(same_bytes(a.observations(), b.observations()));
  for (int t = 0; t < 20; ++t) {
    for (auto& x : actions) x = static_cast<float>(rng.below(5));
    a.step(actions);
    b.step(actions);
    ASSERT_TRUE(same_bytes(a.observations(), b.observations())) << "step " << t;
    ASSERT_TRUE(same_bytes(a.rewards(), b.rewards())) << "step " << t;
  }
  a.reset(2);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a.episode_record(i).steps(), 0);
}

}  // namespace
}  // namespace lfgen::env
