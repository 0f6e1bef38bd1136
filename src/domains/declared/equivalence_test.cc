// declared_grid running crafter's declaration (src/domains/crafter/lf_dynamics.yaml) against the
// hand-written crafter_grid: the same tasks, layouts, roles and seeds give identical
// observations, rewards, flags and success at every step, and the same tasks build.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/random.h"
#include "domains/crafter/test_util.h"
#include "domains/declared/lf_task_test.h"
#include "env/registry.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"

namespace lfgen::domains::declared {
namespace {

using testing::random_task;

const std::string kSource = LFGEN_SOURCE_DIR;

// crafter.yaml with its declaration named (the shipped spec keeps crafter_grid as its LF env).
oomdp::Spec crafter_spec() {
  const std::string path = kSource + "/src/domains/crafter/crafter.yaml";
  return oomdp::parse_spec(read_file(path) + "\nlf_dynamics: declared/lf_dynamics.yaml\n", path);
}

env::EnvOptions options(const oomdp::Spec& spec, env::TaskRole role, const Json& layout) {
  env::EnvOptions o = env::spec_env_options(spec, oomdp::Fidelity::kLow);
  o.role = role;
  o.layout = layout;
  return o;
}

// Steps both envs with the same actions from the same seed; every step must agree exactly.
// Returns the number of steps compared.
int compare_episode(env::Env& hand, env::Env& declared, std::uint64_t seed, Rng& actions,
                    const std::vector<int>& script = {}) {
  const int n = static_cast<int>(hand.observation_space().flat_size());
  EXPECT_EQ(n, static_cast<int>(declared.observation_space().flat_size()));
  EXPECT_EQ(hand.action_space().n(), declared.action_space().n());
  EXPECT_EQ(hand.max_episode_steps(), declared.max_episode_steps());
  std::vector<float> a(n), b(n);
  hand.reset(seed, a);
  declared.reset(seed, b);
  EXPECT_EQ(a, b) << "reset, seed " << seed << ", layout " << hand.layout_json().dump();
  EXPECT_EQ(hand.layout_json(), declared.layout_json()) << "seed " << seed;
  int steps = 0;
  for (;;) {
    const int act = steps < static_cast<int>(script.size())
                        ? script[steps]
                        : static_cast<int>(actions.below(hand.action_space().n()));
    const float x[1] = {static_cast<float>(act)};
    const env::StepResult r = hand.step(x, a);
    const env::StepResult s = declared.step(x, b);
    ++steps;
    EXPECT_EQ(a, b) << "step " << steps << ", action " << act;
    EXPECT_EQ(r.reward, s.reward) << "step " << steps;
    EXPECT_EQ(r.terminated, s.terminated) << "step " << steps;
    EXPECT_EQ(r.truncated, s.truncated) << "step " << steps;
    EXPECT_EQ(r.success, s.success) << "step " << steps;
    if (a != b || r.reward != s.reward || r.done() != s.done()) return steps;  // one report
    if (r.done()) return steps;
  }
}

TEST(DeclaredCrafter, RandomTasksSeedsAndActionsMatchCrafterGrid) {
  const oomdp::Spec spec = crafter_spec();
  const LfGenResult gen = lf_gen(spec);
  Rng rng(2026);
  int episodes = 0, steps = 0, refused = 0, source = 0;
  while (episodes < 1200) {
    const oomdp::Task task = random_task(gen.lf_domain, gen.lf_target, rng);
    const env::TaskRole role = rng.below(2) ? env::TaskRole::kSource : env::TaskRole::kTarget;
    const env::EnvOptions o = options(spec, role, nullptr);
    std::string why_hand, why_declared;
    const bool hand_ok = env::can_build("crafter_grid", task, o, &why_hand);
    const bool declared_ok = env::can_build("declared_grid", task, o, &why_declared);
    ASSERT_EQ(hand_ok, declared_ok) << task.describe() << ": " << why_hand << " / " << why_declared;
    EXPECT_EQ(env::goal_holds_at_reset("crafter_grid", task, o),
              env::goal_holds_at_reset("declared_grid", task, o))
        << task.describe();
    if (!hand_ok) {
      ++refused;
      continue;
    }
    auto hand = env::make_env("crafter_grid", task, o);
    auto declared = env::make_env("declared_grid", task, o);
    // Two episodes per env pair: a reset after an episode starts afresh in both.
    for (int k = 0; k < 2; ++k, ++episodes) {
      steps += compare_episode(*hand, *declared, rng.next(), rng);
      if (::testing::Test::HasFailure()) return;
    }
    source += role == env::TaskRole::kSource;
  }
  EXPECT_GT(refused, 0);  // tight arenas are refused by both
  EXPECT_GT(source, 50);
  EXPECT_GT(steps, 20000);
}

// The hand-written env's scripted layouts (grid_env_test.cc) with scripted and random actions.
TEST(DeclaredCrafter, ScriptedLayoutsMatchCrafterGrid) {
  using crafter::testing::crafter_task;
  const oomdp::Spec spec = crafter_spec();
  struct Scenario {
    oomdp::Task task;
    Json layout;
    std::vector<int> script;
  };
  auto probe = [](int heading) {
    return Json{{"agent", {{"x", 2}, {"y", 2}, {"heading", heading}}},
                {"trees", {{4, 2}}},
                {"rocks", {{2, 4}}},
                {"tables", {{0, 0}}}};
  };
  std::vector<Scenario> scenarios;
  for (const char* goal : {"navigate", "break", "craft"}) {
    for (int h = 0; h < 4; ++h) {
      scenarios.push_back({crafter_task(goal, 5, 5, 1, 1, 1), probe(h), {}});
    }
    // Break a tree, turn to the rock, break it, craft facing the table (with starting wood).
    scenarios.push_back({crafter_task(goal, 5, 5, 1, 1, 1, 2, 0),
                         probe(0),
                         {0, 3, 3, 1, 0, 3, 0, 0, 2, 2, 4, 1, 1, 0, 0, 4}});
    scenarios.push_back({crafter_task(goal, 5, 5, 1, 1, 1, 2, 1),
                         Json{{"agent", {{"x", 1}, {"y", 0}, {"heading", 2}}},
                              {"trees", {{4, 2}}},
                              {"rocks", {{2, 4}}},
                              {"tables", {{0, 0}}}},
                         {4, 4, 0, 3}});
  }
  // Tight arenas that fall back to the packing, and a large one.
  scenarios.push_back({crafter_task("craft", 4, 4, 2, 2, 1), nullptr, {}});
  scenarios.push_back({crafter_task("break", 2, 3, 1, 0, 0), nullptr, {}});
  scenarios.push_back({crafter_task("craft", 12, 12, 5, 3, 1), nullptr, {}});
  Rng rng(7);
  for (const auto& s : scenarios) {
    for (env::TaskRole role : {env::TaskRole::kTarget, env::TaskRole::kSource}) {
      const env::EnvOptions o = options(spec, role, s.layout);
      auto hand = env::make_env("crafter_grid", s.task, o);
      auto declared = env::make_env("declared_grid", s.task, o);
      for (int k = 0; k < 20; ++k) {
        compare_episode(*hand, *declared, rng.next(), rng, k == 0 ? s.script : std::vector<int>{});
        ASSERT_FALSE(::testing::Test::HasFailure()) << s.task.describe() << " " << s.layout.dump();
      }
    }
  }
}

// Options reach both envs the same way (the spec's env: section and overrides).
TEST(DeclaredCrafter, OptionsMatchCrafterGrid) {
  const oomdp::Spec spec = crafter_spec();
  const oomdp::Task task = crafter::testing::crafter_task("break", 6, 6, 2, 1, 0);
  env::EnvOptions o = options(spec, env::TaskRole::kSource, nullptr);
  o.values = {{"max_steps", 7}, {"step_reward", -2}, {"goal_reward", 5}, {"break_bonus", 3}};
  auto hand = env::make_env("crafter_grid", task, o);
  auto declared = env::make_env("declared_grid", task, o);
  Rng rng(3);
  for (int k = 0; k < 50; ++k) compare_episode(*hand, *declared, rng.next(), rng);
  o.values = {{"no_such_option", 1}};
  EXPECT_THROW(env::make_env("declared_grid", task, o), Error);
}

TEST(DeclaredGrid, NeedsADeclaration) {
  const oomdp::Task task = crafter::testing::crafter_task("break", 6, 6, 2, 1, 0);
  try {
    env::make_env("declared_grid", task, {});
    FAIL() << "built without a declaration";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("lf_dynamics"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lfgen::domains::declared
