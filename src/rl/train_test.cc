// train(): determinism, run directories (resume, finished runs, config checks), carrying a
// policy across tasks, clones, divergence detection.
#include "rl/train.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/error.h"
#include "env/registry.h"
#include "rl/test_envs_test.h"

namespace lfgen::rl {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("lfgen_rl_" + name + "_" + std::to_string(static_cast<long>(getpid())));
  fs::remove_all(p);
  return p;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// curve.csv without its wall-clock columns (wall_seconds, steps_per_second).
std::string curve_without_wall(const fs::path& p) {
  std::istringstream in(read(p));
  std::string line, out;
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cols.push_back(c);
    EXPECT_EQ(cols.size(), 12U) << line;
    for (std::size_t i = 0; i < cols.size(); ++i) {
      if (i == 6 || i == 7) continue;
      out += cols[i] + ",";
    }
    out += "\n";
  }
  return out;
}

Json result_without_wall(const fs::path& p) {
  Json j = Json::parse(read(p));
  j.erase("wall_seconds");
  return j;
}

AgentConfig small_ppo() {
  AgentConfig c;
  c.ppo.num_envs = 8;
  c.ppo.rollout_steps = 64;
  return c;
}

std::vector<TrainTask> two_crafter_tasks() {
  const auto a = testing::small_navigate_task();
  const auto b = a.with_value("arena", "width", 7).with_value("arena", "height", 7);
  return {{"crafter_grid", a, {}, 20'000}, {"crafter_grid", b, {}, 0}};
}

std::unique_ptr<Agent> crafter_agent(const AgentConfig& c, std::uint64_t seed) {
  auto e = env::make_env("crafter_grid", testing::small_navigate_task());
  return make_agent(c, e->observation_space(), e->action_space(), seed);
}

TEST(Train, SameSeedSameCurve) {
  for (Algo algo : {Algo::kPpo, Algo::kReinforce}) {
    AgentConfig c = small_ppo();
    c.algo = algo;
    std::string curves[2];
    for (int k = 0; k < 2; ++k) {
      const auto dir = fresh_dir(std::string("det") + algo_name(algo) + std::to_string(k));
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
    EXPECT_EQ(curves[0], curves[1]) << algo_name(algo);
  }
}

TEST(Train, KilledAndResumedEqualsUninterrupted) {
  for (Algo algo : {Algo::kPpo, Algo::kReinforce}) {
    AgentConfig c = small_ppo();
    c.algo = algo;
    RunOptions run;
    run.seed = 9;
    run.checkpoint_every = 2048;
    const auto full = fresh_dir(std::string("full") + algo_name(algo));
    run.dir = full.string();
    auto a = crafter_agent(c, 4);
    const auto ra = train(*a, two_crafter_tasks(), StopCriterion{}, 15'000, run);
    ASSERT_TRUE(ra.finished);

    const auto cut = fresh_dir(std::string("cut") + algo_name(algo));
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
        << algo_name(algo);
    EXPECT_EQ(curve_without_wall(full / "curve.csv"), curve_without_wall(cut / "curve.csv"))
        << algo_name(algo);
    fs::remove_all(full);
    fs::remove_all(cut);
  }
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

TEST(Train, PolicyCarriesAcrossTasks) {
  // Learn the 6x6 task to threshold; the 7x7 task then starts from that policy: its first
  // episodes are far shorter than a fresh agent's (a random walk finds the tree too, slowly).
  const auto tasks = two_crafter_tasks();
  StopCriterion stop;
  stop.threshold = 0.9;
  auto first_lengths = [&](Agent& agent, const std::vector<TrainTask>& ts, int task) {
    double length = 0;
    int seen = 0;
    RunOptions run;
    run.seed = 3;
    run.on_episode = [&](const EpisodeRecord& e) {
      if (e.task == task && seen < 64) {
        ++seen;
        length += e.length;
      }
    };
    const auto r = train(agent, ts, stop, 300'000, run);
    return std::make_pair(length / seen, r);
  };
  AgentConfig c;  // default PPO
  auto carried = crafter_agent(c, 7);
  std::vector<TrainTask> seq = {{tasks[0].env_name, tasks[0].task, {}, 300'000}, tasks[1]};
  const auto [carried_length, r] = first_lengths(*carried, seq, 1);
  ASSERT_TRUE(r.tasks[0].steps_to_threshold.has_value());
  auto fresh = crafter_agent(c, 7);
  const auto [fresh_length, r2] = first_lengths(*fresh, {tasks[1]}, 0);
  std::printf("first 64 episodes on 7x7: mean length %.1f carried, %.1f fresh\n", carried_length,
              fresh_length);
  EXPECT_LT(carried_length, 0.5 * fresh_length);
  // The second task of a sequence was recorded with its own steps to threshold.
  ASSERT_EQ(r.tasks.size(), 2U);
  ASSERT_TRUE(r.total_steps_to_threshold.has_value());
  EXPECT_EQ(*r.total_steps_to_threshold, r.tasks[0].steps + *r.tasks[1].steps_to_threshold);
  EXPECT_LT(*r.tasks[1].steps_to_threshold, r2.tasks[0].steps_to_threshold.value_or(300'000));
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
  other.ppo.hidden = {8};
  auto d = crafter_agent(other, 3);
  EXPECT_THROW(d->load_state(a->save_state()), Error);
}

TEST(Train, DivergenceStopsWithClearErrorAndKeepsLastCheckpoint) {
  testing::register_test_envs();
  const auto dir = fresh_dir("nan");
  AgentConfig c = small_ppo();
  auto e = env::make_env("rl_point", oomdp::Task{});
  auto agent = make_agent(c, e->observation_space(), e->action_space(), 1);
  env::EnvOptions bad;
  bad.values["nan_after"] = 5;
  std::vector<TrainTask> tasks = {{"rl_point", oomdp::Task{}, {}, 2'048},
                                  {"rl_point", oomdp::Task{}, bad, 0}};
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
