// lfgen generate [--spec] SPEC [-o OUT.json] [--discretization CLASS.PARAM=X]: LF_Gen on a spec;
// prints the LF domain, the LF target task and the mapping as one JSON document (format:
// lfgen::generate_document). --discretization replaces the spec's X of a parameter (the X that
// `lfgen fidelity --calibrate` chose, lfgen/discretization_option.h).
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "env/spec_env.h"
#include "lfgen/discretization_option.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"

namespace lfgen::cli {
namespace {

void setup_generate(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("generate", "LF_Gen: the LF domain, LF target task and mapping of a spec");
  auto spec_path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto x = std::make_shared<std::string>();
  cmd->add_option("--spec,spec", *spec_path, "spec file (YAML); also as the first argument")
      ->required();
  add_output_option(*cmd, "-o,--output,--out", *out, "write the JSON here instead of printing it");
  cmd->add_option("--discretization", *x,
                  "CLASS.PARAM=X (several parameters joined by '+'): this X instead of the "
                  "spec's lf_gen.discretization, e.g. the one lfgen fidelity --calibrate chose");
  cmd->callback([spec_path, out, x] {
    auto spec = oomdp::load_spec(*spec_path);
    env::check_spec_env_options(spec);  // as rollout and optimize would, with the line
    if (!x->empty()) {
      const auto d = parse_discretization_option(*x, spec, "--discretization", 1);
      spec = with_discretization(spec, d.params, d.values.front());
    }
    const auto result = lf_gen(spec);
    const std::string text = generate_document(spec, result).dump(2) + "\n";
    if (out->empty()) {
      std::cout << text;
    } else {
      write_file_atomic(*out, text);
    }
  });
}

}  // namespace

LFGEN_COMMAND("generate", setup_generate);

}  // namespace lfgen::cli
