// What `lfgen rollout` and `lfgen render` share: the env of a spec at one fidelity, for the
// task a user names (or the fidelity's target task), with the spec's env options.
#pragma once

#include <memory>
#include <string>

#include "env/env.h"
#include "env/spec_env.h"
#include "oomdp/domain.h"
#include "oomdp/task.h"

namespace CLI {
class App;
}

namespace lfgen::cli {

struct EnvRequest {
  std::string spec_path;
  std::string fidelity;     // "lf" | "hf"
  std::string task_path;    // empty: the fidelity's target task
  std::string layout_path;  // empty: random placement
  // "source" or "target": the task's role (a source task is rewarded its source-only events);
  // empty: target for the fidelity's target task, else source.
  std::string role;
};

using BuiltEnv = env::SpecEnv;

// Whether any of --spec, --fidelity, --task, --layout and --role was given: `render --policy` and
// `rollout --policy` take the run's own env and refuse them.
bool names_an_env(const EnvRequest& request);

// Reads the request's files and calls env::make_spec_env. Throws lfgen::Error (bad spec, task,
// layout, options; a task the env cannot build).
BuiltEnv build_env(const EnvRequest& request);

// Adds --spec, --fidelity, --task, --layout and --role, filling `request`; `required`: --spec and
// --fidelity must be given (render checks them itself: --policy needs neither).
void add_env_request_options(CLI::App& cmd, EnvRequest& request, bool required = true);

}  // namespace lfgen::cli
