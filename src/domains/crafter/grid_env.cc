#include "domains/crafter/grid_env.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/json_parse.h"
#include "base/quote.h"
#include "env/canvas.h"
#include "env/grid_flood.h"

namespace lfgen::domains::crafter {
namespace {

// The 8 absolute directions, 45 degrees apart, counter-clockwise from +x.
constexpr int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr int kOffset[8] = {1,  1 + GridEnv::kStride,  GridEnv::kStride,  -1 + GridEnv::kStride,
                            -1, -1 - GridEnv::kStride, -GridEnv::kStride, 1 - GridEnv::kStride};
constexpr int kEdge[4] = {1, GridEnv::kStride, -1, -GridEnv::kStride};

// An arena whose narrower side exceeds what max_grid_packing computes holds kMaxItems in its
// reference packing, so the constructor never asks for its packing.
constexpr int kWideSide = kMaxPackingNarrowSide + 1;
static_assert(kMaxItems <= ((kWideSide + 1) / 2) * ((kWideSide + 1) / 2));

bool is_item(std::uint8_t k) {
  return k >= static_cast<std::uint8_t>(Kind::kTree);
}

// An integer of the layout; cells lie in 0..29, headings in 0..3, and larger magnitudes are
// refused here, before the cast (the callers name the valid range of what they read).
int json_int(const Json& j, const std::string& what) {
  if (!j.is_number() || !std::isfinite(j.get<double>()) ||
      std::floor(j.get<double>()) != j.get<double>() || std::fabs(j.get<double>()) > 1e6) {
    throw Error("crafter_grid layout: " + what + " must be an integer (a cell), got " +
                json_excerpt(j));
  }
  return static_cast<int>(j.get<double>());
}

}  // namespace

env::EnvInfo GridEnv::info() {
  env::EnvInfo i;
  i.name = kName;
  i.doc = "crafter LF: gridworld, 8 beams (35 floats), 5 actions; see grid_env.h";
  i.options = shared_options(100);
  const env::EnvInfo meta = i;  // name and options, for resolve_options
  i.make = [meta](const oomdp::Task& task,
                  const env::EnvOptions& options) -> std::unique_ptr<env::Env> {
    const auto resolved = env::resolve_options(meta, options);
    return std::make_unique<GridEnv>(read_task(task, kSizeLimits, kName), resolved, options.layout,
                                     options.role);
  };
  return i;
}

GridEnv::GridEnv(const CrafterTask& task, const std::map<std::string, double>& options,
                 const Json& layout, env::TaskRole role)
    : task_(task),
      rewards_(read_rewards(options, role, kName)),
      max_steps_(read_max_steps(options, kName)),
      w_(static_cast<int>(task.width)),
      h_(static_cast<int>(task.height)),
      obs_space_(env::Space::discrete(1)),
      act_space_(env::Space::discrete(kNumActions)) {
  std::vector<float> high(kObsSize, 1.0F);
  for (int i = kBeams * kSlotsPerBeam; i < kObsSize; ++i) high[i] = kInventoryHigh;
  obs_space_ = env::Space::box({kObsSize}, std::vector<float>(kObsSize, 0.0F), std::move(high));
  for (int diag = 0; diag < 2; ++diag) {
    const double step = diag ? std::sqrt(2.0) : 1.0;
    for (int k = 0; k < 2 * kStride; ++k) {
      const double p = 1.0 - k * step / kMaxRange;
      prox_[diag][k] = p > 0.0 ? static_cast<float>(p) : 0.0F;
    }
  }
  if (task_.items() > reference_packing_capacity(w_, h_)) {
    // Only narrow arenas get here (kMaxItems fits the reference packing of any other).
    packing_ = &max_grid_packing(w_, h_);
    if (task_.items() > packing_->capacity) {
      throw Error(fmt::format(
          "{}: {} items ({} trees, {} rocks, {} tables) cannot be placed in a {} x {} arena: "
          "items may not share an edge and every free cell must be reachable, and this size "
          "holds at most {}; use a larger arena or fewer items",
          kName, task_.items(), task_.trees, task_.rocks, task_.tables, w_, h_,
          packing_->capacity));
    }
  }
  // Border walls, once; the interior is rewritten at every reset.
  grid_.fill(static_cast<std::uint8_t>(Kind::kWall));
  clear_interior();
  if (!layout.is_null()) {
    fixed_layout_ = parse_layout(layout);
    fixed_ = true;
  }
}

GridEnv::Layout GridEnv::parse_layout(const Json& j) const {
  if (!j.is_object()) {
    throw Error("crafter_grid layout: must be a JSON object, got " + json_excerpt(j));
  }
  for (const auto& [key, value] : j.items()) {
    if (key != "agent" && key != "trees" && key != "rocks" && key != "tables") {
      throw Error("crafter_grid layout: unknown key " + quote(key) +
                  "; valid keys: agent, trees, rocks, tables");
    }
  }
  Layout l;
  std::array<bool, kStride * kStride> used{};
  auto in_bounds = [&](int x, int y, const std::string& what) {
    if (x < 0 || x >= w_ || y < 0 || y >= h_) {
      throw Error(
          fmt::format("crafter_grid layout: {} at ({}, {}) is outside the {} x {} arena "
                      "(x in 0..{}, y in 0..{})",
                      what, x, y, w_, h_, w_ - 1, h_ - 1));
    }
  };
  const std::pair<Kind, int> kinds[] = {
      {Kind::kTree, task_.trees}, {Kind::kRock, task_.rocks}, {Kind::kTable, task_.tables}};
  for (const auto& [kind, count] : kinds) {
    const char* key = layout_key(kind);
    const Json empty = Json::array();
    const Json& list = j.contains(key) ? j.at(key) : empty;
    if (!list.is_array() || static_cast<int>(list.size()) != count) {
      throw Error(
          fmt::format("crafter_grid layout: '{}' must list {} cells [x, y] (the task's "
                      "count), got {}",
                      key, count, json_excerpt(list)));
    }
    for (const auto& p : list) {
      if (!p.is_array() || p.size() != 2) {
        throw Error(fmt::format("crafter_grid layout: each of '{}' must be [x, y], got {}", key,
                                json_excerpt(p)));
      }
      const int x = json_int(p[0], key), y = json_int(p[1], key);
      in_bounds(x, y, key);
      if (used[cell(x, y)]) {
        throw Error(fmt::format("crafter_grid layout: two items on cell ({}, {})", x, y));
      }
      used[cell(x, y)] = true;
      l.items[l.n++] = {kind, x, y};
    }
  }
  if (!j.contains("agent") || !j.at("agent").is_object()) {
    throw Error("crafter_grid layout: needs \"agent\": {\"x\": X, \"y\": Y, \"heading\": 0..3}");
  }
  const Json& a = j.at("agent");
  for (const char* k : {"x", "y", "heading"}) {
    if (!a.contains(k)) throw Error(std::string("crafter_grid layout: agent lacks '") + k + "'");
  }
  l.ax = json_int(a.at("x"), "agent.x");
  l.ay = json_int(a.at("y"), "agent.y");
  l.heading = json_int(a.at("heading"), "agent.heading");
  in_bounds(l.ax, l.ay, "the agent");
  if (l.heading < 0 || l.heading > 3) {
    throw Error(
        fmt::format("crafter_grid layout: agent.heading = {} must be 0 (+x), 1 (+y), 2 "
                    "(-x) or 3 (-y)",
                    l.heading));
  }
  if (used[cell(l.ax, l.ay)]) {
    throw Error(
        fmt::format("crafter_grid layout: the agent stands on an item at ({}, {})", l.ax, l.ay));
  }
  return l;
}

void GridEnv::clear_interior() {
  for (int y = 0; y < h_; ++y) {
    std::fill_n(grid_.begin() + cell(0, y), w_, static_cast<std::uint8_t>(Kind::kEmpty));
  }
}

void GridEnv::apply(const Layout& l) {
  clear_interior();
  for (int i = 0; i < l.n; ++i) {
    grid_[cell(l.items[i].x, l.items[i].y)] = static_cast<std::uint8_t>(l.items[i].kind);
  }
  ax_ = l.ax + 1;
  ay_ = l.ay + 1;
  heading_ = l.heading;
}

bool GridEnv::place_random(Rng& rng) {
  clear_interior();
  const std::pair<Kind, int> kinds[] = {
      {Kind::kTree, task_.trees}, {Kind::kRock, task_.rocks}, {Kind::kTable, task_.tables}};
  for (const auto& [kind, count] : kinds) {
    for (int i = 0; i < count; ++i) {
      int n = 0;
      for (int y = 0; y < h_; ++y) {
        for (int x = 0; x < w_; ++x) {
          const int c = cell(x, y);
          if (grid_[c] != 0) continue;
          bool touches = false;
          for (int e : kEdge) touches |= is_item(grid_[c + e]);
          if (!touches) scratch_[n++] = static_cast<std::int16_t>(c);
        }
      }
      if (n == 0) return false;
      grid_[scratch_[rng.below(n)]] = static_cast<std::uint8_t>(kind);
    }
  }
  return reachable();
}

bool GridEnv::reachable() {
  // Every item needs a free neighbour, and the free cells must form one connected region.
  return env::layer_reachable(grid_, w_, h_, cell, kEdge, seen_, scratch_.data());
}

void GridEnv::place_fallback(Rng& rng) {
  clear_interior();
  const std::pair<Kind, int> kinds[] = {
      {Kind::kTree, task_.trees}, {Kind::kRock, task_.rocks}, {Kind::kTable, task_.tables}};
  int slot = 0;
  const int per_row = (w_ + 1) / 2;
  for (const auto& [kind, count] : kinds) {
    for (int i = 0; i < count; ++i, ++slot) {
      const auto [x, y] =
          packing_ ? packing_->cells[slot] : std::pair{2 * (slot % per_row), 2 * (slot / per_row)};
      grid_[cell(x, y)] = static_cast<std::uint8_t>(kind);
    }
  }
  LFGEN_CHECK(reachable());
  place_agent(rng);
}

void GridEnv::place_agent(Rng& rng) {
  int n = 0;
  for (int y = 0; y < h_; ++y) {
    for (int x = 0; x < w_; ++x) {
      if (grid_[cell(x, y)] == 0) scratch_[n++] = static_cast<std::int16_t>(cell(x, y));
    }
  }
  LFGEN_CHECK(n > 0);
  const int c = scratch_[rng.below(n)];
  ax_ = c % kStride;
  ay_ = c / kStride;
  heading_ = static_cast<int>(rng.below(4));
}

void GridEnv::reset(std::uint64_t seed, std::span<float> obs) {
  LFGEN_CHECK(static_cast<int>(obs.size()) == kObsSize);
  if (fixed_) {
    apply(fixed_layout_);
  } else {
    Rng rng(seed);
    bool placed = false;
    for (int attempt = 0; attempt < 64 && !placed; ++attempt) placed = place_random(rng);
    if (placed) {
      place_agent(rng);
    } else {
      place_fallback(rng);
    }
  }
  inv_.reset(task_);
  steps_ = 0;
  done_ = false;
  beams_valid_ = false;
  write_obs(obs);
}

int GridEnv::front() const {
  return ay_ * kStride + ax_ + kEdge[heading_];
}

void GridEnv::cast_beams() {
  const int start = ay_ * kStride + ax_;
  for (int d = 0; d < 8; ++d) {
    int c = start, k = 0;
    do {
      c += kOffset[d];
      ++k;
    } while (grid_[c] == 0);
    const float p = prox_[d & 1][k];
    beam_kind_[d] = p > 0.0F ? static_cast<Kind>(grid_[c]) : Kind::kEmpty;
    beam_prox_[d] = p;
    beam_cell_[d] = c;
  }
  beams_valid_ = true;
}

void GridEnv::write_obs(std::span<float> obs) {
  if (!beams_valid_) cast_beams();
  std::fill(obs.begin(), obs.end(), 0.0F);
  for (int i = 0; i < kBeams; ++i) {
    const int d = (2 * heading_ + i) & 7;
    if (beam_kind_[d] != Kind::kEmpty) {
      obs[i * kSlotsPerBeam + static_cast<int>(beam_kind_[d]) - 1] = beam_prox_[d];
    }
  }
  inv_.write(obs.data() + kBeams * kSlotsPerBeam);
}

env::StepResult GridEnv::step(std::span<const float> action, std::span<float> obs) {
  LFGEN_CHECK(static_cast<int>(obs.size()) == kObsSize);
  check_step(kName, done_, act_space_, action);
  ++steps_;
  env::StepResult r;
  r.reward = rewards_.step;
  const int f = front();
  switch (static_cast<int>(action[0])) {
    case kForward:
      if (grid_[f] == 0) {
        ax_ = f % kStride;
        ay_ = f / kStride;
        beams_valid_ = false;
      }
      break;
    case kTurnLeft:
      heading_ = (heading_ + 1) & 3;
      break;
    case kTurnRight:
      heading_ = (heading_ + 3) & 3;
      break;
    case kBreak: {
      const auto k = static_cast<Kind>(grid_[f]);
      if (k == Kind::kTree || k == Kind::kRock) {
        grid_[f] = 0;
        beams_valid_ = false;
        if (inv_.on_break(k, task_) && rewards_.source_task) r.reward = rewards_.break_bonus;
      }
      break;
    }
    case kCraft:
      if (grid_[f] == static_cast<std::uint8_t>(Kind::kTable)) inv_.craft();
      break;
  }
  const bool facing = task_.goal == Goal::kNavigate && is_item(grid_[front()]);
  r.success = inv_.goal_met(task_, facing);
  if (r.success) {
    r.reward = rewards_.goal;
    r.terminated = true;
  }
  r.truncated = !r.terminated && steps_ >= max_steps_;
  done_ = r.terminated || r.truncated;
  write_obs(obs);
  return r;
}

Json GridEnv::items_json(Kind kind) const {
  Json list = Json::array();
  for (int y = 0; y < h_; ++y) {
    for (int x = 0; x < w_; ++x) {
      if (grid_[cell(x, y)] == static_cast<std::uint8_t>(kind)) list.push_back({x, y});
    }
  }
  return list;
}

Json GridEnv::layout_json() const {
  Json j;
  j["agent"] = {{"x", ax_ - 1}, {"y", ay_ - 1}, {"heading", heading_}};
  for (Kind k : {Kind::kTree, Kind::kRock, Kind::kTable}) j[layout_key(k)] = items_json(k);
  return j;
}

Json GridEnv::state_json() const {
  Json j;
  j["steps"] = steps_;
  j["agent"] = {{"x", ax_ - 1}, {"y", ay_ - 1}, {"heading", heading_}};
  j["inventory"] = inv_.to_json();
  for (Kind k : {Kind::kTree, Kind::kRock, Kind::kTable}) j[layout_key(k)] = items_json(k);
  j["done"] = done_;
  return j;
}

env::WorldBox GridEnv::world_box() const {
  return {0.0, 0.0, w_ + 2.0, h_ + 2.0};
}

void GridEnv::draw(env::Canvas& canvas, bool beams) const {
  const env::Color wall{0.35, 0.35, 0.38}, tree{0.13, 0.55, 0.13}, rock{0.55, 0.55, 0.6},
      table{0.6, 0.4, 0.2}, grid_line{0.85, 0.85, 0.85}, agent{0.1, 0.3, 0.85},
      beam{0.9, 0.2, 0.2, 0.6};
  for (int y = 0; y < h_ + 2; ++y) {
    for (int x = 0; x < w_ + 2; ++x) {
      switch (static_cast<Kind>(grid_[y * kStride + x])) {
        case Kind::kWall:
          canvas.fill_rect(x, y, 1, 1, wall);
          break;
        case Kind::kTree:
          canvas.fill_circle(x + 0.5, y + 0.5, 0.42, tree);
          break;
        case Kind::kRock:
          canvas.fill_rect(x + 0.12, y + 0.12, 0.76, 0.76, rock);
          break;
        case Kind::kTable:
          canvas.fill_rect(x + 0.08, y + 0.08, 0.84, 0.84, table);
          break;
        case Kind::kEmpty:
          canvas.stroke_rect(x, y, 1, 1, grid_line);
          break;
      }
    }
  }
  const double cx = ax_ + 0.5, cy = ay_ + 0.5;
  if (beams) {
    GridEnv copy = *this;  // beams may be stale; a copy keeps draw() const
    if (!copy.beams_valid_) copy.cast_beams();
    for (int i = 0; i < kBeams; ++i) {
      const int d = (2 * heading_ + i) & 7;
      const int c = copy.beam_cell_[d];
      const int column = c % kStride, row = c / kStride;
      canvas.line(cx, cy, column + 0.5, row + 0.5, beam, i == 0 ? 2.5 : 1.2);
    }
  }
  canvas.fill_circle(cx, cy, 0.35, agent);
  canvas.line(cx, cy, cx + 0.45 * kDx[2 * heading_], cy + 0.45 * kDy[2 * heading_],
              env::Color{1, 1, 1}, 3.0);
}

}  // namespace lfgen::domains::crafter
