// PPO's settings (`--algo ppo`, the agent file's `ppo:` section): clipped surrogate, GAE(lambda),
// optional value clipping, entropy bonus, advantage normalisation, minibatch epochs,
// gradient-norm clipping, optional linear learning-rate decay; a Categorical policy for
// Discrete actions, a diagonal Gaussian for Box actions; separate or shared actor/critic MLPs.
// The field table with each field's range is in rl/ppo_config.cc.
//
// No libtorch here: non-RL code may include this header.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "env/space.h"
#include "oomdp/domain.h"
#include "rl/agent.h"
#include "rl/config.h"

namespace lfgen::rl {

struct PpoConfig {
  static constexpr const char* kAlgorithm = "ppo";

  int num_envs = 64;             // envs stepped as one batch
  int rollout_steps = 128;       // steps per env between updates (batch = num_envs * rollout_steps)
  int epochs = 4;                // passes over each batch
  int minibatches = 4;           // minibatches per epoch (minibatch = batch / minibatches)
  double learning_rate = 3e-4;   // Adam
  bool linear_lr_decay = false;  // decay the learning rate linearly to 0 over a task's budget
  double adam_epsilon = 1e-5;
  double gamma = 0.99;         // discount (HF default: 0.995, for 600-step episodes)
  double gae_lambda = 0.95;    // GAE(lambda)
  double clip_range = 0.2;     // PPO ratio clip epsilon
  double value_clip = 0.0;     // > 0: clip the value change to +-value_clip (in normalised units)
  double value_coef = 0.5;     // weight of the value loss
  double entropy_coef = 0.01;  // weight of the entropy bonus
  double max_grad_norm = 0.5;  // global gradient-norm clip; 0: none
  bool normalize_advantages = true;  // per minibatch
  // Rewards are multiplied by reward_scale, then (normalize_rewards) divided by the running
  // standard deviation of the discounted return and clipped to +-reward_clip (0: no clip).
  double reward_scale = 1.0;
  bool normalize_rewards = true;
  double reward_clip = 10.0;
  std::vector<int> hidden = {64, 64};  // hidden layer widths
  Activation activation = Activation::kRelu;
  bool shared_network = false;  // one trunk with policy and value heads, else two MLPs
  double init_log_std = 0.0;    // Box actions: initial log standard deviation

  // The defaults at a fidelity: gamma 0.995 in HF.
  static PpoConfig defaults(oomdp::Fidelity fidelity);
  bool operator==(const PpoConfig&) const = default;
};

// The PPO agent for these spaces (rl/ppo.cc): Discrete or Box actions.
std::unique_ptr<Agent> make_ppo_agent(const AgentConfig& config,
                                      const env::Space& observation_space,
                                      const env::Space& action_space, std::uint64_t seed);

}  // namespace lfgen::rl
