#include "curriculum/schema_transfer.h"

#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "curriculum/baselines.h"
#include "curriculum/curriculum.h"

namespace lfgen::curriculum {
namespace {

oomdp::Spec crafter() {
  return oomdp::load_spec(std::string(LFGEN_SOURCE_DIR) + "/src/domains/crafter/crafter.yaml");
}

Curriculum handcrafted(const oomdp::Spec& spec) {
  const TaskSpace space(spec, lf_gen(spec));
  return handcrafted_curriculum(
      space, std::string(LFGEN_SOURCE_DIR) + "/src/domains/crafter/handcrafted.json");
}

TEST(SchemaTransferTest, ExactTransferAppliesTheMapping) {
  const auto spec = crafter();
  const auto lf = lf_gen(spec);
  const Curriculum hf = transfer(handcrafted(spec), spec, lf);
  EXPECT_EQ(hf.fidelity, "hf");
  ASSERT_EQ(hf.tasks.size(), 4U);
  EXPECT_EQ(hf.tasks[0].value("arena", "width"), 1.5);  // 6 cells * 0.25 m
  EXPECT_EQ(hf.tasks[1].value("arena", "width"), 2.0);
  EXPECT_EQ(hf.tasks[2].value("arena", "width"), 2.75);
  EXPECT_EQ(hf.tasks[2].value("trees", "count"), 3);
  EXPECT_EQ(hf.tasks[0].goal(), "navigate");
  EXPECT_EQ(hf.tasks.back(), spec.target);
  for (const auto& t : hf.tasks) EXPECT_NO_THROW(t.validate(spec.domain));
}

// The pick-and-place curriculum README trains in HF: the LF file maps exactly (0.05 m a cell)
// onto a push task (targets no higher than 5 cm) and then the HF target. Its first task is in
// the task space, which the search and the experiment's handcrafted condition use.
TEST(SchemaTransferTest, PickPlaceHandcraftedMapsToAPushTaskThenTheTarget) {
  const auto spec =
      oomdp::load_spec(std::string(LFGEN_SOURCE_DIR) + "/src/domains/pick_place/pick_place.yaml");
  const auto lf = lf_gen(spec);
  const std::string file =
      std::string(LFGEN_SOURCE_DIR) + "/src/domains/pick_place/handcrafted.json";
  const Curriculum hf = transfer(load_curriculum(file), spec, lf);
  ASSERT_EQ(hf.tasks.size(), 2U);
  EXPECT_EQ(hf.tasks[0].goal(), "pick_and_place");
  EXPECT_DOUBLE_EQ(hf.tasks[0].value("workspace", "length"), 0.2);
  EXPECT_DOUBLE_EQ(hf.tasks[0].value("workspace", "width"), 0.2);
  EXPECT_DOUBLE_EQ(hf.tasks[0].value("workspace", "height"), 0.05);
  EXPECT_EQ(hf.tasks[0].value("cubes", "count"), 1);
  EXPECT_EQ(hf.tasks.back(), spec.target);
  for (const auto& t : hf.tasks) EXPECT_NO_THROW(t.validate(spec.domain));
  // A floor task is inside the search space (issue 20): the experiment's handcrafted condition
  // and the LF search take it; `pick` keeps its two cells of height.
  const TaskSpace space(spec, lf);
  const Curriculum lf_c = handcrafted_curriculum(space, file);
  ASSERT_EQ(lf_c.tasks.size(), 2U);
  EXPECT_DOUBLE_EQ(lf_c.tasks[0].value("workspace", "height"), 1);
  const oomdp::Task floor_pick = lf_c.tasks[0].with_goal("pick");
  const std::string why = space.why_invalid(floor_pick, {});
  EXPECT_FALSE(why.empty()) << "a one-cell-high pick was accepted";
  EXPECT_NE(why.find("'pick' lacks its minimum requirements"), std::string::npos) << why;
  EXPECT_EQ(space.why_invalid(lf_c.tasks[0], {}), "");
}

// A spec whose ranges are wide enough that clipping hardly matters: sigma = range / 6.
const char* kWide = R"(domain: wide
goals: [g, h]
classes:
  box: {size: {range: [0.0, 60.0]}, n: {range: [0, 600], integer: true}}
target:
  goal: g
  objects: {thing: {class: box, size: 30.0, n: 300}}
lf_gen: {max_cardinality: 10, discretization: {box.size: 1.0, box.n: 10}}
curriculum:
  requires: {h: {box.n: 250}}
)";

TEST(SchemaTransferTest, NoiseHasTheStatedMeanAndStandardDeviation) {
  const auto spec = oomdp::parse_spec(kWide);
  const oomdp::Task exact = spec.target;
  for (double scale : {1.0, 0.5}) {
    Rng rng(42);
    const int n = 20000;
    double s1 = 0, s2 = 0, n1 = 0, n2 = 0;
    for (int i = 0; i < n; ++i) {
      const oomdp::Task t = noisy_task(exact, spec, scale, rng);
      EXPECT_EQ(t.goal(), "g");
      const double ds = t.value("thing", "size") - 30.0;
      const double dn = t.value("thing", "n") - 300.0;
      EXPECT_EQ(t.value("thing", "n"), std::round(t.value("thing", "n")));
      s1 += ds, s2 += ds * ds, n1 += dn, n2 += dn * dn;
    }
    const double sigma_size = scale * 60.0 / 6.0, sigma_n = scale * 600.0 / 6.0;
    EXPECT_NEAR(s1 / n, 0.0, 0.05 * sigma_size);
    EXPECT_NEAR(std::sqrt(s2 / n), sigma_size, 0.03 * sigma_size) << scale;
    EXPECT_NEAR(n1 / n, 0.0, 0.05 * sigma_n);
    EXPECT_NEAR(std::sqrt(n2 / n), sigma_n, 0.03 * sigma_n) << scale;
  }
}

TEST(SchemaTransferTest, NoisyTasksAreClippedAndRedrawnUntilValid) {
  const auto spec = oomdp::parse_spec(kWide);
  const oomdp::Task exact = spec.target.with_goal("h");
  Rng rng(1);
  for (int i = 0; i < 2000; ++i) {
    const oomdp::Task t = noisy_task(exact, spec, 3.0, rng);  // wide noise: much clipping
    EXPECT_NO_THROW(t.validate(spec.domain));
    EXPECT_GE(t.value("thing", "n"), 250);  // h's requirement
  }
}

TEST(SchemaTransferTest, NoisyCrafterCurriculumIsValidAndSeeded) {
  const auto spec = crafter();
  const auto lf = lf_gen(spec);
  const Curriculum lf_c = handcrafted(spec);
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const Curriculum hf = transfer(lf_c, spec, lf, {true, 1.0, seed});
    ASSERT_EQ(hf.tasks.size(), 4U);
    for (std::size_t i = 0; i < hf.tasks.size(); ++i) {
      EXPECT_NO_THROW(hf.tasks[i].validate(spec.domain));
      EXPECT_TRUE(spec.curriculum.meets_requirements(hf.tasks[i]));
      EXPECT_EQ(hf.tasks[i].goal(), lf_c.tasks[i].goal());
    }
    EXPECT_EQ(hf.tasks.back(), spec.target);
  }
  const Curriculum a = transfer(lf_c, spec, lf, {true, 1.0, 5});
  EXPECT_EQ(a, transfer(lf_c, spec, lf, {true, 1.0, 5}));
  EXPECT_NE(a, transfer(lf_c, spec, lf, {true, 1.0, 6}));
  EXPECT_NE(a, transfer(lf_c, spec, lf));
}

TEST(SchemaTransferTest, ImpossibleRequirementsFailClearly) {
  const auto spec = oomdp::parse_spec(kWide);
  Rng rng(0);
  // An exact task that meets nothing within a tiny noise: n = 0 with goal h needs n >= 250.
  const oomdp::Task t = spec.target.with_goal("h").with_value("thing", "n", 0);
  EXPECT_THROW(noisy_task(t, spec, 0.01, rng, {}, 100), Error);
}

TEST(CurriculumTest, JsonRoundTripAndFileErrors) {
  const auto spec = crafter();
  const Curriculum c = handcrafted(spec);
  EXPECT_EQ(curriculum_from_json(Json::parse(curriculum_json(c).dump())), c);
  EXPECT_THROW(load_curriculum("/no/such/curriculum.json"), Error);
  EXPECT_THROW(curriculum_from_json(Json::parse(R"({"tasks": []})")), Error);
}

}  // namespace
}  // namespace lfgen::curriculum
