// A spec's declarative LF dynamics (its `lf_dynamics:` section, or the file it names): a 2D or
// 3D gridworld described in the spec's own classes and LF parameters, which the `declared_grid`
// env (src/domains/declared/) runs, so that a new domain's LF env needs no C++. The reference
// of every key is docs/lf_dynamics.md; the spec loader checks each of them (an unknown key, a
// class or parameter that does not exist, a rule that can never fire, a goal that is not in
// `goals`: file, line, key and what would be valid).
//
// This header holds the declaration as the loader compiled it: expressions (oomdp/lf_expr.h) are
// flat stack programs over constants, task parameters (by index into `params`), counters and the
// faced cell, positions and what the agent holds; effects and rules are small structs. The env
// binds the parameters to a task's values once, at construction, and then only walks these tables.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "oomdp/domain.h"
#include "oomdp/lf_expr.h"

namespace lfgen::oomdp {

// Largest grid side a declaration may ask for (cells, border excluded), most entities of one
// task and most counters: what the env's fixed-size episode state holds.
inline constexpr int kMaxDeclaredSide = 62;
inline constexpr int kMaxDeclaredEntities = 256;
inline constexpr int kMaxDeclaredCounters = 32;

// A cell's kind: 0 empty, 1 the grid's bounds (the border's class when it has one), 2 + i the
// i-th entity (an entity that occupies its cell; the others are not in cells, see
// DeclaredEntity::occupies).
inline constexpr int kKindEmpty = 0;
inline constexpr int kKindBorder = 1;

enum class EffectKind : std::uint8_t {
  kMoveForward,  // one cell along the heading, when that cell is empty
  kTurn,         // heading += amount (quarter turns, counter-clockwise)
  kRemoveFaced,  // the faced cell's entity is removed
  kSet,          // counters[index] = value
  kAdd,          // counters[index] += value (value negated for -=)
  kEvent,        // event `index` is raised when `value` holds (an empty value: always)
  kMoveAxis,     // one cell along axis direction `amount` (0 +x, 1 -x, 2 +y, 3 -y, 4 +z, 5 -z),
                 // when that cell is empty (inside the bounds, no occupying entity)
  kGrasp,        // when nothing is held: holds an instance of entity `index` on the agent's cell
  kRelease,      // lets go of what is held; it falls (3D, DeclaredEntity::falls) to a support
};

struct Effect {
  EffectKind kind = EffectKind::kSet;
  int index = 0;
  int amount = 0;
  Expr value;
};

// A rule of an action: when `when` holds (evaluated before any effect), its effects run in order.
// An action's first rule whose condition holds fires, and only it.
struct Rule {
  Expr when;
  std::vector<Effect> effects;
};

struct DeclaredAction {
  std::string name;
  std::vector<Rule> rules;
};

// Where an entity is drawn: any cell of the grid, the floor (the z = 0 layer of a 3D grid), or
// the floor with probability `floor_probability`, else a uniform layer (the floor included).
enum class Region : std::uint8_t { kAny, kFloor, kFloorOrLayer };

struct DeclaredEntity {
  std::string name;    // unique; faced() and beams name classes, positions and grasp name this
  std::string cls;     // a class of the domain; empty: none (e.g. a goal cell)
  Expr count;          // how many a task places (an integer expression of task parameters)
  int max = 64;        // the most a task may ask for
  std::string layout;  // its list's key in a fixed layout, e.g. "trees"
  std::string shape = "square";  // drawing: square or circle
  double color[3] = {0.5, 0.5, 0.5};
  // An occupying entity fills its cell: it blocks moves, stops beams, and is what faced() sees.
  // A non-occupying one (a "token": a cube the gripper carries, a goal cell) lies on a cell
  // with anything else but an occupying entity; occupying entities are listed first.
  bool occupies = true;
  Region region = Region::kAny;
  double floor_probability = 0.0;  // Region::kFloorOrLayer
  // Occupying: only cells whose removal keeps the other free cells connected, and leaves
  // another free cell in the region; `optional`: when no cell qualifies, it is left out.
  bool keeps_connected = false;
  bool optional = false;
  // Tokens: cells of these entities (indices, placed earlier or this one) are not drawn; when
  // no cell is left, the token goes on the first instance of entity `otherwise` (-1: none).
  std::vector<int> apart_from;
  int otherwise = -1;
  bool falls = false;  // a token released in a 3D grid falls until a support is below it
};

struct DeclaredCounter {
  std::string name;
  Expr init;     // from task parameters; empty: 0
  int max = 64;  // the most `init` may be for a task to build
};

struct DeclaredEvent {
  std::string name;
  std::string option;  // env option that sets its reward
  double reward = 0.0;
  bool source_tasks_only = false;
};

// How an achieved goal matches a desired goal, per component (a and d in metres, tol the
// tolerance in metres): equal |a - d| < tol; at_least a >= d - tol; at_most a <= d + tol; any.
enum class GoalMatch : std::uint8_t { kEqual, kAtLeast, kAtMost, kAny };

// A goal-conditioned goal (hindsight replay): the achieved and desired goals are vectors of
// expressions in cells, written into the observation in metres (cell_size), and the goal holds
// when every component matches, with `tolerance` cells.
struct GoalVectors {
  std::vector<Expr> achieved, desired;
  std::vector<GoalMatch> match;
  double tolerance = 0.5;
};

// An observation block, written in the order declared.
enum class ObsBlockKind : std::uint8_t { kBeams, kCounters, kPositions, kFlags };
struct ObsBlock {
  ObsBlockKind kind = ObsBlockKind::kBeams;
  std::vector<int> bodies;  // kPositions: -1 the agent, else an entity (its first instance)
  std::vector<Expr> flags;  // kFlags: 1 when the expression holds, else 0
};

struct LfDynamics {
  std::string file;  // where the declaration was read from (messages)
  // Grid: width x height (x depth) cells from two (three) parameters, each within [min_side,
  // max_side], inside a border of cells of class `border`, or inside bare bounds (empty
  // `border`): a move past them does nothing.
  std::vector<ParamRef> params;  // every parameter an expression names (ExprOp::kParam)
  int dims = 2;
  int width_param = 0, height_param = 0, depth_param = -1;
  int min_side = 1, max_side = kMaxDeclaredSide;
  std::string border;
  double cell_size = 0.0;  // metres per cell, for positions and goal vectors; 0: not given
  std::vector<DeclaredEntity> entities;  // in placement order
  // Placement: each entity on a uniform empty interior cell (sharing no edge with an entity when
  // `spaced`), redrawn up to `attempts` times until the free cells are connected and every
  // entity has a free neighbour (`connected`); then `fallback` ("packing": the densest layout,
  // as crafter_grid; "none": the task cannot be built). The agent on a uniform free cell.
  bool spaced = false;
  bool connected = false;
  int attempts = 1;
  bool packing_fallback = false;
  int headings = 4;
  // The agent's start: cells of these entities (tokens) are not drawn; when none is left, on
  // the first instance of `agent_otherwise` (-1: none).
  std::vector<int> agent_apart_from;
  int agent_otherwise = -1;
  std::vector<DeclaredCounter> counters;
  std::vector<DeclaredAction> actions;
  // Observation: its blocks in order, then the goal vectors (goal-conditioned declarations).
  // Beams: `beams` beams (0, 4 or 8) from the agent, beam 0 along the heading, then
  // counter-clockwise, one slot per class: slot s holds 1 - d / beam_range at the first occupied
  // cell when its kind is in beam_slots[s]. Counters: the counters of `observed_counters`.
  std::vector<ObsBlock> blocks;
  int beams = 0;
  double beam_range = 1.0;
  std::vector<std::uint64_t> beam_slots;  // per slot, the kinds it sees (bit k: kind k)
  std::vector<int> observed_counters;
  double counter_high = 64.0;
  // Goals: a predicate per goal of the domain (in the domain's goal order), checked after every
  // step; or, when goal_conditioned, the goal vectors of each (goal_vectors, same order).
  std::vector<std::string> goal_names;
  std::vector<Expr> goals;
  bool goal_conditioned = false;
  std::vector<GoalVectors> goal_vectors;
  bool terminates_on_goal = true;  // the step where the goal holds ends the episode
  // Rewards: the goal's when the goal holds, else the last raised event's, else the step's.
  std::string step_option = "step_reward", goal_option = "goal_reward";
  double step_reward = -1.0, goal_reward = 1.0;
  std::vector<DeclaredEvent> events;
  int max_steps = 100;
  std::string source;  // the declaration as written, as JSON text (spec_content_json)

  // The env options the declaration's env accepts: max_steps, the step and goal rewards' and
  // one per rewarded event (docs/lf_dynamics.md, "rewards").
  std::vector<std::string> option_names() const;
  // The first entity of class `cls`, -1 when none.
  int entity_of(const std::string& cls) const;
  // The entity named `name`, -1 when none.
  int entity_named(const std::string& name) const;
  // The cell kinds of the occupying entities of class `cls` (bit 2 + i), 0 when none.
  std::uint64_t kinds_of_class(const std::string& cls) const;
};

}  // namespace lfgen::oomdp
