// Counters stay within their declared bounds (issue 39, finding 1): every effect leaves a
// counter in [0, max], so the observation stays inside observation_space() over random
// rollouts of random tasks (treasure.yaml, with a counter of max 2 that actions push past both
// ends).
#include <gtest/gtest.h>

#include "base/files.h"
#include "base/random.h"
#include "domains/declared/lf_task_test.h"
#include "env/registry.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"

namespace lfgen::domains::declared {
namespace {

// treasure.yaml with a counter hp (init 1, max 2), observed, which `heal` raises by 1 and
// `hurt` lowers by 3.
oomdp::Spec treasure_with_hp() {
  std::string text =
      read_file(std::string(LFGEN_SOURCE_DIR) + "/src/domains/treasure/treasure.yaml");
  const auto put = [&text](const std::string& after, const std::string& what) {
    const auto at = text.find(after);
    EXPECT_NE(at, std::string::npos) << after;
    text.insert(at + after.size(), what);
  };
  put("      chests_opened: {max: 16}", "\n      hp: {init: 1, max: 2}");
  put("        do: [remove faced, keys -= 1, chests_opened += 1]",
      "\n    heal:\n      - do: [hp += 1]\n    hurt:\n      - do: [hp -= 3]");
  put("{counters: [keys, chests_opened", ", hp");
  return oomdp::parse_spec(text, "treasure_hp.yaml");
}

TEST(DeclaredCounters, AreHeldWithinZeroAndTheirMax) {
  const oomdp::Spec spec = treasure_with_hp();
  const LfGenResult gen = lf_gen(spec);
  const env::EnvOptions o = env::spec_env_options(spec, oomdp::Fidelity::kLow);
  const auto env = env::make_env("declared_grid", gen.lf_target, o);
  const int n = static_cast<int>(env->observation_space().flat_size());
  std::vector<float> obs(n);
  env->reset(1, obs);
  const int hp = n - 1;  // the counters block is the observation's last
  EXPECT_EQ(obs[hp], 1.0F);
  // Actions: forward, left, right, pick_up, open, heal (5), hurt (6).
  const float heal[1] = {5.0F}, hurt[1] = {6.0F};
  for (const float want : {2.0F, 2.0F, 2.0F}) {
    env->step(heal, obs);
    EXPECT_EQ(obs[hp], want) << "1 + 1 + 1 + 1 is held at max 2";
    EXPECT_EQ(env->state_json()["counters"]["hp"], want);
  }
  env->step(hurt, obs);
  EXPECT_EQ(obs[hp], 0.0F) << "2 - 3 is held at 0";
  env->step(heal, obs);
  EXPECT_EQ(obs[hp], 1.0F);
}

TEST(DeclaredCounters, RandomRolloutsStayInsideTheObservationSpace) {
  const oomdp::Spec spec = treasure_with_hp();
  const LfGenResult gen = lf_gen(spec);
  const env::EnvOptions o = env::spec_env_options(spec, oomdp::Fidelity::kLow);
  Rng rng(39);
  long long steps = 0;
  int episodes = 0;
  while (episodes < 200) {
    const oomdp::Task task = testing::random_task(gen.lf_domain, gen.lf_target, rng);
    if (!env::can_build("declared_grid", task, o)) continue;
    const auto env = env::make_env("declared_grid", task, o);
    std::vector<float> obs(env->observation_space().flat_size());
    env->reset(rng.next(), obs);
    ASSERT_TRUE(env->observation_space().contains(obs)) << "reset, task " << task.describe();
    for (;;) {
      const float a[1] = {static_cast<float>(rng.below(env->action_space().n()))};
      const env::StepResult r = env->step(a, obs);
      ++steps;
      ASSERT_TRUE(env->observation_space().contains(obs))
          << "step " << env->episode_steps() << ", task " << task.describe();
      const Json c = env->state_json()["counters"];
      for (const auto& [name, v] : c.items()) {
        const double max =
            name == "hp" ? 2 : (name == "keys" ? 4 : (name == "chests_opened" ? 16 : 64));
        EXPECT_GE(v.get<double>(), 0.0) << name;
        EXPECT_LE(v.get<double>(), max) << name;
      }
      if (r.done()) break;
    }
    ++episodes;
  }
  EXPECT_GT(steps, 2000);
}

}  // namespace
}  // namespace lfgen::domains::declared
