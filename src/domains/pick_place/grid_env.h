// pick_place_grid: the pick-and-place domain's LF env, a 3D gridworld (DOMAINS.md,
// "Pick-and-place domain", LF).
//
// The workspace is length x width x height cells (x, y, z; integers 1..8 each; one cell is
// 0.05 m); cell (x, y, z) has 0-based indices, z = 0 is the floor. The effector is a cell; the
// cube (the object) and, in a 2-object task, the distractor are cells; the target is a cell.
//   actions (Discrete(7)): 0 +x, 1 -x, 2 +y, 3 -y, 4 +z, 5 -z, 6 toggle the gripper
//   a move        goes one cell; a move past the workspace's bounds or into the distractor's
//                 cell does nothing; a held cube moves with the effector (it is in its cell)
//   toggle        open -> closed, and closing on the cube's cell grasps it (held);
//                 closed -> open, and a held cube is released: it falls straight down to the
//                 floor, or onto the distractor when that is below it
// The distractor never moves and blocks its cell: the effector cannot enter it, the cube cannot
// be in it, the target is never drawn on it.
//
// Observation (17 floats, positions in metres = cell index * 0.05, so a value means the same
// whatever the workspace's size; bounds [0, 0.35] for positions and goals, [0, 1] for the
// flags):
//   [0, 3)    effector x, y, z
//   [3, 6)    cube x, y, z
//   [6, 9)    target x, y, z
//   9         gripper closed (0/1)
//   10        cube held (0/1)
//   [11, 14)  achieved goal
//   [14, 17)  desired goal
// The distractor is not observed (it only blocks). The goals come last, after the state, as in
// panda_pick_place (whose goals follow panda-gym's 19 values): relabelling the desired goal
// (hindsight replay) rewrites only [14, 17), never the state before it.
//
// A goal-conditioned env (env/goal_env.h). Goals (achieved goal; desired goal; holds when),
// cell-wise, as panda_env.h's with one cell for its 5 cm:
//   reach           effector; cube; the same cell
//   pick            (cube x, cube y, cube z while held, else 0); the cube's start one cell up
//                   (start x, start y, 0.05); achieved z >= desired z. As HF's (the cube's
//                   start + 5 cm, a_z >= d_z) but only a held cube counts: a cube resting on
//                   the distractor is one cell up and not picked
//   pick_and_place  cube; target; the same cell (held or not)
// Cells compare with half a cell of tolerance (|a - d| < 0.025 m per axis; pick: a_z >= d_z -
// 0.025 m), so compute_reward() and is_success() are exact on goals made of cells. A pick goal
// relabelled to an achieved z of 0 holds everywhere, as HF's relabelled table height does.
// Reward: step_reward (-1) a step, goal_reward (+1000) at the step that reaches the goal, which
// terminates the episode (terminates_on_success(): a hindsight agent stops bootstrapping at a
// relabelled success too); truncated at max_steps (50). step() returns compute_reward() and
// is_success() of the goals it wrote.
//
// Placement (every draw from the episode's seed, in this order; a re-implementation must make
// the same draws to give the same episodes):
//   1. distractor (2-object tasks, when a cell qualifies): rng.below(count) picks one of the
//      floor cells whose removal leaves the rest of the workspace connected (so every cell stays
//      within the effector's reach), in ascending index order (index = x + nx * (y + ny * z)).
//   2. cube: a uniform floor cell other than the distractor's (draw_except below).
//   3. target: u = rng.uniform(); its layer is the floor when u < 0.3, else z = rng.below(nz)
//      (drawn only then; it may be 0 too: as the HF target, on the table with probability 0.3,
//      else uniform over the heights). On the floor: a uniform floor cell that is neither the
//      distractor's nor the cube's (draw_except); the cube's cell, with no draw, when no other
//      floor cell is left (as HF, where a table target on so small a floor is within 5 cm of the
//      cube). Above the floor: cell (rng.below(nx * ny) on that layer), no exclusion needed.
//   4. effector: a uniform cell of the whole workspace that is neither the distractor's nor the
//      cube's (draw_except); the cube's cell, with no draw, when no other is left (a 1-cell
//      workspace).
// draw_except(n, skip): k = rng.below(n - |skip|), then for each skipped index s in ascending
// order, k += (k >= s). Gripper open, nothing held. A 2-object task whose floor has a single
// cell (length = width = 1) has no cell for the distractor: it builds, and the distractor is left
// out (it would block nothing the effector can reach; docs/user-guide.md lists it among the
// differences from DOMAINS.md).
//
// Held start (set_held_start(p), training episodes only: env/env.h; the LF twin of
// panda_env.h's): with probability p (a draw from its own stream of the episode's seed, so the
// placement's draws above are unchanged) the cube starts held in the effector's cell, the
// gripper closed, instead of on its floor cell; the distractor, the target and the effector
// are drawn as always. The agent keeps it by not toggling: a toggle releases it, and it falls.
// A pick goal is then one cell above the floor under the effector, which holds while the cube
// is held off the floor. Only random layouts draw held starts.
//
// Fixed layouts (EnvOptions.layout, the form of Env::layout_json()):
//   {"effector": [x, y, z], "object": [x, y, 0] or "held", "target": [x, y, z],
//    "distractor": [x, y, 0] or null}
// "held": the cube in the effector's cell and the gripper closed (layout_json() writes it while
// the cube is held, so a held start or any held state replays; state_json() keeps its cell).
// "distractor" is required (a floor cell) in a 2-object task with more than one floor cell and
// must be null or absent otherwise; no two of effector, cube, target may be on the distractor.
//
// Options: max_steps (50), step_reward (-1), goal_reward (1000). Episode state is a few cells:
// reset() and step() allocate nothing.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>

#include "base/random.h"
#include "domains/pick_place/pick_place.h"
#include "env/goal_env.h"
#include "env/registry.h"

namespace lfgen::domains::pick_place {

class GridEnv final : public env::GoalEnv {
 public:
  static constexpr const char* kName = "pick_place_grid";
  static constexpr int kObsSize = 17;
  // Observation offsets.
  static constexpr int kEffectorPos = 0, kObjectPos = 3, kTargetPos = 6, kClosed = 9, kHeld = 10,
                       kAchieved = 11, kDesired = 14, kGoalSize = 3;
  static constexpr double kFloorTargetProbability = 0.3;  // DOMAINS.md, as panda-gym's
  static constexpr int kNumActions = 7;
  static constexpr int kMaxSide = 8;  // cells per axis
  static constexpr SizeLimits kSizeLimits{1, kMaxSide, true, "cells"};
  enum Action : int { kPlusX, kMinusX, kPlusY, kMinusY, kPlusZ, kMinusZ, kToggle };

  // Registry entry: name, doc, options, make, can_build, goal_holds_at_reset.
  static env::EnvInfo info();

  // Whether the goal holds at every reset: reach and pick_and_place when the workspace leaves a
  // single cell free of the distractor, where the effector, the cube and the target all start
  // on that cell (placement steps 3-4 below). The curriculum's task space leaves such a task
  // out. pick never (its desired height is above the cube's start).
  bool goal_holds_at_every_reset() const;

  // `options` resolved (every declared option present). Throws lfgen::Error on a bad layout.
  GridEnv(const PickPlaceTask& task, const std::map<std::string, double>& options,
          const Json& layout);

  const env::Space& observation_space() const override { return obs_space_; }
  const env::Space& action_space() const override { return act_space_; }
  void reset(std::uint64_t seed, std::span<float> obs) override;
  env::StepResult step(std::span<const float> action, std::span<float> obs) override;
  int episode_steps() const override { return steps_; }
  int max_episode_steps() const override { return max_steps_; }
  Json state_json() const override;
  Json layout_json() const override;
  void draw(env::Canvas& canvas, bool beams) const override;
  env::WorldBox world_box() const override { return views().world_box(); }

  env::GoalLayout goal_layout() const override { return {kAchieved, kDesired, kGoalSize}; }
  float compute_reward(std::span<const float> achieved,
                       std::span<const float> desired) const override;
  bool is_success(std::span<const float> achieved, std::span<const float> desired) const override;
  bool terminates_on_success() const override { return true; }
  bool has_held_start() const override { return true; }
  // Throws lfgen::Error when `probability` is outside [0, 1].
  void set_held_start(double probability) override;

 private:
  struct Cell {
    int x = 0, y = 0, z = 0;
    bool operator==(const Cell&) const = default;
  };
  struct Layout {
    Cell effector, object, target, distractor;
    bool has_distractor = false;
    bool held = false;  // "object": "held": in the effector's cell, the gripper closed
  };

  int index(const Cell& c) const { return c.x + nx_ * (c.y + ny_ * c.z); }
  Cell cell(int i) const { return {i % nx_, (i / nx_) % ny_, i / (nx_ * ny_)}; }
  bool inside(const Cell& c) const {
    return c.x >= 0 && c.x < nx_ && c.y >= 0 && c.y < ny_ && c.z >= 0 && c.z < nz_;
  }
  bool blocked(const Cell& c) const { return has_distractor_ && c == distractor_; }
  // A uniform index in [0, n) that is none of `skip` (ascending, each < n, at most 2 of them).
  static int draw_except(Rng& rng, int n, const int* skip, int skips);
  void write_obs(std::span<float> obs) const;
  Layout parse_layout(const Json& j) const;
  void find_distractor_cells();
  TwoViews views() const;

  // Constant after construction.
  PickPlaceTask task_;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  int max_steps_ = 50;
  float step_reward_ = -1.0F, goal_reward_ = 1000.0F;
  env::Space obs_space_, act_space_;
  bool fixed_ = false;
  Layout fixed_layout_;
  double held_start_ = 0.0;  // set_held_start's probability
  // Floor cells where a distractor leaves the rest connected (ascending indices).
  std::array<std::int16_t, kMaxSide * kMaxSide> distractor_cells_{};
  int num_distractor_cells_ = 0;

  // Episode state.
  Cell effector_, object_, target_, distractor_;
  Cell start_;  // the cube's cell at reset (pick's desired goal is one cell above it)
  bool has_distractor_ = false;
  bool closed_ = false, held_ = false;
  int steps_ = 0;
  bool done_ = true;
};

}  // namespace lfgen::domains::pick_place
