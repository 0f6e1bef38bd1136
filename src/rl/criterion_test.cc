// The criterion's episode order: start order, release once nothing earlier runs, everything at a
// batch's end; and the tracker that decides.
#include "rl/criterion.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/random.h"

namespace lfgen::rl {
namespace {

std::vector<FinishedEpisode> drain(EpisodeOrder& o) {
  std::vector<FinishedEpisode> out;
  FinishedEpisode e;
  while (o.pop_released(&e)) out.push_back(e);
  return out;
}

TEST(EpisodeOrder, ReleasesInStartOrderOnceNothingEarlierRuns) {
  EpisodeOrder o;
  o.begin_batch(2, 0);
  o.finish(0, 10, true, 1.0, 10);  // env 0: a short success, started at 0
  EXPECT_TRUE(drain(o).empty());   // env 1's episode, also started at 0, still runs
  o.finish(0, 20, true, 1.0, 10);  // env 0's second, started at 10
  EXPECT_TRUE(drain(o).empty());
  o.finish(1, 100, false, -1.0, 100);  // env 1's first ends: everything up to start 20 goes
  const auto r = drain(o);             // running now: env 0 from 20, env 1 from 100
  ASSERT_EQ(r.size(), 3U);
  EXPECT_EQ(r[0].env, 0);  // ties at start 0 in env order
  EXPECT_EQ(r[0].start_step, 0);
  EXPECT_EQ(r[1].env, 1);
  EXPECT_EQ(r[1].start_step, 0);
  EXPECT_EQ(r[2].env, 0);
  EXPECT_EQ(r[2].start_step, 10);
  o.finish(0, 30, true, 1.0, 10);  // started at 20 while env 1 runs from 100: released
  FinishedEpisode e;
  ASSERT_TRUE(o.pop_released(&e));
  EXPECT_EQ(e.start_step, 20);
  o.finish(1, 110, true, 1.0, 10);  // started at 100, env 0 runs from 30: waits
  EXPECT_FALSE(o.pop_released(&e));
}

TEST(EpisodeOrder, ABatchsEndReleasesEveryFinishedEpisode) {
  EpisodeOrder o;
  o.begin_batch(3, 50);
  o.finish(2, 60, true, 1.0, 10);
  o.finish(1, 70, false, 0.0, 20);
  EXPECT_TRUE(drain(o).empty());  // env 0 still runs since 50
  FinishedEpisode e;
  ASSERT_TRUE(o.pop_any(&e));
  EXPECT_EQ(e.env, 1);  // start 50 for both: env order
  ASSERT_TRUE(o.pop_any(&e));
  EXPECT_EQ(e.env, 2);
  EXPECT_FALSE(o.pop_any(&e));
  EXPECT_TRUE(o.empty());
}

// 64 envs all starting at 0, a policy that succeeds half of the time, its successes short (10
// steps) and its failures long (100 steps). In end order the first 40 episodes are all
// successes; in the criterion's order the rate stays near 0.5, and the criterion (above 0.85
// over the last 10 and 40) does not hold (by chance: P(35 of 40) < 1e-6 per window).
TEST(EpisodeOrder, ShortSuccessesDoNotFakeAThreshold) {
  const int n = 64;
  StopCriterion stop;
  stop.min_episodes = 40;
  stop.windows = {10, 40};
  stop.threshold = 0.85;
  EpisodeOrder order;
  order.begin_batch(n, 0);
  CriterionTracker ordered(stop), by_end(stop);
  Rng rng(7);
  bool held_ordered = false, held_by_end = false;
  // Each env draws each episode: a success (10 steps) with probability 0.5, else a failure (100).
  std::vector<long long> start(n, 0), len(n);
  std::vector<bool> win(n);
  for (int i = 0; i < n; ++i) {
    win[i] = rng.uniform() < 0.5;
    len[i] = win[i] ? 10 : 100;
  }
  for (long long step = 1; step <= 5000; ++step) {
    for (int i = 0; i < n; ++i) {
      if (start[i] + len[i] != step) continue;
      order.finish(i, step, win[i], win[i] ? 1.0 : -1.0, static_cast<int>(len[i]));
      held_by_end = by_end.add(win[i], 0.0) || held_by_end;
      start[i] = step;
      win[i] = rng.uniform() < 0.5;
      len[i] = win[i] ? 10 : 100;
    }
    FinishedEpisode e;
    while (order.pop_released(&e)) held_ordered = ordered.add(e.success, 0.0) || held_ordered;
  }
  EXPECT_TRUE(held_by_end) << "the bias this order exists to remove did not show up";
  EXPECT_FALSE(held_ordered);
  EXPECT_GT(ordered.episodes(), 4000);
  EXPECT_NEAR(ordered.success_rate(40), 0.5, 0.25);
}

TEST(CriterionTracker, HoldsWhenEveryWindowIsAboveTheThresholdAfterMinEpisodes) {
  StopCriterion stop;
  stop.min_episodes = 5;
  stop.windows = {2, 4};
  stop.threshold = 0.5;
  CriterionTracker t(stop);
  EXPECT_FALSE(t.add(false, 0));
  EXPECT_FALSE(t.add(true, 0));
  EXPECT_FALSE(t.add(true, 0));
  EXPECT_FALSE(t.add(true, 0));   // 4 episodes < min_episodes
  EXPECT_TRUE(t.add(true, 0));    // last 2: 1.0, last 4: 1.0
  EXPECT_FALSE(t.add(false, 0));  // last 2: 0.5, not above 0.5
  EXPECT_FALSE(t.add(true, 0));   // last 2: 0.5 again
  EXPECT_TRUE(t.add(true, 0));    // last 2: 1.0, last 4: 0.75
  EXPECT_EQ(t.episodes(), 8);
}

TEST(CriterionTracker, RoundTripsThroughJsonAndKeepsOnlyItsHistory) {
  StopCriterion stop;
  stop.min_episodes = 3;
  stop.windows = {3};
  stop.threshold = 0.6;
  CriterionTracker a(stop), b(stop);
  for (int i = 0; i < 100; ++i) a.add(i % 3 != 0, i);
  b.load_json(a.to_json());
  EXPECT_EQ(b.episodes(), 100);
  EXPECT_EQ(b.success_rate(), a.success_rate());
  for (int i = 0; i < 20; ++i) EXPECT_EQ(a.add(i % 2 == 0, 0), b.add(i % 2 == 0, 0)) << i;
  EXPECT_EQ(a.to_json()["successes"].size(), 3U);
}

}  // namespace
}  // namespace lfgen::rl
