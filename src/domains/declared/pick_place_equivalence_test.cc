// declared_grid running pick-place's declaration (src/domains/pick_place/declared/
// lf_dynamics.yaml) against the hand-written pick_place_grid: on the same tasks, layouts and
// seeds, identical spaces, observations, rewards, terminated/truncated flags and success at
// every step, identical goal functions (compute_reward, is_success) on the goals written and on
// relabelled ones, and the same tasks built or refused. Every scripted scenario of
// src/domains/pick_place/grid_env_test.cc is replayed on both envs, then random episodes over
// random tasks of the spec's LF task space.
#include <iostream>
#include <set>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/random.h"
#include "domains/declared/lf_task_test.h"
#include "domains/pick_place/test_util.h"
#include "env/goal_env.h"
#include "env/registry.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"

namespace lfgen::domains::declared {
namespace {

using testing::random_task;

using pick_place::GridEnv;
using pick_place::testing::pick_place_task;
using Cell = std::array<int, 3>;

const std::string kSource = LFGEN_SOURCE_DIR;

// pick_place.yaml with its declaration named (the shipped spec keeps pick_place_grid as its LF
// env).
const oomdp::Spec& pick_place_spec() {
  static const oomdp::Spec spec = [] {
    const std::string path = kSource + "/src/domains/pick_place/pick_place.yaml";
    return oomdp::parse_spec(read_file(path) + "\nlf_dynamics: declared/lf_dynamics.yaml\n", path);
  }();
  return spec;
}

env::EnvOptions options(const Json& layout, env::TaskRole role = env::TaskRole::kTarget) {
  env::EnvOptions o = env::spec_env_options(pick_place_spec(), oomdp::Fidelity::kLow);
  o.role = role;
  o.layout = layout;
  return o;
}

// pick_place_grid's layout (grid_env.h) in the declaration's form: the effector is the agent,
// each entity a list of cells (the distractor's empty when there is none).
Json declared_layout(const Json& hand) {
  if (!hand.is_object()) return hand;
  Json d = Json::object();
  for (const auto& [key, value] : hand.items()) {
    if (key == "effector" && value.is_array() && value.size() == 3) {
      d["agent"] = {{"x", value[0]}, {"y", value[1]}, {"z", value[2]}};
    } else if (key == "effector") {
      d["agent"] = value;
    } else if (key == "distractor" && value.is_null()) {
      d["distractor"] = Json::array();
    } else {
      d[key] = Json::array({value});
    }
  }
  return d;
}

Json hand_layout(const Cell& e, const Cell& o, const Cell& t, const Json& distractor = nullptr) {
  return {{"effector", e}, {"object", o}, {"target", t}, {"distractor", distractor}};
}

struct Envs {
  std::unique_ptr<env::Env> hand, declared;
};

Envs make_both(const oomdp::Task& task, const Json& layout = nullptr,
               std::map<std::string, double> values = {}) {
  env::EnvOptions h = options(layout), d = options(declared_layout(layout));
  h.values = values;
  d.values = std::move(values);
  return {env::make_env("pick_place_grid", task, h), env::make_env("declared_grid", task, d)};
}

// Counts what the comparisons covered.
struct Tally {
  long long episodes = 0, steps = 0, relabelled = 0;
};

// compute_reward and is_success of both envs agree on (achieved, desired).
void expect_same_goal_functions(const env::GoalEnv& a, const env::GoalEnv& b,
                                std::span<const float> achieved, std::span<const float> desired,
                                Tally& tally) {
  ASSERT_EQ(a.compute_reward(achieved, desired), b.compute_reward(achieved, desired))
      << "achieved " << achieved[0] << " " << achieved[1] << " " << achieved[2] << ", desired "
      << desired[0] << " " << desired[1] << " " << desired[2];
  ASSERT_EQ(a.is_success(achieved, desired), b.is_success(achieved, desired));
  ++tally.relabelled;
}

// Steps both envs with the same actions from the same seed (actions from `script`, then from
// `policy` when given, else uniform); every step must agree exactly. At every step the goal
// functions are compared on the goals written and on relabelled goals: the achieved goals of
// earlier steps (hindsight's 'future' and 'episode' strategies), and random goals on and off
// the cells.
void compare_episode(Envs& e, std::uint64_t seed, Rng& rng, Tally& tally,
                     const std::vector<int>& script = {},
                     const pick_place::testing::GridScript* policy = nullptr,
                     bool reset_only = false) {
  env::Env& hand = *e.hand;
  env::Env& declared = *e.declared;
  const env::GoalEnv* hg = env::as_goal_env(hand);
  const env::GoalEnv* dg = env::as_goal_env(declared);
  ASSERT_NE(dg, nullptr) << "declared_grid is a GoalEnv for a goal-conditioned declaration";
  ASSERT_EQ(hand.observation_space().describe(), declared.observation_space().describe());
  ASSERT_EQ(hand.observation_space().low(), declared.observation_space().low());
  ASSERT_EQ(hand.observation_space().high(), declared.observation_space().high());
  ASSERT_EQ(hand.action_space().n(), declared.action_space().n());
  ASSERT_EQ(hand.max_episode_steps(), declared.max_episode_steps());
  ASSERT_EQ(hg->goal_layout().achieved_offset, dg->goal_layout().achieved_offset);
  ASSERT_EQ(hg->goal_layout().desired_offset, dg->goal_layout().desired_offset);
  ASSERT_EQ(hg->goal_layout().size, dg->goal_layout().size);
  ASSERT_EQ(hg->terminates_on_success(), dg->terminates_on_success());
  const int n = static_cast<int>(hand.observation_space().flat_size());
  std::vector<float> a(n), b(n);
  hand.reset(seed, a);
  declared.reset(seed, b);
  ASSERT_EQ(a, b) << "reset, seed " << seed << ", layout " << hand.layout_json().dump();
  // The same cells (key order aside).
  ASSERT_EQ(nlohmann::json::parse(declared_layout(hand.layout_json()).dump()),
            nlohmann::json::parse(declared.layout_json().dump()))
      << "seed " << seed;
  if (reset_only) return;
  std::vector<std::array<float, 3>> achieved_so_far;
  const int ao = GridEnv::kAchieved, dofs = GridEnv::kDesired;
  for (int steps = 0;;) {
    int act = 0;
    if (steps < static_cast<int>(script.size())) {
      act = script[steps];
    } else if (policy != nullptr) {
      act = policy->action(a, hand.state_json());
      ASSERT_GE(act, 0) << hand.state_json().dump();
    } else {
      act = static_cast<int>(rng.below(GridEnv::kNumActions));
    }
    const float x[1] = {static_cast<float>(act)};
    const env::StepResult r = hand.step(x, a);
    const env::StepResult s = declared.step(x, b);
    ++steps;
    ++tally.steps;
    ASSERT_EQ(a, b) << "step " << steps << ", action " << act << ", seed " << seed;
    ASSERT_EQ(r.reward, s.reward) << "step " << steps;
    ASSERT_EQ(r.terminated, s.terminated) << "step " << steps;
    ASSERT_EQ(r.truncated, s.truncated) << "step " << steps;
    ASSERT_EQ(r.success, s.success) << "step " << steps;
    ASSERT_EQ(hand.episode_steps(), declared.episode_steps());
    ASSERT_EQ(hand.state_json()["held"].get<bool>(), !declared.state_json()["held"].is_null());
    // The goals written, and relabelled goals.
    const std::span<const float> ag(a.data() + ao, 3), dgl(a.data() + dofs, 3);
    expect_same_goal_functions(*hg, *dg, ag, dgl, tally);
    achieved_so_far.push_back({a[ao], a[ao + 1], a[ao + 2]});
    for (int k = 0; k < 3; ++k) {
      const auto& other = achieved_so_far[rng.below(achieved_so_far.size())];
      expect_same_goal_functions(*hg, *dg, ag, other, tally);
      expect_same_goal_functions(*hg, *dg, other, dgl, tally);
    }
    float g1[3], g2[3];
    for (int i = 0; i < 3; ++i) {
      g1[i] = static_cast<float>(rng.below(8)) * static_cast<float>(pick_place::kCellSize);
      g2[i] = rng.below(2) ? g1[i] : static_cast<float>(rng.uniform(-0.05, 0.4));
    }
    expect_same_goal_functions(*hg, *dg, g1, g2, tally);
    expect_same_goal_functions(*hg, *dg, g2, g1, tally);
    if (::testing::Test::HasFailure()) return;
    if (r.done()) break;
  }
  ++tally.episodes;
}

// Both envs build the task, or both refuse it.
void expect_same_build(const oomdp::Task& task, const Json& layout = nullptr) {
  const env::EnvOptions h = options(layout), d = options(declared_layout(layout));
  std::string why_hand, why_declared;
  const bool hand_ok = env::can_build("pick_place_grid", task, h, &why_hand);
  const bool declared_ok = env::can_build("declared_grid", task, d, &why_declared);
  EXPECT_EQ(hand_ok, declared_ok) << task.describe() << " " << layout.dump() << ": " << why_hand
                                  << " / " << why_declared;
  bool hand_threw = false, declared_threw = false;
  try {
    env::make_env("pick_place_grid", task, h);
  } catch (const Error&) {
    hand_threw = true;
  }
  try {
    env::make_env("declared_grid", task, d);
  } catch (const Error&) {
    declared_threw = true;
  }
  EXPECT_EQ(hand_threw, !hand_ok) << task.describe();
  EXPECT_EQ(declared_threw, !declared_ok) << task.describe();
  EXPECT_EQ(env::goal_holds_at_reset("pick_place_grid", task, h),
            env::goal_holds_at_reset("declared_grid", task, d))
      << task.describe();
}

constexpr int kPx = GridEnv::kPlusX, kMx = GridEnv::kMinusX, kPy = GridEnv::kPlusY,
              kMy = GridEnv::kMinusY, kPz = GridEnv::kPlusZ, kMz = GridEnv::kMinusZ,
              kToggle = GridEnv::kToggle;

// One scripted scenario of grid_env_test.cc: a task, a fixed layout (null: random placement)
// and a script, replayed from `seeds` seeds on both envs (the script's actions first, then
// uniform ones or the scripted policy's).
struct Scenario {
  std::string name;
  oomdp::Task task;
  Json layout;
  std::vector<int> script;
  int seeds = 1;
  bool policy = false;
};

std::vector<Scenario> scenarios() {
  std::vector<Scenario> s;
  // EachMoveGoesOneCellAndStopsAtTheBounds.
  s.push_back({"moves and bounds",
               pick_place_task("pick_and_place", 4, 3, 2),
               hand_layout({1, 1, 0}, {3, 0, 0}, {0, 2, 1}),
               {kPx, kPx, kPx, kMx, kPy, kPy, kMy, kMy, kMy, kPz, kPz, kMz, kMz, kMx, kMx, kMx},
               5});
  s.push_back({"1 x 1 x 1, no move goes anywhere",
               pick_place_task("pick", 1, 1, 1),
               hand_layout({0, 0, 0}, {0, 0, 0}, {0, 0, 0}),
               {kPx, kMx, kPy, kMy, kPz, kMz},
               5});
  // GraspCarryReleaseAndFall.
  s.push_back({"grasp, carry, release, fall",
               pick_place_task("pick_and_place", 3, 3, 3),
               hand_layout({0, 0, 2}, {1, 1, 0}, {2, 1, 2}),
               {kToggle, kToggle, kPx, kPy, kMz, kMz, kToggle, kPz, kPz, kToggle, kToggle, kToggle,
                kMz, kMz, kToggle, kPz, kPz, kPx},
               5});
  // ReleasedOnTheTargetSucceedsAfterTheFall.
  s.push_back({"released above the target",
               pick_place_task("pick_and_place", 2, 1, 3),
               hand_layout({0, 0, 0}, {0, 0, 0}, {1, 0, 0}),
               {kToggle, kPz, kPz, kPx, kToggle},
               5});
  // TheDistractorBlocksItsCell.
  s.push_back({"the distractor blocks its cell",
               pick_place_task("pick_and_place", 3, 1, 2, 2),
               hand_layout({0, 0, 0}, {0, 0, 0}, {2, 0, 0}, Cell{1, 0, 0}),
               {kPx, kToggle, kPz, kPx, kMz, kToggle, kToggle, kPx, kMz},
               5});
  // EachGoal.
  s.push_back({"reach",
               pick_place_task("reach", 3, 3, 2),
               hand_layout({0, 1, 1}, {1, 1, 0}, {2, 2, 1}),
               {kPx, kMz},
               5});
  s.push_back({"pick",
               pick_place_task("pick", 3, 3, 2),
               hand_layout({1, 1, 0}, {1, 1, 0}, {2, 2, 1}),
               {kToggle, kPz},
               5});
  s.push_back({"pick_and_place held in the air",
               pick_place_task("pick_and_place", 2, 1, 2, 2),
               hand_layout({0, 0, 0}, {0, 0, 0}, {0, 0, 1}, Cell{1, 0, 0}),
               {kToggle, kPz},
               5});
  std::vector<int> cycle;
  for (int t = 0; t < 50; ++t) cycle.push_back(t % 7);
  s.push_back({"pick one cell high never holds", pick_place_task("pick", 3, 3, 1),
               hand_layout({1, 1, 0}, {1, 1, 0}, {0, 0, 0}), cycle, 5});
  // TruncatesAfter50Steps.
  s.push_back({"toggling truncates after 50 steps", pick_place_task("pick_and_place", 6, 6, 4),
               nullptr, std::vector<int>(50, kToggle), 20});
  // PickCountsOnlyAHeldCube.
  s.push_back({"pick counts only a held cube",
               pick_place_task("pick", 3, 1, 2, 2),
               hand_layout({0, 0, 0}, {0, 0, 0}, {2, 0, 1}, Cell{1, 0, 0}),
               {kToggle, kPz},
               5});
  s.push_back({"released onto the distractor",
               pick_place_task("pick_and_place", 3, 1, 2, 2),
               hand_layout({0, 0, 0}, {0, 0, 0}, {2, 0, 0}, Cell{1, 0, 0}),
               {kToggle, kPz, kPx, kToggle},
               5});
  // LayoutsAreChecked: a 1 x 1 floor with 2 objects takes no distractor.
  s.push_back({"1 x 1 floor, 2 objects",
               pick_place_task("pick", 1, 1, 3, 2),
               hand_layout({0, 0, 1}, {0, 0, 0}, {0, 0, 2}),
               {},
               5});
  // PlacementFollowsItsRules: 400 seeds of each case.
  for (const Cell c : {Cell{6, 6, 4}, Cell{2, 2, 1}, Cell{1, 1, 1}, Cell{1, 1, 3}, Cell{8, 8, 8},
                       Cell{3, 1, 1}, Cell{1, 4, 2}, Cell{2, 1, 3}}) {
    for (int objects : {1, 2}) {
      s.push_back({"placement",
                   pick_place_task("pick_and_place", c[0], c[1], c[2], objects),
                   nullptr,
                   {},
                   400});
    }
  }
  // TheTargetIsOnTheFloorWithProbabilityPointThree...: 20000 seeds, and a flat workspace.
  s.push_back({"target layers", pick_place_task("pick_and_place", 6, 6, 4), nullptr, {}, 20000});
  s.push_back({"flat target", pick_place_task("pick_and_place", 3, 2, 1), nullptr, {}, 200});
  // ScriptedPolicySolvesEveryGoalOnRandomTasks: the target task, 200 seeds.
  s.push_back({"scripted policy, target task",
               pick_place_task("pick_and_place", 6, 6, 4),
               nullptr,
               {},
               200,
               true});
  return s;
}

TEST(DeclaredPickPlace, TheDeclarationIsAGoalEnvWithPickPlaceGridsSpaces) {
  Envs e = make_both(pick_place_task("pick_and_place", 6, 6, 4));
  EXPECT_EQ(e.declared->observation_space().flat_size(), 17);
  EXPECT_EQ(e.declared->action_space().n(), 7);
  const env::GoalEnv* g = env::as_goal_env(*e.declared);
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->goal_layout().achieved_offset, 11);
  EXPECT_EQ(g->goal_layout().desired_offset, 14);
  EXPECT_TRUE(g->terminates_on_success());
  // A declaration without goal vectors is no GoalEnv (HER refuses it).
  const std::string crafter = kSource + "/src/domains/crafter/crafter.yaml";
  const oomdp::Spec c =
      oomdp::parse_spec(read_file(crafter) + "\nlf_dynamics: declared/lf_dynamics.yaml\n", crafter);
  auto plain = env::make_env("declared_grid", lf_gen(c).lf_target,
                             env::spec_env_options(c, oomdp::Fidelity::kLow));
  EXPECT_EQ(env::as_goal_env(*plain), nullptr);
}

TEST(DeclaredPickPlace, EveryScriptedScenarioOfGridEnvTestMatchesPickPlaceGrid) {
  Rng rng(11);
  Tally tally;
  int scenarios_run = 0;
  long long resets = 0;
  for (const Scenario& sc : scenarios()) {
    SCOPED_TRACE(sc.name + ": " + sc.task.describe() + " " + sc.layout.dump());
    Envs e = make_both(sc.task, sc.layout);
    const pick_place::testing::GridScript script(
        pick_place::parse_goal(sc.task.goal(), "test"),
        static_cast<int>(sc.task.get("workspace").get("length")),
        static_cast<int>(sc.task.get("workspace").get("width")),
        static_cast<int>(sc.task.get("workspace").get("height")));
    for (int k = 0; k < sc.seeds; ++k) {
      // Past 400 seeds, the resets alone (the placement's draws).
      compare_episode(e, derive_seed(sc.seeds, k), rng, tally, sc.script,
                      sc.policy ? &script : nullptr, k >= 400);
      resets += 1;
      ASSERT_FALSE(::testing::Test::HasFailure()) << "seed " << k;
    }
    ++scenarios_run;
  }
  // PickCountsOnlyAHeldCube's goals by hand: a cube resting one cell up is not picked.
  Envs pick = make_both(pick_place_task("pick", 3, 1, 2, 2),
                        hand_layout({0, 0, 0}, {0, 0, 0}, {2, 0, 1}, Cell{1, 0, 0}));
  const float m = static_cast<float>(pick_place::kCellSize);
  const float resting[3] = {m, 0, 0}, held[3] = {m, 0, m}, desired[3] = {m, 0, m};
  for (const float* g : {resting, held}) {
    expect_same_goal_functions(*env::as_goal_env(*pick.hand), *env::as_goal_env(*pick.declared),
                               std::span<const float>(g, 3), desired, tally);
  }
  EXPECT_FALSE(env::as_goal_env(*pick.declared)->is_success(resting, desired));
  EXPECT_TRUE(env::as_goal_env(*pick.declared)->is_success(held, desired));
  EXPECT_EQ(scenarios_run, 32);
  EXPECT_GT(tally.episodes, 7000);
  EXPECT_GT(resets, 26000);
  std::cout << "scripted: " << scenarios_run << " scenarios, " << resets << " resets, "
            << tally.episodes << " episodes, " << tally.steps << " steps, " << tally.relabelled
            << " goal-function comparisons\n";
}

TEST(DeclaredPickPlace, TheScriptedPolicyOnRandomTasksMatchesPickPlaceGrid) {
  // ScriptedPolicySolvesEveryGoalOnRandomTasks: 300 random tasks, 5 seeds each.
  Rng rng(17), actions(5);
  Tally tally;
  for (int task_i = 0; task_i < 300; ++task_i) {
    const int nx = 1 + int(rng.below(8)), ny = 1 + int(rng.below(8)), nz = 1 + int(rng.below(8));
    const int objects = 1 + int(rng.below(2));
    const auto goal = static_cast<pick_place::Goal>(rng.below(3));
    if (goal == pick_place::Goal::kPick && nz < 2) continue;
    const auto task = pick_place_task(pick_place::goal_name(goal), nx, ny, nz, objects);
    SCOPED_TRACE(task.describe());
    Envs e = make_both(task);
    const pick_place::testing::GridScript script(goal, nx, ny, nz);
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      compare_episode(e, derive_seed(task_i, seed), actions, tally, {}, &script);
      ASSERT_FALSE(::testing::Test::HasFailure());
    }
  }
  EXPECT_GT(tally.episodes, 1000);
}

TEST(DeclaredPickPlace, RandomTasksSeedsAndActionsMatchPickPlaceGrid) {
  const LfGenResult gen = lf_gen(pick_place_spec());
  Rng rng(2027);
  Tally tally;
  std::set<std::string> goals;
  std::set<double> counts, sides;
  int refused = 0, outside = 0;
  while (tally.episodes < 1200) {
    oomdp::Task task = random_task(gen.lf_domain, gen.lf_target, rng);
    // One task in eight leaves the task space (a side of 0, 9 or 2.5 cells, 0 or 3 objects):
    // both envs must refuse it.
    if (rng.below(8) == 0) {
      ++outside;
      const double bad[] = {0, 9, 2.5};
      task = rng.below(2)
                 ? task.with_value("cubes", "count", rng.below(2) ? 0.0 : 3.0)
                 : task.with_value("workspace",
                                   rng.below(2) ? "length" : (rng.below(2) ? "width" : "height"),
                                   bad[rng.below(3)]);
    }
    SCOPED_TRACE(task.describe());
    expect_same_build(task);
    ASSERT_FALSE(::testing::Test::HasFailure());
    if (!env::can_build("pick_place_grid", task, options(nullptr))) {
      ++refused;
      continue;
    }
    goals.insert(task.goal());
    counts.insert(task.class_total("object", "count"));
    for (const char* p : {"length", "width", "height"}) {
      sides.insert(task.get("workspace").get(p));
    }
    Envs e = make_both(task);
    // Two episodes per env pair: a reset after an episode starts afresh in both.
    for (int k = 0; k < 2; ++k) {
      compare_episode(e, rng.next(), rng, tally);
      ASSERT_FALSE(::testing::Test::HasFailure());
    }
  }
  EXPECT_EQ(refused, outside);  // every task of the task space builds, none outside it
  EXPECT_EQ(goals.size(), 3U);
  EXPECT_EQ(counts, (std::set<double>{1, 2}));
  EXPECT_EQ(sides.size(), 8U);
  EXPECT_GT(tally.steps, 30000);
  std::cout << "random: " << tally.episodes << " episodes, " << tally.steps << " steps, "
            << tally.relabelled << " goal-function comparisons, " << refused
            << " tasks refused by both\n";
}

TEST(DeclaredPickPlace, BadLayoutsAreRefusedByBoth) {
  // LayoutsAreChecked and TheDistractorBlocksItsCell's bad layouts.
  const auto task = pick_place_task("pick", 4, 4, 3);
  for (const Json& bad :
       {Json::array(), Json{{"effector", {0, 0, 0}}, {"object", {1, 1, 0}}},
        hand_layout({0, 0, 3}, {1, 1, 0}, {2, 2, 2}), hand_layout({0, 0, 0}, {1, 1, 1}, {2, 2, 2}),
        hand_layout({0, 0, 0}, {1, 1, 0}, {2, 2, 2}, Cell{3, 3, 0}),
        Json{{"effector", {0, 0, 0}}, {"object", {1, 1, 0}}, {"target", {2, 2, 2}}, {"cube", 1}},
        Json{{"effector", {0.5, 0, 0}}, {"object", {1, 1, 0}}, {"target", {2, 2, 2}}}}) {
    expect_same_build(task, bad);
    EXPECT_FALSE(env::can_build("declared_grid", task, options(declared_layout(bad))))
        << bad.dump();
  }
  const auto two = pick_place_task("pick_and_place", 3, 1, 2, 2);
  for (const Json& bad : {hand_layout({1, 0, 0}, {0, 0, 0}, {2, 0, 0}, Cell{1, 0, 0}),
                          hand_layout({0, 0, 0}, {1, 0, 0}, {2, 0, 0}, Cell{1, 0, 0}),
                          hand_layout({0, 0, 0}, {0, 0, 0}, {1, 0, 0}, Cell{1, 0, 0}),
                          hand_layout({0, 0, 0}, {0, 0, 0}, {2, 0, 0}, Cell{1, 0, 1}),
                          hand_layout({0, 0, 0}, {0, 0, 0}, {2, 0, 0})}) {
    expect_same_build(two, bad);
    EXPECT_FALSE(env::can_build("declared_grid", two, options(declared_layout(bad)))) << bad.dump();
  }
  expect_same_build(pick_place_task("pick", 1, 1, 3, 2),
                    hand_layout({0, 0, 1}, {0, 0, 0}, {0, 0, 2}));
}

TEST(DeclaredPickPlace, OptionsMatchPickPlaceGrid) {
  const auto task = pick_place_task("reach", 3, 3, 2);
  Envs e = make_both(task, nullptr, {{"max_steps", 7}, {"step_reward", -2}, {"goal_reward", 5}});
  Rng rng(3);
  Tally tally;
  for (int k = 0; k < 200; ++k) compare_episode(e, rng.next(), rng, tally);
  EXPECT_LE(tally.steps, 7 * 200);
  env::EnvOptions o = options(nullptr);
  o.values = {{"no_such_option", 1}};
  EXPECT_THROW(env::make_env("declared_grid", task, o), Error);
  EXPECT_THROW(env::make_env("pick_place_grid", task, o), Error);
}

}  // namespace
}  // namespace lfgen::domains::declared
