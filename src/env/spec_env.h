// The env of a spec at one fidelity, for a task (default: that fidelity's target task), with the
// spec's env options: what `lfgen rollout`, `lfgen render` and the Python `lfgen.make` share.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "env/env.h"
#include "env/registry.h"
#include "oomdp/domain.h"
#include "oomdp/spec.h"
#include "oomdp/task.h"

namespace lfgen::env {

struct SpecEnvRequest {
  oomdp::Fidelity fidelity = oomdp::Fidelity::kLow;
  // nullopt: the fidelity's target task (LF: LF_Gen's LF target). Otherwise validated against
  // that fidelity's domain; `task_name` names it in messages (a file path, "task").
  std::optional<oomdp::Task> task;
  std::string task_name = "task";
  // Options on top of the spec's `env:` section for this fidelity (a value here wins), and an
  // optional fixed layout (null: random placement).
  EnvOptions overrides;
  // nullopt: kSource when the task differs from the fidelity's target, else kTarget
  // (overrides.role is not read).
  std::optional<TaskRole> role;
};

struct SpecEnv {
  std::string env_name;
  oomdp::Fidelity fidelity = oomdp::Fidelity::kLow;
  oomdp::Task task;
  bool source_task = false;  // options.role == kSource
  EnvOptions options;        // the options the env was built with
  std::unique_ptr<Env> env;
};

// Throws lfgen::Error (a task outside the domain, an unknown option, a task the env cannot
// build, an env name the registry does not hold).
SpecEnv make_spec_env(const oomdp::Spec& spec, const SpecEnvRequest& request);

// Refuses an option under the spec's `env:` section that its registered env does not have:
// "SPEC:LINE: env.FID.NAME: env 'E' has no option 'NAME'; valid options: ...". An env the
// registry does not hold, or that declares no options, is left to its make; declared_grid's
// options come from the declaration and are checked when the spec is loaded.
void check_spec_env_options(const oomdp::Spec& spec);

}  // namespace lfgen::env
