// declared_grid: the env that runs a spec's declarative LF dynamics (oomdp/lf_dynamics.h,
// docs/lf_dynamics.md), so that a domain whose LF side is a gridworld needs no C++.
//
// Built, like every env, from an LF task and EnvOptions; the declaration comes in
// EnvOptions::dynamics (env::spec_env_options sets it from the spec). At construction the
// declaration is compiled once more, against the task: every task parameter an expression names
// becomes a constant, and all expressions land in one flat instruction table that step() walks
// with a fixed-size value stack. reset() and step() allocate nothing.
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
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "base/random.h"
#include "env/grid_packing.h"
#include "env/env.h"
#include "env/goal_env.h"
#include "env/registry.h"
#include "oomdp/lf_dynamics.h"

namespace lfgen::domains::declared {

class DeclaredEnv final : public env::Env {
 public:
  static constexpr const char* kName = "declared_grid";

  // Registry entry (name, doc, options that every declaration has, make, goal_holds_at_reset).
  static env::EnvInfo info();
  // The options a declaration's env accepts, with its defaults.
  static std::vector<env::OptionInfo> options_of(const oomdp::LfDynamics& d);

  // Throws lfgen::Error when the task cannot be built (a size or count out of its limits, more
  // entities than the arena holds, a goal without a predicate) or the layout is invalid.
  DeclaredEnv(std::shared_ptr<const oomdp::LfDynamics> dynamics, const oomdp::Task& task,
              const std::map<std::string, double>& options, const Json& layout, env::TaskRole role);

  const env::Space& observation_space() const override { return obs_space_; }
  const env::Space& action_space() const override { return act_space_; }
  void reset(std::uint64_t seed, std::span<float> obs) override;
  env::StepResult step(std::span<const float> action, std::span<float> obs) override;
  int episode_steps() const override { return steps_; }
  int max_episode_steps() const override { return max_steps_; }
  Json state_json() const override;
  Json layout_json() const override;
  void draw(env::Canvas& canvas, bool beams) const override;
  env::WorldBox world_box() const override;

  // Whether the task's goal holds at reset whatever the layout: the goal reads no cell and holds
  // with the counters' initial values. Never for goal vectors here; the registry entry's
  // goal_holds_at_reset (info()) tells those by 64 seeded resets that all meet the goal.
  static bool goal_holds_at_reset(const oomdp::LfDynamics& d, const oomdp::Task& task);

  // Goal vectors (a goal-conditioned declaration; DeclaredGoalEnv serves them as a GoalEnv).
  env::GoalLayout goal_layout() const { return goal_layout_; }
  bool goal_success(std::span<const float> achieved, std::span<const float> desired) const;
  float goal_reward(std::span<const float> achieved, std::span<const float> desired) const {
    return goal_success(achieved, desired) ? goal_reward_ : step_reward_;
  }
  bool terminates_on_goal() const { return dyn_->terminates_on_goal; }

 private:
  // An instruction of the bound program: parameters are constants by now, bodies are indices
  // into bodies_.
  struct Instr {
    oomdp::ExprOp op;
    std::int16_t index;
    double value;
    std::uint64_t mask;
  };
  struct Prog {
    std::int32_t begin = 0, end = 0;  // [begin, end) of code_; empty: true
  };
  struct Effect {
    oomdp::EffectKind kind;
    std::int16_t index;
    std::int16_t amount;
    Prog value;
    float reward;  // events: the reward they give (when they apply in this task)
    bool applies;  // events: false for a source-only event in a target task
  };
  struct Rule {
    Prog when;
    std::int32_t begin, end;  // [begin, end) of effects_
  };
  struct Item {
    int kind, cell;  // an occupying entity's kind and padded cell
  };
  // The agent (body 0) or a token instance: its cell (padded index) and coordinates (cells).
  struct Body {
    int cell = 0;
    int p[3] = {0, 0, 0};
  };
  // An observed value: one instruction read directly (a coordinate, a counter, what is held),
  // else a program evaluated.
  struct Term {
    oomdp::ExprOp op;  // kPos, kStart, kCounter, kHeld, or kConst for "evaluate `prog`"
    std::int16_t index;
    std::uint64_t mask;
    Prog prog;
  };
  struct Block {
    oomdp::ObsBlockKind kind;
    std::int32_t begin, end;  // [begin, end) of obs_bodies_ or flags_
  };

  Prog bind(const oomdp::Expr& e, const std::vector<double>& params);
  double eval(Prog p) const;
  Term term(Prog p) const;
  double value(const Term& t) const {
    switch (t.op) {
      case oomdp::ExprOp::kPos:
        return bodies_[t.index].p[t.mask];
      case oomdp::ExprOp::kStart:
        return start_[t.index].p[t.mask];
      case oomdp::ExprOp::kCounter:
        return counters_[t.index];
      case oomdp::ExprOp::kHeld:
        return held_ >= 0 && ((t.mask >> body_entity_[held_]) & 1ULL) ? 1.0 : 0.0;
      default:
        return eval(t.prog);
    }
  }
  int body_of(int entity) const;  // -1 (the agent) -> 0; a token -> its first instance
  // Padded index of an interior cell, from coordinates or from an unpadded index
  // x + w * (y + h * z).
  int cell(int x, int y, int z = 0) const {
    return (z + pz_) * plane_ + (y + 1) * stride_ + (x + 1);
  }
  Body body_at(int unpadded) const;
  int front() const;
  void parse_layout(const Json& j);
  void clear_interior();
  bool place_random(Rng& rng);
  void place_fallback(Rng& rng);
  void place_agent(Rng& rng);
  bool place_token(Rng& rng, int entity, int body);
  int region_of(Rng& rng, const oomdp::DeclaredEntity& e, int* lo) const;
  int pick_cell(Rng& rng, int lo, int n, int excluded);
  int exclude_tokens(const std::vector<int>& entities, int placed_before, int at);
  int connected_cells(int lo, int n, std::int32_t* out);
  bool reachable();
  void cast_beams();
  void write_obs(std::span<float> obs);
  void move_agent(int to, int axis, int delta);
  Json items_json(int kind) const;
  Json cell_json(const Body& b) const;
  Json agent_json() const;
  void draw_3d(env::Canvas& canvas) const;

  // Constant after construction.
  std::shared_ptr<const oomdp::LfDynamics> dyn_;
  std::vector<Instr> code_;
  std::vector<Effect> effects_;
  std::vector<Rule> rules_;
  std::vector<std::int32_t> action_rules_;  // action a's rules: [action_rules_[a], [a + 1])
  Prog goal_;
  std::vector<int> counts_;        // per entity
  std::vector<int> first_body_;    // per entity: its first body (tokens), -1 (occupying)
  std::vector<int> body_entity_;   // per body: its entity, -1 for the agent
  std::vector<double> init_;       // per counter
  std::vector<int> slot_of_kind_;  // beam slot of each kind, -1 when the beams do not see it
  std::vector<Block> blocks_;
  std::vector<int> obs_bodies_;  // bodies the positions blocks write
  std::vector<Term> flags_;
  std::vector<Term> achieved_, desired_;  // the task's goal vectors
  std::vector<oomdp::GoalMatch> match_;
  env::GoalLayout goal_layout_;
  float cell_size_ = 1.0F, tolerance_ = 0.5F;  // metres per cell; the goals' tolerance (metres)
  int slots_ = 0;
  int w_ = 0, h_ = 0, d_ = 1, pz_ = 0, stride_ = 0, plane_ = 0, cells_ = 0;
  int axis_step_[6] = {};
  int items_ = 0;
  float step_reward_ = -1.0F, goal_reward_ = 1.0F;
  int max_steps_ = 100;
  bool fixed_ = false;
  std::vector<Item> fixed_items_;
  std::vector<Body> fixed_bodies_;
  int fixed_heading_ = 0;
  const env::GridPacking* packing_ = nullptr;
  // The cells an optional keeps_connected entity may take when it is placed first (unpadded,
  // ascending), found once: the grid is empty then in every episode.
  int pre_entity_ = -1;
  std::vector<std::int32_t> pre_cells_;
  env::Space obs_space_, act_space_;
  std::array<std::vector<float>, 2> prox_;  // [diagonal][k]: 1 - d / range

  // Episode state (sized at construction).
  std::vector<std::uint8_t> grid_;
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
