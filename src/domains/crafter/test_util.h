// Test helpers of the crafter domain: tasks written inline, envs with fixed layouts.
#pragma once

#include <memory>
#include <string>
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
                                      std::map<std::string, double> values = {}) {
  env::EnvOptions o;
  o.values = std::move(values);
  o.layout = layout;
  return env::make_env(name, task, o);
}

// Steps with one action; returns the result, writes the observation.
inline env::StepResult act(env::Env& e, int a, std::vector<float>& obs) {
  const float x[1] = {static_cast<float>(a)};
  return e.step(x, obs);
}

}  // namespace lfgen::domains::crafter::testing
