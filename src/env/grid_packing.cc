// max_grid_packing: the frontier dynamic programme of grid_packing.h, with back-pointers to
// recover one placement.
#include "env/grid_packing.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>

#include "base/error.h"

namespace lfgen::env {
namespace {

// A frontier cell: an item, outside the arena (above the first row, left of the first
// column), or a free cell labelled by its region (1..kMaxLabel, in order of first appearance).
constexpr std::uint8_t kItem = 0;
constexpr std::uint8_t kOutside = 15;
constexpr std::uint8_t kNew = 14;  // a fresh region before normalisation

// State key: 4 bits per frontier cell, then one bit "a free region was closed off".
using Key = std::uint64_t;

struct Frontier {
  std::array<std::uint8_t, kMaxPackingNarrowSide> cell{};
  bool closed = false;
};

Key pack(const Frontier& f, int n) {
  Key k = f.closed ? 1 : 0;
  for (int i = 0; i < n; ++i) k |= static_cast<Key>(f.cell[i]) << (1 + 4 * i);
  return k;
}

Frontier unpack(Key k, int n) {
  Frontier f;
  f.closed = (k & 1) != 0;
  for (int i = 0; i < n; ++i) f.cell[i] = static_cast<std::uint8_t>((k >> (1 + 4 * i)) & 15);
  return f;
}

bool is_free(std::uint8_t c) {
  return c != kItem && c != kOutside;
}

// Relabels the regions in order of first appearance, so that equal states have equal keys.
void normalise(Frontier& f, int n) {
  std::array<std::uint8_t, 16> map{};
  std::uint8_t next = 1;
  for (int i = 0; i < n; ++i) {
    if (!is_free(f.cell[i])) continue;
    if (map[f.cell[i]] == 0) map[f.cell[i]] = next++;
    f.cell[i] = map[f.cell[i]];
  }
}

struct Entry {
  int items = 0;
  int parent = -1;    // index of the state it came from in the previous layer
  bool item = false;  // whether this step placed an item
};

GridPacking compute(int width, int height) {
  // Columns run along the narrower side.
  const bool transpose = width > height;
  const int n = transpose ? height : width;  // columns
  const int rows = transpose ? width : height;
  LFGEN_CHECK(n >= 1 && n <= kMaxPackingNarrowSide && rows >= 1);

  // layers[c]: the states after c cells, sorted by key, with their best entries.
  std::vector<std::vector<std::pair<Key, Entry>>> layers(1);
  Frontier start;
  start.cell.fill(kOutside);
  layers[0].push_back({pack(start, n), Entry{}});
  for (int c = 0; c < n * rows; ++c) {
    const int x = c % n;
    std::map<Key, Entry> next;
    auto offer = [&](Frontier f, int items, int parent, bool item) {
      normalise(f, n);
      const Key k = pack(f, n);
      auto [it, fresh] = next.try_emplace(k, Entry{items, parent, item});
      if (!fresh && items > it->second.items) it->second = Entry{items, parent, item};
    };
    const auto& layer = layers.back();
    for (int p = 0; p < static_cast<int>(layer.size()); ++p) {
      const Frontier f = unpack(layer[p].first, n);
      const int items = layer[p].second.items;
      const std::uint8_t up = f.cell[x];  // the cell above, leaving the frontier
      const std::uint8_t left = x > 0 ? f.cell[x - 1] : kOutside;
      // An item: no item above or to the left, and the region above must live on elsewhere
      // in the frontier, or be the only one (then it is closed: nothing free may follow).
      if (up != kItem && left != kItem && !f.closed) {
        Frontier g = f;
        g.cell[x] = kItem;
        bool ok = true;
        if (is_free(up)) {
          const bool lives_on =
              std::find(g.cell.begin(), g.cell.begin() + n, up) != g.cell.begin() + n;
          if (!lives_on) {
            const bool others = std::any_of(g.cell.begin(), g.cell.begin() + n, is_free);
            if (others) ok = false;
            g.closed = true;
          }
        }
        if (ok) offer(g, items + 1, p, true);
      }
      // A free cell: joins the regions above and to the left (merging them), or starts one.
      if (!f.closed) {
        Frontier g = f;
        std::uint8_t label = kNew;
        if (is_free(left) && is_free(up)) {
          label = left;
          for (int i = 0; i < n; ++i) {
            if (g.cell[i] == up) g.cell[i] = left;
          }
        } else if (is_free(left)) {
          label = left;
        } else if (is_free(up)) {
          label = up;
        }
        g.cell[x] = label;
        offer(g, items, p, false);
      }
    }
    layers.emplace_back(next.begin(), next.end());
  }

  // The best final state: one free region on the frontier, or none left there but one closed.
  const auto& last = layers.back();
  int best = -1;
  for (int s = 0; s < static_cast<int>(last.size()); ++s) {
    const Frontier f = unpack(last[s].first, n);
    std::uint8_t regions = 0;
    for (int i = 0; i < n; ++i)
      regions = std::max(regions, is_free(f.cell[i]) ? f.cell[i] : regions);
    const bool valid = regions == 1 || (regions == 0 && f.closed);
    if (valid && (best < 0 || last[s].second.items > last[best].second.items)) best = s;
  }
  LFGEN_CHECK(best >= 0);  // every arena holds zero items

  GridPacking out;
  out.capacity = last[best].second.items;
  int s = best;
  for (int c = n * rows; c > 0; --c) {
    const Entry& e = layers[c][s].second;
    if (e.item) {
      const int col = (c - 1) % n, row = (c - 1) / n;
      out.cells.push_back(transpose ? std::pair{row, col} : std::pair{col, row});
    }
    s = e.parent;
  }
  std::sort(out.cells.begin(), out.cells.end(), [](const auto& a, const auto& b) {
    return std::pair{a.second, a.first} < std::pair{b.second, b.first};
  });
  LFGEN_CHECK(static_cast<int>(out.cells.size()) == out.capacity);
  return out;
}

}  // namespace

const GridPacking& max_grid_packing(int width, int height) {
  static std::mutex mu;
  static std::map<std::pair<int, int>, std::unique_ptr<GridPacking>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto& slot = cache[{width, height}];
  if (!slot) slot = std::make_unique<GridPacking>(compute(width, height));
  return *slot;
}

}  // namespace lfgen::env
