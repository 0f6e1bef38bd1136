// The HF teacher's batch steps without allocating: its slot envs switch task at each reset
// (TaskTeacher::draw) with nothing built or allocated. The global operator new of the rl test
// binary counts allocations here (it always forwards to malloc: the other tests are unaffected).
#include <gtest/gtest.h>

#include "base/allocation_count_test.h"

#include "base/random.h"
#include "env/registry.h"
#include "env/vec_env.h"
#include "rl/teacher_env.h"
#include "rl/test_envs_test.h"

namespace lfgen::rl {
namespace {

using lfgen::testing::g_allocations;

TEST(TeacherEnv, ABatchOfMixedTasksStepsWithoutAllocating) {
  const auto a = testing::small_navigate_task();
  const auto b = a.with_value("arena", "width", 7).with_value("arena", "height", 7);
  TeacherConfig c;
  c.window = 4;
  c.cap = 3000;
  TaskTeacher teacher(c, {env::make_env("crafter_grid", a)->max_episode_steps(),
                          env::make_env("crafter_grid", b)->max_episode_steps()});
  std::vector<std::unique_ptr<env::Env>> slots;
  for (int i = 0; i < 16; ++i) {
    std::vector<std::unique_ptr<env::Env>> envs;
    envs.push_back(env::make_env("crafter_grid", a));
    envs.push_back(env::make_env("crafter_grid", b));
    training::TeacherSlot* slot = nullptr;
    slots.push_back(training::make_teacher_env(std::move(envs), &teacher, &slot));
  }
  env::VecEnv vec(std::move(slots), 5);
  std::vector<float> actions(16);
  Rng rng(3);
  long long finished = 0;
  const long long before = g_allocations.load();
  for (int t = 0; t < 3000; ++t) {
    for (auto& x : actions) x = static_cast<float>(rng.below(vec.action_space().n()));
    vec.step(actions);
    finished += static_cast<long long>(vec.finished().size());
  }
  EXPECT_EQ(g_allocations.load() - before, 0) << "allocations in 3000 teacher batch steps";
  EXPECT_GT(finished, 20);
  EXPECT_GT(teacher.stats(0).draws, 1);
  EXPECT_GT(teacher.stats(1).draws, 1);
  EXPECT_LE(teacher.stats(0).steps, 3000);
}

}  // namespace
}  // namespace lfgen::rl
