#include "curriculum/task_space.h"

#include <algorithm>

#include <fmt/format.h>

#include "base/error.h"
#include "env/registry.h"

namespace lfgen::curriculum {

TaskSpace::TaskSpace(oomdp::Spec spec, LfGenResult lf, BuildablePredicate buildable)
    : spec_(std::move(spec)), lf_(std::move(lf)), buildable_(std::move(buildable)) {}

TaskSpace TaskSpace::for_spec(oomdp::Spec spec, LfGenResult lf) {
  const std::string lf_env = spec.domain.env_name(oomdp::Fidelity::kLow);
  // A domain may have no HF env (envs: {lf: ...} only, e.g. a declared domain): its tasks are
  // then checked in LF alone.
  const auto hf_it = spec.domain.envs().find("hf");
  const std::string hf_env = hf_it == spec.domain.envs().end() ? "" : hf_it->second;
  const auto lf_opts = env::spec_env_options(spec, oomdp::Fidelity::kLow);
  const auto hf_opts = env::spec_env_options(spec, oomdp::Fidelity::kHigh);
  const bool has_hf = !hf_env.empty() && env::Registry::global().contains(hf_env);
  const AffineMap mapping = lf.mapping;
  auto buildable = [=](const oomdp::Task& t) {
    return env::can_build(lf_env, t, lf_opts) && !env::goal_holds_at_reset(lf_env, t, lf_opts) &&
           (!has_hf || env::can_build(hf_env, mapping.to_hf(t), hf_opts));
  };
  return TaskSpace(std::move(spec), std::move(lf), buildable);
}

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
  if (buildable_ && !buildable_(task))
    return "the envs cannot build it, or its goal already holds at reset";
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
