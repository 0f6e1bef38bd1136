// TaskSpace on huge ranges: drawing a task costs the same whatever a range's size (a draw is
// an index, never a list of values), and a space where valid tasks are rare ends in nullopt
// after max_tries draws instead of looping.
#include <chrono>

#include <gtest/gtest.h>

#include "base/files.h"
#include "curriculum/task_space.h"

namespace lfgen::curriculum {
namespace {

std::string crafter_text() {
  return read_file(std::string(LFGEN_SOURCE_DIR) + "/src/domains/crafter/crafter.yaml");
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(TaskSpaceLimitsTest, ABillionCellsAreDrawnWithoutEnumerating) {
  // The arena's width spans a billion LF cells (0.25 m each); nothing constrains it.
  std::string text =
      replaced(crafter_text(), "width: {range: [1.0, 3.0]", "width: {range: [1.0, 250000000.0]");
  text = replaced(text, "non_decreasing: [wall.width, wall.height]", "non_decreasing: []");
  const oomdp::Spec spec = oomdp::parse_spec(text, "big.yaml");
  const TaskSpace space(spec, lf_gen(spec));
  EXPECT_EQ(space.lf().lf_domain.get_parameter("wall", "width").range.cardinality(), 1e9 - 3);
  Rng rng(5);
  double widest = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 2000; ++i) {
    const auto t = space.sample(rng, {});
    ASSERT_TRUE(t.has_value());
    widest = std::max(widest, t->value("arena", "width"));
  }
  EXPECT_GT(widest, 9e8);  // the draws reach the far end of the range
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
}

TEST(TaskSpaceLimitsTest, ASpaceWithoutValidTasksEndsInNullopt) {
  // Every width above the target's is refused (non_decreasing caps it at the target's 12
  // cells), so in a billion cells valid tasks are rare: bounded tries, then nullopt.
  const std::string text =
      replaced(crafter_text(), "width: {range: [1.0, 3.0]", "width: {range: [1.0, 250000000.0]");
  const oomdp::Spec spec = oomdp::parse_spec(text, "big.yaml");
  const TaskSpace space(spec, lf_gen(spec));
  Rng rng(5);
  EXPECT_FALSE(space.sample(rng, {}, 2000).has_value());
}

}  // namespace
}  // namespace lfgen::curriculum
