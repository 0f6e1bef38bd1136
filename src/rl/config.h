// Configuration of the RL agents and of the stop criterion: plain structs with documented
// defaults, readable from YAML (every key checked, an unknown key refused with the valid ones)
// and written as JSON next to every run (config.json), so that a run says how it was made.
//
// The algorithms and their own settings are entries of the algorithm registry
// (rl/algorithm.h); each one's config struct lives beside it (rl/ppo_config.h,
// rl/reinforce_config.h, rl/her_config.h, rl/random_config.h). An AgentConfig carries the
// section of every registered algorithm and names none of them.
//
// No libtorch here: non-RL code may include this header.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "base/enum_table.h"
#include "base/json.h"
#include "oomdp/domain.h"
#include "rl/algorithm.h"
#include "rl/section.h"

namespace lfgen::rl {

// Hidden-layer nonlinearity. ReLU is the default: libtorch's CPU tanh is not vectorised in the
// Debian build and costs 30x a ReLU (it would halve PPO's throughput).
enum class Activation { kRelu, kTanh };
inline constexpr EnumTable<Activation, 2> kActivations{
    "activation", {{{Activation::kRelu, "relu"}, {Activation::kTanh, "tanh"}}}};
constexpr const auto& table_of(Activation) {
  return kActivations;
}

// An agent's settings: which algorithm (a registered name, rl/algorithm.h), libtorch's threads,
// and a settings section for every registered algorithm (an agent file may set several; the
// run uses its algorithm's). Copyable and comparable as a value.
struct AgentConfig {
  std::string algo = "ppo";
  int threads = 1;  // libtorch's (and OpenBLAS's) threads; runs are parallel at a higher level

  // Every registered algorithm's section at its default (the LF one).
  AgentConfig();
  // The defaults for an algorithm at a fidelity: every section at its fidelity's defaults
  // (REINFORCE gets the paper's per-fidelity hidden width and gamma, PPO gamma 0.995 in HF).
  // Throws lfgen::Error for an unregistered `algo`.
  static AgentConfig defaults(const std::string& algo, oomdp::Fidelity fidelity);

  // The section of config struct C (C::kAlgorithm names its algorithm), e.g.
  // config.section<PpoConfig>().gamma.
  template <class C>
  C& section() {
    return sections_[index_of<C>()].template as<C>();
  }
  template <class C>
  const C& section() const {
    return sections_[index_of<C>()].template as<C>();
  }
  // The section of the registered algorithm `name`, type-erased.
  Section& section(const std::string& name) { return sections_[algorithm_index(name)]; }
  const Section& section(const std::string& name) const { return sections_[algorithm_index(name)]; }
  // The registry's entry of `algo`.
  const Algorithm& algorithm() const { return rl::algorithm(algo); }

  bool operator==(const AgentConfig&) const = default;

 private:
  template <class C>
  static std::size_t index_of() {
    static const std::size_t i = algorithm_index(C::kAlgorithm);
    return i;
  }
  std::vector<Section> sections_;  // in the order of algorithms()
};

// What the stop criterion counts.
enum class CriterionSource {
  kEpisodes,    // the training episodes (the reference's criterion)
  kEvaluation,  // evaluations of the policy apart from training (rl/evaluate.h)
};
inline constexpr EnumTable<CriterionSource, 2> kCriterionSources{
    "stop criterion source",
    {{{CriterionSource::kEpisodes, "episodes"}, {CriterionSource::kEvaluation, "evaluation"}}}};
constexpr const auto& table_of(CriterionSource) {
  return kCriterionSources;
}
// Which policy an evaluation criterion reads.
enum class EvalPolicy { kGreedy, kStochastic };
inline constexpr EnumTable<EvalPolicy, 2> kEvalPolicies{
    "evaluation policy",
    {{{EvalPolicy::kGreedy, "greedy"}, {EvalPolicy::kStochastic, "stochastic"}}}};
constexpr const auto& table_of(EvalPolicy) {
  return kEvalPolicies;
}

// When a task counts as learnt. Two sources (`source`):
// - episodes (default, the reference's criterion): at least min_episodes episodes on the task,
//   and over each window of the last w episodes (fewer while there are fewer), a success rate
//   strictly above threshold; optionally also a mean return over the largest window of at
//   least min_mean_return. Training episodes are exploring episodes: for an agent whose
//   exploration spoils them (HER's random actions), this can stay false after the policy has
//   learnt.
// - evaluation: every task is evaluated (rl/evaluate.h, fixed seeds, apart from training) at
//   its step 0 and then every eval_every steps (at the first batch step at or past each
//   multiple) on eval_episodes episodes; the criterion holds at the first evaluation whose
//   success rate of eval_policy (greedy by default) is strictly above threshold, and the task's
//   steps to threshold is that evaluation's step. The cadence is the measure's resolution:
//   the threshold was crossed somewhere in the eval_every steps before. min_episodes, windows
//   and min_mean_return are not read.
struct StopCriterion {
  int min_episodes = 30;  // paper: 30 (LF), 40 (HF)
  std::vector<int> windows = {10, 40};
  double threshold = 0.85;
  std::optional<double> min_mean_return;
  CriterionSource source = CriterionSource::kEpisodes;
  long long eval_every = 10000;  // evaluation source: task steps between evaluations
  int eval_episodes = 20;        // ... episodes per evaluation (and per policy)
  EvalPolicy eval_policy = EvalPolicy::kGreedy;

  bool on_evaluation() const { return source == CriterionSource::kEvaluation; }
  // The evaluation source: whether an evaluation with these success rates passes.
  bool holds_for_evaluation(double stochastic_success, double greedy_success) const;

  // The reference's criterion at a fidelity.
  static StopCriterion defaults(oomdp::Fidelity fidelity);
  // Largest window (the history the criterion needs).
  int history() const;
  // successes/returns: the task's episodes so far, oldest first (at least the last history()).
  // `episodes`: how many the task has had in all.
  bool holds(long long episodes, const std::vector<unsigned char>& successes,
             const std::vector<double>& returns) const;
  bool operator==(const StopCriterion&) const = default;
};

// Limits of an agent config, past which parse_agent_file refuses it with the limit named (a
// run's memory grows with them: PPO's batch buffer is num_envs x rollout_steps observations,
// the networks hold layers x width^2 weights three times over with Adam, the stop criterion
// keeps 4 x its largest window of episodes, REINFORCE keeps batch_episodes whole episodes):
inline constexpr int kMaxEnvs = 4096;            // ppo.num_envs, reinforce.num_envs
inline constexpr long long kMaxBatch = 1 << 20;  // ppo num_envs x rollout_steps
inline constexpr int kMaxEpochs = 1000;
inline constexpr int kMaxLayers = 8;     // hidden layers
inline constexpr int kMaxWidth = 2048;   // units per hidden layer
inline constexpr int kMaxThreads = 256;  // threads
inline constexpr int kMaxBatchEpisodes = 1000;
inline constexpr int kMaxWindow = 100000;             // stop.windows, stop.min_episodes,
                                                      // stop.eval_episodes
inline constexpr long long kMaxReplay = 100'000'000;  // her.buffer_size (transitions)
inline constexpr int kMaxGradientSteps = 100000;      // her.gradient_steps, update_every
inline constexpr long long kMaxCheckpointEvery = 1'000'000'000'000'000;  // steps

// Everything an agent file (YAML) may set. Keys (all optional):
//   threads: 1
//   ppo: {num_envs: 64, rollout_steps: 128, ..., hidden: [64, 64], activation: relu}
//   reinforce: {num_envs: 8, ..., hidden: [10]}
//   her: {variant: auto, num_envs: 2, buffer_size: 1000000, ..., hidden: [256, 256, 256]}
//   (a section for every registered algorithm, named as the algorithm)
//   stop: {min_episodes: 30, windows: [10, 40], threshold: 0.85, min_mean_return: 0,
//          source: episodes, eval_every: 10000, eval_episodes: 20, eval_policy: greedy}
//   checkpoint_every: 1000000   (steps; see RunOptions)
struct AgentFile {
  AgentConfig agent;
  StopCriterion stop;
  std::optional<long long> checkpoint_every;
};
// Applies the keys of the YAML file at `path` on top of `base` (so that per-fidelity defaults
// stay where the file says nothing). Throws lfgen::Error (file, key, what is valid).
AgentFile load_agent_file(const std::string& path, AgentFile base);
// The same from YAML text; `name` stands for the file in messages. The fuzz target
// fuzz/agent_config_fuzz.cc calls this.
AgentFile parse_agent_file(const std::string& yaml_text, AgentFile base,
                           const std::string& name = "<string>");
// A run's agent file: `algo`'s defaults at fidelity f (AgentConfig::defaults,
// StopCriterion::defaults) with the YAML file at `path` on top (empty: none); the algorithm stays
// `algo` whatever the file says. What lfgen train, optimize and experiment each start from.
AgentFile agent_file_for(const std::string& algo, oomdp::Fidelity f, const std::string& path);

// config.json's "agent": algo, threads, then the sections in registry order: those written
// always (Algorithm::always_in_json), the run's own, and any other that is not at its initial
// value.
void to_json(Json& j, const AgentConfig& c);
void to_json(Json& j, const StopCriterion& c);
AgentConfig agent_config_from_json(const Json& j);
StopCriterion stop_criterion_from_json(const Json& j);

}  // namespace lfgen::rl
