// HerMemory: what the HER learners share (rl/her.h: the actor-critics; rl/dqn.cc: DQN), so
// that they collect, relabel and normalise the same way: the running episodes of a batch of
// envs (staged until they end), the episode replay with 'future' relabelling
// (rl/replay_buffer.h), the observation normaliser (rl/normalizer.h), the range of the rewards
// seen (for target clipping) and the cadence of update rounds. No libtorch here; nets.h writes
// it into an agent's state (write_her_memory / read_her_memory).
//
// A learner's step, in order: bind(envs); observe(envs, normalised) stages every env's
// observation and normalises it for acting; record_actions(actions) stages the actions as the
// replay stores them (the actor's [-1, 1] values; DQN: the action's index); the learner steps
// the envs; after_step(envs, rng) notes the rewards and moves every episode that ended
// (terminated or truncated) into the replay whole, the normaliser then updated with max_steps
// transitions drawn from it with 'future' relabelling (as baselines does); it returns true when
// an update round is due (every update_every batch steps, once an episode is stored).
// Episodes still running at end_segment() are dropped. Allocation: bind() sizes everything the
// first time it sees an episode limit; the steps and sample() allocate nothing after that.
#pragma once

#include <algorithm>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "base/random.h"
#include "env/goal_env.h"
#include "rl/config.h"
#include "rl/her_config.h"
#include "rl/normalizer.h"
#include "rl/replay_buffer.h"

namespace lfgen::env {
class VecEnv;
}

namespace lfgen::rl {

// A HER learner's counters, kept in its state next to the memory.
struct HerCounters {
  long long budget = 0;          // the task's, from begin_task
  long long task_steps = 0;      // env steps on the task
  long long gradient_steps = 0;  // since the agent was made (the target networks' cadence)
};

class HerMemory {
 public:
  // Observations of obs_dim floats, stored actions of act_dim floats, num_envs envs a batch.
  HerMemory(const HerConfig& config, int obs_dim, int act_dim, int num_envs);

  // Binds the batch's goal env (lfgen::Error naming the fix for an env that is not one) and
  // sizes the replay and the staging for its episodes.
  void bind(env::VecEnv& envs);
  // A new task: the replay (and the reward range) cleared unless keep_replay; end_segment().
  void begin_task();
  // Drops the running episodes; the update cadence restarts.
  void end_segment();

  // Stages the batch's current observations; writes them normalised into `normalized`
  // (num_envs x obs_dim).
  void observe(env::VecEnv& envs, std::span<float> normalized);
  // Stages the step's actions (num_envs x act_dim), as the replay keeps them.
  void record_actions(std::span<const float> actions);
  // After the batch stepped: rewards noted, ended episodes stored. True: an update round is due.
  bool after_step(env::VecEnv& envs, Rng& rng);

  // A training batch of rewards.size() relabelled transitions: observations and next
  // observations normalised (batch x obs_dim), actions (batch x act_dim), rewards (times
  // reward_scale); `terminals`
  // (batch, or empty for none) 1 where the (possibly relabelled) goal holds at the next
  // observation in an env whose episodes end there (GoalEnv::terminates_on_success), else 0.
  // The raw rows are kept in scratch sized on first use. Draws from `rng` only.
  void sample(Rng& rng, std::span<float> obs, std::span<float> actions, std::span<float> rewards,
              std::span<float> next_obs, std::span<float> terminals);

  // Whether sampled transitions can be terminal (the bound env's episodes end at the goal).
  bool terminal_successes() const;
  // TD targets are clipped (clip_target) to [min(r_min, 0), max(r_max, 0)] / (1 - gamma), r_min
  // and r_max the smallest and largest reward seen (real or relabelled, times reward_scale):
  // the discounted return's range.
  std::pair<double, double> target_range(double gamma) const;

  const Normalizer& normalizer() const { return normalizer_; }
  Normalizer& normalizer() { return normalizer_; }
  const EpisodeReplay& replay() const { return replay_; }
  EpisodeReplay& replay() { return replay_; }
  std::pair<double, double> reward_range() const { return {r_min_, r_max_}; }
  void set_reward_range(double lo, double hi) {
    r_min_ = lo;
    r_max_ = hi;
  }

 private:
  void note_reward(double r) {
    r_min_ = std::min(r_min_, r);
    r_max_ = std::max(r_max_, r);
  }
  // Env i's episode ended with observation `final_obs`.
  // `task`: the task of a mixed batch the episode played (GoalEnv::ended_episode_task).
  void commit(int i, const float* final_obs, int task, Rng& rng);

  const HerConfig& c_;
  int obs_dim_, act_dim_, n_;
  double future_p_;
  Normalizer normalizer_;
  EpisodeReplay replay_;
  // The batch's env (compute_reward) and episode limit, bound by bind().
  const env::GoalEnv* goal_env_ = nullptr;
  int max_steps_ = 0;
  // Per env: the running episode's observations (max_steps + 1) and actions, its length.
  std::vector<std::vector<float>> stage_obs_, stage_act_;
  std::vector<int> stage_len_;
  // Scratch: the normaliser's relabelled episode; a training batch's raw rows.
  std::vector<float> norm_obs_, norm_next_, norm_act_, norm_rew_;
  std::vector<float> raw_obs_, raw_next_;
  double r_min_ = std::numeric_limits<double>::infinity();
  double r_max_ = -std::numeric_limits<double>::infinity();
  int since_update_ = 0;
};

}  // namespace lfgen::rl
