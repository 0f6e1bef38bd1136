// LF -> HF through the spec's mapping: the same task builds envs whose object counts and goal
// agree, and whose observations have the same channel order.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "domains/crafter/crafter.h"
#include "domains/crafter/test_util.h"
#include "env/grid_packing.h"
#include "env/registry.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"

namespace lfgen::domains::crafter {
namespace {

using env::reference_packing_capacity;
using testing::act;

const oomdp::Spec& spec() {
  static const oomdp::Spec s =
      oomdp::load_spec(std::string(LFGEN_SOURCE_DIR) + "/src/domains/crafter/crafter.yaml");
  return s;
}

std::vector<oomdp::Task> lf_tasks(const LfGenResult& gen) {
  const oomdp::Task& t = gen.lf_target;
  return {t,
          t.with_goal("navigate")
              .with_value("arena", "width", 6)
              .with_value("arena", "height", 6)
              .with_value("trees", "count", 1)
              .with_value("rocks", "count", 0)
              .with_value("table", "count", 0),
          t.with_goal("break")
              .with_value("arena", "width", 8)
              .with_value("arena", "height", 8)
              .with_value("trees", "count", 1)
              .with_value("rocks", "count", 1)
              .with_value("table", "count", 0),
          t.with_value("arena", "width", 11)
              .with_value("arena", "height", 9)
              .with_value("robot", "wood", 1)};
}

TEST(Mapping, LfAndHfEnvsOfAMappedTaskAgree) {
  const auto gen = lf_gen(spec());
  EXPECT_EQ(spec().domain.env_name(oomdp::Fidelity::kLow), "crafter_grid");
  EXPECT_EQ(spec().domain.env_name(oomdp::Fidelity::kHigh), "crafter_turtlebot");
  // The LF target maps back onto the HF target exactly.
  EXPECT_EQ(gen.to_hf(gen.lf_target), spec().target);
  for (const auto& lf : lf_tasks(gen)) {
    const oomdp::Task hf = gen.to_hf(lf);
    auto lf_env = env::make_env("crafter_grid", lf);
    auto hf_env = env::make_env("crafter_turtlebot", hf);
    std::vector<float> lo(lf_env->observation_space().flat_size());
    std::vector<float> ho(hf_env->observation_space().flat_size());
    lf_env->reset(1, lo);
    hf_env->reset(1, ho);
    const Json ls = lf_env->layout_json(), hs = hf_env->layout_json();
    for (const char* key : {"trees", "rocks", "tables"}) {
      EXPECT_EQ(ls[key].size(), hs[key].size()) << key << " of " << lf.describe();
    }
    EXPECT_EQ(lf.goal(), hf.goal());
    EXPECT_DOUBLE_EQ(hf.value("arena", "width"), 0.25 * lf.value("arena", "width"));
    // Same starting inventory, in the same last three slots.
    EXPECT_EQ(lo[32], ho[80]);
    EXPECT_EQ(lo[33], ho[81]);
  }
}

// One probe per class: the agent faces a tree, a rock, a table or the wall right ahead; beam 0
// lights the same slot in both fidelities.
TEST(Mapping, ChannelOrderIsTheSameInBothFidelities) {
  const auto gen = lf_gen(spec());
  const oomdp::Task lf = gen.lf_target.with_value("trees", "count", 1)
                             .with_value("rocks", "count", 1)
                             .with_value("robot", "wood", 2)
                             .with_value("robot", "stone", 1);
  const oomdp::Task hf = gen.to_hf(lf);
  // LF: agent at (5, 5); item cells east, north, west; HF: the same at 0.4 m.
  const Json lf_layout = {{"agent", {{"x", 5}, {"y", 5}, {"heading", 0}}},
                          {"trees", {{6, 5}}},
                          {"rocks", {{5, 6}}},
                          {"tables", {{4, 5}}}};
  const Json hf_layout = {{"agent", {{"x", 1.5}, {"y", 1.5}, {"heading", 0.0}}},
                          {"trees", {{1.9, 1.5}}},
                          {"rocks", {{1.5, 1.9}}},
                          {"tables", {{1.1, 1.5}}}};
  env::EnvOptions lo_opt, ho_opt;
  lo_opt.layout = lf_layout;
  ho_opt.layout = hf_layout;
  auto le = env::make_env("crafter_grid", lf, lo_opt);
  auto he = env::make_env("crafter_turtlebot", hf, ho_opt);
  std::vector<float> lo(35), ho(83);
  le->reset(0, lo);
  he->reset(0, ho);
  auto lit = [](const std::vector<float>& o) {
    int s = -1;
    for (int i = 0; i < 4; ++i) {
      if (o[i] != 0.0F) s = i;
    }
    return s;
  };
  EXPECT_EQ(lit(lo), 1);  // tree
  EXPECT_EQ(lit(ho), 1);
  // Towards the rock: LF turns 90 degrees; HF 4 turns, 80 degrees, where beam 0 meets the rock
  // square's bottom face y = 1.75 at x = 1.5 + 0.25 / tan(80 deg) = 1.544, inside [1.35, 1.65].
  act(*le, kTurnLeft, lo);
  for (int i = 0; i < 4; ++i) act(*he, kTurnLeft, ho);
  EXPECT_EQ(lit(lo), 2);
  EXPECT_EQ(lit(ho), 2);
  act(*le, kTurnLeft, lo);
  for (int i = 0; i < 5; ++i) act(*he, kTurnLeft, ho);  // 180 degrees
  EXPECT_EQ(lit(lo), 3);                                // table
  EXPECT_EQ(lit(ho), 3);
  act(*le, kTurnLeft, lo);
  for (int i = 0; i < 4; ++i) act(*he, kTurnLeft, ho);  // 260 degrees: nothing but the wall
  EXPECT_EQ(lit(lo), 0);
  EXPECT_EQ(lit(ho), 0);
  // Inventory: wood, stone, stone_axe, last, in both.
  EXPECT_EQ(lo[32], 2.0F);
  EXPECT_EQ(ho[80], 2.0F);
  EXPECT_EQ(lo[33], 1.0F);
  EXPECT_EQ(ho[81], 1.0F);
}

// The curriculum search draws tasks that both fidelities build. crafter_grid builds more tasks
// than its reference packing held (grid_packing.h), but in the shipped spec's ranges the HF
// env refuses every one of them, so the search's draws, and the experiment's results, are
// what they were.
TEST(Mapping, TasksTheGridNewlyBuildsAreRefusedInHf) {
  const LfGenResult gen = lf_gen(spec());
  int newly = 0;
  for (int w = 4; w <= 12; ++w) {
    for (int h = 4; h <= 12; ++h) {
      for (int trees = 0; trees <= 5; ++trees) {
        for (int rocks = 0; rocks <= 3; ++rocks) {
          for (int tables = 0; tables <= 1; ++tables) {
            if (trees + rocks + tables <= reference_packing_capacity(w, h)) continue;
            const oomdp::Task lf = gen.lf_target.with_value("arena", "width", w)
                                       .with_value("arena", "height", h)
                                       .with_value("trees", "count", trees)
                                       .with_value("rocks", "count", rocks)
                                       .with_value("table", "count", tables);
            if (!env::can_build("crafter_grid", lf)) continue;
            ++newly;
            EXPECT_FALSE(env::can_build("crafter_turtlebot", gen.to_hf(lf))) << lf.describe();
          }
        }
      }
    }
  }
  EXPECT_GT(newly, 0);  // there are such tasks (4 x 4 with 5 items, ...)
}

}  // namespace
}  // namespace lfgen::domains::crafter
