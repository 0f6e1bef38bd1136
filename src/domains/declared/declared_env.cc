// declared_grid: registration, and the episode (reset, step, the observation) on a compiled
// program (declared_program.h). Placement: declared_placement.cc; JSON: declared_json.cc;
// drawing: declared_draw.cc.
#include "domains/declared/declared_env.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "base/error.h"

namespace lfgen::domains::declared {
namespace {

using oomdp::EffectKind;
using oomdp::ExprOp;

// Resets that goal_holds_at_reset samples for a goal-conditioned declaration.
constexpr std::uint64_t kResetProbes = 64;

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
    // The envs of a batch, built one by one, share one program.
    DeclaredEnv env(shared_program(options.dynamics, task, resolved, options.layout, options.role));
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
      DeclaredEnv env(DeclaredProgram::compile(
          options.dynamics, task, env::resolve_options(m, options), Json(), options.role));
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

DeclaredEnv::DeclaredEnv(std::shared_ptr<const DeclaredProgram> program)
    : prog_(std::move(program)) {
  const DeclaredProgram& p = *prog_;
  // Border cells, once; the interior is rewritten at every reset.
  grid_.assign(p.grid_size, static_cast<std::uint8_t>(oomdp::kKindBorder));
  clear_interior();
  bodies_.assign(p.body_entity.size(), Body{});
  start_ = bodies_;
  scratch_.assign(2 * grid_.size(), 0);  // a search's queue, then (keeps_connected) cells
  seen_.assign(grid_.size(), 0);
  occupied_.assign(static_cast<std::size_t>(p.items) + 1, 0);
  excluded_.assign(static_cast<std::size_t>(p.items) + static_cast<std::size_t>(p.tokens) + 1, 0);
}

double DeclaredEnv::eval(Prog p) const {
  if (p.begin == p.end) return 1.0;
  const Instr* code = prog_->code.data();
  double st[oomdp::kMaxExprStack + 1];
  int n = 0;
  for (const Instr *i = code + p.begin, *end = code + p.end; i != end; ++i) {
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
        st[n++] = held_ >= 0 && ((i->mask >> prog_->body_entity[held_]) & 1ULL) ? 1.0 : 0.0;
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

bool DeclaredEnv::goal_holds_at_reset(const oomdp::LfDynamics& d, const oomdp::Task& task) {
  const oomdp::Expr& goal = d.goals[goal_index(d, task)];
  if (d.goal_conditioned || goal.reads_faced() || goal.reads_bodies()) return false;
  // Evaluate with the counters' initial values: a tiny env-free interpreter of the same tables
  // (no body is read here: the goal reads none, the initial values read parameters only).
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
          st.back() = oomdp::apply_binary(i.op, st.back(), b);
        }
      }
    }
    return st.back();
  };
  std::vector<double> counters;
  for (const auto& c : d.counters) counters.push_back(c.init.code.empty() ? 0.0 : eval(c.init, {}));
  return eval(goal, counters) != 0.0;
}

void DeclaredEnv::reset(std::uint64_t seed, std::span<float> obs) {
  LFGEN_CHECK(static_cast<int>(obs.size()) == static_cast<int>(prog_->obs_space.flat_size()));
  if (prog_->fixed) {
    clear_interior();
    for (const Item& it : prog_->fixed_items) grid_[it.cell] = static_cast<std::uint8_t>(it.kind);
    std::copy(prog_->fixed_bodies.begin(), prog_->fixed_bodies.end(), bodies_.begin());
    heading_ = prog_->fixed_heading;
  } else {
    Rng rng(seed);
    bool placed = false;
    for (int attempt = 0; attempt < prog_->dyn->attempts && !placed; ++attempt)
      placed = place_random(rng);
    if (placed) {
      place_agent(rng);
    } else {
      LFGEN_CHECK(prog_->dyn->packing_fallback);
      place_fallback(rng);
    }
  }
  std::copy(bodies_.begin(), bodies_.end(), start_.begin());
  held_ = -1;
  std::copy(prog_->init.begin(), prog_->init.end(), counters_.begin());
  steps_ = 0;
  done_ = false;
  beams_valid_ = false;
  write_obs(obs);
}

// A counter's new value held in [0, its max] (docs/lf_dynamics.md, "Counters"); NaN gives 0.
double DeclaredEnv::clamp_counter(int c, double v) const {
  const double hi = prog_->counter_max[c];
  return v > hi ? hi : (v > 0.0 ? v : 0.0);
}

int DeclaredEnv::front() const {
  const int edge[4] = {1, prog_->stride, -1, -prog_->stride};
  return bodies_[0].cell + edge[heading_];
}

void DeclaredEnv::cast_beams() {
  const int start = bodies_[0].cell;
  for (int d = 0; d < 8; ++d) {
    const int offset = kDx[d] + kDy[d] * prog_->stride;
    int c = start, k = 0;
    do {
      c += offset;
      ++k;
    } while (grid_[c] == 0);
    const float p = prog_->prox[d & 1][k];
    beam_kind_[d] = p > 0.0F ? grid_[c] : 0;
    beam_prox_[d] = p;
    beam_cell_[d] = c;
  }
  beams_valid_ = true;
}

void DeclaredEnv::write_obs(std::span<float> obs) {
  const oomdp::LfDynamics& d = *prog_->dyn;
  float* out = obs.data();
  for (const Block& b : prog_->blocks) {
    switch (b.kind) {
      case oomdp::ObsBlockKind::kBeams: {
        if (!beams_valid_) cast_beams();
        std::fill_n(out, d.beams * prog_->slots, 0.0F);
        const int spread = 8 / d.beams;
        for (int i = 0; i < d.beams; ++i) {
          const int dir = (2 * heading_ + spread * i) & 7;
          const int kind = beam_kind_[dir];
          if (kind != 0 && prog_->slot_of_kind[kind] >= 0)
            out[i * prog_->slots + prog_->slot_of_kind[kind]] = beam_prox_[dir];
        }
        out += d.beams * prog_->slots;
        break;
      }
      case oomdp::ObsBlockKind::kCounters:
        for (int c : d.observed_counters) *out++ = static_cast<float>(counters_[c]);
        break;
      case oomdp::ObsBlockKind::kPositions:
        for (int i = b.begin; i < b.end; ++i) {
          const Body& body = bodies_[prog_->obs_bodies[i]];
          for (int a = 0; a < d.dims; ++a)
            *out++ = static_cast<float>(body.p[a]) * prog_->cell_size;
        }
        break;
      case oomdp::ObsBlockKind::kFlags:
        for (int i = b.begin; i < b.end; ++i) *out++ = value(prog_->flags[i]) != 0.0 ? 1.0F : 0.0F;
        break;
    }
  }
  for (const Term& t : prog_->achieved) *out++ = static_cast<float>(value(t)) * prog_->cell_size;
  for (const Term& t : prog_->desired) *out++ = static_cast<float>(value(t)) * prog_->cell_size;
}

bool DeclaredEnv::goal_success(std::span<const float> achieved,
                               std::span<const float> desired) const {
  const std::size_t n = prog_->match.size();
  LFGEN_CHECK(achieved.size() >= n && desired.size() >= n);
  for (std::size_t i = 0; i < n; ++i) {
    const float a = achieved[i], g = desired[i];
    switch (prog_->match[i]) {
      case oomdp::GoalMatch::kEqual:
        if (!(std::abs(a - g) < prog_->tolerance)) return false;
        break;
      case oomdp::GoalMatch::kAtLeast:
        if (!(a >= g - prog_->tolerance)) return false;
        break;
      case oomdp::GoalMatch::kAtMost:
        if (!(a <= g + prog_->tolerance)) return false;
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
  LFGEN_CHECK(static_cast<int>(obs.size()) == static_cast<int>(prog_->obs_space.flat_size()));
  if (done_) throw Error("declared_grid: step() after the episode ended; call reset() first");
  if (action.size() != 1 || !prog_->act_space.contains(action)) {
    throw Error(fmt::format("declared_grid: action {} is outside the action space {}",
                            action.empty() ? std::string("(none)") : fmt::format("{}", action[0]),
                            prog_->act_space.describe()));
  }
  ++steps_;
  env::StepResult r;
  r.reward = prog_->step_reward;
  const int a = static_cast<int>(action[0]);
  for (int ri = prog_->action_rules[a]; ri < prog_->action_rules[a + 1]; ++ri) {
    const BoundRule& rule = prog_->rules[ri];
    if (eval(rule.when) == 0.0) continue;
    for (int ei = rule.begin; ei < rule.end; ++ei) {
      const BoundEffect& e = prog_->effects[ei];
      switch (e.kind) {
        case EffectKind::kMoveForward: {
          const int f = front();
          if (grid_[f] == 0) move_agent(f, heading_ & 1, heading_ < 2 ? 1 : -1);
          break;
        }
        case EffectKind::kMoveAxis: {
          const int to = bodies_[0].cell + prog_->axis_step[e.amount];
          if (grid_[to] == 0) move_agent(to, e.amount >> 1, e.amount & 1 ? -1 : 1);
          break;
        }
        case EffectKind::kGrasp:
          if (held_ < 0) {
            for (int b = prog_->first_body[e.index], end = b + prog_->counts[e.index]; b < end;
                 ++b) {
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
            if (prog_->dyn->entities[prog_->body_entity[held_]].falls) {
              while (grid_[b.cell - prog_->plane] == 0) {
                b.cell -= prog_->plane;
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
          counters_[e.index] = clamp_counter(e.index, eval(e.value));
          break;
        case EffectKind::kAdd:
          counters_[e.index] = clamp_counter(e.index, counters_[e.index] + eval(e.value));
          break;
        case EffectKind::kEvent:
          if (e.applies && eval(e.value) != 0.0) r.reward = e.reward;
          break;
      }
    }
    break;
  }
  if (prog_->dyn->goal_conditioned) {
    write_obs(obs);
    const env::GoalLayout& g = prog_->goal_layout;
    r.success =
        goal_success(obs.subspan(g.achieved_offset, g.size), obs.subspan(g.desired_offset, g.size));
  } else {
    r.success = eval(prog_->goal) != 0.0;
  }
  if (r.success) {
    r.reward = prog_->goal_reward;
    r.terminated = prog_->dyn->terminates_on_goal;
  }
  r.truncated = !r.terminated && steps_ >= prog_->max_steps;
  done_ = r.terminated || r.truncated;
  if (!prog_->dyn->goal_conditioned) write_obs(obs);
  return r;
}

}  // namespace lfgen::domains::declared
