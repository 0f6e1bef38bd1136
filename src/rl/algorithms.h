// Factories of the algorithms behind rl::Agent (internal to src/rl; no libtorch here).
#pragma once

#include <cstdint>
#include <memory>

#include "rl/agent.h"
#include "rl/her.h"  // make_her_agent

namespace lfgen::rl {

std::unique_ptr<Agent> make_ppo_agent(const AgentConfig& config,
                                      const env::Space& observation_space,
                                      const env::Space& action_space, std::uint64_t seed);
// The DQN variant of HER (rl/dqn.cc); config.her.variant must be dqn (make_her_agent resolves
// it).
std::unique_ptr<Agent> make_dqn_agent(const AgentConfig& config,
                                      const env::Space& observation_space,
                                      const env::Space& action_space, std::uint64_t seed);
std::unique_ptr<Agent> make_reinforce_agent(const AgentConfig& config,
                                            const env::Space& observation_space,
                                            const env::Space& action_space, std::uint64_t seed);

}  // namespace lfgen::rl
