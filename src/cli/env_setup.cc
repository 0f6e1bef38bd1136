#include "cli/env_setup.h"

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/json_parse.h"
#include "base/quote.h"
#include "env/registry.h"
#include "oomdp/spec.h"

namespace lfgen::cli {

bool names_an_env(const EnvRequest& request) {
  return !request.spec_path.empty() || !request.fidelity.empty() || !request.task_path.empty() ||
         !request.layout_path.empty() || !request.role.empty();
}

BuiltEnv build_env(const EnvRequest& request) {
  const oomdp::Spec spec = oomdp::load_spec(request.spec_path);
  env::SpecEnvRequest r;
  r.fidelity = oomdp::parse_fidelity(request.fidelity);
  if (!request.task_path.empty()) {
    r.task = oomdp::load_task(request.task_path);
    r.task_name = request.task_path;
  }
  if (!request.layout_path.empty()) {
    r.overrides.layout = parse_json(read_file(request.layout_path, kMaxInputFileBytes),
                                    "layout file " + quote(request.layout_path));
  }
  if (!request.role.empty()) {
    r.role = request.role == "source" ? env::TaskRole::kSource : env::TaskRole::kTarget;
  }
  return env::make_spec_env(spec, r);
}

void add_env_request_options(CLI::App& cmd, EnvRequest& request, bool required) {
  cmd.add_option("--spec", request.spec_path, "spec file (YAML)")->required(required);
  cmd.add_option("--fidelity", request.fidelity, "lf or hf")
      ->required(required)
      ->check(CLI::IsMember({"lf", "hf"}));
  cmd.add_option("--task", request.task_path,
                 "task file (JSON); default: the target task of that fidelity");
  cmd.add_option("--layout", request.layout_path,
                 "fixed layout (JSON, the env's layout form) for every episode");
  cmd.add_option("--role", request.role,
                 "source or target: run the task as a curriculum's source task (its source-only "
                 "event rewards given) or as the target; default: target for the fidelity's "
                 "target task, else source")
      ->check(CLI::IsMember({"source", "target"}));
}

}  // namespace lfgen::cli
