// Tiny envs for the rl tests, registered on first use (a header of the rl tests only).
//
// rl_point: a point in [-1, 1]^2 must reach a goal (both drawn per episode). Action: Box [-1,
// 1]^2, the move is 0.15 * action. Observation: position, goal - position. Reward: 10 times the
// decrease of the distance to the goal, -0.01 a step, +1 on success (within 0.15: terminated).
// Limit 40 steps. Option nan_after (default 0 = never): from that step of an episode on, the
// reward is NaN (to test divergence detection).
//
// rl_fixed: every episode lasts `length` steps (option, default 7), plus seed % (jitter + 1)
// with option jitter > 0, and succeeds at its last step (terminated), whatever the actions;
// observation 1 float, Discrete(2) actions. Its episode ends are known in advance, which the
// ordering tests need; FixedEnv::ended() counts the episodes that ended, in all instances.
//
// rl_bits: the HER paper's bit flipping as a goal env with Discrete actions. `bits` bits
// (option, default 6) start uniform, the goal is a uniform other string; action i flips bit i.
// Observation: the bits, then the achieved goal (the bits again) and the desired goal (3 x
// bits floats, each 0 or 1). Reward -1 a step, 0 at the goal, which terminates the episode
// (terminates_on_success); limit `bits` steps (enough: the goal is at most that many flips
// away). Random play rarely meets the goal once bits >= 6; hindsight relabelling learns it.
#pragma once

#include <array>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>

#include "base/error.h"
#include "base/random.h"
#include "env/env.h"
#include "env/goal_env.h"
#include "env/registry.h"
#include "oomdp/task.h"

namespace lfgen::rl::testing {

class PointEnv final : public env::Env {
 public:
  explicit PointEnv(int nan_after)
      : obs_(env::Space::box({4}, -3.0F, 3.0F)),
        act_(env::Space::box({2}, -1.0F, 1.0F)),
        nan_after_(nan_after) {}

  const env::Space& observation_space() const override { return obs_; }
  const env::Space& action_space() const override { return act_; }
  void reset(std::uint64_t seed, std::span<float> obs) override {
    Rng rng(seed);
    x_ = rng.uniform(-1, 1);
    y_ = rng.uniform(-1, 1);
    gx_ = rng.uniform(-1, 1);
    gy_ = rng.uniform(-1, 1);
    steps_ = 0;
    write(obs);
  }
  env::StepResult step(std::span<const float> a, std::span<float> obs) override {
    const double d0 = dist();
    x_ = std::clamp(x_ + 0.15 * std::clamp(a[0], -1.0F, 1.0F), -1.0, 1.0);
    y_ = std::clamp(y_ + 0.15 * std::clamp(a[1], -1.0F, 1.0F), -1.0, 1.0);
    ++steps_;
    const double d1 = dist();
    env::StepResult r;
    r.success = d1 < 0.15;
    r.terminated = r.success;
    r.truncated = !r.terminated && steps_ >= kLimit;
    r.reward = static_cast<float>(10.0 * (d0 - d1) - 0.01 + (r.success ? 1.0 : 0.0));
    if (nan_after_ > 0 && steps_ >= nan_after_) r.reward = std::nanf("");
    write(obs);
    return r;
  }
  int episode_steps() const override { return steps_; }
  int max_episode_steps() const override { return kLimit; }
  Json state_json() const override { return Json::object(); }
  Json layout_json() const override { return Json::object(); }
  void draw(env::Canvas&, bool) const override {}

 private:
  static constexpr int kLimit = 40;
  double dist() const { return std::hypot(gx_ - x_, gy_ - y_); }
  void write(std::span<float> o) const {
    o[0] = static_cast<float>(x_);
    o[1] = static_cast<float>(y_);
    o[2] = static_cast<float>(gx_ - x_);
    o[3] = static_cast<float>(gy_ - y_);
  }
  env::Space obs_, act_;
  int nan_after_;
  double x_ = 0, y_ = 0, gx_ = 0, gy_ = 0;
  int steps_ = 0;
};

class FixedEnv final : public env::Env {
 public:
  FixedEnv(int length, int jitter)
      : obs_(env::Space::box({1}, 0.0F, 1.0F)),
        act_(env::Space::discrete(2)),
        base_(length),
        jitter_(jitter) {}
  static std::atomic<long long>& ended() {
    static std::atomic<long long> n{0};
    return n;
  }
  const env::Space& observation_space() const override { return obs_; }
  const env::Space& action_space() const override { return act_; }
  void reset(std::uint64_t seed, std::span<float> obs) override {
    steps_ = 0;
    length_ = base_ + (jitter_ > 0 ? static_cast<int>(seed % (jitter_ + 1)) : 0);
    obs[0] = 0.0F;
  }
  env::StepResult step(std::span<const float>, std::span<float> obs) override {
    ++steps_;
    obs[0] = static_cast<float>(steps_) / static_cast<float>(length_);
    env::StepResult r;
    r.success = r.terminated = steps_ >= length_;
    r.reward = r.success ? 1.0F : 0.0F;
    if (r.terminated) ++ended();
    return r;
  }
  int episode_steps() const override { return steps_; }
  int max_episode_steps() const override { return base_ + jitter_; }
  Json state_json() const override { return Json::object(); }
  Json layout_json() const override { return Json::object(); }
  void draw(env::Canvas&, bool) const override {}

 private:
  env::Space obs_, act_;
  int base_, jitter_;
  int length_ = 1;
  int steps_ = 0;
};

class BitsEnv final : public env::GoalEnv {
 public:
  explicit BitsEnv(int bits)
      : n_(bits), obs_(env::Space::box({3 * bits}, 0.0F, 1.0F)), act_(env::Space::discrete(bits)) {
    LFGEN_CHECK(bits >= 1 && bits <= kMaxBits);
  }
  const env::Space& observation_space() const override { return obs_; }
  const env::Space& action_space() const override { return act_; }
  void reset(std::uint64_t seed, std::span<float> obs) override {
    Rng rng(seed);
    do {
      for (int i = 0; i < n_; ++i) {
        state_[i] = rng.below(2) == 1;
        goal_[i] = rng.below(2) == 1;
      }
    } while (state_ == goal_);
    steps_ = 0;
    write(obs);
  }
  env::StepResult step(std::span<const float> a, std::span<float> obs) override {
    const int i = static_cast<int>(a[0]);
    LFGEN_CHECK(i >= 0 && i < n_);
    state_[i] = !state_[i];
    ++steps_;
    write(obs);
    env::StepResult r;
    r.success = is_success(obs.subspan(n_, n_), obs.subspan(2 * n_, n_));
    r.reward = compute_reward(obs.subspan(n_, n_), obs.subspan(2 * n_, n_));
    r.terminated = r.success;
    r.truncated = !r.terminated && steps_ >= n_;
    return r;
  }
  int episode_steps() const override { return steps_; }
  int max_episode_steps() const override { return n_; }
  Json state_json() const override { return Json::object(); }
  Json layout_json() const override { return Json::object(); }
  void draw(env::Canvas&, bool) const override {}
  env::GoalLayout goal_layout() const override { return {n_, 2 * n_, n_}; }
  float compute_reward(std::span<const float> achieved,
                       std::span<const float> desired) const override {
    return is_success(achieved, desired) ? 0.0F : -1.0F;
  }
  bool is_success(std::span<const float> achieved, std::span<const float> desired) const override {
    for (int i = 0; i < n_; ++i) {
      if (achieved[i] != desired[i]) return false;
    }
    return true;
  }
  bool terminates_on_success() const override { return true; }

 private:
  static constexpr int kMaxBits = 32;
  void write(std::span<float> o) const {
    for (int i = 0; i < n_; ++i) {
      o[i] = o[n_ + i] = state_[i] ? 1.0F : 0.0F;
      o[2 * n_ + i] = goal_[i] ? 1.0F : 0.0F;
    }
  }
  int n_;
  env::Space obs_, act_;
  std::array<bool, kMaxBits> state_{}, goal_{};
  int steps_ = 0;
};

inline void register_test_envs() {
  static std::once_flag once;
  std::call_once(once, [] {
    env::EnvInfo info;
    info.name = "rl_point";
    info.doc = "a point that must reach a goal (rl tests)";
    info.options = {{"nan_after", 0.0, "reward NaN from this step on (0: never)"}};
    info.make = [](const oomdp::Task&, const env::EnvOptions& o) -> std::unique_ptr<env::Env> {
      auto it = o.values.find("nan_after");
      return std::make_unique<PointEnv>(it == o.values.end() ? 0 : static_cast<int>(it->second));
    };
    info.can_build = [](const oomdp::Task&, const env::EnvOptions&, std::string*) { return true; };
    env::Registry::global().add(std::move(info));
    env::EnvInfo fixed;
    fixed.name = "rl_fixed";
    fixed.doc = "episodes of a fixed length that always succeed (rl tests)";
    fixed.options = {{"length", 7.0, "steps per episode"},
                     {"jitter", 0.0, "add seed % (jitter + 1) steps"}};
    fixed.make = [](const oomdp::Task&, const env::EnvOptions& o) -> std::unique_ptr<env::Env> {
      auto get = [&o](const char* k, int d) {
        auto it = o.values.find(k);
        return it == o.values.end() ? d : static_cast<int>(it->second);
      };
      return std::make_unique<FixedEnv>(get("length", 7), get("jitter", 0));
    };
    env::Registry::global().add(std::move(fixed));
    env::EnvInfo bits;
    bits.name = "rl_bits";
    bits.doc = "bit flipping, a goal env with Discrete actions (rl tests)";
    bits.options = {{"bits", 6.0, "bits to flip"}};
    bits.make = [](const oomdp::Task&, const env::EnvOptions& o) -> std::unique_ptr<env::Env> {
      auto it = o.values.find("bits");
      return std::make_unique<BitsEnv>(it == o.values.end() ? 6 : static_cast<int>(it->second));
    };
    env::Registry::global().add(std::move(bits));
  });
}

// The small crafter LF task of the tests: 6 x 6 arena, 1 tree, goal navigate.
inline oomdp::Task small_navigate_task() {
  return oomdp::Task("navigate", {
                                     {"arena", "wall", {{"width", 6}, {"height", 6}}},
                                     {"trees", "tree", {{"count", 1}}},
                                     {"rocks", "rock", {{"count", 0}}},
                                     {"table", "crafting_table", {{"count", 0}}},
                                     {"robot", "agent", {{"wood", 0}, {"stone", 0}}},
                                 });
}

}  // namespace lfgen::rl::testing
