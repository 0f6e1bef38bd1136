// The HER agent: DDPG / TD3 / SAC on an episode replay with 'future' relabelling (see her.h), and
// the variant resolution that hands Discrete actions to DQN (dqn.cc).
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
#include "rl/her_config.h"
#include "rl/her_memory.h"
#include "rl/nets.h"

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
      copy_parameters(*actor_target, *actor);
    }
    critic1_target = register_module(
        "critic1_target", Mlp(obs_dim + act_dim, c.hidden, 1, Activation::kRelu, 1.0, scratch));
    copy_parameters(*critic1_target, *critic1);
    if (twin) {
      critic2_target = register_module(
          "critic2_target", Mlp(obs_dim + act_dim, c.hidden, 1, Activation::kRelu, 1.0, scratch));
      copy_parameters(*critic2_target, *critic2);
    }
    for (auto* m : {&actor_target, &critic1_target, &critic2_target}) {
      if (!m->is_empty()) {
        for (auto& p : (*m)->parameters()) p.set_requires_grad(false);
      }
    }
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
        c_(config_.section<HerConfig>()),
        obs_dim_(obs_space.flat_size()),
        act_dim_(act_space.flat_size()),
        sac_(c_.variant == OffPolicyVariant::kSac),
        twin_(c_.variant != OffPolicyVariant::kDdpg),
        memory_(c_, obs_dim_, act_dim_, n_) {
    LFGEN_CHECK(c_.variant == OffPolicyVariant::kDdpg || c_.variant == OffPolicyVariant::kTd3 ||
                c_.variant == OffPolicyVariant::kSac);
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
    obs_t_ = torch::zeros({b, obs_dim_});
    next_t_ = torch::zeros({b, obs_dim_});
    act_t_ = torch::zeros({b, act_dim_});
    rew_t_ = torch::zeros({b, 1});
    done_t_ = torch::zeros({b, 1});
    noise_t_ = torch::zeros({b, act_dim_});
    noise2_t_ = torch::zeros({b, act_dim_});
    act_in_ = torch::zeros({n_, obs_dim_});
    actions_.assign(static_cast<std::size_t>(n_) * act_dim_, 0.0F);
    env_actions_.assign(actions_.size(), 0.0F);
    make_optimizers();
    begin_task(0);
  }

  void begin_task(long long budget) override {
    counts_.budget = budget;
    counts_.task_steps = 0;
    make_optimizers();
    memory_.begin_task();
  }

  void end_segment() override { memory_.end_segment(); }

  bool step(env::VecEnv& envs) override {
    LFGEN_CHECK(envs.num_envs() == n_ && envs.obs_dim() == obs_dim_ &&
                envs.action_dim() == act_dim_);
    memory_.bind(envs);
    memory_.observe(envs, {act_in_.data_ptr<float>(), static_cast<std::size_t>(n_) * obs_dim_});
    {
      torch::NoGradGuard no_grad;
      auto head = nets_->actor->forward(act_in_).contiguous();
      explore(head.data_ptr<float>(), n_, /*deterministic=*/false, actions_.data());
    }
    to_env(actions_.data(), env_actions_.data(), n_);
    memory_.record_actions(actions_);
    envs.step(env_actions_);
    counts_.task_steps += n_;
    if (!memory_.after_step(envs, rng_)) return false;
    update_round();
    return true;
  }

  void act(std::span<const float> obs, std::span<float> actions, bool deterministic) override {
    const auto rows = static_cast<int>(obs.size() / obs_dim_);
    LFGEN_CHECK(obs.size() == static_cast<std::size_t>(rows) * obs_dim_ &&
                actions.size() == static_cast<std::size_t>(rows) * act_dim_);
    torch::NoGradGuard no_grad;
    auto x = torch::empty({rows, obs_dim_});
    memory_.normalizer().normalize(obs, {x.data_ptr<float>(), obs.size()});
    auto head = nets_->actor->forward(x).contiguous();
    std::vector<float> a(actions.size());
    explore(head.data_ptr<float>(), rows, deterministic, a.data());
    to_env(a.data(), actions.data(), rows);
  }

  std::string save_state() const override { return state_bytes(/*with_replay=*/true); }
  std::string save_final_state() const override { return state_bytes(c_.keep_replay); }

  std::string state_bytes(bool with_replay) const {
    torch::serialize::OutputArchive ar;
    write_identity(ar, identity());
    nets_->save(ar);
    ar.write("log_alpha", log_alpha_.detach());
    write_optimizer(ar, "actor_optimizer", *actor_opt_);
    write_optimizer(ar, "critic_optimizer", *critic_opt_);
    write_optimizer(ar, "alpha_optimizer", *alpha_opt_);
    write_rng_and_stats(ar, rng_, last_);
    write_her_memory(ar, memory_, counts_, updates_, with_replay);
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
      read_optimizer(ar, "actor_optimizer", *actor_opt_);
      read_optimizer(ar, "critic_optimizer", *critic_opt_);
      read_optimizer(ar, "alpha_optimizer", *alpha_opt_);
      read_rng_and_stats(ar, rng_, last_);
      read_her_memory(ar, memory_, counts_, updates_);
    });
    end_segment();
  }

  std::vector<float> flat_parameters() const override { return flatten_parameters(*nets_); }

 private:
  std::string identity() const { return agent_identity(config_, obs_space_, act_space_); }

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
      ++counts_.gradient_steps;
      if (counts_.gradient_steps % c_.target_update_every == 0) update_targets();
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
    if (!sac_) polyak_update(*n.actor_target, *n.actor, c_.tau);
    polyak_update(*n.critic1_target, *n.critic1, c_.tau);
    if (twin_) polyak_update(*n.critic2_target, *n.critic2, c_.tau);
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
    const bool terminal = memory_.terminal_successes();
    memory_.sample(rng_, {obs_t_.data_ptr<float>(), b * obs_dim_},
                   {act_t_.data_ptr<float>(), b * act_dim_}, {rew_t_.data_ptr<float>(), b},
                   {next_t_.data_ptr<float>(), b * obs_dim_},
                   terminal ? std::span<float>(done_t_.data_ptr<float>(), b) : std::span<float>());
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
      // An env whose episodes end at the goal: no bootstrapping past a (relabelled) success.
      if (terminal) target_q = target_q * (1.0 - done_t_);
      y = rew_t_ + c_.gamma * target_q;
      if (c_.clip_target) {
        const auto [lo, hi] = memory_.target_range(c_.gamma);
        y = y.clamp(lo, hi);
      }
    }
    auto q_loss = (q(n.critic1, obs_t_, act_t_) - y).pow(2).mean();
    if (twin_) q_loss = q_loss + (q(n.critic2, obs_t_, act_t_) - y).pow(2).mean();
    critic_opt_->zero_grad();
    q_loss.backward();
    critic_opt_->step();
    StepLosses out{q_loss.item<double>(), std::nan(""), std::nan(""), false};

    const bool actor_step =
        c_.variant != OffPolicyVariant::kTd3 || (counts_.gradient_steps + 1) % c_.policy_delay == 0;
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
  HerMemory memory_;
  std::vector<float> act_mid_, act_half_;
  HerNets nets_{nullptr};
  torch::Tensor log_alpha_;
  std::unique_ptr<torch::optim::Adam> actor_opt_, critic_opt_, alpha_opt_;
  std::vector<torch::Tensor> critic_params_;  // both critics' (not the targets')

  // Scratch, sized once: a training batch (normalised), noise, the acting batch.
  torch::Tensor obs_t_, next_t_, act_t_, rew_t_, done_t_, noise_t_, noise2_t_, act_in_;
  std::vector<float> actions_, env_actions_;

  HerCounters counts_;
};

}  // namespace

OffPolicyVariant resolve_variant(OffPolicyVariant variant, const env::Space& action_space) {
  const bool discrete = action_space.is_discrete();
  if (variant == OffPolicyVariant::kAuto) {
    return discrete ? OffPolicyVariant::kDqn : OffPolicyVariant::kDdpg;
  }
  const char* auto_note = "or leave her.variant out (auto: dqn for Discrete actions, ddpg for Box)";
  if (discrete && variant != OffPolicyVariant::kDqn) {
    throw Error(
        fmt::format("her.variant {} learns Box actions; this env's actions are {}: set "
                    "her.variant to dqn, {}",
                    name_of(variant), action_space.describe(), auto_note));
  }
  if (!discrete && variant == OffPolicyVariant::kDqn) {
    throw Error(
        fmt::format("her.variant dqn learns Discrete actions; this env's actions are {}: "
                    "set her.variant to ddpg, td3 or sac, {}",
                    action_space.describe(), auto_note));
  }
  return variant;
}

std::unique_ptr<Agent> make_her_agent(const AgentConfig& config,
                                      const env::Space& observation_space,
                                      const env::Space& action_space, std::uint64_t seed) {
  AgentConfig resolved = config;
  auto& her = resolved.section<HerConfig>();
  her.variant = resolve_variant(config.section<HerConfig>().variant, action_space);
  if (her.variant == OffPolicyVariant::kDqn) {
    return make_dqn_agent(resolved, observation_space, action_space, seed);
  }
  return std::make_unique<HerAgent>(resolved, observation_space, action_space, seed);
}

}  // namespace lfgen::rl
