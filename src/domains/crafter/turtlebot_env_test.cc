// crafter_turtlebot: exact dynamics on fixed layouts, expected values worked out by hand (the
// distances below are the geometry of the layout, written out; proximity = 1 - d / 5.7).
#include "domains/crafter/turtlebot_env.h"

#include <cmath>

#include <gtest/gtest.h>

#include "base/error.h"
#include "domains/crafter/test_util.h"

namespace lfgen::domains::crafter {
namespace {

using testing::act;
using testing::crafter_task;
using testing::make;

constexpr const char* kBot = "crafter_turtlebot";
constexpr double kPi = 3.14159265358979323846;

float prox(double d) {
  return static_cast<float>(1.0 - d / 5.7);
}
int slot(int b, int s) {
  return 4 * b + s;
}

// 3 x 3 m arena, robot at (1.0, 1.5) heading +x; tree centred at (2.0, 1.5) (square
// [1.85, 2.15] x [1.35, 1.65]), rock at (1.0, 0.5), table at (0.4, 2.6).
Json probe_layout(double x = 1.0, double y = 1.5, double heading = 0.0) {
  return {{"agent", {{"x", x}, {"y", y}, {"heading", heading}}},
          {"trees", {{2.0, 1.5}}},
          {"rocks", {{1.0, 0.5}}},
          {"tables", {{0.4, 2.6}}}};
}

TEST(TurtlebotEnv, SpacesHave83Values) {
  auto e = make(kBot, crafter_task("craft", 3, 3, 4, 2, 1));
  EXPECT_EQ(e->observation_space().flat_size(), 83);
  EXPECT_EQ(e->action_space().n(), 5);
  EXPECT_EQ(e->max_episode_steps(), 600);
}

TEST(TurtlebotEnv, BeamProximitiesOfAKnownLayout) {
  auto e = make(kBot, crafter_task("craft", 3, 3, 1, 1, 1), probe_layout());
  std::vector<float> obs(83);
  e->reset(0, obs);
  // Beam 0 (+x): the tree's left face x = 1.85, d = 0.85.
  EXPECT_EQ(obs[slot(0, 1)], prox(0.85));
  EXPECT_EQ(obs[slot(0, 0)], 0.0F);
  // Beam 5 (+y): the wall y = 3, d = 1.5.
  EXPECT_FLOAT_EQ(obs[slot(5, 0)], prox(1.5));
  // Beam 10 (-x): the wall x = 0, d = 1.0.
  EXPECT_FLOAT_EQ(obs[slot(10, 0)], prox(1.0));
  // Beam 15 (-y): the rock's top face y = 0.65, d = 0.85.
  EXPECT_FLOAT_EQ(obs[slot(15, 2)], prox(0.85));
  // Beam 7 (126 deg): enters the table's bottom face y = 2.45 at x = 1 - 0.95 / tan(54 deg)
  // = 0.310 (inside [0.25, 0.55]), d = 0.95 / sin(126 deg) = 1.1743.
  EXPECT_FLOAT_EQ(obs[slot(7, 3)], prox(0.95 / std::sin(126.0 * kPi / 180)));
  // Beam 2 (36 deg): misses the tree (y = 2.12 at x = 1.85), hits the wall x = 3 at
  // d = 2 / cos(36 deg) = 2.472 before y = 3 (1.5 / sin 36 = 2.552).
  EXPECT_FLOAT_EQ(obs[slot(2, 0)], prox(2.0 / std::cos(36.0 * kPi / 180)));
  // Beam 1 (18 deg): y at x = 1.85 is 1.5 + 0.85 tan 18 = 1.776 > 1.65: misses; wall x = 3.
  EXPECT_FLOAT_EQ(obs[slot(1, 0)], prox(2.0 / std::cos(18.0 * kPi / 180)));
  // Exactly one slot per beam is set, and the inventory is empty.
  for (int b = 0; b < 20; ++b) {
    int set = 0;
    for (int s = 0; s < 4; ++s) set += obs[slot(b, s)] != 0.0F;
    EXPECT_EQ(set, 1) << "beam " << b;
  }
  EXPECT_EQ(obs[80] + obs[81] + obs[82], 0.0F);
}

TEST(TurtlebotEnv, TurnsArePiOverNine) {
  auto e = make(kBot, crafter_task("craft", 3, 3, 1, 1, 1), probe_layout());
  std::vector<float> obs(83);
  e->reset(0, obs);
  for (int i = 0; i < 9; ++i) act(*e, kTurnLeft, obs);  // 9 * 20 deg = 180 deg: facing -x
  EXPECT_FLOAT_EQ(obs[slot(0, 0)], prox(1.0));
  EXPECT_FLOAT_EQ(obs[slot(10, 1)], prox(0.85));  // the tree is behind
  EXPECT_NEAR(e->state_json()["agent"]["heading"].get<double>(), kPi, 1e-12);
  for (int i = 0; i < 9; ++i) act(*e, kTurnRight, obs);
  EXPECT_EQ(obs[slot(0, 1)], prox(0.85));
}

TEST(TurtlebotEnv, ForwardMovesBlockedByItemAndWall) {
  const auto task = crafter_task("craft", 3, 3, 1, 1, 1);
  std::vector<float> obs(83);
  // Free move: 0.25 m along +y.
  auto e = make(kBot, task, probe_layout(1.0, 1.5, kPi / 2));
  e->reset(0, obs);
  auto r = act(*e, kForward, obs);
  EXPECT_EQ(r.reward, -1.0F);
  EXPECT_NEAR(e->state_json()["agent"]["y"].get<double>(), 1.75, 1e-12);
  EXPECT_NEAR(e->state_json()["agent"]["x"].get<double>(), 1.0, 1e-12);
  // The tree's face is 0.2 m ahead: the 0.25 m segment would cross it; -1, no move.
  e = make(kBot, task, probe_layout(1.65, 1.5, 0.0));
  e->reset(0, obs);
  r = act(*e, kForward, obs);
  EXPECT_EQ(r.reward, -1.0F);
  EXPECT_EQ(e->state_json()["agent"]["x"].get<double>(), 1.65);
  // The wall is 0.1 m ahead: -10, no move.
  e = make(kBot, task, probe_layout(2.9, 0.2, 0.0));
  e->reset(0, obs);
  r = act(*e, kForward, obs);
  EXPECT_EQ(r.reward, -10.0F);
  EXPECT_EQ(e->state_json()["agent"]["x"].get<double>(), 2.9);
  // Exactly 0.25 m from the wall: the move ends on it and is allowed.
  e = make(kBot, task, probe_layout(2.75, 0.2, 0.0));
  e->reset(0, obs);
  r = act(*e, kForward, obs);
  EXPECT_EQ(r.reward, -1.0F);
  EXPECT_NEAR(e->state_json()["agent"]["x"].get<double>(), 3.0, 1e-12);
  EXPECT_EQ(obs[slot(0, 0)], 1.0F);
  r = act(*e, kForward, obs);  // now any forward move leaves the arena
  EXPECT_EQ(r.reward, -10.0F);
  // The wall penalty is an option.
  e = make(kBot, task, probe_layout(2.9, 0.2, 0.0), {{"wall_penalty", -3}});
  e->reset(0, obs);
  EXPECT_EQ(act(*e, kForward, obs).reward, -3.0F);
}

TEST(TurtlebotEnv, InFrontMeansWithinReachAndPiOverNine) {
  const auto task = crafter_task("craft", 3, 3, 1, 1, 1);
  std::vector<float> obs(83);
  // 0.4 m from the tree's centre, straight at it: in front; break gives a wood.
  auto e = make(kBot, task, probe_layout(1.6, 1.5, 0.0));
  e->reset(0, obs);
  act(*e, kBreak, obs);
  EXPECT_EQ(obs[80], 1.0F);
  EXPECT_EQ(obs[slot(0, 1)], 0.0F);  // the tree is gone
  EXPECT_FLOAT_EQ(obs[slot(0, 0)], prox(1.4));
  // Centre at 25 degrees off the heading: not in front.
  e = make(kBot, task, probe_layout(2.0 - 0.4 * std::cos(0.436), 1.5 - 0.4 * std::sin(0.436), 0));
  e->reset(0, obs);
  act(*e, kBreak, obs);
  EXPECT_EQ(obs[80], 0.0F);
  // At 15 degrees: in front.
  e = make(kBot, task, probe_layout(2.0 - 0.4 * std::cos(0.262), 1.5 - 0.4 * std::sin(0.262), 0));
  e->reset(0, obs);
  act(*e, kBreak, obs);
  EXPECT_EQ(obs[80], 1.0F);
  // 0.5 m away: out of reach (default 0.45), in reach with reach = 0.6.
  e = make(kBot, task, probe_layout(1.5, 1.5, 0.0));
  e->reset(0, obs);
  act(*e, kBreak, obs);
  EXPECT_EQ(obs[80], 0.0F);
  e = make(kBot, task, probe_layout(1.5, 1.5, 0.0), {{"reach", 0.6}});
  e->reset(0, obs);
  act(*e, kBreak, obs);
  EXPECT_EQ(obs[80], 1.0F);
}

TEST(TurtlebotEnv, BreakBonusOnlyInSourceTasks) {
  const auto task = crafter_task("craft", 3, 3, 3, 1, 1);
  const Json layout = {{"agent", {{"x", 1.5}, {"y", 1.5}, {"heading", 0.0}}},
                       {"trees", {{1.9, 1.5}, {1.1, 1.5}, {1.5, 1.9}}},
                       {"rocks", {{1.5, 1.1}}},
                       {"tables", {{2.6, 2.6}}}};
  for (int source = 0; source <= 1; ++source) {
    auto e = make(kBot, task, layout, {}, source ? env::TaskRole::kSource : env::TaskRole::kTarget);
    std::vector<float> obs(83);
    e->reset(0, obs);
    const float bonus = source ? 50.0F : -1.0F;
    EXPECT_EQ(act(*e, kBreak, obs).reward, bonus);        // tree 1 of min(2, 3)
    EXPECT_EQ(act(*e, kBreak, obs).reward, -1.0F);        // nothing in front
    for (int i = 0; i < 9; ++i) act(*e, kTurnLeft, obs);  // heading pi
    EXPECT_EQ(act(*e, kBreak, obs).reward, bonus);        // tree 2 of 2
    for (int i = 0; i < 9; ++i) act(*e, kTurnRight, obs);
    for (int i = 0; i < 4; ++i) act(*e, kTurnLeft, obs);  // 80 deg: the tree at 90 deg is in
    EXPECT_EQ(act(*e, kBreak, obs).reward, -1.0F);        // front, but a third tree: no bonus
    EXPECT_EQ(obs[80], 3.0F);
    for (int i = 0; i < 9; ++i) act(*e, kTurnRight, obs);  // -100 deg: the rock at -90 deg
    EXPECT_EQ(act(*e, kBreak, obs).reward, bonus);
    EXPECT_EQ(obs[81], 1.0F);
  }
}

TEST(TurtlebotEnv, CraftConsumesTwoWoodAndOneStone) {
  const Json layout = {{"agent", {{"x", 1.0}, {"y", 1.0}, {"heading", 0.0}}},
                       {"trees", Json::array()},
                       {"rocks", Json::array()},
                       {"tables", {{1.4, 1.0}}}};
  std::vector<float> obs(83);
  auto poor = make(kBot, crafter_task("craft", 2, 2, 0, 0, 1, 2, 0), layout);
  poor->reset(0, obs);
  EXPECT_FALSE(act(*poor, kCraft, obs).success);
  EXPECT_EQ(obs[82], 0.0F);
  auto e = make(kBot, crafter_task("craft", 2, 2, 0, 0, 1, 2, 1), layout);
  e->reset(0, obs);
  act(*e, kTurnLeft, obs);  // 20 degrees off: the table is still in front (within pi/9)
  act(*e, kTurnLeft, obs);  // 40 degrees off: not
  EXPECT_FALSE(act(*e, kCraft, obs).success);
  act(*e, kTurnRight, obs);
  const auto r = act(*e, kCraft, obs);
  EXPECT_TRUE(r.success);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, 1000.0F);
  EXPECT_EQ(obs[80], 0.0F);
  EXPECT_EQ(obs[81], 0.0F);
  EXPECT_EQ(obs[82], 1.0F);
}

TEST(TurtlebotEnv, EachGoalsSuccessCondition) {
  std::vector<float> obs(83);
  // navigate: becomes true on the step that brings the tree in front.
  auto nav = make(kBot, crafter_task("navigate", 3, 3, 1, 1, 1), probe_layout(1.1, 1.5, 0.0));
  nav->reset(0, obs);
  auto r = act(*nav, kForward, obs);  // at 1.35: 0.65 from the centre
  EXPECT_FALSE(r.success);
  r = act(*nav, kForward, obs);  // at 1.6: 0.4 from the centre
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.reward, 1000.0F);
  // break: min(2, 1) = 1 wood and min(1, 1) = 1 stone.
  const Json layout = {{"agent", {{"x", 1.5}, {"y", 1.5}, {"heading", 0.0}}},
                       {"trees", {{1.9, 1.5}}},
                       {"rocks", {{1.1, 1.5}}},
                       {"tables", Json::array()}};
  auto brk = make(kBot, crafter_task("break", 3, 3, 1, 1, 0), layout);
  brk->reset(0, obs);
  EXPECT_FALSE(act(*brk, kBreak, obs).success);
  for (int i = 0; i < 8; ++i) EXPECT_FALSE(act(*brk, kTurnLeft, obs).success);
  r = act(*brk, kTurnLeft, obs);
  EXPECT_FALSE(r.success);
  r = act(*brk, kBreak, obs);
  EXPECT_TRUE(r.success);
  EXPECT_TRUE(r.terminated);
}

TEST(TurtlebotEnv, PlacementKeepsItsDistances) {
  const std::vector<oomdp::Task> tasks = {
      crafter_task("craft", 3, 3, 4, 2, 1), crafter_task("craft", 1, 1, 2, 1, 1),
      crafter_task("craft", 1.5, 1.2, 3, 1, 1), crafter_task("craft", 3, 1, 5, 3, 1)};
  for (const auto& task : tasks) {
    auto e = make(kBot, task);
    std::vector<float> obs(83);
    const double w = task.value("arena", "width"), h = task.value("arena", "height");
    for (std::uint64_t seed = 0; seed < 300; ++seed) {
      e->reset(seed, obs);
      const Json s = e->layout_json();
      std::vector<std::pair<double, double>> c;
      for (const char* key : {"trees", "rocks", "tables"}) {
        for (const auto& p : s[key]) c.push_back({p[0].get<double>(), p[1].get<double>()});
      }
      const double x = s["agent"]["x"], y = s["agent"]["y"];
      ASSERT_GE(x, 0.0);
      ASSERT_LE(x, w);
      ASSERT_GE(y, 0.0);
      ASSERT_LE(y, h);
      for (std::size_t i = 0; i < c.size(); ++i) {
        ASSERT_GE(c[i].first, 0.2 - 1e-12);
        ASSERT_LE(c[i].first, w - 0.2 + 1e-12);
        ASSERT_GE(c[i].second, 0.2 - 1e-12);
        ASSERT_LE(c[i].second, h - 0.2 + 1e-12);
        ASSERT_GE(std::hypot(c[i].first - x, c[i].second - y), 0.4 - 1e-12);
        for (std::size_t j = 0; j < i; ++j) {
          ASSERT_GE(std::hypot(c[i].first - c[j].first, c[i].second - c[j].second), 0.45 - 1e-12)
              << task.describe() << " seed " << seed;
        }
      }
      for (float v : obs) {
        ASSERT_GE(v, 0.0F);
        ASSERT_LE(v, 1.0F);
      }
    }
  }
}

TEST(TurtlebotEnv, RefusesTasksItCannotBuild) {
  std::string why;
  // 1 x 1 m: centres in [0.2, 0.8]^2, 0.45 apart: 4 fit (the corners of the lattice).
  EXPECT_TRUE(env::can_build(kBot, crafter_task("craft", 1, 1, 2, 1, 1), {}, &why)) << why;
  EXPECT_FALSE(env::can_build(kBot, crafter_task("craft", 1, 1, 3, 1, 1), {}, &why));
  EXPECT_NE(why.find("cannot be placed"), std::string::npos) << why;
  EXPECT_TRUE(env::can_build(kBot, crafter_task("craft", 3, 3, 5, 3, 1), {}, &why)) << why;
  EXPECT_THROW(make(kBot, crafter_task("craft", 0.2, 3, 0, 0, 0)), Error);  // below 0.5 m
  EXPECT_THROW(make(kBot, crafter_task("mine", 3, 3, 1, 1, 1)), Error);
  EXPECT_THROW(make(kBot, crafter_task("craft", 3, 3, 1, 1, 1), nullptr, {{"reach", -1}}), Error);
  EXPECT_THROW(make(kBot, crafter_task("craft", 3, 3, 1, 1, 1), nullptr, {{"speed", 1}}), Error);
  // Layouts: an item sticking out of the arena, the robot inside an item.
  EXPECT_THROW(make(kBot, crafter_task("craft", 3, 3, 1, 1, 1),
                    {{"agent", {{"x", 1.0}, {"y", 1.5}, {"heading", 0.0}}},
                     {"trees", {{2.9, 1.5}}},
                     {"rocks", {{1.0, 0.5}}},
                     {"tables", {{0.4, 2.6}}}}),
               Error);
  EXPECT_THROW(make(kBot, crafter_task("craft", 3, 3, 1, 1, 1), probe_layout(2.05, 1.5, 0.0)),
               Error);
}

}  // namespace
}  // namespace lfgen::domains::crafter
