// The HER agent (`--algo her`): off-policy learning from a replay of whole episodes with
// hindsight relabelling, for goal-conditioned envs (env/goal_env.h): an actor-critic for a
// one-dimensional Box action space, DQN for a Discrete one. No libtorch here; the agent is
// built by make_agent() (rl/agent.h) with AgentConfig::algo = "her" and configured by
// HerConfig (rl/her_config.h).
//
// Variants (HerConfig::variant; auto, the default, is ddpg for Box actions and dqn for
// Discrete ones, and the agent's config() holds the concrete one):
//   ddpg  the paper's and the HER paper's learner: a deterministic tanh actor trained to
//         maximise Q(s, pi(s)) - action_l2 * |pi(s)|^2, one critic trained on the TD target
//         r + gamma * Q'(s', pi'(s')) of the target networks.
//   td3   twin critics (the target takes the smaller), target policy smoothing (clipped
//         Gaussian noise on pi'(s')), the actor updated every policy_delay critic steps.
//   sac   a tanh-squashed Gaussian actor, twin critics, the target r + gamma * (min Q'(s', a')
//         - alpha * log pi(a'|s')) with a' drawn from the current actor, the temperature alpha
//         tuned towards target_entropy * action dims (alpha_lr = 0: fixed at init_alpha).
//   dqn   (Discrete actions; rl/dqn.cc) a Q-network over the actions trained on the double-Q
//         target r + gamma * Q'(s', argmax_a Q(s', a)) (the online network picks, the target
//         network values); the replay stores the action's index as its one float.
// Rewards enter the targets times reward_scale (1 by default; the LF grid's -1 / +1000 want
// 0.001 or so: a Q-network fitting targets near 1000 loses the -1 differences between actions).
// Targets are clipped (clip_target) to [min(r_min, 0), max(r_max, 0)] / (1 - gamma), r_min and
// r_max the smallest and largest (scaled) reward seen so far (real or relabelled; the range of
// the discounted return). In an env whose episodes never terminate (panda_pick_place, as the HER
// paper's) every transition bootstraps. In one whose episodes end at the goal
// (GoalEnv::terminates_on_success: pick_place_grid) a transition whose goals hold at its next
// observation, real or relabelled, is terminal: its target is r alone.
//
// Acting (step()): the networks see the observation normalised (rl/normalizer.h). DDPG and
// TD3 explore as the HER paper's code: with probability random_eps a uniform random action,
// else clip(pi(s) + N(0, noise_eps^2), -1, 1); SAC samples its policy. The actor's [-1, 1]
// maps affinely onto the action space's bounds (which must be finite). DQN is epsilon-greedy
// with epsilon = random_eps (greedy: the first action of largest Q).
//
// Collection (rl/her_memory.h, the same for every variant): every env of the batch writes its
// episode into a staging area; an episode that ends (terminated or truncated) goes into the
// replay (rl/replay_buffer.h) whole, and the normaliser is updated with its max_steps
// transitions drawn with 'future' relabelling from it (as baselines does). Episodes still
// running when a segment ends (end_segment()) are dropped. Every update_every batch steps (as
// soon as an episode is stored) comes an update round of gradient_steps gradient steps on
// batches of batch_size relabelled transitions; the target networks move by polyak averaging
// (tau) every target_update_every gradient steps. step() returns true after a round.
//
// Curriculum: begin_task() resets the optimisers and clears the replay (the paper's choice;
// keep_replay: true keeps it, whose old episodes are then rewarded by the new task's
// compute_reward); the networks and the normaliser carry over.
//
// State (save_state): networks, targets, optimisers, normaliser, the replay's episodes (so a
// resumed run samples the same batches: bit for bit the uninterrupted run), the random stream
// and the counters. A checkpoint of a run with R stored transitions is about
// R * (obs + action floats) * 4 bytes (25 + 4 floats a transition in panda_pick_place, 17 + 1
// in pick_place_grid). A finished run's checkpoint (save_final_state) leaves the replay out
// unless keep_replay: the next task would clear it, and it is ~120 MB after 1M HF steps.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "env/space.h"
#include "rl/agent.h"
#include "rl/config.h"
#include "rl/her_config.h"

namespace lfgen::env {
class Env;
}  // namespace lfgen::env

namespace lfgen::rl {

// Throws lfgen::Error, naming what HER needs, when `env` is not goal-conditioned
// (env/goal_env.h: achieved and desired goals in the observation, compute_reward).
void require_goal_env(const env::Env& env);

// The concrete variant for these actions: auto is dqn for Discrete actions and ddpg for Box
// ones; an explicit variant that cannot learn them throws lfgen::Error naming the fix.
OffPolicyVariant resolve_variant(OffPolicyVariant variant, const env::Space& action_space);

// The agent of config.her's variant, resolved (its config() records the concrete one). Throws
// lfgen::Error for a variant that does not fit the actions (resolve_variant), a
// multi-dimensional or unbounded Box action space.
std::unique_ptr<Agent> make_her_agent(const AgentConfig& config,
                                      const env::Space& observation_space,
                                      const env::Space& action_space, std::uint64_t seed);
// The DQN variant (rl/dqn.cc); config's her.variant must be dqn (make_her_agent resolves it).
std::unique_ptr<Agent> make_dqn_agent(const AgentConfig& config,
                                      const env::Space& observation_space,
                                      const env::Space& action_space, std::uint64_t seed);

// Refuses (lfgen::Error naming `env_name` and the fix) a HER config with held starts
// (HerConfig::held_start > 0) for an env that has none. The registry entry's env checks call it.
void require_held_start(const AgentConfig& config, const env::Env& env,
                        const std::string& env_name = "");

}  // namespace lfgen::rl
