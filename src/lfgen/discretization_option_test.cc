#include "lfgen/discretization_option.h"

#include <gtest/gtest.h>

#include "base/error.h"
#include "lfgen/lf_gen.h"

namespace lfgen {
namespace {

const std::string kCrafter = std::string(LFGEN_SOURCE_DIR) + "/src/domains/crafter/crafter.yaml";

std::string refusal(const std::string& text, int max_values = kMaxDiscretizationCandidates) {
  try {
    parse_discretization_option(text, oomdp::load_spec(kCrafter), "--calibrate", max_values);
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(DiscretizationOptionTest, ParsesCandidatesAndAppliesThem) {
  const oomdp::Spec spec = oomdp::load_spec(kCrafter);
  const auto d = parse_discretization_option("wall.width=0.125,0.25,0.5", spec, "--calibrate");
  ASSERT_EQ(d.params.size(), 1u);
  EXPECT_EQ(d.params[0].str(), "wall.width");
  EXPECT_EQ(d.values, (std::vector<double>{0.125, 0.25, 0.5}));
  EXPECT_EQ(d.label(0), "wall.width=0.125");
  // X = 0.5 makes the LF arena 2..6 cells wide (HF 1..3 m), the height keeps the spec's 0.25.
  const LfGenResult lf = lf_gen(with_discretization(spec, d.params, 0.5));
  EXPECT_EQ(lf.lf_domain.get_parameter("wall", "width").range.hi(), 6);
  EXPECT_EQ(lf.lf_domain.get_parameter("wall", "height").range.hi(), 12);
  const auto both = parse_discretization_option("wall.width+wall.height=0.5", spec, "--x", 1);
  EXPECT_EQ(both.params_text(), "wall.width+wall.height");
  EXPECT_EQ(lf_gen(with_discretization(spec, both.params, 0.5))
                .lf_domain.get_parameter("wall", "height")
                .range.hi(),
            6);
}

TEST(DiscretizationOptionTest, RefusesBadInputNamingTheProblem) {
  EXPECT_NE(refusal("wall.width").find("no '='"), std::string::npos);
  EXPECT_NE(refusal("wall.depth=0.5").find("no such CLASS.PARAM"), std::string::npos);
  EXPECT_NE(refusal("wall.depth=0.5").find("wall.width, wall.height"), std::string::npos);
  EXPECT_NE(refusal("tree.count=2").find("kept as it is"), std::string::npos);
  EXPECT_NE(refusal("wall.width=abc").find("'abc' is not a number"), std::string::npos);
  EXPECT_NE(refusal("wall.width=0.25,").find("'' is not a number"), std::string::npos);
  EXPECT_NE(refusal("wall.width=nan").find("is not a number"), std::string::npos);
  EXPECT_NE(refusal("wall.width=-1").find("wall.width = -1"), std::string::npos);
  // Far beyond the range (1..3 m): fewer than two LF cells.
  EXPECT_NE(refusal("wall.width=5").find("wall.width = 5"), std::string::npos);
  EXPECT_NE(refusal("wall.width=0.5,0.5").find("given twice"), std::string::npos);
  EXPECT_NE(refusal("wall.width+wall.width=0.5").find("named twice"), std::string::npos);
  EXPECT_NE(refusal("wall.width=0.25,0.5", 1).find("one value"), std::string::npos);
}

}  // namespace
}  // namespace lfgen
