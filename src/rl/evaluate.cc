#include "rl/evaluate.h"

#include <algorithm>

#include "base/error.h"
#include "base/random.h"

namespace lfgen::rl {

namespace {

EvalStats run_episodes(Agent& agent, std::vector<std::unique_ptr<env::Env>>& envs,
                       std::uint64_t seed, bool greedy) {
  const auto n = static_cast<int>(envs.size());
  const int obs_dim = agent.observation_space().flat_size();
  const int act_dim = agent.action_space().flat_size();
  std::vector<float> obs(static_cast<std::size_t>(n) * obs_dim, 0.0F);
  std::vector<float> actions(static_cast<std::size_t>(n) * act_dim, 0.0F);
  std::vector<char> running(n, 1);
  double successes = 0.0, returns = 0.0, lengths = 0.0;
  for (int k = 0; k < n; ++k) {
    envs[k]->reset(derive_seed(seed, static_cast<std::uint64_t>(k)),
                   std::span<float>(obs).subspan(static_cast<std::size_t>(k) * obs_dim, obs_dim));
  }
  int alive = n;
  while (alive > 0) {
    // Finished rows keep their last observation; acting on them too keeps the batch's shape.
    agent.act(obs, actions, greedy);
    for (int k = 0; k < n; ++k) {
      if (running[k] == 0) continue;
      const auto r = envs[k]->step(
          std::span<const float>(actions).subspan(static_cast<std::size_t>(k) * act_dim, act_dim),
          std::span<float>(obs).subspan(static_cast<std::size_t>(k) * obs_dim, obs_dim));
      returns += r.reward;
      lengths += 1.0;
      if (r.done()) {
        successes += r.success ? 1.0 : 0.0;
        running[k] = 0;
        --alive;
      }
    }
  }
  return {successes / n, returns / n, lengths / n};
}

}  // namespace

EvalResult evaluate_policy(const Agent& agent, const EnvMaker& make_env,
                           const EvalOptions& options) {
  if (options.episodes < 1) throw Error("evaluation needs at least one episode");
  auto copy = agent.clone();
  copy->reseed(options.seed);
  std::vector<std::unique_ptr<env::Env>> envs;
  envs.reserve(options.episodes);
  for (int k = 0; k < options.episodes; ++k) envs.push_back(make_env());
  EvalResult r;
  r.stochastic = run_episodes(*copy, envs, options.seed, /*greedy=*/false);
  r.greedy = run_episodes(*copy, envs, options.seed, /*greedy=*/true);
  return r;
}

}  // namespace lfgen::rl
