// crafter_grid: the crafter domain's LF env, a gridworld (DOMAINS.md, "Crafter domain", LF).
//
// The arena is an interior of width x height cells (integers in [2, 30]) inside a border of
// wall cells; trees, rocks and crafting tables occupy one cell each. The agent stands on a free
// cell facing one of 4 headings; "in front" is the adjacent cell it faces.
//   forward  moves one cell if that cell is free (an item or the wall blocks it, no penalty)
//   left / right  quarter turns
//   break / craft  act on the cell in front (crafter.h)
// Observation (35 floats): 8 beams at 45-degree steps, beam 0 along the heading, then
// counter-clockwise; beam i walks the grid by its step (dx, dy) in {-1, 0, 1}^2, and at the k-th
// cell it reaches, d = k * |(dx, dy)| (1 or sqrt 2 per step); it stops at the first item or wall
// cell. max_range = 23 cells (5.7 m / 0.25 m). Then wood, stone, stone_axe.
//
// Placement (every draw from the episode's seed): items one after another (trees, rocks,
// tables), each uniform over the interior cells that are free and share no edge with an item;
// the layout is kept only if every free cell can be reached from every other and every item has
// a free neighbour (so every item is reachable); the agent then starts on a uniform free cell
// with a uniform heading. After 64 failed layouts (tight arenas) the env falls back to a fixed
// packing: when the items fit ceil(width / 2) * ceil(height / 2), the reference packing, on the
// cells with even (x, y) (0-based) in row-major order; otherwise the first cells of the
// largest packing (grid_packing.h), in its order.
// Buildable tasks: exactly those whose items can be placed under these rules, i.e. at most
// max_grid_packing(width, height).capacity items (4 x 4: 5, 6 x 6: 12, 12 x 12: 36 or more);
// any other task is refused when the env is built.
//
// Options: crafter.h's shared table (max_steps default 100). Episode state is a fixed-size
// grid; reset() and step() allocate nothing.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>

#include "base/random.h"
#include "domains/crafter/crafter.h"
#include "env/env.h"
#include "env/grid_packing.h"
#include "env/registry.h"

namespace lfgen::domains::crafter {

// The packing (src/env/grid_packing.h) is shared with the declared_grid env.
using env::GridPacking;
using env::kMaxPackingNarrowSide;
using env::max_grid_packing;
using env::reference_packing_capacity;

class GridEnv final : public env::Env {
 public:
  static constexpr const char* kName = "crafter_grid";
  static constexpr int kBeams = 8;
  static constexpr int kObsSize = kBeams * kSlotsPerBeam + kInventorySize;  // 35
  static constexpr double kMaxRange = 23.0;                                 // cells
  static constexpr int kMaxSide = 30;           // largest interior width / height
  static constexpr int kStride = kMaxSide + 2;  // grid row length, border included
  static constexpr SizeLimits kSizeLimits{2, kMaxSide, true, "cells"};

  // Registry entry: name, doc, options, make, can_build.
  static env::EnvInfo info();

  // `options` resolved (every declared option present). Throws lfgen::Error when the task's
  // items do not fit or the layout is invalid.
  GridEnv(const CrafterTask& task, const std::map<std::string, double>& options, const Json& layout,
          env::TaskRole role = env::TaskRole::kTarget);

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
  struct Item {
    Kind kind;
    int x, y;  // 0-based interior cell
  };
  struct Layout {
    int n = 0;
    std::array<Item, kMaxItems> items{};
    int ax = 0, ay = 0, heading = 0;
  };

  static int cell(int x, int y) { return (y + 1) * kStride + (x + 1); }  // interior -> grid
  Layout parse_layout(const Json& j) const;
  void clear_interior();
  void apply(const Layout& layout);
  bool place_random(Rng& rng);
  void place_fallback(Rng& rng);
  void place_agent(Rng& rng);
  bool reachable();
  void cast_beams();
  void write_obs(std::span<float> obs);
  int front() const;
  Json items_json(Kind kind) const;

  // Constant after construction.
  CrafterTask task_;
  Rewards rewards_;
  int max_steps_ = 100;
  int w_ = 0, h_ = 0;
  bool fixed_ = false;
  Layout fixed_layout_;
  // The largest packing, when the task has more items than the reference packing holds.
  const GridPacking* packing_ = nullptr;
  env::Space obs_space_, act_space_;
  std::array<std::array<float, 2 * kStride>, 2> prox_{};  // [diagonal][k]: 1 - d / max_range

  // Episode state.
  std::array<std::uint8_t, kStride * kStride> grid_{};  // Kind per cell
  int ax_ = 0, ay_ = 0, heading_ = 0;                   // grid cell (border included), 0..3
  Inventory inv_;
  int steps_ = 0;
  bool done_ = true;
  // Beams by absolute direction (0 = +x, counter-clockwise in 45-degree steps), valid while
  // the grid and position are unchanged: what each hits, its proximity, its cell.
  std::array<Kind, 8> beam_kind_{};
  std::array<float, 8> beam_prox_{};
  std::array<int, 8> beam_cell_{};
  bool beams_valid_ = false;
  // Scratch for placement and reachability (fixed size).
  std::array<std::int16_t, kStride * kStride> scratch_{};
  std::array<std::uint8_t, kStride * kStride> seen_{};
};

}  // namespace lfgen::domains::crafter
