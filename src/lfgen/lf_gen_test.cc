#include "lfgen/lf_gen.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/test_util_test.h"
#include "oomdp/spec.h"

namespace lfgen {
namespace {

using oomdp::Range;

std::string source_path(const std::string& rel) {
  return std::string(LFGEN_SOURCE_DIR) + "/" + rel;
}

oomdp::Spec crafter() {
  return oomdp::load_spec(source_path("src/domains/crafter/crafter.yaml"));
}
oomdp::Spec pick_place() {
  return oomdp::load_spec(source_path("src/domains/pick_place/pick_place.yaml"));
}

TEST(LfGenTest, CrafterGivesFourToTwelveCellsAndA12x12Target) {
  const auto r = lf_gen(crafter());
  EXPECT_EQ(r.lf_domain.get_parameter("wall", "width").range, Range::integer(4, 12));
  EXPECT_EQ(r.lf_domain.get_parameter("wall", "height").range, Range::integer(4, 12));
  EXPECT_EQ(r.lf_domain.get_parameter("wall", "width").unit, "cells");
  // Small discrete ranges are kept as they are.
  EXPECT_EQ(r.lf_domain.get_parameter("tree", "count").range, Range::discrete({0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(r.lf_domain.get_parameter("agent", "wood").range, Range::discrete({0, 1, 2}));
  EXPECT_EQ(r.lf_target.goal(), "craft");
  EXPECT_EQ(r.lf_target.value("arena", "width"), 12.0);
  EXPECT_EQ(r.lf_target.value("arena", "height"), 12.0);
  EXPECT_EQ(r.lf_target.value("trees", "count"), 4.0);
  EXPECT_EQ(r.lf_target.value("rocks", "count"), 2.0);
  EXPECT_EQ(r.lf_target.value("table", "count"), 1.0);
  EXPECT_EQ(r.mapping.get("arena", "width"), (Affine{0.25, 0.0}));
  EXPECT_EQ(r.mapping.get("trees", "count"), (Affine{1.0, 0.0}));
  EXPECT_EQ(r.mapping.get("robot", "wood"), (Affine{1.0, 0.0}));
  EXPECT_NO_THROW(r.lf_target.validate(r.lf_domain));
}

TEST(LfGenTest, PickPlaceGivesOneToEightCellsAndA6x6x4Target) {
  const auto r = lf_gen(pick_place());
  for (const char* p : {"length", "width", "height"}) {
    EXPECT_EQ(r.lf_domain.get_parameter("wall", p).range, Range::integer(1, 8)) << p;
    EXPECT_EQ(r.mapping.get("workspace", p), (Affine{0.05, 0.0})) << p;
  }
  EXPECT_EQ(r.lf_target.value("workspace", "length"), 6.0);
  EXPECT_EQ(r.lf_target.value("workspace", "width"), 6.0);
  EXPECT_EQ(r.lf_target.value("workspace", "height"), 4.0);
  EXPECT_EQ(r.lf_target.value("cubes", "count"), 1.0);
  EXPECT_EQ(r.lf_target.goal(), "pick_and_place");
}

TEST(LfGenTest, MappingTakesTheLfTargetBackToTheHfTarget) {
  for (const auto& spec : {crafter(), pick_place()}) {
    const auto r = lf_gen(spec);
    EXPECT_EQ(r.to_hf(r.lf_target), spec.target) << spec.domain.name();
    EXPECT_EQ(r.to_lf(spec.target), r.lf_target) << spec.domain.name();
  }
}

// HF -> LF -> HF returns every HF value that an LF value represents, for every parameter.
TEST(LfGenTest, EveryRepresentableValueSurvivesTheRoundTrip) {
  for (const auto& spec : {crafter(), pick_place()}) {
    const auto r = lf_gen(spec);
    int checked = 0;
    for (const auto& o : r.lf_target.objects()) {
      for (const auto& [param, v] : o.values) {
        const Range& lf_range = r.lf_domain.get_parameter(o.cls, param).range;
        const Range& hf_range = spec.domain.get_parameter(o.cls, param).range;
        for (std::size_t i = 0; i < static_cast<std::size_t>(lf_range.cardinality()); ++i) {
          const oomdp::Task lf = r.lf_target.with_value(o.name, param, lf_range.at(i));
          const oomdp::Task hf = r.to_hf(lf);
          EXPECT_TRUE(hf_range.contains(hf.value(o.name, param)))
              << o.name << "." << param << " = " << hf.value(o.name, param);
          EXPECT_EQ(r.to_lf(hf), lf) << o.name << "." << param;
          EXPECT_EQ(r.to_hf(r.to_lf(hf)), hf) << o.name << "." << param;
          ++checked;
        }
      }
    }
    EXPECT_GT(checked, 10);
  }
}

TEST(LfGenTest, ToLfRoundsToTheNearestCellAndClamps) {
  const auto r = lf_gen(crafter());
  const auto hf = crafter().target;
  EXPECT_EQ(r.to_lf(hf.with_value("arena", "width", 2.6)).value("arena", "width"), 10.0);   // 10.4
  EXPECT_EQ(r.to_lf(hf.with_value("arena", "width", 2.65)).value("arena", "width"), 11.0);  // 10.6
  EXPECT_EQ(r.to_lf(hf.with_value("arena", "width", 0.1)).value("arena", "width"), 4.0);  // clamped
}

TEST(LfGenTest, RefusesMissingOrBadX) {
  const auto spec = crafter();
  oomdp::LfGenConfig cfg = spec.lf_gen;
  cfg.discretization.erase({"wall", "height"});
  EXPECT_THROW(lf_gen(spec.domain, spec.target, cfg), Error);
  cfg = spec.lf_gen;
  cfg.discretization[{"wall", "height"}] = 0.0;
  EXPECT_THROW(lf_gen(spec.domain, spec.target, cfg), Error);
  cfg = spec.lf_gen;
  cfg.max_cardinality = 0;
  EXPECT_THROW(lf_gen(spec.domain, spec.target, cfg), Error);
}

// lf_gen() itself (called with a config no spec loader read) refuses an X far beyond the range:
// one that leaves fewer than two LF cells (oomdp::discretization_problem).
TEST(LfGenTest, RefusesAnXFarBeyondTheRange) {
  const auto spec = crafter();
  oomdp::LfGenConfig cfg = spec.lf_gen;
  cfg.discretization[{"wall", "width"}] = 1.5;  // (hi - lo) / 2: cells 1..2
  EXPECT_EQ(lf_gen(spec.domain, spec.target, cfg).lf_domain.get_parameter("wall", "width").range,
            Range::integer(1, 2));
  cfg.discretization[{"wall", "width"}] = 2.5;
  EXPECT_EQ(testing::message([&] { lf_gen(spec.domain, spec.target, cfg); }),
            "wall.width: X = 2.5 is far beyond the range [1, 3]: it leaves a single LF cell (1, HF "
            "2.5), so that every HF value of the parameter would be one LF value; choose an X of "
            "at most (hi - lo) / 2 = 1");
}

TEST(LfGenTest, HugeRangesAreDiscretizedWithoutEnumeratingOrRefused) {
  const auto spec = crafter();
  // wall.width over [0, 1e9] m with X = 1: a billion LF cells, built from the bounds alone.
  oomdp::Domain d(
      spec.domain.name(), spec.domain.envs(), spec.domain.goals(),
      {{"wall",
        {{"width", Range::continuous(0, 1e9), "m"}, {"height", Range::continuous(1, 3), "m"}}},
       spec.domain.classes()[1],
       spec.domain.classes()[2],
       spec.domain.classes()[3],
       spec.domain.classes()[4]});
  oomdp::LfGenConfig cfg = spec.lf_gen;
  cfg.discretization[{"wall", "width"}] = 1.0;
  const auto r = lf_gen(d, spec.target, cfg);
  EXPECT_EQ(r.lf_domain.get_parameter("wall", "width").range, Range::integer(0, 1000000000));
  EXPECT_EQ(r.lf_target.value("arena", "width"), 3.0);
  // An X so small that the LF cells would pass 9e15, where doubles stop counting exactly.
  cfg.discretization[{"wall", "width"}] = 1e-300;
  try {
    lf_gen(d, spec.target, cfg);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("beyond 9e15 cells; choose a larger X"), std::string::npos)
        << e.what();
  }
}

TEST(LfGenTest, SmallNDiscretizesDiscreteRangesToo) {
  // With n = 3 the tree count (6 values) needs X; X = 1 keeps integers.
  auto spec = crafter();
  oomdp::LfGenConfig cfg = spec.lf_gen;
  cfg.max_cardinality = 3;
  cfg.discretization[{"tree", "count"}] = 1.0;
  cfg.discretization[{"rock", "count"}] = 1.0;
  cfg.discretization[{"agent", "wood"}] = 1.0;
  const auto r = lf_gen(spec.domain, spec.target, cfg);
  EXPECT_EQ(r.lf_domain.get_parameter("tree", "count").range, Range::integer(0, 5));
  EXPECT_EQ(r.lf_domain.get_parameter("rock", "count").range, Range::integer(0, 3));
  EXPECT_EQ(r.mapping.get("trees", "count"), (Affine{1.0, 0.0}));
  EXPECT_EQ(r.lf_domain.get_parameter("crafting_table", "count").range, Range::discrete({0, 1}));
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Golden files of `lfgen generate`'s output: any change to the document's shape or values shows
// up here. Regenerate with LFGEN_UPDATE_GOLDEN=1 (or `lfgen generate`), then read the diff.
TEST(LfGenTest, GenerateDocumentMatchesGoldenFiles) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"src/domains/crafter/crafter.yaml", "tests/golden/crafter_generate.json"},
      {"src/domains/pick_place/pick_place.yaml", "tests/golden/pick_place_generate.json"}};
  for (const auto& [spec_path, golden] : cases) {
    const auto spec = oomdp::load_spec(source_path(spec_path));
    const std::string doc = generate_document(spec, lf_gen(spec)).dump(2) + "\n";
    if (std::getenv("LFGEN_UPDATE_GOLDEN") != nullptr) std::ofstream(source_path(golden)) << doc;
    EXPECT_EQ(doc, read(source_path(golden))) << golden;
  }
}

TEST(LfGenTest, GenerateDocumentHasTheDocumentedShape) {
  const auto spec = crafter();
  const Json doc = generate_document(spec, lf_gen(spec));
  EXPECT_EQ(doc["lf"]["target"]["objects"]["arena"]["width"], 12);
  EXPECT_EQ(doc["lf"]["classes"]["wall"]["width"]["range"], Json::array({4, 12}));
  EXPECT_EQ(doc["lf"]["classes"]["wall"]["width"]["integer"], true);
  EXPECT_EQ(doc["mapping"]["arena"]["width"], Json::parse(R"({"k": 0.25, "l": 0})"));
  EXPECT_EQ(doc["mapping"]["trees"]["count"], Json::parse(R"({"k": 1, "l": 0})"));
  EXPECT_EQ(doc["hf"]["target"]["objects"]["arena"]["width"], 3);
}

}  // namespace
}  // namespace lfgen
