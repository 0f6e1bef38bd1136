// The lf_dynamics reader's effect lists, with what the plain effects (lf_dynamics_rules.cc) do
// not cover: conditional effects ({if: EXPR, do: [...], else: [...]}), removing a token
// (`remove TOKEN`), and the `triggers:` section (rules run after every action). Reference:
// docs/lf_dynamics.md, "Effects" and "Triggers".
#include <fmt/format.h>

#include "base/error.h"
#include "base/quote.h"
#include "oomdp/lf_dynamics_sections.h"

namespace lfgen::oomdp {
namespace {

// Deepest nesting of conditional effects, and most effects in one rule (skips are 16-bit).
constexpr int kMaxIfDepth = 8;
constexpr std::size_t kMaxRuleEffects = 4096;

}  // namespace

void DynamicsReader::read_effects(const YAML::Node& list, const std::string& key,
                                  std::vector<Effect>& out, int depth) {
  if (!list.IsSequence()) r_.fail(list, key, "must be a list of effects");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    // Keys under the list carry the effect's index: lf_dynamics.actions.open[0].do[1].
    const std::string k = fmt::format("{}[{}]", key, i);
    if (out.size() >= kMaxRuleEffects) {
      r_.fail(n, k, fmt::format("a rule has at most {} effects", kMaxRuleEffects));
    }
    if (n.IsMap()) {
      read_conditional(n, k, out, depth);
      continue;
    }
    const std::string s = n.IsScalar() ? n.Scalar() : std::string();
    if (s.rfind("remove ", 0) == 0 && s != "remove faced") {
      out.push_back(read_remove(n, k, s.substr(7)));
      continue;
    }
    out.push_back(read_effect(n, k));
  }
}

// {if: EXPR, do: [...], else: [...]}: kIf (skip the body when EXPR does not hold), the body,
// then with an else: kJump over the else body, and the else body.
void DynamicsReader::read_conditional(const YAML::Node& n, const std::string& key,
                                      std::vector<Effect>& out, int depth) {
  const std::string k = key + ".if";
  r_.check_keys(n, key, {"if", "do", "else"});
  const YAML::Node cond = r_.require(n, "if", key,
                                     "a conditional effect is {if: EXPR, do: [EFFECT, ...]}, "
                                     "with an optional else: [EFFECT, ...]");
  if (depth >= kMaxIfDepth) {
    r_.fail(n, key, fmt::format("conditional effects nest at most {} deep", kMaxIfDepth));
  }
  Effect test;
  test.kind = EffectKind::kIf;
  test.value = compile(cond, k, true);
  if (const auto v = constant_value(test.value)) {
    r_.fail(cond, k,
            fmt::format("{} is always {}: write its effects {}", quote(test.value.text),
                        *v != 0.0 ? "true" : "false",
                        *v != 0.0 ? "without the if" : "nowhere (they never run)"));
  }
  const std::size_t at = out.size();
  out.push_back(test);
  read_effects(r_.require(n, "do", key, "list the effects that run when the condition holds"),
               key + ".do", out, depth + 1);
  if (out.size() == at + 1) r_.fail(n["do"], key + ".do", "list at least one effect");
  const YAML::Node other = n["else"];
  if (!other.IsDefined()) {
    out[at].amount = static_cast<int>(out.size() - at - 1);
    return;
  }
  const std::size_t jump = out.size();
  Effect skip;
  skip.kind = EffectKind::kJump;
  out.push_back(skip);
  out[at].amount = static_cast<int>(out.size() - at - 1);
  read_effects(other, key + ".else", out, depth + 1);
  if (out.size() == jump + 1) r_.fail(other, key + ".else", "list at least one effect");
  out[jump].amount = static_cast<int>(out.size() - jump - 1);
}

// `remove TOKEN`: the first instance of the token on the agent's cell is taken off the grid.
Effect DynamicsReader::read_remove(const YAML::Node& n, const std::string& key,
                                   const std::string& rest) {
  const std::size_t b = rest.find_first_not_of(' ');
  const std::string name = b == std::string::npos ? std::string() : rest.substr(b);
  const int t = d_.entity_named(name);
  if (t < 0 || d_.entities[t].occupies) {
    const std::vector<std::string> tokens = d_.token_names();
    r_.fail(n, key,
            fmt::format("remove {}: {}; remove takes a token (an entity with occupies: false) "
                        "that lies on the agent's cell: {}, or 'remove faced' for the faced "
                        "cell's entity",
                        quote(name), t < 0 ? "no such entity" : "it occupies its cell",
                        tokens.empty() ? std::string("(none)") : join(tokens)));
  }
  Effect e;
  e.kind = EffectKind::kRemoveToken;
  e.index = t;
  return e;
}

void DynamicsReader::read_triggers(const YAML::Node& list) {
  const std::string k = "lf_dynamics.triggers";
  if (!list.IsDefined()) return;
  if (!list.IsSequence()) {
    r_.fail(list, k, "must be a list of rules, e.g. [{when: on(coin), do: [remove coin]}]");
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node rule = list[i];
    const std::string tk = fmt::format("{}[{}]", k, i);
    action_ = fmt::format("triggers[{}]", i);  // what raises its events, for check_events
    r_.require_map(rule, tk, "a trigger is {when: EXPR, do: [EFFECT, ...]}");
    r_.check_keys(rule, tk, {"when", "do"});
    Rule out;
    if (const YAML::Node w = rule["when"]; w.IsDefined()) {
      out.when = compile(w, tk + ".when", true);
      if (const auto v = constant_value(out.when); v && *v == 0.0) {
        r_.fail(w, tk + ".when", quote(out.when.text) + " is always false: it can never fire");
      }
    }
    read_effects(r_.require(rule, "do", tk, "list the trigger's effects"), tk + ".do", out.effects,
                 0);
    if (out.effects.empty()) r_.fail(rule["do"], tk + ".do", "list at least one effect");
    d_.triggers.push_back(std::move(out));
  }
}

// check_events renumbers the actions' event effects into d_.events; the triggers' the same way.
void DynamicsReader::renumber_trigger_events() {
  for (auto& rule : d_.triggers) {
    for (auto& e : rule.effects) {
      if (e.kind != EffectKind::kEvent) continue;
      const std::string& name = raised_[e.index];
      for (std::size_t j = 0; j < d_.events.size(); ++j) {
        if (d_.events[j].name == name) e.index = static_cast<int>(j);
      }
    }
  }
}

}  // namespace lfgen::oomdp
