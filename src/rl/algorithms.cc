// The registered algorithms. Adding one: its files (the agent with its factory
// `make_NAME_agent`, its config struct, its field table and entry function `Algorithm
// NAME_algorithm()` in NAME_config.cc, rl/algorithm.h) and one line in this list.
#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"
#include "base/quote.h"
#include "env/space.h"
#include "rl/agent.h"
#include "rl/algorithm.h"

// X(name): the algorithm whose entry is name_algorithm(). The order is config.json's.
#define LFGEN_ALGORITHMS(X) \
  X(ppo)                    \
  X(reinforce)              \
  X(her)                    \
  X(random)

namespace lfgen::rl {

#define LFGEN_DECLARE_ALGORITHM(name)                                             \
  Algorithm name##_algorithm();                                                   \
  std::unique_ptr<Agent> make_##name##_agent(const AgentConfig& config,           \
                                             const env::Space& observation_space, \
                                             const env::Space& action_space, std::uint64_t seed);
LFGEN_ALGORITHMS(LFGEN_DECLARE_ALGORITHM)
#undef LFGEN_DECLARE_ALGORITHM

// LFGEN_NO_AGENTS: a build without the agents (the fuzz build has no libtorch; it reads configs
// and makes no agent), whose entries have no factory.
#ifdef LFGEN_NO_AGENTS
#define LFGEN_FACTORY(name) nullptr
#else
#define LFGEN_FACTORY(name) make_##name##_agent
#endif

namespace {
Algorithm with_factory(Algorithm a, AgentFactory make) {
  a.make = make;
  return a;
}
}  // namespace

const std::vector<Algorithm>& algorithms() {
#define LFGEN_ENTRY(name) with_factory(name##_algorithm(), LFGEN_FACTORY(name)),
  static const std::vector<Algorithm> all = {LFGEN_ALGORITHMS(LFGEN_ENTRY)};
#undef LFGEN_ENTRY
  return all;
}

const Algorithm& algorithm(std::string_view name) {
  const auto& all = algorithms();
  const auto it =
      std::find_if(all.begin(), all.end(), [&](const Algorithm& a) { return a.name == name; });
  if (it == all.end()) {
    throw Error("unknown algorithm " + quote(name) + ": valid ones are " + algorithm_names());
  }
  return *it;
}

std::size_t algorithm_index(std::string_view name) {
  const auto& all = algorithms();
  const auto it =
      std::find_if(all.begin(), all.end(), [&](const Algorithm& a) { return a.name == name; });
  LFGEN_CHECK(it != all.end());
  return static_cast<std::size_t>(it - all.begin());
}

std::string algorithm_names(std::string_view separator) {
  return algorithm_names(separator, separator);
}

std::string algorithm_names(std::string_view separator, std::string_view last) {
  const auto& all = algorithms();
  std::string s;
  for (std::size_t i = 0; i < all.size(); ++i) {
    s += std::string(i == 0 ? "" : i + 1 == all.size() ? last : separator) + all[i].name;
  }
  return s;
}

}  // namespace lfgen::rl
