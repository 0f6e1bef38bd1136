// crafter_grid: exact dynamics on fixed layouts, expected values worked out by hand.
#include "domains/crafter/grid_env.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "base/error.h"
#include "domains/crafter/test_util.h"
#include "env/grid_packing.h"

namespace lfgen::domains::crafter {
namespace {

using testing::act;
using testing::crafter_task;
using testing::make;

constexpr const char* kGrid = "crafter_grid";

float straight(int k) {
  return static_cast<float>(1.0 - k / 23.0);
}
float diagonal(int k) {
  return static_cast<float>(1.0 - k * std::sqrt(2.0) / 23.0);
}

// Slot index of beam b, class slot s (0 wall, 1 tree, 2 rock, 3 table).
int slot(int b, int s) {
  return 4 * b + s;
}

// 5 x 5 arena, agent at (2, 2) facing +x; tree at (4, 2), rock at (2, 4), table at (0, 0).
Json probe_layout(int heading = 0) {
  return {{"agent", {{"x", 2}, {"y", 2}, {"heading", heading}}},
          {"trees", {{4, 2}}},
          {"rocks", {{2, 4}}},
          {"tables", {{0, 0}}}};
}

TEST(GridEnv, SpacesHave35Values) {
  auto e = make(kGrid, crafter_task("craft", 12, 12, 4, 2, 1));
  EXPECT_EQ(e->observation_space().flat_size(), 35);
  EXPECT_EQ(e->action_space().n(), 5);
  EXPECT_EQ(e->max_episode_steps(), 100);
}

TEST(GridEnv, BeamProximitiesOfAKnownLayout) {
  auto e = make(kGrid, crafter_task("craft", 5, 5, 1, 1, 1), probe_layout());
  std::vector<float> obs(35);
  e->reset(0, obs);
  std::vector<float> want(35, 0.0F);
  want[slot(0, 1)] = straight(2);  // east: (3,2) free, tree at (4,2), k = 2
  want[slot(1, 0)] = diagonal(3);  // north-east: (3,3), (4,4), wall at (5,5)
  want[slot(2, 2)] = straight(2);  // north: (2,3), rock at (2,4)
  want[slot(3, 0)] = diagonal(3);  // north-west: (1,3), (0,4), wall at (-1,5)
  want[slot(4, 0)] = straight(3);  // west: (1,2), (0,2), wall at (-1,2)
  want[slot(5, 3)] = diagonal(2);  // south-west: (1,1), table at (0,0), d = 2 sqrt 2
  want[slot(6, 0)] = straight(3);  // south: (2,1), (2,0), wall at (2,-1)
  want[slot(7, 0)] = diagonal(3);  // south-east: (3,1), (4,0), wall at (5,-1)
  EXPECT_EQ(obs, want);

  // A left turn (heading +y) rotates the beams by two: beam 0 now sees the rock.
  act(*e, kTurnLeft, obs);
  EXPECT_EQ(obs[slot(0, 2)], straight(2));
  EXPECT_EQ(obs[slot(2, 0)], straight(3));  // west wall
  EXPECT_EQ(obs[slot(3, 3)], diagonal(2));  // table, south-west
  EXPECT_EQ(obs[slot(6, 1)], straight(2));  // tree, east
  // And a right turn from there back: the first observation again.
  act(*e, kTurnRight, obs);
  EXPECT_EQ(obs, want);
}

TEST(GridEnv, ForwardBlockedByItemAndByWall) {
  auto e = make(kGrid, crafter_task("craft", 5, 5, 1, 1, 1), probe_layout());
  std::vector<float> obs(35);
  e->reset(0, obs);
  auto r = act(*e, kForward, obs);  // to (3, 2)
  EXPECT_EQ(r.reward, -1.0F);
  EXPECT_EQ(e->state_json()["agent"]["x"], 3);
  EXPECT_EQ(obs[slot(0, 1)], straight(1));
  r = act(*e, kForward, obs);  // the tree at (4, 2) blocks
  EXPECT_EQ(r.reward, -1.0F);
  EXPECT_EQ(e->state_json()["agent"]["x"], 3);
  // Facing the wall (south from (2, 0)): no move, no penalty in LF.
  auto w = make(kGrid, crafter_task("craft", 5, 5, 1, 1, 1),
                {{"agent", {{"x", 2}, {"y", 0}, {"heading", 3}}},
                 {"trees", {{4, 2}}},
                 {"rocks", {{2, 4}}},
                 {"tables", {{0, 0}}}});
  w->reset(0, obs);
  EXPECT_EQ(obs[slot(0, 0)], straight(1));
  r = act(*w, kForward, obs);
  EXPECT_EQ(r.reward, -1.0F);
  EXPECT_EQ(w->state_json()["agent"]["y"], 0);
}

TEST(GridEnv, BreakGivesItemAndBonusOnlyInSourceTasks) {
  // Agent at (1, 1) facing +x; trees at (2, 1) and (0, 1)... three trees around it, a rock.
  const Json layout = {{"agent", {{"x", 1}, {"y", 1}, {"heading", 0}}},
                       {"trees", {{2, 1}, {0, 1}, {1, 2}}},
                       {"rocks", {{1, 0}}},
                       {"tables", Json::array()}};
  const auto task = crafter_task("craft", 5, 5, 3, 1, 0);
  for (int source = 0; source <= 1; ++source) {
    auto e =
        make(kGrid, task, layout, {}, source ? env::TaskRole::kSource : env::TaskRole::kTarget);
    std::vector<float> obs(35);
    e->reset(0, obs);
    const float bonus = source ? 50.0F : -1.0F;
    EXPECT_EQ(act(*e, kBreak, obs).reward, bonus);  // tree east: useful (1 of 2)
    EXPECT_EQ(obs[32], 1.0F);
    EXPECT_EQ(obs[slot(0, 0)], straight(4));        // tree gone: (2..4, 1) free, wall at (5, 1)
    EXPECT_EQ(act(*e, kBreak, obs).reward, -1.0F);  // nothing in front now
    act(*e, kTurnLeft, obs);
    EXPECT_EQ(act(*e, kBreak, obs).reward, bonus);  // tree north: useful (2 of 2)
    act(*e, kTurnLeft, obs);
    EXPECT_EQ(act(*e, kBreak, obs).reward, -1.0F);  // tree west: a third tree, not useful
    EXPECT_EQ(obs[32], 3.0F);
    act(*e, kTurnLeft, obs);
    EXPECT_EQ(act(*e, kBreak, obs).reward, bonus);  // rock south: useful (1 of 1)
    EXPECT_EQ(obs[33], 1.0F);
  }
}

TEST(GridEnv, CraftNeedsTwoWoodAndOneStoneFacingTheTable) {
  const Json layout = {{"agent", {{"x", 1}, {"y", 1}, {"heading", 0}}},
                       {"trees", Json::array()},
                       {"rocks", Json::array()},
                       {"tables", {{2, 1}}}};
  std::vector<float> obs(35);
  {  // Not enough: wood 1, stone 1.
    auto e = make(kGrid, crafter_task("craft", 4, 4, 0, 0, 1, 1, 1), layout);
    e->reset(0, obs);
    const auto r = act(*e, kCraft, obs);
    EXPECT_FALSE(r.success);
    EXPECT_EQ(obs[32], 1.0F);
    EXPECT_EQ(obs[34], 0.0F);
  }
  {  // Enough but facing away from the table: nothing.
    auto e = make(kGrid, crafter_task("craft", 4, 4, 0, 0, 1, 2, 1), layout);
    e->reset(0, obs);
    act(*e, kTurnLeft, obs);
    EXPECT_FALSE(act(*e, kCraft, obs).success);
    EXPECT_EQ(obs[34], 0.0F);
    act(*e, kTurnRight, obs);
    const auto r = act(*e, kCraft, obs);  // wood 2, stone 1, facing the table
    EXPECT_TRUE(r.success);
    EXPECT_TRUE(r.terminated);
    EXPECT_FALSE(r.truncated);
    EXPECT_EQ(r.reward, 1000.0F);
    EXPECT_EQ(obs[32], 0.0F);                     // 2 wood consumed
    EXPECT_EQ(obs[33], 0.0F);                     // 1 stone consumed
    EXPECT_EQ(obs[34], 1.0F);                     // one stone axe
    EXPECT_THROW(act(*e, kForward, obs), Error);  // the episode is over
  }
  {  // Only 2 wood and 1 stone are consumed: 5 wood, 2 stone leave 3 and 1.
    auto e = make(kGrid, crafter_task("craft", 4, 4, 0, 0, 1, 5, 2), layout);
    e->reset(0, obs);
    EXPECT_TRUE(act(*e, kCraft, obs).success);
    EXPECT_EQ(obs[32], 3.0F);
    EXPECT_EQ(obs[33], 1.0F);
    EXPECT_EQ(obs[34], 1.0F);
  }
}

TEST(GridEnv, EachGoalsSuccessCondition) {
  std::vector<float> obs(35);
  // navigate: facing any non-wall object.
  auto nav = make(kGrid, crafter_task("navigate", 5, 5, 1, 1, 1), probe_layout(2));
  nav->reset(0, obs);
  EXPECT_FALSE(act(*nav, kForward, obs).success);  // to (1, 2): a wall two cells ahead
  auto r = act(*nav, kTurnRight, obs);             // facing +y: (1, 3) free
  EXPECT_FALSE(r.success);
  act(*nav, kTurnRight, obs);      // facing +x: (2, 2) free
  act(*nav, kTurnRight, obs);      // facing -y: (1, 1) free, then...
  act(*nav, kForward, obs);        // at (1, 1) facing -y: (1, 0) free
  r = act(*nav, kTurnRight, obs);  // facing -x: (0, 1) is free
  EXPECT_FALSE(r.success);
  r = act(*nav, kTurnLeft, obs);   // facing -y again
  r = act(*nav, kForward, obs);    // at (1, 0)
  r = act(*nav, kTurnRight, obs);  // facing -x: the table at (0, 0)
  EXPECT_TRUE(r.success);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, 1000.0F);

  // break: wood >= min(2, trees), stone >= min(1, rocks); 1 tree and 1 rock here.
  const Json layout = {{"agent", {{"x", 1}, {"y", 1}, {"heading", 0}}},
                       {"trees", {{2, 1}}},
                       {"rocks", {{1, 2}}},
                       {"tables", Json::array()}};
  auto brk = make(kGrid, crafter_task("break", 4, 4, 1, 1, 0), layout);
  brk->reset(0, obs);
  r = act(*brk, kBreak, obs);
  EXPECT_FALSE(r.success);  // wood 1 of 1, stone 0 of 1
  act(*brk, kTurnLeft, obs);
  r = act(*brk, kBreak, obs);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.reward, 1000.0F);

  // craft succeeds only by crafting (covered above); a break goal with 0 trees and 0 rocks is
  // met at once.
  auto empty = make(kGrid, crafter_task("break", 4, 4, 0, 0, 0));
  empty->reset(3, obs);
  EXPECT_TRUE(act(*empty, kTurnLeft, obs).success);
}

TEST(GridEnv, TruncatesAtTheLimit) {
  auto e = make(kGrid, crafter_task("craft", 6, 6, 2, 1, 1), nullptr, {{"max_steps", 7}});
  std::vector<float> obs(35);
  e->reset(1, obs);
  for (int t = 1; t <= 7; ++t) {
    const auto r = act(*e, kTurnLeft, obs);
    EXPECT_EQ(r.truncated, t == 7);
    EXPECT_FALSE(r.terminated);
  }
  EXPECT_THROW(act(*e, kTurnLeft, obs), Error);
}

TEST(GridEnv, PlacementNeverPutsItemsOnOrNextToEachOther) {
  const std::vector<oomdp::Task> tasks = {
      crafter_task("craft", 12, 12, 4, 2, 1), crafter_task("craft", 4, 4, 2, 1, 1),
      crafter_task("craft", 5, 5, 5, 3, 1), crafter_task("break", 7, 4, 5, 3, 0)};
  for (const auto& task : tasks) {
    auto e = make(kGrid, task);
    std::vector<float> obs(35);
    for (std::uint64_t seed = 0; seed < 400; ++seed) {
      e->reset(seed, obs);
      const Json s = e->layout_json();
      std::set<std::pair<int, int>> cells;
      int n = 0;
      for (const char* key : {"trees", "rocks", "tables"}) {
        for (const auto& p : s[key]) {
          cells.insert({p[0].get<int>(), p[1].get<int>()});
          ++n;
        }
      }
      ASSERT_EQ(n, int(task.class_total("tree", "count") + task.class_total("rock", "count") +
                       task.class_total("crafting_table", "count")));
      ASSERT_EQ(int(cells.size()), n) << "two items on one cell, seed " << seed;
      for (const auto& [x, y] : cells) {
        ASSERT_FALSE(cells.count({x + 1, y}) || cells.count({x, y + 1}))
            << task.describe() << " seed " << seed << ": items share an edge at " << x << "," << y;
      }
      const int ax = s["agent"]["x"], ay = s["agent"]["y"];
      ASSERT_FALSE(cells.count({ax, ay}));
    }
  }
}

TEST(GridEnv, RefusesTasksItCannotBuild) {
  std::string why;
  // 4 x 4 holds 5 items that share no edge with every free cell reachable (corners and one
  // inner cell), one more than the reference packing; 6 do not fit (grid_packing_test.cc).
  EXPECT_TRUE(env::can_build(kGrid, crafter_task("craft", 4, 4, 3, 1, 1), {}, &why)) << why;
  EXPECT_FALSE(env::can_build(kGrid, crafter_task("craft", 4, 4, 3, 2, 1), {}, &why));
  EXPECT_NE(why.find("cannot be placed"), std::string::npos) << why;
  EXPECT_NE(why.find("at most 5"), std::string::npos) << why;
  EXPECT_THROW(make(kGrid, crafter_task("craft", 4, 4, 3, 2, 1)), Error);
  EXPECT_THROW(make(kGrid, crafter_task("fly", 6, 6, 1, 1, 1)), Error);      // unknown goal
  EXPECT_THROW(make(kGrid, crafter_task("craft", 6.5, 6, 1, 1, 1)), Error);  // not a cell count
  EXPECT_THROW(make(kGrid, crafter_task("craft", 40, 6, 1, 1, 1)), Error);   // too large
  EXPECT_THROW(make(kGrid, crafter_task("craft", 6, 6, -1, 1, 1)), Error);   // negative count
  EXPECT_THROW(make(kGrid, crafter_task("craft", 6, 6, 1, 1, 1), nullptr, {{"max_step", 5}}),
               Error);  // misspelt option
  // The role is EnvOptions::role; the numeric option of lfgen 0.1 is gone.
  EXPECT_THROW(make(kGrid, crafter_task("craft", 6, 6, 1, 1, 1), nullptr, {{"source_task", 1}}),
               Error);
  // A task without an arena, or with an object of a class the env does not know.
  EXPECT_THROW(make(kGrid, oomdp::Task("craft", {{"t", "tree", {{"count", 1.0}}}})), Error);
  EXPECT_THROW(make(kGrid, oomdp::Task("craft", {{"a", "wall", {{"width", 6.0}, {"height", 6.0}}},
                                                 {"l", "lamp", {{"count", 1.0}}}})),
               Error);
}

// Every task of up to capacity items is built, and its episodes start from valid layouts
// (items apart, every free cell reachable, the agent on a free cell); one more item is refused.
TEST(GridEnv, BuildsExactlyTheTasksThatFit) {
  std::vector<std::pair<int, int>> sizes;
  for (int w = 2; w <= 8; ++w) {
    for (int h = w; h <= 8; ++h) sizes.push_back({w, h});
  }
  for (auto wh : {std::pair{2, 30}, {3, 17}, {4, 13}, {13, 4}, {10, 14}}) sizes.push_back(wh);
  std::vector<float> obs(35);
  for (const auto& [w, h] : sizes) {
    const int capacity = std::min(max_grid_packing(w, h).capacity, kMaxItems);
    for (int k : {capacity - 1, capacity}) {
      if (k < 0) continue;
      // Items split over the three kinds within their limits (tables first, then rocks).
      const int tables = std::min(k, kMaxTables), rocks = std::min(k - tables, kMaxRocks);
      const int trees = k - tables - rocks;
      const auto task = crafter_task("craft", w, h, trees, rocks, tables);
      std::string why;
      ASSERT_TRUE(env::can_build(kGrid, task, {}, &why)) << w << " x " << h << ": " << why;
      auto e = make(kGrid, task);
      for (std::uint64_t seed = 0; seed < 40; ++seed) {
        e->reset(seed, obs);
        const Json l = e->layout_json();
        std::vector<std::pair<int, int>> cells;
        for (const char* key : {"trees", "rocks", "tables"}) {
          for (const auto& p : l[key]) cells.push_back({p[0].get<int>(), p[1].get<int>()});
        }
        ASSERT_EQ(static_cast<int>(cells.size()), k);
        ASSERT_TRUE(testing::valid_grid_placement(w, h, cells))
            << w << " x " << h << ", " << k << " items, seed " << seed << ": " << l.dump();
        const std::pair<int, int> agent{l["agent"]["x"].get<int>(), l["agent"]["y"].get<int>()};
        ASSERT_EQ(std::count(cells.begin(), cells.end(), agent), 0) << l.dump();
      }
    }
    if (capacity + 1 <= kMaxItems && capacity + 1 - kMaxTables <= kMaxTrees + kMaxRocks) {
      const int k = capacity + 1, tables = std::min(k, kMaxTables);
      const int rocks = std::min(k - tables, kMaxRocks), trees = k - tables - rocks;
      std::string why;
      EXPECT_FALSE(
          env::can_build(kGrid, crafter_task("craft", w, h, trees, rocks, tables), {}, &why))
          << w << " x " << h << ", " << k << " items";
      EXPECT_NE(why.find("at most " + std::to_string(capacity)), std::string::npos) << why;
    }
  }
}

// Tasks the reference packing already held draw the same layouts as before the largest packing
// was added: a checksum (FNV-1a over the layouts of 200 seeds) of tight and loose tasks,
// recorded with the code before the change.
// Recorded with the code of commit bababd0 (before the largest packing).
constexpr std::uint64_t kReferenceLayoutsHash = 875844331498911911ULL;
TEST(GridEnv, PlacementOfTasksThatFitTheReferencePackingIsUnchanged) {
  const std::vector<oomdp::Task> tasks = {
      crafter_task("craft", 4, 4, 2, 1, 1), crafter_task("craft", 5, 5, 5, 3, 1),
      crafter_task("break", 7, 4, 5, 3, 0), crafter_task("craft", 12, 12, 4, 2, 1)};
  std::uint64_t hash = 14695981039346656037ULL;
  std::vector<float> obs(35);
  for (const auto& task : tasks) {
    auto e = make(kGrid, task);
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
      e->reset(seed, obs);
      for (const char c : e->layout_json().dump()) {
        hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
      }
    }
  }
  EXPECT_EQ(hash, kReferenceLayoutsHash);
}

TEST(GridEnv, ReadsTasksByClassNotByName) {
  // Objects named freely, trees split over two objects.
  const oomdp::Task task("craft", {{"room", "wall", {{"width", 6.0}, {"height", 6.0}}},
                                   {"oaks", "tree", {{"count", 1.0}}},
                                   {"pines", "tree", {{"count", 2.0}}},
                                   {"bench", "crafting_table", {{"count", 1.0}}}});
  auto e = make(kGrid, task);
  std::vector<float> obs(35);
  e->reset(0, obs);
  EXPECT_EQ(e->layout_json()["trees"].size(), 3u);
  EXPECT_EQ(e->layout_json()["rocks"].size(), 0u);
  EXPECT_EQ(e->layout_json()["tables"].size(), 1u);
}

TEST(GridEnv, BadLayoutsAreRefused) {
  const auto task = crafter_task("craft", 5, 5, 1, 1, 1);
  Json l = probe_layout();
  l["trees"] = {{4, 2}, {3, 3}};  // two trees, the task has one
  EXPECT_THROW(make(kGrid, task, l), Error);
  l = probe_layout();
  l["rocks"] = {{4, 2}};  // on the tree
  EXPECT_THROW(make(kGrid, task, l), Error);
  l = probe_layout();
  l["agent"]["x"] = 5;  // outside
  EXPECT_THROW(make(kGrid, task, l), Error);
  l = probe_layout();
  l["agent"]["heading"] = 4;
  EXPECT_THROW(make(kGrid, task, l), Error);
  l = probe_layout();
  l["lamps"] = Json::array();
  EXPECT_THROW(make(kGrid, task, l), Error);
}

}  // namespace
}  // namespace lfgen::domains::crafter
