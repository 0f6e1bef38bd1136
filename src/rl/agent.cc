// make_agent and the process-wide runtime settings.
#include "rl/agent.h"

#include <dlfcn.h>
#include <malloc.h>

#include <torch/torch.h>

#include <mutex>
#include <string>

#include "base/error.h"
#include "env/env.h"
#include "rl/algorithm.h"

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
  const Algorithm& algorithm = config.algorithm();
  if (algorithm.make == nullptr) {
    throw Error("this build of lfgen has no agents (built without libtorch): " + algorithm.name +
                " cannot train here");
  }
  return algorithm.make(config, observation_space, action_space, seed);
}

std::unique_ptr<Agent> make_agent_for(const AgentConfig& config, const env::Env& env,
                                      std::uint64_t seed) {
  const Algorithm& algorithm = config.algorithm();
  if (algorithm.check_env != nullptr) algorithm.check_env(config, env, "");
  return make_agent(config, env.observation_space(), env.action_space(), seed);
}

}  // namespace lfgen::rl
