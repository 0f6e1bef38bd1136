// What every agent shares (internal to rl, no libtorch): its config, spaces, batch size, random
// stream and update counters, the Agent accessors over them, clone() through the state bytes
// (so a copy is exactly what a checkpoint would restore) and reseed(). Derived is the concrete
// agent, constructible as Derived(config, observation_space, action_space, seed).
#pragma once

#include <cstdint>
#include <memory>
#include <utility>

#include "base/random.h"
#include "rl/agent.h"

namespace lfgen::rl {

template <class Derived>
class AgentBase : public Agent {
 public:
  const AgentConfig& config() const final { return config_; }
  const env::Space& observation_space() const final { return obs_space_; }
  const env::Space& action_space() const final { return act_space_; }
  int num_envs() const final { return n_; }
  const UpdateStats& last_update() const final { return last_; }
  long long updates() const final { return updates_; }

  std::unique_ptr<Agent> clone() const final {
    auto copy = std::make_unique<Derived>(config_, obs_space_, act_space_, 0);
    copy->load_state(save_state());
    return copy;
  }

  void reseed(std::uint64_t seed) final { rng_ = Rng(seed); }

 protected:
  AgentBase(AgentConfig config, const env::Space& obs_space, const env::Space& act_space,
            std::uint64_t seed)
      : config_(std::move(config)),
        obs_space_(obs_space),
        act_space_(act_space),
        n_(num_envs_of(config_)),
        rng_(seed) {}

  AgentConfig config_;
  env::Space obs_space_, act_space_;
  int n_;
  Rng rng_;  // every draw of the agent (initialisation, sampling, minibatches)
  long long updates_ = 0;
  UpdateStats last_;

 private:
  static int num_envs_of(const AgentConfig& c) {
    return c.algorithm().settings->num_envs(c.section(c.algo));
  }
};

}  // namespace lfgen::rl
