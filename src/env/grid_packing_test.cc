// max_grid_packing against an exhaustive search of every arena up to 6 x 6, and its
// placements checked against the env's rules for every arena size crafter_grid accepts.
#include "env/grid_packing.h"

#include <gtest/gtest.h>

#include "domains/crafter/test_util.h"

namespace lfgen::env {
namespace {

// The most items by trying every set of cells that share no edge (branch and bound on the
// cells left), checking each complete set with valid_placement.
int exhaustive_capacity(int w, int h) {
  std::vector<std::pair<int, int>> chosen;
  int best = 0;
  std::vector<int> item(static_cast<std::size_t>(w * h), 0);
  auto search = [&](auto&& self, int c) -> void {
    if (static_cast<int>(chosen.size()) + (w * h - c + 1) / 2 <= best) return;
    if (c == w * h) {
      if (domains::crafter::testing::valid_grid_placement(w, h, chosen))
        best = static_cast<int>(chosen.size());
      return;
    }
    const int x = c % w, y = c / w;
    if (!(x > 0 && item[c - 1]) && !(y > 0 && item[c - w])) {
      item[c] = 1;
      chosen.push_back({x, y});
      self(self, c + 1);
      chosen.pop_back();
      item[c] = 0;
    }
    self(self, c + 1);
  };
  search(search, 0);
  return best;
}

TEST(GridPacking, EqualsExhaustiveSearch) {
  // Every arena up to 6 x 6, and long narrow ones (where the counting bound is not tight).
  std::vector<std::pair<int, int>> sizes;
  for (int w = 1; w <= 6; ++w) {
    for (int h = 1; h <= 6; ++h) sizes.push_back({w, h});
  }
  for (auto wh : {std::pair{2, 15}, {3, 11}, {4, 7}, {7, 4}, {4, 8}, {5, 7}}) sizes.push_back(wh);
  for (const auto& [w, h] : sizes) {
    const GridPacking& p = max_grid_packing(w, h);
    EXPECT_EQ(p.capacity, exhaustive_capacity(w, h)) << w << " x " << h;
    EXPECT_TRUE(domains::crafter::testing::valid_grid_placement(w, h, p.cells)) << w << " x " << h;
    EXPECT_EQ(static_cast<int>(p.cells.size()), p.capacity);
  }
  // 4 x 7 holds 9, one fewer than the counting bound (grid_packing.h) allows.
  EXPECT_EQ(max_grid_packing(4, 7).capacity, 9);
  // The example: 5 items fit a 4 x 4 arena; the reference packing holds 4.
  EXPECT_EQ(max_grid_packing(4, 4).capacity, 5);
  EXPECT_EQ(reference_packing_capacity(4, 4), 4);
  EXPECT_EQ(max_grid_packing(1, 1).capacity, 0);  // the agent needs the one cell
}

TEST(GridPacking, ValidForEveryArenaTheEnvMayAsk) {
  // The env asks only when the reference packing holds fewer than 36 items (narrow side <= 10).
  for (int w = 2; w <= 30; ++w) {
    for (int h = 2; h <= 30; ++h) {
      if (reference_packing_capacity(w, h) >= 36) continue;
      const GridPacking& p = max_grid_packing(w, h);
      ASSERT_TRUE(domains::crafter::testing::valid_grid_placement(w, h, p.cells))
          << w << " x " << h;
      EXPECT_EQ(static_cast<int>(p.cells.size()), p.capacity);
      EXPECT_GE(p.capacity, reference_packing_capacity(w, h)) << w << " x " << h;
      // The counting bound: sum over items of (degree - 1) <= (w - 1)(h - 1).
      int closed = 0;
      for (const auto& [x, y] : p.cells) {
        closed += (x > 0) + (x < w - 1) + (y > 0) + (y < h - 1) - 1;
      }
      EXPECT_LE(closed, (w - 1) * (h - 1)) << w << " x " << h;
      // Symmetric in width and height, and sorted by y then x.
      EXPECT_EQ(p.capacity, max_grid_packing(h, w).capacity) << w << " x " << h;
      EXPECT_TRUE(std::is_sorted(p.cells.begin(), p.cells.end(), [](auto a, auto b) {
        return std::pair{a.second, a.first} < std::pair{b.second, b.first};
      }));
    }
  }
  // Every prefix of a placement is a placement (the env uses the first k cells).
  const GridPacking& p = max_grid_packing(5, 9);
  for (std::size_t k = 0; k <= p.cells.size(); ++k) {
    EXPECT_TRUE(domains::crafter::testing::valid_grid_placement(
        5, 9, {p.cells.begin(), p.cells.begin() + k}))
        << k;
  }
}

TEST(GridPacking, SamePlacementOnEveryCall) {
  const auto a = max_grid_packing(7, 4).cells;
  EXPECT_EQ(a, max_grid_packing(7, 4).cells);
}

}  // namespace
}  // namespace lfgen::env
