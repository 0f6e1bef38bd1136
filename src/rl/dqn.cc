// The HER agent's DQN variant (her.h): double Q-learning on the HER replay, for Discrete
// actions. Collection, relabelling and normalisation are HerMemory's (rl/her_memory.h), as the
// actor-critic variants' in her.cc.
//
// Every random draw (epsilon-greedy exploration, replay sampling) comes from the agent's
// lfgen::Rng, in a fixed order; libtorch's generator is never used.
#include <cmath>
#include <cstring>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "env/vec_env.h"
#include "rl/agent_base.h"
#include "rl/her.h"
#include "rl/her_config.h"
#include "rl/her_memory.h"
#include "rl/nets.h"

namespace lfgen::rl {
namespace {

// The online Q-network and its target, as one module (they save and fingerprint together).
class DqnNetsImpl : public torch::nn::Module {
 public:
  DqnNetsImpl(int obs_dim, int actions, const HerConfig& c, Rng& rng) {
    q = register_module("q", Mlp(obs_dim, c.hidden, actions, Activation::kRelu, 1.0, rng));
    Rng scratch(0);  // the target starts as a copy
    q_target = register_module("q_target",
                               Mlp(obs_dim, c.hidden, actions, Activation::kRelu, 1.0, scratch));
    copy_parameters(*q_target, *q);
    for (auto& p : q_target->parameters()) p.set_requires_grad(false);
  }
  Mlp q{nullptr}, q_target{nullptr};
};
TORCH_MODULE(DqnNets);

class DqnAgent final : public AgentBase<DqnAgent> {
 public:
  DqnAgent(AgentConfig config, const env::Space& obs_space, const env::Space& act_space,
           std::uint64_t seed)
      : AgentBase(std::move(config), obs_space, act_space, seed),
        c_(config_.section<HerConfig>()),
        obs_dim_(obs_space.flat_size()),
        actions_n_(act_space.is_discrete() ? act_space.n() : 0),
        memory_(c_, obs_dim_, 1, n_) {
    LFGEN_CHECK(c_.variant == OffPolicyVariant::kDqn && act_space.is_discrete());
    nets_ = DqnNets(obs_dim_, actions_n_, c_, rng_);
    const int b = c_.batch_size;
    obs_t_ = torch::zeros({b, obs_dim_});
    next_t_ = torch::zeros({b, obs_dim_});
    act_t_ = torch::zeros({b, 1});
    index_t_ = torch::zeros({b, 1}, torch::kInt64);
    rew_t_ = torch::zeros({b, 1});
    done_t_ = torch::zeros({b, 1});
    act_in_ = torch::zeros({n_, obs_dim_});
    actions_.assign(n_, 0.0F);
    make_optimizer();
    begin_task(0);
  }

  void begin_task(long long budget) override {
    counts_.budget = budget;
    counts_.task_steps = 0;
    make_optimizer();
    memory_.begin_task();
  }

  void end_segment() override { memory_.end_segment(); }

  bool step(env::VecEnv& envs) override {
    LFGEN_CHECK(envs.num_envs() == n_ && envs.obs_dim() == obs_dim_ && envs.action_dim() == 1);
    memory_.bind(envs);
    memory_.observe(envs, {act_in_.data_ptr<float>(), static_cast<std::size_t>(n_) * obs_dim_});
    {
      torch::NoGradGuard no_grad;
      auto q = nets_->q->forward(act_in_).contiguous();
      choose(q.data_ptr<float>(), n_, /*deterministic=*/false, actions_.data());
    }
    memory_.record_actions(actions_);
    envs.step(actions_);
    counts_.task_steps += n_;
    if (!memory_.after_step(envs, rng_)) return false;
    update_round();
    return true;
  }

  void act(std::span<const float> obs, std::span<float> actions, bool deterministic) override {
    const auto rows = static_cast<int>(obs.size() / obs_dim_);
    LFGEN_CHECK(obs.size() == static_cast<std::size_t>(rows) * obs_dim_ &&
                actions.size() == static_cast<std::size_t>(rows));
    torch::NoGradGuard no_grad;
    auto x = torch::empty({rows, obs_dim_});
    memory_.normalizer().normalize(obs, {x.data_ptr<float>(), obs.size()});
    auto q = nets_->q->forward(x).contiguous();
    choose(q.data_ptr<float>(), rows, deterministic, actions.data());
  }

  std::string save_state() const override { return state_bytes(/*with_replay=*/true); }
  std::string save_final_state() const override { return state_bytes(c_.keep_replay); }

  std::string state_bytes(bool with_replay) const {
    torch::serialize::OutputArchive ar;
    write_identity(ar, identity());
    nets_->save(ar);
    write_optimizer(ar, "q_optimizer", *opt_);
    write_rng_and_stats(ar, rng_, last_);
    write_her_memory(ar, memory_, counts_, updates_, with_replay);
    return archive_bytes(ar);
  }

  void load_state(const std::string& bytes) override {
    read_agent_state(bytes, identity(), [&](torch::serialize::InputArchive& ar) {
      nets_->load(ar);
      make_optimizer();
      read_optimizer(ar, "q_optimizer", *opt_);
      read_rng_and_stats(ar, rng_, last_);
      read_her_memory(ar, memory_, counts_, updates_);
    });
    end_segment();
  }

  std::vector<float> flat_parameters() const override { return flatten_parameters(*nets_); }

 private:
  std::string identity() const { return agent_identity(config_, obs_space_, act_space_); }

  void make_optimizer() {
    opt_ = std::make_unique<torch::optim::Adam>(nets_->q->parameters(),
                                                torch::optim::AdamOptions(c_.critic_lr));
  }

  // Q-values (rows x actions) -> action indices: the first largest, or with probability
  // random_eps (not deterministic) a uniform action.
  void choose(const float* q, int rows, bool deterministic, float* out) {
    for (int i = 0; i < rows; ++i) {
      if (!deterministic && rng_.uniform() < c_.random_eps) {
        out[i] = static_cast<float>(rng_.below(static_cast<std::uint64_t>(actions_n_)));
        continue;
      }
      const float* row = q + static_cast<std::ptrdiff_t>(i) * actions_n_;
      int best = 0;
      for (int a = 1; a < actions_n_; ++a) {
        if (row[a] > row[best]) best = a;
      }
      out[i] = static_cast<float>(best);
    }
  }

  void update_round() {
    double loss = 0;
    for (int g = 0; g < c_.gradient_steps; ++g) {
      loss += gradient_step();
      ++counts_.gradient_steps;
      if (counts_.gradient_steps % c_.target_update_every == 0) {
        polyak_update(*nets_->q_target, *nets_->q, c_.tau);
      }
    }
    ++updates_;
    last_ = UpdateStats{};
    last_.update = updates_;
    last_.value_loss = loss / c_.gradient_steps;
    last_.policy_loss = std::nan("");
    last_.entropy = std::nan("");
    last_.approx_kl = std::nan("");
    last_.clip_fraction = std::nan("");
    last_.grad_norm = std::nan("");
    last_.learning_rate = c_.critic_lr;
    last_.finite = std::isfinite(last_.value_loss) && parameters_finite(*nets_);
  }

  // One double-Q step: y = r + gamma * Q'(s', argmax_a Q(s', a)) (0 past a terminal success),
  // clipped to the return's range; the loss (Q(s, a) - y)^2.
  double gradient_step() {
    const auto b = static_cast<std::size_t>(c_.batch_size);
    const bool terminal = memory_.terminal_successes();
    memory_.sample(rng_, {obs_t_.data_ptr<float>(), b * obs_dim_}, {act_t_.data_ptr<float>(), b},
                   {rew_t_.data_ptr<float>(), b}, {next_t_.data_ptr<float>(), b * obs_dim_},
                   terminal ? std::span<float>(done_t_.data_ptr<float>(), b) : std::span<float>());
    const float* a = act_t_.data_ptr<float>();
    auto* idx = index_t_.data_ptr<std::int64_t>();
    for (std::size_t i = 0; i < b; ++i) idx[i] = static_cast<std::int64_t>(a[i]);
    auto& n = *nets_;
    torch::Tensor y;
    {
      torch::NoGradGuard no_grad;
      auto best = n.q->forward(next_t_).argmax(1, /*keepdim=*/true);
      auto next_q = n.q_target->forward(next_t_).gather(1, best);
      if (terminal) next_q = next_q * (1.0 - done_t_);
      y = rew_t_ + c_.gamma * next_q;
      if (c_.clip_target) {
        const auto [lo, hi] = memory_.target_range(c_.gamma);
        y = y.clamp(lo, hi);
      }
    }
    auto loss = (n.q->forward(obs_t_).gather(1, index_t_) - y).pow(2).mean();
    opt_->zero_grad();
    loss.backward();
    opt_->step();
    return loss.item<double>();
  }

  const HerConfig& c_;
  int obs_dim_, actions_n_;
  HerMemory memory_;
  DqnNets nets_{nullptr};
  std::unique_ptr<torch::optim::Adam> opt_;
  // Scratch, sized once: a training batch (normalised; actions as floats and as indices), the
  // acting batch and its actions.
  torch::Tensor obs_t_, next_t_, act_t_, index_t_, rew_t_, done_t_, act_in_;
  std::vector<float> actions_;
  HerCounters counts_;
};

}  // namespace

std::unique_ptr<Agent> make_dqn_agent(const AgentConfig& config,
                                      const env::Space& observation_space,
                                      const env::Space& action_space, std::uint64_t seed) {
  return std::make_unique<DqnAgent>(config, observation_space, action_space, seed);
}

}  // namespace lfgen::rl
