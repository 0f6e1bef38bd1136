// Networks of the agents (libtorch). Internal to src/rl: only src/rl .cc files include this
// header, so that no other part of lfgen compiles torch.
//
// Mlp: Linear layers with a nonlinearity between them, initialised orthogonally (hidden gain
// sqrt(2), the output layer's gain given) from an lfgen::Rng, biases 0 — the usual PPO
// initialisation, drawn from lfgen's own generator so that a seed fixes it on every platform.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/json.h"
#include "base/random.h"
#include "rl/agent.h"
#include "rl/config.h"
#include "rl/ppo_config.h"

namespace lfgen::rl {

// A (rows x cols) orthogonal matrix times gain, from a Gaussian matrix drawn with `rng`.
torch::Tensor orthogonal(int rows, int cols, double gain, Rng& rng);

class MlpImpl : public torch::nn::Module {
 public:
  // in -> hidden[0] -> ... -> hidden[k-1] -> out. out = 0: no output layer (a trunk, ending
  // with the nonlinearity).
  MlpImpl(int in, const std::vector<int>& hidden, int out, Activation activation, double out_gain,
          Rng& rng);
  torch::Tensor forward(torch::Tensor x);
  int out_features() const { return out_features_; }

 private:
  std::vector<torch::nn::Linear> layers_;
  Activation activation_;
  bool has_output_;
  int out_features_;
};
TORCH_MODULE(Mlp);

// Policy and value function. Discrete: the head gives logits (n); Box: the mean (dim), with a
// state-independent log standard deviation parameter. Separate MLPs, or one shared trunk.
class ActorCriticImpl : public torch::nn::Module {
 public:
  ActorCriticImpl(int obs_dim, int head_dim, bool gaussian, const PpoConfig& config, Rng& rng);
  // (head, value[batch]).
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& obs);
  torch::Tensor value(const torch::Tensor& obs);
  bool gaussian() const { return gaussian_; }
  torch::Tensor log_std;  // [head_dim]; Box only (undefined for Discrete)

 private:
  bool gaussian_;
  bool shared_;
  Mlp actor_{nullptr}, critic_{nullptr}, trunk_{nullptr};
  torch::nn::Linear pi_head_{nullptr}, v_head_{nullptr};
};
TORCH_MODULE(ActorCritic);

// dst's parameters <- src's (the same architecture); no gradient.
void copy_parameters(torch::nn::Module& dst, const torch::nn::Module& src);
// A target network's polyak step: target <- (1 - tau) target + tau online; no gradient.
void polyak_update(torch::nn::Module& target, const torch::nn::Module& online, double tau);

// Whether every parameter of `m` is finite.
bool parameters_finite(torch::nn::Module& m);
std::vector<float> flatten_parameters(const torch::nn::Module& m);

// lfgen::Rng's state as a tensor (4 x int64) and back, for checkpoints.
torch::Tensor rng_to_tensor(const Rng& rng);
void rng_from_tensor(Rng& rng, const torch::Tensor& t);

// UpdateStats as a tensor (float64) and back, for checkpoints.
torch::Tensor stats_to_tensor(const UpdateStats& s);
UpdateStats stats_from_tensor(const torch::Tensor& t);

// Archive <-> bytes.
std::string archive_bytes(torch::serialize::OutputArchive& archive);
void archive_from_bytes(torch::serialize::InputArchive& archive, const std::string& bytes);

// The frame every agent's state bytes share. "identity" (first): what made the agent, the JSON
// of its algorithm, that algorithm's config and the spaces; a state loads only into an agent
// with the same. "rng" and "last_update": its random stream and last update's statistics. Each
// agent adds its own entries (networks, optimisers, counters) around them.
std::string agent_identity(const AgentConfig& config, const env::Space& obs, const env::Space& act);
void write_identity(torch::serialize::OutputArchive& archive, const std::string& identity);
void write_rng_and_stats(torch::serialize::OutputArchive& archive, const Rng& rng,
                         const UpdateStats& last);
void read_rng_and_stats(torch::serialize::InputArchive& archive, Rng& rng, UpdateStats& last);
// A tensor entry, read into a fresh tensor (read() into a defined one keeps its dtype).
torch::Tensor read_tensor(torch::serialize::InputArchive& archive, const char* key);
// An optimiser's state as a sub-archive under `key`, and back.
void write_optimizer(torch::serialize::OutputArchive& archive, const char* key,
                     const torch::optim::Optimizer& optimizer);
void read_optimizer(torch::serialize::InputArchive& archive, const char* key,
                    torch::optim::Optimizer& optimizer);

// The HER learners' shared entries (rl/her_memory.h): "normalizer" (its sums), "reward_range",
// "counters" (budget, task steps, updates, gradient steps) and "replay" (its episodes), so that
// a resumed run samples the same batches. with_replay = false writes an empty replay (a
// finished run's state: Agent::save_final_state).
class HerMemory;
struct HerCounters;
void write_her_memory(torch::serialize::OutputArchive& archive, const HerMemory& memory,
                      const HerCounters& counters, long long updates, bool with_replay = true);
void read_her_memory(torch::serialize::InputArchive& archive, HerMemory& memory,
                     HerCounters& counters, long long& updates);

// Opens `bytes` as an archive, checks its identity and calls read(archive) for the agent's own
// entries; libtorch's errors become lfgen::Error ("cannot read agent state: ...").
template <class Read>
void read_agent_state(const std::string& bytes, const std::string& identity, Read&& read) {
  torch::serialize::InputArchive archive;
  archive_from_bytes(archive, bytes);
  try {
    c10::IValue id;
    archive.read("identity", id);
    if (!id.isString() || id.toStringRef() != identity) {
      throw Error("agent state is of another agent (config or spaces differ): " +
                  (id.isString() ? id.toStringRef() : std::string("?")));
    }
    read(archive);
  } catch (const c10::Error& e) {
    throw Error(std::string("cannot read agent state: ") + e.what_without_backtrace());
  }
}

}  // namespace lfgen::rl
