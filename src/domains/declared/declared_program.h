// DeclaredProgram: a declaration (oomdp/lf_dynamics.h) compiled for one task and its options,
// what DeclaredEnv runs. As MuJoCo's mjSpec -> mjModel -> mjData: the spec loader reads the
// `lf_dynamics:` section into an LfDynamics (read), DeclaredProgram::compile binds it to a task
// (compile), and each DeclaredEnv holds the episode's state and a pointer to the program (run).
//
// Compiling checks that the task can be built (the grid's sides, the entities' counts, the
// counters' initial values, room for every draw, the options) and turns every expression into
// a slice of one flat instruction table (`code`), task parameters replaced by their values and
// bodies by their indices, so that a step walks tables and allocates nothing.
//
// A program is immutable once compiled and shared read-only (std::shared_ptr<const ...>) by
// every env built for the same (declaration, task, options, layout, role): shared_program()
// hands the envs of a batch one program.
//
// Cells: a grid of w x h (2D) or w x h x depth (3D) cells, 0-based, inside one cell of padding
// on every side (the border class's cells, or bare bounds). A cell's padded index is
// (z + pz) * plane + (y + 1) * stride + (x + 1); its unpadded index x + w * (y + h * z).
// Kinds: 0 empty, 1 the bounds, 2 + i the i-th entity when it occupies its cell.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "base/json.h"
#include "env/goal_env.h"
#include "env/grid_packing.h"
#include "env/registry.h"
#include "env/space.h"
#include "oomdp/lf_dynamics.h"
#include "oomdp/task.h"

namespace lfgen::domains::declared {

// An instruction of a bound program: parameters are constants by now, bodies are indices into
// the episode's bodies (Body).
struct Instr {
  oomdp::ExprOp op;
  std::int16_t index;
  double value;
  std::uint64_t mask;
};
// An expression: [begin, end) of DeclaredProgram::code; empty: true.
struct Prog {
  std::int32_t begin = 0, end = 0;
};
struct BoundEffect {
  oomdp::EffectKind kind;
  std::int16_t index;
  std::int16_t amount;
  Prog value;
  float reward;  // events: the reward they give (when they apply in this task)
  bool applies;  // events: false for a source-only event in a target task
};
struct BoundRule {
  Prog when;
  std::int32_t begin, end;  // [begin, end) of DeclaredProgram::effects
};
// An occupying entity of a fixed layout: its kind and padded cell.
struct Item {
  int kind, cell;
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
// An observation block: [begin, end) of obs_bodies (positions) or flags (flags).
struct Block {
  oomdp::ObsBlockKind kind;
  std::int32_t begin, end;
};

struct DeclaredProgram {
  // Compiles `dynamics` for `task`, with `options` resolved (a value for every option of
  // DeclaredEnv::options_of) and a fixed layout (null: random placement). Throws lfgen::Error
  // when the task cannot be built (a size or count out of its limits, more entities than the
  // arena holds, a goal without a predicate, an option out of range) or the layout is invalid.
  static std::shared_ptr<const DeclaredProgram> compile(
      std::shared_ptr<const oomdp::LfDynamics> dynamics, const oomdp::Task& task,
      const std::map<std::string, double>& options, const Json& layout, env::TaskRole role);

  std::shared_ptr<const oomdp::LfDynamics> dyn;

  // The grid (see the header's comment).
  int w = 0, h = 0, depth = 1, pz = 0, stride = 0, plane = 0, cells = 0;
  std::size_t grid_size = 0;  // padded cells
  int axis_step[6] = {};      // padded index offsets of +x, -x, +y, -y, +z, -z
  // Entities: per entity its count and first body (tokens; -1 occupying); per body its entity
  // (-1: the agent, body 0).
  std::vector<int> counts;
  std::vector<int> first_body;
  std::vector<int> body_entity;
  int items = 0, tokens = 0;  // occupying instances; token instances
  std::vector<double> init;   // per counter, its initial value
  // Per counter, its `max`: every effect leaves the counter in [0, counter_max] (clamped).
  std::vector<double> counter_max;

  // The bound program: the rules of action a are rules[action_rules[a], action_rules[a + 1]).
  std::vector<Instr> code;
  std::vector<BoundEffect> effects;
  std::vector<BoundRule> rules;
  std::vector<std::int32_t> action_rules;
  Prog goal;  // the task's goal predicate

  // Observation: the blocks in order, then the goal vectors (achieved, desired).
  std::vector<Block> blocks;
  std::vector<int> slot_of_kind;  // beam slot of each kind, -1 when the beams do not see it
  int slots = 0;
  std::vector<int> obs_bodies;  // bodies the positions blocks write
  std::vector<Term> flags;
  std::vector<Term> achieved, desired;  // the task's goal vectors
  std::vector<oomdp::GoalMatch> match;
  env::GoalLayout goal_layout;
  float cell_size = 1.0F, tolerance = 0.5F;  // metres per cell; the goals' tolerance (metres)
  std::array<std::vector<float>, 2> prox;    // [diagonal][k]: 1 - d / range
  env::Space obs_space = env::Space::discrete(1), act_space = env::Space::discrete(1);

  // Options.
  float step_reward = -1.0F, goal_reward = 1.0F;
  int max_steps = 100;

  // A fixed layout (EnvOptions::layout), placed at every reset instead of random draws.
  bool fixed = false;
  std::vector<Item> fixed_items;
  std::vector<Body> fixed_bodies;
  int fixed_heading = 0;

  // Placement: the packing fallback's layout (null: the reference packing), and the cells an
  // optional keeps_connected entity may take when it is placed first (unpadded, ascending),
  // found once: the grid is empty then in every episode.
  const env::GridPacking* packing = nullptr;
  int pre_entity = -1;
  std::vector<std::int32_t> pre_cells;

  // Padded index of an interior cell from its coordinates, and a cell from its unpadded index.
  int cell(int x, int y, int z = 0) const { return (z + pz) * plane + (y + 1) * stride + (x + 1); }
  Body body_at(int unpadded) const;
  // The cells of [lo, lo + n) (unpadded) whose taking keeps the other free cells of `grid`
  // connected and leaves another free cell in [lo, lo + n); ascending, into `out`. `grid` is
  // restored; `seen` and `queue` are scratch (env::flood_empty).
  int connected_cells(std::vector<std::uint8_t>& grid, std::vector<std::uint8_t>& seen,
                      std::int32_t* queue, int lo, int n, std::int32_t* out) const;

 private:
  Prog bind(const oomdp::Expr& e, const std::vector<double>& params);
  Term term(Prog p) const;
  int body_of(int entity) const;  // -1 (the agent) -> 0; a token -> its first instance
  void check_room();              // every draw finds a cell (compile's check)
  void bind_observation(const std::vector<double>& params, int goal);
  void read_layout(const Json& j);  // declared_json.cc
};

// The task's value of each parameter the declaration names (totals over the class's objects).
std::vector<double> param_values(const oomdp::LfDynamics& d, const oomdp::Task& task);
// The index of the task's goal in d.goals; throws lfgen::Error when it has none.
int goal_index(const oomdp::LfDynamics& d, const oomdp::Task& task);

// DeclaredProgram::compile, shared: while an env holds the program compiled for these inputs
// (the same declaration object, an equal task, options, layout and role), it is handed out
// again instead of compiled anew, so the n envs of a batch (built one by one by the registry's
// make) share one. Thread-safe; a program is freed with its last env.
std::shared_ptr<const DeclaredProgram> shared_program(
    const std::shared_ptr<const oomdp::LfDynamics>& dynamics, const oomdp::Task& task,
    const std::map<std::string, double>& options, const Json& layout, env::TaskRole role);

}  // namespace lfgen::domains::declared
