// HER's field table and registry entry, and the env checks of held starts.
#include "rl/her_config.h"

#include <string>

#include <fmt/format.h>

#include "env/env.h"
#include "env/goal_env.h"
#include "rl/config_fields.h"
#include "rl/her.h"

namespace lfgen::rl {

namespace fields {
namespace {

struct HerTable {
  template <class F>
  static void fields(HerConfig& c, F&& f) {
    f("variant", c.variant, NoLimit{});
    f("num_envs", c.num_envs, Positive{kMaxEnvs});
    f("buffer_size", c.buffer_size, Positive{kMaxReplay});
    f("batch_size", c.batch_size, Positive{kMaxBatch});
    f("update_every", c.update_every, Positive{kMaxGradientSteps});
    f("gradient_steps", c.gradient_steps, Positive{kMaxGradientSteps});
    f("target_update_every", c.target_update_every, Positive{kMaxGradientSteps});
    f("actor_lr", c.actor_lr, InRange{0, 1, true});
    f("critic_lr", c.critic_lr, InRange{0, 1, true});
    f("gamma", c.gamma, InRange{0, 1});
    f("tau", c.tau, InRange{0, 1, true});
    f("hidden", c.hidden, Widths{});
    f("replay_k", c.replay_k, NonNegative{1000});
    f("noise_eps", c.noise_eps, InRange{0, 100});
    f("random_eps", c.random_eps, InRange{0, 1});
    f("action_l2", c.action_l2, InRange{0, 1e6});
    f("obs_clip", c.obs_clip, InRange{0, 1e9, true});
    f("norm_clip", c.norm_clip, InRange{0, 1e9, true});
    f("norm_eps", c.norm_eps, InRange{0, 1e3, true});
    f("clip_target", c.clip_target, NoLimit{});
    f("keep_replay", c.keep_replay, NoLimit{});
    f("policy_delay", c.policy_delay, Positive{kMaxGradientSteps});
    f("target_noise", c.target_noise, InRange{0, 100});
    f("target_noise_clip", c.target_noise_clip, InRange{0, 100});
    f("init_alpha", c.init_alpha, InRange{0, 1e3, true});
    f("alpha_lr", c.alpha_lr, InRange{0, 1});
    f("target_entropy", c.target_entropy, InRange{-100, 100});
    f("reward_scale", c.reward_scale, InRange{0, 1e6, true});
    f("held_start", c.held_start, InRange{0, 1});
  }

  static void check(const HerConfig& h, const std::string& name, const std::string& /*section*/) {
    if (h.gamma >= 1) {
      throw Error(name +
                  ": her.gamma must be below 1 (the targets are clipped to r / (1 - gamma))");
    }
  }

  // Keys added after her runs existed appear only when set: those runs' config.json stays as it
  // was.
  static void to_json_filter(const HerConfig& c, Json& j) {
    if (c.reward_scale == HerConfig{}.reward_scale) j.erase("reward_scale");
    if (c.held_start == HerConfig{}.held_start) j.erase("held_start");
  }
};

// make_agent_for's probe: a goal env, with held starts where they are asked for.
void check_her_env(const AgentConfig& config, const env::Env& env, const std::string& env_name) {
  require_goal_env(env);
  require_held_start(config, env, env_name);
}

// A training env gets the agent's exploration aid; evaluation envs see the task as defined.
void prepare_her_training_env(const AgentConfig& config, env::Env& env,
                              const std::string& env_name) {
  require_held_start(config, env, env_name);
  env.set_held_start(config.section<HerConfig>().held_start);
}

}  // namespace
}  // namespace fields

void require_goal_env(const env::Env& env) {
  if (env::as_goal_env(env) == nullptr) {
    throw Error(
        "her needs a goal-conditioned env (env/goal_env.h: achieved and desired goals in the "
        "observation, compute_reward); this env is not one: use ppo or reinforce");
  }
}

void require_held_start(const AgentConfig& config, const env::Env& env,
                        const std::string& env_name) {
  const double held = config.section<HerConfig>().held_start;
  if (config.algo != HerConfig::kAlgorithm || held == 0.0 || env.has_held_start()) return;
  throw Error(fmt::format(
      "her.held_start {} asks training episodes to start with the object in the gripper, but {} "
      "has no held start: set her.held_start to 0 in the agent file for it",
      held, env_name.empty() ? "the env it trains in" : "env '" + env_name + "'"));
}

Algorithm her_algorithm() {
  Algorithm a = fields::entry<HerConfig, fields::HerTable>(
      "hindsight experience replay: DDPG/TD3/SAC for Box actions, DQN for Discrete ones; goal "
      "envs");
  a.discrete_actions = true;
  a.box_actions = true;
  a.goal_env = true;
  a.check_env = fields::check_her_env;
  a.prepare_training_env = fields::prepare_her_training_env;
  return a;
}

}  // namespace lfgen::rl
