// Test helper of the equivalence tests: a uniform task of an LF domain.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/random.h"
#include "oomdp/domain.h"
#include "oomdp/task.h"

namespace lfgen::domains::declared::testing {

// `target` with a uniform goal of `lf` and each parameter uniform over its LF range.
inline oomdp::Task random_task(const oomdp::Domain& lf, const oomdp::Task& target, Rng& rng) {
  oomdp::Task t = target.with_goal(lf.goals()[rng.below(lf.goals().size())]);
  for (const auto& o : target.objects()) {
    for (const auto& [param, v] : o.values) {
      const oomdp::Range& range = lf.get_parameter(o.cls, param).range;
      const auto k =
          static_cast<std::size_t>(rng.below(static_cast<std::uint64_t>(range.cardinality())));
      t = t.with_value(o.name, param, range.at(k));
    }
  }
  return t;
}

}  // namespace lfgen::domains::declared::testing
