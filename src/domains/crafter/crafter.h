// The crafter domain (DOMAINS.md, "Crafter domain"): collect 2 wood and 1 stone, then craft a
// stone axe at the crafting table. Two envs serve it:
//   crafter_grid       (LF, grid_env.h)       a gridworld, lengths in cells
//   crafter_turtlebot  (HF, turtlebot_env.h)  a kinematic TurtleBot in a walled arena, metres
// This header holds what both share, so that a curriculum's schema means the same in both:
// actions, the observation layout, the task as the envs read it, rewards and the inventory
// rules (break, craft, goals).
//
// Tasks are read by class, never by object name: the arena is the one object of class `wall`
// (width, height), the item counts are the totals of `tree.count`, `rock.count` and
// `crafting_table.count` over all objects of those classes, and the starting inventory is the
// one object of class `agent` (wood, stone; 0 when there is none).
//
// Observation (B beams, B = 8 in LF, 20 in HF): for beam b (beam 0 along the heading, the
// others counter-clockwise), floats [4b, 4b + 4) are the slots (wall, tree, rock,
// crafting_table); the slot of the class the beam hits first holds 1 - d / max_range, the
// others 0 (all 0 when nothing is hit within max_range). Then wood, stone, stone_axe as counts.
//
// Rewards. Each step's reward is exactly one of (first that applies):
//   goal_reward  (+1000)  the step reached the task's goal (the episode terminates)
//   break_bonus  (+50)    a useful break in a source task (EnvOptions::role): one of the first
//                         min(2, trees) trees or the first min(1, rocks) rocks broken
//   wall_penalty (-10)    HF only: a forward move into the arena's wall (it does not happen)
//   step_reward  (-1)     otherwise
// Whether a task is a source task is EnvOptions::role (default kTarget: +1000 and -1 only, as
// in the paper); run directories record it as options.source_task (env::options_json).
//
// Goals (checked after every step):
//   navigate  the agent faces a non-wall object ("in front", per fidelity)
//   break     wood >= min(2, trees) and stone >= min(1, rocks) (trees, rocks: the task's counts)
//   craft     a stone axe was crafted in this episode
// Craft: facing a crafting table with wood >= 2 and stone >= 1 makes a stone axe and consumes
// 2 wood and 1 stone (otherwise nothing happens). Break: the tree or rock in front is removed
// and gives +1 wood or +1 stone (nothing happens when there is none).
//
// Options shared by both envs (the spec's `env: {lf: {...}, hf: {...}}`):
//   | option       | LF  | HF  | meaning                                    |
//   | max_steps    | 100 | 600 | episode limit (truncation)                 |
//   | step_reward  | -1  | -1  | reward of an ordinary step                 |
//   | goal_reward  | 1000| 1000| reward of the step that reaches the goal   |
//   | break_bonus  | 50  | 50  | reward of a useful break, source tasks only|
// HF only: wall_penalty (-10), reach (0.45 m). An option not in the table is refused.
//
// Fixed layouts (EnvOptions.layout, the form of Env::layout_json()):
//   {"agent": {"x": X, "y": Y, "heading": H},
//    "trees": [[x, y], ...], "rocks": [[x, y], ...], "tables": [[x, y], ...]}
// LF: 0-based interior cells (x in [0, width), y in [0, height), y upwards), heading 0..3 in
// quarter turns counter-clockwise from +x (0 east, 1 north, 2 west, 3 south). HF: metres, the
// item centres and the robot's position, heading in radians from +x. The lists must hold as
// many items as the task says; every episode then starts from this layout.
#pragma once

#include <algorithm>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "base/enum_table.h"
#include "base/json.h"
#include "env/registry.h"
#include "oomdp/task.h"

namespace lfgen::domains::crafter {

// Actions (Discrete(5)).
enum Action : int { kForward = 0, kTurnLeft = 1, kTurnRight = 2, kBreak = 3, kCraft = 4 };
inline constexpr int kNumActions = 5;

// What a cell holds / a beam hits. Observation slot = kind - 1.
enum class Kind : std::uint8_t { kEmpty = 0, kWall = 1, kTree = 2, kRock = 3, kTable = 4 };
inline constexpr int kSlotsPerBeam = 4;   // wall, tree, rock, crafting_table
inline constexpr int kInventorySize = 3;  // wood, stone, stone_axe
// Upper bound declared for the inventory counts in the observation space (the same for every
// task, so that one network serves a whole fidelity).
inline constexpr float kInventoryHigh = 64.0F;

// Limits of the task values the envs accept (the spec's ranges lie well inside them).
inline constexpr int kMaxTrees = 16;
inline constexpr int kMaxRocks = 16;
inline constexpr int kMaxTables = 4;
inline constexpr int kMaxItems = kMaxTrees + kMaxRocks + kMaxTables;
inline constexpr int kMaxStartWood = 16;
inline constexpr int kMaxStartStone = 16;
// Longest episode (option max_steps): an agent may keep a whole episode in memory (REINFORCE
// does, 83 floats a step in HF), so the limit keeps that within a few hundred MB a batch.
inline constexpr int kMaxEpisodeSteps = 100000;

enum class Goal { kNavigate, kBreak, kCraft };
inline constexpr EnumTable<Goal, 3> kGoals{
    "crafter goal",
    {{{Goal::kNavigate, "navigate"}, {Goal::kBreak, "break"}, {Goal::kCraft, "craft"}}}};
constexpr const auto& table_of(Goal) {
  return kGoals;
}
// Throws lfgen::Error naming the known goals.
inline Goal parse_goal(const std::string& goal) {
  return kGoals.parse(goal);
}
inline const char* goal_name(Goal g) {
  return kGoals.name(g);
}

// A crafter task as both envs read it.
struct CrafterTask {
  Goal goal = Goal::kCraft;
  double width = 0.0, height = 0.0;  // cells (LF) or metres (HF)
  int trees = 0, rocks = 0, tables = 0;
  int wood = 0, stone = 0;  // starting inventory
  int items() const { return trees + rocks + tables; }
  int wood_needed() const { return std::min(2, trees); }
  int stone_needed() const { return std::min(1, rocks); }
};

// The arena sizes a fidelity accepts: [lo, hi], integral or not, in `unit`.
struct SizeLimits {
  double lo, hi;
  bool integral;
  const char* unit;
};

// Reads `task` by class. Throws lfgen::Error naming the problem (no wall object, an unknown
// class or goal, a value out of the env's limits or not an integer where one is needed).
CrafterTask read_task(const oomdp::Task& task, const SizeLimits& limits, const std::string& env);

// Reward options, resolved.
struct Rewards {
  float step = -1.0F;
  float goal = 1000.0F;
  float break_bonus = 50.0F;
  float wall = -10.0F;
  bool source_task = false;
};
// Reads the shared reward options (and wall_penalty where present) from resolved options.
Rewards read_rewards(const std::map<std::string, double>& options, env::TaskRole role,
                     const std::string& env);
// max_steps, checked to be an integer >= 1.
int read_max_steps(const std::map<std::string, double>& options, const std::string& env);
// step()'s preconditions, shared by both envs: the episode is running and `action` is one
// member of `space`; else lfgen::Error naming `env`. Allocates nothing when they hold.
void check_step(const char* env, bool done, const env::Space& space, std::span<const float> action);
// The shared option table with a fidelity's max_steps default.
std::vector<env::OptionInfo> shared_options(int max_steps);

// The inventory and the break / craft / goal rules, the same in both fidelities.
struct Inventory {
  int wood = 0, stone = 0, axe = 0;
  int trees_broken = 0, rocks_broken = 0;
  bool crafted = false;

  void reset(const CrafterTask& t) { *this = Inventory{t.wood, t.stone, 0, 0, 0, false}; }
  // A tree or rock was broken: counts it and says whether it was a useful break.
  bool on_break(Kind kind, const CrafterTask& t) {
    if (kind == Kind::kTree) {
      ++wood;
      return ++trees_broken <= t.wood_needed();
    }
    ++stone;
    return ++rocks_broken <= t.stone_needed();
  }
  // Facing a table: crafts when the inventory allows. Returns whether an axe was made.
  bool craft() {
    if (wood < 2 || stone < 1) return false;
    wood -= 2;
    stone -= 1;
    ++axe;
    crafted = true;
    return true;
  }
  bool goal_met(const CrafterTask& t, bool facing_item) const {
    switch (t.goal) {
      case Goal::kNavigate:
        return facing_item;
      case Goal::kBreak:
        return wood >= t.wood_needed() && stone >= t.stone_needed();
      case Goal::kCraft:
        return crafted;
    }
    return false;
  }
  void write(float* out) const {
    out[0] = static_cast<float>(wood);
    out[1] = static_cast<float>(stone);
    out[2] = static_cast<float>(axe);
  }
  Json to_json() const;
};

// Layout lists by kind: "trees", "rocks", "tables".
const char* layout_key(Kind kind);

// Registers crafter_grid and crafter_turtlebot.
void register_envs(env::Registry& registry);

}  // namespace lfgen::domains::crafter
