// VecEnv: N envs of one task stepped as a batch into one contiguous observation buffer
// (N x obs_dim floats, row i = env i). Envs that end an episode are reset at once (auto-reset);
// the observation that ended the episode is kept in final_observations() so that an agent can
// bootstrap a truncated episode. Episode statistics are reported as episodes end. step()
// allocates nothing.
//
// Seeding: env i's k-th episode is seeded with derive_seed(derive_seed(seed, i), k), so a batch
// is reproducible from its seed alone.
//
// Copying (lfgen.VectorEnv's pickling): a batch built with record_episodes keeps each env's
// current episode as an EpisodeRecord (env/episode_record.h); a batch built with the same seed
// is put where it stands by restore_env with each env's episode index and recorded actions.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "env/env.h"
#include "env/episode_record.h"

namespace lfgen::env {

struct EpisodeStats {
  int env_index = 0;
  double episode_return = 0.0;
  int length = 0;
  bool success = false;
};

class VecEnv {
 public:
  // All envs must have equal spaces (else lfgen::Error). Resets every env. record_episodes:
  // keep each env's current episode's seed and actions (episode_record); a trainer needs none.
  VecEnv(std::vector<std::unique_ptr<Env>> envs, std::uint64_t seed, bool record_episodes = false);

  int num_envs() const { return static_cast<int>(envs_.size()); }
  const Space& observation_space() const { return envs_.front()->observation_space(); }
  const Space& action_space() const { return envs_.front()->action_space(); }
  int obs_dim() const { return obs_dim_; }
  int action_dim() const { return act_dim_; }

  // Starts every env afresh as construction does, with a new seed: episode counters go back to
  // 0 and env i's next episodes are seeded from derive_seed(seed, i). Allocates nothing.
  void reset(std::uint64_t seed);
  // Ends every env's current episode and starts its next one, keeping the seed: env i's
  // episode counter goes on, so the batch continues its streams of episodes instead of
  // repeating them (Gymnasium's reset(seed=None)). The ended episodes are not reported in
  // finished(). Allocates nothing.
  void start_next_episodes();

  // Steps every env with its row of `actions` (num_envs x action_dim floats). With
  // record_episodes, each record grows to the longest episode and is reused after that.
  void step(std::span<const float> actions);

  // After construction or step(): current observations (num_envs x obs_dim).
  std::span<const float> observations() const { return obs_; }
  // Results of the last step, per env.
  std::span<const float> rewards() const { return rewards_; }
  std::span<const std::uint8_t> terminated() const { return terminated_; }
  std::span<const std::uint8_t> truncated() const { return truncated_; }
  // Whether the task's goal held after each env's last step (StepResult::success; for an env
  // whose episode ended, at its final step). 0 after a reset.
  std::span<const std::uint8_t> successes() const { return successes_; }
  // Row i holds env i's last observation of the episode that ended in the last step (only
  // meaningful where terminated or truncated is set).
  std::span<const float> final_observations() const { return final_obs_; }
  // Episodes that ended during the last step.
  std::span<const EpisodeStats> finished() const { return finished_; }

  Env& env(int i) { return *envs_[i]; }
  long long total_steps() const { return total_steps_; }

  // Copying a batch (lfgen.VectorEnv's pickling): an env cannot hand its state out, but every
  // draw of an episode comes from the episode's seed, so a copy built with the same seed puts
  // env i back at its episode of the stream and replays the actions that episode has taken.
  std::uint64_t seed() const { return seed_; }
  // Env i's current episode: its seed and the actions it has taken (built with
  // record_episodes, else lfgen::Error). Started afresh as each episode starts.
  const EpisodeRecord& episode_record(int i) const;
  // Env i's episode counter: its current episode is seeded derive_seed(derive_seed(seed, i), k).
  std::uint64_t episode_index(int i) const { return episode_index_[i]; }
  // Resets env i to episode `episode` of its stream and steps it with `actions` (steps x
  // action_dim floats, taken in that episode: none may end it, else lfgen::Error), as they were
  // taken (replay_episode); its observation row, episode statistics and record follow. The last
  // step's results (rewards, flags, finished()) are cleared. Allocates nothing unless it
  // records more actions than its record has held.
  void restore_env(int i, std::uint64_t episode, std::span<const float> actions);
  void set_total_steps(long long n) { total_steps_ = n; }

 private:
  std::uint64_t episode_seed(int i) const;
  std::span<float> obs_row(int i);
  void reset_env(int i);
  void clear_step_results();

  std::vector<std::unique_ptr<Env>> envs_;
  std::uint64_t seed_;
  int obs_dim_ = 0;
  int act_dim_ = 0;
  std::vector<float> obs_, final_obs_, rewards_;
  std::vector<std::uint8_t> terminated_, truncated_, successes_;
  std::vector<std::uint64_t> episode_index_;
  std::vector<double> ep_return_;
  std::vector<int> ep_length_;
  std::vector<EpisodeStats> finished_;
  std::vector<EpisodeRecord> records_;  // per env, with record_episodes; else empty
  long long total_steps_ = 0;
};

}  // namespace lfgen::env
