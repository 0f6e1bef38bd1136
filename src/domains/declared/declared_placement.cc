// declared_grid's placement: random draws (pick_place_grid's and crafter_grid's, draw for
// draw; docs/lf_dynamics.md, "Placement, draw by draw") and the packing fallback. Fixed layouts
// are read in declared_json.cc.
#include <algorithm>

#include "base/error.h"
#include "domains/declared/declared_env.h"
#include "env/grid_flood.h"

namespace lfgen::domains::declared {

void DeclaredEnv::clear_interior() {
  for (int z = 0; z < prog_->depth; ++z) {
    for (int y = 0; y < prog_->h; ++y)
      std::fill_n(grid_.begin() + prog_->cell(0, y, z), prog_->w, std::uint8_t{0});
  }
}

// A search per cell.
int DeclaredProgram::connected_cells(std::vector<std::uint8_t>& grid,
                                     std::vector<std::uint8_t>& seen, std::int32_t* queue, int lo,
                                     int n, std::int32_t* out) const {
  const int* edges = axis_step;
  const int n_edges = 2 * dyn->dims;
  int free_cells = 0, free_in_region = 0;
  for (int u = 0; u < cells; ++u) {
    if (grid[body_at(u).cell] == 0) {
      ++free_cells;
      free_in_region += u >= lo && u < lo + n;
    }
  }
  int found = 0;
  if (free_in_region < 2) return 0;
  for (int u = lo; u < lo + n; ++u) {
    const int c = body_at(u).cell;
    if (grid[c] != 0) continue;
    grid[c] = oomdp::kKindBorder;
    int start = -1;
    for (int v = 0; v < cells && start < 0; ++v) {
      if (grid[body_at(v).cell] == 0) start = body_at(v).cell;
    }
    const int reached =
        env::flood_empty(grid, start, {edges, static_cast<std::size_t>(n_edges)}, seen, queue);
    grid[c] = 0;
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
    for (int b = prog_->first_body[e], end = b + prog_->counts[e]; b < end && b < placed_before;
         ++b) {
      const Body& x = bodies_[b];
      excluded_[at++] = x.p[0] + prog_->w * (x.p[1] + prog_->h * x.p[2]);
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
      return prog_->cells;
    case oomdp::Region::kFloor:
      return prog_->w * prog_->h;
    case oomdp::Region::kFloorOrLayer: {
      const bool floor = rng.uniform() < e.floor_probability;
      const int layer =
          floor ? 0 : static_cast<int>(rng.below(static_cast<std::uint64_t>(prog_->depth)));
      *lo = layer * prog_->w * prog_->h;
      return prog_->w * prog_->h;
    }
  }
  return prog_->cells;
}

bool DeclaredEnv::place_token(Rng& rng, int k, int b) {
  const oomdp::DeclaredEntity& ent = prog_->dyn->entities[k];
  int lo = 0;
  const int n = region_of(rng, ent, &lo);
  const int u = pick_cell(rng, lo, n, exclude_tokens(ent.apart_from, b, 0));
  if (u >= 0) {
    bodies_[b] = prog_->body_at(u);
  } else if (ent.otherwise >= 0) {
    bodies_[b] = bodies_[prog_->first_body[ent.otherwise]];
  } else {
    return false;
  }
  return true;
}

bool DeclaredEnv::place_random(Rng& rng) {
  clear_interior();
  n_occupied_ = 0;
  place_fixed();
  const oomdp::LfDynamics& d = *prog_->dyn;
  const int edge[4] = {1, prog_->stride, -1, -prog_->stride};
  for (std::size_t k = 0; k < prog_->counts.size(); ++k) {
    const oomdp::DeclaredEntity& ent = d.entities[k];
    if (!prog_->at_cells[k].empty()) continue;  // placed by place_fixed, with no draw
    if (!ent.occupies) {
      for (int i = 0; i < prog_->counts[k]; ++i) {
        if (!place_token(rng, static_cast<int>(k), prog_->first_body[k] + i)) return false;
      }
      continue;
    }
    for (int i = 0; i < prog_->counts[k]; ++i) {
      int u = -1;
      if (d.spaced) {
        // 2D: a uniform empty cell that shares no edge with an entity.
        int n = 0;
        for (int y = 0; y < prog_->h; ++y) {
          for (int x = 0; x < prog_->w; ++x) {
            const int c = prog_->cell(x, y);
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
        occupied_[n_occupied_++] = (c % prog_->stride - 1) + prog_->w * (c / prog_->stride - 1);
        continue;
      } else if (ent.keeps_connected) {
        int lo = 0;
        const int region = region_of(rng, ent, &lo);
        const bool pre = static_cast<int>(k) == prog_->pre_entity && i == 0;
        const std::int32_t* cand = prog_->pre_cells.data();
        int n = static_cast<int>(prog_->pre_cells.size());
        if (!pre) {
          // Found now, into the upper half of scratch_ (the lower half is the search's queue).
          std::int32_t* found = scratch_.data() + grid_.size();
          n = prog_->connected_cells(grid_, seen_, scratch_.data(), lo, region, found);
          cand = found;
        }
        if (n > 0) u = cand[rng.below(static_cast<std::uint64_t>(n))];
      } else {
        int lo = 0;
        const int region = region_of(rng, ent, &lo);
        u = pick_cell(rng, lo, region, exclude_fixed(exclude_tokens({}, 0, 0)));
      }
      if (u < 0) {
        if (ent.optional) break;
        return false;
      }
      grid_[prog_->body_at(u).cell] = static_cast<std::uint8_t>(2 + k);
      occupied_[n_occupied_++] = u;
    }
  }
  return !d.connected || reachable();
}

bool DeclaredEnv::reachable() {
  const int edge[4] = {1, prog_->stride, -1, -prog_->stride};
  return env::layer_reachable(
      grid_, prog_->w, prog_->h, [this](int x, int y) { return prog_->cell(x, y); }, edge, seen_,
      scratch_.data());
}

void DeclaredEnv::place_fallback(Rng& rng) {
  clear_interior();
  n_occupied_ = 0;
  int slot = 0;
  const int per_row = (prog_->w + 1) / 2;
  for (std::size_t k = 0; k < prog_->counts.size(); ++k) {
    if (!prog_->dyn->entities[k].occupies) continue;
    for (int i = 0; i < prog_->counts[k]; ++i, ++slot) {
      const auto [x, y] = prog_->packing ? prog_->packing->cells[slot]
                                         : std::pair{2 * (slot % per_row), 2 * (slot / per_row)};
      grid_[prog_->cell(x, y)] = static_cast<std::uint8_t>(2 + k);
      occupied_[n_occupied_++] = x + prog_->w * y;
    }
  }
  LFGEN_CHECK(reachable());
  for (std::size_t k = 0; k < prog_->counts.size(); ++k) {
    if (prog_->dyn->entities[k].occupies) continue;
    for (int i = 0; i < prog_->counts[k]; ++i) {
      LFGEN_CHECK(place_token(rng, static_cast<int>(k), prog_->first_body[k] + i));
    }
  }
  place_agent(rng);
}

void DeclaredEnv::place_agent(Rng& rng) {
  const oomdp::LfDynamics& d = *prog_->dyn;
  const int u = prog_->agent_at >= 0 ? prog_->agent_at  // fixed: no draw
                                     : pick_cell(rng, 0, prog_->cells,
                                                 exclude_tokens(d.agent_apart_from, 1 << 30, 0));
  if (u >= 0) {
    bodies_[0] = prog_->body_at(u);
  } else {
    LFGEN_CHECK(d.agent_otherwise >= 0);
    bodies_[0] = bodies_[prog_->first_body[d.agent_otherwise]];
  }
  heading_ = prog_->agent_heading >= 0 ? prog_->agent_heading
             : d.headings              ? static_cast<int>(rng.below(4))
                                       : 0;
}

}  // namespace lfgen::domains::declared
