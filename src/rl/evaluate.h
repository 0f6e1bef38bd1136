// Evaluation of a policy apart from its training: N episodes on fixed env seeds, once with the
// policy's samples (stochastic: the policy as it is trained) and once with its most likely
// actions (greedy), on a copy of the agent so that training's random stream is untouched. The
// same seeds at every evaluation and in every run: curves of evaluations compare policies on the
// same episodes. No libtorch here.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "env/env.h"
#include "rl/agent.h"

namespace lfgen::rl {

// Builds one env of the task being evaluated (each call a new env).
using EnvMaker = std::function<std::unique_ptr<env::Env>()>;

struct EvalOptions {
  long long every = 0;                  // steps of the evaluated task between evaluations; 0: none
  int episodes = 32;                    // episodes per mode and evaluation
  std::uint64_t seed = 0x5EED0E7A1ULL;  // episode k is reset with derive_seed(seed, k)
};

// One mode's result over the evaluation's episodes.
struct EvalStats {
  double success_rate = 0.0;
  double mean_return = 0.0;
  double mean_length = 0.0;
};

struct EvalResult {
  EvalStats stochastic;
  EvalStats greedy;
};

// Runs options.episodes episodes per mode (all envs stepped as one batch) with a copy of
// `agent` reseeded from options.seed. Deterministic in (agent's weights, options).
EvalResult evaluate_policy(const Agent& agent, const EnvMaker& make_env,
                           const EvalOptions& options);

}  // namespace lfgen::rl
