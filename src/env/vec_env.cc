#include "env/vec_env.h"

#include <algorithm>
#include <string>
#include <utility>

#include "base/error.h"
#include "base/random.h"

namespace lfgen::env {

VecEnv::VecEnv(std::vector<std::unique_ptr<Env>> envs, std::uint64_t seed, bool record_episodes)
    : envs_(std::move(envs)), seed_(seed) {
  if (envs_.empty()) throw Error("a VecEnv needs at least one env");
  for (std::size_t i = 0; i < envs_.size(); ++i) {
    LFGEN_CHECK(envs_[i] != nullptr);
    if (!(envs_[i]->observation_space() == envs_[0]->observation_space()) ||
        !(envs_[i]->action_space() == envs_[0]->action_space())) {
      throw Error("VecEnv: env " + std::to_string(i) + " has spaces " +
                  envs_[i]->observation_space().describe() + " / " +
                  envs_[i]->action_space().describe() + ", env 0 has " +
                  envs_[0]->observation_space().describe() + " / " +
                  envs_[0]->action_space().describe() + "; all envs of a batch must agree");
    }
  }
  const std::size_t n = envs_.size();
  obs_dim_ = envs_[0]->observation_space().flat_size();
  act_dim_ = envs_[0]->action_space().flat_size();
  obs_.assign(n * obs_dim_, 0.0F);
  final_obs_.assign(n * obs_dim_, 0.0F);
  rewards_.assign(n, 0.0F);
  terminated_.assign(n, 0);
  truncated_.assign(n, 0);
  successes_.assign(n, 0);
  episode_index_.assign(n, 0);
  ep_return_.assign(n, 0.0);
  ep_length_.assign(n, 0);
  finished_.reserve(n);  // at most one episode per env ends in a step: no reallocation
  if (record_episodes) records_.assign(n, EpisodeRecord(act_dim_));
  for (int i = 0; i < num_envs(); ++i) reset_env(i);
}

std::uint64_t VecEnv::episode_seed(int i) const {
  return derive_seed(derive_seed(seed_, i), episode_index_[i]);
}

std::span<float> VecEnv::obs_row(int i) {
  return std::span<float>(obs_).subspan(std::size_t(i) * obs_dim_, obs_dim_);
}

void VecEnv::reset_env(int i) {
  const std::uint64_t s = episode_seed(i);
  envs_[i]->reset(s, obs_row(i));
  ep_return_[i] = 0.0;
  ep_length_[i] = 0;
  if (!records_.empty()) records_[i].start(s);
}

const EpisodeRecord& VecEnv::episode_record(int i) const {
  if (records_.empty()) {
    throw Error("VecEnv::episode_record: the batch was built without record_episodes");
  }
  return records_.at(std::size_t(i));
}

void VecEnv::clear_step_results() {
  finished_.clear();
  std::fill(rewards_.begin(), rewards_.end(), 0.0F);
  std::fill(terminated_.begin(), terminated_.end(), 0);
  std::fill(truncated_.begin(), truncated_.end(), 0);
  std::fill(successes_.begin(), successes_.end(), 0);
}

void VecEnv::reset(std::uint64_t seed) {
  seed_ = seed;
  clear_step_results();
  std::fill(episode_index_.begin(), episode_index_.end(), 0);
  for (int i = 0; i < num_envs(); ++i) reset_env(i);
}

void VecEnv::start_next_episodes() {
  clear_step_results();
  for (int i = 0; i < num_envs(); ++i) {
    ++episode_index_[i];
    reset_env(i);
  }
}

void VecEnv::step(std::span<const float> actions) {
  if (actions.size() != std::size_t(num_envs()) * act_dim_) {
    throw Error("VecEnv::step: expected " + std::to_string(num_envs() * act_dim_) +
                " action floats (" + std::to_string(num_envs()) + " envs x " +
                std::to_string(act_dim_) + "), got " + std::to_string(actions.size()));
  }
  finished_.clear();
  for (int i = 0; i < num_envs(); ++i) {
    const std::size_t row = std::size_t(i) * obs_dim_;
    const std::span<float> obs = obs_row(i);
    const std::span<const float> action = actions.subspan(std::size_t(i) * act_dim_, act_dim_);
    const StepResult r = envs_[i]->step(action, obs);
    rewards_[i] = r.reward;
    terminated_[i] = r.terminated;
    truncated_[i] = r.truncated;
    successes_[i] = r.success;
    ep_return_[i] += r.reward;
    ++ep_length_[i];
    if (r.done()) {
      std::copy(obs.begin(), obs.end(), final_obs_.begin() + row);
      finished_.push_back({i, ep_return_[i], ep_length_[i], r.success});
      ++episode_index_[i];
      reset_env(i);
    } else if (!records_.empty()) {
      records_[i].record(action);
    }
  }
  total_steps_ += num_envs();
}

void VecEnv::restore_env(int i, std::uint64_t episode, std::span<const float> actions) {
  if (i < 0 || i >= num_envs() || actions.size() % std::size_t(act_dim_) != 0) {
    throw Error("VecEnv::restore_env: env " + std::to_string(i) + " of " +
                std::to_string(num_envs()) + ", " + std::to_string(actions.size()) +
                " action floats (a multiple of " + std::to_string(act_dim_) + " expected)");
  }
  clear_step_results();
  episode_index_[i] = episode;
  const std::uint64_t s = episode_seed(i);
  const Replayed r = replay_episode(*envs_[i], s, actions, obs_row(i));
  ep_return_[i] = r.episode_return;
  ep_length_[i] = r.steps;
  if (r.last.done()) {
    throw Error("VecEnv::restore_env: env " + std::to_string(i) + "'s episode ended at step " +
                std::to_string(ep_length_[i]) + " of the " +
                std::to_string(actions.size() / act_dim_) + " replayed");
  }
  if (!records_.empty()) records_[i].assign(s, actions);
}

}  // namespace lfgen::env
