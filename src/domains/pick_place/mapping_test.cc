// LF -> HF through the shipped spec's mapping: every LF task maps to an HF task that the HF env
// builds, with the same goal and cube count, a workspace exactly 0.05 m a cell, and the HF env
// places the cube and target inside that workspace.
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "domains/pick_place/panda_env.h"
#include "domains/pick_place/test_util.h"
#include "env/registry.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"

namespace lfgen::domains::pick_place {
namespace {

const oomdp::Spec& spec() {
  static const oomdp::Spec s =
      oomdp::load_spec(std::string(LFGEN_SOURCE_DIR) + "/src/domains/pick_place/pick_place.yaml");
  return s;
}

TEST(PickPlaceMapping, TheSpecNamesBothEnvsAndItsTargetMapsBack) {
  const auto gen = lf_gen(spec());
  EXPECT_EQ(spec().domain.env_name(oomdp::Fidelity::kLow), "pick_place_grid");
  EXPECT_EQ(spec().domain.env_name(oomdp::Fidelity::kHigh), "panda_pick_place");
  EXPECT_EQ(gen.to_hf(gen.lf_target), spec().target);
  EXPECT_EQ(gen.lf_target.value("workspace", "length"), 6);
  EXPECT_EQ(gen.lf_target.value("workspace", "width"), 6);
  EXPECT_EQ(gen.lf_target.value("workspace", "height"), 4);
}

TEST(PickPlaceMapping, EveryLfTaskMapsToAnHfTaskThatBuilds) {
  const auto gen = lf_gen(spec());
  int tasks = 0;
  for (const auto& goal : gen.lf_domain.goals()) {
    for (int x = 1; x <= 8; ++x) {
      for (int y = 1; y <= 8; ++y) {
        for (int z = 1; z <= 8; ++z) {
          for (int n = 1; n <= 2; ++n) {
            const oomdp::Task lf = gen.lf_target.with_goal(goal)
                                       .with_value("workspace", "length", x)
                                       .with_value("workspace", "width", y)
                                       .with_value("workspace", "height", z)
                                       .with_value("cubes", "count", n);
            lf.validate(gen.lf_domain);
            const oomdp::Task hf = gen.to_hf(lf);
            hf.validate(spec().domain);
            std::string why;
            ASSERT_TRUE(env::can_build("pick_place_grid", lf, {}, &why)) << why;
            ASSERT_TRUE(env::can_build("panda_pick_place", hf, {}, &why)) << why;
            EXPECT_EQ(hf.goal(), lf.goal());
            EXPECT_EQ(hf.value("cubes", "count"), n);
            EXPECT_NEAR(hf.value("workspace", "length"), 0.05 * x, 1e-12);
            EXPECT_NEAR(hf.value("workspace", "height"), 0.05 * z, 1e-12);
            ++tasks;
          }
        }
      }
    }
  }
  EXPECT_EQ(tasks, 3 * 512 * 2);
}

TEST(PickPlaceMapping, MappedTasksBuildAndPlaceInsideTheWorkspace) {
  const auto gen = lf_gen(spec());
  for (const Json& sizes : Json::parse("[[6,6,4,1],[1,1,1,2],[8,8,8,2],[2,5,3,1],[8,1,2,2]]")) {
    const oomdp::Task lf = gen.lf_target.with_value("workspace", "length", sizes[0])
                               .with_value("workspace", "width", sizes[1])
                               .with_value("workspace", "height", sizes[2])
                               .with_value("cubes", "count", sizes[3]);
    const oomdp::Task hf = gen.to_hf(lf);
    SCOPED_TRACE(hf.describe());
    auto lf_env = env::make_env("pick_place_grid", lf);
    auto hf_env = env::make_env("panda_pick_place", hf);
    std::vector<float> lo(GridEnv::kObsSize), ho(25);
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      lf_env->reset(seed, lo);
      hf_env->reset(seed, ho);
      const double hx = 0.025 * sizes[0].get<double>(), hy = 0.025 * sizes[1].get<double>();
      EXPECT_LE(std::abs(ho[PandaEnv::kObjectPos]), hx + 1e-6);
      EXPECT_LE(std::abs(ho[PandaEnv::kObjectPos + 1]), hy + 1e-6);
      EXPECT_LE(ho[PandaEnv::kDesired + 2], std::max(0.02, 0.05 * sizes[2].get<double>()) + 1e-6);
      // LF positions are cells * 0.05 m inside the same extent.
      EXPECT_LE(lo[3], 0.05 * (sizes[0].get<double>() - 1) + 1e-6);
      EXPECT_EQ(hf_env->layout_json()["distractor"].is_null(), sizes[3] == 1);
    }
  }
}

}  // namespace
}  // namespace lfgen::domains::pick_place
