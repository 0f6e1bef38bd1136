// HER's settings (`--algo her`, the agent file's `her:` section); the agent is rl/her.h. The
// field table with each field's range is in rl/her_config.cc.
//
// No libtorch here: non-RL code may include this header.
#pragma once

#include <string>
#include <vector>

#include "base/enum_table.h"
#include "oomdp/domain.h"

namespace lfgen::rl {

// The learner behind `her`. Box actions: DDPG (deterministic actor, one critic), TD3 (twin
// critics, target policy smoothing, delayed actor updates) or SAC (squashed Gaussian actor,
// twin critics, entropy temperature tuned towards a target entropy). Discrete actions: DQN
// (double Q-learning: the online network picks the next action, the target network values
// it). auto (the default) is ddpg for Box actions and dqn for Discrete ones; the agent records
// the concrete variant in its config() (and so in config.json). An explicit variant that cannot
// learn the env's actions is refused, naming the one that can.
enum class OffPolicyVariant { kAuto, kDdpg, kTd3, kSac, kDqn };
inline constexpr EnumTable<OffPolicyVariant, 5> kOffPolicyVariants{
    "off-policy variant",
    {{{OffPolicyVariant::kAuto, "auto"},
      {OffPolicyVariant::kDdpg, "ddpg"},
      {OffPolicyVariant::kTd3, "td3"},
      {OffPolicyVariant::kSac, "sac"},
      {OffPolicyVariant::kDqn, "dqn"}}},
    "ddpg, td3, sac (Box actions), dqn (Discrete actions) and auto (the default: ddpg or dqn by "
    "the action space)"};
constexpr const auto& table_of(OffPolicyVariant) {
  return kOffPolicyVariants;
}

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
  static constexpr const char* kAlgorithm = "her";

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

  static HerConfig defaults(oomdp::Fidelity /*fidelity*/) { return {}; }
  bool operator==(const HerConfig&) const = default;
};

}  // namespace lfgen::rl
