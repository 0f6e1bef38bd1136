// curriculum.requires relations between parameters (docs/lf_dynamics.md, Curriculum relations):
// the task space of the dungeon test spec (escape: key.count >= door.count) leaves out every
// escape task with fewer keys than doors, and keeps the others.
#include <gtest/gtest.h>

#include "base/files.h"
#include "curriculum/task_space.h"

namespace lfgen::curriculum {
namespace {

TEST(TaskSpaceRelations, TasksThatBreakARelationLeaveTheSpace) {
  const std::string path =
      std::string(LFGEN_SOURCE_DIR) + "/src/domains/declared/testdata/dungeon.yaml";
  const oomdp::Spec spec = oomdp::load_spec(path);
  const TaskSpace space = TaskSpace::for_spec(spec, lf_gen(spec));
  const oomdp::Task locked = space.lf_target().with_value("keys", "count", 0);  // 1 door
  EXPECT_NE(space.why_invalid(locked, {}).find("lacks its minimum requirements"), std::string::npos)
      << space.why_invalid(locked, {});
  EXPECT_TRUE(space.valid(locked.with_value("doors", "count", 0), {}));
  EXPECT_TRUE(space.valid(locked.with_goal("collect").with_value("keys", "count", 1), {}));
  Rng rng(3);
  int escapes_with_a_door = 0;
  for (int i = 0; i < 600; ++i) {
    const auto t = space.sample(rng, {});
    ASSERT_TRUE(t);
    if (t->goal() != "escape") continue;
    EXPECT_GE(t->class_total("key", "count"), t->class_total("door", "count")) << t->describe();
    escapes_with_a_door += t->class_total("door", "count") > 0;
  }
  EXPECT_GT(escapes_with_a_door, 20);
}

}  // namespace
}  // namespace lfgen::curriculum
