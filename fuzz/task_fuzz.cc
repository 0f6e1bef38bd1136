// Fuzz target `task`: a task file (`--task T.json`), as `lfgen rollout` and `lfgen train` read
// it: parse (oomdp::parse_task), then at each fidelity of the crafter domain: validate, map to
// the other fidelity, build the env and step it.
#include <nlohmann/json.hpp>

#include "env/registry.h"
#include "fuzz/fuzz_target.h"

namespace lfgen::fuzz {
namespace {

void at_fidelity(const oomdp::Task& task, oomdp::Fidelity fid) {
  const Crafter& c = crafter();
  const bool lf = fid == oomdp::Fidelity::kLow;
  task.validate(lf ? c.lf.lf_domain : c.spec.domain, "task.json");
  (void)(lf ? c.lf.to_hf(task) : c.lf.to_lf(task));
  auto env = env::make_env(c.spec.domain.env_name(fid), task, env::spec_env_options(c.spec, fid));
  std::vector<float> obs(static_cast<std::size_t>(env->observation_space().flat_size()));
  env->reset(7, obs);
  for (int t = 0; t < 50; ++t) {
    const float action[1] = {static_cast<float>(t % 5)};
    const auto r = env->step(action, obs);
    if (r.terminated || r.truncated) env->reset(static_cast<std::uint64_t>(t), obs);
  }
}

void task_target(std::string_view input) {
  refusal_allowed([&] {
    const oomdp::Task task = oomdp::parse_task(input, "task.json");
    (void)task.describe();
    refusal_allowed([&] { at_fidelity(task, oomdp::Fidelity::kLow); });
    refusal_allowed([&] { at_fidelity(task, oomdp::Fidelity::kHigh); });
  });
}

}  // namespace
}  // namespace lfgen::fuzz

LFGEN_FUZZ_TARGET("task", lfgen::fuzz::task_target)
