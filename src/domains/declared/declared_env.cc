#include "domains/declared/declared_env.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/json_parse.h"
#include "base/quote.h"
#include "env/canvas.h"

namespace lfgen::domains::declared {
namespace {

using oomdp::EffectKind;
using oomdp::ExprOp;

// The 8 absolute directions, 45 degrees apart, counter-clockwise from +x.
constexpr int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDy[8] = {0, 1, 1, 1, 0, -1, -1, -1};

bool is_integer(double v) {
  return std::isfinite(v) && std::floor(v) == v;
}

}  // namespace

std::vector<env::OptionInfo> DeclaredEnv::options_of(const oomdp::LfDynamics& d) {
  std::vector<env::OptionInfo> o = {
      {"max_steps", double(d.max_steps), "episode limit in steps (truncation)"},
      {d.step_option, d.step_reward, "reward of an ordinary step"},
      {d.goal_option, d.goal_reward, "reward of the step that reaches the goal (terminates)"}};
  for (const auto& e : d.events) {
    o.push_back(
        {e.option, e.reward,
         "reward of event " + e.name + (e.source_tasks_only ? " (source tasks only)" : "")});
  }
  return o;
}

// Resets that goal_holds_at_reset samples for a goal-conditioned declaration.
constexpr std::uint64_t kResetProbes = 64;

env::EnvInfo DeclaredEnv::info() {
  env::EnvInfo i;
  i.name = kName;
  i.doc = "the spec's declarative LF dynamics (lf_dynamics:, docs/lf_dynamics.md)";
  i.options = {{"max_steps", 100.0, "episode limit (the declaration's max_steps by default)"}};
  i.make = [](const oomdp::Task& task,
              const env::EnvOptions& options) -> std::unique_ptr<env::Env> {
    if (!options.dynamics) {
      throw Error(
          "declared_grid runs a spec's lf_dynamics: section, and this spec has none; add one "
          "(docs/lf_dynamics.md) or name another LF env under envs:");
    }
    env::EnvInfo meta;
    meta.name = kName;
    meta.options = options_of(*options.dynamics);
    const auto resolved = env::resolve_options(meta, options);
    DeclaredEnv env(options.dynamics, task, resolved, options.layout, options.role);
    if (options.dynamics->goal_conditioned) {
      return std::make_unique<DeclaredGoalEnv>(std::move(env));
    }
    return std::make_unique<DeclaredEnv>(std::move(env));
  };
  i.goal_holds_at_reset = [](const oomdp::Task& task, const env::EnvOptions& options) {
    if (!options.dynamics) return false;
    if (!options.dynamics->goal_conditioned) return goal_holds_at_reset(*options.dynamics, task);
    // Goal vectors read the placed bodies: whether the placement always meets the goal is not
    // known without placing them. kResetProbes seeded resets all meeting it stand for "every
    // reset" (a workspace with one free cell, where agent, cube and target share it); a task
    // whose goal holds at half of its resets passes this with probability 2^-64.
    try {
      env::EnvInfo m;
      m.name = kName;
      m.options = options_of(*options.dynamics);
      DeclaredEnv env(options.dynamics, task, env::resolve_options(m, options), Json(),
                      options.role);
      std::vector<float> obs(env.observation_space().flat_size());
      const env::GoalLayout g = env.goal_layout();
      const std::span<const float> o(obs);
      for (std::uint64_t seed = 0; seed < kResetProbes; ++seed) {
        env.reset(seed, obs);
        if (!env.goal_success(o.subspan(g.achieved_offset, g.size),
                              o.subspan(g.desired_offset, g.size))) {
          return false;
        }
      }
      return true;
    } catch (const Error&) {
      return false;  // not buildable: can_build says why
    }
  };
  // Events may be rewarded in source tasks only; run folders record the role.
  i.role_shapes_rewards = true;
  return i;
}

void register_envs(env::Registry& registry) {
  registry.add(DeclaredEnv::info());
}

DeclaredEnv::Prog DeclaredEnv::bind(const oomdp::Expr& e, const std::vector<double>& params) {
  Prog p;
  p.begin = static_cast<std::int32_t>(code_.size());
  for (const auto& i : e.code) {
    Instr b{i.op, static_cast<std::int16_t>(i.index), i.value, i.mask};
    if (i.op == ExprOp::kParam) {
      b.op = ExprOp::kConst;
      b.value = params[i.index];
    }
    if (i.op == ExprOp::kPos || i.op == ExprOp::kStart) {
      b.index = static_cast<std::int16_t>(body_of(i.index));
    }
    code_.push_back(b);
  }
  p.end = static_cast<std::int32_t>(code_.size());
  return p;
}

DeclaredEnv::Term DeclaredEnv::term(Prog p) const {
  Term t{ExprOp::kConst, 0, 0, p};
  if (p.end - p.begin == 1) {
    const Instr& i = code_[p.begin];
    if (i.op == ExprOp::kPos || i.op == ExprOp::kStart || i.op == ExprOp::kCounter ||
        i.op == ExprOp::kHeld) {
      t = {i.op, i.index, i.mask, p};
    }
  }
  return t;
}

double DeclaredEnv::eval(Prog p) const {
  if (p.begin == p.end) return 1.0;
  double st[oomdp::kMaxExprStack + 1];
  int n = 0;
  for (const Instr *i = code_.data() + p.begin, *end = code_.data() + p.end; i != end; ++i) {
    switch (i->op) {
      case ExprOp::kConst:
      case ExprOp::kParam:
        st[n++] = i->value;
        break;
      case ExprOp::kCounter:
        st[n++] = counters_[i->index];
        break;
      case ExprOp::kFaced:
        st[n++] = (i->mask >> grid_[front()]) & 1ULL ? 1.0 : 0.0;
        break;
      case ExprOp::kPos:
        st[n++] = bodies_[i->index].p[i->mask];
        break;
      case ExprOp::kStart:
        st[n++] = start_[i->index].p[i->mask];
        break;
      case ExprOp::kHeld:
        st[n++] = held_ >= 0 && ((i->mask >> body_entity_[held_]) & 1ULL) ? 1.0 : 0.0;
        break;
      case ExprOp::kNot:
        st[n - 1] = st[n - 1] == 0.0 ? 1.0 : 0.0;
        break;
      case ExprOp::kNeg:
        st[n - 1] = -st[n - 1];
        break;
      default: {
        const double b = st[--n];
        st[n - 1] = oomdp::apply_binary(i->op, st[n - 1], b);
      }
    }
  }
  return st[0];
}

namespace {

// The task's value of each parameter the declaration names (totals over the class's objects).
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

}  // namespace

bool DeclaredEnv::goal_holds_at_reset(const oomdp::LfDynamics& d, const oomdp::Task& task) {
  const oomdp::Expr& goal = d.goals[goal_index(d, task)];
  if (d.goal_conditioned || goal.reads_faced() || goal.reads_bodies()) return false;
  // Evaluate with the counters' initial values: a tiny env-free interpreter of the same tables.
  const std::vector<double> params = param_values(d, task);
  auto eval = [&](const oomdp::Expr& e, const std::vector<double>& counters) {
    if (e.code.empty()) return 1.0;
    std::vector<double> st;
    for (const auto& i : e.code) {
      switch (i.op) {
        case ExprOp::kConst:
          st.push_back(i.value);
          break;
        case ExprOp::kParam:
          st.push_back(params[i.index]);
          break;
        case ExprOp::kCounter:
          st.push_back(counters[i.index]);
          break;
        case ExprOp::kFaced:
          st.push_back(0.0);
          break;
        case ExprOp::kNot:
          st.back() = st.back() == 0.0;
          break;
        case ExprOp::kNeg:
          st.back() = -st.back();
          break;
        default: {
          const double b = st.back();
          st.pop_back();
          double& a = st.back();
          switch (i.op) {
            case ExprOp::kAdd:
              a = a + b;
              break;
            case ExprOp::kSub:
              a = a - b;
              break;
            case ExprOp::kMul:
              a = a * b;
              break;
            case ExprOp::kDiv:
              a = b != 0.0 ? a / b : 0.0;
              break;
            case ExprOp::kLt:
              a = a < b;
              break;
            case ExprOp::kLe:
              a = a <= b;
              break;
            case ExprOp::kGt:
              a = a > b;
              break;
            case ExprOp::kGe:
              a = a >= b;
              break;
            case ExprOp::kEq:
              a = a == b;
              break;
            case ExprOp::kNe:
              a = a != b;
              break;
            case ExprOp::kAnd:
              a = a != 0.0 && b != 0.0;
              break;
            case ExprOp::kOr:
              a = a != 0.0 || b != 0.0;
              break;
            case ExprOp::kMin:
              a = std::min(a, b);
              break;
            case ExprOp::kMax:
              a = std::max(a, b);
              break;
            default:
              break;
          }
        }
      }
    }
    return st.back();
  };
  std::vector<double> counters;
  for (const auto& c : d.counters) counters.push_back(c.init.code.empty() ? 0.0 : eval(c.init, {}));
  return eval(goal, counters) != 0.0;
}

int DeclaredEnv::body_of(int entity) const {
  if (entity < 0) return 0;
  if (counts_[entity] == 0) {
    throw Error(fmt::format(
        "{}: the declaration reads where {} is, so a task must place at least one; this one "
        "places none ({} = 0)",
        kName, quote(dyn_->entities[entity].name), quote(dyn_->entities[entity].count.text)));
  }
  return first_body_[entity];
}

DeclaredEnv::DeclaredEnv(std::shared_ptr<const oomdp::LfDynamics> dynamics, const oomdp::Task& task,
                         const std::map<std::string, double>& options, const Json& layout,
                         env::TaskRole role)
    : dyn_(std::move(dynamics)),
      obs_space_(env::Space::discrete(1)),
      act_space_(env::Space::discrete(static_cast<int>(dyn_->actions.size()))) {
  const oomdp::LfDynamics& d = *dyn_;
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
  w_ = static_cast<int>(params[d.width_param]);
  h_ = static_cast<int>(params[d.height_param]);
  d_ = d.dims == 3 ? static_cast<int>(params[d.depth_param]) : 1;
  pz_ = d.dims == 3 ? 1 : 0;
  stride_ = w_ + 2;
  plane_ = stride_ * (h_ + 2);
  cells_ = w_ * h_ * d_;
  const int steps[6] = {1, -1, stride_, -stride_, plane_, -plane_};
  std::copy(steps, steps + 6, axis_step_);
  const int g = goal_index(d, task);

  // Counts and initial counters: integers within their limits.
  auto constant = [&](const oomdp::Expr& e) {
    const Prog p = bind(e, params);
    const double v = eval(p);
    code_.resize(p.begin);
    return v;
  };
  grid_.assign(static_cast<std::size_t>(plane_) * static_cast<std::size_t>(d_ + 2 * pz_), 0);
  int bodies = 1, tokens = 0;
  body_entity_.push_back(-1);
  for (std::size_t k = 0; k < d.entities.size(); ++k) {
    const oomdp::DeclaredEntity& ent = d.entities[k];
    const double v = constant(ent.count);
    if (!is_integer(v) || v < 0 || v > ent.max) {
      throw Error(fmt::format("{}: {} count {} = {} is not allowed; it must be an integer in 0..{}",
                              kName, ent.name, quote(ent.count.text), v, ent.max));
    }
    const int n = static_cast<int>(v);
    counts_.push_back(n);
    if (ent.occupies) {
      first_body_.push_back(-1);
      items_ += n;
    } else {
      first_body_.push_back(bodies);
      for (int i = 0; i < n; ++i) body_entity_.push_back(static_cast<int>(k));
      bodies += n;
      tokens += n;
    }
  }
  if (items_ + tokens > oomdp::kMaxDeclaredEntities) {
    throw Error(fmt::format("{}: {} entities, more than the {} a task may hold", kName,
                            items_ + tokens, oomdp::kMaxDeclaredEntities));
  }
  for (const auto& c : d.counters) {
    const double v = c.init.code.empty() ? 0.0 : constant(c.init);
    if (!is_integer(v) || v < 0 || v > c.max) {
      throw Error(fmt::format("{}: counter {} starts at {} = {}; it must be an integer in 0..{}",
                              kName, c.name, quote(c.init.text), v, c.max));
    }
    init_.push_back(v);
  }
  bodies_.assign(static_cast<std::size_t>(bodies), Body{});
  start_ = bodies_;
  scratch_.assign(2 * grid_.size(), 0);  // a search's queue, then (keeps_connected) cells
  seen_.assign(grid_.size(), 0);
  occupied_.assign(static_cast<std::size_t>(items_) + 1, 0);
  excluded_.assign(static_cast<std::size_t>(items_) + static_cast<std::size_t>(tokens) + 1, 0);
  // Border cells, once; the interior is rewritten at every reset.
  std::fill(grid_.begin(), grid_.end(), static_cast<std::uint8_t>(oomdp::kKindBorder));
  clear_interior();

  // Capacity: the placement rules decide how many entities an arena holds.
  const bool packed = d.spaced || d.connected;
  if (packed) {
    if (items_ > env::reference_packing_capacity(w_, h_)) {
      if (std::min(w_, h_) > env::kMaxPackingNarrowSide) {
        throw Error(
            fmt::format("{}: {} entities in a {} x {} arena are more than its reference "
                        "packing holds ({}); use fewer entities",
                        kName, items_, w_, h_, env::reference_packing_capacity(w_, h_)));
      }
      packing_ = &env::max_grid_packing(w_, h_);
      if (items_ > packing_->capacity) {
        throw Error(fmt::format(
            "{}: {} entities cannot be placed in a {} x {} arena: {}every free cell must be "
            "reachable, and this size holds at most {}; use a larger arena or fewer entities",
            kName, items_, w_, h_, d.spaced ? "entities may not share an edge and " : "",
            packing_->capacity));
      }
    }
  }
  {
    // Every draw finds a cell: each entity's region holds it after those placed before it
    // (all of them, at worst, in that region), and so does the agent's (packed placements:
    // the packing holds the occupying entities and the agent).
    const std::string size =
        d.dims == 3 ? fmt::format("{} x {} x {}", w_, h_, d_) : fmt::format("{} x {}", w_, h_);
    int occupied = 0;
    auto region_cells = [&](const oomdp::DeclaredEntity& e) {
      return e.region == oomdp::Region::kAny ? cells_ : w_ * h_;
    };
    auto apart = [&](const std::vector<int>& of, int self, int instance) {
      int n = 0;
      for (int a : of) n += a == self ? instance : counts_[a];
      return n;
    };
    for (std::size_t k = 0; k < d.entities.size(); ++k) {
      const oomdp::DeclaredEntity& ent = d.entities[k];
      if (counts_[k] == 0) continue;
      if (ent.occupies) {
        if (pre_entity_ < 0 && occupied == 0 && ent.keeps_connected) {
          // Placed first: its cells are the same in every episode.
          pre_entity_ = static_cast<int>(k);
          pre_cells_.assign(static_cast<std::size_t>(cells_), 0);
          const int lo = 0, n = region_cells(ent);
          pre_cells_.resize(static_cast<std::size_t>(connected_cells(lo, n, pre_cells_.data())));
          if (pre_cells_.empty()) continue;  // left out in every episode
        }
        if (!packed && !ent.optional && occupied + counts_[k] > region_cells(ent)) {
          throw Error(fmt::format("{}: {} entities do not fit a {} grid{}", kName,
                                  occupied + counts_[k], size,
                                  ent.region == oomdp::Region::kAny ? "" : "'s floor"));
        }
        occupied += counts_[k];
        continue;
      }
      for (int i = 0; i < counts_[k]; ++i) {
        const int left = region_cells(ent) - occupied - apart(ent.apart_from, int(k), i);
        if (left < 1 && ent.otherwise < 0) {
          throw Error(fmt::format("{}: no cell is left for {} in a {} grid; use a larger grid",
                                  kName, quote(ent.name), size));
        }
        if (ent.otherwise >= 0) body_of(ent.otherwise);  // it must be placed
      }
    }
    if (!packed && cells_ - occupied - apart(d.agent_apart_from, -1, 0) < 1) {
      if (d.agent_otherwise < 0) {
        throw Error(fmt::format("{}: {} entities and the agent do not fit a {} {}", kName, occupied,
                                size, d.dims == 3 ? "grid" : "arena"));
      }
      body_of(d.agent_otherwise);
    }
  }

  // Rules, effects and the goal, bound to this task.
  for (const auto& a : d.actions) {
    action_rules_.push_back(static_cast<std::int32_t>(rules_.size()));
    for (const auto& r : a.rules) {
      Rule out;
      out.when = bind(r.when, params);
      out.begin = static_cast<std::int32_t>(effects_.size());
      for (const auto& e : r.effects) {
        Effect b{e.kind,
                 static_cast<std::int16_t>(e.index),
                 static_cast<std::int16_t>(e.amount),
                 bind(e.value, params),
                 0.0F,
                 true};
        if (e.kind == EffectKind::kEvent) {
          const oomdp::DeclaredEvent& ev = d.events[e.index];
          b.reward = static_cast<float>(options.at(ev.option));
          b.applies = !ev.source_tasks_only || role == env::TaskRole::kSource;
        }
        effects_.push_back(b);
      }
      out.end = static_cast<std::int32_t>(effects_.size());
      rules_.push_back(out);
    }
  }
  action_rules_.push_back(static_cast<std::int32_t>(rules_.size()));
  goal_ = bind(d.goals[g], params);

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
  max_steps_ = static_cast<int>(ms);
  step_reward_ = static_cast<float>(options.at(d.step_option));
  goal_reward_ = static_cast<float>(options.at(d.goal_option));

  // Observation: the blocks in order, then the goal vectors.
  slot_of_kind_.assign(2 + d.entities.size(), -1);
  for (std::size_t s = 0; s < d.beam_slots.size(); ++s) {
    for (std::size_t kind = 0; kind < slot_of_kind_.size(); ++kind) {
      if ((d.beam_slots[s] >> kind) & 1ULL) slot_of_kind_[kind] = static_cast<int>(s);
    }
  }
  slots_ = static_cast<int>(d.beam_slots.size());
  cell_size_ = static_cast<float>(d.cell_size);
  // Positions lie in [0, (max_side - 1) * cell_size] m whatever the task's size.
  const float position_high = static_cast<float>(d.max_side - 1) * cell_size_;
  std::vector<float> high;
  for (const auto& b : d.blocks) {
    Block out{b.kind, 0, 0};
    switch (b.kind) {
      case oomdp::ObsBlockKind::kBeams:
        high.insert(high.end(),
                    static_cast<std::size_t>(d.beams) * static_cast<std::size_t>(slots_), 1.0F);
        break;
      case oomdp::ObsBlockKind::kCounters:
        high.insert(high.end(), d.observed_counters.size(), static_cast<float>(d.counter_high));
        break;
      case oomdp::ObsBlockKind::kPositions:
        out.begin = static_cast<std::int32_t>(obs_bodies_.size());
        for (int e : b.bodies) obs_bodies_.push_back(body_of(e));
        out.end = static_cast<std::int32_t>(obs_bodies_.size());
        high.insert(high.end(), b.bodies.size() * static_cast<std::size_t>(d.dims), position_high);
        break;
      case oomdp::ObsBlockKind::kFlags:
        out.begin = static_cast<std::int32_t>(flags_.size());
        for (const auto& f : b.flags) flags_.push_back(term(bind(f, params)));
        out.end = static_cast<std::int32_t>(flags_.size());
        high.insert(high.end(), b.flags.size(), 1.0F);
        break;
    }
    blocks_.push_back(out);
  }
  if (d.goal_conditioned) {
    const oomdp::GoalVectors& gv = d.goal_vectors[g];
    for (const auto& e : gv.achieved) achieved_.push_back(term(bind(e, params)));
    for (const auto& e : gv.desired) desired_.push_back(term(bind(e, params)));
    match_ = gv.match;
    tolerance_ = static_cast<float>(gv.tolerance) * cell_size_;
    const int size = static_cast<int>(gv.achieved.size());
    goal_layout_ = {static_cast<int>(high.size()), static_cast<int>(high.size()) + size, size};
    high.insert(high.end(), 2 * static_cast<std::size_t>(size), position_high);
  }
  const int n_obs = static_cast<int>(high.size());
  obs_space_ = env::Space::box({n_obs}, std::vector<float>(n_obs, 0.0F), std::move(high));
  for (int diag = 0; diag < 2; ++diag) {
    const double step = diag ? std::sqrt(2.0) : 1.0;
    prox_[diag].assign(static_cast<std::size_t>(2 * stride_ + 2 * (h_ + 2)), 0.0F);
    for (std::size_t k = 0; k < prox_[diag].size(); ++k) {
      const double p = 1.0 - static_cast<double>(k) * step / d.beam_range;
      prox_[diag][k] = p > 0.0 ? static_cast<float>(p) : 0.0F;
    }
  }
  if (!layout.is_null()) {
    parse_layout(layout);
    fixed_ = true;
  }
}

void DeclaredEnv::reset(std::uint64_t seed, std::span<float> obs) {
  LFGEN_CHECK(static_cast<int>(obs.size()) == static_cast<int>(obs_space_.flat_size()));
  if (fixed_) {
    clear_interior();
    for (const Item& it : fixed_items_) grid_[it.cell] = static_cast<std::uint8_t>(it.kind);
    std::copy(fixed_bodies_.begin(), fixed_bodies_.end(), bodies_.begin());
    heading_ = fixed_heading_;
  } else {
    Rng rng(seed);
    bool placed = false;
    for (int attempt = 0; attempt < dyn_->attempts && !placed; ++attempt)
      placed = place_random(rng);
    if (placed) {
      place_agent(rng);
    } else {
      LFGEN_CHECK(dyn_->packing_fallback);
      place_fallback(rng);
    }
  }
  std::copy(bodies_.begin(), bodies_.end(), start_.begin());
  held_ = -1;
  std::copy(init_.begin(), init_.end(), counters_.begin());
  steps_ = 0;
  done_ = false;
  beams_valid_ = false;
  write_obs(obs);
}

int DeclaredEnv::front() const {
  const int edge[4] = {1, stride_, -1, -stride_};
  return bodies_[0].cell + edge[heading_];
}

void DeclaredEnv::cast_beams() {
  const int start = bodies_[0].cell;
  for (int d = 0; d < 8; ++d) {
    const int offset = kDx[d] + kDy[d] * stride_;
    int c = start, k = 0;
    do {
      c += offset;
      ++k;
    } while (grid_[c] == 0);
    const float p = prox_[d & 1][k];
    beam_kind_[d] = p > 0.0F ? grid_[c] : 0;
    beam_prox_[d] = p;
    beam_cell_[d] = c;
  }
  beams_valid_ = true;
}

void DeclaredEnv::write_obs(std::span<float> obs) {
  const oomdp::LfDynamics& d = *dyn_;
  float* out = obs.data();
  for (const Block& b : blocks_) {
    switch (b.kind) {
      case oomdp::ObsBlockKind::kBeams: {
        if (!beams_valid_) cast_beams();
        std::fill_n(out, d.beams * slots_, 0.0F);
        const int spread = 8 / d.beams;
        for (int i = 0; i < d.beams; ++i) {
          const int dir = (2 * heading_ + spread * i) & 7;
          const int kind = beam_kind_[dir];
          if (kind != 0 && slot_of_kind_[kind] >= 0)
            out[i * slots_ + slot_of_kind_[kind]] = beam_prox_[dir];
        }
        out += d.beams * slots_;
        break;
      }
      case oomdp::ObsBlockKind::kCounters:
        for (int c : d.observed_counters) *out++ = static_cast<float>(counters_[c]);
        break;
      case oomdp::ObsBlockKind::kPositions:
        for (int i = b.begin; i < b.end; ++i) {
          const Body& body = bodies_[obs_bodies_[i]];
          for (int a = 0; a < d.dims; ++a) *out++ = static_cast<float>(body.p[a]) * cell_size_;
        }
        break;
      case oomdp::ObsBlockKind::kFlags:
        for (int i = b.begin; i < b.end; ++i) *out++ = value(flags_[i]) != 0.0 ? 1.0F : 0.0F;
        break;
    }
  }
  for (const Term& t : achieved_) *out++ = static_cast<float>(value(t)) * cell_size_;
  for (const Term& t : desired_) *out++ = static_cast<float>(value(t)) * cell_size_;
}

bool DeclaredEnv::goal_success(std::span<const float> achieved,
                               std::span<const float> desired) const {
  const std::size_t n = match_.size();
  LFGEN_CHECK(achieved.size() >= n && desired.size() >= n);
  for (std::size_t i = 0; i < n; ++i) {
    const float a = achieved[i], g = desired[i];
    switch (match_[i]) {
      case oomdp::GoalMatch::kEqual:
        if (!(std::abs(a - g) < tolerance_)) return false;
        break;
      case oomdp::GoalMatch::kAtLeast:
        if (!(a >= g - tolerance_)) return false;
        break;
      case oomdp::GoalMatch::kAtMost:
        if (!(a <= g + tolerance_)) return false;
        break;
      case oomdp::GoalMatch::kAny:
        break;
    }
  }
  return true;
}

// Moves the agent to padded cell `to` (axis coordinate `axis` changes by `delta`), with what it
// holds.
void DeclaredEnv::move_agent(int to, int axis, int delta) {
  Body& a = bodies_[0];
  a.cell = to;
  a.p[axis] += delta;
  if (held_ >= 0) bodies_[held_] = a;
  beams_valid_ = false;
}

env::StepResult DeclaredEnv::step(std::span<const float> action, std::span<float> obs) {
  LFGEN_CHECK(static_cast<int>(obs.size()) == static_cast<int>(obs_space_.flat_size()));
  if (done_) throw Error("declared_grid: step() after the episode ended; call reset() first");
  if (action.size() != 1 || !act_space_.contains(action)) {
    throw Error(fmt::format("declared_grid: action {} is outside the action space {}",
                            action.empty() ? std::string("(none)") : fmt::format("{}", action[0]),
                            act_space_.describe()));
  }
  ++steps_;
  env::StepResult r;
  r.reward = step_reward_;
  const int a = static_cast<int>(action[0]);
  for (int ri = action_rules_[a]; ri < action_rules_[a + 1]; ++ri) {
    const Rule& rule = rules_[ri];
    if (eval(rule.when) == 0.0) continue;
    for (int ei = rule.begin; ei < rule.end; ++ei) {
      const Effect& e = effects_[ei];
      switch (e.kind) {
        case EffectKind::kMoveForward: {
          const int f = front();
          if (grid_[f] == 0) move_agent(f, heading_ & 1, heading_ < 2 ? 1 : -1);
          break;
        }
        case EffectKind::kMoveAxis: {
          const int to = bodies_[0].cell + axis_step_[e.amount];
          if (grid_[to] == 0) move_agent(to, e.amount >> 1, e.amount & 1 ? -1 : 1);
          break;
        }
        case EffectKind::kGrasp:
          if (held_ < 0) {
            for (int b = first_body_[e.index], end = b + counts_[e.index]; b < end; ++b) {
              if (bodies_[b].cell == bodies_[0].cell) {
                held_ = b;
                break;
              }
            }
          }
          break;
        case EffectKind::kRelease:
          if (held_ >= 0) {
            Body& b = bodies_[held_];
            if (dyn_->entities[body_entity_[held_]].falls) {
              while (grid_[b.cell - plane_] == 0) {
                b.cell -= plane_;
                --b.p[2];
              }
            }
            held_ = -1;
          }
          break;
        case EffectKind::kTurn:
          heading_ = (heading_ + e.amount) & 3;
          break;
        case EffectKind::kRemoveFaced: {
          const int f = front();
          if (grid_[f] >= 2) {
            grid_[f] = 0;
            beams_valid_ = false;
          }
          break;
        }
        case EffectKind::kSet:
          counters_[e.index] = eval(e.value);
          break;
        case EffectKind::kAdd:
          counters_[e.index] += eval(e.value);
          break;
        case EffectKind::kEvent:
          if (e.applies && eval(e.value) != 0.0) r.reward = e.reward;
          break;
      }
    }
    break;
  }
  if (dyn_->goal_conditioned) {
    write_obs(obs);
    const env::GoalLayout& g = goal_layout_;
    r.success =
        goal_success(obs.subspan(g.achieved_offset, g.size), obs.subspan(g.desired_offset, g.size));
  } else {
    r.success = eval(goal_) != 0.0;
  }
  if (r.success) {
    r.reward = goal_reward_;
    r.terminated = dyn_->terminates_on_goal;
  }
  r.truncated = !r.terminated && steps_ >= max_steps_;
  done_ = r.terminated || r.truncated;
  if (!dyn_->goal_conditioned) write_obs(obs);
  return r;
}

Json DeclaredEnv::cell_json(const Body& b) const {
  Json c = Json::array();
  for (int a = 0; a < dyn_->dims; ++a) c.push_back(b.p[a]);
  return c;
}

Json DeclaredEnv::items_json(int kind) const {
  Json list = Json::array();
  const int k = kind - 2;
  if (!dyn_->entities[k].occupies) {
    for (int b = first_body_[k], end = b + counts_[k]; b < end; ++b) {
      list.push_back(cell_json(bodies_[b]));
    }
    return list;
  }
  for (int u = 0; u < cells_; ++u) {
    const Body b = body_at(u);
    if (grid_[b.cell] == kind) list.push_back(cell_json(b));
  }
  return list;
}

Json DeclaredEnv::agent_json() const {
  const Body& a = bodies_[0];
  Json j = {{"x", a.p[0]}, {"y", a.p[1]}};
  if (dyn_->dims == 3) j["z"] = a.p[2];
  if (dyn_->headings) j["heading"] = heading_;
  return j;
}

Json DeclaredEnv::layout_json() const {
  Json j;
  j["agent"] = agent_json();
  for (std::size_t k = 0; k < dyn_->entities.size(); ++k) {
    j[dyn_->entities[k].layout] = items_json(static_cast<int>(2 + k));
  }
  return j;
}

Json DeclaredEnv::state_json() const {
  Json j;
  j["steps"] = steps_;
  j["agent"] = agent_json();
  Json c = Json::object();
  for (std::size_t i = 0; i < dyn_->counters.size(); ++i) c[dyn_->counters[i].name] = counters_[i];
  j["counters"] = std::move(c);
  for (std::size_t k = 0; k < dyn_->entities.size(); ++k) {
    j[dyn_->entities[k].layout] = items_json(static_cast<int>(2 + k));
  }
  if (bodies_.size() > 1) {
    j["held"] = held_ >= 0 ? Json(dyn_->entities[body_entity_[held_]].name) : Json(nullptr);
  }
  j["done"] = done_;
  return j;
}

env::WorldBox DeclaredEnv::world_box() const {
  if (dyn_->dims == 3) {
    // A top view (x, y) and, right of it, a side view (x, z), one cell apart.
    return {-0.5, -0.5, 2.0 * w_ + 1.5, std::max(h_, d_) + 1.5};
  }
  return {0.0, 0.0, w_ + 2.0, h_ + 2.0};
}

void DeclaredEnv::draw_3d(env::Canvas& canvas) const {
  const env::Color grid_line{0.8, 0.8, 0.8}, bounds{0.3, 0.3, 0.3}, agent{0.1, 0.3, 0.85},
      ink{0.2, 0.2, 0.2};
  const double side = w_ + 1.0;  // the side view's x offset
  for (int x = 0; x < w_; ++x) {
    for (int y = 0; y < h_; ++y) canvas.stroke_rect(x, y, 1, 1, grid_line);
    for (int z = 0; z < d_; ++z) canvas.stroke_rect(side + x, z, 1, 1, grid_line);
  }
  canvas.stroke_rect(0, 0, w_, h_, bounds, 2.0);
  canvas.stroke_rect(side, 0, w_, d_, bounds, 2.0);
  auto box = [&](const Body& b, double half, const oomdp::DeclaredEntity& e) {
    const env::Color c{e.color[0], e.color[1], e.color[2], e.occupies ? 1.0 : 0.75};
    if (e.shape == "circle") {
      canvas.fill_circle(b.p[0] + 0.5, b.p[1] + 0.5, half, c);
      canvas.fill_circle(side + b.p[0] + 0.5, b.p[2] + 0.5, half, c);
    } else {
      canvas.fill_rect(b.p[0] + 0.5 - half, b.p[1] + 0.5 - half, 2 * half, 2 * half, c);
      canvas.fill_rect(side + b.p[0] + 0.5 - half, b.p[2] + 0.5 - half, 2 * half, 2 * half, c);
    }
  };
  for (int u = 0; u < cells_; ++u) {
    const Body b = body_at(u);
    if (grid_[b.cell] >= 2) box(b, 0.4, dyn_->entities[grid_[b.cell] - 2]);
  }
  for (std::size_t i = 1; i < bodies_.size(); ++i) {
    box(bodies_[i], i == static_cast<std::size_t>(held_) ? 0.3 : 0.35,
        dyn_->entities[body_entity_[i]]);
  }
  const Body& a = bodies_[0];
  canvas.fill_circle(a.p[0] + 0.5, a.p[1] + 0.5, 0.22, agent);
  canvas.fill_circle(side + a.p[0] + 0.5, a.p[2] + 0.5, 0.22, agent);
  const double top = std::max(h_, d_) + 0.4;
  canvas.text(0, top, "top (x right, y up)", ink, 13.0);
  canvas.text(side, top, "side (x right, z up)", ink, 13.0);
}

void DeclaredEnv::draw(env::Canvas& canvas, bool beams) const {
  if (dyn_->dims == 3) {
    draw_3d(canvas);
    return;
  }
  const env::Color wall{0.35, 0.35, 0.38}, grid_line{0.85, 0.85, 0.85}, agent{0.1, 0.3, 0.85},
      beam{0.9, 0.2, 0.2, 0.6};
  const bool border = !dyn_->border.empty();
  for (int y = 0; y < h_ + 2; ++y) {
    for (int x = 0; x < w_ + 2; ++x) {
      const int kind = grid_[y * stride_ + x];
      if (kind == 0) {
        canvas.stroke_rect(x, y, 1, 1, grid_line);
      } else if (kind == oomdp::kKindBorder) {
        if (border) canvas.fill_rect(x, y, 1, 1, wall);
      } else {
        const oomdp::DeclaredEntity& e = dyn_->entities[kind - 2];
        const env::Color c{e.color[0], e.color[1], e.color[2]};
        if (e.shape == "circle") {
          canvas.fill_circle(x + 0.5, y + 0.5, 0.42, c);
        } else {
          canvas.fill_rect(x + 0.1, y + 0.1, 0.8, 0.8, c);
        }
      }
    }
  }
  for (std::size_t i = 1; i < bodies_.size(); ++i) {
    const oomdp::DeclaredEntity& e = dyn_->entities[body_entity_[i]];
    const env::Color c{e.color[0], e.color[1], e.color[2], 0.75};
    canvas.fill_circle(bodies_[i].p[0] + 1.5, bodies_[i].p[1] + 1.5, 0.3, c);
  }
  const double cx = bodies_[0].p[0] + 1.5, cy = bodies_[0].p[1] + 1.5;
  if (beams && dyn_->beams > 0) {
    DeclaredEnv copy = *this;  // beams may be stale; a copy keeps draw() const
    if (!copy.beams_valid_) copy.cast_beams();
    const int spread = 8 / dyn_->beams;
    for (int i = 0; i < dyn_->beams; ++i) {
      const int d = (2 * heading_ + spread * i) & 7;
      const int c = copy.beam_cell_[d];
      canvas.line(cx, cy, c % stride_ + 0.5, c / stride_ + 0.5, beam, i == 0 ? 2.5 : 1.2);
    }
  }
  canvas.fill_circle(cx, cy, 0.35, agent);
  if (dyn_->headings) {
    canvas.line(cx, cy, cx + 0.45 * kDx[2 * heading_], cy + 0.45 * kDy[2 * heading_],
                env::Color{1, 1, 1}, 3.0);
  }
}

}  // namespace lfgen::domains::declared
