// pick_place_grid: exact dynamics on fixed layouts, expected values worked out by hand; the
// placement rules over many seeds; a scripted policy that reaches every goal on random tasks.
#include "domains/pick_place/grid_env.h"

#include <set>

#include <gtest/gtest.h>

#include "base/error.h"
#include "base/random.h"
#include "domains/pick_place/test_util.h"
#include "env/goal_env.h"
#include "env/registry.h"

namespace lfgen::domains::pick_place {
namespace {

using testing::act;
using testing::cell_at;
using testing::make;
using testing::pick_place_task;
using Cell = std::array<int, 3>;

constexpr const char* kGrid = "pick_place_grid";

Json layout(Cell effector, Cell object, Cell target, const Json& distractor = nullptr) {
  return {
      {"effector", effector}, {"object", object}, {"target", target}, {"distractor", distractor}};
}

float m(int cells) {
  return static_cast<float>(cells) * static_cast<float>(kCellSize);
}

// The observation of a pick_and_place state, as the env must write it (the goals: the cube's
// cell, the target's).
std::vector<float> expected(Cell e, Cell o, Cell t, bool closed, bool held) {
  return {m(e[0]),       m(e[1]),     m(e[2]), m(o[0]), m(o[1]), m(o[2]), m(t[0]), m(t[1]), m(t[2]),
          float(closed), float(held), m(o[0]), m(o[1]), m(o[2]), m(t[0]), m(t[1]), m(t[2])};
}

// The goal blocks of an observation, in cells.
Cell achieved_at(const std::vector<float>& obs) {
  return cell_at(obs, GridEnv::kAchieved);
}
Cell desired_at(const std::vector<float>& obs) {
  return cell_at(obs, GridEnv::kDesired);
}

TEST(PickPlaceGrid, SpacesAndLimits) {
  auto e = make(kGrid, pick_place_task("pick_and_place", 6, 6, 4));
  EXPECT_EQ(e->observation_space().flat_size(), 17);
  EXPECT_EQ(e->action_space().n(), 7);
  EXPECT_EQ(e->max_episode_steps(), 50);
  EXPECT_FLOAT_EQ(e->observation_space().high()[0], 0.35F);
  EXPECT_EQ(e->observation_space().high()[10], 1.0F);
  EXPECT_FLOAT_EQ(e->observation_space().high()[16], 0.35F);
  // A goal env whose goals are the last 6 floats, and whose episodes end at the goal.
  const env::GoalEnv* g = env::as_goal_env(*e);
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->goal_layout().achieved_offset, 11);
  EXPECT_EQ(g->goal_layout().desired_offset, 14);
  EXPECT_EQ(g->goal_layout().size, 3);
  EXPECT_TRUE(g->terminates_on_success());
}

TEST(PickPlaceGrid, EachMoveGoesOneCellAndStopsAtTheBounds) {
  // 4 x 3 x 2; effector at (1, 1, 0); the cube and target out of the way.
  auto e = make(kGrid, pick_place_task("pick_and_place", 4, 3, 2),
                layout({1, 1, 0}, {3, 0, 0}, {0, 2, 1}));
  std::vector<float> obs(GridEnv::kObsSize);
  e->reset(0, obs);
  EXPECT_EQ(obs, expected({1, 1, 0}, {3, 0, 0}, {0, 2, 1}, false, false));
  const std::pair<int, Cell> script[] = {
      {GridEnv::kPlusX, {2, 1, 0}},  {GridEnv::kPlusX, {3, 1, 0}},  {GridEnv::kPlusX, {3, 1, 0}},
      {GridEnv::kMinusX, {2, 1, 0}}, {GridEnv::kPlusY, {2, 2, 0}},  {GridEnv::kPlusY, {2, 2, 0}},
      {GridEnv::kMinusY, {2, 1, 0}}, {GridEnv::kMinusY, {2, 0, 0}}, {GridEnv::kMinusY, {2, 0, 0}},
      {GridEnv::kPlusZ, {2, 0, 1}},  {GridEnv::kPlusZ, {2, 0, 1}},  {GridEnv::kMinusZ, {2, 0, 0}},
      {GridEnv::kMinusZ, {2, 0, 0}}, {GridEnv::kMinusX, {1, 0, 0}}, {GridEnv::kMinusX, {0, 0, 0}},
      {GridEnv::kMinusX, {0, 0, 0}}};
  int steps = 0;
  for (const auto& [a, cell] : script) {
    SCOPED_TRACE(::testing::Message() << "step " << steps << " action " << a);
    const auto r = act(*e, a, obs);
    EXPECT_EQ(++steps, e->episode_steps());
    EXPECT_EQ(r.reward, -1.0F);
    EXPECT_FALSE(r.done());
    EXPECT_EQ(obs, expected(cell, {3, 0, 0}, {0, 2, 1}, false, false));
  }
  // A 1 x 1 x 1 workspace: no move goes anywhere.
  auto one = make(kGrid, pick_place_task("pick", 1, 1, 1), layout({0, 0, 0}, {0, 0, 0}, {0, 0, 0}));
  one->reset(0, obs);
  for (int a = 0; a < 6; ++a) {
    act(*one, a, obs);
    EXPECT_EQ(cell_at(obs, 0), (Cell{0, 0, 0}));
  }
}

TEST(PickPlaceGrid, GraspCarryReleaseAndFall) {
  auto e = make(kGrid, pick_place_task("pick_and_place", 3, 3, 3),
                layout({0, 0, 2}, {1, 1, 0}, {2, 1, 2}));
  std::vector<float> obs(GridEnv::kObsSize);
  e->reset(0, obs);
  const Cell t{2, 1, 2};
  // Closing away from the cube grasps nothing; opening again.
  act(*e, GridEnv::kToggle, obs);
  EXPECT_EQ(obs, expected({0, 0, 2}, {1, 1, 0}, t, true, false));
  act(*e, GridEnv::kToggle, obs);
  EXPECT_EQ(obs, expected({0, 0, 2}, {1, 1, 0}, t, false, false));
  // Down onto the cube: the effector enters its cell; closing grasps it.
  for (int a : {GridEnv::kPlusX, GridEnv::kPlusY, GridEnv::kMinusZ, GridEnv::kMinusZ}) {
    act(*e, a, obs);
  }
  EXPECT_EQ(obs, expected({1, 1, 0}, {1, 1, 0}, t, false, false));
  act(*e, GridEnv::kToggle, obs);
  EXPECT_EQ(obs, expected({1, 1, 0}, {1, 1, 0}, t, true, true));
  // Carried up two cells.
  act(*e, GridEnv::kPlusZ, obs);
  EXPECT_EQ(obs, expected({1, 1, 1}, {1, 1, 1}, t, true, true));
  act(*e, GridEnv::kPlusZ, obs);
  EXPECT_EQ(obs, expected({1, 1, 2}, {1, 1, 2}, t, true, true));
  // Released: it falls to the floor; the effector stays.
  auto r = act(*e, GridEnv::kToggle, obs);
  EXPECT_EQ(obs, expected({1, 1, 2}, {1, 1, 0}, t, false, false));
  EXPECT_EQ(r.reward, -1.0F);
  // Closing again up there grasps nothing (the cube is below).
  act(*e, GridEnv::kToggle, obs);
  EXPECT_EQ(obs, expected({1, 1, 2}, {1, 1, 0}, t, true, false));
  // Open, down, grasp, up, across into the target: +1000, terminated, success.
  for (int a : {GridEnv::kToggle, GridEnv::kMinusZ, GridEnv::kMinusZ, GridEnv::kToggle,
                GridEnv::kPlusZ, GridEnv::kPlusZ}) {
    r = act(*e, a, obs);
    EXPECT_FALSE(r.done());
  }
  r = act(*e, GridEnv::kPlusX, obs);
  EXPECT_EQ(obs, expected({2, 1, 2}, {2, 1, 2}, t, true, true));
  EXPECT_EQ(r.reward, 1000.0F);
  EXPECT_TRUE(r.terminated);
  EXPECT_TRUE(r.success);
  EXPECT_FALSE(r.truncated);
  EXPECT_EQ(e->episode_steps(), 18);
  EXPECT_THROW(act(*e, GridEnv::kPlusX, obs), Error);
}

TEST(PickPlaceGrid, ReleasedOnTheTargetSucceedsAfterTheFall) {
  // Target on the floor: carry above it and let go.
  auto e = make(kGrid, pick_place_task("pick_and_place", 2, 1, 3),
                layout({0, 0, 0}, {0, 0, 0}, {1, 0, 0}));
  std::vector<float> obs(GridEnv::kObsSize);
  e->reset(0, obs);
  for (int a : {GridEnv::kToggle, GridEnv::kPlusZ, GridEnv::kPlusZ, GridEnv::kPlusX}) {
    EXPECT_FALSE(act(*e, a, obs).done());
  }
  const auto r = act(*e, GridEnv::kToggle, obs);
  EXPECT_EQ(obs, expected({1, 0, 2}, {1, 0, 0}, {1, 0, 0}, false, false));
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, 1000.0F);
}

TEST(PickPlaceGrid, TheDistractorBlocksItsCell) {
  // A 3 x 1 x 2 corridor: the cube at x = 0, the distractor at x = 1, the target at x = 2.
  const auto task = pick_place_task("pick_and_place", 3, 1, 2, 2);
  auto e = make(kGrid, task, layout({0, 0, 0}, {0, 0, 0}, {2, 0, 0}, Cell{1, 0, 0}));
  std::vector<float> obs(GridEnv::kObsSize);
  e->reset(0, obs);
  EXPECT_EQ(e->state_json()["distractor"].get<Cell>(), (Cell{1, 0, 0}));
  act(*e, GridEnv::kPlusX, obs);  // blocked: the effector cannot enter the distractor's cell
  EXPECT_EQ(cell_at(obs, 0), (Cell{0, 0, 0}));
  act(*e, GridEnv::kToggle, obs);  // grasp
  act(*e, GridEnv::kPlusZ, obs);
  act(*e, GridEnv::kPlusX, obs);  // over the distractor
  EXPECT_EQ(obs, expected({1, 0, 1}, {1, 0, 1}, {2, 0, 0}, true, true));
  act(*e, GridEnv::kMinusZ, obs);  // blocked, cube and all
  EXPECT_EQ(obs, expected({1, 0, 1}, {1, 0, 1}, {2, 0, 0}, true, true));
  act(*e, GridEnv::kToggle, obs);  // released: it lands on the distractor, one cell up
  EXPECT_EQ(obs, expected({1, 0, 1}, {1, 0, 1}, {2, 0, 0}, false, false));
  act(*e, GridEnv::kToggle, obs);  // and can be grasped there again
  EXPECT_EQ(obs[10], 1.0F);
  act(*e, GridEnv::kPlusX, obs);
  const auto r = act(*e, GridEnv::kMinusZ, obs);
  EXPECT_EQ(obs, expected({2, 0, 0}, {2, 0, 0}, {2, 0, 0}, true, true));
  EXPECT_TRUE(r.success);
  // Layouts that put something on the distractor are refused, naming it.
  for (const Json& bad : {layout({1, 0, 0}, {0, 0, 0}, {2, 0, 0}, Cell{1, 0, 0}),
                          layout({0, 0, 0}, {1, 0, 0}, {2, 0, 0}, Cell{1, 0, 0}),
                          layout({0, 0, 0}, {0, 0, 0}, {1, 0, 0}, Cell{1, 0, 0}),
                          layout({0, 0, 0}, {0, 0, 0}, {2, 0, 0}, Cell{1, 0, 1}),
                          layout({0, 0, 0}, {0, 0, 0}, {2, 0, 0})}) {
    EXPECT_THROW(make(kGrid, task, bad), Error) << bad.dump();
  }
}

TEST(PickPlaceGrid, EachGoal) {
  std::vector<float> obs(GridEnv::kObsSize);
  // reach: into the cube's cell.
  auto reach =
      make(kGrid, pick_place_task("reach", 3, 3, 2), layout({0, 1, 1}, {1, 1, 0}, {2, 2, 1}));
  reach->reset(0, obs);
  EXPECT_EQ(achieved_at(obs), (Cell{0, 1, 1}));            // the effector
  EXPECT_EQ(desired_at(obs), (Cell{1, 1, 0}));             // the cube
  EXPECT_FALSE(act(*reach, GridEnv::kPlusX, obs).done());  // above it
  auto r = act(*reach, GridEnv::kMinusZ, obs);
  EXPECT_TRUE(r.terminated && r.success);
  EXPECT_EQ(r.reward, 1000.0F);
  // pick: held on the floor is not enough; one cell up is.
  auto pick =
      make(kGrid, pick_place_task("pick", 3, 3, 2), layout({1, 1, 0}, {1, 1, 0}, {2, 2, 1}));
  pick->reset(0, obs);
  EXPECT_EQ(desired_at(obs), (Cell{1, 1, 1}));  // the cube's start, one cell up
  EXPECT_FALSE(act(*pick, GridEnv::kToggle, obs).done());
  EXPECT_EQ(obs[10], 1.0F);
  EXPECT_EQ(achieved_at(obs), (Cell{1, 1, 0}));
  r = act(*pick, GridEnv::kPlusZ, obs);
  EXPECT_TRUE(r.terminated && r.success);
  EXPECT_EQ(achieved_at(obs), (Cell{1, 1, 1}));
  EXPECT_EQ(desired_at(obs), (Cell{1, 1, 1}));
  // pick_and_place: the cube in the target's cell, held or not (here held, in the air, next to
  // a distractor).
  auto air = make(kGrid, pick_place_task("pick_and_place", 2, 1, 2, 2),
                  layout({0, 0, 0}, {0, 0, 0}, {0, 0, 1}, Cell{1, 0, 0}));
  air->reset(0, obs);
  EXPECT_FALSE(act(*air, GridEnv::kToggle, obs).done());
  r = act(*air, GridEnv::kPlusZ, obs);
  EXPECT_TRUE(r.terminated && r.success);
  // A 1-cell-high workspace: pick can never hold.
  auto flat =
      make(kGrid, pick_place_task("pick", 3, 3, 1), layout({1, 1, 0}, {1, 1, 0}, {0, 0, 0}));
  flat->reset(0, obs);
  for (int t = 0; t < 50; ++t) {
    r = act(*flat, t % 7, obs);
    EXPECT_FALSE(r.success);
  }
  EXPECT_TRUE(r.truncated);
}

TEST(PickPlaceGrid, TruncatesAfter50Steps) {
  auto e = make(kGrid, pick_place_task("pick_and_place", 6, 6, 4));
  std::vector<float> obs(GridEnv::kObsSize);
  e->reset(3, obs);
  env::StepResult r;
  int steps = 0;
  do {
    r = act(*e, GridEnv::kToggle, obs);  // never moves the cube
    ++steps;
  } while (!r.done());
  EXPECT_EQ(steps, 50);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
}

TEST(PickPlaceGrid, PlacementFollowsItsRules) {
  struct Case {
    int nx, ny, nz, objects;
  };
  for (const Case c :
       {Case{6, 6, 4, 1}, Case{6, 6, 4, 2}, Case{2, 2, 1, 2}, Case{1, 1, 1, 1}, Case{1, 1, 3, 2},
        Case{8, 8, 8, 2}, Case{3, 1, 1, 2}, Case{1, 4, 2, 2}, Case{2, 1, 3, 2}}) {
    SCOPED_TRACE(::testing::Message() << c.nx << "x" << c.ny << "x" << c.nz << " " << c.objects);
    auto e = make(kGrid, pick_place_task("pick_and_place", c.nx, c.ny, c.nz, c.objects));
    std::vector<float> obs(GridEnv::kObsSize);
    std::set<Cell> cubes, distractors;
    for (std::uint64_t seed = 0; seed < 400; ++seed) {
      e->reset(seed, obs);
      const Json s = e->state_json();
      const auto ef = s["effector"].get<Cell>(), o = s["object"].get<Cell>(),
                 t = s["target"].get<Cell>();
      EXPECT_EQ(o[2], 0) << "the cube starts on the floor";
      EXPECT_EQ(obs[9], 0.0F);
      EXPECT_EQ(obs[10], 0.0F);
      // Floor cells the cubes take; the target shares the cube's only when its layer is a full
      // floor.
      const int taken = 1 + (s["distractor"].is_null() ? 0 : 1);
      if (c.nx * c.ny * c.nz > taken) {
        EXPECT_NE(ef, o);
      }
      if (t[2] > 0 || c.nx * c.ny > taken) {
        EXPECT_NE(t, o);
      } else {
        EXPECT_EQ(t, o);
      }
      cubes.insert(o);
      if (!s["distractor"].is_null()) {
        const auto d = s["distractor"].get<Cell>();
        EXPECT_EQ(d[2], 0);
        EXPECT_NE(d, o);
        EXPECT_NE(d, t);
        EXPECT_NE(d, ef);
        distractors.insert(d);
      }
    }
    const bool distractor = c.objects == 2 && c.nx * c.ny > 1;
    EXPECT_EQ(distractors.empty(), !distractor);
    if (!distractor) {
      EXPECT_EQ(int(cubes.size()), c.nx * c.ny) << "every floor cell gets the cube";
    }
    if (c.ny == 1 && c.nz == 1 && distractor) {
      // A corridor: only its ends keep the rest connected.
      for (const Cell& d : distractors) EXPECT_TRUE(d[0] == 0 || d[0] == c.nx - 1) << d[0];
    }
  }
}

TEST(PickPlaceGrid, AGoalThatHoldsAtEveryResetIsSaidSo) {
  // The task space leaves out a task whose goal holds before any action (env/registry.h). Here
  // that is a workspace with one cell free of the distractor, for reach and pick_and_place:
  // said so, and the goal holds at every one of 200 resets; for the other tasks, not said, and
  // some reset does not meet the goal.
  struct Case {
    const char* goal;
    int nx, ny, nz, objects;
    bool holds;
  };
  for (const Case c : {Case{"reach", 1, 1, 1, 1, true}, Case{"reach", 1, 1, 1, 2, true},
                       Case{"reach", 1, 2, 1, 2, true}, Case{"pick_and_place", 1, 1, 1, 1, true},
                       Case{"pick_and_place", 2, 1, 1, 2, true}, Case{"reach", 1, 2, 1, 1, false},
                       Case{"reach", 1, 1, 2, 2, false}, Case{"pick_and_place", 1, 1, 2, 1, false},
                       Case{"pick", 1, 1, 2, 1, false}, Case{"reach", 2, 2, 1, 2, false}}) {
    SCOPED_TRACE(::testing::Message()
                 << c.goal << " " << c.nx << "x" << c.ny << "x" << c.nz << " " << c.objects);
    const oomdp::Task task = pick_place_task(c.goal, c.nx, c.ny, c.nz, c.objects);
    EXPECT_EQ(env::goal_holds_at_reset(kGrid, task, {}), c.holds);
    auto e = make(kGrid, task);
    auto* g = dynamic_cast<env::GoalEnv*>(e.get());
    ASSERT_NE(g, nullptr);
    std::vector<float> obs(GridEnv::kObsSize);
    int held = 0;
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
      e->reset(seed, obs);
      const std::span<const float> o(obs);
      held += g->is_success(o.subspan(GridEnv::kAchieved, 3), o.subspan(GridEnv::kDesired, 3));
    }
    if (c.holds) {
      EXPECT_EQ(held, 200);
    } else {
      EXPECT_LT(held, 200);
    }
  }
}

TEST(PickPlaceGrid, TheTargetIsOnTheFloorWithProbabilityPointThreeElseOnAUniformLayer) {
  // 6 x 6 x 4: the floor 0.3 + 0.7 / 4 = 0.475, each layer above 0.7 / 4 = 0.175 (binomial
  // standard deviation over 20000 seeds: 0.0035 and 0.0027; the test allows 5 of them).
  auto e = make(kGrid, pick_place_task("pick_and_place", 6, 6, 4));
  std::vector<float> obs(GridEnv::kObsSize);
  constexpr int kSeeds = 20000;
  std::array<int, 4> layers{};
  std::set<Cell> floor_cells;
  for (std::uint64_t seed = 0; seed < kSeeds; ++seed) {
    e->reset(seed, obs);
    const Cell t = cell_at(obs, GridEnv::kTargetPos);
    ++layers[t[2]];
    if (t[2] == 0) floor_cells.insert(t);
  }
  EXPECT_NEAR(layers[0] / double(kSeeds), 0.475, 0.0175);
  for (int z = 1; z < 4; ++z) EXPECT_NEAR(layers[z] / double(kSeeds), 0.175, 0.0135) << z;
  EXPECT_EQ(floor_cells.size(), 36u);  // every floor cell (the cube's elsewhere)
  // One cell high: always on the floor, never on the cube.
  auto flat = make(kGrid, pick_place_task("pick_and_place", 3, 2, 1));
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    flat->reset(seed, obs);
    EXPECT_EQ(cell_at(obs, GridEnv::kTargetPos)[2], 0);
    EXPECT_NE(cell_at(obs, GridEnv::kTargetPos), cell_at(obs, GridEnv::kObjectPos));
  }
}

TEST(PickPlaceGrid, GoalsRewardsAndSuccessAgreeWithTheCellsAtEveryStep) {
  // Random play on random tasks: the goals written are the header's, compute_reward and
  // is_success of them are the step's reward and success, and success is the cell-wise goal.
  Rng rng(23);
  int steps = 0, successes = 0;
  for (int task_i = 0; task_i < 150; ++task_i) {
    const int nx = 1 + int(rng.below(4)), ny = 1 + int(rng.below(4)), nz = 1 + int(rng.below(3));
    const Goal goal = static_cast<Goal>(rng.below(3));
    const auto task = pick_place_task(goal_name(goal), nx, ny, nz, 1 + int(rng.below(2)));
    SCOPED_TRACE(task.describe());
    auto e = make(kGrid, task);
    const env::GoalEnv& g = *env::as_goal_env(*e);
    std::vector<float> obs(GridEnv::kObsSize);
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      e->reset(derive_seed(task_i, seed), obs);
      const Cell start = cell_at(obs, GridEnv::kObjectPos);
      env::StepResult r;
      do {
        r = act(*e, int(rng.below(7)), obs);
        ++steps;
        const Json st = e->state_json();
        const Cell ef = st["effector"].get<Cell>(), o = st["object"].get<Cell>(),
                   t = st["target"].get<Cell>();
        const bool held = st["held"].get<bool>();
        Cell a = o, d = t;
        bool holds = o == t;
        if (goal == Goal::kReach) {
          a = ef;
          d = o;
          holds = ef == o;
        } else if (goal == Goal::kPick) {
          a = {o[0], o[1], held ? o[2] : 0};
          d = {start[0], start[1], 1};
          holds = held && o[2] >= 1;
        }
        ASSERT_EQ(achieved_at(obs), a);
        ASSERT_EQ(desired_at(obs), d);
        const std::span<const float> ag(obs.data() + GridEnv::kAchieved, 3),
            dg(obs.data() + GridEnv::kDesired, 3);
        ASSERT_EQ(g.compute_reward(ag, dg), r.reward);
        ASSERT_EQ(g.is_success(ag, dg), r.success);
        ASSERT_EQ(r.success, holds);
        ASSERT_EQ(r.terminated, holds);
        ASSERT_EQ(r.reward, holds ? 1000.0F : -1.0F);
        // The goal an episode achieved is a goal that holds (what hindsight relabelling uses).
        ASSERT_EQ(g.compute_reward(ag, ag), 1000.0F);
        successes += r.success;
      } while (!r.done());
    }
  }
  EXPECT_GT(steps, 20000);
  EXPECT_GT(successes, 100);
}

TEST(PickPlaceGrid, PickCountsOnlyAHeldCube) {
  // pick's achieved z is the cube's only while it is held: held on the floor is not picked,
  // held one cell up is.
  auto e = make(kGrid, pick_place_task("pick", 3, 1, 2, 2),
                layout({0, 0, 0}, {0, 0, 0}, {2, 0, 1}, Cell{1, 0, 0}));
  std::vector<float> obs(GridEnv::kObsSize);
  e->reset(0, obs);
  EXPECT_EQ(desired_at(obs), (Cell{0, 0, 1}));
  auto r = act(*e, GridEnv::kToggle, obs);
  EXPECT_EQ(obs[GridEnv::kHeld], 1.0F);
  EXPECT_EQ(achieved_at(obs), (Cell{0, 0, 0}));
  EXPECT_FALSE(r.success);
  r = act(*e, GridEnv::kPlusZ, obs);
  EXPECT_EQ(achieved_at(obs), (Cell{0, 0, 1}));
  EXPECT_TRUE(r.terminated && r.success);
  // A cube resting one cell up, on the distractor, is not held: its achieved z is 0, so it is
  // not picked (a pick episode cannot get it there without picking it first; pick's goal
  // functions must say so all the same).
  auto pnp = make(kGrid, pick_place_task("pick_and_place", 3, 1, 2, 2),
                  layout({0, 0, 0}, {0, 0, 0}, {2, 0, 0}, Cell{1, 0, 0}));
  pnp->reset(0, obs);
  for (int a : {GridEnv::kToggle, GridEnv::kPlusZ, GridEnv::kPlusX, GridEnv::kToggle}) {
    act(*pnp, a, obs);
  }
  ASSERT_EQ(cell_at(obs, GridEnv::kObjectPos), (Cell{1, 0, 1}));  // released onto the distractor
  ASSERT_EQ(obs[GridEnv::kHeld], 0.0F);
  const env::GoalEnv& pick = *env::as_goal_env(*e);
  const float resting[3] = {m(1), m(0), m(0)}, held[3] = {m(1), m(0), m(1)},
              desired[3] = {m(1), m(0), m(1)};
  EXPECT_FALSE(pick.is_success(resting, desired));
  EXPECT_EQ(pick.compute_reward(resting, desired), -1.0F);
  EXPECT_TRUE(pick.is_success(held, desired));
  EXPECT_EQ(pick.compute_reward(held, desired), 1000.0F);
}

TEST(PickPlaceGrid, LayoutsAreChecked) {
  const auto task = pick_place_task("pick", 4, 4, 3);
  for (const Json& bad :
       {Json::array(), Json{{"effector", {0, 0, 0}}, {"object", {1, 1, 0}}},
        layout({0, 0, 3}, {1, 1, 0}, {2, 2, 2}), layout({0, 0, 0}, {1, 1, 1}, {2, 2, 2}),
        layout({0, 0, 0}, {1, 1, 0}, {2, 2, 2}, Cell{3, 3, 0}),
        Json{{"effector", {0, 0, 0}}, {"object", {1, 1, 0}}, {"target", {2, 2, 2}}, {"cube", 1}},
        Json{{"effector", {0.5, 0, 0}}, {"object", {1, 1, 0}}, {"target", {2, 2, 2}}}}) {
    EXPECT_THROW(make(kGrid, task, bad), Error) << bad.dump();
  }
  try {
    make(kGrid, task, layout({0, 0, 3}, {1, 1, 0}, {2, 2, 2}));
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("outside the 4 x 4 x 3 workspace"), std::string::npos)
        << e.what();
  }
  // A 1 x 1 floor has no cell for a distractor: none may be given.
  EXPECT_NO_THROW(
      make(kGrid, pick_place_task("pick", 1, 1, 3, 2), layout({0, 0, 1}, {0, 0, 0}, {0, 0, 2})));
}

TEST(PickPlaceGrid, ScriptedPolicySolvesEveryGoalOnRandomTasks) {
  Rng rng(17);
  int episodes = 0;
  for (int task_i = 0; task_i < 300; ++task_i) {
    const int nx = 1 + int(rng.below(8)), ny = 1 + int(rng.below(8)), nz = 1 + int(rng.below(8));
    const int objects = 1 + int(rng.below(2));
    const Goal goal = static_cast<Goal>(rng.below(3));
    if (goal == Goal::kPick && nz < 2) continue;  // the spec's requirement: 2 cells of height
    const auto task = pick_place_task(goal_name(goal), nx, ny, nz, objects);
    SCOPED_TRACE(task.describe());
    auto e = make(kGrid, task);
    const testing::GridScript script(goal, nx, ny, nz);
    std::vector<float> obs(GridEnv::kObsSize);
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      e->reset(derive_seed(task_i, seed), obs);
      env::StepResult r;
      do {
        const int a = script.action(obs, e->state_json());
        ASSERT_GE(a, 0) << e->state_json().dump();
        r = act(*e, a, obs);
      } while (!r.done());
      EXPECT_TRUE(r.success) << "seed " << seed << ": " << e->state_json().dump();
      ++episodes;
    }
  }
  EXPECT_GT(episodes, 1000);
  // The target task, 200 seeds.
  auto e = make(kGrid, pick_place_task("pick_and_place", 6, 6, 4));
  const testing::GridScript script(Goal::kPickAndPlace, 6, 6, 4);
  std::vector<float> obs(GridEnv::kObsSize);
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    e->reset(seed, obs);
    env::StepResult r;
    do r = act(*e, script.action(obs, e->state_json()), obs);
    while (!r.done());
    EXPECT_TRUE(r.success) << "seed " << seed;
  }
}

// Held starts (the LF twin of panda_env's, training episodes only): the cube starts held in the
// effector's cell, the gripper closed; moves carry it, a toggle drops it to the floor; the
// layout records it as "held" and replays it; a pick goal holds once the held cube is a cell up.
TEST(PickPlaceGrid, AHeldStartPutsTheCubeInTheEffectorsCellUntilAToggle) {
  const auto task = pick_place_task("pick_and_place", 4, 4, 3);
  auto e = make(kGrid, task);
  ASSERT_TRUE(e->has_held_start());
  e->set_held_start(1.0);
  std::vector<float> obs(GridEnv::kObsSize);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    e->reset(seed, obs);
    const Cell ef = cell_at(obs, GridEnv::kEffectorPos), t = cell_at(obs, GridEnv::kTargetPos);
    ASSERT_EQ(cell_at(obs, GridEnv::kObjectPos), ef) << "seed " << seed;
    ASSERT_EQ(obs, expected(ef, ef, t, true, true)) << "seed " << seed;
    EXPECT_EQ(e->layout_json()["object"], "held");
    EXPECT_EQ(e->state_json()["object"].get<Cell>(), ef);  // traces keep the cell
    // The layout replays the held start.
    auto replay = make(kGrid, task, e->layout_json());
    std::vector<float> again(GridEnv::kObsSize);
    replay->reset(7, again);
    ASSERT_EQ(again, obs) << "seed " << seed;
    if (ef == t) continue;  // the goal holds at the start: nothing to carry
    // A move the workspace allows carries the cube; a toggle drops it to the floor.
    const int a = ef[0] + 1 < 4 ? GridEnv::kPlusX : GridEnv::kMinusX;
    const Cell moved{ef[0] + (a == GridEnv::kPlusX ? 1 : -1), ef[1], ef[2]};
    if (moved == t) continue;
    act(*e, a, obs);
    ASSERT_EQ(obs, expected(moved, moved, t, true, true)) << "seed " << seed;
    act(*e, GridEnv::kToggle, obs);
    const Cell fell{moved[0], moved[1], 0};
    if (fell == t) continue;
    ASSERT_EQ(obs, expected(moved, fell, t, false, false)) << "seed " << seed;
  }
  // A pick goal: one cell above the floor under the effector; the held cube meets it once it is
  // a cell up (at once when it starts there).
  auto pick = make(kGrid, pick_place_task("pick", 4, 4, 3));
  pick->set_held_start(1.0);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    pick->reset(seed, obs);
    const Cell ef = cell_at(obs, GridEnv::kEffectorPos);
    EXPECT_EQ(desired_at(obs), (Cell{ef[0], ef[1], 1})) << "seed " << seed;
    EXPECT_TRUE(act(*pick, GridEnv::kPlusZ, obs).success) << "seed " << seed;
  }
  EXPECT_THROW(e->set_held_start(1.5), Error);
  EXPECT_THROW(e->set_held_start(-0.1), Error);
  EXPECT_THROW(make(kGrid, task, layout({0, 0, 1}, {0, 0, 1}, {1, 1, 1})), Error);
  EXPECT_THROW(make(kGrid, task,
                    Json{{"effector", {0, 0, 1}},
                         {"object", "grasped"},
                         {"target", {1, 1, 1}},
                         {"distractor", nullptr}}),
               Error);
}

// A held start is drawn with its probability from a stream of its own: every other episode is
// what the env without held starts draws for that seed, and so are the effector, the target and
// the distractor of every episode.
TEST(PickPlaceGrid, HeldStartsComeAtTheirProbabilityAndChangeNothingElse) {
  const auto task = pick_place_task("pick_and_place", 4, 3, 2, 2);
  auto plain = make(kGrid, task), aided = make(kGrid, task);
  aided->set_held_start(0.5);
  std::vector<float> a(GridEnv::kObsSize), b(GridEnv::kObsSize);
  int held = 0;
  const int n = 200;
  for (int seed = 0; seed < n; ++seed) {
    plain->reset(seed, a);
    aided->reset(seed, b);
    const bool h = b[GridEnv::kHeld] > 0.5F;
    held += h ? 1 : 0;
    if (!h) {
      ASSERT_EQ(a, b) << "seed " << seed;
    }
    EXPECT_EQ(cell_at(a, GridEnv::kEffectorPos), cell_at(b, GridEnv::kEffectorPos));
    EXPECT_EQ(cell_at(a, GridEnv::kTargetPos), cell_at(b, GridEnv::kTargetPos));
    EXPECT_EQ(plain->state_json()["distractor"], aided->state_json()["distractor"]);
  }
  EXPECT_GT(held, 70);  // 100 expected; 70 and 130 are 4.2 standard deviations away
  EXPECT_LT(held, 130);
  aided->set_held_start(0.0);
  for (int seed = 0; seed < 20; ++seed) {
    aided->reset(seed, b);
    EXPECT_EQ(b[GridEnv::kHeld], 0.0F);
  }
}

}  // namespace
}  // namespace lfgen::domains::pick_place
