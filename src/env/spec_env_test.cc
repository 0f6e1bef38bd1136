#include "env/spec_env.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "base/error.h"
#include "lfgen/lf_gen.h"

namespace lfgen::env {
namespace {

oomdp::Spec crafter() {
  return oomdp::load_spec(std::string(LFGEN_SOURCE_DIR) + "/src/domains/crafter/crafter.yaml");
}

TEST(SpecEnv, DefaultsToTheFidelitysTargetWithTheTargetRewards) {
  const auto spec = crafter();
  const SpecEnv lf = make_spec_env(spec, {oomdp::Fidelity::kLow, std::nullopt, "task", {}});
  EXPECT_EQ(lf.env_name, "crafter_grid");
  EXPECT_EQ(lf.task, lf_gen(spec).lf_target);
  EXPECT_FALSE(lf.source_task);
  EXPECT_EQ(lf.options.role, TaskRole::kTarget);
  const SpecEnv hf = make_spec_env(spec, {oomdp::Fidelity::kHigh, std::nullopt, "task", {}});
  EXPECT_EQ(hf.env_name, "crafter_turtlebot");
  EXPECT_EQ(hf.task, spec.target);
}

TEST(SpecEnv, AnotherTaskIsASourceTaskAndOverridesWin) {
  const auto spec = crafter();
  SpecEnvRequest r;
  r.task = oomdp::Task("navigate", {{"arena", "wall", {{"width", 6.0}, {"height", 6.0}}}});
  r.overrides.values["max_steps"] = 7;
  const SpecEnv e = make_spec_env(spec, r);
  EXPECT_TRUE(e.source_task);
  EXPECT_EQ(e.options.role, TaskRole::kSource);
  EXPECT_EQ(e.env->max_episode_steps(), 7);
  r.role = TaskRole::kTarget;  // a role the caller gives is kept
  EXPECT_EQ(make_spec_env(spec, r).options.role, TaskRole::kTarget);
  EXPECT_FALSE(make_spec_env(spec, r).source_task);
}

TEST(SpecEnv, RefusesATaskOutsideTheDomainAndUnknownOptionsNamingThem) {
  const auto spec = crafter();
  SpecEnvRequest r;
  r.task = oomdp::Task("navigate", {{"arena", "wall", {{"width", 40.0}, {"height", 6.0}}}});
  r.task_name = "my_task.json";
  try {
    make_spec_env(spec, r);
    FAIL() << "a width of 40 cells was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("my_task.json"), std::string::npos) << e.what();
  }
  SpecEnvRequest o;
  o.overrides.values["max_stepz"] = 3;
  try {
    make_spec_env(spec, o);
    FAIL() << "an unknown option was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("max_stepz"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("max_steps"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lfgen::env
