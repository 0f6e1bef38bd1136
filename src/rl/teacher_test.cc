// TaskTeacher: learning progress draws the task being learnt, caps hold, the exploration floor
// holds, the state round-trips, the same seed draws the same tasks.
#include "rl/teacher.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <vector>

#include "base/error.h"
#include "base/random.h"

namespace lfgen::rl {
namespace {

TeacherConfig config(double epsilon, long long cap = 0) {
  TeacherConfig c;
  c.window = 20;
  c.epsilon = epsilon;
  c.cap = cap;
  c.seed = 17;
  return c;
}

// Plays `episodes` episodes of 10 steps: task 0's success rises (its k-th episode succeeds with
// probability min(1, k / 2000)), task 1 (the target) never succeeds. Returns the draws per task.
std::vector<long long> play(TaskTeacher& t, int episodes, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<long long> episodes_of(2, 0);
  for (int e = 0; e < episodes; ++e) {
    const int task = t.draw();
    for (int s = 0; s < 10; ++s) t.step(task);
    const double p = task == 0 ? std::min(1.0, static_cast<double>(episodes_of[0]) / 2000.0) : 0.0;
    t.end_episode(task, rng.uniform() < p, 10);
    ++episodes_of[task];
  }
  return {t.stats(0).draws, t.stats(1).draws};
}

TEST(TaskTeacher, DrawsTheTaskWhoseSuccessRisesMoreOften) {
  TaskTeacher t(config(0.2), {10, 10});
  const auto draws = play(t, 2000, 3);
  EXPECT_GT(draws[0], 2 * draws[1]) << draws[0] << " vs " << draws[1];
  // Learnt, a task's window goes flat and its draws fall to the floor's: after 3,000 more
  // episodes at success 1, task 0 has no progress and both tasks are drawn as the prior says.
  for (int e = 0; e < 3000; ++e) {
    const int task = t.draw();
    t.end_episode(task, task == 0, 10);
  }
  EXPECT_EQ(t.learning_progress(0), 0.0);
  EXPECT_DOUBLE_EQ(t.probabilities()[0], 0.5);
  EXPECT_EQ(t.learning_progress(1), 0.0);  // a flat window: no progress
  // The two tasks' first draws follow the prior (uniform): about even before any progress.
  TaskTeacher fresh(config(0.2), {10, 10});
  const auto p = fresh.probabilities();
  EXPECT_DOUBLE_EQ(p[0], 0.5);
  EXPECT_DOUBLE_EQ(p[1], 0.5);
}

TEST(TaskTeacher, APriorWeighsTheFirstDraws) {
  TeacherConfig c = config(0.2);
  c.prior = {3.0, 1.0};
  TaskTeacher t(c, {10, 10});
  const auto p = t.probabilities();
  EXPECT_DOUBLE_EQ(p[0], 0.1 + 0.8 * 0.75);
  EXPECT_DOUBLE_EQ(p[1], 0.1 + 0.8 * 0.25);
}

TEST(TaskTeacher, CapsHoldAndTheTargetIsNeverCapped) {
  // Source 0 capped at 1,000 HF steps; episodes of 1 to 25 steps (limit 25); episodes run
  // interleaved (up to 8 at once) as in a batch, some dropped.
  TaskTeacher t(config(0.5, 1000), {25, 25, 25});
  Rng rng(5);
  struct Running {
    int task, length, left;
  };
  std::vector<Running> running;
  for (int k = 0; k < 8000; ++k) {
    while (running.size() < 8) {
      const int task = t.draw();
      const int length = 1 + static_cast<int>(rng.below(25));
      running.push_back({task, length, length});
    }
    const std::size_t i = rng.below(running.size());
    t.step(running[i].task);
    if (--running[i].left == 0) {
      t.end_episode(running[i].task, rng.uniform() < 0.5, running[i].length);
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
    } else if (rng.uniform() < 0.01) {
      t.drop_episode(running[i].task, running[i].length - running[i].left);
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
    }
    ASSERT_LE(t.stats(0).steps, 1000);
    ASSERT_LE(t.stats(1).steps, 1000);
  }
  EXPECT_GT(t.stats(0).steps, 1000 - 8 * 25);  // the cap was reached, not only approached
  EXPECT_FALSE(t.drawable(0));
  EXPECT_TRUE(t.drawable(2));
  EXPECT_GT(t.stats(2).steps, 5000);
  const auto p = t.probabilities();
  EXPECT_EQ(p[0], 0.0);
  EXPECT_DOUBLE_EQ(p[2], 1.0);
  EXPECT_TRUE(t.report({"a", "b", "target"}).at("tasks")[0].at("capped").get<bool>());
}

TEST(TaskTeacher, TheExplorationFloorHolds) {
  // Three tasks: only task 0 progresses, so the others get the floor alone: epsilon / 3 each.
  const double eps = 0.3;
  TaskTeacher t(config(eps), {10, 10, 10});
  Rng rng(9);
  long long after = 0, others = 0;
  for (int e = 0; e < 6000; ++e) {
    const auto p = t.probabilities();
    for (int k = 0; k < 3; ++k) ASSERT_GE(p[k], eps / 3 - 1e-12);
    const int task = t.draw();
    const double rate = std::min(1.0, static_cast<double>(t.stats(0).episodes) / 3000.0);
    t.end_episode(task, task == 0 && rng.uniform() < rate, 10);
    if (e >= 1000) {
      ++after;
      others += task != 0 ? 1 : 0;
    }
  }
  // At least the floor's share (2 eps / 3 = 0.2) of draws went to the two flat tasks.
  EXPECT_GT(static_cast<double>(others) / static_cast<double>(after), 2 * eps / 3 - 0.03);
}

TEST(TaskTeacher, StateRoundTripsAndDrawsAreDeterministic) {
  TaskTeacher a(config(0.2, 600), {10, 10});
  play(a, 300, 1);
  TaskTeacher b(config(0.2, 600), {10, 10});
  b.load_json(Json::parse(a.to_json().dump()));
  EXPECT_EQ(a.to_json(), b.to_json());
  for (int k = 0; k < 2; ++k) EXPECT_EQ(a.learning_progress(k), b.learning_progress(k));
  // Going on from the state draws what going on without a break draws.
  for (int e = 0; e < 200; ++e) {
    const int ta = a.draw(), tb = b.draw();
    ASSERT_EQ(ta, tb) << e;
    a.end_episode(ta, e % 3 == 0, 10);
    b.end_episode(tb, e % 3 == 0, 10);
  }
  EXPECT_EQ(a.to_json(), b.to_json());
  TaskTeacher c(config(0.2, 600), {10, 10});
  TaskTeacher d(config(0.2, 600), {10, 10});
  EXPECT_EQ(play(c, 500, 4), play(d, 500, 4));
}

TEST(TaskTeacher, RefusesWhatItCannotDraw) {
  EXPECT_THROW(TaskTeacher(config(0.2, 5), {10, 10}), Error);  // cap below an episode limit
  EXPECT_THROW(TaskTeacher(config(1.5), {10, 10}), Error);
  TeacherConfig c = config(0.2);
  c.prior = {1.0};
  EXPECT_THROW(TaskTeacher(c, {10, 10}), Error);
  TaskTeacher t(config(0.2), {10, 10, 10});
  EXPECT_THROW(t.load_json(TaskTeacher(config(0.2), {10, 10}).to_json()), Error);
}

}  // namespace
}  // namespace lfgen::rl
