// REINFORCE's field table and registry entry.
#include "rl/reinforce_config.h"

#include "rl/config_fields.h"

namespace lfgen::rl {

namespace fields {
namespace {

struct ReinforceTable {
  template <class F>
  static void fields(ReinforceConfig& c, F&& f) {
    f("num_envs", c.num_envs, Positive{kMaxEnvs});
    f("batch_episodes", c.batch_episodes, Positive{kMaxBatchEpisodes});
    f("hidden", c.hidden, Widths{});
    f("activation", c.activation, NoLimit{});
    f("learning_rate", c.learning_rate, InRange{0, 1, true});
    f("rmsprop_alpha", c.rmsprop_alpha, InRange{0, 1});
    f("rmsprop_epsilon", c.rmsprop_epsilon, InRange{0, 1, true});
    f("epsilon", c.epsilon, InRange{0, 1});
    f("gamma", c.gamma, InRange{0, 1});
    f("normalize_returns", c.normalize_returns, NoLimit{});
  }
};

}  // namespace
}  // namespace fields

ReinforceConfig ReinforceConfig::defaults(oomdp::Fidelity fidelity) {
  ReinforceConfig c;
  if (fidelity == oomdp::Fidelity::kHigh) {
    c.hidden = {16};
    c.gamma = 0.995;
  }
  return c;
}

Algorithm reinforce_algorithm() {
  Algorithm a = fields::entry<ReinforceConfig, fields::ReinforceTable>(
      "REINFORCE as the paper's reference (epsilon-greedy, RMSProp): Discrete actions");
  a.discrete_actions = true;
  a.always_in_json = true;
  return a;
}

}  // namespace lfgen::rl
