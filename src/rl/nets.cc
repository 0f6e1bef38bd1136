// Networks: MLPs with orthogonal initialisation from lfgen::Rng, and the actor-critic.
#include "rl/nets.h"

#include <cmath>
#include <cstring>
#include <mutex>
#include <sstream>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "env/space.h"
#include "rl/her_memory.h"

namespace lfgen::rl {

torch::Tensor orthogonal(int rows, int cols, double gain, Rng& rng) {
  const int big = std::max(rows, cols);
  const int small = std::min(rows, cols);
  auto a = torch::empty({big, small}, torch::kFloat64);
  auto* p = a.data_ptr<double>();
  for (int i = 0; i < big * small; ++i) p[i] = rng.normal();
  auto [q, r] = torch::linalg::qr(a, "reduced");
  // Fix the signs so that the result is unique (uniform over the orthogonal group).
  auto d = torch::diagonal(r).sign();
  d = torch::where(d == 0, torch::ones_like(d), d);
  q = q * d.unsqueeze(0);
  if (rows < cols) q = q.t();
  return (q * gain).to(torch::kFloat32).contiguous();
}

MlpImpl::MlpImpl(int in, const std::vector<int>& hidden, int out, Activation activation,
                 double out_gain, Rng& rng)
    : activation_(activation), has_output_(out > 0) {
  std::vector<int> widths = hidden;
  if (has_output_) widths.push_back(out);
  int prev = in;
  for (std::size_t i = 0; i < widths.size(); ++i) {
    auto layer = torch::nn::Linear(prev, widths[i]);
    const bool last = has_output_ && i + 1 == widths.size();
    torch::NoGradGuard no_grad;
    layer->weight.copy_(orthogonal(widths[i], prev, last ? out_gain : std::sqrt(2.0), rng));
    layer->bias.zero_();
    layers_.emplace_back(register_module("fc" + std::to_string(i), layer));
    prev = widths[i];
  }
  out_features_ = prev;
}

torch::Tensor MlpImpl::forward(torch::Tensor x) {
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    x = layers_[i]->forward(x);
    if (has_output_ && i + 1 == layers_.size()) break;
    x = activation_ == Activation::kRelu ? torch::relu(x) : torch::tanh(x);
  }
  return x;
}

ActorCriticImpl::ActorCriticImpl(int obs_dim, int head_dim, bool gaussian, const PpoConfig& config,
                                 Rng& rng)
    : gaussian_(gaussian), shared_(config.shared_network) {
  if (shared_) {
    trunk_ = register_module("trunk", Mlp(obs_dim, config.hidden, 0, config.activation, 1.0, rng));
    const int h = trunk_->out_features();
    pi_head_ = register_module("pi", torch::nn::Linear(h, head_dim));
    v_head_ = register_module("v", torch::nn::Linear(h, 1));
    torch::NoGradGuard no_grad;
    pi_head_->weight.copy_(orthogonal(head_dim, h, 0.01, rng));
    pi_head_->bias.zero_();
    v_head_->weight.copy_(orthogonal(1, h, 1.0, rng));
    v_head_->bias.zero_();
  } else {
    actor_ = register_module("actor",
                             Mlp(obs_dim, config.hidden, head_dim, config.activation, 0.01, rng));
    critic_ =
        register_module("critic", Mlp(obs_dim, config.hidden, 1, config.activation, 1.0, rng));
  }
  if (gaussian_) {
    log_std = register_parameter("log_std", torch::full({head_dim}, config.init_log_std));
  }
}

std::pair<torch::Tensor, torch::Tensor> ActorCriticImpl::forward(const torch::Tensor& obs) {
  if (shared_) {
    auto h = trunk_->forward(obs);
    return {pi_head_->forward(h), v_head_->forward(h).squeeze(1)};
  }
  return {actor_->forward(obs), critic_->forward(obs).squeeze(1)};
}

torch::Tensor ActorCriticImpl::value(const torch::Tensor& obs) {
  if (shared_) return v_head_->forward(trunk_->forward(obs)).squeeze(1);
  return critic_->forward(obs).squeeze(1);
}

void copy_parameters(torch::nn::Module& dst, const torch::nn::Module& src) {
  torch::NoGradGuard no_grad;
  auto d = dst.parameters();
  auto s = src.parameters();
  LFGEN_CHECK(d.size() == s.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i].copy_(s[i]);
}

void polyak_update(torch::nn::Module& target, const torch::nn::Module& online, double tau) {
  torch::NoGradGuard no_grad;
  auto t = target.parameters();
  auto o = online.parameters();
  LFGEN_CHECK(t.size() == o.size());
  for (std::size_t i = 0; i < t.size(); ++i) t[i].mul_(1.0 - tau).add_(o[i], tau);
}

bool parameters_finite(torch::nn::Module& m) {
  torch::NoGradGuard no_grad;
  for (const auto& p : m.parameters()) {
    if (!torch::isfinite(p).all().item<bool>()) return false;
  }
  return true;
}

std::vector<float> flatten_parameters(const torch::nn::Module& m) {
  std::vector<float> out;
  for (const auto& p : m.parameters()) {
    auto c = p.detach().contiguous();
    const auto* d = c.data_ptr<float>();
    out.insert(out.end(), d, d + c.numel());
  }
  return out;
}

torch::Tensor rng_to_tensor(const Rng& rng) {
  static_assert(std::is_trivially_copyable_v<Rng> && sizeof(Rng) == 32);
  auto t = torch::empty({4}, torch::kInt64);
  std::memcpy(t.data_ptr<std::int64_t>(), &rng, sizeof(Rng));
  return t;
}

void rng_from_tensor(Rng& rng, const torch::Tensor& t) {
  LFGEN_CHECK(t.numel() == 4 && t.scalar_type() == torch::kInt64);
  auto c = t.contiguous();
  std::memcpy(static_cast<void*>(&rng), c.data_ptr<std::int64_t>(), sizeof(Rng));
}

torch::Tensor stats_to_tensor(const UpdateStats& s) {
  return torch::tensor(
      {static_cast<double>(s.update), s.policy_loss, s.value_loss, s.entropy, s.approx_kl,
       s.clip_fraction, s.grad_norm, s.learning_rate, s.finite ? 1.0 : 0.0},
      torch::kFloat64);
}

UpdateStats stats_from_tensor(const torch::Tensor& t) {
  LFGEN_CHECK(t.numel() == 9 && t.scalar_type() == torch::kFloat64);
  auto c = t.contiguous();
  const double* p = c.data_ptr<double>();
  UpdateStats s;
  s.update = static_cast<long long>(p[0]);
  s.policy_loss = p[1];
  s.value_loss = p[2];
  s.entropy = p[3];
  s.approx_kl = p[4];
  s.clip_fraction = p[5];
  s.grad_norm = p[6];
  s.learning_rate = p[7];
  s.finite = p[8] != 0.0;
  return s;
}

namespace {

// libtorch 1.13 reads and writes archives through torch::jit's (de)serializer, which shares
// tables between calls: ThreadSanitizer reports a race between two threads reading archives at
// once (a parallel beam search loading its parents' policies, `make test-tsan`). So archives are
// read and written one at a time; that is once per search node or checkpoint, nothing per step.
std::mutex& archive_mutex() {
  static std::mutex mu;
  return mu;
}

}  // namespace

std::string archive_bytes(torch::serialize::OutputArchive& archive) {
  std::ostringstream out;
  const std::lock_guard<std::mutex> lock(archive_mutex());
  archive.save_to(out);
  return out.str();
}

void archive_from_bytes(torch::serialize::InputArchive& archive, const std::string& bytes) {
  std::istringstream in(bytes);
  try {
    const std::lock_guard<std::mutex> lock(archive_mutex());
    archive.load_from(in);
  } catch (const c10::Error& e) {
    throw Error(std::string("cannot read agent state: the checkpoint is damaged (") +
                e.what_without_backtrace() + ")");
  }
}

std::string agent_identity(const AgentConfig& config, const env::Space& obs,
                           const env::Space& act) {
  Json j;
  j["algo"] = config.algo;
  j[config.algo] = config.algorithm().settings->to_json(config.section(config.algo));
  j["observation_space"] = obs;
  j["action_space"] = act;
  return j.dump();
}

void write_identity(torch::serialize::OutputArchive& archive, const std::string& identity) {
  archive.write("identity", c10::IValue(identity));
}

void write_rng_and_stats(torch::serialize::OutputArchive& archive, const Rng& rng,
                         const UpdateStats& last) {
  archive.write("rng", rng_to_tensor(rng));
  archive.write("last_update", stats_to_tensor(last));
}

void read_rng_and_stats(torch::serialize::InputArchive& archive, Rng& rng, UpdateStats& last) {
  rng_from_tensor(rng, read_tensor(archive, "rng"));
  last = stats_from_tensor(read_tensor(archive, "last_update"));
}

torch::Tensor read_tensor(torch::serialize::InputArchive& archive, const char* key) {
  torch::Tensor t;
  archive.read(key, t);
  return t;
}

void write_optimizer(torch::serialize::OutputArchive& archive, const char* key,
                     const torch::optim::Optimizer& optimizer) {
  torch::serialize::OutputArchive sub;
  optimizer.save(sub);
  archive.write(key, sub);
}

void read_optimizer(torch::serialize::InputArchive& archive, const char* key,
                    torch::optim::Optimizer& optimizer) {
  torch::serialize::InputArchive sub;
  archive.read(key, sub);
  optimizer.load(sub);
}

void write_her_memory(torch::serialize::OutputArchive& archive, const HerMemory& memory,
                      const HerCounters& counters, long long updates, bool with_replay) {
  const auto norm = memory.normalizer().to_doubles();
  archive.write("normalizer",
                torch::from_blob(const_cast<double*>(norm.data()),
                                 {static_cast<std::int64_t>(norm.size())}, torch::kFloat64)
                    .clone());
  const auto [lo, hi] = memory.reward_range();
  archive.write("reward_range", torch::tensor({lo, hi}, torch::kFloat64));
  archive.write("counters", torch::tensor({static_cast<std::int64_t>(counters.budget),
                                           static_cast<std::int64_t>(counters.task_steps),
                                           static_cast<std::int64_t>(updates),
                                           static_cast<std::int64_t>(counters.gradient_steps)},
                                          torch::kInt64));
  std::string replay = memory.replay().to_bytes(with_replay);
  archive.write(
      "replay",
      torch::from_blob(replay.data(), {static_cast<std::int64_t>(replay.size())}, torch::kUInt8)
          .clone());
}

void read_her_memory(torch::serialize::InputArchive& archive, HerMemory& memory,
                     HerCounters& counters, long long& updates) {
  auto norm = read_tensor(archive, "normalizer").contiguous();
  memory.normalizer().from_doubles(
      {norm.data_ptr<double>(), static_cast<std::size_t>(norm.numel())});
  auto rr = read_tensor(archive, "reward_range");
  memory.set_reward_range(rr[0].item<double>(), rr[1].item<double>());
  auto t = read_tensor(archive, "counters");
  counters.budget = t[0].item<std::int64_t>();
  counters.task_steps = t[1].item<std::int64_t>();
  updates = t[2].item<std::int64_t>();
  counters.gradient_steps = t[3].item<std::int64_t>();
  auto replay = read_tensor(archive, "replay").contiguous();
  memory.replay().from_bytes({reinterpret_cast<const char*>(replay.data_ptr<std::uint8_t>()),
                              static_cast<std::size_t>(replay.numel())});
}

}  // namespace lfgen::rl
