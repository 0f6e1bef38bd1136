// The HER agent: DDPG / TD3 / SAC on an episode replay with 'future' relabelling (see her.h).
//
// Every random draw (exploration, replay sampling, TD3's smoothing noise, SAC's policy noise)
// comes from the agent's lfgen::Rng, in a fixed order; tensors that carry noise are filled from
// it, so libtorch's generator is never used.
#include "rl/her.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "env/goal_env.h"
#include "env/vec_env.h"
#include "rl/agent_base.h"
#include "rl/nets.h"
#include "rl/normalizer.h"
#include "rl/replay_buffer.h"

namespace lfgen::rl {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;
constexpr double kLogStdMin = -20.0, kLogStdMax = 2.0;

// The networks, as one module so that they save, load and fingerprint together. DDPG: actor,
// actor target, critic 1 and its target; TD3 adds critic 2 and its target; SAC has no actor
// target (its targets are the critics').
class HerNetsImpl : public torch::nn::Module {
 public:
  HerNetsImpl(int obs_dim, int act_dim, const HerConfig& c, Rng& rng) {
    const bool sac = c.variant == OffPolicyVariant::kSac;
    const bool twin = c.variant != OffPolicyVariant::kDdpg;
    actor = register_module(
        "actor", Mlp(obs_dim, c.hidden, sac ? 2 * act_dim : act_dim, Activation::kRelu, 0.01, rng));
    critic1 = register_module("critic1",
                              Mlp(obs_dim + act_dim, c.hidden, 1, Activation::kRelu, 1.0, rng));
    if (twin) {
      critic2 = register_module("critic2",
                                Mlp(obs_dim + act_dim, c.hidden, 1, Activation::kRelu, 1.0, rng));
    }
    // Targets start as copies (drawn from a throwaway stream, then overwritten).
    Rng scratch(0);
    if (!sac) {
      actor_target = register_module(
          "actor_target", Mlp(obs_dim, c.hidden, act_dim, Activation::kRelu, 0.01, scratch));
      copy_into(*actor_target, *actor);
    }
    critic1_target = register_module(
        "critic1_target", Mlp(obs_dim + act_dim, c.hidden, 1, Activation::kRelu, 1.0, scratch));
    copy_into(*critic1_target, *critic1);
    if (twin) {
      critic2_target = register_module(
          "critic2_target", Mlp(obs_dim + act_dim, c.hidden, 1, Activation::kRelu, 1.0, scratch));
      copy_into(*critic2_target, *critic2);
    }
    for (auto* m : {&actor_target, &critic1_target, &critic2_target}) {
      if (!m->is_empty()) {
        for (auto& p : (*m)->parameters()) p.set_requires_grad(false);
      }
    }
  }

  static void copy_into(torch::nn::Module& dst, const torch::nn::Module& src) {
    torch::NoGradGuard no_grad;
    auto d = dst.parameters();
    auto s = src.parameters();
    LFGEN_CHECK(d.size() == s.size());
    for (std::size_t i = 0; i < d.size(); ++i) d[i].copy_(s[i]);
  }

  // target <- (1 - tau) target + tau online
  static void polyak(torch::nn::Module& target, const torch::nn::Module& online, double tau) {
    torch::NoGradGuard no_grad;
    auto t = target.parameters();
    auto o = online.parameters();
    for (std::size_t i = 0; i < t.size(); ++i) t[i].mul_(1.0 - tau).add_(o[i], tau);
  }

  Mlp actor{nullptr}, actor_target{nullptr};
  Mlp critic1{nullptr}, critic2{nullptr}, critic1_target{nullptr}, critic2_target{nullptr};
};
TORCH_MODULE(HerNets);

class HerAgent final : public AgentBase<HerAgent> {
 public:
  HerAgent(AgentConfig config, const env::Space& obs_space, const env::Space& act_space,
           std::uint64_t seed)
      : AgentBase(std::move(config), obs_space, act_space, seed),
        c_(config_.her),
        obs_dim_(obs_space.flat_size()),
        act_dim_(act_space.flat_size()),
        sac_(c_.variant == OffPolicyVariant::kSac),
        twin_(c_.variant != OffPolicyVariant::kDdpg),
        future_p_(1.0 - 1.0 / (1.0 + c_.replay_k)),
        normalizer_(obs_dim_, c_.obs_clip, c_.norm_clip, c_.norm_eps),
        replay_(obs_dim_, act_dim_, c_.buffer_size) {
    if (act_space.is_discrete() || act_space.shape().size() != 1) {
      throw Error("her needs a one-dimensional Box action space, got " + act_space.describe() +
                  " (for Discrete actions use ppo or reinforce)");
    }
    for (int k = 0; k < act_dim_; ++k) {
      const float lo = act_space.low()[k], hi = act_space.high()[k];
      if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) {
        throw Error("her needs bounded actions, got " + act_space.describe());
      }
      act_mid_.push_back(0.5F * (lo + hi));
      act_half_.push_back(0.5F * (hi - lo));
    }
    nets_ = HerNets(obs_dim_, act_dim_, c_, rng_);
    log_alpha_ = torch::full({1}, std::log(c_.init_alpha)).set_requires_grad(true);
    const int b = c_.batch_size;
    raw_obs_.assign(static_cast<std::size_t>(b) * obs_dim_, 0.0F);
    raw_next_.assign(static_cast<std::size_t>(b) * obs_dim_, 0.0F);
    obs_t_ = torch::zeros({b, obs_dim_});
    next_t_ = torch::zeros({b, obs_dim_});
    act_t_ = torch::zeros({b, act_dim_});
    rew_t_ = torch::zeros({b, 1});
    noise_t_ = torch::zeros({b, act_dim_});
    noise2_t_ = torch::zeros({b, act_dim_});
    act_in_ = torch::zeros({n_, obs_dim_});
    actions_.assign(static_cast<std::size_t>(n_) * act_dim_, 0.0F);
    env_actions_.assign(actions_.size(), 0.0F);
    make_optimizers();
    begin_task(0);
  }

  void begin_task(long long budget) override {
    budget_ = budget;
    task_steps_ = 0;
    make_optimizers();
    if (!c_.keep_replay) {
      replay_.clear();
      r_min_ = std::numeric_limits<double>::infinity();
      r_max_ = -std::numeric_limits<double>::infinity();
    }
    end_segment();
  }

  void end_segment() override {
    std::fill(stage_len_.begin(), stage_len_.end(), 0);
    since_update_ = 0;
  }

  bool step(env::VecEnv& envs) override {
    LFGEN_CHECK(envs.num_envs() == n_ && envs.obs_dim() == obs_dim_ &&
                envs.action_dim() == act_dim_);
    prepare(envs);
    const auto obs = envs.observations();
    for (int i = 0; i < n_; ++i) {
      std::memcpy(stage_obs_[i].data() + static_cast<std::size_t>(stage_len_[i]) * obs_dim_,
                  obs.data() + static_cast<std::size_t>(i) * obs_dim_, sizeof(float) * obs_dim_);
    }
    normalizer_.normalize(obs, {act_in_.data_ptr<float>(), obs.size()});
    {
      torch::NoGradGuard no_grad;
      auto head = nets_->actor->forward(act_in_).contiguous();
      explore(head.data_ptr<float>(), n_, /*deterministic=*/false, actions_.data());
    }
    to_env(actions_.data(), env_actions_.data(), n_);
    for (int i = 0; i < n_; ++i) {
      std::memcpy(stage_act_[i].data() + static_cast<std::size_t>(stage_len_[i]) * act_dim_,
                  actions_.data() + static_cast<std::size_t>(i) * act_dim_,
                  sizeof(float) * act_dim_);
    }
    envs.step(env_actions_);
    const auto term = envs.terminated();
    const auto trunc = envs.truncated();
    const auto rewards = envs.rewards();
    for (int i = 0; i < n_; ++i) {
      note_reward(rewards[i]);
      ++stage_len_[i];
      if (term[i] || trunc[i]) {
        commit(i, envs.final_observations().data() + static_cast<std::size_t>(i) * obs_dim_);
      } else if (stage_len_[i] >= max_steps_) {
        throw Error(
            fmt::format("her: an episode ran past the env's max_episode_steps ({})", max_steps_));
      }
    }
    task_steps_ += n_;
    ++since_update_;
    if (since_update_ < c_.update_every || replay_.episodes() == 0) return false;
    since_update_ = 0;
    update_round();
    return true;
  }

  void act(std::span<const float> obs, std::span<float> actions, bool deterministic) override {
    const auto rows = static_cast<int>(obs.size() / obs_dim_);
    LFGEN_CHECK(obs.size() == static_cast<std::size_t>(rows) * obs_dim_ &&
                actions.size() == static_cast<std::size_t>(rows) * act_dim_);
    torch::NoGradGuard no_grad;
    auto x = torch::empty({rows, obs_dim_});
    normalizer_.normalize(obs, {x.data_ptr<float>(), obs.size()});
    auto head = nets_->actor->forward(x).contiguous();
    std::vector<float> a(actions.size());
    explore(head.data_ptr<float>(), rows, deterministic, a.data());
    to_env(a.data(), actions.data(), rows);
  }

  std::string save_state() const override {
    torch::serialize::OutputArchive ar;
    write_identity(ar, identity());
    nets_->save(ar);
    ar.write("log_alpha", log_alpha_.detach());
    auto save_opt = [&ar](const char* key, const torch::optim::Optimizer& opt) {
      torch::serialize::OutputArchive sub;
      opt.save(sub);
      ar.write(key, sub);
    };
    save_opt("actor_optimizer", *actor_opt_);
    save_opt("critic_optimizer", *critic_opt_);
    save_opt("alpha_optimizer", *alpha_opt_);
    write_rng_and_stats(ar, rng_, last_);
    const auto norm = normalizer_.to_doubles();
    ar.write("normalizer",
             torch::from_blob(const_cast<double*>(norm.data()),
                              {static_cast<std::int64_t>(norm.size())}, torch::kFloat64)
                 .clone());
    ar.write("reward_range", torch::tensor({r_min_, r_max_}, torch::kFloat64));
    ar.write("counters",
             torch::tensor(
                 {static_cast<std::int64_t>(budget_), static_cast<std::int64_t>(task_steps_),
                  static_cast<std::int64_t>(updates_), static_cast<std::int64_t>(gradient_steps_)},
                 torch::kInt64));
    std::string replay = replay_.to_bytes();
    ar.write("replay", torch::from_blob(replay.data(), {static_cast<std::int64_t>(replay.size())},
                                        torch::kUInt8)
                           .clone());
    return archive_bytes(ar);
  }

  void load_state(const std::string& bytes) override {
    read_agent_state(bytes, identity(), [&](torch::serialize::InputArchive& ar) {
      nets_->load(ar);
      auto read = [&ar](const char* key) { return read_tensor(ar, key); };
      {
        torch::NoGradGuard no_grad;
        log_alpha_.copy_(read("log_alpha"));
      }
      make_optimizers();
      auto load_opt = [&ar](const char* key, torch::optim::Optimizer& opt) {
        torch::serialize::InputArchive sub;
        ar.read(key, sub);
        opt.load(sub);
      };
      load_opt("actor_optimizer", *actor_opt_);
      load_opt("critic_optimizer", *critic_opt_);
      load_opt("alpha_optimizer", *alpha_opt_);
      read_rng_and_stats(ar, rng_, last_);
      auto norm = read("normalizer").contiguous();
      normalizer_.from_doubles({norm.data_ptr<double>(), static_cast<std::size_t>(norm.numel())});
      auto rr = read("reward_range");
      r_min_ = rr[0].item<double>();
      r_max_ = rr[1].item<double>();
      auto t = read("counters");
      budget_ = t[0].item<std::int64_t>();
      task_steps_ = t[1].item<std::int64_t>();
      updates_ = t[2].item<std::int64_t>();
      gradient_steps_ = t[3].item<std::int64_t>();
      auto replay = read("replay").contiguous();
      replay_.from_bytes({reinterpret_cast<const char*>(replay.data_ptr<std::uint8_t>()),
                          static_cast<std::size_t>(replay.numel())});
    });
    end_segment();
  }

  std::vector<float> flat_parameters() const override { return flatten_parameters(*nets_); }

 private:
  std::string identity() const { return agent_identity("her", c_, obs_space_, act_space_); }

  void make_optimizers() {
    actor_opt_ = std::make_unique<torch::optim::Adam>(nets_->actor->parameters(),
                                                      torch::optim::AdamOptions(c_.actor_lr));
    auto critic_params = nets_->critic1->parameters();
    if (twin_) {
      for (auto& p : nets_->critic2->parameters()) critic_params.push_back(p);
    }
    critic_params_ = critic_params;
    critic_opt_ = std::make_unique<torch::optim::Adam>(critic_params,
                                                       torch::optim::AdamOptions(c_.critic_lr));
    alpha_opt_ = std::make_unique<torch::optim::Adam>(
        std::vector<torch::Tensor>{log_alpha_},
        torch::optim::AdamOptions(c_.alpha_lr > 0 ? c_.alpha_lr : 1e-3));
  }

  // Binds the batch's goal env and sizes the replay and the staging for its episodes.
  void prepare(env::VecEnv& envs) {
    goal_env_ = env::as_goal_env(envs.env(0));
    if (goal_env_ == nullptr) {
      throw Error(
          "her needs a goal-conditioned env (env/goal_env.h: achieved and desired goals in the "
          "observation, compute_reward); this env is not one: use ppo or reinforce");
    }
    replay_.set_goals(goal_env_->goal_layout());
    const int steps = envs.env(0).max_episode_steps();
    if (steps == max_steps_ && replay_.allocated()) return;
    max_steps_ = steps;
    if (replay_.max_steps() != steps) {
      replay_.allocate(steps);
    }
    stage_obs_.assign(n_, std::vector<float>(static_cast<std::size_t>(steps + 1) * obs_dim_));
    stage_act_.assign(n_, std::vector<float>(static_cast<std::size_t>(steps) * act_dim_));
    stage_len_.assign(n_, 0);
    norm_obs_.assign(static_cast<std::size_t>(steps) * obs_dim_, 0.0F);
    norm_next_.assign(norm_obs_.size(), 0.0F);
    norm_act_.assign(static_cast<std::size_t>(steps) * act_dim_, 0.0F);
    norm_rew_.assign(steps, 0.0F);
  }

  void note_reward(double r) {
    r_min_ = std::min(r_min_, r);
    r_max_ = std::max(r_max_, r);
  }

  // Env i's episode ended with observation `final_obs`: into the replay, and into the
  // normaliser's statistics (its transitions relabelled as training will see them).
  void commit(int i, const float* final_obs) {
    const int len = stage_len_[i];
    std::memcpy(stage_obs_[i].data() + static_cast<std::size_t>(len) * obs_dim_, final_obs,
                sizeof(float) * obs_dim_);
    const int slot = replay_.store(stage_obs_[i], stage_act_[i], len);
    stage_len_[i] = 0;
    const std::size_t m = static_cast<std::size_t>(max_steps_);
    replay_.sample(rng_, future_p_, *goal_env_,
                   {{norm_obs_.data(), m * obs_dim_},
                    {norm_act_.data(), m * act_dim_},
                    {norm_rew_.data(), m},
                    {norm_next_.data(), m * obs_dim_}},
                   slot);
    normalizer_.update(norm_obs_);
  }

  // Actor outputs (rows x head) -> actions in [-1, 1] (rows x act_dim).
  void explore(const float* head, int rows, bool deterministic, float* out) {
    for (int i = 0; i < rows; ++i) {
      float* a = out + static_cast<std::ptrdiff_t>(i) * act_dim_;
      if (sac_) {
        const float* h = head + static_cast<std::ptrdiff_t>(i) * 2 * act_dim_;
        for (int k = 0; k < act_dim_; ++k) {
          const double log_std =
              std::clamp(static_cast<double>(h[act_dim_ + k]), kLogStdMin, kLogStdMax);
          const double z = deterministic ? 0.0 : rng_.normal();
          a[k] = static_cast<float>(std::tanh(h[k] + std::exp(log_std) * z));
        }
        continue;
      }
      const float* h = head + static_cast<std::ptrdiff_t>(i) * act_dim_;
      if (deterministic) {
        for (int k = 0; k < act_dim_; ++k) a[k] = std::tanh(h[k]);
        continue;
      }
      if (rng_.uniform() < c_.random_eps) {
        for (int k = 0; k < act_dim_; ++k) a[k] = static_cast<float>(rng_.uniform(-1.0, 1.0));
      } else {
        for (int k = 0; k < act_dim_; ++k) {
          const double v = std::tanh(static_cast<double>(h[k])) + c_.noise_eps * rng_.normal();
          a[k] = static_cast<float>(std::clamp(v, -1.0, 1.0));
        }
      }
    }
  }

  void to_env(const float* a, float* out, int rows) const {
    for (int i = 0; i < rows * act_dim_; ++i) {
      const int k = i % act_dim_;
      out[i] = act_mid_[k] + act_half_[k] * a[i];
    }
  }

  void fill_normal(torch::Tensor& t) {
    float* p = t.data_ptr<float>();
    for (std::int64_t i = 0; i < t.numel(); ++i) p[i] = static_cast<float>(rng_.normal());
  }

  // SAC: a squashed Gaussian sample for `obs` with noise `eps`, and its log-probability.
  std::pair<torch::Tensor, torch::Tensor> sac_sample(const torch::Tensor& obs,
                                                     const torch::Tensor& eps) {
    auto head = nets_->actor->forward(obs);
    auto mean = head.narrow(1, 0, act_dim_);
    auto log_std = head.narrow(1, act_dim_, act_dim_).clamp(kLogStdMin, kLogStdMax);
    auto u = mean + log_std.exp() * eps;
    auto a = torch::tanh(u);
    auto logp = (-0.5 * eps * eps - log_std - 0.5 * kLog2Pi).sum(1, true) -
                torch::log(1.0 - a * a + 1e-6).sum(1, true);
    return {a, logp};
  }

  static torch::Tensor q(Mlp& critic, const torch::Tensor& obs, const torch::Tensor& act) {
    return critic->forward(torch::cat({obs, act}, 1));
  }

  void update_round() {
    double s_pi = 0, s_q = 0, s_ent = 0;
    int n_pi = 0, n_ent = 0;
    bool finite = true;
    for (int g = 0; g < c_.gradient_steps; ++g) {
      const auto [q_loss, pi_loss, entropy, actor_stepped] = gradient_step();
      s_q += q_loss;
      finite = finite && std::isfinite(q_loss);
      if (actor_stepped) {
        s_pi += pi_loss;
        ++n_pi;
        finite = finite && std::isfinite(pi_loss);
      }
      if (std::isfinite(entropy)) {
        s_ent += entropy;
        ++n_ent;
      }
      ++gradient_steps_;
      if (gradient_steps_ % c_.target_update_every == 0) update_targets();
    }
    ++updates_;
    last_ = UpdateStats{};
    last_.update = updates_;
    last_.value_loss = s_q / c_.gradient_steps;
    last_.policy_loss = n_pi > 0 ? s_pi / n_pi : std::nan("");
    last_.entropy = n_ent > 0 ? s_ent / n_ent : std::nan("");
    last_.approx_kl = std::nan("");
    last_.clip_fraction = std::nan("");
    last_.grad_norm = std::nan("");
    last_.learning_rate = c_.actor_lr;
    last_.finite = finite && parameters_finite(*nets_) && std::isfinite(log_alpha_.item<double>());
  }

  void update_targets() {
    auto& n = *nets_;
    if (!sac_) HerNetsImpl::polyak(*n.actor_target, *n.actor, c_.tau);
    HerNetsImpl::polyak(*n.critic1_target, *n.critic1, c_.tau);
    if (twin_) HerNetsImpl::polyak(*n.critic2_target, *n.critic2, c_.tau);
  }

  // Turns requires_grad off for the critics' weights while it lives.
  struct CriticsFrozen {
    explicit CriticsFrozen(std::vector<torch::Tensor>& p) : params(p) {
      for (auto& t : params) t.set_requires_grad(false);
    }
    ~CriticsFrozen() {
      for (auto& t : params) t.set_requires_grad(true);
    }
    std::vector<torch::Tensor>& params;
  };

  struct StepLosses {
    double q_loss, pi_loss, entropy;
    bool actor_stepped;
  };

  StepLosses gradient_step() {
    const auto b = static_cast<std::size_t>(c_.batch_size);
    replay_.sample(rng_, future_p_, *goal_env_,
                   {raw_obs_,
                    {act_t_.data_ptr<float>(), b * act_dim_},
                    {rew_t_.data_ptr<float>(), b},
                    raw_next_});
    const float* r = rew_t_.data_ptr<float>();
    for (std::size_t i = 0; i < b; ++i) note_reward(r[i]);
    normalizer_.normalize(raw_obs_, {obs_t_.data_ptr<float>(), raw_obs_.size()});
    normalizer_.normalize(raw_next_, {next_t_.data_ptr<float>(), raw_next_.size()});
    auto& n = *nets_;
    const double alpha = sac_ ? std::exp(log_alpha_.item<double>()) : 0.0;
    if (sac_) {
      fill_normal(noise_t_);
      fill_normal(noise2_t_);
    } else if (twin_) {
      fill_normal(noise_t_);
    }
    torch::Tensor y;
    {
      torch::NoGradGuard no_grad;
      torch::Tensor target_q;
      if (sac_) {
        auto [a2, logp2] = sac_sample(next_t_, noise_t_);
        target_q = torch::min(q(n.critic1_target, next_t_, a2), q(n.critic2_target, next_t_, a2)) -
                   alpha * logp2;
      } else {
        auto a2 = torch::tanh(n.actor_target->forward(next_t_));
        if (twin_) {
          a2 =
              (a2 + (noise_t_ * c_.target_noise).clamp(-c_.target_noise_clip, c_.target_noise_clip))
                  .clamp(-1.0, 1.0);
          target_q = torch::min(q(n.critic1_target, next_t_, a2), q(n.critic2_target, next_t_, a2));
        } else {
          target_q = q(n.critic1_target, next_t_, a2);
        }
      }
      y = rew_t_ + c_.gamma * target_q;
      if (c_.clip_target) {
        y = y.clamp(std::min(0.0, r_min_) / (1.0 - c_.gamma),
                    std::max(0.0, r_max_) / (1.0 - c_.gamma));
      }
    }
    auto q_loss = (q(n.critic1, obs_t_, act_t_) - y).pow(2).mean();
    if (twin_) q_loss = q_loss + (q(n.critic2, obs_t_, act_t_) - y).pow(2).mean();
    critic_opt_->zero_grad();
    q_loss.backward();
    critic_opt_->step();
    StepLosses out{q_loss.item<double>(), std::nan(""), std::nan(""), false};

    const bool actor_step =
        c_.variant != OffPolicyVariant::kTd3 || (gradient_steps_ + 1) % c_.policy_delay == 0;
    if (!actor_step) return out;
    // The actor's loss backpropagates through the critics to the action only: their weights'
    // gradients would be thrown away (the next critic step zeroes them), so none are computed.
    CriticsFrozen frozen(critic_params_);
    torch::Tensor pi_loss;
    if (sac_) {
      auto [a, logp] = sac_sample(obs_t_, noise2_t_);
      auto qa = torch::min(q(n.critic1, obs_t_, a), q(n.critic2, obs_t_, a));
      pi_loss = (alpha * logp - qa).mean();
      actor_opt_->zero_grad();
      pi_loss.backward();
      actor_opt_->step();
      out.entropy = -logp.mean().item<double>();
      if (c_.alpha_lr > 0) {
        auto alpha_loss = -(log_alpha_ * (logp.detach() + c_.target_entropy * act_dim_)).mean();
        alpha_opt_->zero_grad();
        alpha_loss.backward();
        alpha_opt_->step();
      }
    } else {
      auto a = torch::tanh(n.actor->forward(obs_t_));
      pi_loss = -q(n.critic1, obs_t_, a).mean() + c_.action_l2 * a.pow(2).mean();
      actor_opt_->zero_grad();
      pi_loss.backward();
      actor_opt_->step();
    }
    out.pi_loss = pi_loss.item<double>();
    out.actor_stepped = true;
    return out;
  }

  const HerConfig& c_;
  int obs_dim_, act_dim_;
  bool sac_, twin_;
  double future_p_;
  Normalizer normalizer_;
  EpisodeReplay replay_;
  std::vector<float> act_mid_, act_half_;
  HerNets nets_{nullptr};
  torch::Tensor log_alpha_;
  std::unique_ptr<torch::optim::Adam> actor_opt_, critic_opt_, alpha_opt_;
  std::vector<torch::Tensor> critic_params_;  // both critics' (not the targets')

  // The batch's env (compute_reward) and episode limit, bound by prepare().
  const env::GoalEnv* goal_env_ = nullptr;
  int max_steps_ = 0;
  // Per env: the running episode's observations (max_steps + 1) and actions, its length.
  std::vector<std::vector<float>> stage_obs_, stage_act_;
  std::vector<int> stage_len_;
  // Scratch, sized once: the normaliser's relabelled episode, a training batch (raw and
  // normalised), noise, the acting batch.
  std::vector<float> norm_obs_, norm_next_, norm_act_, norm_rew_;
  std::vector<float> raw_obs_, raw_next_;
  torch::Tensor obs_t_, next_t_, act_t_, rew_t_, noise_t_, noise2_t_, act_in_;
  std::vector<float> actions_, env_actions_;

  double r_min_ = std::numeric_limits<double>::infinity();
  double r_max_ = -std::numeric_limits<double>::infinity();
  long long budget_ = 0, task_steps_ = 0, gradient_steps_ = 0;
  int since_update_ = 0;
};

}  // namespace

std::unique_ptr<Agent> make_her_agent(const AgentConfig& config,
                                      const env::Space& observation_space,
                                      const env::Space& action_space, std::uint64_t seed) {
  return std::make_unique<HerAgent>(config, observation_space, action_space, seed);
}

}  // namespace lfgen::rl
