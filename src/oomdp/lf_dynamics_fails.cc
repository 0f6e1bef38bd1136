// The lf_dynamics reader's failure endings (`fails:`): conditions that end an episode in
// failure, each with its reward and the env option that overrides it. Reference:
// docs/lf_dynamics.md, "The episode" and `fails`.
#include <cmath>

#include <fmt/format.h>

#include "base/error.h"
#include "base/quote.h"
#include "oomdp/lf_dynamics_sections.h"

namespace lfgen::oomdp {

void DynamicsReader::read_fails(const YAML::Node& f) {
  const std::string k = "lf_dynamics.fails";
  if (!f.IsDefined()) return;
  r_.require_map(f, k,
                 "map each failure to {when: EXPR, value: REWARD}, e.g. burned: {when: "
                 "on(lava), value: -10}");
  for (const auto& kv : f) {
    DeclaredFailure fail;
    fail.name = r_.key(kv.first, k);
    const std::string fk = k + "." + fail.name;
    r_.require_map(kv.second, fk, "e.g. {when: on(lava), option: burn_reward, value: -10}");
    r_.check_keys(kv.second, fk, {"when", "option", "value"});
    const YAML::Node w = r_.require(kv.second, "when", fk, "give the condition, e.g. on(lava)");
    fail.when = compile(w, fk + ".when", true);
    if (const auto v = constant_value(fail.when)) {
      r_.fail(w, fk + ".when",
              fmt::format("{} is always {}", quote(fail.when.text),
                          *v != 0.0 ? "true: every episode would fail at its first step"
                                    : "false: the episode can never fail this way"));
    }
    const YAML::Node value = r_.require(kv.second, "value", fk,
                                        "give the reward of the step that fails, e.g. value: -10");
    fail.reward = r_.number(value, fk + ".value");
    if (std::fabs(fail.reward) > 1e9) r_.fail(value, fk + ".value", "must lie in [-1e9, 1e9]");
    fail.option = fail.name;
    if (const YAML::Node o = kv.second["option"]; o.IsDefined()) {
      fail.option = r_.string(o, fk + ".option");
    }
    // Every reward has its own option: the step's, the goal's, the events' and the others.
    std::vector<std::string> taken = {"max_steps", d_.step_option, d_.goal_option};
    for (const auto& e : d_.events) taken.push_back(e.option);
    for (const auto& other : d_.fails) taken.push_back(other.option);
    for (const auto& t : taken) {
      if (t == fail.option) {
        r_.fail(kv.second["option"].IsDefined() ? kv.second["option"] : kv.first, fk + ".option",
                fmt::format("{} is already the option of {}; give this failure its own",
                            quote(fail.option),
                            t == "max_steps" ? std::string("the episode limit")
                                             : std::string("another reward")));
      }
    }
    if (d_.goal_conditioned) {
      r_.fail(kv.first, fk,
              "a goal-conditioned declaration (goal vectors) rewards only the goal and the "
              "step, so that the reward is a function of the goals; drop fails");
    }
    d_.fails.push_back(std::move(fail));
  }
}

}  // namespace lfgen::oomdp
