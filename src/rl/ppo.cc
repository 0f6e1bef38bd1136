// PPO (Schulman et al. 2017) over a VecEnv: clipped surrogate, GAE(lambda), optional value
// clipping, entropy bonus, per-minibatch advantage normalisation, gradient-norm clipping,
// optional linear learning-rate decay, running return-std reward normalisation.
//
// Acting is batched over the envs with no autograd; the rollout lives in tensors allocated
// once. A truncated episode is bootstrapped: its last reward gets gamma * V(final observation).
#include <cmath>
#include <cstring>
#include <numeric>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "env/vec_env.h"
#include "rl/agent_base.h"
#include "rl/categorical.h"
#include "rl/nets.h"
#include "rl/ppo_config.h"

namespace lfgen::rl {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;

// Running mean and variance of a stream of batches (Chan et al.), as in SB3's VecNormalize.
struct RunningStat {
  double mean = 0.0, var = 1.0, count = 1e-4;
  void update(const float* x, int n) {
    double m = 0.0;
    for (int i = 0; i < n; ++i) m += x[i];
    m /= n;
    double v = 0.0;
    for (int i = 0; i < n; ++i) v += (x[i] - m) * (x[i] - m);
    v /= n;
    const double delta = m - mean;
    const double total = count + n;
    mean += delta * n / total;
    var = (var * count + v * n + delta * delta * count * n / total) / total;
    count = total;
  }
};

class PpoAgent final : public AgentBase<PpoAgent> {
 public:
  PpoAgent(AgentConfig config, const env::Space& obs_space, const env::Space& act_space,
           std::uint64_t seed)
      : AgentBase(std::move(config), obs_space, act_space, seed),
        c_(config_.section<PpoConfig>()),
        t_max_(c_.rollout_steps),
        obs_dim_(obs_space.flat_size()),
        act_dim_(act_space.flat_size()),
        gaussian_(!act_space.is_discrete()),
        head_dim_(gaussian_ ? act_dim_ : act_space.n()) {
    if (c_.minibatches < 1 || (n_ * t_max_) % c_.minibatches != 0) {
      throw Error(fmt::format("PPO: minibatches ({}) must divide num_envs * rollout_steps ({})",
                              c_.minibatches, n_ * t_max_));
    }
    if (gaussian_ && act_space.shape().size() != 1) {
      throw Error("PPO needs a one-dimensional Box action space, got " + act_space.describe());
    }
    net_ = ActorCritic(obs_dim_, head_dim_, gaussian_, c_, rng_);
    params_ = net_->parameters();
    obs_buf_ = torch::zeros({t_max_, n_, obs_dim_});
    act_buf_ = gaussian_ ? torch::zeros({t_max_, n_, act_dim_})
                         : torch::zeros({t_max_, n_}, torch::kInt64);
    logp_buf_ = torch::zeros({t_max_, n_});
    value_buf_ = torch::zeros({t_max_, n_});
    reward_buf_ = torch::zeros({t_max_, n_});
    done_buf_ = torch::zeros({t_max_, n_});
    adv_buf_ = torch::zeros({t_max_, n_});
    ret_buf_ = torch::zeros({t_max_, n_});
    final_obs_ = torch::zeros({n_, obs_dim_});
    env_actions_.assign(static_cast<std::size_t>(n_) * act_dim_, 0.0F);
    running_return_.assign(n_, 0.0F);
    truncated_rows_.reserve(n_);
    perm_.resize(static_cast<std::size_t>(t_max_) * n_);
    begin_task(0);
  }

  void begin_task(long long budget) override {
    budget_ = budget;
    task_steps_ = 0;
    opt_ = std::make_unique<torch::optim::Adam>(
        params_, torch::optim::AdamOptions(c_.learning_rate).eps(c_.adam_epsilon));
    end_segment();
  }

  void end_segment() override {
    t_ = 0;
    std::fill(running_return_.begin(), running_return_.end(), 0.0F);
  }

  bool step(env::VecEnv& envs) override {
    LFGEN_CHECK(envs.num_envs() == n_ && envs.obs_dim() == obs_dim_ &&
                envs.action_dim() == act_dim_);
    auto obs_t = obs_buf_[t_];
    std::memcpy(obs_t.data_ptr<float>(), envs.observations().data(), sizeof(float) * n_ * obs_dim_);
    float* logp = logp_buf_.data_ptr<float>() + static_cast<std::ptrdiff_t>(t_) * n_;
    float* value = value_buf_.data_ptr<float>() + static_cast<std::ptrdiff_t>(t_) * n_;
    {
      torch::NoGradGuard no_grad;
      auto [head, v] = net_->forward(obs_t);
      std::memcpy(value, v.contiguous().data_ptr<float>(), sizeof(float) * n_);
      sample(head, /*deterministic=*/false, env_actions_.data(), logp, t_);
    }
    envs.step(env_actions_);
    process_rewards(envs);
    ++t_;
    task_steps_ += n_;
    if (t_ < t_max_) return false;
    {
      torch::NoGradGuard no_grad;
      std::memcpy(final_obs_.data_ptr<float>(), envs.observations().data(),
                  sizeof(float) * n_ * obs_dim_);
      auto last = net_->value(final_obs_).contiguous();
      compute_gae(last.data_ptr<float>());
    }
    update();
    t_ = 0;
    return true;
  }

  void act(std::span<const float> obs, std::span<float> actions, bool deterministic) override {
    const auto rows = static_cast<int>(obs.size() / obs_dim_);
    LFGEN_CHECK(obs.size() == static_cast<std::size_t>(rows) * obs_dim_ &&
                actions.size() == static_cast<std::size_t>(rows) * act_dim_);
    torch::NoGradGuard no_grad;
    auto x = torch::from_blob(const_cast<float*>(obs.data()), {rows, obs_dim_}).clone();
    auto [head, v] = net_->forward(x);
    std::vector<float> logp(rows);
    sample(head, deterministic, actions.data(), logp.data(), -1);
  }

  std::string save_state() const override {
    torch::serialize::OutputArchive ar;
    write_identity(ar, identity());
    net_->save(ar);
    torch::serialize::OutputArchive opt_ar;
    opt_->save(opt_ar);
    ar.write("optimizer", opt_ar);
    write_rng_and_stats(ar, rng_, last_);
    ar.write("reward_stat", torch::tensor({reward_stat_.mean, reward_stat_.var, reward_stat_.count},
                                          torch::kFloat64));
    ar.write("counters", torch::tensor({static_cast<std::int64_t>(budget_),
                                        static_cast<std::int64_t>(task_steps_),
                                        static_cast<std::int64_t>(updates_)},
                                       torch::kInt64));
    return archive_bytes(ar);
  }

  void load_state(const std::string& bytes) override {
    read_agent_state(bytes, identity(), [&](torch::serialize::InputArchive& ar) {
      net_->load(ar);
      params_ = net_->parameters();
      opt_ = std::make_unique<torch::optim::Adam>(
          params_, torch::optim::AdamOptions(c_.learning_rate).eps(c_.adam_epsilon));
      torch::serialize::InputArchive opt_ar;
      ar.read("optimizer", opt_ar);
      opt_->load(opt_ar);
      read_rng_and_stats(ar, rng_, last_);
      auto t = read_tensor(ar, "reward_stat");
      reward_stat_.mean = t[0].item<double>();
      reward_stat_.var = t[1].item<double>();
      reward_stat_.count = t[2].item<double>();
      t = read_tensor(ar, "counters");
      budget_ = t[0].item<std::int64_t>();
      task_steps_ = t[1].item<std::int64_t>();
      updates_ = t[2].item<std::int64_t>();
    });
    end_segment();
  }

  std::vector<float> flat_parameters() const override { return flatten_parameters(*net_); }

 private:
  std::string identity() const { return agent_identity(config_, obs_space_, act_space_); }

  // Chooses actions from the head's output (logits or means) for every row. t >= 0: also
  // stores them in the rollout at step t.
  void sample(const torch::Tensor& head, bool deterministic, float* out, float* logp_out, int t) {
    const int rows = static_cast<int>(head.size(0));
    if (!gaussian_) {
      auto lp = torch::log_softmax(head, 1).contiguous();
      const float* p = lp.data_ptr<float>();
      std::int64_t* stored =
          t >= 0 ? act_buf_.data_ptr<std::int64_t>() + static_cast<std::ptrdiff_t>(t) * n_
                 : nullptr;
      for (int i = 0; i < rows; ++i) {
        const float* row = p + static_cast<std::ptrdiff_t>(i) * head_dim_;
        const int a = deterministic ? argmax_action(row, head_dim_)
                                    : sample_action(row, head_dim_, rng_.uniform());
        out[i] = static_cast<float>(a);
        logp_out[i] = row[a];
        if (stored != nullptr) stored[i] = a;
      }
      return;
    }
    auto mean = head.contiguous();
    const float* m = mean.data_ptr<float>();
    const float* ls = net_->log_std.data_ptr<float>();
    float* stored =
        t >= 0 ? act_buf_.data_ptr<float>() + static_cast<std::ptrdiff_t>(t) * n_ * act_dim_
               : nullptr;
    const auto& low = act_space_.low();
    const auto& high = act_space_.high();
    for (int i = 0; i < rows; ++i) {
      double lp = 0.0;
      for (int k = 0; k < act_dim_; ++k) {
        const std::ptrdiff_t j = static_cast<std::ptrdiff_t>(i) * act_dim_ + k;
        const double z = deterministic ? 0.0 : rng_.normal();
        const double a = m[j] + std::exp(static_cast<double>(ls[k])) * z;
        lp += -0.5 * z * z - ls[k] - 0.5 * kLog2Pi;
        if (stored != nullptr) stored[j] = static_cast<float>(a);
        out[j] = static_cast<float>(
            std::clamp(a, static_cast<double>(low[k]), static_cast<double>(high[k])));
      }
      logp_out[i] = static_cast<float>(lp);
    }
  }

  void process_rewards(const env::VecEnv& envs) {
    const auto rewards = envs.rewards();
    const auto term = envs.terminated();
    const auto trunc = envs.truncated();
    float* r = reward_buf_.data_ptr<float>() + static_cast<std::ptrdiff_t>(t_) * n_;
    float* done = done_buf_.data_ptr<float>() + static_cast<std::ptrdiff_t>(t_) * n_;
    for (int i = 0; i < n_; ++i) r[i] = static_cast<float>(rewards[i] * c_.reward_scale);
    if (c_.normalize_rewards) {
      for (int i = 0; i < n_; ++i) {
        running_return_[i] = static_cast<float>(running_return_[i] * c_.gamma + r[i]);
      }
      reward_stat_.update(running_return_.data(), n_);
      const double scale = 1.0 / std::sqrt(reward_stat_.var + 1e-8);
      for (int i = 0; i < n_; ++i) {
        double x = r[i] * scale;
        if (c_.reward_clip > 0) x = std::clamp(x, -c_.reward_clip, c_.reward_clip);
        r[i] = static_cast<float>(x);
      }
    }
    truncated_rows_.clear();
    for (int i = 0; i < n_; ++i) {
      done[i] = (term[i] || trunc[i]) ? 1.0F : 0.0F;
      if (term[i] || trunc[i]) running_return_[i] = 0.0F;
      if (trunc[i] && !term[i]) truncated_rows_.push_back(i);
    }
    if (truncated_rows_.empty()) return;
    // Bootstrap truncated episodes from the value of the observation that ended them.
    const auto k = static_cast<int>(truncated_rows_.size());
    const float* fin = envs.final_observations().data();
    float* dst = final_obs_.data_ptr<float>();
    for (int j = 0; j < k; ++j) {
      std::memcpy(dst + static_cast<std::ptrdiff_t>(j) * obs_dim_,
                  fin + static_cast<std::ptrdiff_t>(truncated_rows_[j]) * obs_dim_,
                  sizeof(float) * obs_dim_);
    }
    torch::NoGradGuard no_grad;
    auto v = net_->value(final_obs_.narrow(0, 0, k)).contiguous();
    const float* pv = v.data_ptr<float>();
    for (int j = 0; j < k; ++j) {
      r[truncated_rows_[j]] += static_cast<float>(c_.gamma * pv[j]);
    }
  }

  void compute_gae(const float* last_value) {
    const float* v = value_buf_.data_ptr<float>();
    const float* r = reward_buf_.data_ptr<float>();
    const float* d = done_buf_.data_ptr<float>();
    float* adv = adv_buf_.data_ptr<float>();
    float* ret = ret_buf_.data_ptr<float>();
    const auto gamma = static_cast<float>(c_.gamma);
    const auto gl = static_cast<float>(c_.gamma * c_.gae_lambda);
    for (int i = 0; i < n_; ++i) {
      float gae = 0.0F;
      for (int t = t_max_ - 1; t >= 0; --t) {
        const std::ptrdiff_t j = static_cast<std::ptrdiff_t>(t) * n_ + i;
        const float next = t == t_max_ - 1 ? last_value[i] : v[j + n_];
        const float live = 1.0F - d[j];
        const float delta = r[j] + gamma * next * live - v[j];
        gae = delta + gl * live * gae;
        adv[j] = gae;
        ret[j] = gae + v[j];
      }
    }
  }

  // The rollout's minibatch losses, before the gradient step: total (what is minimised), the
  // clipped surrogate, the value loss, the entropy, and the ratios (for the diagnostics).
  struct Losses {
    torch::Tensor total, policy, value, entropy, ratio, log_ratio;
  };
  // The rollout's buffers flattened to [batch, ...] rows, made once per update.
  struct Rollout {
    torch::Tensor obs, act, logp, value, adv, ret;
  };

  // One PPO update over the stored rollout: epochs x minibatches of Adam steps.
  void update() {
    const int batch = t_max_ * n_;
    const int mb = batch / c_.minibatches;
    const double lr = set_learning_rate(batch);
    const Rollout rollout{obs_buf_.view({batch, obs_dim_}),
                          gaussian_ ? act_buf_.view({batch, act_dim_}) : act_buf_.view({batch}),
                          logp_buf_.view({batch}),
                          value_buf_.view({batch}),
                          adv_buf_.view({batch}),
                          ret_buf_.view({batch})};
    std::iota(perm_.begin(), perm_.end(), 0);
    double s_pg = 0, s_v = 0, s_ent = 0, s_kl = 0, s_clip = 0, s_gn = 0;
    int count = 0;
    bool finite = true;
    for (int epoch = 0; epoch < c_.epochs; ++epoch) {
      for (int i = batch - 1; i > 0; --i) {
        std::swap(perm_[i], perm_[rng_.below(static_cast<std::uint64_t>(i) + 1)]);
      }
      for (int k = 0; k < c_.minibatches; ++k) {
        auto idx = torch::from_blob(perm_.data() + static_cast<std::ptrdiff_t>(k) * mb, {mb},
                                    torch::kInt64);
        const Losses l = minibatch_losses(rollout, idx, mb);
        const double gn = gradient_step(l.total);
        torch::NoGradGuard no_grad;
        finite = finite && std::isfinite(l.total.item<double>()) && std::isfinite(gn);
        s_pg += l.policy.item<double>();
        s_v += l.value.item<double>();
        s_ent += l.entropy.item<double>();
        s_kl += ((l.ratio - 1.0) - l.log_ratio).mean().item<double>();
        s_clip += ((l.ratio - 1.0).abs() > c_.clip_range).to(torch::kFloat32).mean().item<double>();
        s_gn += gn;
        ++count;
      }
    }
    ++updates_;
    last_ = UpdateStats{};
    last_.update = updates_;
    last_.policy_loss = s_pg / count;
    last_.value_loss = s_v / count;
    last_.entropy = s_ent / count;
    last_.approx_kl = s_kl / count;
    last_.clip_fraction = s_clip / count;
    last_.grad_norm = s_gn / count;
    last_.learning_rate = lr;
    last_.finite = finite && parameters_finite(*net_);
  }

  // Adam's learning rate for this update (linearly decayed over the task's budget when asked).
  double set_learning_rate(int batch) {
    double lr = c_.learning_rate;
    if (c_.linear_lr_decay && budget_ > 0) {
      lr *= std::max(0.0, 1.0 - static_cast<double>(task_steps_ - batch) / budget_);
    }
    for (auto& group : opt_->param_groups()) {
      static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    }
    return lr;
  }

  // The losses on the rollout's rows `idx` (mb of them).
  Losses minibatch_losses(const Rollout& rollout, const torch::Tensor& idx, int mb) {
    auto o = rollout.obs.index_select(0, idx);
    auto a = rollout.act.index_select(0, idx);
    auto lp_old = rollout.logp.index_select(0, idx);
    auto v_old = rollout.value.index_select(0, idx);
    auto adv = rollout.adv.index_select(0, idx);
    auto ret = rollout.ret.index_select(0, idx);
    auto [head, v] = net_->forward(o);
    Losses l;
    torch::Tensor logp;
    if (!gaussian_) {
      auto lp_all = torch::log_softmax(head, 1);
      logp = lp_all.gather(1, a.unsqueeze(1)).squeeze(1);
      l.entropy = -(lp_all.exp() * lp_all).sum(1).mean();
    } else {
      const auto& ls = net_->log_std;
      auto z = (a - head) * torch::exp(-ls);
      logp = (-0.5 * z * z - ls - 0.5 * kLog2Pi).sum(1);
      l.entropy = (ls + 0.5 + 0.5 * kLog2Pi).sum();
    }
    if (c_.normalize_advantages && mb > 1) adv = (adv - adv.mean()) / (adv.std() + 1e-8);
    l.log_ratio = logp - lp_old;
    l.ratio = l.log_ratio.exp();
    l.policy = -torch::min(l.ratio * adv,
                           torch::clamp(l.ratio, 1.0 - c_.clip_range, 1.0 + c_.clip_range) * adv)
                    .mean();
    if (c_.value_clip > 0) {
      auto v_clipped = v_old + torch::clamp(v - v_old, -c_.value_clip, c_.value_clip);
      l.value = torch::max((v - ret).pow(2), (v_clipped - ret).pow(2)).mean();
    } else {
      l.value = (v - ret).pow(2).mean();
    }
    l.total = l.policy + c_.value_coef * l.value - c_.entropy_coef * l.entropy;
    return l;
  }

  // Backpropagates `loss`, clips the gradient (max_grad_norm > 0) and steps Adam; returns the
  // gradient's norm before clipping.
  double gradient_step(const torch::Tensor& loss) {
    opt_->zero_grad();
    loss.backward();
    const double max_norm =
        c_.max_grad_norm > 0 ? c_.max_grad_norm : std::numeric_limits<double>::infinity();
    const double gn = torch::nn::utils::clip_grad_norm_(params_, max_norm);
    opt_->step();
    return gn;
  }

  const PpoConfig& c_;
  int t_max_, obs_dim_, act_dim_;
  bool gaussian_;
  int head_dim_;
  ActorCritic net_{nullptr};
  std::vector<torch::Tensor> params_;
  std::unique_ptr<torch::optim::Adam> opt_;
  // The rollout ([rollout_steps, num_envs, ...]); actions as sampled (Box: before clipping).
  torch::Tensor obs_buf_, act_buf_, logp_buf_, value_buf_, reward_buf_, done_buf_, adv_buf_,
      ret_buf_;
  torch::Tensor final_obs_;  // [num_envs, obs_dim] scratch for bootstrapping
  std::vector<float> env_actions_;
  std::vector<float> running_return_;  // per env, for reward normalisation
  RunningStat reward_stat_;
  std::vector<int> truncated_rows_;
  std::vector<std::int64_t> perm_;
  int t_ = 0;
  long long budget_ = 0, task_steps_ = 0;
};

}  // namespace

std::unique_ptr<Agent> make_ppo_agent(const AgentConfig& config,
                                      const env::Space& observation_space,
                                      const env::Space& action_space, std::uint64_t seed) {
  return std::make_unique<PpoAgent>(config, observation_space, action_space, seed);
}

}  // namespace lfgen::rl
