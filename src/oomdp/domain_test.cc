#include "oomdp/domain.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "oomdp/spec.h"

namespace lfgen::oomdp {
namespace {

TEST(DomainTest, JsonRoundTripKeepsEverything) {
  const Spec spec = load_spec(std::string(LFGEN_SOURCE_DIR) + "/src/domains/crafter/crafter.yaml");
  const Json j = spec.domain;
  EXPECT_EQ(domain_from_json(Json::parse(j.dump())), spec.domain);
  EXPECT_EQ(j["classes"]["wall"]["width"]["unit"], "m");
  EXPECT_EQ(j["envs"]["lf"], "crafter_grid");
}

TEST(DomainTest, LookupsNameWhatIsValid) {
  const Domain d("d", {{"lf", "grid"}}, {"go"},
                 {{"wall", {{"width", Range::continuous(1, 3), "m"}}}});
  EXPECT_EQ(d.env_name(Fidelity::kLow), "grid");
  EXPECT_THROW(d.env_name(Fidelity::kHigh), Error);
  try {
    d.get_parameter("wall", "depth");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("its parameters are: width"), std::string::npos);
  }
  EXPECT_THROW(d.get_class("door"), Error);
  EXPECT_EQ(parse_fidelity("hf"), Fidelity::kHigh);
  EXPECT_THROW(parse_fidelity("mf"), Error);
}

}  // namespace
}  // namespace lfgen::oomdp
