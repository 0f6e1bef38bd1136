// PPO's field table and registry entry.
#include "rl/ppo_config.h"

#include <string>

#include "rl/config_fields.h"

namespace lfgen::rl {

namespace fields {
namespace {

struct PpoTable {
  template <class F>
  static void fields(PpoConfig& c, F&& f) {
    f("num_envs", c.num_envs, Positive{kMaxEnvs});
    f("rollout_steps", c.rollout_steps, Positive{});
    f("epochs", c.epochs, Positive{kMaxEpochs});
    f("minibatches", c.minibatches, Positive{});
    f("learning_rate", c.learning_rate, InRange{0, 1, true});
    f("linear_lr_decay", c.linear_lr_decay, NoLimit{});
    f("adam_epsilon", c.adam_epsilon, InRange{0, 1, true});
    f("gamma", c.gamma, InRange{0, 1});
    f("gae_lambda", c.gae_lambda, InRange{0, 1});
    f("clip_range", c.clip_range, InRange{0, 10, true});
    f("value_clip", c.value_clip, InRange{0, 1e6});
    f("value_coef", c.value_coef, InRange{0, 1e6});
    f("entropy_coef", c.entropy_coef, InRange{0, 1e6});
    f("max_grad_norm", c.max_grad_norm, InRange{0, 1e6});
    f("normalize_advantages", c.normalize_advantages, NoLimit{});
    f("reward_scale", c.reward_scale, InRange{0, 1e6, true});
    f("normalize_rewards", c.normalize_rewards, NoLimit{});
    f("reward_clip", c.reward_clip, InRange{0, 1e6});
    f("hidden", c.hidden, Widths{});
    f("activation", c.activation, NoLimit{});
    f("shared_network", c.shared_network, NoLimit{});
    f("init_log_std", c.init_log_std, InRange{-20, 20});
  }

  // The batch (num_envs x rollout_steps) splits into whole minibatches and stays within
  // kMaxBatch. `name` is escaped.
  static void check(const PpoConfig& p, const std::string& name, const std::string& /*section*/) {
    const long long batch = static_cast<long long>(p.num_envs) * p.rollout_steps;
    if (batch < p.minibatches) {
      throw Error(name + ": ppo.minibatches must be at most num_envs * rollout_steps");
    }
    if (batch % p.minibatches != 0) {
      // Otherwise batch % minibatches samples would be left out of every epoch.
      throw Error(fmt::format(
          "{}: ppo.minibatches ({}) must divide the batch, num_envs * rollout_steps = {} * {} = {}",
          name, p.minibatches, p.num_envs, p.rollout_steps, batch));
    }
    fields::at_most(batch, kMaxBatch, name, "ppo.num_envs x ppo.rollout_steps");
  }
};

}  // namespace
}  // namespace fields

PpoConfig PpoConfig::defaults(oomdp::Fidelity fidelity) {
  PpoConfig c;
  if (fidelity == oomdp::Fidelity::kHigh) c.gamma = 0.995;
  return c;
}

Algorithm ppo_algorithm() {
  Algorithm a = fields::entry<PpoConfig, fields::PpoTable>(
      "PPO (clipped surrogate, GAE): Discrete or Box actions");
  a.discrete_actions = true;
  a.box_actions = true;
  a.always_in_json = true;
  return a;
}

}  // namespace lfgen::rl
