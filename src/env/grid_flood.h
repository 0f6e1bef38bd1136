// Connectivity of gridworld layouts: a flood fill over the empty cells of a padded grid, and the
// "reachable" test that crafter_grid and declared_grid place their entities under. Header-only
// and allocation-free: the caller owns the scratch, so reset() allocates nothing.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>

namespace lfgen::env {

// The number of empty cells (kind 0) reached from `start` (an empty cell) through `edges`, the
// index offsets between neighbouring cells of `grid`. No step may leave `grid`: its padding
// (border or bounds) must be non-zero. `seen` (one entry per cell of `grid`) is cleared, then
// marks each cell reached; `queue` holds one entry per empty cell.
template <typename Index>
int flood_empty(std::span<const std::uint8_t> grid, int start, std::span<const int> edges,
                std::span<std::uint8_t> seen, Index* queue) {
  std::fill(seen.begin(), seen.end(), std::uint8_t{0});
  int head = 0, tail = 0;
  queue[tail++] = static_cast<Index>(start);
  seen[start] = 1;
  while (head < tail) {
    const int c = queue[head++];
    for (int e : edges) {
      const int nb = c + e;
      if (grid[nb] == 0 && seen[nb] == 0) {
        seen[nb] = 1;
        queue[tail++] = static_cast<Index>(nb);
      }
    }
  }
  return tail;
}

// Whether a w x h layer of a padded grid is reachable: every occupied cell has an empty
// neighbour along `edges` (so the agent can face it), and the empty cells, at least one, form a
// single region along `edges`. `cell(x, y)` is the index in `grid` of the layer's cell (x, y);
// `seen` and `queue` as for flood_empty.
template <typename Index, typename CellOf>
bool layer_reachable(std::span<const std::uint8_t> grid, int w, int h, CellOf cell,
                     std::span<const int> edges, std::span<std::uint8_t> seen, Index* queue) {
  int free_cells = 0, start = -1;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int c = cell(x, y);
      if (grid[c] == 0) {
        ++free_cells;
        if (start < 0) start = c;
      } else {
        bool has_free = false;
        for (int e : edges) has_free |= grid[c + e] == 0;
        if (!has_free) return false;
      }
    }
  }
  return free_cells > 0 && flood_empty(grid, start, edges, seen, queue) == free_cells;
}

}  // namespace lfgen::env
