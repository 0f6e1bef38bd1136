// The lf_dynamics reader's observation blocks and goals: predicates or goal vectors
// (lf_dynamics_sections.h).
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "base/error.h"
#include "base/quote.h"
#include "oomdp/lf_dynamics_sections.h"

namespace lfgen::oomdp {

void DynamicsReader::read_observation(const YAML::Node& obs) {
  const std::string k = "lf_dynamics.observation";
  if (!obs.IsSequence()) r_.fail(obs, k, "must be a list of blocks, e.g. [{beams: 8, ...}]");
  bool beams = false, counters = false;
  for (std::size_t index = 0; index < obs.size(); ++index) {
    const YAML::Node b = obs[index];
    // Keys under the list carry the block's index: lf_dynamics.observation[1].high.
    const std::string bk = fmt::format("{}[{}]", k, index);
    r_.require_map(b, bk,
                   "a block is {beams: N, range: R, classes: [...]}, {counters: [...]}, "
                   "{positions: [...]} or {flags: [...]}");
    if (b["beams"].IsDefined()) {
      d_.blocks.push_back({ObsBlockKind::kBeams, {}, {}});
      r_.check_keys(b, bk, {"beams", "range", "classes"});
      if (beams) r_.fail(b, bk, "one beams block at most");
      beams = true;
      d_.beams = small_int(b["beams"], bk + ".beams", 4, 8);
      if (d_.beams != 4 && d_.beams != 8) {
        r_.fail(b["beams"], bk + ".beams", "must be 8 (45-degree steps) or 4 (90-degree steps)");
      }
      if (d_.headings == 0) r_.fail(b, bk + ".beams", "beams need a heading (agent.headings: 4)");
      d_.beam_range = r_.number(r_.require(b, "range", bk, "range: R (cells)"), bk + ".range");
      if (!(d_.beam_range > 0) || d_.beam_range > 1000) {
        r_.fail(b["range"], bk + ".range", "must be a number of cells in (0, 1000]");
      }
      const YAML::Node cl = r_.require(b, "classes", bk, "list the classes the beams see");
      if (!cl.IsSequence() || cl.size() == 0) {
        r_.fail(cl, bk + ".classes", "must list classes on the grid, one slot each");
      }
      for (const auto& c : cl) {
        const std::string name = known_class(c, bk + ".classes").name;
        const std::uint64_t kinds =
            name == d_.border ? (1ULL << kKindBorder) : d_.kinds_of_class(name);
        if (kinds == 0) {
          r_.fail(c, bk + ".classes",
                  quote(name) +
                      " is never on the grid (neither grid.border nor an entity that occupies "
                      "a cell), so its slot would always be 0");
        }
        for (std::uint64_t seen : d_.beam_slots) {
          if (seen == kinds) r_.fail(c, bk + ".classes", quote(name) + " is listed twice");
        }
        d_.beam_slots.push_back(kinds);
      }
    } else if (b["positions"].IsDefined()) {
      r_.check_keys(b, bk, {"positions"});
      const YAML::Node pl = b["positions"];
      if (!pl.IsSequence() || pl.size() == 0) {
        r_.fail(pl, bk + ".positions", "must list the agent or entities, e.g. [agent, cube]");
      }
      if (d_.cell_size == 0.0) {
        r_.fail(b, bk + ".positions",
                "positions are in metres: give grid.cell_size (metres per cell)");
      }
      ObsBlock block{ObsBlockKind::kPositions, {}, {}};
      for (const auto& n : pl) {
        const std::string name = r_.string(n, bk + ".positions");
        block.bodies.push_back(name == "agent" ? -1 : earlier_token(n, bk + ".positions", nullptr));
      }
      d_.blocks.push_back(std::move(block));
    } else if (b["flags"].IsDefined()) {
      r_.check_keys(b, bk, {"flags"});
      const YAML::Node fl = b["flags"];
      if (!fl.IsSequence() || fl.size() == 0) {
        r_.fail(fl, bk + ".flags", "must list expressions, e.g. [closed, \"held(cube)\"]");
      }
      ObsBlock block{ObsBlockKind::kFlags, {}, {}};
      for (const auto& n : fl) block.flags.push_back(compile(n, bk + ".flags", true));
      d_.blocks.push_back(std::move(block));
    } else if (b["counters"].IsDefined()) {
      d_.blocks.push_back({ObsBlockKind::kCounters, {}, {}});
      r_.check_keys(b, bk, {"counters", "high"});
      if (counters) r_.fail(b, bk, "one counters block at most");
      counters = true;
      const YAML::Node cl = b["counters"];
      if (!cl.IsSequence()) r_.fail(cl, bk + ".counters", "must list counters");
      for (const auto& c : cl) {
        d_.observed_counters.push_back(
            counter_named(r_.string(c, bk + ".counters"), c, bk + ".counters"));
      }
      if (const YAML::Node h = b["high"]; h.IsDefined()) {
        d_.counter_high = r_.number(h, bk + ".high");
        if (!(d_.counter_high > 0)) r_.fail(h, bk + ".high", "must be > 0");
      }
      // Counters are held in [0, max] (the env clamps them), so the block's bounds [0, high]
      // hold every value when no observed counter's max is above high.
      for (std::size_t i = 0; i < d_.observed_counters.size(); ++i) {
        const DeclaredCounter& c = d_.counters[d_.observed_counters[i]];
        if (c.max > d_.counter_high) {
          r_.fail(b["high"].IsDefined() ? b["high"] : cl[i], bk + ".high",
                  fmt::format("counter {} may reach its max {}, above high {}, and the "
                              "observation would leave its bounds [0, high]; give high: {} or "
                              "more, or {}: {{max: {}}} or less under agent.counters",
                              quote(c.name), c.max, d_.counter_high, c.max, escape(c.name),
                              d_.counter_high));
        }
      }
    } else {
      r_.fail(b, bk, "unknown block; valid blocks: beams, counters, positions, flags");
    }
  }
  if (d_.blocks.empty()) r_.fail(obs, k, "the observation is empty");
}

void DynamicsReader::read_goals(const YAML::Node& g) {
  const std::string k = "lf_dynamics.goals";
  r_.require_map(g, k, "map each goal of the spec's goals to a predicate");
  std::map<std::string, Expr> by_goal;
  std::map<std::string, GoalVectors> vectors;
  int kinds[2] = {0, 0};  // predicates, goal vectors
  for (const auto& kv : g) {
    const std::string goal = r_.key(kv.first, k);
    if (!domain_.has_goal(goal)) {
      r_.fail(kv.first, k + "." + goal,
              fmt::format("{} is not in goals; valid: {}", quote(goal), join(domain_.goals())));
    }
    if (by_goal.count(goal)) r_.fail(kv.first, k + "." + goal, "given twice");
    if (kv.second.IsMap()) {
      if (kinds[0] > 0) {
        r_.fail(kv.second, k + "." + goal,
                "goals are all predicates or all goal vectors {achieved, desired} (the "
                "observation's layout may not change with the task's goal)");
      }
      ++kinds[1];
      vectors[goal] = read_goal_vectors(kv.second, k + "." + goal);
      const GoalVectors& first = vectors.begin()->second;
      if (vectors[goal].achieved.size() != first.achieved.size()) {
        r_.fail(kv.second, k + "." + goal,
                fmt::format("has {} components and another goal {}: every goal's vectors have "
                            "the same size (the observation's layout)",
                            vectors[goal].achieved.size(), first.achieved.size()));
      }
      by_goal[goal] = Expr{};
      continue;
    }
    if (kinds[1] > 0) {
      r_.fail(kv.second, k + "." + goal,
              "goals are all predicates or all goal vectors {achieved, desired}");
    }
    ++kinds[0];
    Expr e = compile(kv.second, k + "." + goal, true);
    if (const auto v = constant_value(e); v && *v == 0.0) {
      r_.fail(kv.second, k + "." + goal, "always false: the goal could never be reached");
    }
    by_goal[goal] = std::move(e);
  }
  d_.goal_conditioned = kinds[1] > 0;
  for (const auto& goal : domain_.goals()) {
    auto it = by_goal.find(goal);
    if (it == by_goal.end()) {
      r_.fail(g, k + "." + goal, "missing: every goal in goals needs a predicate here");
    }
    d_.goal_names.push_back(goal);
    d_.goals.push_back(it->second);
    if (d_.goal_conditioned) d_.goal_vectors.push_back(vectors[goal]);
  }
}

// {achieved: V, desired: V, match: [...], tolerance: T}; V is an entity (agent or a token: its
// position) or a list of expressions in cells.
GoalVectors DynamicsReader::read_goal_vectors(const YAML::Node& n, const std::string& k) {
  r_.check_keys(n, k, {"achieved", "desired", "match", "tolerance"});
  if (d_.cell_size == 0.0) {
    r_.fail(n, k, "goal vectors are written in metres: give grid.cell_size (metres per cell)");
  }
  GoalVectors v;
  auto vec = [&](const char* which, std::vector<Expr>& out) {
    const std::string key = k + "." + which;
    const YAML::Node x =
        r_.require(n, which, k, "an entity (agent, cube) or a list of expressions in cells");
    if (x.IsScalar()) {
      const std::string name = r_.string(x, key);
      if (name != "agent") earlier_token(x, key, nullptr);
      static const char* const kAxes[3] = {"x", "y", "z"};
      for (int a = 0; a < d_.dims; ++a) {
        out.push_back(compile_expr(r_, x, key, ExprNames{&domain_, &d_, true},
                                   std::string(kAxes[a]) + "(" + name + ")"));
      }
      return;
    }
    if (!x.IsSequence() || x.size() == 0 || x.size() > 16) {
      r_.fail(x, key, "must be an entity or a list of 1 to 16 expressions");
    }
    for (const auto& e : x) out.push_back(compile(e, key, true));
  };
  vec("achieved", v.achieved);
  vec("desired", v.desired);
  if (v.achieved.size() != v.desired.size()) {
    r_.fail(n, k,
            fmt::format("achieved has {} components and desired {}; they must match",
                        v.achieved.size(), v.desired.size()));
  }
  v.match.assign(v.achieved.size(), GoalMatch::kEqual);
  if (const YAML::Node m = n["match"]; m.IsDefined()) {
    if (!m.IsSequence() || m.size() != v.achieved.size()) {
      r_.fail(m, k + ".match",
              fmt::format("must list {} tests, one per component: equal, at_least, at_most or "
                          "any",
                          v.achieved.size()));
    }
    bool tested = false;
    for (std::size_t i = 0; i < m.size(); ++i) {
      const std::string t = r_.string(m[i], k + ".match");
      if (t == "equal") {
        v.match[i] = GoalMatch::kEqual;
      } else if (t == "at_least") {
        v.match[i] = GoalMatch::kAtLeast;
      } else if (t == "at_most") {
        v.match[i] = GoalMatch::kAtMost;
      } else if (t == "any") {
        v.match[i] = GoalMatch::kAny;
      } else {
        r_.fail(m[i], k + ".match",
                quote(t) + " is not a test; valid: equal, at_least, at_most, any");
      }
      tested |= v.match[i] != GoalMatch::kAny;
    }
    if (!tested) r_.fail(m, k + ".match", "every component is 'any': the goal always holds");
  }
  if (const YAML::Node t = n["tolerance"]; t.IsDefined()) {
    v.tolerance = r_.number(t, k + ".tolerance");
    if (!(v.tolerance > 0.0) || v.tolerance > 1e6) {
      r_.fail(t, k + ".tolerance", "must be a number of cells in (0, 1e6], e.g. 0.5");
    }
  }
  return v;
}

}  // namespace lfgen::oomdp
