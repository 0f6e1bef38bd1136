// crafter_turtlebot: the crafter domain's HF env, a kinematic TurtleBot in a walled arena
// (DOMAINS.md, "Crafter domain", HF). No physics engine, as in the reference implementation.
//
// The arena is [0, width] x [0, height] metres (width, height in [0.5, 10]); trees, rocks and
// crafting tables are 0.3 m axis-aligned squares (closed); the robot is a point with a heading.
//   forward  moves 0.25 m along the heading; a move whose segment would cross an item's square
//            does not happen (reward as usual), one that would leave the arena does not happen
//            and costs wall_penalty (-10) instead of step_reward
//   left / right  turn by pi/9 (20 degrees)
//   break / craft  act on the item "in front": the one whose centre is within `reach` (0.45 m)
//            and within pi/9 of the heading, the nearest if several
// Headings are kept as heading0 + k * pi/9 (k = 0..17) with heading0 the episode's initial
// heading, so that turning accumulates no rounding.
//
// Observation (83 floats): 20 beams at pi/10 steps, beam 0 along the heading, then
// counter-clockwise, each intersected exactly with the 4 wall segments and the item squares
// (slab test, no ray marching); the first hit at distance d < max_range = 5.7 m gives
// 1 - d / 5.7 (computed in double, stored as float). Then wood, stone, stone_axe.
//
// Placement (uniform, by rejection, every draw from the episode's seed): item centres uniform
// in [0.2, width - 0.2] x [0.2, height - 0.2], each at least 0.45 m from the others (up to 256
// tries an item), then the robot uniform in the arena at least 0.4 m from every centre (256
// tries), heading uniform in [0, 2 pi); up to 64 layouts are tried. Tight arenas where that
// fails fall back to the reference packing: centres on the lattice 0.2 + 0.45 * i (row-major),
// the robot at a uniform point of a 0.05 m grid that keeps 0.4 m from them. Buildable tasks:
// those whose items fit that packing with room for the robot; any other task is refused when
// the env is built.
//
// Options: crafter.h's shared table (max_steps default 600), plus wall_penalty (-10) and reach
// (0.45 m). Episode state is fixed-size; reset() and step() allocate nothing.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>

#include "base/random.h"
#include "domains/crafter/crafter.h"
#include "env/env.h"
#include "env/registry.h"

namespace lfgen::domains::crafter {

class TurtlebotEnv final : public env::Env {
 public:
  static constexpr const char* kName = "crafter_turtlebot";
  static constexpr int kBeams = 20;
  static constexpr int kObsSize = kBeams * kSlotsPerBeam + kInventorySize;  // 83
  static constexpr double kMaxRange = 5.7;                                  // m
  static constexpr double kItemHalf = 0.15;    // m, half the side of an item's square
  static constexpr double kStepLength = 0.25;  // m per forward step
  static constexpr double kItemGap = 0.45;     // m between item centres, at least
  static constexpr double kWallGap = 0.2;      // m from an item centre to the walls, at least
  static constexpr double kRobotGap = 0.4;     // m from the robot to an item centre, at least
  static constexpr int kAngles = 180;          // headings are multiples of pi/90 from heading0
  static constexpr int kTurnStep = 10;         // pi/9 = 10 * pi/90
  static constexpr int kBeamStep = 9;          // pi/10 = 9 * pi/90
  static constexpr SizeLimits kSizeLimits{0.5, 10.0, false, "m"};

  static env::EnvInfo info();

  TurtlebotEnv(const CrafterTask& task, const std::map<std::string, double>& options,
               const Json& layout, env::TaskRole role = env::TaskRole::kTarget);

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

 private:
  struct Layout {
    int n = 0;
    std::array<Kind, kMaxItems> kind{};
    std::array<double, kMaxItems> cx{}, cy{};
    double x = 0, y = 0, heading = 0;
  };

  Layout parse_layout(const Json& j) const;
  void apply(const Layout& l);
  bool place_random(Rng& rng, Layout* l) const;
  void place_fallback(Rng& rng, Layout* l) const;
  void set_heading0(double heading0);
  // Nearest hit along angle index m: distance and kind (kEmpty: none).
  void cast(int m, double* dist, Kind* kind) const;
  void cast_beams();
  void write_obs(std::span<float> obs);
  int in_front() const;  // index of the item in front, -1 when none
  double heading() const;

  // Constant after construction.
  CrafterTask task_;
  Rewards rewards_;
  int max_steps_ = 600;
  double w_ = 0, h_ = 0;
  double reach_ = 0.45;
  bool fixed_ = false;
  Layout fixed_layout_;
  int lattice_slots_ = 0;      // reference packing: slots that fit
  long long robot_spots_ = 0;  // reference packing: 0.05 m grid points free for the robot
  env::Space obs_space_, act_space_;

  // Episode state.
  int n_ = 0;  // items still standing, stored compactly (a break swaps the last one in)
  std::array<Kind, kMaxItems> kind_{};
  std::array<double, kMaxItems> cx_{}, cy_{};
  double x_ = 0, y_ = 0, heading0_ = 0;
  int turn_ = 0;  // heading = heading0 + turn * pi/9, turn in 0..17
  std::array<double, kAngles> cos_{}, sin_{}, inv_cos_{}, inv_sin_{};  // of heading0 + m pi/90
  Inventory inv_;
  int steps_ = 0;
  bool done_ = true;
  // Beams of the current pose (beam i along heading + i pi/10): first hit and its distance
  // (kept also beyond max_range), valid while the pose and the items are unchanged.
  std::array<Kind, kBeams> beam_kind_{};
  std::array<double, kBeams> beam_dist_{};
  bool beams_valid_ = false;
};

}  // namespace lfgen::domains::crafter
