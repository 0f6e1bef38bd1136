// DeclaredProgram::compile: a declaration bound to one task (declared_program.h), and the
// cache that lets a batch's envs share one program.
#include "domains/declared/declared_program.h"

#include <algorithm>
#include <cmath>
#include <mutex>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/quote.h"

namespace lfgen::domains::declared {
namespace {

using oomdp::EffectKind;
using oomdp::ExprOp;

constexpr const char* kName = "declared_grid";

bool is_integer(double v) {
  return std::isfinite(v) && std::floor(v) == v;
}

}  // namespace

std::vector<double> param_values(const oomdp::LfDynamics& d, const oomdp::Task& task) {
  std::vector<double> v;
  for (const auto& ref : d.params) v.push_back(task.class_total(ref.cls, ref.param));
  return v;
}

int goal_index(const oomdp::LfDynamics& d, const oomdp::Task& task) {
  for (std::size_t g = 0; g < d.goal_names.size(); ++g) {
    if (d.goal_names[g] == task.goal()) return static_cast<int>(g);
  }
  throw Error(
      fmt::format("declared_grid: the task's goal {} has no predicate; the declaration's "
                  "goals are: {}",
                  quote(task.goal()), join(d.goal_names, JoinNames::kRaw)));
}

Body DeclaredProgram::body_at(int u) const {
  Body b;
  b.p[0] = u % w;
  b.p[1] = (u / w) % h;
  b.p[2] = u / (w * h);
  b.cell = cell(b.p[0], b.p[1], b.p[2]);
  return b;
}

Prog DeclaredProgram::bind(const oomdp::Expr& e, const std::vector<double>& params) {
  Prog p;
  p.begin = static_cast<std::int32_t>(code.size());
  for (const auto& i : e.code) {
    Instr b{i.op, static_cast<std::int16_t>(i.index), i.value, i.mask};
    if (i.op == ExprOp::kParam) {
      b.op = ExprOp::kConst;
      b.value = params[i.index];
    }
    if (i.op == ExprOp::kPos || i.op == ExprOp::kStart) {
      b.index = static_cast<std::int16_t>(body_of(i.index));
    }
    code.push_back(b);
  }
  p.end = static_cast<std::int32_t>(code.size());
  return p;
}

Term DeclaredProgram::term(Prog p) const {
  Term t{ExprOp::kConst, 0, 0, p};
  if (p.end - p.begin == 1) {
    const Instr& i = code[p.begin];
    if (i.op == ExprOp::kPos || i.op == ExprOp::kStart || i.op == ExprOp::kCounter ||
        i.op == ExprOp::kHeld) {
      t = {i.op, i.index, i.mask, p};
    }
  }
  return t;
}

int DeclaredProgram::body_of(int entity) const {
  if (entity < 0) return 0;
  if (counts[entity] == 0) {
    throw Error(fmt::format(
        "{}: the declaration reads where {} is, so a task must place at least one; this one "
        "places none ({} = 0)",
        kName, quote(dyn->entities[entity].name), quote(dyn->entities[entity].count.text)));
  }
  return first_body[entity];
}

std::shared_ptr<const DeclaredProgram> DeclaredProgram::compile(
    std::shared_ptr<const oomdp::LfDynamics> dynamics, const oomdp::Task& task,
    const std::map<std::string, double>& options, const Json& layout, env::TaskRole role) {
  auto out = std::make_shared<DeclaredProgram>();
  DeclaredProgram& p = *out;
  p.dyn = std::move(dynamics);
  const oomdp::LfDynamics& d = *p.dyn;
  p.act_space = env::Space::discrete(static_cast<int>(d.actions.size()));
  const std::vector<double> params = param_values(d, task);
  // The arena: one object of each size parameter's class, integral sides within the limits.
  std::vector<int> axes = {d.width_param, d.height_param};
  if (d.dims == 3) axes.push_back(d.depth_param);
  for (int axis : axes) {
    const oomdp::ParamRef& ref = d.params[axis];
    int objects = 0;
    for (const auto& o : task.objects()) objects += o.cls == ref.cls;
    if (objects != 1) {
      throw Error(
          fmt::format("{}: the grid's size is {}, so the task needs exactly one object of "
                      "class {}; this one has {}",
                      kName, ref.str(), ref.cls, objects));
    }
    const double v = params[axis];
    if (!is_integer(v) || v < d.min_side || v > d.max_side) {
      throw Error(
          fmt::format("{}: {} = {} is out of range; it must be an integer in [{}, {}] cells", kName,
                      ref.str(), v, d.min_side, d.max_side));
    }
  }
  p.w = static_cast<int>(params[d.width_param]);
  p.h = static_cast<int>(params[d.height_param]);
  p.depth = d.dims == 3 ? static_cast<int>(params[d.depth_param]) : 1;
  p.pz = d.dims == 3 ? 1 : 0;
  p.stride = p.w + 2;
  p.plane = p.stride * (p.h + 2);
  p.cells = p.w * p.h * p.depth;
  const int steps[6] = {1, -1, p.stride, -p.stride, p.plane, -p.plane};
  std::copy(steps, steps + 6, p.axis_step);
  const int g = goal_index(d, task);

  // Counts and initial counters: integers within their limits. Their expressions read task
  // parameters only (the reader refuses the state there), so the bound code is constants and
  // operators.
  auto constant = [&](const oomdp::Expr& e) {
    const Prog b = p.bind(e, params);
    double v = 1.0;
    if (b.begin != b.end) {
      double st[oomdp::kMaxExprStack + 1];
      int n = 0;
      for (int k = b.begin; k < b.end; ++k) {
        const Instr& i = p.code[k];
        if (i.op == ExprOp::kConst) {
          st[n++] = i.value;
        } else if (i.op == ExprOp::kNot) {
          st[n - 1] = st[n - 1] == 0.0 ? 1.0 : 0.0;
        } else if (i.op == ExprOp::kNeg) {
          st[n - 1] = -st[n - 1];
        } else {
          const double rhs = st[--n];
          st[n - 1] = oomdp::apply_binary(i.op, st[n - 1], rhs);
        }
      }
      v = st[0];
    }
    p.code.resize(b.begin);
    return v;
  };
  p.grid_size = static_cast<std::size_t>(p.plane) * static_cast<std::size_t>(p.depth + 2 * p.pz);
  int bodies = 1;
  p.body_entity.push_back(-1);
  for (std::size_t k = 0; k < d.entities.size(); ++k) {
    const oomdp::DeclaredEntity& ent = d.entities[k];
    const double v = constant(ent.count);
    if (!is_integer(v) || v < 0 || v > ent.max) {
      throw Error(fmt::format("{}: {} count {} = {} is not allowed; it must be an integer in 0..{}",
                              kName, ent.name, quote(ent.count.text), v, ent.max));
    }
    const int n = static_cast<int>(v);
    p.counts.push_back(n);
    if (ent.occupies) {
      p.first_body.push_back(-1);
      p.items += n;
    } else {
      p.first_body.push_back(bodies);
      for (int i = 0; i < n; ++i) p.body_entity.push_back(static_cast<int>(k));
      bodies += n;
      p.tokens += n;
    }
  }
  if (p.items + p.tokens > oomdp::kMaxDeclaredEntities) {
    throw Error(fmt::format("{}: {} entities, more than the {} a task may hold", kName,
                            p.items + p.tokens, oomdp::kMaxDeclaredEntities));
  }
  for (const auto& c : d.counters) {
    const double v = c.init.code.empty() ? 0.0 : constant(c.init);
    if (!is_integer(v) || v < 0 || v > c.max) {
      throw Error(fmt::format("{}: counter {} starts at {} = {}; it must be an integer in 0..{}",
                              kName, c.name, quote(c.init.text), v, c.max));
    }
    p.init.push_back(v);
    p.counter_max.push_back(c.max);
  }

  // Capacity: the placement rules decide how many entities an arena holds.
  const bool packed = d.spaced || d.connected;
  if (packed) {
    if (p.items > env::reference_packing_capacity(p.w, p.h)) {
      if (std::min(p.w, p.h) > env::kMaxPackingNarrowSide) {
        throw Error(
            fmt::format("{}: {} entities in a {} x {} arena are more than its reference "
                        "packing holds ({}); use fewer entities",
                        kName, p.items, p.w, p.h, env::reference_packing_capacity(p.w, p.h)));
      }
      p.packing = &env::max_grid_packing(p.w, p.h);
      if (p.items > p.packing->capacity) {
        throw Error(fmt::format(
            "{}: {} entities cannot be placed in a {} x {} arena: {}every free cell must be "
            "reachable, and this size holds at most {}; use a larger arena or fewer entities",
            kName, p.items, p.w, p.h, d.spaced ? "entities may not share an edge and " : "",
            p.packing->capacity));
      }
    }
  }
  p.check_room();

  // Rules, effects and the goal, bound to this task.
  for (const auto& a : d.actions) {
    p.action_rules.push_back(static_cast<std::int32_t>(p.rules.size()));
    for (const auto& r : a.rules) {
      BoundRule rule;
      rule.when = p.bind(r.when, params);
      rule.begin = static_cast<std::int32_t>(p.effects.size());
      for (const auto& e : r.effects) {
        BoundEffect b{e.kind,
                      static_cast<std::int16_t>(e.index),
                      static_cast<std::int16_t>(e.amount),
                      p.bind(e.value, params),
                      0.0F,
                      true};
        if (e.kind == EffectKind::kEvent) {
          const oomdp::DeclaredEvent& ev = d.events[e.index];
          b.reward = static_cast<float>(options.at(ev.option));
          b.applies = !ev.source_tasks_only || role == env::TaskRole::kSource;
        }
        p.effects.push_back(b);
      }
      rule.end = static_cast<std::int32_t>(p.effects.size());
      p.rules.push_back(rule);
    }
  }
  p.action_rules.push_back(static_cast<std::int32_t>(p.rules.size()));
  p.goal = p.bind(d.goals[g], params);

  // Options.
  for (const auto& [k, v] : options) {
    if (k != "max_steps" && !(std::fabs(v) <= 1e9)) {
      throw Error(fmt::format("{}: option {} = {} must be a number in [-1e9, 1e9]", kName, k, v));
    }
  }
  const double ms = options.at("max_steps");
  if (!is_integer(ms) || ms < 1 || ms > 100000) {
    throw Error(
        fmt::format("{}: option max_steps = {} must be an integer in 1..100000", kName, ms));
  }
  p.max_steps = static_cast<int>(ms);
  p.step_reward = static_cast<float>(options.at(d.step_option));
  p.goal_reward = static_cast<float>(options.at(d.goal_option));

  p.bind_observation(params, g);
  if (!layout.is_null()) {
    p.read_layout(layout);
    p.fixed = true;
  }
  return out;
}

// Every draw finds a cell: each entity's region holds it after those placed before it (all of
// them, at worst, in that region), and so does the agent's (packed placements: the packing
// holds the occupying entities and the agent). Finds pre_cells too.
void DeclaredProgram::check_room() {
  const oomdp::LfDynamics& d = *dyn;
  const bool packed = d.spaced || d.connected;
  const std::string size =
      d.dims == 3 ? fmt::format("{} x {} x {}", w, h, depth) : fmt::format("{} x {}", w, h);
  int occupied = 0;
  auto region_cells = [&](const oomdp::DeclaredEntity& e) {
    return e.region == oomdp::Region::kAny ? cells : w * h;
  };
  auto apart = [&](const std::vector<int>& of, int self, int instance) {
    int n = 0;
    for (int a : of) n += a == self ? instance : counts[a];
    return n;
  };
  for (std::size_t k = 0; k < d.entities.size(); ++k) {
    const oomdp::DeclaredEntity& ent = d.entities[k];
    if (counts[k] == 0) continue;
    if (ent.occupies) {
      if (pre_entity < 0 && occupied == 0 && ent.keeps_connected) {
        // Placed first: its cells are the same in every episode, those of the empty grid.
        pre_entity = static_cast<int>(k);
        std::vector<std::uint8_t> grid(grid_size, oomdp::kKindBorder), seen(grid_size, 0);
        for (int u = 0; u < cells; ++u) grid[body_at(u).cell] = 0;
        std::vector<std::int32_t> queue(2 * grid_size, 0);
        pre_cells.assign(static_cast<std::size_t>(cells), 0);
        const int lo = 0, n = region_cells(ent);
        pre_cells.resize(static_cast<std::size_t>(
            connected_cells(grid, seen, queue.data(), lo, n, pre_cells.data())));
        if (pre_cells.empty()) continue;  // left out in every episode
      }
      if (!packed && !ent.optional && occupied + counts[k] > region_cells(ent)) {
        throw Error(fmt::format("{}: {} entities do not fit a {} grid{}", kName,
                                occupied + counts[k], size,
                                ent.region == oomdp::Region::kAny ? "" : "'s floor"));
      }
      occupied += counts[k];
      continue;
    }
    for (int i = 0; i < counts[k]; ++i) {
      const int left = region_cells(ent) - occupied - apart(ent.apart_from, int(k), i);
      if (left < 1 && ent.otherwise < 0) {
        throw Error(fmt::format("{}: no cell is left for {} in a {} grid; use a larger grid", kName,
                                quote(ent.name), size));
      }
      if (ent.otherwise >= 0) body_of(ent.otherwise);  // it must be placed
    }
  }
  if (!packed && cells - occupied - apart(d.agent_apart_from, -1, 0) < 1) {
    if (d.agent_otherwise < 0) {
      throw Error(fmt::format("{}: {} entities and the agent do not fit a {} {}", kName, occupied,
                              size, d.dims == 3 ? "grid" : "arena"));
    }
    body_of(d.agent_otherwise);
  }
}

// The observation: the blocks in order, then the goal vectors; its space; the beams' table.
void DeclaredProgram::bind_observation(const std::vector<double>& params, int g) {
  const oomdp::LfDynamics& d = *dyn;
  slot_of_kind.assign(2 + d.entities.size(), -1);
  for (std::size_t s = 0; s < d.beam_slots.size(); ++s) {
    for (std::size_t kind = 0; kind < slot_of_kind.size(); ++kind) {
      if ((d.beam_slots[s] >> kind) & 1ULL) slot_of_kind[kind] = static_cast<int>(s);
    }
  }
  slots = static_cast<int>(d.beam_slots.size());
  cell_size = static_cast<float>(d.cell_size);
  // Positions lie in [0, (max_side - 1) * cell_size] m whatever the task's size.
  const float position_high = static_cast<float>(d.max_side - 1) * cell_size;
  std::vector<float> high;
  for (const auto& b : d.blocks) {
    Block out{b.kind, 0, 0};
    switch (b.kind) {
      case oomdp::ObsBlockKind::kBeams:
        high.insert(high.end(), static_cast<std::size_t>(d.beams) * static_cast<std::size_t>(slots),
                    1.0F);
        break;
      case oomdp::ObsBlockKind::kCounters:
        high.insert(high.end(), d.observed_counters.size(), static_cast<float>(d.counter_high));
        break;
      case oomdp::ObsBlockKind::kPositions:
        out.begin = static_cast<std::int32_t>(obs_bodies.size());
        for (int e : b.bodies) obs_bodies.push_back(body_of(e));
        out.end = static_cast<std::int32_t>(obs_bodies.size());
        high.insert(high.end(), b.bodies.size() * static_cast<std::size_t>(d.dims), position_high);
        break;
      case oomdp::ObsBlockKind::kFlags:
        out.begin = static_cast<std::int32_t>(flags.size());
        for (const auto& f : b.flags) flags.push_back(term(bind(f, params)));
        out.end = static_cast<std::int32_t>(flags.size());
        high.insert(high.end(), b.flags.size(), 1.0F);
        break;
    }
    blocks.push_back(out);
  }
  if (d.goal_conditioned) {
    const oomdp::GoalVectors& gv = d.goal_vectors[g];
    for (const auto& e : gv.achieved) achieved.push_back(term(bind(e, params)));
    for (const auto& e : gv.desired) desired.push_back(term(bind(e, params)));
    match = gv.match;
    tolerance = static_cast<float>(gv.tolerance) * cell_size;
    const int size = static_cast<int>(gv.achieved.size());
    goal_layout = {static_cast<int>(high.size()), static_cast<int>(high.size()) + size, size};
    high.insert(high.end(), 2 * static_cast<std::size_t>(size), position_high);
  }
  const int n_obs = static_cast<int>(high.size());
  obs_space = env::Space::box({n_obs}, std::vector<float>(n_obs, 0.0F), std::move(high));
  for (int diag = 0; diag < 2; ++diag) {
    const double step = diag ? std::sqrt(2.0) : 1.0;
    prox[diag].assign(static_cast<std::size_t>(2 * stride + 2 * (h + 2)), 0.0F);
    for (std::size_t k = 0; k < prox[diag].size(); ++k) {
      const double v = 1.0 - static_cast<double>(k) * step / d.beam_range;
      prox[diag][k] = v > 0.0 ? static_cast<float>(v) : 0.0F;
    }
  }
}

std::shared_ptr<const DeclaredProgram> shared_program(
    const std::shared_ptr<const oomdp::LfDynamics>& dynamics, const oomdp::Task& task,
    const std::map<std::string, double>& options, const Json& layout, env::TaskRole role) {
  struct Entry {
    const oomdp::LfDynamics* dynamics;
    oomdp::Task task;
    std::map<std::string, double> options;
    Json layout;
    env::TaskRole role;
    std::weak_ptr<const DeclaredProgram> program;
  };
  // A live program keeps its declaration alive, so a live entry's pointer names it alone.
  static std::mutex mutex;
  static auto* cache = new std::vector<Entry>;  // never torn down before its users
  {
    const std::lock_guard<std::mutex> lock(mutex);
    std::erase_if(*cache, [](const Entry& e) { return e.program.expired(); });
    for (const Entry& e : *cache) {
      if (e.dynamics == dynamics.get() && e.role == role && e.task == task &&
          e.options == options && e.layout == layout) {
        if (auto p = e.program.lock()) return p;
      }
    }
  }
  auto program = DeclaredProgram::compile(dynamics, task, options, layout, role);
  const std::lock_guard<std::mutex> lock(mutex);
  cache->push_back({dynamics.get(), task, options, layout, role, program});
  return program;
}

}  // namespace lfgen::domains::declared
