// make_agent and the process-wide runtime settings.
#include "rl/agent.h"

#include <dlfcn.h>
#include <malloc.h>

#include <torch/torch.h>

#include <mutex>
#include <string>

#include <fmt/format.h>

#include "base/error.h"
#include "env/env.h"
#include "rl/algorithms.h"

namespace lfgen::rl {

void configure_runtime(int threads) {
  LFGEN_CHECK(threads > 0);
  static std::once_flag malloc_once;
  std::call_once(malloc_once, [] {
    // libtorch allocates and frees each intermediate tensor; above glibc's default 128 KiB
    // threshold every one of them is a fresh mmap (or a trimmed heap top) and page-faults.
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
  });
  if (torch::get_num_threads() != threads) torch::set_num_threads(threads);
  // Debian's libtorch calls the system BLAS (OpenBLAS when installed), whose own thread pool
  // does not follow torch::set_num_threads; it busy-waits against the other runs otherwise.
  using SetThreads = void (*)(int);
  static auto* openblas =
      reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (openblas != nullptr) openblas(threads);
}

std::unique_ptr<Agent> make_agent(const AgentConfig& config, const env::Space& observation_space,
                                  const env::Space& action_space, std::uint64_t seed) {
  if (observation_space.is_discrete()) {
    throw Error("the agents need a Box observation space, got " + observation_space.describe());
  }
  configure_runtime(config.threads);
  if (config.algo == Algo::kPpo) {
    return make_ppo_agent(config, observation_space, action_space, seed);
  }
  if (config.algo == Algo::kHer) {
    return make_her_agent(config, observation_space, action_space, seed);
  }
  return make_reinforce_agent(config, observation_space, action_space, seed);
}

std::unique_ptr<Agent> make_agent_for(const AgentConfig& config, const env::Env& env,
                                      std::uint64_t seed) {
  if (config.algo == Algo::kHer) require_goal_env(env);
  require_held_start(config, env);
  return make_agent(config, env.observation_space(), env.action_space(), seed);
}

void require_held_start(const AgentConfig& config, const env::Env& env,
                        const std::string& env_name) {
  if (config.algo != Algo::kHer || config.her.held_start == 0.0 || env.has_held_start()) return;
  throw Error(fmt::format(
      "her.held_start {} asks training episodes to start with the object in the gripper, but {} "
      "has no held start: set her.held_start to 0 in the agent file for it",
      config.her.held_start, env_name.empty() ? "the env it trains in" : "env '" + env_name + "'"));
}

}  // namespace lfgen::rl
