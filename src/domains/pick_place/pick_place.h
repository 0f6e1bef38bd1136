// The pick-and-place domain (DOMAINS.md, "Pick-and-place domain"): pick a cube and place it at
// a target. Two envs serve it:
//   pick_place_grid   (LF, grid_env.h)   a 3D gridworld of 5 cm cells, 7 discrete actions
//   panda_pick_place  (HF, panda_env.h)  a Franka Panda arm in MuJoCo, 4 continuous actions
// This header holds what both share: the task as the envs read it, the goals, the option
// helpers, and the two-view drawing (top and side) that `lfgen render` shows.
//
// Tasks are read by class, never by object name: the workspace is the one object of class
// `wall` (length along x, width along y, height along z: the box in which the object and the
// target are drawn), and the number of cubes is the total of `object.count` over all objects of
// class `object` (1 or 2; the first cube is the one to place, the second a distractor).
//   | parameter          | LF (cells of 0.05 m) | HF (metres)   |
//   | wall.length/width/height | integers 1..8  | [0.05, 0.4]   |
//   | object.count (total)     | 1 or 2         | 1 or 2        |
// These are the spec's ranges; any task inside them builds in its fidelity, and anything else
// is refused with an lfgen::Error naming the parameter and the valid range.
//
// Goals (DOMAINS.md), per fidelity in the env headers:
//   reach           the effector at the cube (LF: in its cell; HF: within 5 cm)
//   pick            the cube held and lifted (LF: held, >= 1 cell above the floor; HF: its
//                   centre >= 5 cm above where it started)
//   pick_and_place  the cube at the target (LF: in the target's cell; HF: within 5 cm)
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "base/enum_table.h"
#include "env/env.h"
#include "env/registry.h"
#include "oomdp/task.h"

namespace lfgen::env {
class Canvas;
struct Color;
}  // namespace lfgen::env

namespace lfgen::domains::pick_place {

// One LF cell is this many metres (the spec's discretization X), so HF = 0.05 * LF.
inline constexpr double kCellSize = 0.05;
inline constexpr int kMaxObjects = 2;

enum class Goal { kReach, kPick, kPickAndPlace };
inline constexpr EnumTable<Goal, 3> kGoals{
    "pick-and-place goal",
    {{{Goal::kReach, "reach"}, {Goal::kPick, "pick"}, {Goal::kPickAndPlace, "pick_and_place"}}}};
constexpr const auto& table_of(Goal) {
  return kGoals;
}
// Throws lfgen::Error naming `env` and the known goals.
Goal parse_goal(const std::string& goal, const std::string& env);
inline const char* goal_name(Goal g) {
  return kGoals.name(g);
}

// The workspace sizes a fidelity accepts: [lo, hi], integral or not, in `unit`.
struct SizeLimits {
  double lo, hi;
  bool integral;
  const char* unit;
};

// A pick-and-place task as both envs read it.
struct PickPlaceTask {
  Goal goal = Goal::kPickAndPlace;
  double length = 0.0, width = 0.0, height = 0.0;  // cells (LF) or metres (HF)
  int objects = 1;                                 // 1, or 2 with a distractor
};

// Reads `task` by class. Throws lfgen::Error naming the problem (no or several wall objects, an
// unknown class, parameter or goal, a size outside `limits`, an object count other than 1 or 2).
PickPlaceTask read_task(const oomdp::Task& task, const SizeLimits& limits, const std::string& env);

// Option helpers. max_steps: an integer in 1..1e9; a reward option: a finite number.
int read_max_steps(const std::map<std::string, double>& options, const std::string& env);
float read_reward(const std::map<std::string, double>& options, const char* key,
                  const std::string& env);

// Held starts (env::Env::set_held_start), as both envs take and draw them. check_held_start
// returns `probability`, or throws lfgen::Error naming `env` when it is outside [0, 1].
// held_start_drawn: whether the episode of `seed` starts held, a draw from a stream of the seed
// of its own, so the layout's draws are the same with or without held starts (0: never, and
// nothing drawn).
double check_held_start(double probability, const char* env);
bool held_start_drawn(std::uint64_t seed, double probability);

// step()'s preconditions, shared by both envs: the episode is running and `action` is one
// member of `space` (Discrete: one integral index; Box: flat_size finite floats inside the
// bounds); else lfgen::Error naming `env`. Allocates nothing when they hold.
void check_step(const char* env, bool done, const env::Space& space, std::span<const float> action);

// Two orthographic views of a box-shaped scene, side by side in one picture: the top view
// (x right, y up) on the left, the side view (x right, z up) on the right, `gap` apart. Scene
// coordinates are the env's own (cells or metres); world_box() is what the canvas must show.
struct TwoViews {
  double x0, x1, y0, y1, z0, z1;  // the scene's bounds
  double gap;                     // between the views, in scene units

  env::WorldBox world_box() const;
  // The side view's horizontal offset: scene x maps to x + side_dx() there.
  double side_dx() const { return (x1 - x0) + gap; }
  // An axis-aligned box with centre (cx, cy, cz) and half sizes (hx, hy, hz), in both views.
  void fill_box(env::Canvas& c, double cx, double cy, double cz, double hx, double hy, double hz,
                const env::Color& color) const;
  void stroke_box(env::Canvas& c, double cx, double cy, double cz, double hx, double hy, double hz,
                  const env::Color& color, double line_px = 1.0) const;
  // A disc of radius r at (cx, cy, cz), in both views.
  void fill_disc(env::Canvas& c, double cx, double cy, double cz, double r,
                 const env::Color& color) const;
  // A segment between two scene points, in both views.
  void line(env::Canvas& c, const double a[3], const double b[3], const env::Color& color,
            double line_px = 1.0) const;
  // "top" and "side" captions above the views.
  void captions(env::Canvas& c) const;
};

// Registers pick_place_grid and panda_pick_place.
void register_envs(env::Registry& registry);

}  // namespace lfgen::domains::pick_place
