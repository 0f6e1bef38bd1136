// declared_grid: the env that runs a spec's declarative LF dynamics (oomdp/lf_dynamics.h,
// docs/lf_dynamics.md), so that a domain whose LF side is a gridworld needs no C++.
//
// Built, like every env, from an LF task and EnvOptions; the declaration comes in
// EnvOptions::dynamics (env::spec_env_options sets it from the spec). At construction the
// declaration is compiled once more, against the task: every task parameter an expression names
// becomes a constant, and all expressions land in one flat instruction table that step() walks
// with a fixed-size value stack. reset() and step() allocate nothing.
//
// Cells: an interior of width x height cells (0-based x, y, y upwards) inside a border of the
// border class's cells; kinds 0 empty, 1 border, 2 + i the i-th entity class. The agent stands
// on an empty cell with a heading (0 +x, 1 +y, 2 -x, 3 -y); "faced" is the cell in front.
//
// Options: max_steps, the step and goal rewards and one per rewarded event, each named and
// defaulted by the declaration. Fixed layouts: {"agent": {"x", "y", "heading"}, LAYOUT_KEY:
// [[x, y], ...] for each entity class}, the form of layout_json().
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "base/random.h"
#include "domains/declared/grid_packing.h"
#include "env/env.h"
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
  // with the counters' initial values.
  static bool goal_holds_at_reset(const oomdp::LfDynamics& d, const oomdp::Task& task);

 private:
  // An instruction of the bound program: parameters are constants by now.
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
    int kind, x, y;
  };

  Prog bind(const oomdp::Expr& e, const std::vector<double>& params);
  double eval(Prog p) const;
  int cell(int x, int y) const { return (y + 1) * stride_ + (x + 1); }
  int front() const;
  void parse_layout(const Json& j);
  void clear_interior();
  bool place_random(Rng& rng);
  void place_fallback(Rng& rng);
  void place_agent(Rng& rng);
  bool reachable();
  void cast_beams();
  void write_obs(std::span<float> obs);
  Json items_json(int kind) const;

  // Constant after construction.
  std::shared_ptr<const oomdp::LfDynamics> dyn_;
  std::vector<Instr> code_;
  std::vector<Effect> effects_;
  std::vector<Rule> rules_;
  std::vector<std::int32_t> action_rules_;  // action a's rules: [action_rules_[a], [a + 1])
  Prog goal_;
  std::vector<int> counts_;        // per entity class
  std::vector<double> init_;       // per counter
  std::vector<int> slot_of_kind_;  // beam slot of each kind, -1 when the beams do not see it
  int slots_ = 0;
  int w_ = 0, h_ = 0, stride_ = 0;
  int items_ = 0;
  float step_reward_ = -1.0F, goal_reward_ = 1.0F;
  int max_steps_ = 100;
  bool fixed_ = false;
  std::vector<Item> fixed_items_;
  int fixed_ax_ = 0, fixed_ay_ = 0, fixed_heading_ = 0;
  const GridPacking* packing_ = nullptr;
  env::Space obs_space_, act_space_;
  std::array<std::vector<float>, 2> prox_;  // [diagonal][k]: 1 - d / range

  // Episode state (sized at construction).
  std::vector<std::uint8_t> grid_;
  int ax_ = 0, ay_ = 0, heading_ = 0;
  std::array<double, oomdp::kMaxDeclaredCounters> counters_{};
  int steps_ = 0;
  bool done_ = true;
  std::array<int, 8> beam_kind_{};
  std::array<float, 8> beam_prox_{};
  std::array<int, 8> beam_cell_{};
  bool beams_valid_ = false;
  std::vector<std::int16_t> scratch_;
  std::vector<std::uint8_t> seen_;
};

// Registers declared_grid.
void register_envs(env::Registry& registry);

}  // namespace lfgen::domains::declared
