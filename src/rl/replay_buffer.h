// EpisodeReplay: the HER agent's replay of whole episodes, with hindsight relabelling
// (Andrychowicz et al. 2017, the 'future' strategy). No libtorch here.
//
// Storage, allocated once (allocate()) and never again: `capacity` episode slots of
// max_steps transitions each, a slot holding an episode's max_steps + 1 flat observations
// (o_0 .. o_T, the last one the observation that ended the episode) and its T actions; the
// oldest episode is overwritten when the replay is full. Rewards are not stored: they are
// recomputed from the goals in the observations by the env's compute_reward (env/goal_env.h),
// for real and relabelled transitions alike (a GoalEnv's step() returns exactly that).
//
// Sampling (sample()): an episode uniformly among those stored, then a step t uniformly among
// its T steps (baselines' sampler; every stored episode of a fixed-length env weighs the same,
// so this is uniform over transitions there). With probability future_p (= 1 - 1/(1 + k) for
// HER's k) the transition's desired goal, in both o_t and o_{t+1}, is replaced by the achieved
// goal of o_{t'} with t' uniform in {t + 1, ..., T}: a goal the same episode achieved later
// (t' = t + 1 is the goal the transition itself reached). The reward is compute_reward(achieved
// goal of o_{t+1}, the (possibly relabelled) desired goal), and the transition is terminal when
// the env's episodes end at the goal and is_success() of the same goals holds.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/random.h"
#include "env/goal_env.h"

namespace lfgen::rl {

// Where a sampled transition came from (for tests).
struct SampleIndex {
  int episode = 0;       // slot
  int step = 0;          // t
  int future_step = -1;  // t' whose achieved goal became the desired goal; -1: not relabelled
};

// A batch of transitions, as rows: obs and next_obs [batch x obs_dim], actions [batch x
// act_dim], rewards [batch]; terminals [batch] or empty (not written): 1 where the transition
// ends its episode under its (possibly relabelled) goal, i.e. the env's episodes end at the goal
// (GoalEnv::terminates_on_success) and is_success holds at next_obs, else 0. The caller owns
// the storage (sized once).
struct TransitionBatch {
  std::span<float> obs, actions, rewards, next_obs;
  std::span<float> terminals = {};
};

class EpisodeReplay {
 public:
  EpisodeReplay() = default;
  // Room for at least one episode and about `capacity_transitions` transitions.
  EpisodeReplay(int obs_dim, int act_dim, long long capacity_transitions);

  // Where the goals sit in the observations (needed before sample()).
  void set_goals(env::GoalLayout goals);

  // Sizes the slots for episodes of at most max_steps steps (allocating them once); a replay
  // sized for other episodes is emptied and sized again.
  void allocate(int max_steps);
  bool allocated() const { return max_steps_ > 0; }
  int max_steps() const { return max_steps_; }
  int capacity() const { return capacity_; }  // episodes
  int episodes() const { return size_; }
  long long transitions() const { return transitions_; }  // stored now
  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }
  void clear();

  // Stores an episode: `obs` holds length + 1 observations, `actions` length actions; 1 <=
  // length <= max_steps(). `task`: which task of a mixed batch played it (the HF teacher's,
  // GoalEnv::ended_episode_task); its transitions are rewarded by that task's GoalEnv
  // (GoalEnv::task_goal_env). Returns the slot it went to.
  int store(std::span<const float> obs, std::span<const float> actions, int length, int task = 0);

  // Fills `out` with batch = out.rewards.size() transitions, each rewarded by
  // rewards.task_goal_env(its episode's task). episode >= 0: from that slot only.
  // `info`, when given, receives batch indices. Draws from `rng` only. Needs a stored episode.
  void sample(Rng& rng, double future_p, const env::GoalEnv& rewards, const TransitionBatch& out,
              int episode = -1, std::vector<SampleIndex>* info = nullptr) const;

  // A slot's observation t (obs_dim floats) and action t, and its length.
  std::span<const float> observation(int episode, int t) const;
  std::span<const float> action(int episode, int t) const;
  int length(int episode) const { return length_[episode]; }
  int task(int episode) const { return task_[episode]; }

  // The stored episodes and the write position, as bytes (for checkpoints), and back into a
  // replay made with the same dims and capacity (else lfgen::Error).
  // episodes = false: the header alone (dims, capacity, no episode), which from_bytes reads as
  // an empty replay: what a finished run's checkpoint keeps (Agent::save_final_state). The
  // episodes' tasks follow the episodes only when one is not 0 (a replay of one task has the
  // bytes it always had).
  std::string to_bytes(bool episodes = true) const;
  void from_bytes(std::string_view bytes);

 private:
  std::size_t obs_stride() const { return static_cast<std::size_t>(max_steps_ + 1) * obs_dim_; }
  std::size_t act_stride() const { return static_cast<std::size_t>(max_steps_) * act_dim_; }

  int obs_dim_ = 0, act_dim_ = 0;
  env::GoalLayout goals_;
  long long capacity_transitions_ = 0;
  int max_steps_ = 0;
  int capacity_ = 0;  // slots
  int size_ = 0;      // slots in use
  int head_ = 0;      // the next slot to write
  long long transitions_ = 0;
  std::vector<float> obs_, actions_;
  std::vector<int> length_;
  std::vector<int> task_;  // per slot: the task of a mixed batch that played it
};

}  // namespace lfgen::rl
