// Agent: an RL learner (any registered algorithm, rl/algorithm.h) behind a small interface with no
// libtorch in sight, so that the curriculum search and the experiment runner can hold, copy and
// train policies without compiling torch.
//
// An agent sees only spaces (env::Space) and a batch of envs (env::VecEnv). It learns by being
// stepped: each step() acts in every env of the batch at once, stores the transitions and,
// when it has gathered enough (a PPO rollout, a REINFORCE batch of episodes), updates its
// networks. Its whole state (weights, optimiser, random stream, reward statistics) round-trips
// through save_state()/load_state() bit for bit, which is what checkpoints and clone() use.
//
// Randomness: every draw (weight initialisation, action sampling, minibatch order) comes from
// one lfgen::Rng seeded by make_agent's seed; libtorch's global generator is not used. With
// threads = 1, the same seed gives the same agent and the same learning, bit for bit.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "env/space.h"
#include "rl/config.h"

namespace lfgen::env {
class Env;
class VecEnv;
}  // namespace lfgen::env

namespace lfgen::rl {

// What the last update did (NaN where an algorithm has no such quantity).
struct UpdateStats {
  long long update = 0;        // updates since the agent was made
  double policy_loss = 0.0;    // mean over minibatches
  double value_loss = 0.0;     // PPO: mean squared error of the (normalised) value
  double entropy = 0.0;        // mean policy entropy
  double approx_kl = 0.0;      // PPO: mean of (r - 1) - log r
  double clip_fraction = 0.0;  // PPO: fraction of ratios outside the clip range
  double grad_norm = 0.0;      // before clipping, mean over minibatches
  double learning_rate = 0.0;
  // False when a loss, a gradient norm or a parameter is NaN or infinite after the update.
  bool finite = true;
};

class Agent {
 public:
  virtual ~Agent() = default;

  virtual const AgentConfig& config() const = 0;
  virtual const env::Space& observation_space() const = 0;
  virtual const env::Space& action_space() const = 0;
  // Envs per batch the agent steps (the VecEnv given to step() must have this many).
  virtual int num_envs() const = 0;

  // A deep copy (networks, optimiser state, random stream): training the copy leaves this one
  // as it was.
  virtual std::unique_ptr<Agent> clone() const = 0;

  // Starts a new task: resets the optimiser's state (and the learning-rate schedule, whose
  // horizon is `budget` steps) but keeps the networks.
  virtual void begin_task(long long budget) = 0;
  // Acts once in every env of `envs` (observations() of the current step), steps the batch and
  // stores the transitions; updates when a rollout/batch is complete. Returns true when it
  // updated (see last_update()).
  virtual bool step(env::VecEnv& envs) = 0;
  // Drops whatever was gathered since the last update (a partial rollout, unfinished
  // episodes): called before the envs are replaced by a new batch.
  virtual void end_segment() = 0;
  virtual const UpdateStats& last_update() const = 0;
  virtual long long updates() const = 0;

  // Actions for `obs` (n rows of observation_space().flat_size()) into `actions` (n rows of
  // action_space().flat_size()). deterministic: the most likely action / the Gaussian mean;
  // else a sample (which advances the agent's random stream). Changes no weights.
  virtual void act(std::span<const float> obs, std::span<float> actions, bool deterministic) = 0;

  // The agent's whole state as bytes, and back. load_state() requires an agent made with the
  // same config and spaces (else lfgen::Error).
  virtual std::string save_state() const = 0;
  virtual void load_state(const std::string& bytes) = 0;
  // The state a finished run's checkpoint keeps: all that a later task reads of it, which for an
  // off-policy agent is everything but a replay the next task's begin_task() would clear (a
  // 1M-step HER run's replay is ~120 MB; its networks a few MB). Loading it and going on with a
  // new task is bit for bit loading save_state() and doing the same.
  virtual std::string save_final_state() const { return save_state(); }
  // Restarts the agent's random stream from `seed` (weights and optimiser untouched): a policy
  // handed to several children of a beam node (load_state) then samples differently in each.
  virtual void reseed(std::uint64_t seed) = 0;

  // All network weights, flattened (for tests and fingerprints).
  virtual std::vector<float> flat_parameters() const = 0;
};

// Builds an agent of config.algo (rl/algorithm.h) for these spaces: PPO takes Discrete or Box
// actions; REINFORCE Discrete only; HER (rl/her.h) Discrete or bounded one-dimensional Box
// actions, and goal-conditioned envs (else lfgen::Error). The observation space must be a Box.
std::unique_ptr<Agent> make_agent(const AgentConfig& config, const env::Space& observation_space,
                                  const env::Space& action_space, std::uint64_t seed);

// make_agent for `env`'s spaces, refusing too what the agent would refuse only at its first
// step (the algorithm's Algorithm::check_env: HER in an env that is not goal-conditioned). Commands
// call it on a probe env of each fidelity they train in before any work, so that an agent config
// that cannot learn in an env is refused before a search or earlier runs have spent their time, not
// after.
std::unique_ptr<Agent> make_agent_for(const AgentConfig& config, const env::Env& env,
                                      std::uint64_t seed);
// Sets libtorch's intra-op threads and OpenBLAS's threads (process-wide), and raises glibc's
// mmap/trim thresholds so that libtorch's short-lived tensors do not page-fault on every
// allocation (5x faster training here). make_agent() and train() call it with config.threads.
void configure_runtime(int threads);

}  // namespace lfgen::rl
