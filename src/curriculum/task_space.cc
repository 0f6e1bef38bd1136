#include "curriculum/task_space.h"

#include <algorithm>

#include <fmt/format.h>

#include "base/error.h"

namespace lfgen::curriculum {

TaskSpace::TaskSpace(oomdp::Spec spec, LfGenResult lf, BuildablePredicate buildable)
    : spec_(std::move(spec)), lf_(std::move(lf)), buildable_(std::move(buildable)) {}

std::string TaskSpace::why_invalid(const oomdp::Task& task,
                                   std::span<const oomdp::Task> prefix) const {
  try {
    task.validate(lf_.lf_domain, "LF task");
  } catch (const Error& e) {
    return e.what();
  }
  const auto& cs = spec_.curriculum;
  if (!cs.meets_requirements(lf_.to_hf(task))) {
    return fmt::format("goal '{}' lacks its minimum requirements", task.goal());
  }
  for (const auto& ref : cs.non_decreasing) {
    for (const auto& o : task.objects()) {
      if (o.cls != ref.cls || !o.has(ref.param)) continue;
      const double v = o.get(ref.param);
      if (v > lf_.lf_target.value(o.name, ref.param)) {
        return fmt::format("{}.{} = {} exceeds the target's value", o.name, ref.param, v);
      }
      if (!prefix.empty() && v < prefix.back().value(o.name, ref.param)) {
        return fmt::format("{}.{} = {} decreases along the curriculum", o.name, ref.param, v);
      }
    }
  }
  if (cs.unique_goals) {
    for (const auto& p : prefix) {
      if (p.goal() == task.goal()) return fmt::format("goal '{}' is already used", task.goal());
    }
  }
  if (buildable_ && !buildable_(task)) return "the envs cannot build it";
  return "";
}

bool TaskSpace::valid(const oomdp::Task& task, std::span<const oomdp::Task> prefix) const {
  return why_invalid(task, prefix).empty();
}

std::optional<oomdp::Task> TaskSpace::sample(Rng& rng, std::span<const oomdp::Task> prefix,
                                             int max_tries) const {
  const auto& goals = lf_.lf_domain.goals();
  for (int attempt = 0; attempt < max_tries; ++attempt) {
    std::vector<oomdp::Object> objects = lf_.lf_target.objects();
    for (auto& o : objects) {
      const auto& cls = lf_.lf_domain.get_class(o.cls);
      for (auto& [param, v] : o.values) {
        const auto& range = cls.find(param)->range;
        const auto n = static_cast<std::uint64_t>(range.cardinality());
        v = range.at(rng.below(n));
      }
    }
    oomdp::Task t(goals[rng.below(goals.size())], std::move(objects));
    if (valid(t, prefix)) return t;
  }
  return std::nullopt;
}

}  // namespace lfgen::curriculum
