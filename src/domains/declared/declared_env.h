// declared_grid: the env that runs a spec's declarative LF dynamics (oomdp/lf_dynamics.h,
// docs/lf_dynamics.md), so that a domain whose LF side is a gridworld needs no C++.
//
// Built, like every env, from an LF task and EnvOptions; the declaration comes in
// EnvOptions::dynamics (env::spec_env_options sets it from the spec). The registry's make
// compiles the declaration against the task into a DeclaredProgram (declared_program.h: every
// task parameter an expression names becomes a constant, all expressions land in one flat
// instruction table), shared by the envs of a batch; a DeclaredEnv holds that program and the
// episode's state only, and step() walks the program's tables with a fixed-size value stack.
// reset() and step() allocate nothing.
//
// Cells: a grid of width x height (2D) or length x width x height (3D) cells, 0-based, y
// upwards (2D) and z upwards (3D, z = 0 the floor), inside one cell of padding on every side
// (the border class's cells, or bare bounds); kinds 0 empty, 1 the bounds, 2 + i the i-th
// entity when it occupies its cell. The agent stands on a cell no entity occupies, facing one of
// 4 headings (2D, 0 +x, 1 +y, 2 -x, 3 -y; "faced" is the cell in front) or none. Entities that
// do not occupy cells ("tokens": a cube to carry, a goal cell) are bodies with a position, like
// the agent; the agent may hold one, which then moves with it.
//
// A goal-conditioned declaration (goal vectors) gives a DeclaredGoalEnv, an env::GoalEnv: the
// achieved and desired goals are the observation's last floats, and compute_reward() and
// is_success() are functions of the two (hindsight replay).
//
// Options: max_steps, the step and goal rewards and one per rewarded event, each named and
// defaulted by the declaration. Fixed layouts: {"agent": {"x", "y"[, "z"][, "heading"]},
// LAYOUT_KEY: [[x, y(, z)], ...] for each entity}, the form of layout_json().
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "base/random.h"
#include "domains/declared/declared_program.h"
#include "env/env.h"
#include "env/goal_env.h"
#include "env/registry.h"
#include "oomdp/lf_dynamics.h"

namespace lfgen::domains::declared {

// The 8 absolute directions of the beams, 45 degrees apart, counter-clockwise from +x.
inline constexpr int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
inline constexpr int kDy[8] = {0, 1, 1, 1, 0, -1, -1, -1};

class DeclaredEnv final : public env::Env {
 public:
  static constexpr const char* kName = "declared_grid";

  // Registry entry (name, doc, options that every declaration has, make, goal_holds_at_reset).
  static env::EnvInfo info();
  // The options a declaration's env accepts, with its defaults.
  static std::vector<env::OptionInfo> options_of(const oomdp::LfDynamics& d);

  // An env that runs `program` (DeclaredProgram::compile, or shared_program for a batch).
  explicit DeclaredEnv(std::shared_ptr<const DeclaredProgram> program);

  const env::Space& observation_space() const override { return prog_->obs_space; }
  const env::Space& action_space() const override { return prog_->act_space; }
  void reset(std::uint64_t seed, std::span<float> obs) override;
  env::StepResult step(std::span<const float> action, std::span<float> obs) override;
  int episode_steps() const override { return steps_; }
  int max_episode_steps() const override { return prog_->max_steps; }
  Json state_json() const override;                           // declared_json.cc
  Json layout_json() const override;                          // declared_json.cc
  void draw(env::Canvas& canvas, bool beams) const override;  // declared_draw.cc
  env::WorldBox world_box() const override;                   // declared_draw.cc

  // Whether the task's goal holds at reset whatever the layout: the goal reads no cell and holds
  // with the counters' initial values. Never for goal vectors here; the registry entry's
  // goal_holds_at_reset (info()) tells those by 64 seeded resets that all meet the goal.
  static bool goal_holds_at_reset(const oomdp::LfDynamics& d, const oomdp::Task& task);

  // Goal vectors (a goal-conditioned declaration; DeclaredGoalEnv serves them as a GoalEnv).
  env::GoalLayout goal_layout() const { return prog_->goal_layout; }
  bool goal_success(std::span<const float> achieved, std::span<const float> desired) const;
  float goal_reward(std::span<const float> achieved, std::span<const float> desired) const {
    return goal_success(achieved, desired) ? prog_->goal_reward : prog_->step_reward;
  }
  bool terminates_on_goal() const { return prog_->dyn->terminates_on_goal; }

  // The program this env runs (shared with the other envs of its batch).
  const std::shared_ptr<const DeclaredProgram>& program() const { return prog_; }

 private:
  double eval(Prog p) const;
  // A counter's new value held in [0, its max] (DeclaredProgram::counter_max).
  double clamp_counter(int c, double v) const;
  double value(const Term& t) const {
    switch (t.op) {
      case oomdp::ExprOp::kPos:
        return bodies_[t.index].p[t.mask];
      case oomdp::ExprOp::kStart:
        return start_[t.index].p[t.mask];
      case oomdp::ExprOp::kCounter:
        return counters_[t.index];
      case oomdp::ExprOp::kHeld:
        return held_ >= 0 && ((t.mask >> prog_->body_entity[held_]) & 1ULL) ? 1.0 : 0.0;
      default:
        return eval(t.prog);
    }
  }
  int front() const;
  void cast_beams();
  void write_obs(std::span<float> obs);
  void move_agent(int to, int axis, int delta);
  // Placement (declared_placement.cc).
  void clear_interior();
  bool place_random(Rng& rng);
  void place_fallback(Rng& rng);
  void place_agent(Rng& rng);
  bool place_token(Rng& rng, int entity, int body);
  int region_of(Rng& rng, const oomdp::DeclaredEntity& e, int* lo) const;
  int pick_cell(Rng& rng, int lo, int n, int excluded);
  int exclude_tokens(const std::vector<int>& entities, int placed_before, int at);
  bool reachable();
  // JSON (declared_json.cc) and drawing (declared_draw.cc).
  Json items_json(int kind) const;
  Json cell_json(const Body& b) const;
  Json agent_json() const;
  void draw_3d(env::Canvas& canvas) const;

  std::shared_ptr<const DeclaredProgram> prog_;  // constant, shared read-only

  // Episode state (sized at construction).
  std::vector<std::uint8_t> grid_;  // padded cells' kinds
  std::vector<Body> bodies_, start_;
  int held_ = -1;  // the body the agent holds, -1 none
  int heading_ = 0;
  std::array<double, oomdp::kMaxDeclaredCounters> counters_{};
  int steps_ = 0;
  bool done_ = true;
  std::array<int, 8> beam_kind_{};
  std::array<float, 8> beam_prox_{};
  std::array<int, 8> beam_cell_{};
  bool beams_valid_ = false;
  std::vector<std::int32_t> scratch_;
  std::vector<std::uint8_t> seen_;
  std::vector<std::int32_t> occupied_;  // unpadded cells of the occupying entities placed
  int n_occupied_ = 0;
  std::vector<std::int32_t> excluded_;  // pick_cell's excluded cells
};

// A goal-conditioned declaration's env: a DeclaredEnv served as an env::GoalEnv.
class DeclaredGoalEnv final : public env::GoalEnv {
 public:
  explicit DeclaredGoalEnv(DeclaredEnv env) : env_(std::move(env)) {}

  const env::Space& observation_space() const override { return env_.observation_space(); }
  const env::Space& action_space() const override { return env_.action_space(); }
  void reset(std::uint64_t seed, std::span<float> obs) override { env_.reset(seed, obs); }
  env::StepResult step(std::span<const float> action, std::span<float> obs) override {
    return env_.step(action, obs);
  }
  int episode_steps() const override { return env_.episode_steps(); }
  int max_episode_steps() const override { return env_.max_episode_steps(); }
  Json state_json() const override { return env_.state_json(); }
  Json layout_json() const override { return env_.layout_json(); }
  void draw(env::Canvas& canvas, bool beams) const override { env_.draw(canvas, beams); }
  env::WorldBox world_box() const override { return env_.world_box(); }

  env::GoalLayout goal_layout() const override { return env_.goal_layout(); }
  float compute_reward(std::span<const float> achieved,
                       std::span<const float> desired) const override {
    return env_.goal_reward(achieved, desired);
  }
  bool is_success(std::span<const float> achieved, std::span<const float> desired) const override {
    return env_.goal_success(achieved, desired);
  }
  bool terminates_on_success() const override { return env_.terminates_on_goal(); }

 private:
  DeclaredEnv env_;
};

// Registers declared_grid.
void register_envs(env::Registry& registry);

}  // namespace lfgen::domains::declared
