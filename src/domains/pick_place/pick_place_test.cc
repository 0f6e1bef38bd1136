// What both pick-and-place envs share: reading a task (every task inside the spec's ranges
// builds in its fidelity, anything else is refused naming the problem), options, the step
// preconditions.
#include "domains/pick_place/pick_place.h"

#include <cmath>

#include <gtest/gtest.h>

#include "base/error.h"
#include "domains/pick_place/test_util.h"
#include "env/registry.h"

namespace lfgen::domains::pick_place {
namespace {

using testing::pick_place_task;

std::string error_of(const std::string& env, const oomdp::Task& task,
                     std::map<std::string, double> options = {}) {
  env::EnvOptions o;
  o.values = std::move(options);
  try {
    env::make_env(env, task, o);
  } catch (const Error& e) {
    std::string why;
    EXPECT_FALSE(env::can_build(env, task, o, &why)) << "can_build must agree with make";
    EXPECT_EQ(why, e.what());
    return e.what();
  }
  EXPECT_TRUE(env::can_build(env, task, o));
  return "";
}

TEST(PickPlaceTask, ReadsByClass) {
  // Objects named anything; the cubes counted over every object of class `object`.
  const oomdp::Task t("pick", {{"box", "wall", {{"length", 3}, {"width", 4}, {"height", 5}}},
                               {"a", "object", {{"count", 1}}},
                               {"b", "object", {{"count", 1}}}});
  const PickPlaceTask r = read_task(t, {1, 8, true, "cells"}, "x");
  EXPECT_EQ(r.goal, Goal::kPick);
  EXPECT_EQ(r.length, 3);
  EXPECT_EQ(r.width, 4);
  EXPECT_EQ(r.height, 5);
  EXPECT_EQ(r.objects, 2);
}

TEST(PickPlaceTask, EveryTaskInsideTheSpecsRangesBuilds) {
  // LF: every size 1..8 per axis, 1 or 2 cubes, every goal (3072 tasks).
  for (int x = 1; x <= 8; ++x) {
    for (int y = 1; y <= 8; ++y) {
      for (int z = 1; z <= 8; ++z) {
        for (int n = 1; n <= 2; ++n) {
          for (const char* g : {"reach", "pick", "pick_and_place"}) {
            const auto task = pick_place_task(g, x, y, z, n);
            ASSERT_TRUE(env::can_build("pick_place_grid", task)) << task.describe();
            auto e = env::make_env("pick_place_grid", task);
            std::vector<float> obs(GridEnv::kObsSize);
            e->reset(std::uint64_t(x * 1000 + y * 100 + z * 10 + n), obs);
            ASSERT_TRUE(e->observation_space().contains(obs)) << task.describe();
          }
        }
      }
    }
  }
  // HF: the corners and middle of [0.05, 0.4]^3, 1 or 2 cubes, every goal.
  for (double x : {0.05, 0.225, 0.4}) {
    for (double y : {0.05, 0.4}) {
      for (double z : {0.05, 0.1, 0.4}) {
        for (int n = 1; n <= 2; ++n) {
          for (const char* g : {"reach", "pick", "pick_and_place"}) {
            const auto task = pick_place_task(g, x, y, z, n);
            ASSERT_TRUE(env::can_build("panda_pick_place", task)) << task.describe();
            if (std::string(g) != "pick") continue;  // one env per size is enough
            auto e = env::make_env("panda_pick_place", task);
            std::vector<float> obs(PandaEnv::kObsSize);
            for (std::uint64_t seed = 0; seed < 3; ++seed) {
              e->reset(seed, obs);
              ASSERT_TRUE(e->observation_space().contains(obs)) << task.describe();
            }
          }
        }
      }
    }
  }
}

TEST(PickPlaceTask, OutOfRangeTasksAreRefusedNamingTheProblem) {
  struct Bad {
    const char* env;
    oomdp::Task task;
    const char* says;
  };
  const Bad bad[] = {
      {"pick_place_grid", pick_place_task("pick", 0, 4, 4), "workspace.length = 0 is out of range"},
      {"pick_place_grid", pick_place_task("pick", 4, 9, 4), "workspace.width = 9 is out of range"},
      {"pick_place_grid", pick_place_task("pick", 4, 4, 2.5), "must be an integer in [1, 8] cells"},
      {"pick_place_grid", pick_place_task("pick", 4, 4, 4, 3), "object.count"},
      {"pick_place_grid", pick_place_task("pick", 4, 4, 4, 0),
       "must be 1 (the cube to place) or 2"},
      {"pick_place_grid", pick_place_task("stack", 4, 4, 4), "unknown pick-and-place goal 'stack'"},
      {"panda_pick_place", pick_place_task("pick", 0.04, 0.3, 0.2), "in [0.05, 0.4] m"},
      {"panda_pick_place", pick_place_task("pick", 0.3, 0.41, 0.2), "workspace.width = 0.41"},
      {"panda_pick_place", pick_place_task("pick", 0.3, 0.3, NAN), "workspace.height = nan"},
      {"panda_pick_place", pick_place_task("pick", 0.3, 0.3, 0.2, 3), "object.count"},
      {"panda_pick_place", oomdp::Task("pick", {{"cubes", "object", {{"count", 1}}}}),
       "exactly one object of class wall"},
      {"panda_pick_place",
       oomdp::Task("pick", {{"ws", "wall", {{"length", 0.1}, {"width", 0.1}, {"height", 0.1}}},
                            {"ws2", "wall", {{"length", 0.1}, {"width", 0.1}, {"height", 0.1}}}}),
       "this one has 2"},
      {"panda_pick_place", oomdp::Task("pick", {{"ws", "wall", {{"length", 0.1}, {"width", 0.1}}}}),
       "lacks parameter 'height'"},
      {"panda_pick_place",
       oomdp::Task("pick", {{"ws", "wall", {{"length", 0.1}, {"width", 0.1}, {"height", 0.1}}},
                            {"t", "tree", {{"count", 1}}}}),
       "class 'tree', which the pick-and-place envs do not know"},
      {"panda_pick_place",
       oomdp::Task(
           "pick",
           {{"ws", "wall", {{"length", 0.1}, {"width", 0.1}, {"height", 0.1}, {"depth", 1}}}}),
       "parameter 'depth', unknown here"},
  };
  for (const auto& b : bad) {
    const std::string msg = error_of(b.env, b.task);
    EXPECT_NE(msg.find(b.says), std::string::npos) << b.env << ": " << msg;
    EXPECT_NE(msg.find(b.env), std::string::npos) << "the message names the env: " << msg;
  }
  // Options: unknown names and bad values.
  const auto ok = pick_place_task("pick", 4, 4, 4);
  for (const char* env : {"pick_place_grid", "panda_pick_place"}) {
    const auto task =
        std::string(env) == "pick_place_grid" ? ok : pick_place_task("pick", 0.2, 0.2, 0.2);
    EXPECT_NE(error_of(env, task, {{"max_step", 5}}).find("valid options: "), std::string::npos);
    EXPECT_NE(error_of(env, task, {{"max_steps", 0}}).find("max_steps = 0"), std::string::npos);
    EXPECT_NE(error_of(env, task, {{"goal_reward", INFINITY}})
                  .find("goal_reward must be a finite number"),
              std::string::npos);
    EXPECT_EQ(error_of(env, task, {{"max_steps", 7}, {"step_reward", 0}}), "");
  }
}

TEST(PickPlaceTask, StepPreconditionsNameTheProblem) {
  const env::Space box = env::Space::box({4}, -1.0F, 1.0F);
  const float good[4] = {0, 1, -1, 0.5F};
  EXPECT_NO_THROW(check_step("e", false, box, good));
  EXPECT_THROW(check_step("e", true, box, good), Error);
  const float bad[4] = {0, 1.5F, 0, 0};
  try {
    check_step("e", false, box, bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("action [0, 1.5, 0, 0] (4 floats) is outside"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(check_step("e", false, box, std::span<const float>(good, 3)), Error);
  const env::Space d = env::Space::discrete(7);
  const float six[1] = {6}, seven[1] = {7};
  EXPECT_NO_THROW(check_step("e", false, d, six));
  EXPECT_THROW(check_step("e", false, d, seven), Error);
}

TEST(PickPlaceTask, TwoViewsShowBothViews) {
  const TwoViews v{0, 6, 0, 6, 0, 4, 1};
  const env::WorldBox b = v.world_box();
  EXPECT_LT(b.x0, 0);
  EXPECT_GT(b.x1, 6 + 1 + 6);  // top view, gap, side view
  EXPECT_LT(b.y0, 0);
  EXPECT_GT(b.y1, 6);
  EXPECT_EQ(v.side_dx(), 7);
}

}  // namespace
}  // namespace lfgen::domains::pick_place
