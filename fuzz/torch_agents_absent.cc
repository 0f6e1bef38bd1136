// The fuzz build has no libtorch (fuzz/CMakeLists.txt): the registry's entries (rl/algorithm.h)
// name the factories of the torch agents, which here refuse. The fuzz targets read configs and
// never make an agent.
#include <cstdint>
#include <memory>

#include "base/error.h"
#include "env/space.h"
#include "rl/agent.h"
#include "rl/her.h"
#include "rl/ppo_config.h"
#include "rl/reinforce_config.h"

namespace lfgen::rl {

namespace {
[[noreturn]] void absent() {
  throw Error("this build of lfgen has no libtorch: its agents cannot be made");
}
}  // namespace

std::unique_ptr<Agent> make_ppo_agent(const AgentConfig&, const env::Space&, const env::Space&,
                                      std::uint64_t) {
  absent();
}
std::unique_ptr<Agent> make_reinforce_agent(const AgentConfig&, const env::Space&,
                                            const env::Space&, std::uint64_t) {
  absent();
}
std::unique_ptr<Agent> make_her_agent(const AgentConfig&, const env::Space&, const env::Space&,
                                      std::uint64_t) {
  absent();
}

}  // namespace lfgen::rl
