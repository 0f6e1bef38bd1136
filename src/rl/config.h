// Configuration of the RL agents and of the stop criterion: plain structs with documented
// defaults, readable from YAML (every key checked, an unknown key refused with the valid ones)
// and written as JSON next to every run (config.json), so that a run says how it was made.
//
// Three algorithms:
//   PPO        clipped surrogate, GAE(lambda), optional value clipping, entropy bonus,
//              advantage normalisation, minibatch epochs, gradient-norm clipping, optional
//              linear learning-rate decay; Categorical policy for Discrete actions, diagonal
//              Gaussian for Box actions; separate or shared actor/critic MLPs.
//   REINFORCE  as the paper's reference implementation had it (DOMAINS.md): one hidden layer
//              (10 units LF, 16 HF), RMSProp lr 1e-3 decay 0.99, epsilon-greedy 0.1,
//              gamma 0.95 LF / 0.995 HF; Monte-Carlo returns, standardised per batch.
//   HER        off-policy learning on a replay of whole episodes with hindsight relabelling
//              (Andrychowicz et al. 2017), for goal-conditioned envs (env/goal_env.h): with
//              Box actions an actor-critic, DDPG as the paper trained its Panda tasks, TD3 or
//              SAC as variants of the same agent; with Discrete actions (the LF grid) DQN
//              (double Q, target network, epsilon-greedy) on the same replay (rl/her.h).
//
// No libtorch here: non-RL code may include this header.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "base/json.h"
#include "oomdp/domain.h"

namespace lfgen::rl {

enum class Algo { kPpo, kReinforce, kHer };
// "ppo" / "reinforce" / "her"; parse_algo throws lfgen::Error naming the valid ones.
const char* algo_name(Algo a);
Algo parse_algo(const std::string& s);

// Hidden-layer nonlinearity. ReLU is the default: libtorch's CPU tanh is not vectorised in the
// Debian build and costs 30x a ReLU (it would halve PPO's throughput).
enum class Activation { kRelu, kTanh };
const char* activation_name(Activation a);
Activation parse_activation(const std::string& s);

struct PpoConfig {
  int num_envs = 64;             // envs stepped as one batch
  int rollout_steps = 128;       // steps per env between updates (batch = num_envs * rollout_steps)
  int epochs = 4;                // passes over each batch
  int minibatches = 4;           // minibatches per epoch (minibatch = batch / minibatches)
  double learning_rate = 3e-4;   // Adam
  bool linear_lr_decay = false;  // decay the learning rate linearly to 0 over a task's budget
  double adam_epsilon = 1e-5;
  double gamma = 0.99;         // discount
  double gae_lambda = 0.95;    // GAE(lambda)
  double clip_range = 0.2;     // PPO ratio clip epsilon
  double value_clip = 0.0;     // > 0: clip the value change to +-value_clip (in normalised units)
  double value_coef = 0.5;     // weight of the value loss
  double entropy_coef = 0.01;  // weight of the entropy bonus
  double max_grad_norm = 0.5;  // global gradient-norm clip; 0: none
  bool normalize_advantages = true;  // per minibatch
  // Rewards are multiplied by reward_scale, then (normalize_rewards) divided by the running
  // standard deviation of the discounted return and clipped to +-reward_clip (0: no clip).
  double reward_scale = 1.0;
  bool normalize_rewards = true;
  double reward_clip = 10.0;
  std::vector<int> hidden = {64, 64};  // hidden layer widths
  Activation activation = Activation::kRelu;
  bool shared_network = false;  // one trunk with policy and value heads, else two MLPs
  double init_log_std = 0.0;    // Box actions: initial log standard deviation

  bool operator==(const PpoConfig&) const = default;
};

struct ReinforceConfig {
  int num_envs = 8;                // envs stepped as one batch
  int batch_episodes = 10;         // complete episodes per gradient step
  std::vector<int> hidden = {10};  // paper: 10 (LF), 16 (HF)
  Activation activation = Activation::kRelu;
  double learning_rate = 1e-3;  // RMSProp
  double rmsprop_alpha = 0.99;  // RMSProp decay
  double rmsprop_epsilon = 1e-5;
  double epsilon = 0.1;           // epsilon-greedy: a uniform random action with this probability
  double gamma = 0.95;            // paper: 0.95 (LF), 0.995 (HF)
  bool normalize_returns = true;  // standardise the returns of each batch

  bool operator==(const ReinforceConfig&) const = default;
};

// The learner behind `her`. Box actions: DDPG (deterministic actor, one critic), TD3 (twin
// critics, target policy smoothing, delayed actor updates) or SAC (squashed Gaussian actor,
// twin critics, entropy temperature tuned towards a target entropy). Discrete actions: DQN
// (double Q-learning: the online network picks the next action, the target network values
// it). auto (the default) is ddpg for Box actions and dqn for Discrete ones; the agent records
// the concrete variant in its config() (and so in config.json). An explicit variant that cannot
// learn the env's actions is refused, naming the one that can.
enum class OffPolicyVariant { kAuto, kDdpg, kTd3, kSac, kDqn };
// "auto" / "ddpg" / "td3" / "sac" / "dqn"; parse_variant throws lfgen::Error naming the valid
// ones.
const char* variant_name(OffPolicyVariant v);
OffPolicyVariant parse_variant(const std::string& s);

// DDPG + HER with the defaults of the paper's Panda runs and of the HER paper's code (OpenAI
// baselines): actor and critic 3 x 256 ReLU, Adam 1e-3, gamma 0.98, polyak tau 0.05, batch 256,
// 'future' relabelling with k = 4, Gaussian action noise 0.2 and random actions with
// probability 0.3, observations clipped to +-200 then normalised and clipped to +-5. One
// "update round" every update_every batch steps does gradient_steps gradient steps; the
// defaults (2 envs, a round every 50 steps, 40 gradient steps, the target nets updated once
// per round) are baselines' cycle: 0.4 gradient steps per collected transition.
// DQN reads the same keys: its Q-network is `hidden` wide, trained by Adam at critic_lr, its
// target network moved by tau every target_update_every gradient steps, and it explores
// epsilon-greedily with epsilon = random_eps (the same meaning: a uniform random action with
// that probability, else the greedy one); actor_lr, noise_eps, action_l2, policy_delay, the
// target noise and the SAC keys are not used. configs/pick_place_lf_agent.yaml holds the
// settings measured on the LF grid.
struct HerConfig {
  OffPolicyVariant variant = OffPolicyVariant::kAuto;  // see OffPolicyVariant
  int num_envs = 2;                                    // envs stepped as one batch
  long long buffer_size = 1'000'000;  // transitions the replay holds (whole episodes)
  int batch_size = 256;               // transitions per gradient step
  int update_every = 50;              // batch steps between update rounds
  int gradient_steps = 40;            // gradient steps per update round
  int target_update_every = 40;       // gradient steps between polyak updates of the targets
  double actor_lr = 1e-3;             // Adam
  double critic_lr = 1e-3;            // Adam (DQN: the Q-network's)
  double gamma = 0.98;                // discount
  double tau = 0.05;                  // target <- (1 - tau) target + tau online
  std::vector<int> hidden = {256, 256, 256};  // actor's and critics' hidden widths (ReLU)
  int replay_k = 4;                           // 'future' relabelling: a sampled transition gets a
                                              // future achieved goal with probability 1 - 1/(1 + k)
  double noise_eps = 0.2;          // DDPG/TD3 exploration: N(0, noise_eps^2) per action dim
  double random_eps = 0.3;         // DDPG/TD3/DQN: a uniform random action with this probability
  double action_l2 = 1.0;          // DDPG/TD3: weight of the actor's mean squared action
  double obs_clip = 200.0;         // raw observations clipped to +-obs_clip before normalising
  double norm_clip = 5.0;          // normalised inputs clipped to +-norm_clip
  double norm_eps = 0.01;          // the normaliser's smallest standard deviation
  bool clip_target = true;         // clip TD targets to the return's range (rl/her.h)
  bool keep_replay = false;        // true: the replay carries over to the next task
  int policy_delay = 2;            // TD3: critic steps per actor step
  double target_noise = 0.2;       // TD3: target policy smoothing noise std
  double target_noise_clip = 0.5;  // TD3: ... clipped to +-this
  double init_alpha = 0.1;         // SAC: initial entropy temperature
  double alpha_lr = 1e-3;          // SAC: temperature learning rate (0: fixed temperature)
  double target_entropy = -1.0;    // SAC: target entropy per action dim
  // Every variant: rewards (real and relabelled) are multiplied by reward_scale before they
  // enter a TD target (and the clip range is the scaled one). The LF grid's -1 / +1000 need it
  // (configs/pick_place_lf_agent.yaml). Written into config.json only when not 1, so that the
  // config.json of earlier her runs (which a resumed run compares with its own) is unchanged.
  double reward_scale = 1.0;
  // The HER paper's exploration aid for pick-and-place (Andrychowicz et al. 2017, sec. 4.1: half
  // of the training episodes start with the box grasped): the probability that a training
  // episode starts with the object in the gripper (env::Env::set_held_start). Training episodes
  // only: evaluations see the task as defined, so a training episode's success (curve.csv, the
  // episodes criterion) counts held starts too. 0 (default) for the paper's agent; an env without
  // held starts refuses any other value. Written into config.json only when set.
  double held_start = 0.0;

  bool operator==(const HerConfig&) const = default;
};

struct AgentConfig {
  Algo algo = Algo::kPpo;
  PpoConfig ppo;
  ReinforceConfig reinforce;
  HerConfig her;
  int threads = 1;  // libtorch's (and OpenBLAS's) threads; runs are parallel at a higher level

  // The defaults for an algorithm at a fidelity: REINFORCE gets the paper's per-fidelity
  // hidden width and gamma; PPO gets gamma 0.995 in HF (600-step episodes).
  static AgentConfig defaults(Algo algo, oomdp::Fidelity fidelity);
  bool operator==(const AgentConfig&) const = default;
};

// What the stop criterion counts.
enum class CriterionSource {
  kEpisodes,    // the training episodes (the reference's criterion)
  kEvaluation,  // evaluations of the policy apart from training (rl/evaluate.h)
};
const char* criterion_source_name(CriterionSource s);  // "episodes" / "evaluation"
CriterionSource parse_criterion_source(const std::string& s);
// Which policy an evaluation criterion reads.
enum class EvalPolicy { kGreedy, kStochastic };
const char* eval_policy_name(EvalPolicy p);  // "greedy" / "stochastic"
EvalPolicy parse_eval_policy(const std::string& s);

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
AgentFile agent_file_for(Algo algo, oomdp::Fidelity f, const std::string& path);

void to_json(Json& j, const PpoConfig& c);
void to_json(Json& j, const ReinforceConfig& c);
void to_json(Json& j, const HerConfig& c);
void to_json(Json& j, const AgentConfig& c);
void to_json(Json& j, const StopCriterion& c);
AgentConfig agent_config_from_json(const Json& j);
StopCriterion stop_criterion_from_json(const Json& j);

}  // namespace lfgen::rl
