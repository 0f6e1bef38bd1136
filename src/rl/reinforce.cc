// REINFORCE as the paper's reference implementation had it: a softmax policy with one small
// hidden layer, epsilon-greedy exploration, Monte-Carlo discounted returns standardised over a
// batch of complete episodes, RMSProp. Batched over a VecEnv: each env's episode is kept apart
// until it ends; every `batch_episodes` finished episodes make one gradient step. No value
// function, no bootstrapping (a truncated episode's return is what it got).
//
// Off-policy by construction, kept on purpose: the actions are drawn epsilon-greedily (a
// uniform action with probability epsilon), but the gradient is that of the softmax policy's
// log-probability of the action taken, with no importance weight for the mixture that chose it.
// That is the paper's reference agent as it was; this one is here to reproduce it, not to
// improve on it (PPO is the agent to use otherwise).
#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "env/vec_env.h"
#include "rl/agent_base.h"
#include "rl/categorical.h"
#include "rl/nets.h"
#include "rl/reinforce_config.h"

namespace lfgen::rl {
namespace {

class ReinforceAgent final : public AgentBase<ReinforceAgent> {
 public:
  ReinforceAgent(AgentConfig config, const env::Space& obs_space, const env::Space& act_space,
                 std::uint64_t seed)
      : AgentBase(std::move(config), obs_space, act_space, seed),
        c_(config_.section<ReinforceConfig>()),
        obs_dim_(obs_space.flat_size()) {
    if (!act_space.is_discrete()) {
      throw Error("REINFORCE (the paper's) takes Discrete actions only, got " +
                  act_space.describe() + "; use ppo for Box actions");
    }
    actions_ = act_space.n();
    net_ = Mlp(obs_dim_, c_.hidden, actions_, c_.activation, 0.01, rng_);
    params_ = net_->parameters();
    obs_t_ = torch::zeros({n_, obs_dim_});
    env_actions_.assign(n_, 0.0F);
    ep_obs_.resize(n_);
    ep_act_.resize(n_);
    ep_rew_.resize(n_);
    begin_task(0);
  }

  void begin_task(long long /*budget*/) override {
    opt_ = make_optimizer();
    end_segment();
  }

  void end_segment() override {
    for (int i = 0; i < n_; ++i) {
      ep_obs_[i].clear();
      ep_act_[i].clear();
      ep_rew_[i].clear();
    }
    batch_obs_.clear();
    batch_act_.clear();
    batch_ret_.clear();
    batch_episodes_ = 0;
  }

  bool step(env::VecEnv& envs) override {
    LFGEN_CHECK(envs.num_envs() == n_ && envs.obs_dim() == obs_dim_);
    const float* obs = envs.observations().data();
    std::memcpy(obs_t_.data_ptr<float>(), obs, sizeof(float) * n_ * obs_dim_);
    {
      torch::NoGradGuard no_grad;
      auto lp = torch::log_softmax(net_->forward(obs_t_), 1).contiguous();
      choose(lp.data_ptr<float>(), n_, false, env_actions_.data());
    }
    for (int i = 0; i < n_; ++i) {
      ep_obs_[i].insert(ep_obs_[i].end(), obs + static_cast<std::ptrdiff_t>(i) * obs_dim_,
                        obs + static_cast<std::ptrdiff_t>(i + 1) * obs_dim_);
      ep_act_[i].push_back(static_cast<std::int64_t>(env_actions_[i]));
    }
    envs.step(env_actions_);
    const auto rewards = envs.rewards();
    const auto term = envs.terminated();
    const auto trunc = envs.truncated();
    for (int i = 0; i < n_; ++i) {
      ep_rew_[i].push_back(rewards[i]);
      if (term[i] || trunc[i]) finish_episode(i);
    }
    if (batch_episodes_ < c_.batch_episodes) return false;
    update();
    return true;
  }

  void act(std::span<const float> obs, std::span<float> actions, bool deterministic) override {
    const auto rows = static_cast<int>(obs.size() / obs_dim_);
    LFGEN_CHECK(obs.size() == static_cast<std::size_t>(rows) * obs_dim_ &&
                actions.size() == static_cast<std::size_t>(rows));
    torch::NoGradGuard no_grad;
    auto x = torch::from_blob(const_cast<float*>(obs.data()), {rows, obs_dim_}).clone();
    auto lp = torch::log_softmax(net_->forward(x), 1).contiguous();
    choose(lp.data_ptr<float>(), rows, deterministic, actions.data());
  }

  std::string save_state() const override {
    torch::serialize::OutputArchive ar;
    write_identity(ar, identity());
    net_->save(ar);
    torch::serialize::OutputArchive opt_ar;
    opt_->save(opt_ar);
    ar.write("optimizer", opt_ar);
    write_rng_and_stats(ar, rng_, last_);
    ar.write("counters", torch::tensor({static_cast<std::int64_t>(updates_)}, torch::kInt64));
    return archive_bytes(ar);
  }

  void load_state(const std::string& bytes) override {
    read_agent_state(bytes, identity(), [&](torch::serialize::InputArchive& ar) {
      net_->load(ar);
      params_ = net_->parameters();
      opt_ = make_optimizer();
      torch::serialize::InputArchive opt_ar;
      ar.read("optimizer", opt_ar);
      opt_->load(opt_ar);
      read_rng_and_stats(ar, rng_, last_);
      updates_ = read_tensor(ar, "counters")[0].item<std::int64_t>();
    });
    end_segment();
  }

  std::vector<float> flat_parameters() const override { return flatten_parameters(*net_); }

 private:
  std::unique_ptr<torch::optim::RMSprop> make_optimizer() {
    return std::make_unique<torch::optim::RMSprop>(params_,
                                                   torch::optim::RMSpropOptions(c_.learning_rate)
                                                       .alpha(c_.rmsprop_alpha)
                                                       .eps(c_.rmsprop_epsilon));
  }

  std::string identity() const { return agent_identity(config_, obs_space_, act_space_); }

  // Epsilon-greedy over the softmax policy: with probability epsilon a uniform action, else a
  // sample from the policy (deterministic: the most likely action, no epsilon).
  void choose(const float* lp, int rows, bool deterministic, float* out) {
    for (int i = 0; i < rows; ++i) {
      const float* row = lp + static_cast<std::ptrdiff_t>(i) * actions_;
      int a = 0;
      if (deterministic) {
        a = argmax_action(row, actions_);
      } else if (rng_.uniform() < c_.epsilon) {
        a = static_cast<int>(rng_.below(actions_));
      } else {
        a = sample_action(row, actions_, rng_.uniform());
      }
      out[i] = static_cast<float>(a);
    }
  }

  void finish_episode(int i) {
    const auto len = ep_rew_[i].size();
    const auto start = batch_ret_.size();
    batch_ret_.resize(start + len);
    double g = 0.0;
    for (std::size_t t = len; t-- > 0;) {
      g = ep_rew_[i][t] + c_.gamma * g;
      batch_ret_[start + t] = static_cast<float>(g);
    }
    batch_obs_.insert(batch_obs_.end(), ep_obs_[i].begin(), ep_obs_[i].end());
    batch_act_.insert(batch_act_.end(), ep_act_[i].begin(), ep_act_[i].end());
    ep_obs_[i].clear();
    ep_act_[i].clear();
    ep_rew_[i].clear();
    ++batch_episodes_;
  }

  void update() {
    const auto steps = static_cast<std::int64_t>(batch_ret_.size());
    auto obs = torch::from_blob(batch_obs_.data(), {steps, obs_dim_});
    auto act = torch::from_blob(batch_act_.data(), {steps}, torch::kInt64);
    auto ret = torch::from_blob(batch_ret_.data(), {steps});
    if (c_.normalize_returns && steps > 1) ret = (ret - ret.mean()) / (ret.std() + 1e-8);
    auto lp_all = torch::log_softmax(net_->forward(obs), 1);
    auto logp = lp_all.gather(1, act.unsqueeze(1)).squeeze(1);
    auto loss = -(logp * ret).mean();
    opt_->zero_grad();
    loss.backward();
    const double gn =
        torch::nn::utils::clip_grad_norm_(params_, std::numeric_limits<double>::infinity());
    opt_->step();
    torch::NoGradGuard no_grad;
    ++updates_;
    last_ = UpdateStats{};
    last_.update = updates_;
    last_.policy_loss = loss.item<double>();
    last_.value_loss = std::nan("");
    last_.entropy = -(lp_all.exp() * lp_all).sum(1).mean().item<double>();
    last_.approx_kl = std::nan("");
    last_.clip_fraction = std::nan("");
    last_.grad_norm = gn;
    last_.learning_rate = c_.learning_rate;
    last_.finite =
        std::isfinite(last_.policy_loss) && std::isfinite(gn) && parameters_finite(*net_);
    batch_obs_.clear();
    batch_act_.clear();
    batch_ret_.clear();
    batch_episodes_ = 0;
  }

  const ReinforceConfig& c_;
  int obs_dim_, actions_ = 0;
  Mlp net_{nullptr};
  std::vector<torch::Tensor> params_;
  std::unique_ptr<torch::optim::RMSprop> opt_;
  torch::Tensor obs_t_;
  std::vector<float> env_actions_;
  std::vector<std::vector<float>> ep_obs_;  // per env: the running episode's observations
  std::vector<std::vector<std::int64_t>> ep_act_;
  std::vector<std::vector<float>> ep_rew_;
  std::vector<float> batch_obs_, batch_ret_;  // finished episodes since the last update
  std::vector<std::int64_t> batch_act_;
  int batch_episodes_ = 0;
};

}  // namespace

std::unique_ptr<Agent> make_reinforce_agent(const AgentConfig& config,
                                            const env::Space& observation_space,
                                            const env::Space& action_space, std::uint64_t seed) {
  return std::make_unique<ReinforceAgent>(config, observation_space, action_space, seed);
}

}  // namespace lfgen::rl
