#include "curriculum/task_space.h"

#include <set>

#include <gtest/gtest.h>

#include "curriculum/baselines.h"
#include "env/registry.h"

namespace lfgen::curriculum {
namespace {

oomdp::Spec crafter() {
  return oomdp::load_spec(std::string(LFGEN_SOURCE_DIR) + "/src/domains/crafter/crafter.yaml");
}

TEST(TaskSpaceTest, EveryDrawHonoursEveryConstraint) {
  auto spec = crafter();
  spec.curriculum.unique_goals = true;
  const TaskSpace space(spec, lf_gen(spec));
  Rng rng(7);
  std::set<std::string> goals_seen;
  std::set<double> widths_seen;
  for (int i = 0; i < 2000; ++i) {
    std::vector<oomdp::Task> prefix;
    for (int d = 0; d < 3; ++d) {
      auto t = space.sample(rng, prefix);
      if (!t) break;  // unique goals: at most 3 source tasks
      t->validate(space.lf().lf_domain);
      const double trees = t->class_total("tree", "count");
      const double rocks = t->class_total("rock", "count");
      const double tables = t->class_total("crafting_table", "count");
      if (t->goal() == "craft") {
        EXPECT_GE(trees, 2);
        EXPECT_GE(rocks, 1);
        EXPECT_GE(tables, 1);
      } else if (t->goal() == "break") {
        EXPECT_GE(trees + rocks, 1);
      } else {
        EXPECT_GE(trees + rocks + tables, 1);
      }
      const double w = t->value("arena", "width");
      const double h = t->value("arena", "height");
      EXPECT_LE(w, 12);
      EXPECT_LE(h, 12);
      if (!prefix.empty()) {
        EXPECT_GE(w, prefix.back().value("arena", "width"));
        EXPECT_GE(h, prefix.back().value("arena", "height"));
      }
      for (const auto& p : prefix) EXPECT_NE(p.goal(), t->goal());
      goals_seen.insert(t->goal());
      widths_seen.insert(w);
      prefix.push_back(*t);
    }
  }
  EXPECT_EQ(goals_seen.size(), 3U);
  EXPECT_EQ(widths_seen.size(), 9U);  // 4..12 all drawn
}

TEST(TaskSpaceTest, BuildablePredicateIsHonoured) {
  const auto spec = crafter();
  const TaskSpace space(spec, lf_gen(spec),
                        [](const oomdp::Task& t) { return t.value("arena", "width") >= 10; });
  Rng rng(1);
  for (int i = 0; i < 200; ++i) EXPECT_GE(space.sample(rng, {})->value("arena", "width"), 10);
}

TEST(TaskSpaceTest, ForSpecLeavesOutTasksWhoseGoalHoldsAtReset) {
  // A break task with 1 tree, no rock and 1 wood to start with is met before any action.
  const auto spec = crafter();
  const auto lf = lf_gen(spec);
  const auto trivial = lf.lf_target.with_goal("break")
                           .with_value("trees", "count", 1)
                           .with_value("rocks", "count", 0)
                           .with_value("robot", "wood", 1);
  EXPECT_TRUE(env::goal_holds_at_reset("crafter_grid", trivial));
  EXPECT_TRUE(env::goal_holds_at_reset("crafter_turtlebot", lf.to_hf(trivial)));
  EXPECT_FALSE(env::goal_holds_at_reset("crafter_grid", trivial.with_value("robot", "wood", 0)));
  EXPECT_FALSE(env::goal_holds_at_reset("crafter_grid", lf.lf_target));
  const auto space = TaskSpace::for_spec(spec, lf);
  EXPECT_FALSE(space.valid(trivial, {}));
  EXPECT_TRUE(space.valid(trivial.with_value("robot", "wood", 0), {}));
  Rng rng(5);
  int breaks = 0;
  for (int i = 0; i < 2000; ++i) {
    const auto t = space.sample(rng, {});
    ASSERT_TRUE(t.has_value());
    EXPECT_FALSE(env::goal_holds_at_reset("crafter_grid", *t)) << t->describe();
    breaks += t->goal() == "break";
  }
  EXPECT_GT(breaks, 100);  // break tasks are still drawn, only not the trivial ones
}

TEST(TaskSpaceTest, SamplingIsDeterministicInTheSeed) {
  const auto spec = crafter();
  const TaskSpace space(spec, lf_gen(spec));
  Rng a(3), b(3), c(4);
  bool differs = false;
  for (int i = 0; i < 20; ++i) {
    const auto ta = space.sample(a, {});
    EXPECT_EQ(ta, space.sample(b, {}));
    differs |= !(ta == space.sample(c, {}));
  }
  EXPECT_TRUE(differs);
}

TEST(BaselinesTest, NoneRandomAndHandcraftedHaveTheSameForm) {
  const auto spec = crafter();
  const TaskSpace space(spec, lf_gen(spec));
  EXPECT_EQ(none_curriculum(space).tasks, std::vector<oomdp::Task>{space.lf_target()});
  const auto r = random_curriculum(space, 3, 5);
  ASSERT_EQ(r.tasks.size(), 4U);
  EXPECT_EQ(r.tasks.back(), space.lf_target());
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(space.valid(r.tasks[i], std::span(r.tasks).subspan(0, i))) << i;
  }
  const auto h = handcrafted_curriculum(
      space, std::string(LFGEN_SOURCE_DIR) + "/src/domains/crafter/handcrafted.json");
  ASSERT_EQ(h.tasks.size(), 4U);
  EXPECT_EQ(h.tasks[0].goal(), "navigate");
  EXPECT_EQ(h.tasks[0].value("arena", "width"), 6);
  EXPECT_EQ(h.tasks[2].value("trees", "count"), 3);
}

}  // namespace
}  // namespace lfgen::curriculum
