// The fidelity report's task draw (fidelity.h): tasks stratified over goals and sizes.
#include <algorithm>
#include <optional>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "base/error.h"
#include "base/quote.h"
#include "base/random.h"
#include "experiment/fidelity.h"

namespace lfgen::experiment {

double task_size(const oomdp::Task& t, const oomdp::Domain& lf_domain) {
  double sum = 0.0;
  int n = 0;
  for (const auto& o : t.objects()) {
    for (const auto& [param, v] : o.values) {
      const oomdp::Range& r = lf_domain.get_parameter(o.cls, param).range;
      if (r.kind() == oomdp::Range::Kind::kDiscrete || !(r.hi() > r.lo())) continue;
      sum += (v - r.lo()) / (r.hi() - r.lo());
      ++n;
    }
  }
  return n == 0 ? 0.0 : sum / n;
}

std::vector<oomdp::Task> draw_fidelity_tasks(const curriculum::TaskSpace& space, int n,
                                             std::uint64_t seed,
                                             const std::vector<std::string>& only_goals,
                                             double max_size) {
  const auto& spec_goals = space.lf().lf_domain.goals();
  for (const auto& goal : only_goals) {
    if (std::find(spec_goals.begin(), spec_goals.end(), goal) == spec_goals.end()) {
      throw Error(fmt::format("goals: {} is not a goal of the spec; its goals are: {}", quote(goal),
                              fmt::join(spec_goals, ", ")));
    }
  }
  const std::vector<std::string>& goals = only_goals.empty() ? spec_goals : only_goals;
  const int g = static_cast<int>(goals.size());
  Rng rng(derive_seed(seed, 7));
  std::vector<oomdp::Task> out;
  std::set<std::string> seen;  // describe() of the tasks drawn
  constexpr int kTries = 20000;
  for (int i = 0; i < n; ++i) {
    const std::string& goal = goals[i % g];
    // The tasks of this goal: i / g-th of `per_goal`, one size stratum each.
    const int per_goal = n / g + (i % g < n % g ? 1 : 0);
    const int stratum = i / g;
    const double lo = max_size * static_cast<double>(stratum) / per_goal;
    const double hi = max_size * static_cast<double>(stratum + 1) / per_goal;
    std::optional<oomdp::Task> any_size;
    std::optional<oomdp::Task> chosen;
    for (int t = 0; t < kTries && !chosen; ++t) {
      std::optional<oomdp::Task> c = space.sample(rng, {}, 1000);
      if (!c) break;
      oomdp::Task task = c->with_goal(goal);
      if (!space.valid(task, {}) || seen.count(task.describe())) continue;
      const double size = task_size(task, space.lf().lf_domain);
      const bool last = stratum + 1 == per_goal;
      if (size >= lo && (size < hi || (last && size <= hi))) {
        chosen = task;
      } else if (!any_size && size <= max_size) {
        any_size = task;
      }
    }
    if (!chosen) chosen = any_size;
    if (!chosen) {
      throw Error(fmt::format(
          "the task space has no more distinct tasks of goal {}{} after {} drawn: ask for fewer "
          "tasks (tasks: in the fidelity config){}",
          quote(goal), max_size < 1.0 ? fmt::format(" of size <= {}", max_size) : "", out.size(),
          max_size < 1.0 ? " or raise max_size" : ""));
    }
    seen.insert(chosen->describe());
    out.push_back(*chosen);
  }
  return out;
}

}  // namespace lfgen::experiment
