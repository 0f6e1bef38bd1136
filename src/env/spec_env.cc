#include "env/spec_env.h"

#include <fmt/format.h>

#include "base/error.h"
#include "base/quote.h"
#include "lfgen/lf_gen.h"

namespace lfgen::env {

void check_spec_env_options(const oomdp::Spec& spec) {
  for (const auto& [fid, values] : spec.env_options) {
    const auto env = spec.domain.envs().find(fid);
    if (env == spec.domain.envs().end() || !Registry::global().contains(env->second)) continue;
    if (env->second == "declared_grid" && spec.lf_dynamics) continue;
    const EnvInfo& info = Registry::global().get(env->second);
    if (info.options.empty()) continue;  // declares none: the env's make reads what it is given
    for (const auto& [name, value] : values) {
      bool known = false;
      std::vector<std::string> valid;
      for (const auto& o : info.options) {
        known = known || o.name == name;
        valid.push_back(o.name);
      }
      if (known) continue;
      const auto lines = spec.env_option_lines.find(fid);
      const int line = lines == spec.env_option_lines.end() || !lines->second.count(name)
                           ? 0
                           : lines->second.at(name);
      throw Error(fmt::format("{}{}: {}: env {} has no option {}; valid options: {}",
                              escape(spec.path), line > 0 ? fmt::format(":{}", line) : "",
                              escape("env." + fid + "." + name), quote(env->second), quote(name),
                              join(valid, JoinNames::kRaw, "(none)")));
    }
  }
}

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
  check_spec_env_options(spec);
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
