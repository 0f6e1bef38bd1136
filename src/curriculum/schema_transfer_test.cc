#include "curriculum/schema_transfer.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/test_util_test.h"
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

// The pick-and-place curriculum that docs/results.md trains in HF: the LF file maps exactly
// (0.05 m a cell) onto a push task (targets no higher than 5 cm) and then the HF target. Its
// first task is in the task space, which the search and the experiment's handcrafted condition
// use.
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

std::string transfer_refusal(const Curriculum& c, const oomdp::Spec& spec) {
  return testing::message([&] { transfer(c, spec, lf_gen(spec)); });
}

// transfer maps an LF curriculum ending on the LF target: one that says it is HF, or whose last
// task is not valid in LF or is another task, is refused (the last task used to become the HF
// target whatever it was).
TEST(SchemaTransferTest, ACurriculumThatIsHfOrDoesNotEndOnTheTargetIsRefused) {
  const auto spec = crafter();
  const auto lf = lf_gen(spec);
  Curriculum c = handcrafted(spec);
  ASSERT_EQ(transfer_refusal(c, spec), "(no error)");
  c.fidelity = "";  // says none: taken as LF
  EXPECT_EQ(transfer_refusal(c, spec), "(no error)");
  c.fidelity = "hf";
  EXPECT_EQ(transfer_refusal(c, spec),
            "the curriculum cannot be transferred: it is an HF curriculum (\"fidelity\": \"hf\"), "
            "not an LF one; transfer maps an LF curriculum (lfgen optimize's curriculum.json) to "
            "HF");
  c = handcrafted(spec);
  c.tasks.back() = lf.lf_target.with_value("arena", "width", 99);  // outside 4..12 cells
  std::string m = transfer_refusal(c, spec);
  EXPECT_NE(m.find("LF curriculum task 4 (the last): arena.width = 99 is outside its range"),
            std::string::npos)
      << m;
  c.tasks.back() = lf.lf_target.with_value("arena", "width", 11);  // valid, not the target
  m = transfer_refusal(c, spec);
  EXPECT_NE(m.find("LF curriculum task 4 (the last) is craft arena(width=11,height=12)"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("not the LF target task craft arena(width=12,height=12)"), std::string::npos)
      << m;
  c.tasks.pop_back();  // ends on a source task
  m = transfer_refusal(c, spec);
  EXPECT_NE(m.find("LF curriculum task 3 (the last) is craft arena(width=11,"), std::string::npos)
      << m;
}

// A curriculum file is read as every user's JSON (duplicate keys, bytes after the document), and
// its fidelity, when it says one, is "lf" or "hf".
TEST(CurriculumTest, AFidelityOtherThanLfOrHfAndRepeatedKeysAreRefused) {
  auto refusal = [](const std::string& text) {
    return testing::message([&] { parse_curriculum(text, "c.json"); });
  };
  const std::string task = Json(crafter().target).dump();
  EXPECT_EQ(refusal(R"({"fidelity": "hf", "tasks": [)" + task + "]}"), "(no error)");
  EXPECT_EQ(refusal(R"({"tasks": [)" + task + "]}"), "(no error)");
  EXPECT_EQ(refusal(R"({"fidelity": "mf", "tasks": [)" + task + "]}"),
            "curriculum file 'c.json': a curriculum's \"fidelity\" is \"mf\"; valid: \"lf\", "
            "\"hf\" (the fidelity its tasks are in), or leave it out");
  EXPECT_NE(refusal(R"({"fidelity": 1, "tasks": [)" + task + "]}").find("\"fidelity\" is 1;"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"fidelity": "lf", "fidelity": "hf", "tasks": [)" + task + "]}")
                .find("has the key 'fidelity' twice in one object"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"tasks": [)" + task + "]}\n{}").find("not valid JSON"), std::string::npos);
  EXPECT_NE(refusal(R"({"tasks": [{"fidelity": "lf", )" + task.substr(1) + "]}")
                .find("tasks[0]: a task has the key 'fidelity'"),
            std::string::npos);
  EXPECT_EQ(fidelity_problem({"lf", {}}, oomdp::Fidelity::kHigh),
            "it is an LF curriculum (\"fidelity\": \"lf\"), not an HF one");
  EXPECT_EQ(fidelity_problem({"", {}}, oomdp::Fidelity::kHigh), "");
}

// The handcrafted baseline is an LF curriculum: a file that says "hf" is refused, not relabelled.
TEST(CurriculumTest, AHandcraftedFileThatSaysHfIsRefused) {
  const auto spec = crafter();
  const TaskSpace space(spec, lf_gen(spec));
  const std::string path = ::testing::TempDir() + "/hf_handcrafted.json";
  Json j = curriculum_json(handcrafted(spec));
  j["fidelity"] = "hf";
  std::ofstream(path) << j.dump();
  const std::string m = testing::message([&] { handcrafted_curriculum(space, path); });
  EXPECT_NE(m.find("it is an HF curriculum"), std::string::npos) << m;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace lfgen::curriculum
