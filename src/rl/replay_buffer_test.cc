// EpisodeReplay and Normalizer: 'future' relabelling (rewards recomputed exactly, goals only
// from later steps of the same episode, k relabelled per real transition), the ring, the bytes.
#include "rl/replay_buffer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "base/error.h"
#include "env/registry.h"
#include "oomdp/task.h"
#include "rl/normalizer.h"

namespace lfgen::rl {
namespace {

// A goal env whose observation is [achieved, desired, t]: the achieved goal of episode e at
// step t is 1000 e + t, so a goal names the episode and the step it came from. Reward +1 when
// |achieved - desired| < 0.5, else -1. Only compute_reward, is_success, goal_layout and
// terminates_on_success (`ends_at_goal`) are used here.
// With `sign` -1 its rewards are negated; with `other`, it plays two tasks (the HF teacher's
// mixed batch) and task 1's rewards are other's (GoalEnv::task_goal_env).
class CountingGoalEnv final : public env::GoalEnv {
 public:
  explicit CountingGoalEnv(bool ends_at_goal = false, float sign = 1.0F,
                           const env::GoalEnv* other = nullptr)
      : obs_(env::Space::box({3}, -1e9F, 1e9F)),
        act_(env::Space::box({1}, -1, 1)),
        ends_at_goal_(ends_at_goal),
        sign_(sign),
        other_(other) {}
  const env::Space& observation_space() const override { return obs_; }
  const env::Space& action_space() const override { return act_; }
  void reset(std::uint64_t, std::span<float>) override {}
  env::StepResult step(std::span<const float>, std::span<float>) override { return {}; }
  int episode_steps() const override { return 0; }
  int max_episode_steps() const override { return 10; }
  Json state_json() const override { return Json::object(); }
  Json layout_json() const override { return nullptr; }
  void draw(env::Canvas&, bool) const override {}
  env::GoalLayout goal_layout() const override { return {0, 1, 1}; }
  float compute_reward(std::span<const float> a, std::span<const float> d) const override {
    return sign_ * (std::abs(a[0] - d[0]) < 0.5F ? 1.0F : -1.0F);
  }
  bool is_success(std::span<const float> a, std::span<const float> d) const override {
    return compute_reward(a, d) > 0;
  }
  bool terminates_on_success() const override { return ends_at_goal_; }
  const env::GoalEnv& task_goal_env(int task) const override {
    return task == 1 && other_ != nullptr ? *other_ : *this;
  }

 private:
  env::Space obs_, act_;
  bool ends_at_goal_;
  float sign_;
  const env::GoalEnv* other_;
};

// Episode e of `len` steps: observations [1000 e + t, -7, t], actions t.
void store_counting(EpisodeReplay& r, int e, int len) {
  std::vector<float> obs, act;
  for (int t = 0; t <= len; ++t) obs.insert(obs.end(), {1000.0F * e + t, -7.0F, float(t)});
  for (int t = 0; t < len; ++t) act.push_back(float(t));
  r.store(obs, act, len);
}

struct Batch {
  explicit Batch(int n, int obs_dim, int act_dim)
      : obs(n * obs_dim), next(n * obs_dim), act(n * act_dim), rew(n) {}
  TransitionBatch view() { return {obs, act, rew, next}; }
  std::vector<float> obs, next, act, rew;
};

TEST(EpisodeReplay, EachEpisodeIsRewardedByItsOwnTaskAndItsTaskRoundTrips) {
  const CountingGoalEnv negated(false, -1.0F);
  const CountingGoalEnv env(false, 1.0F, &negated);
  EpisodeReplay r(3, 1, 1000);
  r.set_goals(env.goal_layout());
  r.allocate(10);
  std::vector<float> obs, act;
  for (int t = 0; t <= 4; ++t) obs.insert(obs.end(), {float(t), float(t), float(t)});
  for (int t = 0; t < 4; ++t) act.push_back(float(t));
  r.store(obs, act, 4, 0);
  r.store(obs, act, 4, 1);
  Rng rng(1);
  Batch b(64, 3, 1);
  for (int slot = 0; slot < 2; ++slot) {
    r.sample(rng, 0.0, env, b.view(), slot);  // unrelabelled: achieved = desired
    for (float v : b.rew) ASSERT_EQ(v, slot == 0 ? 1.0F : -1.0F) << slot;
  }
  EpisodeReplay back(3, 1, 1000);
  back.from_bytes(r.to_bytes());
  EXPECT_EQ(back.task(0), 0);
  EXPECT_EQ(back.task(1), 1);
  EXPECT_EQ(back.to_bytes(), r.to_bytes());
  // A replay of one task has the bytes it always had: no trailer.
  EpisodeReplay one(3, 1, 1000);
  one.set_goals(env.goal_layout());
  one.allocate(10);
  one.store(obs, act, 4);
  EXPECT_EQ(one.to_bytes().size(), 6 * 8 + 8 + sizeof(float) * (5 * 3 + 4));
}

TEST(EpisodeReplay, FutureGoalsComeFromLaterStepsOfTheSameEpisode) {
  CountingGoalEnv env;
  EpisodeReplay r(3, 1, 1000);
  r.set_goals(env.goal_layout());
  r.allocate(10);
  for (int e = 0; e < 5; ++e) store_counting(r, e + 1, 4 + e);  // lengths 4..8
  Rng rng(3);
  const int n = 20000;
  Batch b(n, 3, 1);
  std::vector<SampleIndex> info;
  r.sample(rng, 0.8, env, b.view(), -1, &info);
  int relabelled = 0;
  std::vector<int> future_hits(9, 0);
  for (int i = 0; i < n; ++i) {
    const auto& s = info[i];
    const int len = r.length(s.episode);
    const float* o = &b.obs[3 * i];
    const float* o2 = &b.next[3 * i];
    // The transition is the stored one.
    ASSERT_EQ(o[0], r.observation(s.episode, s.step)[0]);
    ASSERT_EQ(o2[0], r.observation(s.episode, s.step + 1)[0]);
    ASSERT_EQ(b.act[i], float(s.step));
    ASSERT_EQ(o[2] + 1, o2[2]);
    if (s.future_step < 0) {
      EXPECT_EQ(o[1], -7.0F);
      EXPECT_EQ(o2[1], -7.0F);
      EXPECT_EQ(b.rew[i], -1.0F);
      continue;
    }
    ++relabelled;
    // A later step of the same episode: t < t' <= T.
    ASSERT_GT(s.future_step, s.step);
    ASSERT_LE(s.future_step, len);
    const float goal = r.observation(s.episode, s.future_step)[0];
    EXPECT_EQ(o[1], goal);
    EXPECT_EQ(o2[1], goal);
    EXPECT_EQ(std::floor(goal / 1000), std::floor(o[0] / 1000));  // same episode
    EXPECT_GT(goal, o[0]);                                        // later step
    // Reward recomputed exactly: +1 iff the future goal is the one the transition reached.
    EXPECT_EQ(b.rew[i], s.future_step == s.step + 1 ? 1.0F : -1.0F);
    EXPECT_EQ(b.rew[i], env.compute_reward({o2, 1}, {o2 + 1, 1}));
    if (s.step == 0 && len == 8) ++future_hits[s.future_step];
  }
  // k = 4: four relabelled transitions per real one, on average (p = 0.8).
  const double ratio = double(relabelled) / double(n - relabelled);
  EXPECT_NEAR(ratio, 4.0, 0.15);
  // t' is uniform over {t + 1, ..., T}: from t = 0 of the 8-step episode each of 1..8 appears.
  for (int t = 1; t <= 8; ++t) EXPECT_GT(future_hits[t], 0) << t;
}

TEST(EpisodeReplay, TerminalsMarkTheGoalsThatHoldOnlyInEnvsWhoseEpisodesEndThere) {
  // The same draws with and without terminals asked for; terminal = the (relabelled) goal holds
  // at the next observation, and only where the env's episodes end at the goal.
  for (const bool ends : {false, true}) {
    CountingGoalEnv env(ends);
    EpisodeReplay r(3, 1, 1000);
    r.set_goals(env.goal_layout());
    r.allocate(10);
    for (int e = 0; e < 4; ++e) store_counting(r, e + 1, 5 + e);
    const int n = 4000;
    Batch plain(n, 3, 1), with(n, 3, 1);
    std::vector<float> terminals(n, -1.0F);
    Rng a(9), b(9);
    r.sample(a, 0.8, env, plain.view());
    TransitionBatch view = with.view();
    view.terminals = terminals;
    r.sample(b, 0.8, env, view);
    EXPECT_EQ(plain.obs, with.obs);
    EXPECT_EQ(plain.rew, with.rew);
    int terminal = 0;
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(terminals[i], ends && with.rew[i] > 0 ? 1.0F : 0.0F) << i;
      terminal += terminals[i] > 0;
    }
    if (ends) EXPECT_GT(terminal, n / 10);  // t' = t + 1: about a fifth of the relabelled ones
  }
}

TEST(EpisodeReplay, RelabelledRewardsMatchThePandaEnvsOwn) {
  // Real transitions of the HF env: the replay's reward (not relabelled) is exactly the reward
  // the env returned, and a relabelled one is compute_reward of the goals it holds.
  const oomdp::Task task("reach",
                         {{"workspace", "wall", {{"length", 0.3}, {"width", 0.3}, {"height", 0.2}}},
                          {"cubes", "object", {{"count", 1.0}}}});
  auto e = env::make_env("panda_pick_place", task);
  const auto* g = env::as_goal_env(*e);
  ASSERT_NE(g, nullptr);
  const int d = e->observation_space().flat_size(), T = e->max_episode_steps();
  EpisodeReplay r(d, 4, 100000);
  r.set_goals(g->goal_layout());
  r.allocate(T);
  Rng act_rng(1);
  std::vector<std::vector<float>> rewards;
  for (int ep = 0; ep < 3; ++ep) {
    std::vector<float> obs((T + 1) * d), act(T * 4);
    std::vector<float> rew;
    e->reset(100 + ep, {obs.data(), std::size_t(d)});
    for (int t = 0; t < T; ++t) {
      // Towards the cube, so that some steps reach it.
      for (int k = 0; k < 3; ++k) {
        const float diff = obs[t * d + 7 + k] - obs[t * d + k];
        act[t * 4 + k] = std::clamp(diff / 0.05F + float(act_rng.normal() * 0.3), -1.0F, 1.0F);
      }
      act[t * 4 + 3] = 0;
      const auto s = e->step({&act[t * 4], 4}, {&obs[(t + 1) * d], std::size_t(d)});
      rew.push_back(s.reward);
    }
    r.store(obs, act, T);
    rewards.push_back(rew);
  }
  Rng rng(5);
  const int n = 3000;
  Batch b(n, d, 4);
  std::vector<SampleIndex> info;
  r.sample(rng, 0.5, *g, b.view(), -1, &info);
  const auto lay = g->goal_layout();
  int plus = 0;
  for (int i = 0; i < n; ++i) {
    const float* o2 = &b.next[i * d];
    const float want =
        g->compute_reward({o2 + lay.achieved_offset, 3}, {o2 + lay.desired_offset, 3});
    EXPECT_EQ(b.rew[i], want);
    if (info[i].future_step < 0) EXPECT_EQ(b.rew[i], rewards[info[i].episode][info[i].step]);
    plus += b.rew[i] > 0;
  }
  EXPECT_GT(plus, 0);  // relabelling makes successes
}

TEST(EpisodeReplay, RingOverwritesTheOldestAndRoundTripsAsBytes) {
  CountingGoalEnv env;
  EpisodeReplay r(3, 1, 30);  // 3 slots of 10 steps
  r.set_goals(env.goal_layout());
  r.allocate(10);
  EXPECT_EQ(r.capacity(), 3);
  for (int e = 1; e <= 5; ++e) store_counting(r, e, e + 2);
  EXPECT_EQ(r.episodes(), 3);
  // Episodes 4, 5 went to slots 0, 1; slot 2 holds episode 3.
  EXPECT_EQ(r.observation(0, 0)[0], 4000.0F);
  EXPECT_EQ(r.observation(1, 0)[0], 5000.0F);
  EXPECT_EQ(r.observation(2, 0)[0], 3000.0F);
  EXPECT_EQ(r.transitions(), 6 + 7 + 5);
  EpisodeReplay copy(3, 1, 30);
  copy.from_bytes(r.to_bytes());
  EXPECT_EQ(copy.to_bytes(), r.to_bytes());
  copy.set_goals(env.goal_layout());
  Rng a(9), b2(9);
  Batch x(64, 3, 1), y(64, 3, 1);
  r.sample(a, 0.8, env, x.view());
  copy.sample(b2, 0.8, env, y.view());
  EXPECT_EQ(x.obs, y.obs);
  EXPECT_EQ(x.rew, y.rew);
  EpisodeReplay other(3, 1, 40);
  EXPECT_THROW(other.from_bytes(r.to_bytes()), Error);
  std::string cut = r.to_bytes();
  cut.pop_back();
  EXPECT_THROW(copy.from_bytes(cut), Error);
  r.clear();
  EXPECT_EQ(r.episodes(), 0);
}

TEST(Normalizer, MeanStdClipAndState) {
  Normalizer n(2, 200.0, 5.0, 0.01);
  std::vector<float> x = {1, 10, 3, 10, 5, 10, 1000, 10};  // 1000 clipped to 200
  n.update(x);
  EXPECT_DOUBLE_EQ(n.mean()[0], (1 + 3 + 5 + 200) / 4.0);
  EXPECT_DOUBLE_EQ(n.stddev()[1], 0.01);  // constant: the smallest std
  std::vector<float> y = {static_cast<float>(n.mean()[0]), 10.02F}, out(2);
  n.normalize(y, out);
  EXPECT_NEAR(out[0], 0.0, 1e-5);
  EXPECT_NEAR(out[1], 2.0, 1e-3);
  y = {0, 11};
  n.normalize(y, out);
  EXPECT_EQ(out[1], 5.0F);  // clipped
  Normalizer m(2, 200.0, 5.0, 0.01);
  m.from_doubles(n.to_doubles());
  EXPECT_EQ(m.mean(), n.mean());
  EXPECT_EQ(m.stddev(), n.stddev());
  // Batches do not matter: one update of four rows == four updates of one row.
  Normalizer k(2, 200.0, 5.0, 0.01);
  for (int i = 0; i < 4; ++i) k.update({x.data() + 2 * i, 2});
  EXPECT_EQ(k.mean(), n.mean());
}

TEST(EpisodeReplay, AReplayNoMachineCanHoldIsRefusedWithItsSizeBeforeAllocating) {
  // her.buffer_size at its limit with 1000-float observations: 1.6 TB with its checkpoint
  // copies. Refused with the figures (once std::bad_alloc, or the OOM killer).
  EpisodeReplay replay(1000, 4, 100'000'000);
  std::string message;
  try {
    replay.allocate(50);
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("her.buffer_size 100000000 (a replay of 2000000 episodes of 50 steps, "
                         "410 GB, and up to three copies of it while a checkpoint is written) "
                         "needs 1.64 TB of memory, more than the "),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("this process can have now: lower her.buffer_size"), std::string::npos)
      << message;
  EXPECT_FALSE(replay.allocated());
  // The default fits.
  EpisodeReplay small(25, 4, 1'000'000);
  EXPECT_NO_THROW(small.allocate(50));
}

}  // namespace
}  // namespace lfgen::rl
