// REINFORCE's settings (`--algo reinforce`, the agent file's `reinforce:` section), as the
// paper's reference implementation had it (DOMAINS.md): one hidden layer (10 units LF, 16 HF),
// RMSProp lr 1e-3 decay 0.99, epsilon-greedy 0.1, gamma 0.95 LF / 0.995 HF; Monte-Carlo returns,
// standardised per batch. Discrete actions only. The field table is in rl/reinforce_config.cc.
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

struct ReinforceConfig {
  static constexpr const char* kAlgorithm = "reinforce";

  int num_envs = 8;                // envs stepped as one batch
  int batch_episodes = 10;         // complete episodes per gradient step
  std::vector<int> hidden = {10};  // paper: 10 (LF), 16 (HF)
  Activation activation = Activation::kRelu;
  double learning_rate = 1e-3;  // RMSProp
  double rmsprop_alpha = 0.99;  // RMSProp decay
  double rmsprop_epsilon = 1e-5;
  double epsilon = 0.1;           // epsilon-greedy: a uniform random action with this probability
  double gamma = 0.95;            // paper: 0.95 (LF), 0.995 (HF)
  bool normalize_returns = true;  // standardise the returns of each batch

  // The paper's defaults at a fidelity: hidden {16} and gamma 0.995 in HF.
  static ReinforceConfig defaults(oomdp::Fidelity fidelity);
  bool operator==(const ReinforceConfig&) const = default;
};

// The REINFORCE agent for these spaces (rl/reinforce.cc): Discrete actions only.
std::unique_ptr<Agent> make_reinforce_agent(const AgentConfig& config,
                                            const env::Space& observation_space,
                                            const env::Space& action_space, std::uint64_t seed);

}  // namespace lfgen::rl
