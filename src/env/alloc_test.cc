// A step allocates nothing: the global operator new of this test binary counts allocations
// (it always forwards to malloc, so the other tests of the binary are unaffected), and the
// tests below assert a count of zero across many reset() and step() calls of every registered
// env and of a VecEnv of 64.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "base/random.h"
#include "env/suite_cases.h"
#include "env/vec_env.h"

namespace {
std::atomic<long long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace lfgen::env {
namespace {

TEST(Allocation, CounterSeesAllocations) {
  const long long before = g_allocations.load();
  std::vector<int> v(100);
  volatile int sink = v[99];
  (void)sink;
  EXPECT_GE(g_allocations.load() - before, 1);
}

TEST(Allocation, ResetAndStepAllocateNothing) {
  for (const auto& c : testing::suite_cases()) {
    SCOPED_TRACE(c.label());
    auto env = make_env(c.env, c.task, c.options);
    std::vector<float> obs(env->observation_space().flat_size());
    const int n = env->action_space().n();
    Rng rng(1);
    float action[1] = {0};
    env->reset(0, obs);
    const long long before = g_allocations.load();
    std::uint64_t episode = 0;
    for (int t = 0; t < 20000; ++t) {
      action[0] = static_cast<float>(rng.below(n));
      if (env->step(action, obs).done()) env->reset(++episode, obs);
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << "allocations in 20000 steps";
    EXPECT_GT(episode, 0u);
  }
}

TEST(Allocation, VecEnvStepAllocatesNothing) {
  for (const auto& c : testing::suite_cases(0)) {
    SCOPED_TRACE(c.label());
    std::vector<std::unique_ptr<Env>> envs;
    for (int i = 0; i < 64; ++i) envs.push_back(make_env(c.env, c.task, c.options));
    VecEnv vec(std::move(envs), 3);
    std::vector<float> actions(64);
    Rng rng(2);
    long long finished = 0;
    const long long before = g_allocations.load();
    for (int t = 0; t < 1000; ++t) {
      for (auto& a : actions) a = static_cast<float>(rng.below(vec.action_space().n()));
      vec.step(actions);
      finished += static_cast<long long>(vec.finished().size());
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << "allocations in 1000 VecEnv steps";
    EXPECT_GT(finished, 0);
  }
}

}  // namespace
}  // namespace lfgen::env
