// train() with the HF teacher (TrainTask::mix): a crafter PPO run of two tasks resumes bit for
// bit after cuts, its cap holds, the criterion sees the target alone; a DDPG + HER run on the
// arm mixes two goals in one replay.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <sstream>

#include "base/error.h"
#include "env/registry.h"
#include "rl/her_config.h"
#include "rl/ppo_config.h"
#include "rl/run_files_test.h"
#include "rl/test_envs_test.h"
#include "rl/train.h"

namespace lfgen::rl {
namespace {

namespace fs = std::filesystem;

using run_files::curve_without_wall;
using run_files::fresh_dir;
using run_files::read;
using run_files::result_without_wall;

// The target (7 x 7 arena) drawn with one source (the 6 x 6 one), the source capped.
std::vector<TrainTask> crafter_mix(long long cap) {
  const auto a = testing::small_navigate_task();
  const auto b = a.with_value("arena", "width", 7).with_value("arena", "height", 7);
  auto mix = std::make_shared<TaskMix>();
  mix->sources.push_back(train_task({"crafter_grid", a, {}}));
  mix->teacher.window = 8;
  mix->teacher.epsilon = 0.2;
  mix->teacher.cap = cap;
  mix->teacher.prior = {2.0, 1.0};
  TrainTask target = train_task({"crafter_grid", b, {}});
  target.mix = mix;
  return {target};
}

std::unique_ptr<Agent> crafter_agent(std::uint64_t seed) {
  AgentConfig c;
  c.section<PpoConfig>().num_envs = 8;
  c.section<PpoConfig>().rollout_steps = 64;
  auto e = env::make_env("crafter_grid", testing::small_navigate_task());
  return make_agent(c, e->observation_space(), e->action_space(), seed);
}

TEST(TeacherTrain, CrafterPpoResumesBitForBitAndItsCapHolds) {
  const long long cap = 4000, budget = 14'000;
  RunOptions run;
  run.seed = 6;
  run.checkpoint_every = 2048;
  run.eval = {3000, 4};
  const auto full = fresh_dir("teacher_full");
  run.dir = full.string();
  auto a = crafter_agent(3);
  const TrainResult ra = train(*a, crafter_mix(cap), StopCriterion{}, budget, run);
  ASSERT_TRUE(ra.finished);
  // Every HF step of both tasks is the one task's.
  ASSERT_EQ(ra.tasks.size(), 1U);
  EXPECT_EQ(ra.tasks[0].steps, ra.total_steps);
  EXPECT_EQ(ra.total_steps_to_threshold, ra.tasks[0].steps_to_threshold);
  const Json report = Json::parse(read(full / "teacher.json"));
  const Json& src = report.at("tasks")[0];
  const Json& tgt = report.at("tasks")[1];
  EXPECT_LE(src.at("steps").get<long long>(), cap);
  EXPECT_GT(src.at("steps").get<long long>(), cap / 2);
  EXPECT_GT(src.at("draws").get<long long>(), 0);
  EXPECT_TRUE(tgt.at("target").get<bool>());
  EXPECT_EQ(src.at("steps").get<long long>() + tgt.at("steps").get<long long>(), ra.total_steps);
  // curve.csv holds the target's episodes alone, each released once.
  std::istringstream curve(read(full / "curve.csv"));
  std::string line;
  long long rows = -1;
  while (std::getline(curve, line)) ++rows;
  EXPECT_EQ(rows, ra.tasks[0].episodes);
  EXPECT_LE(rows, tgt.at("episodes").get<long long>());
  EXPECT_GT(rows, tgt.at("episodes").get<long long>() - 8);  // at most a batch dropped per cut
  const Json config = Json::parse(read(full / "config.json"));
  EXPECT_EQ(config.at("tasks")[0].at("teacher").at("config").at("cap"), cap);

  const auto cut = fresh_dir("teacher_cut");
  run.dir = cut.string();
  int sessions = 0;
  TrainResult rb;
  std::unique_ptr<Agent> b;
  do {
    b = crafter_agent(3);
    run.stop_after_updates = 3 + sessions % 4;
    rb = train(*b, crafter_mix(cap), StopCriterion{}, budget, run);
    ASSERT_LT(++sessions, 300);
  } while (!rb.finished);
  EXPECT_GT(sessions, 3);
  EXPECT_EQ(result_without_wall(full / "result.json"), result_without_wall(cut / "result.json"));
  EXPECT_EQ(curve_without_wall(full / "curve.csv"), curve_without_wall(cut / "curve.csv"));
  EXPECT_EQ(read(full / "eval.csv"), read(cut / "eval.csv"));
  EXPECT_EQ(read(full / "teacher.json"), read(cut / "teacher.json"));
  EXPECT_EQ(a->flat_parameters(), b->flat_parameters());
  fs::remove_all(full);
  fs::remove_all(cut);
}

TEST(TeacherTrain, OnlyTheLastTaskMayHaveATeacher) {
  auto tasks = crafter_mix(0);
  tasks.insert(tasks.begin(), tasks.front());
  auto agent = crafter_agent(1);
  EXPECT_THROW(train(*agent, tasks, StopCriterion{}, 1000), Error);
}

oomdp::Task panda_task(const std::string& goal) {
  return oomdp::Task(goal,
                     {{"workspace", "wall", {{"length", 0.3}, {"width", 0.3}, {"height", 0.2}}},
                      {"cubes", "object", {{"count", 1.0}}}});
}

TEST(TeacherTrain, HerOnTheArmMixesTwoGoalsInOneReplay) {
  AgentConfig c;
  c.algo = "her";
  c.section<HerConfig>().hidden = {32, 32};
  c.section<HerConfig>().batch_size = 32;
  c.section<HerConfig>().update_every = 25;
  c.section<HerConfig>().gradient_steps = 2;
  auto mix = std::make_shared<TaskMix>();
  mix->sources.push_back(train_task({"panda_pick_place", panda_task("reach"), {}}));
  mix->teacher.window = 4;
  TrainTask target = train_task({"panda_pick_place", panda_task("pick"), {}});
  target.mix = mix;
  auto probe = env::make_env("panda_pick_place", panda_task("pick"));
  std::string reports[2], curves[2];
  for (int k = 0; k < 2; ++k) {
    const auto dir = fresh_dir("teacher_her" + std::to_string(k));
    auto agent = make_agent_for(c, *probe, 2);
    RunOptions run;
    run.seed = 1;
    run.dir = dir.string();
    run.checkpoint_every = 400;
    const TrainResult r = train(*agent, {target}, StopCriterion{}, 1200, run);
    ASSERT_TRUE(r.finished);
    const Json report = Json::parse(read(dir / "teacher.json"));
    EXPECT_GT(report.at("tasks")[0].at("draws").get<long long>(), 0);
    EXPECT_GT(report.at("tasks")[1].at("draws").get<long long>(), 0);
    for (double p : agent->flat_parameters()) ASSERT_TRUE(std::isfinite(p));
    reports[k] = read(dir / "teacher.json");
    curves[k] = curve_without_wall(dir / "curve.csv");
    fs::remove_all(dir);
  }
  EXPECT_EQ(reports[0], reports[1]);
  EXPECT_EQ(curves[0], curves[1]);
}

}  // namespace
}  // namespace lfgen::rl
