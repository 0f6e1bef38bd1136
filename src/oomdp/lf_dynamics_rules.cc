// The lf_dynamics reader's actions (rules and their effects) and rewards, with the check that
// every raised event is rewarded and every rewarded event raised (lf_dynamics_sections.h).
#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "base/error.h"
#include "base/quote.h"
#include "oomdp/lf_dynamics_sections.h"

namespace lfgen::oomdp {

Effect DynamicsReader::read_effect(const YAML::Node& n, const std::string& key) {
  const std::string s = r_.string(n, key);
  const auto words = [&](std::size_t from) {
    const std::size_t p = s.find_first_not_of(' ', from);
    return p == std::string::npos ? std::string() : s.substr(p);
  };
  Effect e;
  if (s == "move forward") {
    if (d_.headings == 0) r_.fail(n, key, "move forward needs a heading (agent.headings: 4)");
    e.kind = EffectKind::kMoveForward;
    return e;
  }
  if (s == "turn left" || s == "turn right") {
    if (d_.headings == 0) r_.fail(n, key, "turning needs a heading (agent.headings: 4)");
    e.kind = EffectKind::kTurn;
    e.amount = s == "turn left" ? 1 : 3;
    return e;
  }
  if (s == "remove faced") {
    if (d_.headings == 0) r_.fail(n, key, "remove faced needs a heading (agent.headings: 4)");
    e.kind = EffectKind::kRemoveFaced;
    return e;
  }
  static const char* const kAxes[6] = {"move +x", "move -x", "move +y",
                                       "move -y", "move +z", "move -z"};
  for (int a = 0; a < 6; ++a) {
    if (s != kAxes[a]) continue;
    if (a >= 4 && d_.dims != 3) r_.fail(n, key, "moves along z need a 3D grid");
    e.kind = EffectKind::kMoveAxis;
    e.amount = a;
    return e;
  }
  if (s.rfind("grasp ", 0) == 0) {
    e.kind = EffectKind::kGrasp;
    const std::string name = words(6);
    const int t = d_.entity_named(name);
    if (t < 0 || d_.entities[t].occupies) {
      std::vector<std::string> tokens;
      for (const auto& ent : d_.entities) {
        if (!ent.occupies) tokens.push_back(ent.name);
      }
      r_.fail(n, key,
              fmt::format("grasp {}: {}; the agent can hold an entity with occupies: false: {}",
                          name, t < 0 ? "no such entity" : "it occupies its cell",
                          tokens.empty() ? std::string("(none)") : join(tokens)));
    }
    e.index = t;
    return e;
  }
  if (s == "release") {
    e.kind = EffectKind::kRelease;
    return e;
  }
  if (s.rfind("event ", 0) == 0) {
    e.kind = EffectKind::kEvent;
    std::string rest = words(6);
    std::string name = rest.substr(0, rest.find(' '));
    const std::size_t if_at = rest.find(" if ");
    if (rest.find(' ') != std::string::npos && if_at == std::string::npos) {
      r_.fail(n, key, "an event is 'event NAME' or 'event NAME if EXPR'");
    }
    e.index = event_index(name);
    if (raised_at_.size() < raised_.size()) raised_at_.push_back({n, key, action_});
    if (if_at != std::string::npos) {
      e.value = compile_expr(r_, n, key, ExprNames{&domain_, &d_, true}, rest.substr(if_at + 4), s);
    }
    return e;
  }
  for (const auto& [tok, kind] :
       {std::pair{"+=", EffectKind::kAdd}, std::pair{"-=", EffectKind::kAdd},
        std::pair{"=", EffectKind::kSet}}) {
    const std::size_t at = s.find(tok);
    if (at == std::string::npos || at == 0) continue;
    if (std::string(tok) == "=" && (s[at - 1] == '+' || s[at - 1] == '-')) continue;
    std::string lhs = s.substr(0, at);
    while (!lhs.empty() && lhs.back() == ' ') lhs.pop_back();
    e.kind = kind;
    e.index = counter_named(lhs, n, key);
    // Compiled as written (messages quote the effect `s`); -= negates the value.
    const std::string rhs = words(at + std::string(tok).size());
    e.value = compile_expr(r_, n, key, ExprNames{&domain_, &d_, true}, rhs, s);
    if (std::string(tok) == "-=") e.value.code.push_back({ExprOp::kNeg});
    return e;
  }
  r_.fail(n, key,
          fmt::format("{} is not an effect; valid: move forward, turn left, turn right, remove "
                      "faced, move +x (-x, +y, -y, +z, -z), grasp ENTITY, release, COUNTER += "
                      "EXPR, COUNTER -= EXPR, COUNTER = EXPR, event NAME [if EXPR]",
                      quote(s)));
}

int DynamicsReader::event_index(const std::string& name) {
  for (std::size_t i = 0; i < raised_.size(); ++i) {
    if (raised_[i] == name) return static_cast<int>(i);
  }
  raised_.push_back(name);
  return static_cast<int>(raised_.size()) - 1;
}

void DynamicsReader::read_actions(const YAML::Node& acts) {
  const std::string k = "lf_dynamics.actions";
  r_.require_map(acts, k, "map each action's name to its list of rules");
  std::set<std::string> seen;
  for (const auto& kv : acts) {
    DeclaredAction a;
    a.name = r_.key(kv.first, k);
    const std::string action_key = k + "." + a.name;
    if (!seen.insert(a.name).second) r_.fail(kv.first, action_key, "given twice");
    if (!kv.second.IsSequence() || kv.second.size() == 0) {
      r_.fail(kv.second, action_key,
              "must be a non-empty list of rules {when: EXPR, do: [EFFECT, ...]}");
    }
    bool always_fired = false;
    action_ = a.name;
    for (std::size_t ri = 0; ri < kv.second.size(); ++ri) {
      const YAML::Node rule = kv.second[ri];
      // Keys under the list carry the rule's index: lf_dynamics.actions.craft[0].when.
      const std::string ak = fmt::format("{}[{}]", action_key, ri);
      r_.require_map(rule, ak, "a rule is {when: EXPR, do: [EFFECT, ...]}");
      r_.check_keys(rule, ak, {"when", "do"});
      if (always_fired) {
        r_.fail(rule, ak,
                "this rule can never fire: the rule before it has no condition that can fail, "
                "and an action fires its first rule that holds");
      }
      Rule out;
      if (const YAML::Node w = rule["when"]; w.IsDefined()) {
        out.when = compile(w, ak + ".when", true);
        if (const auto v = constant_value(out.when); v && *v == 0.0) {
          r_.fail(w, ak + ".when",
                  quote(out.when.text) + " is always false: the rule can never fire");
        }
      }
      always_fired = constant_value(out.when).has_value();
      const YAML::Node effects = r_.require(rule, "do", ak, "list the rule's effects");
      if (!effects.IsSequence()) r_.fail(effects, ak + ".do", "must be a list of effects");
      for (std::size_t ei = 0; ei < effects.size(); ++ei) {
        out.effects.push_back(read_effect(effects[ei], fmt::format("{}.do[{}]", ak, ei)));
      }
      a.rules.push_back(std::move(out));
    }
    d_.actions.push_back(std::move(a));
  }
  if (d_.actions.empty()) r_.fail(acts, k, "declare at least one action");
}

void DynamicsReader::read_rewards(const YAML::Node& rw) {
  const std::string k = "lf_dynamics.rewards";
  if (!rw.IsDefined()) return;
  r_.require_map(rw, k, "e.g. rewards: {step: {option: step_reward, value: -1}, ...}");
  r_.check_keys(rw, k, {"step", "goal", "events"});
  auto one = [&](const YAML::Node& n, const std::string& key, std::string& option, double& value,
                 bool* source_only) {
    r_.require_map(n, key, "e.g. {option: step_reward, value: -1}");
    if (source_only) {
      r_.check_keys(n, key, {"option", "value", "source_tasks_only"});
      if (n["source_tasks_only"].IsDefined()) {
        *source_only = r_.boolean(n["source_tasks_only"], key + ".source_tasks_only");
      }
    } else {
      r_.check_keys(n, key, {"option", "value"});
    }
    if (n["option"].IsDefined()) option = r_.string(n["option"], key + ".option");
    if (n["value"].IsDefined()) {
      value = r_.number(n["value"], key + ".value");
      if (std::fabs(value) > 1e9) r_.fail(n["value"], key + ".value", "must lie in [-1e9, 1e9]");
    }
    if (option == "max_steps" || option.empty()) {
      r_.fail(n, key + ".option", "name the env option that sets this reward (not max_steps)");
    }
    for (const auto& o : options_) {
      if (o == option) r_.fail(n, key + ".option", quote(option) + " names another reward");
    }
    options_.push_back(option);
  };
  if (rw["step"].IsDefined()) one(rw["step"], k + ".step", d_.step_option, d_.step_reward, nullptr);
  if (rw["goal"].IsDefined()) one(rw["goal"], k + ".goal", d_.goal_option, d_.goal_reward, nullptr);
  if (const YAML::Node ev = rw["events"]; ev.IsDefined()) {
    r_.require_map(ev, k + ".events", "map each event to {option: NAME, value: V}");
    for (const auto& kv : ev) {
      DeclaredEvent e;
      e.name = r_.key(kv.first, k + ".events");
      for (const auto& other : d_.events) {
        if (other.name == e.name) r_.fail(kv.first, k + ".events." + e.name, "given twice");
      }
      e.option = e.name;
      one(kv.second, k + ".events." + e.name, e.option, e.reward, &e.source_tasks_only);
      event_nodes_.push_back(kv.first);
      d_.events.push_back(std::move(e));
    }
  }
  rewards_node_ = rw;
}

// Every raised event has a reward and every rewarded event is raised; the effects' event
// indices are renumbered into d_.events.
void DynamicsReader::check_events() {
  std::vector<int> to_declared(raised_.size(), -1);
  for (std::size_t i = 0; i < raised_.size(); ++i) {
    for (std::size_t j = 0; j < d_.events.size(); ++j) {
      if (d_.events[j].name == raised_[i]) to_declared[i] = static_cast<int>(j);
    }
    if (to_declared[i] < 0) {
      std::vector<std::string> names;
      for (const auto& e : d_.events) names.push_back(e.name);
      const RaisedAt& at = raised_at_[i];
      r_.fail(at.node, at.key,
              fmt::format("action {} raises event {}, which has no reward; declare it under "
                          "lf_dynamics.rewards.events, e.g. {}: {{option: {}, value: 1}} "
                          "(declared: {})",
                          quote(at.action), quote(raised_[i]), escape(raised_[i]),
                          escape(raised_[i]), names.empty() ? std::string("(none)") : join(names)));
    }
  }
  for (std::size_t j = 0; j < d_.events.size(); ++j) {
    if (std::find(raised_.begin(), raised_.end(), d_.events[j].name) == raised_.end()) {
      r_.fail(event_nodes_[j], "lf_dynamics.rewards.events." + d_.events[j].name,
              "no rule raises this event (an effect 'event " + d_.events[j].name +
                  "'), so its reward can never be given");
    }
  }
  for (auto& a : d_.actions) {
    for (auto& rule : a.rules) {
      for (auto& e : rule.effects) {
        if (e.kind == EffectKind::kEvent) e.index = to_declared[e.index];
      }
    }
  }
}

}  // namespace lfgen::oomdp
