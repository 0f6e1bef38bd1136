// The shared env suite: every registered env passes it, on the tasks of the shipped specs
// (suite_cases.h): observations inside their declared bounds, same seed same trajectory and a
// different seed not, the reset/step contract, truncation at the limit, actions outside the
// space refused, exact replay from a layout, drawing.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>

#include <gtest/gtest.h>
#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/random.h"
#include "env/canvas.h"
#include "env/suite_cases.h"

namespace lfgen::env {
namespace {

using testing::random_action;
using testing::SuiteCase;

const std::vector<SuiteCase>& cases() {
  static const std::vector<SuiteCase> c = testing::suite_cases();
  return c;
}

// A trajectory of `steps` steps with auto-reset (episode k seeded derive_seed(seed, k)), the
// actions drawn from `action_seed`; returns every observation and reward, as bytes.
std::string trajectory(const SuiteCase& c, std::uint64_t seed, std::uint64_t action_seed,
                       int steps) {
  auto env = make_env(c.env, c.task, c.options);
  std::vector<float> obs(env->observation_space().flat_size());
  std::string bytes;
  auto record = [&](const void* p, std::size_t n) { bytes.append(static_cast<const char*>(p), n); };
  Rng rng(action_seed);
  std::uint64_t episode = 0;
  env->reset(derive_seed(seed, episode), obs);
  record(obs.data(), obs.size() * sizeof(float));
  for (int t = 0; t < steps; ++t) {
    const auto a = random_action(env->action_space(), rng);
    const StepResult r = env->step(a, obs);
    record(obs.data(), obs.size() * sizeof(float));
    record(&r.reward, sizeof r.reward);
    const char flags[3] = {r.terminated, r.truncated, r.success};
    record(flags, 3);
    if (r.done()) env->reset(derive_seed(seed, ++episode), obs);
  }
  return bytes;
}

TEST(EnvSuite, EveryRegisteredEnvIsServedByAShippedSpec) {
  std::set<std::string> covered;
  for (const auto& c : cases()) covered.insert(c.env);
  for (const auto& name : Registry::global().names()) {
    EXPECT_TRUE(covered.count(name)) << name << " is registered but no spec under src/domains/ "
                                     << "names it, so the shared suite cannot run it";
  }
  EXPECT_TRUE(covered.count("crafter_grid"));
  EXPECT_TRUE(covered.count("crafter_turtlebot"));
  EXPECT_TRUE(covered.count("template_line"));
  EXPECT_TRUE(covered.count("template_track"));
  EXPECT_TRUE(covered.count("pick_place_grid"));
  EXPECT_TRUE(covered.count("panda_pick_place"));
  // The shipped declarations of crafter_grid and pick_place_grid run as declared_grid too.
  std::set<std::string> declared;
  for (const auto& c : cases()) {
    if (c.env == "declared_grid") declared.insert(c.spec);
  }
  EXPECT_TRUE(declared.count("crafter.yaml + declared/lf_dynamics.yaml"));
  EXPECT_TRUE(declared.count("pick_place.yaml + declared/lf_dynamics.yaml"));
  EXPECT_TRUE(declared.count("treasure.yaml"));
}

TEST(EnvSuite, ObservationsStayInsideTheirBounds) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.label());
    auto env = make_env(c.env, c.task, c.options);
    const Space& os = env->observation_space();
    ASSERT_FALSE(os.is_discrete());
    std::vector<float> obs(os.flat_size());
    Rng rng(5);
    env->reset(1, obs);
    ASSERT_TRUE(os.contains(obs));
    for (int t = 0, episode = 1; t < c.steps(3000); ++t) {
      const auto a = random_action(env->action_space(), rng);
      ASSERT_TRUE(env->action_space().contains(a));
      const StepResult r = env->step(a, obs);
      ASSERT_TRUE(os.contains(obs)) << "step " << t;
      ASSERT_TRUE(std::isfinite(r.reward));
      if (r.done()) env->reset(derive_seed(1, episode++), obs);
    }
  }
}

TEST(EnvSuite, SameSeedSameTrajectoryDifferentSeedNot) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.label());
    const int n = c.steps(1500);
    const std::string a = trajectory(c, 11, 3, n);
    EXPECT_EQ(a, trajectory(c, 11, 3, n));
    EXPECT_NE(a, trajectory(c, 12, 3, n));
  }
}

TEST(EnvSuite, ResetStepContract) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.label());
    auto env = make_env(c.env, c.task, c.options);
    std::vector<float> obs(env->observation_space().flat_size(), NAN);
    Rng rng(2);
    EXPECT_THROW(env->step(random_action(env->action_space(), rng), obs), Error)
        << "step before the first reset";
    env->reset(9, obs);
    for (float v : obs) ASSERT_FALSE(std::isnan(v)) << "reset must write every observation float";
    EXPECT_EQ(env->episode_steps(), 0);
    int steps = 0;
    StepResult r;
    do {
      std::fill(obs.begin(), obs.end(), NAN);
      r = env->step(random_action(env->action_space(), rng), obs);
      ++steps;
      EXPECT_EQ(env->episode_steps(), steps);
      for (float v : obs) ASSERT_FALSE(std::isnan(v)) << "step must write every float";
      EXPECT_FALSE(r.terminated && r.truncated);
      if (r.terminated) EXPECT_TRUE(r.success);
    } while (!r.done());
    EXPECT_THROW(env->step(random_action(env->action_space(), rng), obs), Error)
        << "step after the episode ended";
    env->reset(10, obs);
    EXPECT_EQ(env->episode_steps(), 0);
    EXPECT_NO_THROW(env->step(random_action(env->action_space(), rng), obs));
    // State and layout are JSON objects.
    EXPECT_TRUE(env->state_json().is_object());
    EXPECT_TRUE(env->layout_json().is_object());
  }
}

TEST(EnvSuite, TruncatesAtTheLimit) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.label());
    EnvOptions o = c.options;
    o.values["max_steps"] = 4;  // every built-in env declares max_steps
    auto env = make_env(c.env, c.task, o);
    EXPECT_EQ(env->max_episode_steps(), 4);
    std::vector<float> obs(env->observation_space().flat_size());
    Rng rng(4);
    int truncations = 0;
    for (int episode = 0; episode < c.steps(50); ++episode) {
      env->reset(derive_seed(4, episode), obs);
      StepResult r;
      do {
        r = env->step(random_action(env->action_space(), rng), obs);
        ASSERT_LE(env->episode_steps(), 4);
      } while (!r.done());
      if (r.truncated) {
        EXPECT_EQ(env->episode_steps(), 4);
        EXPECT_FALSE(r.terminated);
        ++truncations;
      } else {
        EXPECT_TRUE(r.terminated);
      }
    }
    EXPECT_GT(truncations, 0);
    // The default limit holds too.
    auto plain = make_env(c.env, c.task, c.options);
    plain->reset(0, obs);
    StepResult r;
    do r = plain->step(random_action(plain->action_space(), rng), obs);
    while (!r.done());
    EXPECT_LE(plain->episode_steps(), plain->max_episode_steps());
    if (r.truncated) EXPECT_EQ(plain->episode_steps(), plain->max_episode_steps());
  }
}

TEST(EnvSuite, ActionsOutsideTheSpaceAreRefused) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.label());
    auto env = make_env(c.env, c.task, c.options);
    const Space& as = env->action_space();
    std::vector<float> obs(env->observation_space().flat_size());
    env->reset(0, obs);
    if (as.is_discrete()) {
      const float n = static_cast<float>(as.n());
      for (float bad : {-1.0F, n, n + 3, 0.5F, NAN, INFINITY}) {
        const float a[1] = {bad};
        EXPECT_THROW(env->step(a, obs), Error) << "action " << bad;
      }
      const float two[2] = {0, 0};
      EXPECT_THROW(env->step(two, obs), Error);
    } else {
      // Box: each element in turn below, above, NaN, infinite; one float too few and too many.
      const int size = as.flat_size();
      for (int i = 0; i < size; ++i) {
        for (float bad : {as.low()[i] - 0.5F, as.high()[i] + 0.5F, NAN, INFINITY}) {
          std::vector<float> a(as.low());
          a[i] = bad;
          EXPECT_THROW(env->step(a, obs), Error) << "element " << i << " = " << bad;
        }
      }
      EXPECT_THROW(env->step(std::vector<float>(size - 1, as.low()[0]), obs), Error);
      EXPECT_THROW(env->step(std::vector<float>(size + 1, as.low()[0]), obs), Error);
    }
    EXPECT_EQ(env->episode_steps(), 0) << "a refused action is no step";
    const std::vector<float> ok = as.is_discrete() ? std::vector<float>{0} : as.low();
    EXPECT_NO_THROW(env->step(ok, obs));
  }
}

TEST(EnvSuite, LayoutReplaysTheEpisodeExactly) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.label());
    auto env = make_env(c.env, c.task, c.options);
    std::vector<float> a(env->observation_space().flat_size()), b(a.size());
    env->reset(77, a);
    EnvOptions o = c.options;
    o.layout = env->layout_json();
    auto replay = make_env(c.env, c.task, o);
    replay->reset(12345, b);  // the seed no longer matters
    ASSERT_EQ(a, b);
    Rng rng(8);
    for (int t = 0; t < c.steps(200); ++t) {
      const auto act = random_action(env->action_space(), rng);
      const StepResult ra = env->step(act, a);
      const StepResult rb = replay->step(act, b);
      ASSERT_EQ(a, b) << "step " << t;
      ASSERT_EQ(ra.reward, rb.reward);
      if (ra.done()) break;
    }
  }
}

TEST(EnvSuite, DrawsAPicture) {
  const auto dir = std::filesystem::temp_directory_path() / "lfgen_env_suite";
  std::filesystem::create_directories(dir);
  std::set<std::string> drawn;
  for (const auto& c : cases()) {
    if (!drawn.insert(c.env).second) continue;
    SCOPED_TRACE(c.label());
    auto env = make_env(c.env, c.task, c.options);
    std::vector<float> obs(env->observation_space().flat_size());
    env->reset(3, obs);
    const WorldBox box = env->world_box();
    Canvas canvas(200, box.x0, box.y0, box.x1, box.y1);
    env->draw(canvas, true);
    const auto path = dir / (c.env + ".png");
    canvas.write_png(path.string());
    EXPECT_GT(std::filesystem::file_size(path), 100u);
  }
  EXPECT_THROW(Canvas(10, 0, 0, 1, 1).write_png("/nonexistent-dir/x.png"), Error);
#if defined(__SANITIZE_ADDRESS__)
  // The leak check now, while the renderer's threads (Mesa's, for MuJoCo's view of the arm) are
  // alive: LeakSanitizer's end-of-process check crashes in its tracer (signal 11 while reading
  // the main thread) when ctest runs this test, after it has passed. It checks the same heap.
  __lsan_do_leak_check();
#endif
}

}  // namespace
}  // namespace lfgen::env
