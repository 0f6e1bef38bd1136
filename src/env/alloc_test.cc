// A step allocates nothing: the global operator new of this test binary counts allocations
// (it always forwards to malloc, so the other tests of the binary are unaffected), and the
// tests below assert a count of zero across many reset() and step() calls of every registered
// env and of a VecEnv of 64. An env that steps a physics engine may call it: what the engine
// allocates with malloc is counted by that domain's own tests (for MuJoCo,
// src/domains/pick_place/panda_env_test.cc counts mju_malloc).
#include <gtest/gtest.h>

#include "base/allocation_count_test.h"

#include "base/random.h"
#include "env/suite_cases.h"
#include "env/vec_env.h"

namespace lfgen::env {
namespace {

using lfgen::testing::g_allocations;

TEST(Allocation, CounterSeesAllocations) {
  const long long before = g_allocations.load();
  std::vector<int> v(100);
  volatile int sink = v[99];
  (void)sink;
  EXPECT_GE(g_allocations.load() - before, 1);
}

// A uniformly random action written into `a` (allocates nothing): Discrete or Box.
void random_action(const Space& s, Rng& rng, std::span<float> a) {
  if (s.is_discrete()) {
    a[0] = static_cast<float>(rng.below(s.n()));
    return;
  }
  for (int i = 0; i < s.flat_size(); ++i) a[i] = float(rng.uniform(s.low()[i], s.high()[i]));
}

TEST(Allocation, ResetAndStepAllocateNothing) {
  for (const auto& c : testing::suite_cases()) {
    SCOPED_TRACE(c.label());
    auto env = make_env(c.env, c.task, c.options);
    std::vector<float> obs(env->observation_space().flat_size());
    std::vector<float> action(env->action_space().flat_size());
    Rng rng(1);
    env->reset(0, obs);
    const long long before = g_allocations.load();
    std::uint64_t episode = 0;
    const int steps = c.steps(20000);
    for (int t = 0; t < steps; ++t) {
      random_action(env->action_space(), rng, action);
      if (env->step(action, obs).done()) env->reset(++episode, obs);
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << "allocations in " << steps << " steps";
    EXPECT_GT(episode, 0u);
  }
}

TEST(Allocation, VecEnvStepAllocatesNothing) {
  for (const auto& c : testing::suite_cases(0)) {
    SCOPED_TRACE(c.label());
    std::vector<std::unique_ptr<Env>> envs;
    for (int i = 0; i < 64; ++i) envs.push_back(make_env(c.env, c.task, c.options));
    VecEnv vec(std::move(envs), 3);
    const int dim = vec.action_dim();
    std::vector<float> actions(64 * std::size_t(dim));
    Rng rng(2);
    long long finished = 0;
    const long long before = g_allocations.load();
    const int steps = c.steps(1000);
    for (int t = 0; t < steps; ++t) {
      for (int i = 0; i < 64; ++i) {
        random_action(vec.action_space(), rng, std::span<float>(actions).subspan(i * dim, dim));
      }
      vec.step(actions);
      finished += static_cast<long long>(vec.finished().size());
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << "allocations in " << steps << " VecEnv steps";
    EXPECT_GT(finished, 0);
  }
}

// The declared format's endings and map features (fails, triggers, conditional effects, token
// removal, fixed cells: src/domains/declared/testdata/dungeon.yaml) allocate nothing either.
TEST(Allocation, TheDungeonTestDeclarationAllocatesNothing) {
  const oomdp::Spec spec = oomdp::load_spec(std::string(LFGEN_SOURCE_DIR) +
                                            "/src/domains/declared/testdata/dungeon.yaml");
  const oomdp::Task task = spec.target.with_value("keys", "count", 2);
  auto env = make_env("declared_grid", task, spec_env_options(spec, oomdp::Fidelity::kLow));
  std::vector<float> obs(env->observation_space().flat_size());
  std::vector<float> action(1);
  Rng rng(1);
  env->reset(0, obs);
  const long long before = g_allocations.load();
  std::uint64_t episode = 0;
  for (int t = 0; t < 20000; ++t) {
    random_action(env->action_space(), rng, action);
    if (env->step(action, obs).done()) env->reset(++episode, obs);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(episode, 0u);
}

}  // namespace
}  // namespace lfgen::env
