#include "env/registry.h"

#include <gtest/gtest.h>

#include "base/error.h"
#include "env/space.h"

#include <nlohmann/json.hpp>

namespace lfgen::env {
namespace {

TEST(Registry, HoldsTheBuiltInEnvs) {
  const auto names = Registry::global().names();
  for (const char* n : {"crafter_grid", "crafter_turtlebot", "pick_place_grid", "panda_pick_place",
                        "template_line", "template_track", "declared_grid"}) {
    EXPECT_TRUE(Registry::global().contains(n)) << n;
  }
  EXPECT_EQ(names.size(), 7u);
}

TEST(Registry, UnknownNamesAndDuplicatesAreErrors) {
  try {
    Registry::global().get("crafter_gird");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("crafter_grid"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_env("nope", oomdp::Task()), Error);
  Registry r;
  EnvInfo info = Registry::global().get("template_line");
  r.add(info);
  EXPECT_THROW(r.add(info), Error);
}

TEST(Registry, OptionsAreCheckedAndDefaulted) {
  const EnvInfo& info = Registry::global().get("crafter_grid");
  EnvOptions o;
  auto resolved = resolve_options(info, o);
  EXPECT_EQ(resolved.at("max_steps"), 100);
  EXPECT_EQ(resolved.count("source_task"), 0u);  // the role is EnvOptions::role, not an option
  EXPECT_EQ(resolved.size(), info.options.size());
  o.values["max_steps"] = 7;
  EXPECT_EQ(resolve_options(info, o).at("max_steps"), 7);
  o.values["maxsteps"] = 7;
  try {
    resolve_options(info, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("max_steps"), std::string::npos) << e.what();
  }
}

TEST(Registry, TheRoleIsRecordedWhereItShapesRewards) {
  // Run directories hold the role as options.source_task for the envs whose rewards it shapes
  // (the form of lfgen 0.1's config.json), and not at all for the others.
  const EnvInfo& grid = Registry::global().get("crafter_grid");
  const EnvInfo& line = Registry::global().get("template_line");
  EnvOptions o;
  o.values["max_steps"] = 7;
  o.role = TaskRole::kSource;
  EXPECT_EQ(options_json(grid, o), (Json{{"max_steps", 7.0}, {"source_task", 1.0}}));
  EXPECT_EQ(options_json(line, o), (Json{{"max_steps", 7.0}}));
  o.role = TaskRole::kTarget;
  EXPECT_EQ(options_json(grid, o), (Json{{"max_steps", 7.0}, {"source_task", 0.0}}));
  o.values.clear();
  EXPECT_EQ(options_json(line, o), Json::object());
}

TEST(Registry, ACurriculumsLastTaskIsItsTarget) {
  const std::vector<oomdp::Task> tasks(3);
  EnvOptions o;
  o.values["max_steps"] = 9;
  const auto rs = curriculum_requests("template_line", tasks, o);
  ASSERT_EQ(rs.size(), 3u);
  EXPECT_EQ(rs[0].options.role, TaskRole::kSource);
  EXPECT_EQ(rs[1].options.role, TaskRole::kSource);
  EXPECT_EQ(rs[2].options.role, TaskRole::kTarget);
  EXPECT_EQ(rs[2].options.values.at("max_steps"), 9);
  EXPECT_EQ(rs[0].env, "template_line");
  EXPECT_EQ(curriculum_requests("template_line", {oomdp::Task()}, {})[0].options.role,
            TaskRole::kTarget);
}

TEST(Registry, ARequestBuildsItsEnvAndRecordsItself) {
  EnvRequest r{"template_line", oomdp::Task(), {}};
  EXPECT_THROW(r.make(), Error);  // an empty task is not a template_line task
  EXPECT_EQ(r.to_json().at("env"), "template_line");
  EXPECT_TRUE(r.to_json().at("layout").is_null());
}

TEST(Space, DiscreteAndBox) {
  const Space d = Space::discrete(5);
  EXPECT_EQ(d.flat_size(), 1);
  const float in[1] = {4}, out[1] = {5}, frac[1] = {1.5}, neg[1] = {-1};
  EXPECT_TRUE(d.contains(in));
  EXPECT_FALSE(d.contains(out));
  EXPECT_FALSE(d.contains(frac));
  EXPECT_FALSE(d.contains(neg));
  EXPECT_EQ(d.describe(), "Discrete(5)");
  const Space b = Space::box({2, 3}, 0.0F, 1.0F);
  EXPECT_EQ(b.flat_size(), 6);
  std::vector<float> x(6, 0.5F);
  EXPECT_TRUE(b.contains(x));
  x[5] = 1.5F;
  EXPECT_FALSE(b.contains(x));
  x[5] = NAN;
  EXPECT_FALSE(b.contains(x));
  EXPECT_FALSE(b.contains(std::vector<float>(5, 0.5F)));
  EXPECT_EQ(b.describe(), "Box(shape [2, 3], low 0, high 1)");
  EXPECT_FALSE(b == d);
  EXPECT_TRUE(b == Space::box({2, 3}, 0.0F, 1.0F));
  Json j = b;
  EXPECT_EQ(j["kind"], "box");
  EXPECT_EQ(j["shape"], Json::array({2, 3}));
  j = d;
  EXPECT_EQ(j["n"], 5);
}

}  // namespace
}  // namespace lfgen::env
