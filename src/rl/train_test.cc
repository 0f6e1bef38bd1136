// train(): determinism, run directories (resume, finished runs, config checks), carrying a
// policy across tasks, clones, divergence detection.
#include "rl/train.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/error.h"
#include "env/registry.h"
#include "rl/ppo_config.h"
#include "rl/run_files_test.h"
#include "rl/test_envs_test.h"

namespace lfgen::rl {
namespace {

namespace fs = std::filesystem;

using run_files::curve_without_wall;
using run_files::fresh_dir;
using run_files::read;

Json result_without_wall(const fs::path& p) {
  Json j = Json::parse(read(p));
  j.erase("wall_seconds");
  return j;
}

// The rows of a CSV file, split (header included).
std::vector<std::vector<std::string>> csv_rows(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(read(p));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cols.push_back(c);
    rows.push_back(std::move(cols));
  }
  return rows;
}

AgentConfig small_ppo() {
  AgentConfig c;
  c.section<PpoConfig>().num_envs = 8;
  c.section<PpoConfig>().rollout_steps = 64;
  return c;
}

std::vector<TrainTask> two_crafter_tasks() {
  const auto a = testing::small_navigate_task();
  const auto b = a.with_value("arena", "width", 7).with_value("arena", "height", 7);
  return {train_task({"crafter_grid", a, {}}, 20'000), train_task({"crafter_grid", b, {}})};
}

std::unique_ptr<Agent> crafter_agent(const AgentConfig& c, std::uint64_t seed) {
  auto e = env::make_env("crafter_grid", testing::small_navigate_task());
  return make_agent(c, e->observation_space(), e->action_space(), seed);
}

TEST(Train, SameSeedSameCurve) {
  for (const std::string algo : {"ppo", "reinforce"}) {
    AgentConfig c = small_ppo();
    c.algo = algo;
    std::string curves[2];
    for (int k = 0; k < 2; ++k) {
      const auto dir = fresh_dir("det" + algo + std::to_string(k));
      auto agent = crafter_agent(c, 11);
      RunOptions run;
      run.seed = 5;
      run.dir = dir.string();
      run.checkpoint_every = 4096;
      train(*agent, two_crafter_tasks(), StopCriterion{}, 15'000, run);
      curves[k] = curve_without_wall(dir / "curve.csv");
      fs::remove_all(dir);
    }
    EXPECT_GT(curves[0].size(), 1000U);
    EXPECT_EQ(curves[0], curves[1]) << algo;
  }
}

TEST(Train, KilledAndResumedEqualsUninterrupted) {
  for (const std::string algo : {"ppo", "reinforce"}) {
    AgentConfig c = small_ppo();
    c.algo = algo;
    RunOptions run;
    run.seed = 9;
    run.checkpoint_every = 2048;
    const auto full = fresh_dir("full" + algo);
    run.dir = full.string();
    auto a = crafter_agent(c, 4);
    const auto ra = train(*a, two_crafter_tasks(), StopCriterion{}, 15'000, run);
    ASSERT_TRUE(ra.finished);

    const auto cut = fresh_dir("cut" + algo);
    run.dir = cut.string();
    int sessions = 0;
    TrainResult rb;
    do {
      // A fresh process each time: a new agent, the state comes from the checkpoint.
      auto b = crafter_agent(c, 4);
      run.stop_after_updates = 3 + sessions % 4;
      rb = train(*b, two_crafter_tasks(), StopCriterion{}, 15'000, run);
      ++sessions;
      ASSERT_LT(sessions, 200);
    } while (!rb.finished);
    EXPECT_GT(sessions, 3);
    EXPECT_EQ(result_without_wall(full / "result.json"), result_without_wall(cut / "result.json"))
        << algo;
    EXPECT_EQ(curve_without_wall(full / "curve.csv"), curve_without_wall(cut / "curve.csv"))
        << algo;
    fs::remove_all(full);
    fs::remove_all(cut);
  }
}

// A run paused at growing totals (an HF race's rungs, experiment/race.h) ends its segment at the
// first update past each (not up to a segment later), reports its unfinished task, returns at
// once when asked for a pause it is past, and goes on deterministically: the same pauses give
// the same bytes, and pauses on the uninterrupted run's segment ends give that run bit for bit.
TEST(Train, PausesEndTheirSegmentAndResumeDeterministically) {
  RunOptions run;
  run.seed = 5;
  run.checkpoint_every = 2048;  // a multiple of the update (8 envs x 64 steps)
  const long long update = 8 * 64;
  const auto full = fresh_dir("pause_full");
  run.dir = full.string();
  auto a = crafter_agent(small_ppo(), 4);
  const TrainResult whole = train(*a, two_crafter_tasks(), StopCriterion{}, 15'000, run);
  ASSERT_TRUE(whole.finished);
  const long long t = whole.total_steps;
  ASSERT_GT(whole.tasks[0].steps, 2 * 2048) << "two segment ends inside the first task";
  ASSERT_GT(t, 4 * 2560) << "room for three pauses apart";

  // Pauses at, then resumed to the end.
  auto paused_run = [&](const std::string& name, const std::vector<long long>& pauses) {
    const auto dir = fresh_dir(name);
    run.dir = dir.string();
    long long last_total = 0;
    for (long long at : pauses) {
      run.pause_at_total_steps = at;
      auto b = crafter_agent(small_ppo(), 4);
      const TrainResult r = train(*b, two_crafter_tasks(), StopCriterion{}, 15'000, run);
      EXPECT_FALSE(r.finished) << at;
      EXPECT_GE(r.total_steps, std::max(at, last_total)) << at;
      if (r.total_steps > last_total) {
        EXPECT_LE(r.total_steps, at + update) << "the first update past the pause, not later";
      }
      last_total = r.total_steps;
      // The unfinished task: which, how far, and its success rate as the criterion saw it.
      if (!r.current.task.empty()) {
        EXPECT_EQ(r.current.task, two_crafter_tasks()[r.tasks.size()].name);
        EXPECT_GT(r.current.steps, 0);
        EXPECT_GE(r.current.final_success_rate, 0.0);
      }
    }
    run.pause_at_total_steps = 0;
    auto c = crafter_agent(small_ppo(), 4);
    EXPECT_TRUE(train(*c, two_crafter_tasks(), StopCriterion{}, 15'000, run).finished);
    return dir;
  };
  // On the uninterrupted run's segment ends (steps 2048 and 4096 of the first task): that run.
  const auto aligned = paused_run("pause_aligned", {2048, 4096, 4096});
  EXPECT_EQ(result_without_wall(full / "result.json"),
            result_without_wall(aligned / "result.json"));
  EXPECT_EQ(curve_without_wall(full / "curve.csv"), curve_without_wall(aligned / "curve.csv"));
  // Between them: the same bytes twice.
  const std::vector<long long> between = {t / 4 + 100, t / 2, t / 2, t - 2 * 2560};
  const auto one = paused_run("pause_between_1", between);
  const auto two = paused_run("pause_between_2", between);
  EXPECT_EQ(result_without_wall(one / "result.json"), result_without_wall(two / "result.json"));
  EXPECT_EQ(curve_without_wall(one / "curve.csv"), curve_without_wall(two / "curve.csv"));
  for (const auto& d : {full, aligned, one, two}) fs::remove_all(d);
}

// What a resume finds damaged is named, never read as if whole: a cut curve.csv (its rows would
// have a hole), a result.json that is not one. A deleted result.json is written again from the
// final checkpoint, the same as before.
TEST(Train, DamagedFilesFoundOnResumeAreNamed) {
  RunOptions run;
  run.seed = 4;
  run.checkpoint_every = 2048;
  const auto dir = fresh_dir("damaged");
  run.dir = dir.string();
  auto message = [&](const RunOptions& r) -> std::string {
    auto a = crafter_agent(small_ppo(), 4);
    try {
      train(*a, two_crafter_tasks(), StopCriterion{}, 8'000, r);
    } catch (const Error& e) {
      return e.what();
    }
    return "(accepted)";
  };
  RunOptions cut = run;
  cut.stop_after_updates = 6;  // 3,072 steps: past the first segment's checkpoint
  ASSERT_EQ(message(cut), "(accepted)");
  ASSERT_TRUE(fs::exists(dir / "checkpoint.bin"));
  const auto curve = dir / "curve.csv";
  const std::string rows = read(curve);
  fs::resize_file(curve, rows.find('\n') + 1);  // the header alone: the checkpoint saw rows
  std::string m = message(run);
  EXPECT_NE(m.find("curve.csv' is shorter than the checkpoint recorded"), std::string::npos) << m;
  fs::remove(curve);
  m = message(run);
  EXPECT_NE(m.find("curve.csv' is missing"), std::string::npos) << m;

  fs::remove_all(dir);
  ASSERT_EQ(message(run), "(accepted)");
  const auto result = dir / "result.json";
  const Json whole = result_without_wall(result);
  const std::string bytes = read(result);
  std::ofstream(result, std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  m = message(run);
  EXPECT_NE(m.find("result.json' is damaged"), std::string::npos) << m;
  std::ofstream(result, std::ios::trunc) << "{}";
  m = message(run);
  EXPECT_NE(m.find("result.json' is damaged"), std::string::npos) << m;
  fs::remove(result);
  ASSERT_EQ(message(run), "(accepted)");
  EXPECT_EQ(result_without_wall(result), whole);
  fs::remove_all(dir);
}

TEST(Train, FinishedRunIsNotRunAgainAndOtherConfigIsRefused) {
  const auto dir = fresh_dir("finished");
  RunOptions run;
  run.seed = 1;
  run.dir = dir.string();
  auto a = crafter_agent(small_ppo(), 2);
  const auto r1 = train(*a, two_crafter_tasks(), StopCriterion{}, 8'000, run);
  const auto curve = read(dir / "curve.csv");
  const auto weights = a->flat_parameters();
  auto b = crafter_agent(small_ppo(), 99);  // another init: the run's final agent is loaded
  int episodes = 0;
  run.on_episode = [&](const EpisodeRecord&) { ++episodes; };
  const auto r2 = train(*b, two_crafter_tasks(), StopCriterion{}, 8'000, run);
  EXPECT_EQ(episodes, 0);
  EXPECT_EQ(r1.to_json(), r2.to_json());
  EXPECT_EQ(read(dir / "curve.csv"), curve);
  EXPECT_EQ(b->flat_parameters(), weights);
  EXPECT_THROW(train(*b, two_crafter_tasks(), StopCriterion{}, 9'000, run), Error);
  fs::remove_all(dir);
}

// An archived run keeps its small files and drops checkpoint.bin (the replay). A caller that
// needs no final agent (the experiment's HF runs) reads it back as finished: nothing trains and
// no file changes. One that needs the final agent trains it again, to the same result.
TEST(Train, AFinishedRunWithoutItsCheckpointIsReadBackWhenNoAgentIsNeeded) {
  const auto dir = fresh_dir("archived");
  RunOptions run;
  run.seed = 5;
  run.dir = dir.string();
  auto a = crafter_agent(small_ppo(), 5);
  const auto r1 = train(*a, two_crafter_tasks(), StopCriterion{}, 8'000, run);
  const std::string curve = read(dir / "curve.csv");
  const std::string result = read(dir / "result.json");
  const auto weights = a->flat_parameters();
  ASSERT_TRUE(fs::remove(dir / "checkpoint.bin"));

  int episodes = 0;
  run.on_episode = [&](const EpisodeRecord&) { ++episodes; };
  run.needs_final_agent = false;
  auto b = crafter_agent(small_ppo(), 5);
  const auto untouched = b->flat_parameters();
  const auto r2 = train(*b, two_crafter_tasks(), StopCriterion{}, 8'000, run);
  EXPECT_EQ(episodes, 0);
  EXPECT_EQ(r2.to_json(), r1.to_json());
  EXPECT_EQ(b->flat_parameters(), untouched);
  EXPECT_EQ(read(dir / "curve.csv"), curve);
  EXPECT_EQ(read(dir / "result.json"), result);
  EXPECT_FALSE(fs::exists(dir / "checkpoint.bin"));

  // A damaged result.json with no checkpoint behind it names the way out that exists.
  std::ofstream(dir / "result.json", std::ios::trunc) << "{}";
  std::string m;
  try {
    train(*b, two_crafter_tasks(), StopCriterion{}, 8'000, run);
  } catch (const Error& e) {
    m = e.what();
  }
  EXPECT_NE(m.find("result.json' is damaged"), std::string::npos) << m;
  EXPECT_NE(m.find("no checkpoint"), std::string::npos) << m;
  std::ofstream(dir / "result.json", std::ios::trunc) << result;

  run.needs_final_agent = true;
  auto c = crafter_agent(small_ppo(), 5);
  const auto r3 = train(*c, two_crafter_tasks(), StopCriterion{}, 8'000, run);
  EXPECT_GT(episodes, 0);
  Json whole = Json::parse(result);
  whole.erase("wall_seconds");
  EXPECT_EQ(result_without_wall(dir / "result.json"), whole);
  EXPECT_EQ(csv_rows(dir / "curve.csv").size(),
            static_cast<std::size_t>(std::count(curve.begin(), curve.end(), '\n')));
  EXPECT_EQ(c->flat_parameters(), weights);
  EXPECT_EQ(r3.tasks, r1.tasks);
  EXPECT_TRUE(fs::exists(dir / "checkpoint.bin"));
  fs::remove_all(dir);
}

TEST(Train, PolicyCarriesAcrossTasks) {
  // Learn the 6x6 task to threshold; the 7x7 task then starts from that policy. Its first
  // evaluation (64 episodes on fixed seeds, before any training on 7x7) succeeds far more often
  // than a fresh agent's, and its first wave of training episodes (in start order) is shorter.
  const auto tasks = two_crafter_tasks();
  StopCriterion stop;
  stop.threshold = 0.9;
  struct Start {
    double first_wave_length = 0.0;
    double eval_success = 0.0;
    TrainResult result;
  };
  auto start_of = [&](Agent& agent, const std::vector<TrainTask>& ts, const std::string& name) {
    const auto dir = fresh_dir(name);
    const int task = static_cast<int>(ts.size()) - 1;
    double length = 0;
    int seen = 0;
    RunOptions run;
    run.seed = 3;
    run.dir = dir.string();
    run.eval.every = 1'000'000'000;  // at the target's step 0 and end only
    run.eval.episodes = 64;
    run.on_episode = [&](const EpisodeRecord& e) {
      if (e.task == task && seen < 64) {
        ++seen;
        length += e.length;
      }
    };
    Start s;
    s.result = train(agent, ts, stop, 300'000, run);
    s.first_wave_length = length / seen;
    const auto rows = csv_rows(dir / "eval.csv");
    EXPECT_EQ(rows[1][1], "0");
    s.eval_success = std::stod(rows[1][3]);
    fs::remove_all(dir);
    return s;
  };
  AgentConfig c;  // default PPO
  auto carried = crafter_agent(c, 7);
  TrainTask first = tasks[0];
  first.budget = 300'000;
  std::vector<TrainTask> seq = {first, tasks[1]};
  const Start a = start_of(*carried, seq, "carried");
  ASSERT_TRUE(a.result.tasks[0].steps_to_threshold.has_value());
  auto fresh = crafter_agent(c, 7);
  const Start b = start_of(*fresh, {tasks[1]}, "fresh");
  std::printf(
      "7x7 at its start: evaluated success %.2f carried, %.2f fresh; first-wave length "
      "%.1f carried, %.1f fresh\n",
      a.eval_success, b.eval_success, a.first_wave_length, b.first_wave_length);
  EXPECT_GT(a.eval_success, b.eval_success + 0.3);
  EXPECT_LT(a.first_wave_length, b.first_wave_length);
  // The second task of a sequence was recorded with its own steps to threshold.
  const TrainResult& r = a.result;
  ASSERT_EQ(r.tasks.size(), 2U);
  ASSERT_TRUE(r.total_steps_to_threshold.has_value());
  EXPECT_EQ(*r.total_steps_to_threshold, r.tasks[0].steps + *r.tasks[1].steps_to_threshold);
  EXPECT_LT(*r.tasks[1].steps_to_threshold, b.result.tasks[0].steps_to_threshold.value_or(300'000));
}

TEST(Train, ReseedGivesALoadedPolicyItsOwnSamples) {
  // Beam children load their parent's state, random stream included: without reseeding they
  // would all sample the same actions.
  for (const std::string algo : {"ppo", "reinforce"}) {
    AgentConfig c = small_ppo();
    c.algo = algo;
    const std::string parent = crafter_agent(c, 3)->save_state();
    auto env = env::make_env("crafter_grid", testing::small_navigate_task());
    std::vector<float> obs(64 * env->observation_space().flat_size());
    for (int i = 0; i < 64; ++i) {
      env->reset(static_cast<std::uint64_t>(i),
                 std::span<float>(obs).subspan(i * env->observation_space().flat_size(),
                                               env->observation_space().flat_size()));
    }
    auto sample = [&](std::optional<std::uint64_t> reseed) {
      auto child = crafter_agent(c, 1000);
      child->load_state(parent);
      if (reseed) child->reseed(*reseed);
      std::vector<float> actions(64);
      child->act(obs, actions, /*deterministic=*/false);
      return actions;
    };
    EXPECT_EQ(sample(std::nullopt), sample(std::nullopt)) << algo;
    EXPECT_EQ(sample(1), sample(1)) << algo;
    EXPECT_NE(sample(1), sample(2)) << algo;
    EXPECT_NE(sample(1), sample(std::nullopt)) << algo;
  }
}

TEST(Train, CloneIsIndependent) {
  auto a = crafter_agent(small_ppo(), 3);
  train(*a, {two_crafter_tasks()[0]}, StopCriterion{}, 4'000, {.seed = 1});
  auto b = a->clone();
  EXPECT_EQ(a->flat_parameters(), b->flat_parameters());
  auto c = a->clone();
  train(*b, {two_crafter_tasks()[1]}, StopCriterion{}, 4'000, {.seed = 1});
  EXPECT_NE(a->flat_parameters(), b->flat_parameters());
  // The clone's whole state was copied: the original, trained the same way, learns the same.
  EXPECT_EQ(c->flat_parameters(), a->flat_parameters());
  train(*a, {two_crafter_tasks()[1]}, StopCriterion{}, 4'000, {.seed = 1});
  EXPECT_EQ(a->flat_parameters(), b->flat_parameters());
  // A state of another shape is refused.
  AgentConfig other = small_ppo();
  other.section<PpoConfig>().hidden = {8};
  auto d = crafter_agent(other, 3);
  EXPECT_THROW(d->load_state(a->save_state()), Error);
}

std::unique_ptr<Agent> fixed_agent(int num_envs) {
  testing::register_test_envs();
  AgentConfig c;
  c.section<PpoConfig>().num_envs = num_envs;
  c.section<PpoConfig>().rollout_steps = 16;
  c.section<PpoConfig>().minibatches = 2;
  auto e = env::make_env("rl_fixed", oomdp::Task{});
  return make_agent(c, e->observation_space(), e->action_space(), 1);
}

TEST(Train, EpisodesAreReleasedInStartOrder) {
  // 4 envs, episodes of exactly 7 steps, segments of 16 batch steps (4 x 16 = 64 env steps):
  // each env ends 2 episodes per segment (at batch steps 7 and 14), the third is cut.
  const auto dir = fresh_dir("release");
  auto agent = fixed_agent(4);
  env::EnvOptions opts;
  opts.values["length"] = 7;
  TrainTask t = train_task({"rl_fixed", oomdp::Task{}, opts}, 640);
  t.stop_at_threshold = false;
  RunOptions run;
  run.dir = dir.string();
  run.checkpoint_every = 64;
  const auto r = train(*agent, {t}, StopCriterion{}, 640, run);
  const auto rows = csv_rows(dir / "curve.csv");
  ASSERT_EQ(rows.size(), 1U + 10 * 8);
  EXPECT_EQ(r.tasks[0].episodes, 80);
  EXPECT_EQ(r.tasks[0].steps, 640);
  // Start order within a segment: both first episodes of every env (start = segment start) come
  // before any second one, env by env; released at the segment's end for the second ones.
  ASSERT_EQ(rows[0][3], "start_step");
  ASSERT_EQ(rows[0][4], "release_step");
  ASSERT_EQ(rows[0][5], "env");
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(rows[1 + k][3], "0");
    EXPECT_EQ(rows[1 + k][5], std::to_string(k));
    EXPECT_EQ(rows[1 + k][0], "28");  // ended at batch step 7 (x 4 envs)
    EXPECT_EQ(rows[5 + k][3], "28");
    EXPECT_EQ(rows[5 + k][4], "56");
  }
  // Steps to threshold is the step of the release with which it first held (30 episodes).
  ASSERT_TRUE(r.tasks[0].steps_to_threshold.has_value());
  EXPECT_EQ(*r.tasks[0].steps_to_threshold, std::stoll(rows[30][4]));
  fs::remove_all(dir);
}

TEST(Train, EveryEpisodeThatEndsIsSeenEvenWhenItsBatchGoes) {
  // Episodes of 5 to 12 steps: at each segment's end some have ended while an earlier-started
  // one still runs. They are released when the batch goes, not dropped: the criterion and
  // curve.csv see every episode that ended.
  const auto dir = fresh_dir("segment_end");
  auto agent = fixed_agent(8);
  env::EnvOptions opts;
  opts.values["length"] = 5;
  opts.values["jitter"] = 7;
  TrainTask t = train_task({"rl_fixed", oomdp::Task{}, opts}, 128 * 20);
  t.stop_at_threshold = false;
  RunOptions run;
  run.dir = dir.string();
  run.checkpoint_every = 128;
  const long long before = testing::FixedEnv::ended().load();
  const auto r = train(*agent, {t}, StopCriterion{}, 128 * 20, run);
  const long long ended = testing::FixedEnv::ended().load() - before;
  const auto rows = csv_rows(dir / "curve.csv");
  EXPECT_EQ(r.tasks[0].episodes, ended);
  EXPECT_EQ(static_cast<long long>(rows.size()) - 1, ended);
  int at_segment_end = 0;  // released at a segment's end although it ended before
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const long long end = std::stoll(rows[i][0]), released = std::stoll(rows[i][4]);
    EXPECT_LE(std::stoll(rows[i][3]), end);
    EXPECT_LE(end, released);
    if (released % 128 == 0 && end < released) ++at_segment_end;
  }
  EXPECT_GT(at_segment_end, 0);
  fs::remove_all(dir);
}

TEST(Train, TargetGoesOnAfterTheThresholdUntilItsShareOfTheTotal) {
  auto agent = fixed_agent(4);
  TrainTask source = train_task({"rl_fixed", oomdp::Task{}, {}}, 1'000);
  TrainTask target = train_task({"rl_fixed", oomdp::Task{}, {}});
  target.until_total_steps = 2'000;
  target.stop_at_threshold = false;
  const auto r = train(*agent, {source, target}, StopCriterion{}, 5'000, {});
  ASSERT_EQ(r.tasks.size(), 2U);
  ASSERT_TRUE(r.tasks[0].steps_to_threshold.has_value());
  EXPECT_LT(r.tasks[0].steps, 1'000);  // the source stops at its threshold
  EXPECT_EQ(r.tasks[0].steps, *r.tasks[0].steps_to_threshold);
  ASSERT_TRUE(r.tasks[1].steps_to_threshold.has_value());
  EXPECT_LT(*r.tasks[1].steps_to_threshold, r.tasks[1].steps);
  EXPECT_GE(r.total_steps, 2'000);  // the whole run covers 2000 steps (to the batch)
  EXPECT_LT(r.total_steps, 2'000 + 4);
}

TEST(Train, EvaluationLeavesTrainingAsItWasAndIsWrittenToEvalCsv) {
  const auto plain = fresh_dir("noeval");
  const auto with = fresh_dir("witheval");
  std::string curves[2];
  for (int k = 0; k < 2; ++k) {
    auto agent = crafter_agent(small_ppo(), 21);
    RunOptions run;
    run.seed = 2;
    run.dir = (k == 0 ? plain : with).string();
    run.checkpoint_every = 3'000;
    if (k == 1) {
      run.eval.every = 2'000;
      run.eval.episodes = 6;
    }
    train(*agent, two_crafter_tasks(), StopCriterion{}, 9'000, run);
    curves[k] = curve_without_wall(fs::path(run.dir) / "curve.csv");
  }
  EXPECT_EQ(curves[0], curves[1]);
  EXPECT_FALSE(fs::exists(plain / "eval.csv"));
  const auto rows = csv_rows(with / "eval.csv");
  ASSERT_GE(rows.size(), 3U);
  EXPECT_EQ(rows[0][0], "task");
  // Only the last task is evaluated: at its step 0, at the first batch step past each multiple
  // of 2000, and at its end.
  EXPECT_EQ(rows[1][0], "1");
  EXPECT_EQ(rows[1][1], "0");
  long long prev = 0;
  for (std::size_t i = 2; i < rows.size(); ++i) {
    const long long step = std::stoll(rows[i][1]);
    EXPECT_GT(step, prev);
    prev = step;
    const double s = std::stod(rows[i][3]);
    EXPECT_GE(s, 0.0);
    EXPECT_LE(s, 1.0);
  }
  const Json result = Json::parse(read(with / "result.json"));
  EXPECT_EQ(prev, result["tasks"][1]["steps"].get<long long>());
  // The same weights give the same evaluation: run again from scratch.
  const auto again = fresh_dir("witheval2");
  auto agent = crafter_agent(small_ppo(), 21);
  RunOptions run;
  run.seed = 2;
  run.dir = again.string();
  run.checkpoint_every = 3'000;
  run.eval.every = 2'000;
  run.eval.episodes = 6;
  train(*agent, two_crafter_tasks(), StopCriterion{}, 9'000, run);
  EXPECT_EQ(read(again / "eval.csv"), read(with / "eval.csv"));
  fs::remove_all(plain);
  fs::remove_all(with);
  fs::remove_all(again);
}

// An evaluation's row is on disk when the evaluation ends, not at the next checkpoint: a run
// killed in between still shows what it measured. Every evaluation makes its envs before it
// plays, so the last one's maker sees the rows of all the evaluations before it.
TEST(Train, EachEvaluationRowIsOnDiskBeforeTheNextEvaluation) {
  const auto dir = fresh_dir("evalflush");
  auto tasks = two_crafter_tasks();
  const EnvMaker make = tasks[1].make_env;
  long long most_seen = 0;  // eval.csv's data rows, the most any env's making saw
  tasks[1].make_env = [&]() {
    const auto p = dir / "eval.csv";
    if (fs::exists(p)) {
      most_seen = std::max(most_seen, static_cast<long long>(csv_rows(p).size()) - 1);
    }
    return make();
  };
  auto agent = crafter_agent(small_ppo(), 21);
  RunOptions run;
  run.seed = 2;
  run.dir = dir.string();
  run.checkpoint_every = 1'000'000;  // no checkpoint before the run's end
  run.eval.every = 1'000;
  run.eval.episodes = 6;
  train(*agent, tasks, StopCriterion{}, 9'000, run);
  const long long rows = static_cast<long long>(csv_rows(dir / "eval.csv").size()) - 1;
  ASSERT_GE(rows, 3);
  EXPECT_EQ(most_seen, rows - 1);
  fs::remove_all(dir);
}

// The evaluation criterion: every task is evaluated, at its step 0 and then every eval_every
// steps; a task stops at its first passing evaluation, whose step is its steps to threshold.
TEST(Train, AnEvaluationCriterionStopsEachTaskAtItsFirstPassingEvaluation) {
  StopCriterion stop;
  stop.source = CriterionSource::kEvaluation;
  stop.eval_every = 1'000;
  stop.eval_episodes = 8;
  stop.eval_policy = EvalPolicy::kStochastic;
  stop.threshold = 0.5;
  const auto dir = fresh_dir("evalstop");
  auto agent = crafter_agent(small_ppo(), 3);
  RunOptions run;
  run.seed = 7;
  run.dir = dir.string();
  run.checkpoint_every = 4096;
  const auto r = train(*agent, two_crafter_tasks(), stop, 15'000, run);
  ASSERT_EQ(r.tasks.size(), 2U);
  const auto rows = csv_rows(dir / "eval.csv");
  int reached = 0;
  for (int t = 0; t < 2; ++t) {
    std::vector<std::pair<long long, double>> ev;  // task step, stochastic success
    for (std::size_t i = 1; i < rows.size(); ++i) {
      if (rows[i][0] == std::to_string(t))
        ev.emplace_back(std::stoll(rows[i][1]), std::stod(rows[i][3]));
    }
    ASSERT_FALSE(ev.empty()) << "task " << t << " was not evaluated";
    EXPECT_EQ(ev.front().first, 0);
    for (std::size_t i = 1; i < ev.size(); ++i) EXPECT_GE(ev[i].first - ev[i - 1].first, 1) << t;
    const auto pass =
        std::find_if(ev.begin(), ev.end(), [](const auto& e) { return e.second > 0.5; });
    const TaskResult& tr = r.tasks[t];
    if (pass != ev.end()) {
      ++reached;
      ASSERT_TRUE(tr.steps_to_threshold.has_value()) << t;
      EXPECT_EQ(*tr.steps_to_threshold, pass->first) << t;
      EXPECT_EQ(tr.steps, pass->first) << t;  // it stopped there
      EXPECT_EQ(pass + 1, ev.end()) << t;     // and was not evaluated again
      EXPECT_DOUBLE_EQ(tr.final_success_rate, pass->second) << t;
    } else {
      EXPECT_FALSE(tr.steps_to_threshold.has_value()) << t;
      EXPECT_EQ(ev.back().first, tr.steps) << t;  // the final policy is evaluated
    }
  }
  EXPECT_GE(reached, 1) << "the small navigate task is learnt within 15k steps";
  // A policy that passes from the start has learnt the task in 0 steps: rl_fixed's episodes
  // always succeed.
  auto fixed = fixed_agent(4);
  TrainTask a = train_task({"rl_fixed", oomdp::Task{}, {}}, 1'000);
  const auto rf = train(*fixed, {a, a}, stop, 1'000, {});
  ASSERT_TRUE(rf.tasks[1].steps_to_threshold.has_value());
  EXPECT_EQ(*rf.tasks[1].steps_to_threshold, 0);
  EXPECT_EQ(rf.total_steps, 0);
  EXPECT_EQ(rf.total_steps_to_threshold, 0);
  // One schedule per run: a run evaluation that differs from the criterion's is refused.
  RunOptions other;
  other.eval.every = 500;
  other.eval.episodes = 8;
  try {
    train(*fixed, {a}, stop, 1'000, other);
    FAIL() << "a second evaluation schedule was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("stop.eval_every"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(Train, AnEvaluationCriterionResumesBitForBit) {
  StopCriterion stop;
  stop.source = CriterionSource::kEvaluation;
  stop.eval_every = 1'500;
  stop.eval_episodes = 4;
  stop.threshold = 0.7;
  RunOptions run;
  run.seed = 3;
  run.checkpoint_every = 2048;
  const auto full = fresh_dir("evalfull");
  run.dir = full.string();
  auto a = crafter_agent(small_ppo(), 8);
  ASSERT_TRUE(train(*a, two_crafter_tasks(), stop, 12'000, run).finished);
  const auto cut = fresh_dir("evalcut");
  run.dir = cut.string();
  int sessions = 0;
  TrainResult rb;
  do {
    auto b = crafter_agent(small_ppo(), 8);
    run.stop_after_updates = 3 + sessions % 4;  // some sessions reach a segment's checkpoint
    rb = train(*b, two_crafter_tasks(), stop, 12'000, run);
    ASSERT_LT(++sessions, 300);
  } while (!rb.finished);
  EXPECT_GT(sessions, 3);
  EXPECT_EQ(result_without_wall(full / "result.json"), result_without_wall(cut / "result.json"));
  EXPECT_EQ(curve_without_wall(full / "curve.csv"), curve_without_wall(cut / "curve.csv"));
  EXPECT_EQ(read(full / "eval.csv"), read(cut / "eval.csv"));
  fs::remove_all(full);
  fs::remove_all(cut);
}

TEST(Train, DivergenceStopsWithClearErrorAndKeepsLastCheckpoint) {
  testing::register_test_envs();
  const auto dir = fresh_dir("nan");
  AgentConfig c = small_ppo();
  auto e = env::make_env("rl_point", oomdp::Task{});
  auto agent = make_agent(c, e->observation_space(), e->action_space(), 1);
  env::EnvOptions bad;
  bad.values["nan_after"] = 5;
  std::vector<TrainTask> tasks = {train_task({"rl_point", oomdp::Task{}, {}}, 2'048),
                                  train_task({"rl_point", oomdp::Task{}, bad})};
  RunOptions run;
  run.dir = dir.string();
  try {
    train(*agent, tasks, StopCriterion{}, 10'000, run);
    FAIL() << "no error";
  } catch (const Error& err) {
    const std::string m = err.what();
    EXPECT_NE(m.find("NaN"), std::string::npos) << m;
    EXPECT_NE(m.find("checkpoint"), std::string::npos) << m;
    EXPECT_NE(m.find("task 2"), std::string::npos) << m;
  }
  // The checkpoint of the end of task 1 is intact and finite: resuming diverges again at once
  // (same error), rather than failing to read the checkpoint.
  ASSERT_TRUE(fs::exists(dir / "checkpoint.bin"));
  auto again = make_agent(c, e->observation_space(), e->action_space(), 1);
  try {
    train(*again, tasks, StopCriterion{}, 10'000, run);
    FAIL() << "no error";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("NaN"), std::string::npos);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lfgen::rl
