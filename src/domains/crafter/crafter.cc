#include "domains/crafter/crafter.h"

#include <cmath>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/quote.h"
#include "domains/crafter/grid_env.h"
#include "domains/crafter/turtlebot_env.h"

namespace lfgen::domains::crafter {
namespace {

bool is_integer(double v) {
  return std::isfinite(v) && std::floor(v) == v;
}

// A count-like value: an integer in [0, hi].
int read_count(double v, const std::string& what, int hi, const std::string& env) {
  if (!is_integer(v) || v < 0 || v > hi) {
    throw Error(fmt::format("{}: {} = {} is not allowed; it must be an integer in 0..{}", env, what,
                            v, hi));
  }
  return static_cast<int>(v);
}

}  // namespace

const char* layout_key(Kind kind) {
  switch (kind) {
    case Kind::kTree:
      return "trees";
    case Kind::kRock:
      return "rocks";
    case Kind::kTable:
      return "tables";
    default:
      return "?";
  }
}

CrafterTask read_task(const oomdp::Task& task, const SizeLimits& limits, const std::string& env) {
  CrafterTask t;
  try {
    t.goal = parse_goal(task.goal());
  } catch (const Error& e) {
    throw Error(env + ": " + e.what());
  }
  static const std::map<std::string, std::set<std::string>> kClasses = {
      {"wall", {"width", "height"}},
      {"tree", {"count"}},
      {"rock", {"count"}},
      {"crafting_table", {"count"}},
      {"agent", {"wood", "stone"}}};
  int walls = 0, agents = 0;
  for (const auto& o : task.objects()) {
    auto it = kClasses.find(o.cls);
    if (it == kClasses.end()) {
      throw Error(fmt::format(
          "{}: object {} has class {}, which the crafter envs do not know; known classes: "
          "wall, tree, rock, crafting_table, agent",
          env, quote(o.name), quote(o.cls)));
    }
    for (const auto& [param, value] : o.values) {
      if (!it->second.count(param)) {
        throw Error(fmt::format("{}: object {} (class {}) has parameter {}, unknown here", env,
                                quote(o.name), escape(o.cls), quote(param)));
      }
    }
    for (const auto& param : it->second) {
      if (!o.has(param)) {
        throw Error(fmt::format("{}: object {} (class {}) lacks parameter '{}'", env, quote(o.name),
                                o.cls, param));
      }
    }
    walls += o.cls == "wall";
    agents += o.cls == "agent";
  }
  if (walls != 1) {
    throw Error(fmt::format(
        "{}: a crafter task needs exactly one object of class wall (the arena), this one has {}",
        env, walls));
  }
  if (agents > 1) {
    throw Error(fmt::format("{}: a crafter task has at most one object of class agent, not {}", env,
                            agents));
  }
  const oomdp::Object& arena = *task.first_of_class("wall");
  for (const char* p : {"width", "height"}) {
    const double v = arena.get(p);
    const bool ok =
        std::isfinite(v) && v >= limits.lo && v <= limits.hi && (!limits.integral || is_integer(v));
    if (!ok) {
      throw Error(fmt::format("{}: {}.{} = {} is out of range; it must be {} in [{}, {}] {}", env,
                              escape(arena.name), p, v, limits.integral ? "an integer" : "a number",
                              limits.lo, limits.hi, limits.unit));
    }
  }
  t.width = arena.get("width");
  t.height = arena.get("height");
  t.trees = read_count(task.class_total("tree", "count"), "tree.count (total)", kMaxTrees, env);
  t.rocks = read_count(task.class_total("rock", "count"), "rock.count (total)", kMaxRocks, env);
  t.tables = read_count(task.class_total("crafting_table", "count"), "crafting_table.count (total)",
                        kMaxTables, env);
  if (const auto* agent = task.first_of_class("agent")) {
    t.wood = read_count(agent->get("wood"), "agent.wood", kMaxStartWood, env);
    t.stone = read_count(agent->get("stone"), "agent.stone", kMaxStartStone, env);
  }
  return t;
}

std::vector<env::OptionInfo> shared_options(int max_steps) {
  return {
      {"max_steps", double(max_steps), "episode limit in steps (truncation)"},
      {"step_reward", -1.0, "reward of an ordinary step"},
      {"goal_reward", 1000.0, "reward of the step that reaches the goal (terminates)"},
      {"break_bonus", 50.0,
       "reward of a useful break (first min(2, trees) trees, first min(1, rocks) rocks), in "
       "source tasks only"},
  };
}

void check_step(const char* env, bool done, const env::Space& space,
                std::span<const float> action) {
  if (done) throw Error(std::string(env) + ": step() after the episode ended; call reset() first");
  if (action.size() != 1 || !space.contains(action)) {
    throw Error(fmt::format("{}: action {} is outside the action space {}", env,
                            action.empty() ? std::string("(none)") : fmt::format("{}", action[0]),
                            space.describe()));
  }
}

int read_max_steps(const std::map<std::string, double>& options, const std::string& env) {
  const double v = options.at("max_steps");
  if (!is_integer(v) || v < 1 || v > kMaxEpisodeSteps) {
    throw Error(fmt::format("{}: option max_steps = {} must be an integer in 1..{}", env, v,
                            kMaxEpisodeSteps));
  }
  return static_cast<int>(v);
}

Rewards read_rewards(const std::map<std::string, double>& options, env::TaskRole role,
                     const std::string& env) {
  Rewards r;
  for (const char* k : {"step_reward", "goal_reward", "break_bonus", "wall_penalty"}) {
    auto it = options.find(k);
    // Rewards are floats: a larger magnitude would not fit (and would overflow the returns).
    if (it != options.end() && !(std::fabs(it->second) <= 1e9)) {
      throw Error(
          fmt::format("{}: option {} = {} must be a number in [-1e9, 1e9]", env, k, it->second));
    }
  }
  r.step = static_cast<float>(options.at("step_reward"));
  r.goal = static_cast<float>(options.at("goal_reward"));
  r.break_bonus = static_cast<float>(options.at("break_bonus"));
  if (auto it = options.find("wall_penalty"); it != options.end()) {
    r.wall = static_cast<float>(it->second);
  }
  r.source_task = role == env::TaskRole::kSource;
  return r;
}

Json Inventory::to_json() const {
  return Json{{"wood", wood}, {"stone", stone}, {"stone_axe", axe}};
}

void register_envs(env::Registry& registry) {
  for (env::EnvInfo info : {GridEnv::info(), TurtlebotEnv::info()}) {
    // The break goal holds at reset when the starting inventory already has what it asks.
    info.goal_holds_at_reset = [name = info.name](const oomdp::Task& task, const env::EnvOptions&) {
      const CrafterTask t = read_task(task, {0.0, 1e9, false, "units"}, name);
      return t.goal == Goal::kBreak && t.wood >= t.wood_needed() && t.stone >= t.stone_needed();
    };
    info.role_shapes_rewards = true;  // the break bonus of source tasks
    registry.add(std::move(info));
  }
}

}  // namespace lfgen::domains::crafter
