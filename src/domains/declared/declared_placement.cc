// declared_grid's placement: random draws (pick_place_grid's and crafter_grid's, draw for
// draw; docs/lf_dynamics.md, "Placement, draw by draw"), the packing fallback, and fixed layouts.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/json_parse.h"
#include "base/quote.h"
#include "domains/declared/declared_env.h"
#include "env/grid_flood.h"

namespace lfgen::domains::declared {
namespace {

bool is_integer(double v) {
  return std::isfinite(v) && std::floor(v) == v;
}

int json_int(const Json& j, const std::string& what) {
  if (!j.is_number() || !is_integer(j.get<double>()) || std::fabs(j.get<double>()) > 1e6) {
    throw Error("declared_grid layout: " + what + " must be an integer (a cell), got " +
                json_excerpt(j));
  }
  return static_cast<int>(j.get<double>());
}

}  // namespace

DeclaredEnv::Body DeclaredEnv::body_at(int u) const {
  Body b;
  b.p[0] = u % w_;
  b.p[1] = (u / w_) % h_;
  b.p[2] = u / (w_ * h_);
  b.cell = cell(b.p[0], b.p[1], b.p[2]);
  return b;
}

void DeclaredEnv::parse_layout(const Json& j) {
  const oomdp::LfDynamics& d = *dyn_;
  if (!j.is_object()) {
    throw Error("declared_grid layout: must be a JSON object, got " + json_excerpt(j));
  }
  std::vector<std::string> keys = {"agent"};
  for (const auto& e : d.entities) keys.push_back(e.layout);
  for (const auto& [key, value] : j.items()) {
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      throw Error("declared_grid layout: unknown key " + quote(key) +
                  "; valid keys: " + join(keys, JoinNames::kRaw));
    }
  }
  const std::string shape = d.dims == 3 ? "[x, y, z]" : "[x, y]";
  auto read_cell = [&](const Json& p, const std::string& what) {
    if (!p.is_array() || static_cast<int>(p.size()) != d.dims) {
      throw Error(fmt::format("declared_grid layout: each of '{}' must be {}, got {}", what, shape,
                              json_excerpt(p)));
    }
    Body b;
    for (int a = 0; a < d.dims; ++a) b.p[a] = json_int(p[a], what);
    const int n[3] = {w_, h_, d_};
    for (int a = 0; a < d.dims; ++a) {
      if (b.p[a] < 0 || b.p[a] >= n[a]) {
        throw Error(fmt::format(
            "declared_grid layout: {} at {} is outside the {} grid (x in 0..{}, y in 0..{}{})",
            what, json_excerpt(p),
            d.dims == 3 ? fmt::format("{} x {} x {}", w_, h_, d_) : fmt::format("{} x {}", w_, h_),
            w_ - 1, h_ - 1, d.dims == 3 ? fmt::format(", z in 0..{}", d_ - 1) : std::string()));
      }
    }
    b.cell = cell(b.p[0], b.p[1], b.p[2]);
    return b;
  };
  std::vector<char> used(grid_.size(), 0);
  fixed_bodies_.assign(bodies_.size(), Body{});
  for (std::size_t k = 0; k < d.entities.size(); ++k) {
    const oomdp::DeclaredEntity& ent = d.entities[k];
    const std::string& key = ent.layout;
    const Json empty = Json::array();
    const Json& list = j.contains(key) && !j.at(key).is_null() ? j.at(key) : empty;
    // An optional entity that no cell keeps connected is left out of every layout.
    int want = counts_[k];
    if (static_cast<int>(k) == pre_entity_ && pre_cells_.empty()) want = 0;
    const bool ok_size = list.is_array() && (static_cast<int>(list.size()) == want ||
                                             (ent.optional && static_cast<int>(k) != pre_entity_ &&
                                              static_cast<int>(list.size()) <= want));
    if (!ok_size) {
      throw Error(fmt::format(
          "declared_grid layout: '{}' must list {} cells {} (the task's count{}), got {}", key,
          want, shape, want < counts_[k] ? ": no cell keeps the grid connected" : "",
          json_excerpt(list)));
    }
    int i = 0;
    for (const auto& p : list) {
      const Body b = read_cell(p, key);
      if (ent.region == oomdp::Region::kFloor && b.p[2] != 0) {
        throw Error(fmt::format("declared_grid layout: {} must be on the floor (z = 0), got {}",
                                key, json_excerpt(p)));
      }
      if (used[b.cell]) {
        throw Error(fmt::format("declared_grid layout: {} at {} is on a cell an entity occupies",
                                key, json_excerpt(p)));
      }
      if (ent.occupies) {
        used[b.cell] = 1;
        fixed_items_.push_back({static_cast<int>(2 + k), b.cell});
      } else {
        fixed_bodies_[first_body_[k] + i++] = b;
      }
    }
  }
  if (!j.contains("agent") || !j.at("agent").is_object()) {
    throw Error(fmt::format("declared_grid layout: needs \"agent\": {}",
                            d.dims == 3  ? "{\"x\": X, \"y\": Y, \"z\": Z}"
                            : d.headings ? "{\"x\": X, \"y\": Y, \"heading\": 0..3}"
                                         : "{\"x\": X, \"y\": Y}"));
  }
  const Json& a = j.at("agent");
  std::vector<const char*> agent_keys = {"x", "y"};
  if (d.dims == 3) agent_keys.push_back("z");
  if (d.headings) agent_keys.push_back("heading");
  Json p = Json::array();
  for (const char* k : agent_keys) {
    if (!a.contains(k)) throw Error(std::string("declared_grid layout: agent lacks '") + k + "'");
    if (std::string(k) != "heading") p.push_back(a.at(k));
  }
  for (auto it = a.begin(); it != a.end(); ++it) {
    const std::string& key = it.key();
    if (std::find_if(agent_keys.begin(), agent_keys.end(),
                     [&key](const char* k) { return key == k; }) == agent_keys.end()) {
      throw Error("declared_grid layout: agent has no key " + quote(key));
    }
  }
  fixed_bodies_[0] = read_cell(p, "the agent");
  fixed_heading_ = d.headings ? json_int(a.at("heading"), "agent.heading") : 0;
  if (fixed_heading_ < 0 || fixed_heading_ > 3) {
    throw Error(
        fmt::format("declared_grid layout: agent.heading = {} must be 0 (+x), 1 (+y), 2 "
                    "(-x) or 3 (-y)",
                    fixed_heading_));
  }
  if (used[fixed_bodies_[0].cell]) {
    throw Error(
        fmt::format("declared_grid layout: the agent stands on an entity at {}", json_excerpt(p)));
  }
}

void DeclaredEnv::clear_interior() {
  for (int z = 0; z < d_; ++z) {
    for (int y = 0; y < h_; ++y) std::fill_n(grid_.begin() + cell(0, y, z), w_, std::uint8_t{0});
  }
}

// The cells of [lo, lo + n) (unpadded) whose taking keeps the other free cells connected and
// leaves another free cell in [lo, lo + n); ascending, into `out`. A search per cell.
int DeclaredEnv::connected_cells(int lo, int n, std::int32_t* out) {
  const int* edges = axis_step_;
  const int n_edges = 2 * dyn_->dims;
  int free_cells = 0, free_in_region = 0;
  for (int u = 0; u < cells_; ++u) {
    if (grid_[body_at(u).cell] == 0) {
      ++free_cells;
      free_in_region += u >= lo && u < lo + n;
    }
  }
  int found = 0;
  if (free_in_region < 2) return 0;
  for (int u = lo; u < lo + n; ++u) {
    const int c = body_at(u).cell;
    if (grid_[c] != 0) continue;
    grid_[c] = oomdp::kKindBorder;
    int start = -1;
    for (int v = 0; v < cells_ && start < 0; ++v) {
      if (grid_[body_at(v).cell] == 0) start = body_at(v).cell;
    }
    const int reached = env::flood_empty(grid_, start, {edges, static_cast<std::size_t>(n_edges)},
                                         seen_, scratch_.data());
    grid_[c] = 0;
    if (reached == free_cells - 1) out[found++] = u;
  }
  return found;
}

// A uniform cell of [lo, lo + n) (unpadded) that is none of excluded_[0, excluded): the k-th of
// the others in ascending order for k = rng.below(their number), as pick_place_grid's
// draw_except; -1 (and no draw) when none is left.
int DeclaredEnv::pick_cell(Rng& rng, int lo, int n, int excluded) {
  int m = 0;
  for (int i = 0; i < excluded; ++i) {
    const int s = excluded_[i] - lo;
    if (s >= 0 && s < n) excluded_[m++] = s;
  }
  std::sort(excluded_.begin(), excluded_.begin() + m);
  m = static_cast<int>(std::unique(excluded_.begin(), excluded_.begin() + m) - excluded_.begin());
  if (n - m <= 0) return -1;
  int k = static_cast<int>(rng.below(static_cast<std::uint64_t>(n - m)));
  for (int i = 0; i < m; ++i) k += k >= excluded_[i];
  return lo + k;
}

// Appends to excluded_ (from `at`) the occupied cells and the cells of the bodies of `entities`
// placed before body `placed_before`; returns the new end.
int DeclaredEnv::exclude_tokens(const std::vector<int>& entities, int placed_before, int at) {
  for (int i = 0; i < n_occupied_; ++i) excluded_[at++] = occupied_[i];
  for (int e : entities) {
    for (int b = first_body_[e], end = b + counts_[e]; b < end && b < placed_before; ++b) {
      const Body& x = bodies_[b];
      excluded_[at++] = x.p[0] + w_ * (x.p[1] + h_ * x.p[2]);
    }
  }
  return at;
}

// The region an entity is drawn in: [lo, lo + n) of the unpadded cells. A floor-or-layer
// region draws its layer: the floor when u < p, else rng.below(depth).
int DeclaredEnv::region_of(Rng& rng, const oomdp::DeclaredEntity& e, int* lo) const {
  *lo = 0;
  switch (e.region) {
    case oomdp::Region::kAny:
      return cells_;
    case oomdp::Region::kFloor:
      return w_ * h_;
    case oomdp::Region::kFloorOrLayer: {
      const bool floor = rng.uniform() < e.floor_probability;
      const int layer = floor ? 0 : static_cast<int>(rng.below(static_cast<std::uint64_t>(d_)));
      *lo = layer * w_ * h_;
      return w_ * h_;
    }
  }
  return cells_;
}

bool DeclaredEnv::place_token(Rng& rng, int k, int b) {
  const oomdp::DeclaredEntity& ent = dyn_->entities[k];
  int lo = 0;
  const int n = region_of(rng, ent, &lo);
  const int u = pick_cell(rng, lo, n, exclude_tokens(ent.apart_from, b, 0));
  if (u >= 0) {
    bodies_[b] = body_at(u);
  } else if (ent.otherwise >= 0) {
    bodies_[b] = bodies_[first_body_[ent.otherwise]];
  } else {
    return false;
  }
  return true;
}

bool DeclaredEnv::place_random(Rng& rng) {
  clear_interior();
  n_occupied_ = 0;
  const oomdp::LfDynamics& d = *dyn_;
  const int edge[4] = {1, stride_, -1, -stride_};
  for (std::size_t k = 0; k < counts_.size(); ++k) {
    const oomdp::DeclaredEntity& ent = d.entities[k];
    if (!ent.occupies) {
      for (int i = 0; i < counts_[k]; ++i) {
        if (!place_token(rng, static_cast<int>(k), first_body_[k] + i)) return false;
      }
      continue;
    }
    for (int i = 0; i < counts_[k]; ++i) {
      int u = -1;
      if (d.spaced) {
        // 2D: a uniform empty cell that shares no edge with an entity.
        int n = 0;
        for (int y = 0; y < h_; ++y) {
          for (int x = 0; x < w_; ++x) {
            const int c = cell(x, y);
            if (grid_[c] != 0) continue;
            bool touches = false;
            for (int e : edge) touches |= grid_[c + e] >= 2;
            if (!touches) scratch_[n++] = c;
          }
        }
        if (n == 0) {
          if (ent.optional) break;
          return false;
        }
        const int c = scratch_[rng.below(static_cast<std::uint64_t>(n))];
        grid_[c] = static_cast<std::uint8_t>(2 + k);
        occupied_[n_occupied_++] = (c % stride_ - 1) + w_ * (c / stride_ - 1);
        continue;
      } else if (ent.keeps_connected) {
        int lo = 0;
        const int region = region_of(rng, ent, &lo);
        const bool pre = static_cast<int>(k) == pre_entity_ && i == 0;
        std::int32_t* cand = pre_cells_.data();
        int n = static_cast<int>(pre_cells_.size());
        if (!pre) {
          // Found now, into the upper half of scratch_ (the lower half is the search's queue).
          cand = scratch_.data() + grid_.size();
          n = connected_cells(lo, region, cand);
        }
        if (n > 0) u = cand[rng.below(static_cast<std::uint64_t>(n))];
      } else {
        int lo = 0;
        const int region = region_of(rng, ent, &lo);
        u = pick_cell(rng, lo, region, exclude_tokens({}, 0, 0));
      }
      if (u < 0) {
        if (ent.optional) break;
        return false;
      }
      grid_[body_at(u).cell] = static_cast<std::uint8_t>(2 + k);
      occupied_[n_occupied_++] = u;
    }
  }
  return !d.connected || reachable();
}

bool DeclaredEnv::reachable() {
  const int edge[4] = {1, stride_, -1, -stride_};
  return env::layer_reachable(
      grid_, w_, h_, [this](int x, int y) { return cell(x, y); }, edge, seen_, scratch_.data());
}

void DeclaredEnv::place_fallback(Rng& rng) {
  clear_interior();
  n_occupied_ = 0;
  int slot = 0;
  const int per_row = (w_ + 1) / 2;
  for (std::size_t k = 0; k < counts_.size(); ++k) {
    if (!dyn_->entities[k].occupies) continue;
    for (int i = 0; i < counts_[k]; ++i, ++slot) {
      const auto [x, y] =
          packing_ ? packing_->cells[slot] : std::pair{2 * (slot % per_row), 2 * (slot / per_row)};
      grid_[cell(x, y)] = static_cast<std::uint8_t>(2 + k);
      occupied_[n_occupied_++] = x + w_ * y;
    }
  }
  LFGEN_CHECK(reachable());
  for (std::size_t k = 0; k < counts_.size(); ++k) {
    if (dyn_->entities[k].occupies) continue;
    for (int i = 0; i < counts_[k]; ++i) {
      LFGEN_CHECK(place_token(rng, static_cast<int>(k), first_body_[k] + i));
    }
  }
  place_agent(rng);
}

void DeclaredEnv::place_agent(Rng& rng) {
  const oomdp::LfDynamics& d = *dyn_;
  const int u = pick_cell(rng, 0, cells_, exclude_tokens(d.agent_apart_from, 1 << 30, 0));
  if (u >= 0) {
    bodies_[0] = body_at(u);
  } else {
    LFGEN_CHECK(d.agent_otherwise >= 0);
    bodies_[0] = bodies_[first_body_[d.agent_otherwise]];
  }
  heading_ = d.headings ? static_cast<int>(rng.below(4)) : 0;
}

}  // namespace lfgen::domains::declared
