// Test helpers of the crafter domain: tasks written inline, envs with fixed layouts.
#pragma once

#include <memory>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "env/registry.h"
#include "oomdp/task.h"

namespace lfgen::domains::crafter::testing {

inline oomdp::Task crafter_task(const std::string& goal, double width, double height, int trees,
                                int rocks, int tables, int wood = 0, int stone = 0) {
  return oomdp::Task(goal,
                     {{"arena", "wall", {{"width", width}, {"height", height}}},
                      {"trees", "tree", {{"count", double(trees)}}},
                      {"rocks", "rock", {{"count", double(rocks)}}},
                      {"table", "crafting_table", {{"count", double(tables)}}},
                      {"robot", "agent", {{"wood", double(wood)}, {"stone", double(stone)}}}});
}

inline std::unique_ptr<env::Env> make(const std::string& name, const oomdp::Task& task,
                                      const Json& layout = nullptr,
                                      std::map<std::string, double> values = {},
                                      env::TaskRole role = env::TaskRole::kTarget) {
  env::EnvOptions o;
  o.values = std::move(values);
  o.layout = layout;
  o.role = role;
  return env::make_env(name, task, o);
}

// The placement rules of grid_env.h on a w x h arena: distinct cells inside it, no two items
// sharing an edge, the free cells one non-empty 4-connected region, every item a free neighbour.
inline bool valid_grid_placement(int w, int h, const std::vector<std::pair<int, int>>& items) {
  std::vector<int> grid(static_cast<std::size_t>(w * h), 0);
  for (const auto& [x, y] : items) {
    if (x < 0 || x >= w || y < 0 || y >= h || grid[y * w + x]) return false;
    grid[y * w + x] = 1;
  }
  const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
  int free_cells = 0, start = -1;
  for (int c = 0; c < w * h; ++c) {
    const int x = c % w, y = c / w;
    bool free_neighbour = false;
    for (int d = 0; d < 4; ++d) {
      const int nx = x + dx[d], ny = y + dy[d];
      if (nx < 0 || nx >= w || ny < 0 || ny >= h) continue;
      if (grid[c] && grid[ny * w + nx]) return false;  // two items share an edge
      free_neighbour |= !grid[ny * w + nx];
    }
    if (grid[c] && !free_neighbour) return false;
    if (!grid[c]) {
      ++free_cells;
      if (start < 0) start = c;
    }
  }
  if (free_cells == 0) return false;
  std::vector<char> seen(grid.size(), 0);
  std::queue<int> q;
  q.push(start);
  seen[start] = 1;
  int reached = 0;
  while (!q.empty()) {
    const int c = q.front();
    q.pop();
    ++reached;
    for (int d = 0; d < 4; ++d) {
      const int nx = c % w + dx[d], ny = c / w + dy[d];
      if (nx < 0 || nx >= w || ny < 0 || ny >= h) continue;
      const int nc = ny * w + nx;
      if (!grid[nc] && !seen[nc]) {
        seen[nc] = 1;
        q.push(nc);
      }
    }
  }
  return reached == free_cells;
}

// Steps with one action; returns the result, writes the observation.
inline env::StepResult act(env::Env& e, int a, std::vector<float>& obs) {
  const float x[1] = {static_cast<float>(a)};
  return e.step(x, obs);
}

}  // namespace lfgen::domains::crafter::testing
