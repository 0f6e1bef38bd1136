// The random baseline (`--algo random`, the agent file's `random:` section): an agent that
// acts uniformly at random and never learns. A run of it measures the floor every learner
// should clear on a task: its success rate and return by chance, through the same trainer,
// curves and evaluations. Discrete actions: a uniform index; Box actions: a uniform draw in
// each dimension's [low, high] (every bound must be finite).
//
// No libtorch here: non-RL code may include this header.
#pragma once

#include <cstdint>
#include <memory>

#include "env/space.h"
#include "oomdp/domain.h"
#include "rl/agent.h"

namespace lfgen::rl {

struct RandomConfig {
  static constexpr const char* kAlgorithm = "random";

  int num_envs = 8;  // envs stepped as one batch

  static RandomConfig defaults(oomdp::Fidelity /*fidelity*/) { return {}; }
  bool operator==(const RandomConfig&) const = default;
};

// Throws lfgen::Error for a Box action space with an infinite bound.
std::unique_ptr<Agent> make_random_agent(const AgentConfig& config,
                                         const env::Space& observation_space,
                                         const env::Space& action_space, std::uint64_t seed);

}  // namespace lfgen::rl
