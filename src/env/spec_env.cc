#include "env/spec_env.h"

#include "lfgen/lf_gen.h"

namespace lfgen::env {

SpecEnv make_spec_env(const oomdp::Spec& spec, const SpecEnvRequest& request) {
  SpecEnv out;
  out.fidelity = request.fidelity;
  const bool lf = out.fidelity == oomdp::Fidelity::kLow;
  out.env_name = spec.domain.env_name(out.fidelity);
  const LfGenResult gen = lf_gen(spec);
  const oomdp::Task& target = lf ? gen.lf_target : spec.target;
  if (request.task) {
    out.task = *request.task;
    out.task.validate(lf ? gen.lf_domain : spec.domain, request.task_name);
  } else {
    out.task = target;
  }

  const EnvInfo& info = Registry::global().get(out.env_name);
  EnvOptions options = spec_env_options(spec, out.fidelity);
  for (const auto& [name, value] : request.overrides.values) options.values[name] = value;
  options.layout = request.overrides.layout;
  options.role = request.role.value_or(out.task == target ? TaskRole::kTarget : TaskRole::kSource);
  out.source_task = options.role == TaskRole::kSource;
  out.options = std::move(options);
  out.env = info.make(out.task, out.options);
  return out;
}

}  // namespace lfgen::env
