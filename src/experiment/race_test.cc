#include "experiment/race.h"

#include <filesystem>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"

namespace lfgen::experiment {
namespace {

namespace fs = std::filesystem;

// A fake candidate: `sources` source tasks of `source_steps` HF steps each, then the target,
// whose success rises by `rate` per 1,000 steps and reaches the threshold (0.9) when it gets
// there; every run ends at `budget` HF steps in all. Pauses fall exactly on the asked totals.
struct Fake {
  int sources = 0;
  long long source_steps = 0;
  double rate = 0.0;
  long long budget = 1'000'000;
};

rl::TrainResult fake_result(const Fake& f, long long pause_at) {
  rl::TrainResult r;
  const long long end = pause_at > 0 ? std::min(pause_at, f.budget) : f.budget;
  long long t = 0;
  for (int i = 0; i < f.sources && t < end; ++i) {
    const long long s = std::min(f.source_steps, end - t);
    if (s < f.source_steps) {
      r.current.task = "source";
      r.current.steps = s;
      r.current.final_success_rate = 0.5 * s / f.source_steps;
      r.total_steps = end;
      return r;
    }
    r.tasks.push_back({"source", s, 10, s, 0.9});
    t += s;
  }
  const long long target = end - t;
  const long long reach_at = static_cast<long long>(0.9 / f.rate * 1000);
  const double success = std::min(1.0, f.rate * target / 1000.0);
  r.total_steps = end;
  const bool reached = target >= reach_at;
  if (pause_at > 0 && end < f.budget && !reached) {
    r.current.task = "target";
    r.current.steps = target;
    r.current.final_success_rate = success;
    return r;
  }
  // The target stops at its threshold, or the budget ends it.
  r.finished = true;
  rl::TaskResult tr{"target", reached ? reach_at : target, 10, std::nullopt, success};
  if (reached) {
    tr.steps_to_threshold = reach_at;
    r.total_steps = t + reach_at;
    r.total_steps_to_threshold = t + reach_at;
  }
  r.tasks.push_back(tr);
  r.final_success_rate = success;
  return r;
}

struct Log {
  std::vector<std::pair<int, long long>> calls;
};

RaceTrainer fake_trainer(const std::vector<Fake>& fakes, Log* log) {
  return [fakes, log](int k, long long pause_at) {
    log->calls.emplace_back(k, pause_at);
    return fake_result(fakes[k], pause_at);
  };
}

std::vector<int> task_counts(const std::vector<Fake>& fakes) {
  std::vector<int> t;
  for (const auto& f : fakes) t.push_back(f.sources + 1);
  return t;
}

// Scratch (candidate 0) learns slowly; candidate 2's cheap source makes the target quick. The
// race drops the worst, keeps candidate 2, and ends when its target reaches the threshold.
TEST(Race, TheCandidateThatReachesTheTargetFirstWinsAndTheOthersAreCharged) {
  const std::vector<Fake> fakes = {{0, 0, 0.004},       // scratch: 225k to the threshold
                                   {1, 200'000, 0.01},  // an expensive source
                                   {1, 20'000, 0.012},  // a cheap one: 20k + 75k
                                   {2, 30'000, 0.001}};
  Log log;
  RaceConfig cfg;
  cfg.rung_steps = 25'000;
  const RaceResult r = run_race(task_counts(fakes), fake_trainer(fakes, &log), cfg);
  EXPECT_EQ(r.winner, 2);
  ASSERT_TRUE(r.winner_result.total_steps_to_threshold);
  EXPECT_EQ(*r.winner_result.total_steps_to_threshold, 95'000);
  // Rung 0 (25k): every candidate; candidate 2 is on its target, candidate 0 too (0.1 success),
  // 1 and 3 on sources: 2 and 0 kept. Rung 1 (50k): 2 at 0.36, 0 at 0.2: 2 only is kept... it
  // is the last, so it trains to its end and reaches at 95k.
  EXPECT_EQ(r.charged, (std::vector<long long>{50'000, 25'000, 0, 25'000}));
  EXPECT_EQ(r.overhead, 100'000);
  // No candidate is asked for a pause it has passed: each one's pauses grow.
  std::map<int, long long> last;
  for (const auto& [k, at] : log.calls) {
    if (at > 0) {
      EXPECT_GT(at, last[k]) << k;
      last[k] = at;
    } else {
      EXPECT_EQ(k, 2);
    }
  }
}

// When a rung's best has reached the threshold, the race ends there and every other candidate of
// the rung is charged the steps it had when the winner reached it.
TEST(Race, AWinnerReachedInARungChargesTheOthersAsInLockstep) {
  const std::vector<Fake> fakes = {{0, 0, 0.02},  // scratch: 45k
                                   {1, 10'000, 0.03}};
  Log log;
  RaceConfig cfg;
  cfg.rung_steps = 100'000;
  const RaceResult r = run_race(task_counts(fakes), fake_trainer(fakes, &log), cfg);
  // Candidate 1 reaches at 10k + 30k = 40k, scratch at 45k: both in rung 0; 1 wins.
  EXPECT_EQ(r.winner, 1);
  EXPECT_EQ(r.charged, (std::vector<long long>{40'000, 0}));
  EXPECT_EQ(r.record.at("rungs").size(), 1U);
}

TEST(Race, TiesFavourNoCurriculum) {
  RaceStanding a, b;
  a.candidate = 0;
  b.candidate = 1;
  a.on_target = b.on_target = true;
  a.success = b.success = 0.5;
  EXPECT_TRUE(race_ahead(a, b));
  b.success = 0.6;
  EXPECT_TRUE(race_ahead(b, a));
  // On the target with any success beats still on a source.
  RaceStanding c;
  c.candidate = 2;
  c.tasks_done = 1;
  c.success = 1.0;
  EXPECT_TRUE(race_ahead(a, c));
  a.reached = 90'000;
  b.reached = 80'000;
  EXPECT_TRUE(race_ahead(b, a));
}

// A race run again on its state file asks its trainer only for the rungs the file lacks, and
// ends as the uninterrupted race; a file of another race is refused.
TEST(Race, ResumesFromItsStateFile) {
  const std::vector<Fake> fakes = {
      {0, 0, 0.004}, {1, 200'000, 0.01}, {1, 20'000, 0.012}, {2, 30'000, 0.001}};
  const fs::path dir = fs::temp_directory_path() / "lfgen_race_resume";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string state = (dir / "race.json").string();
  RaceConfig cfg;
  cfg.rung_steps = 25'000;
  Log full_log;
  const RaceResult full = run_race(task_counts(fakes), fake_trainer(fakes, &full_log), cfg, state);
  Log again_log;
  const RaceResult again =
      run_race(task_counts(fakes), fake_trainer(fakes, &again_log), cfg, state);
  EXPECT_EQ(again.record, full.record);
  // Only the winner's run to its end is asked for again (a finished run reads back at once).
  EXPECT_EQ(again_log.calls, (std::vector<std::pair<int, long long>>{{2, 0}}));
  cfg.eta = 3;
  try {
    run_race(task_counts(fakes), fake_trainer(fakes, &again_log), cfg, state);
    ADD_FAILURE() << "another race's state file was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("holds another race"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lfgen::experiment
