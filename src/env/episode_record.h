// EpisodeRecord: what rebuilds an env's current episode, for copying an env that cannot hand
// its state out (lfgen.Env's and lfgen.VectorEnv's pickling, VecEnv::restore_env).
//
// What is recorded: the seed the episode was reset with and every action it has been stepped
// with since, in order, as the env was stepped with it (after any clipping by the caller), as
// action_dim floats per step. Nothing else: no observation, reward or env state.
//
// How a replay rebuilds the state: replay_episode() resets a fresh or used env built from the
// same task and options with the seed and steps it with the actions in order.
//
// Determinism contract: an Env draws every random number of an episode from its reset seed
// (env/env.h), and its step is a function of its state and action alone, so the replayed env
// is bit for bit where the original stands: its observation, and the observation, reward,
// flags and state that the next step with any action gives, equal the original's. It holds
// for any env built from the same task and options, in this build (floating point is not
// promised equal across compilers or machines).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "env/env.h"

namespace lfgen::env {

class EpisodeRecord {
 public:
  // A record for actions of `action_dim` floats (>= 1), started at no episode.
  explicit EpisodeRecord(int action_dim);

  // Starts recording an episode reset with `seed`: no actions yet. Keeps the buffer's
  // capacity, so recording allocates nothing once it has held the longest episode.
  void start(std::uint64_t seed);
  // Appends one step's action (action_dim floats, else lfgen::Error).
  void record(std::span<const float> action);
  // Makes this the record of the episode reset with `seed` and stepped with `actions` (steps x
  // action_dim floats; a size that is not a multiple of action_dim is an lfgen::Error).
  void assign(std::uint64_t seed, std::span<const float> actions);
  // Room for `steps` actions without reallocating.
  void reserve(int steps);

  std::uint64_t seed() const { return seed_; }
  int action_dim() const { return action_dim_; }
  // The episode's actions so far: steps() x action_dim floats, row t = step t's action.
  std::span<const float> actions() const { return actions_; }
  int steps() const { return static_cast<int>(actions_.size()) / action_dim_; }

 private:
  int action_dim_;
  std::uint64_t seed_ = 0;
  std::vector<float> actions_;
};

// What replay_episode did: the steps it took, their rewards summed in order from 0.0 (as an
// episode's return is summed), and the last step's result (a default one when it took none).
struct Replayed {
  int steps = 0;
  double episode_return = 0.0;
  StepResult last;
};

// Rebuilds an episode: env.reset(seed, obs), then env.step with each row of `actions` (steps x
// action size floats) in order; `obs` ends holding the last observation. It stops after a step
// that ends the episode (last.done()): the rows after it are not stepped, and steps tells how
// many were. Allocates nothing.
Replayed replay_episode(Env& env, std::uint64_t seed, std::span<const float> actions,
                        std::span<float> obs);
inline Replayed replay_episode(Env& env, const EpisodeRecord& record, std::span<float> obs) {
  return replay_episode(env, record.seed(), record.actions(), obs);
}

}  // namespace lfgen::env
