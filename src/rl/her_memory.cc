// The HER learners' shared collection, replay and normaliser (see her_memory.h).
#include "rl/her_memory.h"

#include <cstring>

#include <fmt/format.h>

#include "base/error.h"
#include "env/vec_env.h"
#include "rl/her.h"

namespace lfgen::rl {

HerMemory::HerMemory(const HerConfig& config, int obs_dim, int act_dim, int num_envs)
    : c_(config),
      obs_dim_(obs_dim),
      act_dim_(act_dim),
      n_(num_envs),
      future_p_(1.0 - 1.0 / (1.0 + config.replay_k)),
      normalizer_(obs_dim, config.obs_clip, config.norm_clip, config.norm_eps),
      replay_(obs_dim, act_dim, config.buffer_size) {
  const auto b = static_cast<std::size_t>(config.batch_size);
  raw_obs_.assign(b * obs_dim_, 0.0F);
  raw_next_.assign(b * obs_dim_, 0.0F);
}

void HerMemory::bind(env::VecEnv& envs) {
  require_goal_env(envs.env(0));
  goal_env_ = env::as_goal_env(envs.env(0));
  replay_.set_goals(goal_env_->goal_layout());
  const int steps = envs.env(0).max_episode_steps();
  if (steps == max_steps_ && replay_.allocated()) return;
  max_steps_ = steps;
  if (replay_.max_steps() != steps) replay_.allocate(steps);
  stage_obs_.assign(n_, std::vector<float>(static_cast<std::size_t>(steps + 1) * obs_dim_));
  stage_act_.assign(n_, std::vector<float>(static_cast<std::size_t>(steps) * act_dim_));
  stage_len_.assign(n_, 0);
  norm_obs_.assign(static_cast<std::size_t>(steps) * obs_dim_, 0.0F);
  norm_next_.assign(norm_obs_.size(), 0.0F);
  norm_act_.assign(static_cast<std::size_t>(steps) * act_dim_, 0.0F);
  norm_rew_.assign(steps, 0.0F);
}

void HerMemory::begin_task() {
  if (!c_.keep_replay) {
    replay_.clear();
    r_min_ = std::numeric_limits<double>::infinity();
    r_max_ = -std::numeric_limits<double>::infinity();
  }
  end_segment();
}

void HerMemory::end_segment() {
  std::fill(stage_len_.begin(), stage_len_.end(), 0);
  since_update_ = 0;
}

void HerMemory::observe(env::VecEnv& envs, std::span<float> normalized) {
  LFGEN_CHECK(envs.num_envs() == n_ && envs.obs_dim() == obs_dim_);
  const auto obs = envs.observations();
  for (int i = 0; i < n_; ++i) {
    std::memcpy(stage_obs_[i].data() + static_cast<std::size_t>(stage_len_[i]) * obs_dim_,
                obs.data() + static_cast<std::size_t>(i) * obs_dim_, sizeof(float) * obs_dim_);
  }
  normalizer_.normalize(obs, normalized);
}

void HerMemory::record_actions(std::span<const float> actions) {
  LFGEN_CHECK(actions.size() == static_cast<std::size_t>(n_) * act_dim_);
  for (int i = 0; i < n_; ++i) {
    std::memcpy(stage_act_[i].data() + static_cast<std::size_t>(stage_len_[i]) * act_dim_,
                actions.data() + static_cast<std::size_t>(i) * act_dim_, sizeof(float) * act_dim_);
  }
}

bool HerMemory::after_step(env::VecEnv& envs, Rng& rng) {
  const auto term = envs.terminated();
  const auto trunc = envs.truncated();
  const auto rewards = envs.rewards();
  for (int i = 0; i < n_; ++i) {
    note_reward(c_.reward_scale == 1.0 ? rewards[i] : c_.reward_scale * rewards[i]);
    ++stage_len_[i];
    if (term[i] || trunc[i]) {
      commit(i, envs.final_observations().data() + static_cast<std::size_t>(i) * obs_dim_,
             env::as_goal_env(envs.env(i))->ended_episode_task(), rng);
    } else if (stage_len_[i] >= max_steps_) {
      throw Error(
          fmt::format("her: an episode ran past the env's max_episode_steps ({})", max_steps_));
    }
  }
  ++since_update_;
  if (since_update_ < c_.update_every || replay_.episodes() == 0) return false;
  since_update_ = 0;
  return true;
}

void HerMemory::commit(int i, const float* final_obs, int task, Rng& rng) {
  const int len = stage_len_[i];
  std::memcpy(stage_obs_[i].data() + static_cast<std::size_t>(len) * obs_dim_, final_obs,
              sizeof(float) * obs_dim_);
  const int slot = replay_.store(stage_obs_[i], stage_act_[i], len, task);
  stage_len_[i] = 0;
  const std::size_t m = static_cast<std::size_t>(max_steps_);
  replay_.sample(rng, future_p_, *goal_env_,
                 {{norm_obs_.data(), m * obs_dim_},
                  {norm_act_.data(), m * act_dim_},
                  {norm_rew_.data(), m},
                  {norm_next_.data(), m * obs_dim_}},
                 slot);
  normalizer_.update(norm_obs_);
}

void HerMemory::sample(Rng& rng, std::span<float> obs, std::span<float> actions,
                       std::span<float> rewards, std::span<float> next_obs,
                       std::span<float> terminals) {
  const std::size_t b = rewards.size();
  LFGEN_CHECK(goal_env_ != nullptr && b == static_cast<std::size_t>(c_.batch_size));
  replay_.sample(rng, future_p_, *goal_env_, {raw_obs_, actions, rewards, raw_next_, terminals});
  if (c_.reward_scale != 1.0) {
    const auto scale = static_cast<float>(c_.reward_scale);
    for (std::size_t i = 0; i < b; ++i) rewards[i] *= scale;
  }
  for (std::size_t i = 0; i < b; ++i) note_reward(rewards[i]);
  normalizer_.normalize(raw_obs_, obs);
  normalizer_.normalize(raw_next_, next_obs);
}

bool HerMemory::terminal_successes() const {
  return goal_env_ != nullptr && goal_env_->terminates_on_success();
}

std::pair<double, double> HerMemory::target_range(double gamma) const {
  return {std::min(0.0, r_min_) / (1.0 - gamma), std::max(0.0, r_max_) / (1.0 - gamma)};
}

}  // namespace lfgen::rl
