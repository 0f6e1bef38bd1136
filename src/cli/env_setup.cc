#include "cli/env_setup.h"

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/json_parse.h"
#include "base/quote.h"
#include "env/registry.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"

namespace lfgen::cli {

BuiltEnv build_env(const EnvRequest& request) {
  const oomdp::Spec spec = oomdp::load_spec(request.spec_path);
  BuiltEnv out;
  out.fidelity = oomdp::parse_fidelity(request.fidelity);
  const bool lf = out.fidelity == oomdp::Fidelity::kLow;
  out.env_name = spec.domain.env_name(out.fidelity);
  const LfGenResult gen = lf_gen(spec);
  const oomdp::Task& target = lf ? gen.lf_target : spec.target;
  if (request.task_path.empty()) {
    out.task = target;
  } else {
    out.task = oomdp::load_task(request.task_path);
    out.task.validate(lf ? gen.lf_domain : spec.domain, request.task_path);
  }
  out.source_task = !(out.task == target);

  const env::EnvInfo& info = env::Registry::global().get(out.env_name);
  env::EnvOptions options = env::with_source_task(
      info, env::spec_env_options(spec, oomdp::parse_fidelity(request.fidelity)), out.source_task);
  if (!request.layout_path.empty()) {
    options.layout = parse_json(read_file(request.layout_path, kMaxInputFileBytes),
                                "layout file " + quote(request.layout_path));
  }
  out.env = info.make(out.task, options);
  return out;
}

void add_env_request_options(CLI::App& cmd, EnvRequest& request) {
  cmd.add_option("--spec", request.spec_path, "spec file (YAML)")->required();
  cmd.add_option("--fidelity", request.fidelity, "lf or hf")
      ->required()
      ->check(CLI::IsMember({"lf", "hf"}));
  cmd.add_option("--task", request.task_path,
                 "task file (JSON); default: the target task of that fidelity");
  cmd.add_option("--layout", request.layout_path,
                 "fixed layout (JSON, the env's layout form) for every episode");
}

}  // namespace lfgen::cli
