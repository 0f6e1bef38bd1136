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

int json_int(const Json& j, const std::string& what) {
  if (!j.is_number() || !is_integer(j.get<double>()) || std::fabs(j.get<double>()) > 1e6) {
    throw Error("declared_grid layout: " + what + " must be an integer (a cell), got " +
                json_excerpt(j));
  }
  return static_cast<int>(j.get<double>());
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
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
    return std::make_unique<DeclaredEnv>(options.dynamics, task, resolved, options.layout,
                                         options.role);
  };
  i.goal_holds_at_reset = [](const oomdp::Task& task, const env::EnvOptions& options) {
    return options.dynamics && goal_holds_at_reset(*options.dynamics, task);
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
    code_.push_back(b);
  }
  p.end = static_cast<std::int32_t>(code_.size());
  return p;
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
                  quote(task.goal()), join(d.goal_names)));
}

}  // namespace

bool DeclaredEnv::goal_holds_at_reset(const oomdp::LfDynamics& d, const oomdp::Task& task) {
  const oomdp::Expr& goal = d.goals[goal_index(d, task)];
  if (goal.reads_faced()) return false;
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

DeclaredEnv::DeclaredEnv(std::shared_ptr<const oomdp::LfDynamics> dynamics, const oomdp::Task& task,
                         const std::map<std::string, double>& options, const Json& layout,
                         env::TaskRole role)
    : dyn_(std::move(dynamics)),
      obs_space_(env::Space::discrete(1)),
      act_space_(env::Space::discrete(static_cast<int>(dyn_->actions.size()))) {
  const oomdp::LfDynamics& d = *dyn_;
  const std::vector<double> params = param_values(d, task);
  // The arena: one object of each size parameter's class, integral sides within the limits.
  for (int axis : {d.width_param, d.height_param}) {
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
  stride_ = w_ + 2;
  const int g = goal_index(d, task);

  // Counts and initial counters: integers within their limits.
  auto constant = [&](const oomdp::Expr& e) {
    const Prog p = bind(e, params);
    const double v = eval(p);
    code_.resize(p.begin);
    return v;
  };
  grid_.assign(static_cast<std::size_t>(stride_ * (h_ + 2)), 0);
  for (const auto& ent : d.entities) {
    const double v = constant(ent.count);
    if (!is_integer(v) || v < 0 || v > ent.max) {
      throw Error(fmt::format("{}: {} count {} = {} is not allowed; it must be an integer in 0..{}",
                              kName, ent.cls, quote(ent.count.text), v, ent.max));
    }
    counts_.push_back(static_cast<int>(v));
    items_ += static_cast<int>(v);
  }
  if (items_ > oomdp::kMaxDeclaredEntities) {
    throw Error(fmt::format("{}: {} entities, more than the {} a task may hold", kName, items_,
                            oomdp::kMaxDeclaredEntities));
  }
  for (const auto& c : d.counters) {
    const double v = c.init.code.empty() ? 0.0 : constant(c.init);
    if (!is_integer(v) || v < 0 || v > c.max) {
      throw Error(fmt::format("{}: counter {} starts at {} = {}; it must be an integer in 0..{}",
                              kName, c.name, quote(c.init.text), v, c.max));
    }
    init_.push_back(v);
  }
  // Capacity: the placement rules decide how many entities an arena holds.
  const bool packed = d.spaced || d.connected;
  if (packed) {
    if (items_ > reference_packing_capacity(w_, h_)) {
      if (std::min(w_, h_) > kMaxPackingNarrowSide) {
        throw Error(
            fmt::format("{}: {} entities in a {} x {} arena are more than its reference "
                        "packing holds ({}); use fewer entities",
                        kName, items_, w_, h_, reference_packing_capacity(w_, h_)));
      }
      packing_ = &max_grid_packing(w_, h_);
      if (items_ > packing_->capacity) {
        throw Error(fmt::format(
            "{}: {} entities cannot be placed in a {} x {} arena: {}every free cell must be "
            "reachable, and this size holds at most {}; use a larger arena or fewer entities",
            kName, items_, w_, h_, d.spaced ? "entities may not share an edge and " : "",
            packing_->capacity));
      }
    }
  } else if (items_ > w_ * h_ - 1) {
    throw Error(fmt::format("{}: {} entities and the agent do not fit a {} x {} arena", kName,
                            items_, w_, h_));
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

  // Observation: beam slots, then counters.
  slot_of_kind_.assign(2 + d.entities.size(), -1);
  for (std::size_t s = 0; s < d.beam_kinds.size(); ++s) slot_of_kind_[d.beam_kinds[s]] = int(s);
  slots_ = static_cast<int>(d.beam_kinds.size());
  const int n_obs = d.beams * slots_ + static_cast<int>(d.observed_counters.size());
  std::vector<float> high(n_obs, 1.0F);
  for (int i = d.beams * slots_; i < n_obs; ++i) high[i] = static_cast<float>(d.counter_high);
  obs_space_ = env::Space::box({n_obs}, std::vector<float>(n_obs, 0.0F), std::move(high));
  for (int diag = 0; diag < 2; ++diag) {
    const double step = diag ? std::sqrt(2.0) : 1.0;
    prox_[diag].assign(static_cast<std::size_t>(2 * stride_ + 2 * (h_ + 2)), 0.0F);
    for (std::size_t k = 0; k < prox_[diag].size(); ++k) {
      const double p = 1.0 - static_cast<double>(k) * step / d.beam_range;
      prox_[diag][k] = p > 0.0 ? static_cast<float>(p) : 0.0F;
    }
  }
  // Border cells, once; the interior is rewritten at every reset.
  std::fill(grid_.begin(), grid_.end(), static_cast<std::uint8_t>(oomdp::kKindBorder));
  clear_interior();
  scratch_.assign(grid_.size(), 0);
  seen_.assign(grid_.size(), 0);
  if (!layout.is_null()) {
    parse_layout(layout);
    fixed_ = true;
  }
}

void DeclaredEnv::parse_layout(const Json& j) {
  const oomdp::LfDynamics& d = *dyn_;
  if (!j.is_object()) {
    throw Error("declared_grid layout: must be a JSON object, got " + json_excerpt(j));
  }
  std::vector<std::string> keys = {"agent"};
  for (const auto& e : d.entities) keys.push_back(e.layout);
  for (const auto& [key, value] : j.items()) {
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      throw Error("declared_grid layout: unknown key " + quote(key) +
                  "; valid keys: " + join(keys));
    }
  }
  std::vector<char> used(grid_.size(), 0);
  auto in_bounds = [&](int x, int y, const std::string& what) {
    if (x < 0 || x >= w_ || y < 0 || y >= h_) {
      throw Error(
          fmt::format("declared_grid layout: {} at ({}, {}) is outside the {} x {} arena "
                      "(x in 0..{}, y in 0..{})",
                      what, x, y, w_, h_, w_ - 1, h_ - 1));
    }
  };
  for (std::size_t k = 0; k < d.entities.size(); ++k) {
    const std::string& key = d.entities[k].layout;
    const Json empty = Json::array();
    const Json& list = j.contains(key) ? j.at(key) : empty;
    if (!list.is_array() || static_cast<int>(list.size()) != counts_[k]) {
      throw Error(
          fmt::format("declared_grid layout: '{}' must list {} cells [x, y] (the task's "
                      "count), got {}",
                      key, counts_[k], json_excerpt(list)));
    }
    for (const auto& p : list) {
      if (!p.is_array() || p.size() != 2) {
        throw Error(fmt::format("declared_grid layout: each of '{}' must be [x, y], got {}", key,
                                json_excerpt(p)));
      }
      const int x = json_int(p[0], key), y = json_int(p[1], key);
      in_bounds(x, y, key);
      if (used[cell(x, y)]) {
        throw Error(fmt::format("declared_grid layout: two entities on cell ({}, {})", x, y));
      }
      used[cell(x, y)] = 1;
      fixed_items_.push_back({static_cast<int>(2 + k), x, y});
    }
  }
  if (!j.contains("agent") || !j.at("agent").is_object()) {
    throw Error("declared_grid layout: needs \"agent\": {\"x\": X, \"y\": Y, \"heading\": 0..3}");
  }
  const Json& a = j.at("agent");
  for (const char* k : {"x", "y", "heading"}) {
    if (!a.contains(k)) throw Error(std::string("declared_grid layout: agent lacks '") + k + "'");
  }
  fixed_ax_ = json_int(a.at("x"), "agent.x");
  fixed_ay_ = json_int(a.at("y"), "agent.y");
  fixed_heading_ = json_int(a.at("heading"), "agent.heading");
  in_bounds(fixed_ax_, fixed_ay_, "the agent");
  if (fixed_heading_ < 0 || fixed_heading_ > 3) {
    throw Error(
        fmt::format("declared_grid layout: agent.heading = {} must be 0 (+x), 1 (+y), 2 "
                    "(-x) or 3 (-y)",
                    fixed_heading_));
  }
  if (used[cell(fixed_ax_, fixed_ay_)]) {
    throw Error(fmt::format("declared_grid layout: the agent stands on an entity at ({}, {})",
                            fixed_ax_, fixed_ay_));
  }
}

void DeclaredEnv::clear_interior() {
  for (int y = 0; y < h_; ++y) std::fill_n(grid_.begin() + cell(0, y), w_, std::uint8_t{0});
}

bool DeclaredEnv::place_random(Rng& rng) {
  clear_interior();
  const int edge[4] = {1, stride_, -1, -stride_};
  for (std::size_t k = 0; k < counts_.size(); ++k) {
    for (int i = 0; i < counts_[k]; ++i) {
      int n = 0;
      for (int y = 0; y < h_; ++y) {
        for (int x = 0; x < w_; ++x) {
          const int c = cell(x, y);
          if (grid_[c] != 0) continue;
          bool touches = false;
          if (dyn_->spaced) {
            for (int e : edge) touches |= grid_[c + e] >= 2;
          }
          if (!touches) scratch_[n++] = static_cast<std::int16_t>(c);
        }
      }
      if (n == 0) return false;
      grid_[scratch_[rng.below(n)]] = static_cast<std::uint8_t>(2 + k);
    }
  }
  return !dyn_->connected || reachable();
}

bool DeclaredEnv::reachable() {
  const int edge[4] = {1, stride_, -1, -stride_};
  int free_cells = 0, start = -1;
  for (int y = 0; y < h_; ++y) {
    for (int x = 0; x < w_; ++x) {
      const int c = cell(x, y);
      if (grid_[c] == 0) {
        ++free_cells;
        if (start < 0) start = c;
      } else {
        bool has_free = false;
        for (int e : edge) has_free |= grid_[c + e] == 0;
        if (!has_free) return false;
      }
    }
  }
  if (free_cells == 0) return false;
  std::fill(seen_.begin(), seen_.end(), 0);
  int head = 0, tail = 0;
  scratch_[tail++] = static_cast<std::int16_t>(start);
  seen_[start] = 1;
  while (head < tail) {
    const int c = scratch_[head++];
    for (int e : edge) {
      const int nb = c + e;
      if (grid_[nb] == 0 && !seen_[nb]) {
        seen_[nb] = 1;
        scratch_[tail++] = static_cast<std::int16_t>(nb);
      }
    }
  }
  return tail == free_cells;
}

void DeclaredEnv::place_fallback(Rng& rng) {
  clear_interior();
  int slot = 0;
  const int per_row = (w_ + 1) / 2;
  for (std::size_t k = 0; k < counts_.size(); ++k) {
    for (int i = 0; i < counts_[k]; ++i, ++slot) {
      const auto [x, y] =
          packing_ ? packing_->cells[slot] : std::pair{2 * (slot % per_row), 2 * (slot / per_row)};
      grid_[cell(x, y)] = static_cast<std::uint8_t>(2 + k);
    }
  }
  LFGEN_CHECK(reachable());
  place_agent(rng);
}

void DeclaredEnv::place_agent(Rng& rng) {
  int n = 0;
  for (int y = 0; y < h_; ++y) {
    for (int x = 0; x < w_; ++x) {
      if (grid_[cell(x, y)] == 0) scratch_[n++] = static_cast<std::int16_t>(cell(x, y));
    }
  }
  LFGEN_CHECK(n > 0);
  const int c = scratch_[rng.below(n)];
  ax_ = c % stride_;
  ay_ = c / stride_;
  heading_ = dyn_->headings ? static_cast<int>(rng.below(4)) : 0;
}

void DeclaredEnv::reset(std::uint64_t seed, std::span<float> obs) {
  LFGEN_CHECK(static_cast<int>(obs.size()) == static_cast<int>(obs_space_.flat_size()));
  if (fixed_) {
    clear_interior();
    for (const Item& it : fixed_items_)
      grid_[cell(it.x, it.y)] = static_cast<std::uint8_t>(it.kind);
    ax_ = fixed_ax_ + 1;
    ay_ = fixed_ay_ + 1;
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
  std::copy(init_.begin(), init_.end(), counters_.begin());
  steps_ = 0;
  done_ = false;
  beams_valid_ = false;
  write_obs(obs);
}

int DeclaredEnv::front() const {
  const int edge[4] = {1, stride_, -1, -stride_};
  return ay_ * stride_ + ax_ + edge[heading_];
}

void DeclaredEnv::cast_beams() {
  const int start = ay_ * stride_ + ax_;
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
  std::fill(obs.begin(), obs.end(), 0.0F);
  if (d.beams > 0) {
    if (!beams_valid_) cast_beams();
    const int spread = 8 / d.beams;
    for (int i = 0; i < d.beams; ++i) {
      const int dir = (2 * heading_ + spread * i) & 7;
      const int kind = beam_kind_[dir];
      if (kind != 0 && slot_of_kind_[kind] >= 0)
        obs[i * slots_ + slot_of_kind_[kind]] = beam_prox_[dir];
    }
  }
  float* out = obs.data() + d.beams * slots_;
  for (int c : d.observed_counters) *out++ = static_cast<float>(counters_[c]);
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
          if (grid_[f] == 0) {
            ax_ = f % stride_;
            ay_ = f / stride_;
            beams_valid_ = false;
          }
          break;
        }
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
  r.success = eval(goal_) != 0.0;
  if (r.success) {
    r.reward = goal_reward_;
    r.terminated = true;
  }
  r.truncated = !r.terminated && steps_ >= max_steps_;
  done_ = r.terminated || r.truncated;
  write_obs(obs);
  return r;
}

Json DeclaredEnv::items_json(int kind) const {
  Json list = Json::array();
  for (int y = 0; y < h_; ++y) {
    for (int x = 0; x < w_; ++x) {
      if (grid_[cell(x, y)] == kind) list.push_back({x, y});
    }
  }
  return list;
}

Json DeclaredEnv::layout_json() const {
  Json j;
  j["agent"] = {{"x", ax_ - 1}, {"y", ay_ - 1}, {"heading", heading_}};
  for (std::size_t k = 0; k < dyn_->entities.size(); ++k) {
    j[dyn_->entities[k].layout] = items_json(static_cast<int>(2 + k));
  }
  return j;
}

Json DeclaredEnv::state_json() const {
  Json j;
  j["steps"] = steps_;
  j["agent"] = {{"x", ax_ - 1}, {"y", ay_ - 1}, {"heading", heading_}};
  Json c = Json::object();
  for (std::size_t i = 0; i < dyn_->counters.size(); ++i) c[dyn_->counters[i].name] = counters_[i];
  j["counters"] = std::move(c);
  for (std::size_t k = 0; k < dyn_->entities.size(); ++k) {
    j[dyn_->entities[k].layout] = items_json(static_cast<int>(2 + k));
  }
  j["done"] = done_;
  return j;
}

env::WorldBox DeclaredEnv::world_box() const {
  return {0.0, 0.0, w_ + 2.0, h_ + 2.0};
}

void DeclaredEnv::draw(env::Canvas& canvas, bool beams) const {
  const env::Color wall{0.35, 0.35, 0.38}, grid_line{0.85, 0.85, 0.85}, agent{0.1, 0.3, 0.85},
      beam{0.9, 0.2, 0.2, 0.6};
  for (int y = 0; y < h_ + 2; ++y) {
    for (int x = 0; x < w_ + 2; ++x) {
      const int kind = grid_[y * stride_ + x];
      if (kind == 0) {
        canvas.stroke_rect(x, y, 1, 1, grid_line);
      } else if (kind == oomdp::kKindBorder) {
        canvas.fill_rect(x, y, 1, 1, wall);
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
  const double cx = ax_ + 0.5, cy = ay_ + 0.5;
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
