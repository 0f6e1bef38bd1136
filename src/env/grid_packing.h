// The most items a crafter_grid arena holds, and a placement that holds them (crafter_grid and
// declared_grid, whose packing fallback places under the same rules, share it).
//
// The env's placement rules (grid_env.h, DOMAINS.md): items lie on distinct interior cells of
// the w x h arena, no two sharing an edge, the free cells form one 4-connected region of at
// least one cell (the agent's), and every item has a free neighbour (it can be reached). The
// most items is therefore the largest independent set of the w x h grid graph whose complement
// is connected and non-empty (the last rule then holds by itself: every neighbour of an item
// is free). For w x h >= 4 there is no closed form: a counting bound (each item of degree d
// closes d - 1 of the grid's (w - 1)(h - 1) cycles, so sum (d - 1) <= (w - 1)(h - 1)) is
// tight for many sizes and off by one or two for others (4 x 7: 9 items, the bound says 10).
// So the number is computed exactly, by dynamic programming over the cells in row-major order
// of the narrower side: the state is the last `narrow` cells (item, or the free region it
// belongs to among those cells) plus whether a free region has been closed off; it is exact,
// and grid_packing_test.cc checks it against an exhaustive search of every arena up to 6 x 6.
//
// The env needs it only when a task has more items than its reference packing holds (items
// on the cells with even x and y, ceil(w / 2) * ceil(h / 2) of them); with at most kMaxItems
// = 36 items that happens only in arenas whose narrower side is at most 10 cells, where the
// computation takes milliseconds. Subsets of a valid placement are valid (a removed item's
// cell joins the free region through its free neighbour), so one placement serves every count.
#pragma once

#include <utility>
#include <vector>

namespace lfgen::env {

struct GridPacking {
  int capacity = 0;  // the most items the arena holds
  // A placement of `capacity` items: interior cells (x, y), 0-based, sorted by y then x.
  std::vector<std::pair<int, int>> cells;
};

// Widest narrower side max_grid_packing computes (its state holds 4 bits per column).
inline constexpr int kMaxPackingNarrowSide = 12;

// The packing of a width x height arena (both >= 1, min(width, height) <=
// kMaxPackingNarrowSide), computed on first use and kept for the process; safe to call from
// several threads. The placement is the same on every platform.
const GridPacking& max_grid_packing(int width, int height);

// The reference packing's count, ceil(width / 2) * ceil(height / 2): a lower bound.
inline int reference_packing_capacity(int width, int height) {
  return ((width + 1) / 2) * ((height + 1) / 2);
}

}  // namespace lfgen::env
