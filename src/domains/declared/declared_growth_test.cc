// The declared format's endings and map features, run on testdata/dungeon.yaml: fixed cells
// (entities[].at, agent.start.at), walk-on triggers for every instance of a token (on(E) and
// triggers:), token removal (remove E), conditional effects ({if, do, else}) and failure
// endings (fails:), each pinned by scripted episodes.
#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "domains/declared/declared_env.h"
#include "env/registry.h"
#include "oomdp/spec.h"

namespace lfgen::domains::declared {
namespace {

const std::string kDungeon =
    std::string(LFGEN_SOURCE_DIR) + "/src/domains/declared/testdata/dungeon.yaml";
constexpr float kForward = 0, kLeft = 1, kRight = 2, kOpen = 3;

oomdp::Spec dungeon(const std::string& from = "", const std::string& to = "") {
  std::string text = read_file(kDungeon);
  if (!from.empty()) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  return oomdp::parse_spec(text, kDungeon);
}

// The target (5 x 4, 1 key, 1 door, 2 lava) with `keys` keys.
oomdp::Task task(const oomdp::Spec& spec, int keys) {
  return spec.target.with_value("keys", "count", keys);
}

struct Episode {
  std::unique_ptr<env::Env> env;
  std::vector<float> obs;
  env::StepResult step(float a) { return env->step(std::span<const float>(&a, 1), obs); }
  Json state() const { return env->state_json(); }
};

Episode make(const oomdp::Spec& spec, const oomdp::Task& t, const Json& layout = Json(),
             std::map<std::string, double> values = {}) {
  env::EnvOptions o = env::spec_env_options(spec, oomdp::Fidelity::kLow);
  o.layout = layout;
  for (const auto& [k, v] : values) o.values[k] = v;
  Episode r{env::make_env("declared_grid", t, o), {}};
  r.obs.resize(r.env->observation_space().flat_size());
  r.env->reset(0, r.obs);
  return r;
}

// The fixed map of the target with the agent and keys where a test wants them.
Json layout(int x, int y, int heading, const Json& keys) {
  return {{"agent", {{"x", x}, {"y", y}, {"heading", heading}}},
          {"pillar", {{3, 3}}},
          {"door", {{4, 2}}},
          {"exit", {{4, 3}}},
          {"lava", {{1, 0}, {1, 1}}},
          {"key", keys}};
}

TEST(DeclaredGrowth, FixedCellsFollowTheTaskAndTheDrawsKeepOffThem) {
  const oomdp::Spec spec = dungeon();
  std::set<std::string> key_cells;
  for (const auto& [w, h] : {std::pair{5, 4}, std::pair{3, 6}, std::pair{6, 3}}) {
    const oomdp::Task t =
        task(spec, 2).with_value("arena", "width", w).with_value("arena", "height", h);
    Episode r = make(spec, t);
    for (std::uint64_t seed = 0; seed < 40; ++seed) {
      r.env->reset(seed, r.obs);
      const Json l = r.env->layout_json();
      EXPECT_EQ(l["pillar"], Json({{w - 2, h - 1}}));
      EXPECT_EQ(l["door"], Json({{w - 1, h - 2}}));
      EXPECT_EQ(l["exit"], Json({{w - 1, h - 1}}));
      EXPECT_EQ(l["lava"], Json({{1, 0}, {1, 1}}));
      EXPECT_EQ(l["agent"], Json({{"x", 0}, {"y", 0}, {"heading", 0}}));
      ASSERT_EQ(l["key"].size(), 2U);
      for (const auto& k : l["key"]) {
        // apart_from [exit, lava, key] and off the occupied cells.
        EXPECT_NE(k, l["exit"][0]);
        EXPECT_NE(k, l["lava"][0]);
        EXPECT_NE(k, l["lava"][1]);
        EXPECT_NE(k, l["pillar"][0]);
        EXPECT_NE(k, l["door"][0]);
        if (w == 5) key_cells.insert(k.dump());
      }
      EXPECT_NE(l["key"][0], l["key"][1]);
      // The same seed, the same layout.
      Episode again = make(spec, t);
      again.env->reset(seed, again.obs);
      EXPECT_EQ(again.env->layout_json(), l);
    }
  }
  EXPECT_GT(key_cells.size(), 5U);  // the keys are drawn
}

TEST(DeclaredGrowth, FixedCellsOutsideTheGridLeaveTheTaskUnbuilt) {
  const oomdp::Spec spec = dungeon("at: [1, i]}", "at: [1, i + room.height - 1]}");
  const env::EnvOptions o = env::spec_env_options(spec, oomdp::Fidelity::kLow);
  EXPECT_TRUE(env::can_build("declared_grid", spec.target.with_value("pools", "count", 1), o));
  try {
    env::make_env("declared_grid", spec.target, o);  // lava 1 at y = height
    FAIL() << "built a task whose fixed cell is outside the grid";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("the y of 'lava' (instance 1), 'i + room.height - 1', is 4"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find("5 x 4 grid (y in 0..3)"), std::string::npos) << msg;
  }
}

TEST(DeclaredGrowth, WalkingOnAnyInstanceTriggersAndRemovesIt) {
  const oomdp::Spec spec = dungeon();
  // Two keys; the agent walks onto the second instance first.
  Episode r = make(spec, task(spec, 2), layout(0, 0, 1, {{2, 2}, {0, 1}}));
  EXPECT_EQ(r.obs[r.obs.size() - 3], 0.0F);  // on(key) at reset
  env::StepResult s = r.step(kForward);      // onto (0, 1): key 1
  EXPECT_FLOAT_EQ(s.reward, 1.0F);           // event key_found
  EXPECT_FALSE(s.done());
  EXPECT_EQ(r.state()["counters"]["keys"], 1.0);
  EXPECT_EQ(r.state()["key"], Json({{2, 2}}));  // removed: gone from the state
  EXPECT_EQ(r.obs[r.obs.size() - 3], 0.0F);     // on(key): the removed one is not there
  s = r.step(kForward);                         // (0, 2): the trigger does not fire again
  EXPECT_FLOAT_EQ(s.reward, -1.0F);
  EXPECT_EQ(r.state()["counters"]["keys"], 1.0);
  r.step(kRight);  // heading +x
  r.step(kForward);
  s = r.step(kForward);  // onto (2, 2): key 0
  EXPECT_FLOAT_EQ(s.reward, 1.0F);
  EXPECT_EQ(r.state()["counters"]["keys"], 2.0);
  EXPECT_EQ(r.state()["counters"]["found"], 2.0);
  EXPECT_EQ(r.state()["key"], Json::array());
  // A new episode brings the keys back.
  r.env->reset(0, r.obs);
  EXPECT_EQ(r.state()["key"], Json({{2, 2}, {0, 1}}));
}

TEST(DeclaredGrowth, TriggersRunWhateverTheActionAndWhenNoRuleFires) {
  const oomdp::Spec spec = dungeon();
  // A key under the agent at reset: `open` faces no door (no rule of it holds), and the
  // trigger picks the key up all the same; so does a turn.
  for (const float a : {kOpen, kLeft}) {
    Episode r = make(spec, task(spec, 1), layout(0, 0, 1, {{0, 0}}));
    const env::StepResult s = r.step(a);
    EXPECT_FLOAT_EQ(s.reward, 1.0F) << a;
    EXPECT_EQ(r.state()["counters"]["keys"], 1.0) << a;
  }
}

TEST(DeclaredGrowth, AConditionalEffectOpensTheDoorOnlyWithAKey) {
  const oomdp::Spec spec = dungeon();
  // No key: facing the door, open runs the else branch.
  Episode no_key = make(spec, task(spec, 0), layout(3, 2, 0, Json::array()));
  env::StepResult s = no_key.step(kOpen);
  EXPECT_FLOAT_EQ(s.reward, -1.0F);
  EXPECT_EQ(no_key.state()["counters"]["bumps"], 1.0);
  EXPECT_EQ(no_key.state()["door"], Json({{4, 2}}));
  EXPECT_EQ(no_key.obs[no_key.obs.size() - 1], 1.0F);  // faced(door)
  // With a key (picked up on the way): the door opens, the key is spent, the exit is reached.
  Episode r = make(spec, task(spec, 1), layout(1, 2, 0, {{2, 2}}));
  r.step(kForward);  // (2, 2): the key
  EXPECT_EQ(r.state()["counters"]["keys"], 1.0);
  r.step(kForward);  // (3, 2), facing the door
  s = r.step(kOpen);
  EXPECT_FLOAT_EQ(s.reward, 2.0F);  // event opened
  EXPECT_EQ(r.state()["door"], Json::array());
  EXPECT_EQ(r.state()["counters"]["keys"], 0.0);
  EXPECT_EQ(r.state()["counters"]["bumps"], 0.0);
  r.step(kForward);  // (4, 2), where the door was
  r.step(kLeft);
  s = r.step(kForward);  // (4, 3): the exit
  EXPECT_TRUE(s.success);
  EXPECT_TRUE(s.terminated);
  EXPECT_FLOAT_EQ(s.reward, 10.0F);
}

TEST(DeclaredGrowth, TheDoorGuardsTheExit) {
  const oomdp::Spec spec = dungeon();
  // From (4, 1) facing +y the door blocks; from (3, 2) the pillar's row blocks (3, 3).
  Episode r = make(spec, task(spec, 0), layout(4, 1, 1, Json::array()));
  r.step(kForward);
  EXPECT_EQ(r.state()["agent"]["y"], 1);
  Episode side = make(spec, task(spec, 0), layout(3, 2, 1, Json::array()));
  side.step(kForward);
  EXPECT_EQ(side.state()["agent"]["y"], 2);
}

TEST(DeclaredGrowth, LavaEndsTheEpisodeInFailureWithItsReward) {
  const oomdp::Spec spec = dungeon();
  Episode r = make(spec, task(spec, 0), layout(0, 0, 0, Json::array()));
  env::StepResult s = r.step(kForward);  // onto (1, 0): lava
  EXPECT_TRUE(s.terminated);
  EXPECT_FALSE(s.truncated);
  EXPECT_FALSE(s.success);
  EXPECT_FLOAT_EQ(s.reward, -10.0F);
  EXPECT_THROW(r.step(kForward), Error);  // the episode is over
  // The option overrides the declared reward.
  Episode cheap =
      make(spec, task(spec, 0), layout(0, 0, 0, Json::array()), {{"burn_reward", -3.0}});
  EXPECT_FLOAT_EQ(cheap.step(kForward).reward, -3.0F);
  // A failure wins over the goal of the same step: the exit under lava.
  const oomdp::Spec both = dungeon("burned: {when: on(lava)", "burned: {when: \"on(lava, exit)\"");
  Json open = layout(4, 2, 1, Json::array());
  open["door"] = Json::array();
  Episode end = make(both, task(both, 0).with_value("doors", "count", 0), open);
  s = end.step(kForward);  // (4, 3): the exit, and a failure
  EXPECT_TRUE(s.terminated);
  EXPECT_FALSE(s.success);
  EXPECT_FLOAT_EQ(s.reward, -10.0F);
}

TEST(DeclaredGrowth, TheOptionsNameTheFailuresReward) {
  const oomdp::Spec spec = dungeon();
  const auto& d = *spec.lf_dynamics;
  bool found = false;
  for (const auto& o : DeclaredEnv::options_of(d)) {
    if (o.name == "burn_reward") {
      found = true;
      EXPECT_EQ(o.default_value, -10.0);
    }
  }
  EXPECT_TRUE(found);
}

TEST(DeclaredGrowth, EpisodesAreDeterministicAndStayInTheirBounds) {
  const oomdp::Spec spec = dungeon();
  auto trajectory = [&](std::uint64_t seed) {
    Episode r = make(spec, task(spec, 2));
    Rng rng(seed);
    std::vector<float> all;
    r.env->reset(seed, r.obs);
    for (int t = 0; t < 400; ++t) {
      const auto res = r.step(static_cast<float>(rng.below(4)));
      EXPECT_TRUE(r.env->observation_space().contains(r.obs));
      all.insert(all.end(), r.obs.begin(), r.obs.end());
      all.push_back(res.reward);
      if (res.done()) r.env->reset(seed + t, r.obs);
    }
    return all;
  };
  EXPECT_EQ(trajectory(3), trajectory(3));
  EXPECT_NE(trajectory(3), trajectory(4));
}

}  // namespace
}  // namespace lfgen::domains::declared
