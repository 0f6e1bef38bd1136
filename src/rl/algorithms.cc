// The registered algorithms. Adding one: its files (agent, config struct and table, and an
// entry function `Algorithm NAME_algorithm()`, rl/algorithm.h) and one line in this list.
#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"
#include "base/quote.h"
#include "rl/algorithm.h"

// X(name): the algorithm whose entry is name_algorithm(). The order is config.json's.
#define LFGEN_ALGORITHMS(X) \
  X(ppo)                    \
  X(reinforce)              \
  X(her)                    \
  X(random)

namespace lfgen::rl {

#define LFGEN_DECLARE_ALGORITHM(name) Algorithm name##_algorithm();
LFGEN_ALGORITHMS(LFGEN_DECLARE_ALGORITHM)
#undef LFGEN_DECLARE_ALGORITHM

const std::vector<Algorithm>& algorithms() {
#define LFGEN_ENTRY(name) name##_algorithm(),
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
